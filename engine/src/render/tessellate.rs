//! Polygons and polylines as triangles, by lyon.
//!
//! Fills follow the even-odd rule that [`Primitive::Polygon`] documents
//! and picking implements, so a self-intersecting star draws its centre
//! as a hole and a ring inside the outline cuts one, exactly where a click
//! misses. Strokes get real joins and caps ([`LineStyle`]). lyon's fill
//! produces no overlapping triangles, so translucent shapes blend once
//! everywhere.
//!
//! [`Primitive::Polygon`]: crate::Primitive::Polygon

use glam::Vec2;
use lyon_tessellation::math::point;
use lyon_tessellation::path::PathEvent;
use lyon_tessellation::{
    BuffersBuilder, FillOptions, FillRule, FillTessellator, FillVertex, StrokeOptions,
    StrokeTessellator, StrokeVertex, VertexBuffers,
};

use crate::primitive::{LineCap, LineJoin, LineStyle};

/// Largest distance, in world units, between a round join or cap and the
/// triangles approximating it (a tenth of a pixel at 1:1).
const TOLERANCE: f32 = 0.1;

/// lyon's tessellators and their output, reused from primitive to
/// primitive so a steady scene allocates nothing.
pub(crate) struct Tessellator {
    fill: FillTessellator,
    stroke: StrokeTessellator,
    out: VertexBuffers<Vec2, u32>,
}

impl Default for Tessellator {
    fn default() -> Self {
        Tessellator {
            fill: FillTessellator::new(),
            stroke: StrokeTessellator::new(),
            out: VertexBuffers::new(),
        }
    }
}

// Scratch state only: a clone starts empty.
impl Clone for Tessellator {
    fn clone(&self) -> Self {
        Tessellator::default()
    }
}

impl std::fmt::Debug for Tessellator {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Tessellator")
    }
}

impl Tessellator {
    /// The triangles (three corners each) filling `rings` by the even-odd
    /// rule: the outline and any holes, in any winding. Nothing for
    /// degenerate or non-finite input.
    pub fn fill<'a>(&mut self, rings: impl Iterator<Item = &'a [Vec2]> + Clone) -> &[Vec2] {
        self.out.vertices.clear();
        self.out.indices.clear();
        if !rings.clone().flatten().all(|p| p.is_finite()) {
            return &[];
        }
        let options = FillOptions::tolerance(TOLERANCE).with_fill_rule(FillRule::EvenOdd);
        let mut builder = BuffersBuilder::new(&mut self.out, |v: FillVertex| {
            Vec2::from(v.position().to_array())
        });
        let events = rings
            .filter(|r| r.len() >= 3)
            .flat_map(|r| path_events(r, true));
        if self
            .fill
            .tessellate(events, &options, &mut builder)
            .is_err()
        {
            return &[];
        }
        self.triangles()
    }

    /// The triangles of `points` stroked `width` wide with `style`;
    /// `closed` joins the last point back to the first.
    pub fn stroke(
        &mut self,
        points: &[Vec2],
        width: f32,
        style: LineStyle,
        closed: bool,
    ) -> &[Vec2] {
        self.out.vertices.clear();
        self.out.indices.clear();
        if points.is_empty() || !(width > 0.0 && width.is_finite()) {
            return &[];
        }
        if !points.iter().all(|p| p.is_finite()) {
            return &[];
        }
        let cap = match style.cap {
            LineCap::Butt => lyon_tessellation::LineCap::Butt,
            LineCap::Square => lyon_tessellation::LineCap::Square,
            LineCap::Round => lyon_tessellation::LineCap::Round,
        };
        let join = match style.join {
            LineJoin::Miter => lyon_tessellation::LineJoin::Miter,
            LineJoin::Round => lyon_tessellation::LineJoin::Round,
            LineJoin::Bevel => lyon_tessellation::LineJoin::Bevel,
        };
        let options = StrokeOptions::tolerance(TOLERANCE)
            .with_line_width(width)
            .with_line_cap(cap)
            .with_line_join(join);
        let mut builder = BuffersBuilder::new(&mut self.out, |v: StrokeVertex| {
            Vec2::from(v.position().to_array())
        });
        if self
            .stroke
            .tessellate(path_events(points, closed), &options, &mut builder)
            .is_err()
        {
            return &[];
        }
        self.triangles()
    }

    /// The last `count` corners produced: what the last fill or stroke
    /// returned.
    pub fn last(&self, count: usize) -> &[Vec2] {
        &self.out.vertices[self.out.vertices.len() - count.min(self.out.vertices.len())..]
    }

    /// The indexed output as a plain triangle list (the shape pipeline
    /// draws unindexed vertices), kept in `out.vertices` past the mesh.
    fn triangles(&mut self) -> &[Vec2] {
        let mesh = self.out.vertices.len();
        for i in 0..self.out.indices.len() {
            let v = self.out.vertices[self.out.indices[i] as usize];
            self.out.vertices.push(v);
        }
        &self.out.vertices[mesh..]
    }
}

