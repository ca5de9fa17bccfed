//! Drawing primitives: what a display file holds.
//!
//! Every primitive is in the local space of its segment; the segment's
//! transformation places it in the world. Sprites and text carry a 2D affine
//! of their own that maps a unit square (a sprite) or a unit glyph cell
//! (text) into that local space, so any transform — including the shears a
//! GKS segment transformation allows — composes exactly, and
//! [`Primitive::transformed`] loses nothing.

use glam::{Affine2, Affine3A, Mat2, Vec2};

mod light;
mod shapes;

pub use light::{Light, LightKind};

/// An 8-bit-per-channel RGBA colour, sRGB-encoded as artists pick colours.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub struct Color {
    /// Red.
    pub r: u8,
    /// Green.
    pub g: u8,
    /// Blue.
    pub b: u8,
    /// Alpha: 0 transparent, 255 opaque.
    pub a: u8,
}

impl Color {
    /// Opaque white; as a sprite tint it leaves texels unchanged.
    pub const WHITE: Color = Color::rgb(255, 255, 255);
    /// Opaque black.
    pub const BLACK: Color = Color::rgb(0, 0, 0);
    /// Fully transparent black.
    pub const TRANSPARENT: Color = Color::rgba(0, 0, 0, 0);

    /// An opaque colour.
    pub const fn rgb(r: u8, g: u8, b: u8) -> Color {
        Color { r, g, b, a: 255 }
    }

    /// A colour with alpha.
    pub const fn rgba(r: u8, g: u8, b: u8, a: u8) -> Color {
        Color { r, g, b, a }
    }

    /// The colour as `[r, g, b, a]`.
    pub const fn to_array(self) -> [u8; 4] {
        [self.r, self.g, self.b, self.a]
    }

    /// The colour in linear light, RGBA from 0 to 1: its stored (sRGB)
    /// channels decoded, alpha as it is. What 3D materials and lights
    /// take.
    pub fn to_linear(self) -> glam::Vec4 {
        let decode = |v: u8| {
            let e = f32::from(v) / 255.0;
            if e <= 0.04045 {
                e / 12.92
            } else {
                ((e + 0.055) / 1.055).powf(2.4)
            }
        };
        glam::Vec4::new(
            decode(self.r),
            decode(self.g),
            decode(self.b),
            f32::from(self.a) / 255.0,
        )
    }

    /// Channel-wise product (as tints combine): white is the identity.
    pub fn modulate(self, other: Color) -> Color {
        let m = |a: u8, b: u8| ((u16::from(a) * u16::from(b) + 127) / 255) as u8;
        Color::rgba(
            m(self.r, other.r),
            m(self.g, other.g),
            m(self.b, other.b),
            m(self.a, other.a),
        )
    }

    /// The colour a fraction `t` of the way to `other` (0: self, 1: other),
    /// per channel in the stored (sRGB) values.
    pub fn lerp(self, other: Color, t: f32) -> Color {
        let l = |a: u8, b: u8| {
            (f32::from(a) + (f32::from(b) - f32::from(a)) * t.clamp(0.0, 1.0)).round() as u8
        };
        Color::rgba(
            l(self.r, other.r),
            l(self.g, other.g),
            l(self.b, other.b),
            l(self.a, other.a),
        )
    }
}

/// A handle to an image (a texture or an atlas region) registered with the
/// renderer. The display file only stores the handle.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Default)]
pub struct ImageId(pub u32);

/// A handle to a mesh registered with the renderer (glTF models).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Default)]
pub struct MeshId(pub u32);

/// A textured quad: an image, or one cel of a sprite sheet.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sprite {
    /// The image drawn.
    pub image: ImageId,
    /// Which cel of the image's sheet (0 for a single image).
    pub cel: u32,
    /// Maps the unit square `[0, 1]²` (texture `u`, `v`; `v` down) to local
    /// space. Built by [`Sprite::new`] and its builder methods.
    pub transform: Affine2,
    /// Multiplies every texel; [`Color::WHITE`] draws the image as it is.
    pub tint: Color,
}

impl Sprite {
    /// A sprite of `size` with its top-left corner at `pos`, untinted.
    pub fn new(image: ImageId, pos: Vec2, size: Vec2) -> Sprite {
        Sprite::ex(
            image,
            SpriteParams {
                pos,
                size,
                ..Default::default()
            },
        )
    }

