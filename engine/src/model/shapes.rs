//! The usual primitive meshes, made in code: a cube, a ground plane, a
//! sphere, a cylinder and a capsule, each centred on the origin with +Y
//! up, unit normals, uvs and counter-clockwise triangles seen from
//! outside — what a first 3D scene is built of before it has art.

use std::f32::consts::{PI, TAU};

use glam::{Vec2, Vec3};

use super::MeshPart;
use crate::mesh::Aabb;

/// The fewest segments round a curved shape: fewer is not round.
const MIN_SEGMENTS: u32 = 3;
/// The most: 4,096 segments round already make a 16-million-triangle
/// sphere.
const MAX_SEGMENTS: u32 = 4096;

impl MeshPart {
    /// A cube from `-half` to `half` on each axis: four vertices a face
    /// with its normal, each face showing the whole texture upright, 12
    /// triangles.
    pub fn cube(half: f32) -> MeshPart {
        let mut part = MeshPart::default();
        // Each face: its normal, and the axes across (u) and up (v) it.
        let faces = [
            (Vec3::X, Vec3::NEG_Z, Vec3::Y),
            (Vec3::NEG_X, Vec3::Z, Vec3::Y),
            (Vec3::Y, Vec3::X, Vec3::NEG_Z),
            (Vec3::NEG_Y, Vec3::X, Vec3::Z),
            (Vec3::Z, Vec3::X, Vec3::Y),
            (Vec3::NEG_Z, Vec3::NEG_X, Vec3::Y),
        ];
        for (n, u, v) in faces {
            let first = part.positions.len() as u32;
            for (a, b) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                part.positions.push((n + u * a + v * b) * half);
                part.normals.push(n);
                part.uvs.push(Vec2::new((a + 1.0) * 0.5, (1.0 - b) * 0.5));
            }
            part.indices.extend([0, 1, 2, 0, 2, 3].map(|i| first + i));
        }
        part.bounds = Aabb::of(&part.positions);
        part
    }

    /// A flat rectangle `width` (along x) by `depth` (along z) in the
    /// ground plane, facing +Y: two triangles, the texture once across it
    /// (u along +x, v along +z).
    ///
    /// ```
    /// use zoetrope::glam::Vec3;
    /// use zoetrope::model::MeshPart;
    ///
    /// let ground = MeshPart::plane(20.0, 10.0);
    /// assert_eq!(ground.indices.len(), 6);
    /// assert_eq!(ground.bounds.max, Vec3::new(10.0, 0.0, 5.0));
    /// assert!(ground.normals.iter().all(|&n| n == Vec3::Y));
    /// ```
    pub fn plane(width: f32, depth: f32) -> MeshPart {
        let h = Vec2::new(width, depth) * 0.5;
        let mut part = MeshPart {
            positions: vec![
                Vec3::new(-h.x, 0.0, -h.y),
                Vec3::new(-h.x, 0.0, h.y),
                Vec3::new(h.x, 0.0, h.y),
                Vec3::new(h.x, 0.0, -h.y),
            ],
            normals: vec![Vec3::Y; 4],
            uvs: vec![Vec2::ZERO, Vec2::Y, Vec2::ONE, Vec2::X],
            indices: vec![0, 1, 2, 0, 2, 3],
            ..MeshPart::default()
        };
        part.bounds = Aabb::of(&part.positions);
        part
    }

    /// A sphere of `radius` cut into `segments` slices round its axis
    /// and half as many rings from pole to pole (`segments` held to
    /// 3..=4096): smooth normals, u round and v down.
    pub fn sphere(radius: f32, segments: u32) -> MeshPart {
        let segments = segments.clamp(MIN_SEGMENTS, MAX_SEGMENTS);
        let rings = (segments / 2).max(2);
        let profile: Vec<(Vec2, Vec2)> = (0..=rings)
            .map(|i| {
                let a = PI * i as f32 / rings as f32;
                let n = Vec2::new(a.sin(), a.cos());
                (n * radius, n)
            })
            .collect();
        lathe(&profile, segments)
    }

    /// An upright cylinder of `radius` and `height` with flat caps,
    /// `segments` round (3..=4096); smooth sides, sharp rims.
    pub fn cylinder(radius: f32, height: f32, segments: u32) -> MeshPart {
        let h = height * 0.5;
        // The rims appear twice, with the cap's and the side's normals.
        let profile = [
            (Vec2::new(0.0, h), Vec2::Y),
            (Vec2::new(radius, h), Vec2::Y),
            (Vec2::new(radius, h), Vec2::X),
            (Vec2::new(radius, -h), Vec2::X),
            (Vec2::new(radius, -h), Vec2::NEG_Y),
            (Vec2::new(0.0, -h), Vec2::NEG_Y),
        ];
        lathe(&profile, segments.clamp(MIN_SEGMENTS, MAX_SEGMENTS))
    }

    /// An upright capsule: a cylinder of `radius` whose ends are
    /// half-spheres, `height` tall in all (at least `2 * radius`),
    /// `segments` round (3..=4096): the shape characters collide as.
    pub fn capsule(radius: f32, height: f32, segments: u32) -> MeshPart {
        let segments = segments.clamp(MIN_SEGMENTS, MAX_SEGMENTS);
        let half_body = (height * 0.5 - radius).max(0.0);
        let quarter = (segments / 4).max(1);
        let mut profile = Vec::new();
        for (centre, from) in [(half_body, 0), (-half_body, quarter)] {
            for i in from..=from + quarter {
                let a = 0.5 * PI * i as f32 / quarter as f32;
                let n = Vec2::new(a.sin(), a.cos());
                profile.push((n * radius + Vec2::new(0.0, centre), n));
            }
        }
        lathe(&profile, segments)
    }
}

