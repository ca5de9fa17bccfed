//! Any bytes, as a .gltf or .glb file with no folder beside it, load to
//! a model or to an error naming the file — never a panic or a hang; a
//! model's animations sample at any time, and its skins bend its meshes,
//! without one.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    match zoetrope::model::Model::from_bytes(data, "fuzz.gltf", None) {
        Ok(model) => {
            let _ = model.bounds();
            // Sampled before, inside and after the keys.
            for a in &model.animations {
                for t in [-1.0, 0.3, a.duration() * 0.5, a.duration() + 1.0, f32::NAN] {
                    let _ = a.pose(&model, t);
                }
            }
            // Every part bent by every skin, the joints stood where the
            // first animation half way through puts them (or at rest).
            let pose = model
                .animations
                .first()
                .map(|a| a.pose(&model, a.duration() * 0.5))
                .unwrap_or_default();
            for skin in &model.skins {
                let matrices = skin.joint_matrices(Default::default(), |j| {
                    pose.iter().find(|(i, _)| *i == j).map(|(_, t)| *t)
                });
                for part in model.meshes.iter().flat_map(|m| &m.parts) {
                    let _ = part.skinned(&matrices);
                }
            }
        }
        Err(e) => assert!(e.to_string().starts_with("fuzz.gltf"), "{e}"),
    }
});