    /// A sprite with every option (see [`SpriteParams`]).
    pub fn ex(image: ImageId, p: SpriteParams) -> Sprite {
        let flip = Vec2::new(
            if p.flip_x { -1.0 } else { 1.0 },
            if p.flip_y { -1.0 } else { 1.0 },
        );
        // Unit square -> centred and flipped -> sized -> about the pivot
        // -> rotated -> placed.
        let local = Affine2::from_translation(p.pos + p.pivot * p.size)
            * Affine2::from_angle(p.rotation)
            * Affine2::from_scale(p.size * p.scale)
            * Affine2::from_translation(Vec2::splat(0.5) - p.pivot)
            * Affine2::from_scale(flip)
            * Affine2::from_translation(Vec2::splat(-0.5));
        Sprite {
            image,
            cel: p.cel,
            transform: local,
            tint: p.tint,
        }
    }

    /// The four corners in local space: top-left, top-right, bottom-right,
    /// bottom-left of the image.
    pub fn corners(&self) -> [Vec2; 4] {
        let t = &self.transform;
        [
            t.transform_point2(Vec2::new(0.0, 0.0)),
            t.transform_point2(Vec2::new(1.0, 0.0)),
            t.transform_point2(Vec2::new(1.0, 1.0)),
            t.transform_point2(Vec2::new(0.0, 1.0)),
        ]
    }
}

/// Options for [`Sprite::ex`], in the `..Default::default()` style.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpriteParams {
    /// Top-left corner of the unrotated, unscaled sprite.
    pub pos: Vec2,
    /// Size in local units.
    pub size: Vec2,
    /// Cel index in the image's sheet.
    pub cel: u32,
    /// Point rotated and scaled about, as a fraction of the size:
    /// `(0, 0)` top-left, `(0.5, 0.5)` centre.
    pub pivot: Vec2,
    /// Rotation in radians, counter-clockwise in a y-up space.
    pub rotation: f32,
    /// Scale about the pivot.
    pub scale: Vec2,
    /// Mirror left-right (a west-facing cel drawn from an east-facing one).
    pub flip_x: bool,
    /// Mirror top-bottom.
    pub flip_y: bool,
    /// Colour multiplied into every texel.
    pub tint: Color,
}

impl Default for SpriteParams {
    fn default() -> Self {
        SpriteParams {
            pos: Vec2::ZERO,
            size: Vec2::ONE,
            cel: 0,
            pivot: Vec2::ZERO,
            rotation: 0.0,
            scale: Vec2::ONE,
            flip_x: false,
            flip_y: false,
            tint: Color::WHITE,
        }
    }
}

/// A line of text in the bitmap font the engine ships.
#[derive(Clone, Debug, PartialEq)]
pub struct Text {
    /// The characters drawn; characters the font lacks draw as a box.
    pub string: String,
    /// Maps glyph-cell space (one unit per character cell, `y` down) to
    /// local space.
    pub transform: Affine2,
    /// Colour of the glyphs.
    pub color: Color,
}

impl Text {
    /// Text with its top-left corner at `pos`, glyph cells `height` units
    /// tall and as wide.
    pub fn new(string: impl Into<String>, pos: Vec2, height: f32, color: Color) -> Text {
        Text {
            string: string.into(),
            transform: Affine2::from_scale_angle_translation(Vec2::splat(height), 0.0, pos),
            color,
        }
    }

    /// The corners of the text's box in local space, in the order of
    /// [`Sprite::corners`]. Multi-line strings are as wide as their longest line.
    pub fn corners(&self) -> [Vec2; 4] {
        let cols = self
            .string
            .lines()
            .map(|l| l.chars().count())
            .max()
            .unwrap_or(0) as f32;
        let rows = self.string.lines().count().max(1) as f32;
        let t = &self.transform;
        [
            t.transform_point2(Vec2::new(0.0, 0.0)),
            t.transform_point2(Vec2::new(cols, 0.0)),
            t.transform_point2(Vec2::new(cols, rows)),
            t.transform_point2(Vec2::new(0.0, rows)),
        ]
    }
}

/// One drawing command of the display file.
#[derive(Clone, Debug, PartialEq)]
pub enum Primitive {
    /// Connected line segments through `points`, `width` units wide.
    Polyline {
        /// The vertices, in order.
        points: Vec<Vec2>,
        /// Line width in local units.
        width: f32,
        /// Line colour.
        color: Color,
        /// Joins and caps.
        style: LineStyle,
    },
    /// A filled polygon, convex or concave, with holes. The even-odd rule
    /// decides what is inside, for drawing and picking alike: a point is
    /// inside when a ray from it crosses the outline and the holes an odd
    /// number of times, so a self-intersecting star has a hollow centre
    /// and a hole inside the outline cuts it out.
    Polygon {
        /// The outline's vertices, in order; the last joins the first.
        points: Vec<Vec2>,
        /// Further rings, each closed like the outline: holes where they
        /// lie inside it.
        holes: Vec<Vec<Vec2>>,
        /// Fill colour.
        color: Color,
    },
    /// A textured quad.
    Sprite(Sprite),
    /// A line of text.
    Text(Text),
    /// A 3D mesh; the renderer supplies its geometry.
    Mesh {
        /// The mesh drawn.
        mesh: MeshId,
        /// Model transform into the segment's local space.
        transform: Affine3A,
        /// Colour multiplied into the mesh's own.
        tint: Color,
    },
    /// A light for 3D meshes, at the segment's origin shining down its
    /// −Z: a segment like any other, so it moves, hides and follows its
    /// parent.
    Light(Light),
}

