//! glTF animations: key frames read, sampled by each interpolation, set
//! on an instance's segments; and files whose animations lie refused
//! with an error naming the file and the channel.

#[path = "support/gltf.rs"]
mod gltf_writer;

use gltf_writer::Writer;
use serde_json::json;
use zoetrope::DisplayFile;
use zoetrope::glam::{Affine3A, Quat, Vec3};
use zoetrope::model::{
    Interpolation, MAX_ANIMATION_KEYS, Model, ModelError, ModelMeshes, Property,
};

fn close(a: Vec3, b: Vec3) -> bool {
    (a - b).abs().max_element() < 1e-4
}

/// Where a node's local transform at `time` takes the point `p`.
fn moved(model: &Model, animation: usize, node: usize, time: f32, p: Vec3) -> Vec3 {
    let pose = model.animations[animation].pose(model, time);
    let (_, t) = pose
        .iter()
        .find(|(i, _)| *i == node)
        .expect("the node moves");
    t.transform_point3(p)
}

/// The Khronos sample: a triangle turning once about +Z in a second,
/// keyed every quarter turn.
#[test]
fn the_public_animated_triangle_turns_a_full_circle() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/models/AnimatedTriangle.gltf"
    );
    let model = Model::load(path).unwrap();
    assert_eq!(model.animations.len(), 1);
    let a = &model.animations[0];
    assert_eq!(a.name, "animation0");
    assert_eq!(a.duration(), 1.0);
    let Property::Rotation(keys) = &a.channels[0].property else {
        panic!("a rotation channel");
    };
    assert_eq!(keys.interpolation, Interpolation::Linear);
    assert_eq!(keys.times, [0.0, 0.25, 0.5, 0.75, 1.0]);
    // +X turned by 45° a key's half, 90° at a key, 315° between the last
    // two keys (whose quaternions lie on opposite sides: the short way).
    let x = Vec3::X;
    let h = std::f32::consts::FRAC_1_SQRT_2;
    let cases = [
        (0.0, Vec3::X),
        (0.125, Vec3::new(h, h, 0.0)),
        (0.25, Vec3::Y),
        (0.5, -Vec3::X),
        (0.875, Vec3::new(h, -h, 0.0)),
        (-1.0, Vec3::X),
        (7.0, Vec3::X),
    ];
    for (t, want) in cases {
        let got = moved(&model, 0, 0, t, x);
        assert!(close(got, want), "at {t}s: {got} for {want}");
    }
    // On its instance's segment, after where the instance stands.
    let mut file = DisplayFile::new();
    let root = Affine3A::from_translation(Vec3::new(5.0, 0.0, 0.0));
    let names = ModelMeshes::default()
        .instantiate(&model, &mut file, "tri", root)
        .unwrap();
    assert_eq!(names, ["tri/node0"]);
    a.apply(&model, &mut file, "tri", root, 0.25).unwrap();
    let t = file.row("tri/node0").unwrap().attributes.transform;
    assert!(close(t.transform_point3(x), Vec3::new(5.0, 1.0, 0.0)));
}

/// A file with a parent (rotated 90° about +Y) and a child moved by
/// three channels: translation by steps, rotation linearly, scale by a
/// cubic spline. Returns the writer and the child's node index.
fn three_channels() -> (Writer, usize) {
    let mut w = Writer::new();
    let times = w.floats(&[0.0, 2.0], "SCALAR");
    let steps = w.floats(&[1.0, 0.0, 0.0, 3.0, 0.0, 0.0], "VEC3");
    let quarter = std::f32::consts::FRAC_1_SQRT_2;
    let turns = w.floats(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, quarter, quarter], "VEC4");
    // Per key: in-tangent, value, out-tangent. x leaves 1 at slope 2 and
    // arrives at 2 flat; y and z stay 1.
    #[rustfmt::skip]
    let spline = w.floats(&[
        0.0, 0.0, 0.0,  1.0, 1.0, 1.0,  2.0, 0.0, 0.0,
        0.0, 0.0, 0.0,  2.0, 1.0, 1.0,  0.0, 0.0, 0.0,
    ], "VEC3");
    let parent = w.node(json!({"name": "arm", "rotation": [0.0, quarter, 0.0, quarter]}));
    let child = w.node(json!({"name": "hand", "translation": [0.0, 5.0, 0.0]}));
    w.doc["nodes"][parent]["children"] = json!([child]);
    w.root(parent);
    w.doc["animations"] = json!([{
        "name": "wave",
        "samplers": [
            {"input": times, "output": steps, "interpolation": "STEP"},
            {"input": times, "output": turns},
            {"input": times, "output": spline, "interpolation": "CUBICSPLINE"},
        ],
        "channels": [
            {"sampler": 0, "target": {"node": child, "path": "translation"}},
            {"sampler": 1, "target": {"node": child, "path": "rotation"}},
            {"sampler": 2, "target": {"node": child, "path": "scale"}},
        ],
    }]);
    (w, child)
}