/// One sub-path through `points`.
fn path_events(points: &[Vec2], close: bool) -> impl Iterator<Item = PathEvent> + '_ {
    let p = |v: Vec2| point(v.x, v.y);
    let first = points[0];
    let last = points[points.len() - 1];
    std::iter::once(PathEvent::Begin { at: p(first) })
        .chain(points.windows(2).map(move |w| PathEvent::Line {
            from: p(w[0]),
            to: p(w[1]),
        }))
        .chain(std::iter::once(PathEvent::End {
            last: p(last),
            first: p(first),
            close,
        }))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn area(tris: &[Vec2]) -> f32 {
        tris.chunks_exact(3)
            .map(|t| (t[1] - t[0]).perp_dot(t[2] - t[0]).abs() / 2.0)
            .sum()
    }

    /// A concave L of area 3 fills to area 3, in either winding.
    #[test]
    fn concave_l() {
        let mut l = vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(2.0, 0.0),
            Vec2::new(2.0, 1.0),
            Vec2::new(1.0, 1.0),
            Vec2::new(1.0, 2.0),
            Vec2::new(0.0, 2.0),
        ];
        let mut t = Tessellator::default();
        assert!((area(t.fill([l.as_slice()].into_iter())) - 3.0).abs() < 1e-4);
        l.reverse();
        assert!((area(t.fill([l.as_slice()].into_iter())) - 3.0).abs() < 1e-4);
    }

    /// A square hole in a square: 16 - 4.
    #[test]
    fn hole() {
        let square = |o: f32, s: f32| {
            vec![
                Vec2::new(o, o),
                Vec2::new(o + s, o),
                Vec2::new(o + s, o + s),
                Vec2::new(o, o + s),
            ]
        };
        let (outer, inner) = (square(0.0, 4.0), square(1.0, 2.0));
        let mut t = Tessellator::default();
        let tris = t.fill([outer.as_slice(), inner.as_slice()].into_iter());
        assert!((area(tris) - 12.0).abs() < 1e-4);
    }

    /// Fewer than three points, NaN, zero width: nothing, and no panic.
    #[test]
    fn degenerate_inputs() {
        let mut t = Tessellator::default();
        assert!(
            t.fill([[Vec2::ZERO, Vec2::X].as_slice()].into_iter())
                .is_empty()
        );
        let nan = [Vec2::ZERO, Vec2::X, Vec2::new(f32::NAN, 1.0)];
        assert!(t.fill([nan.as_slice()].into_iter()).is_empty());
        assert!(t.stroke(&nan, 1.0, LineStyle::default(), false).is_empty());
        assert!(
            t.stroke(&[Vec2::ZERO, Vec2::X], 0.0, LineStyle::default(), false)
                .is_empty()
        );
    }

    /// A 10-long, 2-wide line: 20 with butt caps, 24 with square caps
    /// (a half-width square at each end), 20 + pi with round ones.
    #[test]
    fn caps() {
        let mut t = Tessellator::default();
        let line = [Vec2::ZERO, Vec2::new(10.0, 0.0)];
        let style = |cap| LineStyle {
            cap,
            join: LineJoin::Miter,
        };
        assert!((area(t.stroke(&line, 2.0, style(LineCap::Butt), false)) - 20.0).abs() < 1e-3);
        assert!((area(t.stroke(&line, 2.0, style(LineCap::Square), false)) - 24.0).abs() < 1e-3);
        // Round caps: two half discs of radius 1, approximated within
        // TOLERANCE of the arc (inscribed, so a little under pi).
        let round = area(t.stroke(&line, 2.0, style(LineCap::Round), false));
        let exact = 20.0 + std::f32::consts::PI;
        assert!(round < exact && round > exact - 0.4, "{round}");
    }
}
