//! Morphing between polygon key frames (the rules are on [`Morph`]).

use glam::Vec2;

/// The counts the edge rule gives: `(ne, ns)` — `ne` edges of the smaller
/// frame get `ns + 1` sections, the rest `ns`. `None` if either count is 0.
pub fn edge_rule(edges_a: usize, edges_b: usize) -> Option<(usize, usize)> {
    let (max, min) = (edges_a.max(edges_b), edges_a.min(edges_b));
    (min > 0).then(|| (max % min, max / min))
}

/// The counts the vertex rule gives: `(nls, np)` — `nls` line sections
/// get `np` added points, the rest `np − 1`. `None` with fewer than 2
/// vertices in either frame.
pub fn vertex_rule(vertices_a: usize, vertices_b: usize) -> Option<(usize, usize)> {
    let (max, min) = (vertices_a.max(vertices_b), vertices_a.min(vertices_b));
    (min >= 2).then(|| ((max - 1) % (min - 1), (max - 1) / (min - 1)))
}

/// Which rule equalises the key frames.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Rule {
    /// Divide edges (the frames are closed polygons, `L = vertices`).
    #[default]
    Edges,
    /// Add points to line sections (the frames are open polylines).
    Vertices,
}

/// Two key frames equalised to the same number of vertices, ready to
/// in-between.
///
/// Morphing between polygon key frames with different numbers of edges or
/// vertices: the smaller key frame is equalised first, by the seed's
/// rules, then the two are in-betweened vertex by vertex.
///
/// Edge rule, for key frames of `Lk` and `Lk+1` edges: `Lmax`, `Lmin` the
/// larger and smaller counts, `Ne = Lmax mod Lmin`, `Ns = int(Lmax / Lmin)`;
/// `Ne` edges of the smaller frame are divided into `Ns + 1` sections and
/// the other `Lmin − Ne` into `Ns` sections, `Lmax` in all.
///
/// Vertex rule, for `Vmax` and `Vmin` vertices: `Nls = (Vmax − 1) mod
/// (Vmin − 1)`, `Np = int((Vmax − 1) / (Vmin − 1))`; `Np` points are added
/// to `Nls` line sections and `Np − 1` to each of the others, `Vmax` in all.
///
/// Added points divide an edge evenly, so they lie on the original edges
/// and a morph at t = 0 draws exactly the first key frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Morph {
    from: Vec<Vec2>,
    to: Vec<Vec2>,
}

impl Morph {
    /// Equalises `from` and `to` by `rule`. `None` when a frame is too small
    /// for the rule (empty, or a polyline of fewer than 2 points).
    pub fn new(from: &[Vec2], to: &[Vec2], rule: Rule) -> Option<Morph> {
        let (a, b) = (from.len(), to.len());
        if a == 0 || b == 0 || (rule == Rule::Vertices && a.min(b) < 2) {
            return None;
        }
        let grow = |small: &[Vec2], large: usize| match rule {
            Rule::Edges => divide_edges(small, large),
            Rule::Vertices => add_points(small, large),
        };
        let (from, to) = if a < b {
            (grow(from, b)?, to.to_vec())
        } else if b < a {
            (from.to_vec(), grow(to, a)?)
        } else {
            (from.to_vec(), to.to_vec())
        };
        Some(Morph { from, to })
    }

    /// The equalised first key frame.
    pub fn from(&self) -> &[Vec2] {
        &self.from
    }

    /// The equalised last key frame.
    pub fn to(&self) -> &[Vec2] {
        &self.to
    }

    /// The in-between at `t` (0: the first key frame, 1: the last).
    pub fn at(&self, t: f32) -> Vec<Vec2> {
        if t <= 0.0 {
            return self.from.clone();
        }
        if t >= 1.0 {
            return self.to.clone();
        }
        self.from
            .iter()
            .zip(&self.to)
            .map(|(a, b)| a.lerp(*b, t))
            .collect()
    }
}

/// The closed polygon `poly` with its `L = poly.len()` edges divided into
/// `target` edges by the edge rule (the first `Ne` edges get the extra
/// section).
fn divide_edges(poly: &[Vec2], target: usize) -> Option<Vec<Vec2>> {
    let l = poly.len();
    let (ne, ns) = edge_rule(target, l)?;
    let mut out = Vec::with_capacity(target);
    for i in 0..l {
        let (a, b) = (poly[i], poly[(i + 1) % l]);
        let sections = if i < ne { ns + 1 } else { ns };
        for k in 0..sections {
            out.push(a.lerp(b, k as f32 / sections as f32));
        }
    }
    Some(out)
}

