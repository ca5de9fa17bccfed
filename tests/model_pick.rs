//! `DisplayFile::pick_ray` against brute force: for random meshes placed
//! by random segment transforms and seen by random cameras, the segment
//! it returns is the one whose world-space triangle a ray through the
//! pixel hits first.

use proptest::prelude::*;
use zoetrope::Camera3d;
use zoetrope::glam::{Affine3A, Quat, UVec2, Vec2, Vec3};
use zoetrope::mesh::{Aabb, MeshGeometry, MeshStore};
use zoetrope::{Color, DisplayFile, Primitive};

const SIZE: UVec2 = UVec2::new(64, 48);

/// Möller–Trumbore, written again here in world space.
fn hit(o: Vec3, d: Vec3, [a, b, c]: [Vec3; 3]) -> Option<f32> {
    let (e1, e2) = (b - a, c - a);
    let p = d.cross(e2);
    let det = e1.dot(p);
    if det.abs() < 1e-12 {
        return None;
    }
    let s = o - a;
    let u = s.dot(p) / det;
    let q = s.cross(e1);
    let v = d.dot(q) / det;
    let t = e2.dot(q) / det;
    (u >= 0.0 && v >= 0.0 && u + v <= 1.0 && t >= 0.0).then_some(t)
}

fn vec3() -> impl Strategy<Value = Vec3> {
    (-1.0f32..1.0, -1.0f32..1.0, -1.0f32..1.0).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

fn mesh() -> impl Strategy<Value = Vec<[Vec3; 3]>> {
    prop::collection::vec([vec3(), vec3(), vec3()], 1..6)
}

fn placement() -> impl Strategy<Value = Affine3A> {
    (vec3(), vec3(), 0.3f32..2.0, -3.0f32..3.0).prop_map(|(at, axis, scale, angle)| {
        let q = Quat::from_axis_angle(axis.try_normalize().unwrap_or(Vec3::Y), angle);
        Affine3A::from_scale_rotation_translation(Vec3::splat(scale), q, at * 2.0)
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]
    #[test]
    fn pick_agrees_with_brute_force(
        meshes in prop::collection::vec((mesh(), placement()), 1..5),
        eye in (0.0f32..std::f32::consts::TAU, -1.2f32..1.2, 3.0f32..8.0),
        pixels in prop::collection::vec((0.0f32..64.0, 0.0f32..48.0), 16),
        ortho in any::<bool>(),
        indexed in any::<bool>(),
        moves in prop::collection::vec((0usize..5, placement()), 0..4),
    ) {
        let mut store = MeshStore::default();
        let mut file = DisplayFile::new();
        let mut world: Vec<(String, Vec<[Vec3; 3]>)> = Vec::new();
        for (k, (tris, t)) in meshes.iter().enumerate() {
            let positions: Vec<Vec3> = tris.iter().flatten().copied().collect();
            let id = store.add(MeshGeometry {
                indices: (0..positions.len() as u32).collect(),
                bounds: Aabb::of(&positions),
                positions,
            });
            let name = format!("m{k}");
            file.put(&name, [Primitive::Mesh { mesh: id, transform: Affine3A::IDENTITY, tint: Color::WHITE }]);
            file.set_transform(&name, *t).unwrap();
            world.push((name, tris.to_vec()));
        }
        // Through the spatial index, or with every mesh tried (bounds
        // unknown to the file); then moved, so the index's upkeep counts.
        if indexed {
            file.learn_meshes(&store);
        }
        let mut placed: Vec<Affine3A> = meshes.iter().map(|m| m.1).collect();
        for (k, t) in moves {
            if k < placed.len() {
                placed[k] = t;
                file.set_transform(&world[k].0, t).unwrap();
            }
        }
        for (k, (_, tris)) in world.iter_mut().enumerate() {
            let t = placed[k];
            for tri in tris.iter_mut() {
                *tri = tri.map(|p| t.transform_point3(p));
            }
        }
        let e = Vec3::new(eye.0.cos() * eye.2, eye.1 * eye.2 * 0.5, eye.0.sin() * eye.2);
        let camera = if ortho {
            Camera3d::orthographic(e, Vec3::ZERO, 2.5)
        } else {
            Camera3d::perspective(e, Vec3::ZERO, 0.9)
        };
        for (px, py) in pixels {
            let (o, d) = camera.ray(Vec2::new(px, py), SIZE);
            let mut hits: Vec<(f32, &str)> = world
                .iter()
                .flat_map(|(name, tris)| tris.iter().filter_map(|t| hit(o, d, *t)).map(move |t| (t, name.as_str())))
                .collect();
            hits.sort_by(|a, b| a.0.total_cmp(&b.0));
            let got = file.pick_ray(o, d, &store);
            // Every segment the ray hits, nearest first, agrees too.
            let all = file.query_ray(o, d, &store);
            for (name, tris) in &world {
                let first = tris.iter().filter_map(|t| hit(o, d, *t)).fold(None, |b: Option<f32>, t| Some(b.map_or(t, |b| b.min(t))));
                let found = all.iter().find(|h| file.name(h.0) == Some(name.as_str()));
                if let (Some(t), Some(&(_, gt))) = (first, found) {
                    prop_assert!((t - gt).abs() < 1e-3 * t.max(1.0), "query_ray distance {} against {}", gt, t);
                }
                prop_assert!(found.is_none() || first.is_some() || tris.iter().any(|tri| {
                    let n = (tri[1] - tri[0]).cross(tri[2] - tri[0]);
                    hit(o + n.any_orthonormal_vector() * 1e-3, d, *tri).is_some()
                }), "query_ray lists {} that the ray misses", name);
            }
            prop_assert!(all.windows(2).all(|w| w[0].1 <= w[1].1), "query_ray out of order");
            if let Some((g, gt)) = got {
                prop_assert_eq!(all.first().map(|h| (file.name(h.0).unwrap(), h.1)), Some((g, gt)));
            }
            match (hits.first(), got) {
                (None, None) => {}
                (Some(&(t, name)), Some((g, gt))) => {
                    prop_assert!((t - gt).abs() < 1e-3 * t.max(1.0), "distance {} against {}", gt, t);
                    // Two meshes hit at the same distance may go either way.
                    let tie = hits.iter().any(|h| h.1 != name && (h.0 - t).abs() < 1e-3 * t.max(1.0));
                    prop_assert!(g == name || tie, "picked {} where {} is first", g, name);
                }
                // A ray grazing an edge may count on one side only.
                (Some(&(t, _)), None) | (None, Some((_, t))) => {
                    let grazing = world.iter().flat_map(|(_, tris)| tris).any(|tri| {
                        let n = (tri[1] - tri[0]).cross(tri[2] - tri[0]);
                        hit(o + n.any_orthonormal_vector() * 1e-3, d, *tri).is_some() != hit(o, d, *tri).is_some()
                    });
                    prop_assert!(grazing, "one found a hit at {} and the other none", t);
                }
            }
        }
    }
}
