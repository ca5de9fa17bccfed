//! The spatial index's queries a game calls, against brute force: the
//! nearest segment to a point in 2D and 3D, and rays through meshes whose
//! bounds the file learns late, forgets, or that follow a moving parent.

use proptest::prelude::*;
use zoetrope::glam::{Affine3A, Vec2, Vec3};
use zoetrope::mesh::{Aabb, MeshGeometry, MeshStore};
use zoetrope::model::MeshPart;
use zoetrope::{Color, DisplayFile, MeshId, Primitive};

fn cube_store() -> (MeshStore, MeshId, Aabb) {
    let cube = MeshPart::cube(0.5);
    let mut store = MeshStore::default();
    let id = store.add(MeshGeometry {
        positions: cube.positions.clone(),
        indices: cube.indices.clone(),
        bounds: cube.bounds,
    });
    (store, id, cube.bounds)
}

fn mesh(id: MeshId) -> Primitive {
    Primitive::Mesh {
        mesh: id,
        transform: Affine3A::IDENTITY,
        tint: Color::WHITE,
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn nearest_agrees_with_brute_force(
        discs in prop::collection::vec((-100.0f32..100.0, -100.0f32..100.0, 0.5f32..4.0, any::<bool>()), 1..60),
        probes in prop::collection::vec((-150.0f32..150.0, -150.0f32..150.0), 8),
    ) {
        let mut file = DisplayFile::new();
        for (i, &(x, y, r, shown)) in discs.iter().enumerate() {
            let name = format!("d{i}");
            file.put(&name, [Primitive::circle(Vec2::new(x, y), r, Color::WHITE)]);
            file.set_visibility(&name, shown).unwrap();
        }
        for (px, py) in probes {
            let p = Vec2::new(px, py);
            let want = discs
                .iter()
                .filter(|d| d.3)
                .map(|&(x, y, r, _)| {
                    // The disc's own bounds (a polygon's, a little inside
                    // the circle's).
                    let b = Primitive::circle(Vec2::new(x, y), r, Color::WHITE).bounds().unwrap();
                    (p - p.clamp(b.min, b.max)).length()
                })
                .fold(None, |b: Option<f32>, d| Some(b.map_or(d, |b| b.min(d))));
            let got = file.nearest(p);
            match (want, got) {
                (None, None) => {}
                (Some(w), Some((id, d))) => {
                    prop_assert!((w - d).abs() < 0.01, "nearest at {} against {}", d, w);
                    prop_assert!(file.row(id).unwrap().attributes.visible);
                }
                _ => prop_assert!(false, "{:?} against {:?}", got, want),
            }
        }
    }

    #[test]
    fn nearest_solid_agrees_with_brute_force(
        cubes in prop::collection::vec((-50.0f32..50.0, -50.0f32..50.0, -50.0f32..50.0, any::<bool>()), 1..60),
        probes in prop::collection::vec((-80.0f32..80.0, -80.0f32..80.0, -80.0f32..80.0), 8),
        learn_first in any::<bool>(),
    ) {
        let (_, id, bounds) = cube_store();
        let mut file = DisplayFile::new();
        if learn_first {
            file.set_mesh_bounds(id, bounds);
        }
        for (i, &(x, y, z, shown)) in cubes.iter().enumerate() {
            let name = format!("c{i}");
            file.put(&name, [mesh(id)]);
            file.set_transform(&name, Affine3A::from_translation(Vec3::new(x, y, z))).unwrap();
            file.set_visibility(&name, shown).unwrap();
        }
        if !learn_first {
            // Not known: not found.
            prop_assert_eq!(file.nearest_solid(Vec3::ZERO), None);
            file.set_mesh_bounds(id, bounds);
        }
        for (px, py, pz) in probes {
            let p = Vec3::new(px, py, pz);
            let want = cubes
                .iter()
                .filter(|c| c.3)
                .map(|&(x, y, z, _)| {
                    let c = Vec3::new(x, y, z);
                    (p - p.clamp(c - 0.5, c + 0.5)).length()
                })
                .fold(None, |b: Option<f32>, d| Some(b.map_or(d, |b| b.min(d))));
            let got = file.nearest_solid(p).map(|h| h.1);
            match (want, got) {
                (None, None) => {}
                (Some(w), Some(d)) => prop_assert!((w - d).abs() < 0.01, "nearest at {} against {}", d, w),
                _ => prop_assert!(false, "{:?} against {:?}", got, want),
            }
        }
    }
}

#[test]
fn rays_follow_learned_and_forgotten_bounds_and_moving_parents() {
    let (store, id, bounds) = cube_store();
    let mut file = DisplayFile::new();
    file.put("cart", []);
    file.put("crate", [mesh(id)]);
    file.set_parent("crate", Some("cart")).unwrap();
    let down = (Vec3::new(10.0, 10.0, 0.0), Vec3::NEG_Y);
    let hit = |file: &DisplayFile| {
        file.pick_ray(down.0, down.1, &store)
            .map(|h| h.0.to_owned())
    };
    // Not known yet: found by trying every mesh.
    file.set_transform(
        "cart",
        Affine3A::from_translation(Vec3::new(10.0, 0.0, 0.0)),
    )
    .unwrap();
    assert_eq!(hit(&file).as_deref(), Some("crate"));
    // Learned: through the index, and the parent's move carries it.
    file.set_mesh_bounds(id, bounds);
    assert_eq!(file.mesh_bounds(id), Some(bounds));
    assert_eq!(hit(&file).as_deref(), Some("crate"));
    file.set_transform(
        "cart",
        Affine3A::from_translation(Vec3::new(30.0, 0.0, 0.0)),
    )
    .unwrap();
    assert_eq!(hit(&file), None);
    let far = file.query_ray(Vec3::new(30.0, 10.0, 0.0), Vec3::NEG_Y, &store);
    assert_eq!(far.len(), 1);
    assert!((far[0].1 - 9.5).abs() < 1e-4);
    // Bounds too small for the mesh: the index trusts what it was told
    // (a game that reshapes a mesh tells the file again).
    let tiny = Aabb {
        min: Vec3::splat(-0.01),
        max: Vec3::splat(0.01),
    };
    file.set_mesh_bounds(id, tiny);
    let beside = (Vec3::new(30.4, 10.0, 0.4), Vec3::NEG_Y);
    assert_eq!(file.pick_ray(beside.0, beside.1, &store), None);
    file.forget_mesh_bounds(id);
    assert_eq!(file.mesh_bounds(id), None);
    assert_eq!(
        file.pick_ray(beside.0, beside.1, &store).map(|h| h.0),
        Some("crate")
    );
    // Hidden and deleted segments are not hit.
    file.set_visibility("cart", false).unwrap();
    assert_eq!(file.pick_ray(beside.0, beside.1, &store), None);
    file.set_visibility("cart", true).unwrap();
    file.set_mesh_bounds(id, bounds);
    // Replaced by a crate three units along: the index follows.
    let moved = Primitive::Mesh {
        mesh: id,
        transform: Affine3A::from_translation(Vec3::new(0.0, 0.0, 3.0)),
        tint: Color::WHITE,
    };
    file.replace_with("crate", [moved]).unwrap();
    assert_eq!(file.pick_ray(beside.0, beside.1, &store), None);
    let along = (Vec3::new(30.0, 10.0, 3.2), Vec3::NEG_Y);
    assert_eq!(
        file.pick_ray(along.0, along.1, &store).map(|h| h.0),
        Some("crate")
    );
    file.delete("crate").unwrap();
    assert!(file.query_ray(beside.0, beside.1, &store).is_empty());
    assert_eq!(file.nearest_solid(Vec3::ZERO), None);
}
