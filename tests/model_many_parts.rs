//! Models of many parts: a mesh of many small primitives is read into as
//! few parts as its materials need (each part is a draw and buffers of
//! its own), so its cost follows its vertices; one past the primitive
//! budget is refused before its primitives are read.

#[path = "support/gltf.rs"]
mod gltf_writer;

use serde_json::json;
use zoetrope::glam::Vec3;
use zoetrope::model::{MAX_MODEL_PRIMITIVES, Model, ModelError};

/// One mesh of `count` cube primitives reading the same accessors, with
/// materials from `material(k)` (blended where the index is 2).
fn many(count: usize, material: impl Fn(usize) -> Option<usize>) -> Vec<u8> {
    let mut w = gltf_writer::Writer::new();
    for m in [
        json!({}),
        json!({"pbrMetallicRoughness": {"baseColorFactor": [1, 0, 0, 1]}}),
        json!({"alphaMode": "BLEND"}),
    ] {
        w.material(m);
    }
    let mesh = w.cube(0.5, None);
    let first = w.doc["meshes"][mesh]["primitives"][0].clone();
    let prims: Vec<_> = (0..count)
        .map(|k| {
            let mut p = first.clone();
            if let Some(m) = material(k) {
                p["material"] = json!(m);
            }
            p
        })
        .collect();
    w.doc["meshes"][mesh]["primitives"] = json!(prims);
    let node = w.node(json!({"mesh": mesh}));
    w.root(node);
    w.embedded()
}

#[test]
fn ten_thousand_primitives_of_one_material_are_one_part() {
    let model = Model::from_bytes(&many(10_000, |_| Some(0)), "many.gltf", None).unwrap();
    let parts = &model.meshes[0].parts;
    assert_eq!(parts.len(), 1);
    assert_eq!(parts[0].positions.len(), 240_000);
    assert_eq!(parts[0].indices.len(), 360_000);
    // The last cube's triangles index its own vertices.
    assert_eq!(parts[0].indices.iter().copied().max(), Some(239_999));
    let tail = &parts[0].indices[359_964..];
    assert!(tail.iter().all(|&i| i >= 239_976));
    assert_eq!(parts[0].bounds.min, Vec3::splat(-0.5));
    assert_eq!(parts[0].bounds.max, Vec3::splat(0.5));
}

#[test]
fn parts_merge_by_material_in_order_and_blended_ones_stay_apart() {
    // Materials 0, 1, 0, 1, 2, 2, none, 0.
    let order = [
        Some(0),
        Some(1),
        Some(0),
        Some(1),
        Some(2),
        Some(2),
        None,
        Some(0),
    ];
    let model = Model::from_bytes(&many(order.len(), |k| order[k]), "mixed.gltf", None).unwrap();
    let got: Vec<(Option<usize>, usize)> = model.meshes[0]
        .parts
        .iter()
        .map(|p| (p.material, p.positions.len() / 24))
        .collect();
    assert_eq!(
        got,
        [
            (Some(0), 3),
            (Some(1), 2),
            (Some(2), 1),
            (Some(2), 1),
            (None, 1)
        ]
    );
}

#[test]
fn past_the_primitive_budget_is_refused_by_count() {
    let err = Model::from_bytes(&many(MAX_MODEL_PRIMITIVES + 1, |_| None), "huge.gltf", None)
        .unwrap_err();
    let ModelError::Data { path, what } = &err else {
        panic!("{err}");
    };
    assert_eq!(path, "huge.gltf");
    assert!(
        what.contains(&format!("{} mesh primitives", MAX_MODEL_PRIMITIVES + 1)),
        "{what}"
    );
}