#[test]
fn each_interpolation_gives_its_in_betweens() {
    let (w, child) = three_channels();
    let model = Model::from_bytes(&w.glb(), "wave.glb", None).unwrap();
    let a = &model.animations[0];
    assert_eq!((a.name.as_str(), a.duration()), ("wave", 2.0));
    let pose = |t: f32| {
        let p = a.pose(&model, t);
        assert_eq!(p.len(), 1, "only the hand moves");
        let (s, r, tr) = p[0].1.to_scale_rotation_translation();
        (tr, r, s)
    };
    // Half way: the step holds the first key, the rotation is half of
    // 90° about +Z, and the spline's x is 1·h00 + (2·2s)·h10 + 2·h01 = 2
    // (tangents scaled by the 2-second interval), where straight would
    // give 1.5.
    let (t, r, s) = pose(1.0);
    assert!(close(t, Vec3::X), "{t}");
    let eighth = Quat::from_rotation_z(std::f32::consts::FRAC_PI_4);
    assert!(r.angle_between(eighth) < 1e-4, "{r}");
    assert!(close(s, Vec3::new(2.0, 1.0, 1.0)), "{s}");
    // A quarter of the way: the spline at s = 0.25.
    let (_, _, s) = pose(0.5);
    let x = 1.0 * 0.84375 + 4.0 * 0.140625 + 2.0 * 0.15625;
    assert!((s.x - x).abs() < 1e-4, "{s} for {x}");
    // The end: the last keys.
    let (t, _, s) = pose(2.0);
    assert!(close(t, 3.0 * Vec3::X) && close(s, Vec3::new(2.0, 1.0, 1.0)));
    // On segments: the hand keeps its parent, and its transform is its
    // local one (the parent's turn applies through the parent).
    let mut file = DisplayFile::new();
    ModelMeshes::default()
        .instantiate(&model, &mut file, "m", Affine3A::IDENTITY)
        .unwrap();
    a.apply(&model, &mut file, "m", Affine3A::IDENTITY, 2.0)
        .unwrap();
    let hand = file.row("m/hand").unwrap();
    assert_eq!(hand.parent, Some("m/arm"));
    let local = hand.attributes.transform;
    assert!(close(local.translation.into(), 3.0 * Vec3::X));
    assert_eq!(model.nodes[child].name, "hand");
}

/// The message of a refused file.
fn refused(w: &Writer) -> String {
    match Model::from_bytes(&w.glb(), "bad.glb", None) {
        Err(e @ (ModelError::Data { .. } | ModelError::Format { .. })) => e.to_string(),
        other => panic!("not refused as data or format: {other:?}"),
    }
}