/// Turns `profile` — (radius, height) points from top to bottom, each
/// with its normal in that plane — round the Y axis in `segments` steps,
/// joining each point to the next with a band of quads. The seam's
/// vertices are doubled, so u runs 0 to 1 round it.
fn lathe(profile: &[(Vec2, Vec2)], segments: u32) -> MeshPart {
    let mut part = MeshPart::default();
    let last = profile.len().saturating_sub(1).max(1) as f32;
    // A pole made by sin(π) is a hair off the axis: put it on it, so its
    // band is known to end in a point.
    let scale = profile
        .iter()
        .map(|(p, _)| p.abs().max_element())
        .fold(0.0, f32::max);
    let profile: Vec<(Vec2, Vec2)> = profile
        .iter()
        .map(|&(p, n)| {
            if p.x.abs() <= scale * 1e-6 {
                (Vec2::new(0.0, p.y), Vec2::new(0.0, n.y.signum()))
            } else {
                (p, n)
            }
        })
        .collect();
    for (row, &(p, n)) in profile.iter().enumerate() {
        for s in 0..=segments {
            let a = TAU * s as f32 / segments as f32;
            // From +z towards +x: counter-clockwise seen from above.
            let (sin, cos) = a.sin_cos();
            part.positions.push(Vec3::new(p.x * sin, p.y, p.x * cos));
            part.normals
                .push(Vec3::new(n.x * sin, n.y, n.x * cos).normalize_or(Vec3::Y));
            part.uvs
                .push(Vec2::new(s as f32 / segments as f32, row as f32 / last));
        }
    }
    let width = segments + 1;
    for row in 0..profile.len().saturating_sub(1) as u32 {
        let (top, bottom) = (&profile[row as usize].0, &profile[row as usize + 1].0);
        // A band between two points of one place (a rim's two normals)
        // has no area.
        if top == bottom {
            continue;
        }
        for s in 0..segments {
            let a = row * width + s;
            let b = a + width;
            // Wound counter-clockwise seen from outside; a band's
            // triangles at a pole with no area are left out.
            if top.x != 0.0 {
                part.indices.extend([a, b, a + 1]);
            }
            if bottom.x != 0.0 {
                part.indices.extend([a + 1, b, b + 1]);
            }
        }
    }
    part.bounds = Aabb::of(&part.positions);
    part
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every triangle of a closed shape faces outwards: its normal by
    /// winding points away from the axis (or the centre), as the
    /// vertex normals do.
    fn faces_out(part: &MeshPart) {
        assert!(!part.indices.is_empty());
        for t in part.indices.chunks_exact(3) {
            let [a, b, c] = [0, 1, 2].map(|i| part.positions[t[i] as usize]);
            let wound = (b - a).cross(c - a);
            let normal: Vec3 = t.iter().map(|&i| part.normals[i as usize]).sum();
            assert!(wound.length() > 0.0, "a triangle with no area");
            assert!(wound.dot(normal) > 0.0, "a triangle faces in: {a} {b} {c}");
        }
    }

    #[test]
    fn shapes_are_closed_and_face_out() {
        for part in [
            MeshPart::cube(0.5),
            MeshPart::sphere(1.0, 16),
            MeshPart::cylinder(0.5, 2.0, 12),
            MeshPart::capsule(0.5, 2.0, 12),
        ] {
            faces_out(&part);
        }
        faces_out(&MeshPart::plane(1.0, 1.0));
    }

    /// Sizes as asked: a sphere's points all at its radius, a
    /// cylinder's and a capsule's bounds their radius and height.
    #[test]
    fn shapes_have_their_sizes() {
        let s = MeshPart::sphere(2.0, 24);
        assert!(s.positions.iter().all(|p| (p.length() - 2.0).abs() < 1e-5));
        let close = |a: Vec3, b: Vec3| (a - b).length() < 1e-5;
        let c = MeshPart::cylinder(0.5, 3.0, 32);
        assert!(
            close(c.bounds.max, Vec3::new(0.5, 1.5, 0.5)),
            "{:?}",
            c.bounds
        );
        let k = MeshPart::capsule(0.5, 3.0, 32);
        assert!(
            close(k.bounds.min, Vec3::new(-0.5, -1.5, -0.5)),
            "{:?}",
            k.bounds
        );
        // Its middle is a cylinder: points at mid-height lie on the radius.
        assert!(
            k.positions
                .iter()
                .filter(|p| p.y.abs() < 1.0)
                .all(|p| (Vec2::new(p.x, p.z).length() - 0.5).abs() < 1e-5)
        );
        // Held to 3..=4096 segments.
        assert_eq!(MeshPart::sphere(1.0, 0).positions.len(), 3 * 4);
    }
}