impl Primitive {
    /// A polyline with mitred joins and square caps ([`LineStyle`]'s
    /// default).
    pub fn polyline(points: impl Into<Vec<Vec2>>, width: f32, color: Color) -> Primitive {
        Primitive::polyline_ex(points, width, color, LineStyle::default())
    }

    /// A polyline with the joins and caps of `style`.
    pub fn polyline_ex(
        points: impl Into<Vec<Vec2>>,
        width: f32,
        color: Color,
        style: LineStyle,
    ) -> Primitive {
        Primitive::Polyline {
            points: points.into(),
            width,
            color,
            style,
        }
    }

    /// A filled polygon.
    pub fn polygon(points: impl Into<Vec<Vec2>>, color: Color) -> Primitive {
        Primitive::polygon_with_holes(points, Vec::new(), color)
    }

    /// A filled polygon with holes (see [`Primitive::Polygon`]).
    pub fn polygon_with_holes(
        outline: impl Into<Vec<Vec2>>,
        holes: Vec<Vec<Vec2>>,
        color: Color,
    ) -> Primitive {
        Primitive::Polygon {
            points: outline.into(),
            holes,
            color,
        }
    }

    /// A line of text with its top-left corner at `pos`, `height` units
    /// tall (see [`Text`]).
    pub fn text(string: impl Into<String>, pos: Vec2, height: f32, color: Color) -> Primitive {
        Primitive::Text(Text::new(string, pos, height, color))
    }

    /// A filled axis-aligned rectangle: top-left corner `pos`, `size`.
    pub fn rect(pos: Vec2, size: Vec2, color: Color) -> Primitive {
        Primitive::polygon(
            vec![
                pos,
                Vec2::new(pos.x + size.x, pos.y),
                pos + size,
                Vec2::new(pos.x, pos.y + size.y),
            ],
            color,
        )
    }

    /// The primitive with `t` applied to its geometry (GKS INSERT SEGMENT).
    /// 2D primitives use the x/y part of `t`.
    pub fn transformed(&self, t: &Affine3A) -> Primitive {
        let t2 = to_affine2(t);
        match self {
            Primitive::Polyline {
                points,
                width,
                color,
                style,
            } => Primitive::Polyline {
                points: points.iter().map(|p| t2.transform_point2(*p)).collect(),
                width: width * t2.matrix2.determinant().abs().sqrt(),
                color: *color,
                style: *style,
            },
            Primitive::Polygon {
                points,
                holes,
                color,
            } => {
                let map = |ring: &[Vec2]| ring.iter().map(|p| t2.transform_point2(*p)).collect();
                Primitive::Polygon {
                    points: map(points),
                    holes: holes.iter().map(|h| map(h)).collect(),
                    color: *color,
                }
            }
            Primitive::Sprite(s) => Primitive::Sprite(Sprite {
                transform: t2 * s.transform,
                ..*s
            }),
            Primitive::Text(x) => Primitive::Text(Text {
                string: x.string.clone(),
                transform: t2 * x.transform,
                color: x.color,
            }),
            Primitive::Mesh {
                mesh,
                transform,
                tint,
            } => Primitive::Mesh {
                mesh: *mesh,
                transform: *t * *transform,
                tint: *tint,
            },
            Primitive::Light(l) => Primitive::Light(*l),
        }
    }

    /// Axis-aligned bounds in local space, or `None` for a primitive with
    /// no area on the 2D plane (an empty polyline, a mesh).
    pub fn bounds(&self) -> Option<Rect> {
        match self {
            Primitive::Polyline { points, width, .. } => {
                Rect::enclosing(points.iter().copied()).map(|r| r.grow(width * 0.5))
            }
            Primitive::Polygon { points, holes, .. } => {
                Rect::enclosing(points.iter().chain(holes.iter().flatten()).copied())
            }
            Primitive::Sprite(s) => Rect::enclosing(s.corners()),
            Primitive::Text(t) => Rect::enclosing(t.corners()),
            Primitive::Mesh { .. } | Primitive::Light(_) => None,
        }
    }