#[test]
fn lying_animations_are_refused_naming_the_channel() {
    let edit = |f: &dyn Fn(&mut Writer)| {
        let (mut w, _) = three_channels();
        f(&mut w);
        refused(&w)
    };
    // Times going back.
    let msg = edit(&|w| {
        let back = w.floats(&[0.0, 2.0, 1.0], "SCALAR");
        let values = w.floats(&[0.0; 9], "VEC3");
        w.doc["animations"][0]["samplers"][0]["input"] = json!(back);
        w.doc["animations"][0]["samplers"][0]["output"] = json!(values);
    });
    assert!(
        msg.starts_with("bad.glb: animation 0 channel 0: key 2's time 1"),
        "{msg}"
    );
    // A time that is not a number.
    let msg = edit(&|w| {
        let nan = w.floats(&[0.0, f32::NAN], "SCALAR");
        w.doc["animations"][0]["samplers"][0]["input"] = json!(nan);
    });
    assert!(
        msg.contains("animation 0 channel 0: key 1's time NaN"),
        "{msg}"
    );
    // Fewer values than keys; a spline with one value a key.
    let msg = edit(&|w| {
        let one = w.floats(&[1.0, 0.0, 0.0], "VEC3");
        w.doc["animations"][0]["samplers"][0]["output"] = json!(one);
    });
    assert!(
        msg.contains("channel 0: 1 values for 2 keys (1 a key)"),
        "{msg}"
    );
    let msg = edit(&|w| {
        w.doc["animations"][0]["samplers"][0]["interpolation"] = json!("CUBICSPLINE");
    });
    assert!(
        msg.contains("channel 0: 2 values for 2 keys (3 a key)"),
        "{msg}"
    );
    // Rotations as three-vectors.
    let msg = edit(&|w| {
        let out = w.doc["animations"][0]["samplers"][0]["output"].clone();
        w.doc["animations"][0]["samplers"][1]["output"] = out;
    });
    assert!(msg.contains("channel 1: accessor"), "{msg}");
    // A value that is not finite.
    let msg = edit(&|w| {
        let inf = w.floats(&[1.0, 0.0, 0.0, f32::INFINITY, 0.0, 0.0], "VEC3");
        w.doc["animations"][0]["samplers"][0]["output"] = json!(inf);
    });
    assert!(msg.contains("channel 0: a value is not finite"), "{msg}");
    // Dangling indices, and names that are not glTF's: what the gltf
    // crate would unwrap.
    for (at, key, v, want) in [
        (
            "channels",
            "target",
            json!({"node": 99, "path": "scale"}),
            "channel 0: node 99 of 2",
        ),
        (
            "channels",
            "sampler",
            json!(7),
            "channels[0].sampler: Index out of bounds",
        ),
        (
            "samplers",
            "input",
            json!(1234),
            "samplers[0].input: Index out of bounds",
        ),
        (
            "channels",
            "target",
            json!({"node": 1, "path": "size"}),
            "channel 0: a path",
        ),
        (
            "samplers",
            "interpolation",
            json!("CUBIC"),
            "interpolation: Invalid value",
        ),
    ] {
        let msg = edit(&|w| w.doc["animations"][0][at][0][key] = v.clone());
        let prefix = "bad.glb: ";
        assert!(msg.starts_with(prefix), "{at} {key}: {msg}");
        assert!(msg.contains(want), "{at} {key}: {msg}");
    }
}

/// Any number of channels may read the same keys: four reading two
/// million each (times, and sparse values that cost the file nothing)
/// ask for more than a model may read, and the fourth is refused before
/// its keys are read.
#[test]
fn amplified_keys_are_refused_before_they_are_read() {
    let (mut w, _) = three_channels();
    let n = (1usize << 20) + 1;
    let times: Vec<f32> = (0..n).map(|i| i as f32).collect();
    let times = w.floats(&times, "SCALAR");
    let index = w.view(&0u32.to_le_bytes());
    let value = w.view(bytemuck::cast_slice(&[1.0f32, 1.0, 1.0]));
    let values = w.doc["accessors"].as_array().unwrap().len();
    w.doc["accessors"].as_array_mut().unwrap().push(json!({
        "componentType": 5126, "count": n, "type": "VEC3",
        "sparse": {"count": 1, "indices": {"bufferView": index, "componentType": 5125},
            "values": {"bufferView": value}}}));
    let sampler = json!({"input": times, "output": values});
    w.doc["animations"][0]["samplers"] = json!([sampler]);
    let channel = json!({"sampler": 0, "target": {"node": 1, "path": "translation"}});
    w.doc["animations"][0]["channels"] = json!([channel, channel, channel, channel]);
    let msg = refused(&w);
    assert!(
        msg.ends_with(&format!(
            "channel 3: the model's animations read more than {MAX_ANIMATION_KEYS} keys"
        )),
        "{msg}"
    );
    // Three of them are read.
    let channels = w.doc["animations"][0]["channels"].as_array_mut().unwrap();
    channels.pop();
    let model = Model::from_bytes(&w.glb(), "three.glb", None).unwrap();
    assert_eq!(model.animations[0].channels.len(), 3);
}