/// The polyline `line` with points added to its `Vmin − 1` sections by the
/// vertex rule until it has `target` vertices.
fn add_points(line: &[Vec2], target: usize) -> Option<Vec<Vec2>> {
    let (nls, np) = vertex_rule(target, line.len())?;
    let mut out = Vec::with_capacity(target);
    for (i, w) in line.windows(2).enumerate() {
        let added = if i < nls { np } else { np - 1 };
        for k in 0..=added {
            out.push(w[0].lerp(w[1], k as f32 / (added + 1) as f32));
        }
    }
    out.push(line[line.len() - 1]);
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn regular(n: usize, r: f32) -> Vec<Vec2> {
        (0..n)
            .map(|i| Vec2::from_angle(i as f32 * std::f32::consts::TAU / n as f32) * r)
            .collect()
    }

    fn on_segment(p: Vec2, a: Vec2, b: Vec2) -> bool {
        let t = ((p - a).dot(b - a) / (b - a).length_squared()).clamp(0.0, 1.0);
        p.distance(a + (b - a) * t) < 1e-4
    }

    /// The seed's counts for several pairs.
    #[test]
    fn rule_counts() {
        assert_eq!(edge_rule(1, 2), Some((0, 2))); // 1 edge into 2 sections
        assert_eq!(edge_rule(3, 4), Some((1, 1))); // one edge of the triangle halved
        assert_eq!(edge_rule(3, 8), Some((2, 2))); // 2 edges into 3, 1 into 2
        assert_eq!(edge_rule(12, 5), Some((2, 2))); // 2 into 3, 3 into 2: 12
        assert_eq!(vertex_rule(2, 3), Some((0, 2))); // Np - 1 = 1 point added
        assert_eq!(vertex_rule(3, 4), Some((1, 1)));
        assert_eq!(vertex_rule(4, 9), Some((2, 2)));
        assert_eq!(vertex_rule(5, 12), Some((3, 2)));
        assert_eq!(edge_rule(0, 3), None);
        assert_eq!(vertex_rule(1, 3), None);
    }

    /// Equalised counts match, the key frames come back exactly at t = 0
    /// and t = 1, and every added point lies on an original edge.
    #[test]
    fn equalised_polygons() {
        for (a, b) in [(3, 4), (3, 8), (5, 12), (4, 4), (8, 3)] {
            let (pa, pb) = (regular(a, 10.0), regular(b, 20.0));
            let m = Morph::new(&pa, &pb, Rule::Edges).unwrap();
            assert_eq!(m.from().len(), a.max(b));
            assert_eq!(m.to().len(), a.max(b));
            let (small, eq) = if a <= b {
                (&pa, m.from())
            } else {
                (&pb, m.to())
            };
            for p in eq {
                assert!(
                    (0..small.len()).any(|i| on_segment(
                        *p,
                        small[i],
                        small[(i + 1) % small.len()]
                    )),
                    "{p} is on no edge of the {}-gon",
                    small.len()
                );
            }
            // The original vertices survive, in order.
            let kept: Vec<Vec2> = eq.iter().copied().filter(|p| small.contains(p)).collect();
            assert_eq!(&kept, small);
            assert_eq!(m.at(0.0), m.from());
            assert_eq!(m.at(1.0), m.to());
            let mid = m.at(0.5);
            assert_eq!(mid[0], (m.from()[0] + m.to()[0]) * 0.5);
        }
    }

    /// 1 edge against 2: the single edge is halved.
    #[test]
    fn open_lines_by_the_vertex_rule() {
        let one = [Vec2::ZERO, Vec2::new(10.0, 0.0)];
        let two = [Vec2::ZERO, Vec2::new(5.0, 5.0), Vec2::new(10.0, 0.0)];
        let m = Morph::new(&one, &two, Rule::Vertices).unwrap();
        assert_eq!(
            m.from(),
            [Vec2::ZERO, Vec2::new(5.0, 0.0), Vec2::new(10.0, 0.0)]
        );
        let nine = regular(9, 1.0);
        let four = regular(4, 1.0);
        let m = Morph::new(&four, &nine, Rule::Vertices).unwrap();
        assert_eq!(m.from().len(), 9);
        assert_eq!(m.from()[8], four[3]);
    }
}