    /// True when local point `p` is on the primitive.
    pub fn contains(&self, p: Vec2) -> bool {
        match self {
            Primitive::Polyline { points, width, .. } => {
                let r = (width * 0.5).max(0.5);
                match points.as_slice() {
                    [] => false,
                    [only] => only.distance_squared(p) <= r * r,
                    _ => points
                        .windows(2)
                        .any(|w| distance_to_segment(p, w[0], w[1]) <= r),
                }
            }
            Primitive::Polygon { points, holes, .. } => {
                // Even-odd across every ring: crossings add up.
                holes.iter().fold(point_in_polygon(p, points), |inside, h| {
                    inside != point_in_polygon(p, h)
                })
            }
            Primitive::Sprite(s) => point_in_polygon(p, &s.corners()),
            Primitive::Text(t) => point_in_polygon(p, &t.corners()),
            Primitive::Mesh { .. } | Primitive::Light(_) => false,
        }
    }
}

/// How a polyline's segments meet and end.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct LineStyle {
    /// Where two segments meet.
    pub join: LineJoin,
    /// Both ends.
    pub cap: LineCap,
}

/// Where two segments of a polyline meet (as in SVG).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum LineJoin {
    /// A sharp corner; one sharper than a miter of four line widths (SVG's
    /// default limit) is bevelled instead.
    #[default]
    Miter,
    /// A rounded corner.
    Round,
    /// The corner cut off straight.
    Bevel,
}

/// How a polyline ends (as in SVG).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum LineCap {
    /// Ends exactly at the end points.
    Butt,
    /// Extends half the width past the end points.
    #[default]
    Square,
    /// A half circle around each end point.
    Round,
}

/// An axis-aligned rectangle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rect {
    /// Smallest corner.
    pub min: Vec2,
    /// Largest corner.
    pub max: Vec2,
}

impl Rect {
    /// The smallest rectangle holding every point, `None` when there are none.
    pub fn enclosing(points: impl IntoIterator<Item = Vec2>) -> Option<Rect> {
        let mut it = points.into_iter();
        let first = it.next()?;
        Some(it.fold(
            Rect {
                min: first,
                max: first,
            },
            |r, p| Rect {
                min: r.min.min(p),
                max: r.max.max(p),
            },
        ))
    }

    /// Both rectangles' area.
    pub fn union(self, other: Rect) -> Rect {
        Rect {
            min: self.min.min(other.min),
            max: self.max.max(other.max),
        }
    }

    /// The rectangle grown by `d` on every side.
    pub fn grow(self, d: f32) -> Rect {
        Rect {
            min: self.min - Vec2::splat(d),
            max: self.max + Vec2::splat(d),
        }
    }

    /// True when both corners are finite numbers (a rectangle the spatial
    /// index can place).
    pub fn is_finite(&self) -> bool {
        self.min.is_finite() && self.max.is_finite()
    }

    /// True when the rectangles overlap or touch.
    pub fn meets(&self, other: &Rect) -> bool {
        self.min.cmple(other.max).all() && self.max.cmpge(other.min).all()
    }

    /// True when `p` is inside or on the edge.
    pub fn contains(&self, p: Vec2) -> bool {
        p.cmpge(self.min).all() && p.cmple(self.max).all()
    }

    /// Bounds of this rectangle after `t`.
    pub fn transformed(&self, t: &Affine2) -> Rect {
        let c = [
            self.min,
            Vec2::new(self.max.x, self.min.y),
            self.max,
            Vec2::new(self.min.x, self.max.y),
        ];
        Rect::enclosing(c.map(|p| t.transform_point2(p))).unwrap_or(*self)
    }
}

/// The x/y part of a 3D affine, as the 2D affine that 2D primitives use.
pub fn to_affine2(t: &Affine3A) -> Affine2 {
    Affine2 {
        matrix2: Mat2::from_cols(t.matrix3.x_axis.truncate(), t.matrix3.y_axis.truncate()),
        translation: t.translation.truncate(),
    }
}

/// A 2D affine as the 3D affine segments hold (z untouched).
pub fn to_affine3(t: &Affine2) -> Affine3A {
    Affine3A::from_cols(
        t.matrix2.x_axis.extend(0.0).into(),
        t.matrix2.y_axis.extend(0.0).into(),
        glam::Vec3A::Z,
        t.translation.extend(0.0).into(),
    )
}

