//! Any bytes, as a .gltf or .glb file with no folder beside it, load to
//! a model or to an error naming the file — never a panic or a hang; a
//! model's animations sample at any time, an animator plays, blends and
//! cross-fades them (morph weights too) with its first node's root
//! motion taken out, its meshes morph by the pose, and its skins bend
//! them, without one.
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
            // Every clip on a layer of its own, the first cross-faded in
            // over its own blend space with the second, for a few ticks.
            let mut animator = zoetrope::model::Animator::new(&model, 60);
            animator.set_root_motion(&model, Some(0));
            let n = model.animations.len();
            for clip in 0..n.min(4) {
                let layer = if clip == 0 {
                    0
                } else {
                    animator.add_layer(zoetrope::model::Blend::Additive, None)
                };
                let _ = animator.play(layer, zoetrope::model::Play::clip(clip).ping_pong(), 3);
            }
            if n >= 2 {
                let space = zoetrope::model::BlendSpace::new(&[(0.0, 0), (1.0, 1)]).at(0.4);
                let _ = animator.play(0, space, 2);
            }
            for _ in 0..5 {
                animator.tick(&model);
            }
            let posed = animator.pose();
            for (i, node) in model.nodes.iter().enumerate() {
                if let Some(mesh) = node.mesh.and_then(|m| model.meshes.get(m)) {
                    for part in &mesh.parts {
                        let _ = part.morphed(posed.weights(i), &mesh.weights);
                    }
                }
            }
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