fn distance_to_segment(p: Vec2, a: Vec2, b: Vec2) -> f32 {
    let ab = b - a;
    let len2 = ab.length_squared();
    let t = if len2 > 0.0 {
        ((p - a).dot(ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    p.distance(a + ab * t)
}

/// Even-odd rule point-in-polygon, right for concave polygons too.
fn point_in_polygon(p: Vec2, points: &[Vec2]) -> bool {
    let mut inside = false;
    let mut j = points.len().wrapping_sub(1);
    for (i, a) in points.iter().enumerate() {
        let b = points[j];
        if (a.y > p.y) != (b.y > p.y) {
            let x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
            if p.x < x {
                inside = !inside;
            }
        }
        j = i;
    }
    inside
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f32::consts::FRAC_PI_2;

    fn close(a: Vec2, b: Vec2) -> bool {
        a.distance(b) < 1e-4
    }

    /// A plain sprite covers pos..pos+size.
    #[test]
    fn sprite_corners() {
        let s = Sprite::new(ImageId(0), Vec2::new(10.0, 20.0), Vec2::new(4.0, 2.0));
        let c = s.corners();
        assert!(close(c[0], Vec2::new(10.0, 20.0)));
        assert!(close(c[2], Vec2::new(14.0, 22.0)));
    }

    /// Rotation turns about the pivot; flip_x swaps left and right texels.
    #[test]
    fn sprite_pivot_rotation_and_flip() {
        let s = Sprite::ex(
            ImageId(0),
            SpriteParams {
                pos: Vec2::ZERO,
                size: Vec2::new(2.0, 2.0),
                pivot: Vec2::splat(0.5),
                rotation: FRAC_PI_2,
                ..Default::default()
            },
        );
        // Texel (0,0) starts at (0,0); a quarter turn about (1,1) takes it to (2,0).
        assert!(close(s.corners()[0], Vec2::new(2.0, 0.0)));
        let f = Sprite::ex(
            ImageId(0),
            SpriteParams {
                size: Vec2::new(2.0, 1.0),
                flip_x: true,
                ..Default::default()
            },
        );
        assert!(close(f.corners()[0], Vec2::new(2.0, 0.0)));
        assert!(close(f.corners()[1], Vec2::new(0.0, 0.0)));
    }

    /// Concave polygons: the notch of an L is outside.
    #[test]
    fn concave_polygon_contains() {
        let l = Primitive::polygon(
            vec![
                Vec2::new(0.0, 0.0),
                Vec2::new(2.0, 0.0),
                Vec2::new(2.0, 1.0),
                Vec2::new(1.0, 1.0),
                Vec2::new(1.0, 2.0),
                Vec2::new(0.0, 2.0),
            ],
            Color::WHITE,
        );
        assert!(l.contains(Vec2::new(0.5, 1.5)));
        assert!(l.contains(Vec2::new(1.5, 0.5)));
        assert!(!l.contains(Vec2::new(1.5, 1.5)));
    }

    /// Polylines are hit within half their width.
    #[test]
    fn polyline_contains() {
        let l = Primitive::polyline(vec![Vec2::ZERO, Vec2::new(10.0, 0.0)], 4.0, Color::WHITE);
        assert!(l.contains(Vec2::new(5.0, 1.9)));
        assert!(!l.contains(Vec2::new(5.0, 2.1)));
        assert!(!l.contains(Vec2::new(12.5, 0.0)));
    }

    /// Transforming moves points, composes sprite transforms and scales width.
    #[test]
    fn transformed_primitives() {
        let t = Affine3A::from_scale_rotation_translation(
            glam::Vec3::new(2.0, 2.0, 1.0),
            glam::Quat::IDENTITY,
            glam::Vec3::new(1.0, 0.0, 0.0),
        );
        let l = Primitive::polyline(vec![Vec2::ONE], 3.0, Color::WHITE).transformed(&t);
        assert_eq!(
            l,
            Primitive::polyline(vec![Vec2::new(3.0, 2.0)], 6.0, Color::WHITE)
        );
        let s = Primitive::Sprite(Sprite::new(ImageId(1), Vec2::ZERO, Vec2::ONE)).transformed(&t);
        assert_eq!(
            s.bounds(),
            Some(Rect {
                min: Vec2::new(1.0, 0.0),
                max: Vec2::new(3.0, 2.0)
            })
        );
    }

    /// Text bounds follow the longest line and the line count.
    #[test]
    fn text_bounds() {
        let t = Primitive::Text(Text::new(
            "ab\nwxyz",
            Vec2::new(1.0, 1.0),
            8.0,
            Color::BLACK,
        ));
        assert_eq!(
            t.bounds(),
            Some(Rect {
                min: Vec2::new(1.0, 1.0),
                max: Vec2::new(33.0, 17.0)
            })
        );
    }
}
