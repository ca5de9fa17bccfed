//! Morph targets: a mesh's targets read and kept, blended at chosen
//! weights against positions worked out by hand, animated by a weights
//! channel through an animator onto the renderer's meshes (drawn and
//! picked where they went), and a golden image of a ball halfway to
//! its bulge.

#[path = "support/gltf.rs"]
mod gltf_writer;
mod support;

use gltf_writer::Writer;
use serde_json::{Value, json};
use support::Scene;
use zoetrope::glam::{Affine3A, UVec2, Vec3};
use zoetrope::model::{Animator, MeshPart, Model, Play};
use zoetrope::{Camera3d, Color};

fn close(a: Vec3, b: Vec3) -> bool {
    (a - b).abs().max_element() < 1e-5
}

/// A unit square in the xy plane (corners 0..3 counter-clockwise from
/// the origin) with three targets: the first lifts corner 2 by 1 along
/// +Z (and tips its normal), the second moves every corner 1 along +X,
/// the third lifts corner 3 by 1 along +Y. Default weights (0, 0.5, 0).
fn square() -> Writer {
    let mut w = Writer::new();
    #[rustfmt::skip]
    let pos = w.floats(&[
        0.0, 0.0, 0.0,  1.0, 0.0, 0.0,  1.0, 1.0, 0.0,  0.0, 1.0, 0.0,
    ], "VEC3");
    let normals = w.floats(&[0.0, 0.0, 1.0].repeat(4), "VEC3");
    let delta = |w: &mut Writer, d: [[f32; 3]; 4]| w.floats(d.as_flattened(), "VEC3");
    let lift = delta(&mut w, [[0.0; 3], [0.0; 3], [0.0, 0.0, 1.0], [0.0; 3]]);
    let tip = delta(&mut w, [[0.0; 3], [0.0; 3], [1.0, 0.0, 0.0], [0.0; 3]]);
    let slide = delta(&mut w, [[1.0, 0.0, 0.0]; 4]);
    let raise = delta(&mut w, [[0.0; 3], [0.0; 3], [0.0; 3], [0.0, 1.0, 0.0]]);
    let tris = w.indices(&[0, 1, 2, 0, 2, 3]);
    let targets: Vec<Value> = vec![
        json!({"POSITION": lift, "NORMAL": tip}),
        json!({"POSITION": slide}),
        json!({"POSITION": raise}),
    ];
    w.doc["meshes"] = json!([{"primitives": [{"attributes": {"POSITION": pos, "NORMAL": normals},
        "indices": tris, "targets": targets}], "weights": [0.0, 0.5, 0.0]}]);
    let node = w.node(json!({"name": "square", "mesh": 0}));
    w.root(node);
    w
}

/// Where each corner is at weights `w`, by hand: the base square, plus
/// each target's change times its weight.
fn by_hand(w: [f32; 3]) -> [Vec3; 4] {
    let base = [Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y];
    let mut out = base.map(|p| p + Vec3::X * w[1]);
    out[2].z += w[0];
    out[3].y += w[2];
    out
}

#[test]
fn three_targets_blend_at_chosen_weights() {
    let model = Model::from_bytes(&square().glb(), "square.glb", None).unwrap();
    let mesh = &model.meshes[0];
    assert_eq!(mesh.weights, [0.0, 0.5, 0.0]);
    let part = &mesh.parts[0];
    assert_eq!(part.targets.count, 3);
    assert_eq!(part.targets.positions.len(), 12);
    assert_eq!(part.targets.normals.len(), 12, "zeros for those without");
    assert!(part.targets.tangents.is_empty());
    // As read: at the default weights.
    for (got, want) in part.positions.iter().zip(by_hand([0.0, 0.5, 0.0])) {
        assert!(close(*got, want), "{got} for {want}");
    }
    for w in [
        [1.0, 0.0, 0.0],
        [0.5, 0.25, 1.0],
        [0.2, 1.0, -0.5],
        [0.0, 0.5, 0.0],
    ] {
        let m = part.morphed(&w, &mesh.weights);
        for (i, (got, want)) in m.positions.iter().zip(by_hand(w)).enumerate() {
            assert!(close(*got, want), "{w:?} corner {i}: {got} for {want}");
        }
    }
    // The tipped normal: (0, 0, 1) + 0.5 (1, 0, 0), made unit.
    let m = part.morphed(&[0.5, 0.0, 0.0], &mesh.weights);
    assert!(close(m.normals[2], Vec3::new(0.5, 0.0, 1.0).normalize()));
    assert_eq!(m.normals[0], Vec3::Z);
    assert_eq!(m.bounds.max, Vec3::new(1.0, 1.0, 0.5));
    // Fewer weights than targets: the rest at the file's.
    let m = part.morphed(&[1.0], &mesh.weights);
    assert!(close(m.positions[2], Vec3::new(1.5, 1.0, 1.0)));
}

/// A node's own weights (glTF `node.weights`) start its pose there, a
/// second node showing the same mesh without them at the mesh's; a node
/// with a weight too few is refused, naming the file and the node.
#[test]
fn a_nodes_own_weights_override_the_meshes() {
    let mut w = square();
    let other = w.node(json!({"name": "own", "mesh": 0, "weights": [1.0, 0.0, 0.25]}));
    w.root(other);
    let model = Model::from_bytes(&w.glb(), "two.glb", None).unwrap();
    assert_eq!(
        model.nodes[1].weights.as_deref(),
        Some(&[1.0, 0.0, 0.25][..])
    );
    let pose = zoetrope::model::Pose::rest(&model);
    assert_eq!(pose.weights(0), [0.0, 0.5, 0.0]);
    assert_eq!(pose.weights(1), [1.0, 0.0, 0.25]);
    // Posed, the node's part takes its own shape.
    let part = &model.meshes[0].parts[0];
    let m = part.morphed(pose.weights(1), &model.meshes[0].weights);
    for (got, want) in m.positions.iter().zip(by_hand([1.0, 0.0, 0.25])) {
        assert!(close(*got, want), "{got} for {want}");
    }
    let mut w = square();
    let short = w.node(json!({"name": "short", "mesh": 0, "weights": [1.0, 0.0]}));
    w.root(short);
    let err = Model::from_bytes(&w.glb(), "short.glb", None)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("short.glb") && err.contains("node 1 has 2 morph weights for a mesh of 3"),
        "{err}"
    );
}

/// A channel takes the third target from 0 to 1 over a second: tick 31
/// of an animator shows it halfway, on the renderer's mesh, which is
/// drawn and picked there.
#[test]
fn an_animated_morph_is_drawn_and_picked_where_it_went() {
    let mut w = square();
    let times = w.floats(&[0.0, 1.0], "SCALAR");
    let weights = w.floats(&[0.0, 0.0, 0.0, 0.0, 0.0, 1.0], "SCALAR");
    w.doc["animations"] = json!([{"name": "raise",
        "samplers": [{"input": times, "output": weights}],
        "channels": [{"sampler": 0, "target": {"node": 0, "path": "weights"}}]}]);
    let model = Model::from_bytes(&w.glb(), "raise.glb", None).unwrap();
    let mut s = Scene::new(Color::BLACK);
    let meshes = s.renderer.add_model(&model).unwrap();
    meshes
        .instantiate(&model, &mut s.file, "sq", Affine3A::IDENTITY)
        .unwrap();
    let mut a = Animator::new(&model, 60);
    a.play(0, Play::clip(0).once(), 0).unwrap();
    for _ in 0..31 {
        a.tick(&model);
    }
    a.pose()
        .apply(&model, &mut s.file, "sq", Affine3A::IDENTITY)
        .unwrap();
    // A ray at (0.25, 1.3): above the square until corner 3 rises.
    let (o, d) = (Vec3::new(0.25, 1.3, 5.0), Vec3::NEG_Z);
    assert_eq!(s.file.pick_ray(o, d, s.renderer.meshes()), None);
    s.renderer
        .pose_model(&model, &meshes, &s.file, "sq", a.pose())
        .unwrap();
    let id = meshes.parts[0][0];
    let p = &s.renderer.meshes().get(id).unwrap().positions;
    // Weights (0, 0, 0.5): the clip's, not the file's 0.5 for the
    // second target.
    for (got, want) in p.iter().zip(by_hand([0.0, 0.0, 0.5])) {
        assert!(close(*got, want), "{got} for {want}");
    }
    let (name, t) = s.file.pick_ray(o, d, s.renderer.meshes()).expect("hit");
    assert_eq!(name, "sq/square");
    assert!((t - 5.0).abs() < 1e-4);
}

/// A ball whose one target swells its upper half outwards by half its
/// radius, drawn at weight 0.5: wider above than below (the golden
/// image), and between the ball and the full swell.
#[test]
fn a_morph_in_between_golden() {
    let ball = MeshPart::sphere(1.0, 32);
    let mut w = Writer::new();
    let pos = w.floats(ball.positions.as_flattened_f32(), "VEC3");
    let normals = w.floats(ball.normals.as_flattened_f32(), "VEC3");
    let swell: Vec<Vec3> = ball
        .positions
        .iter()
        .map(|p| *p * 0.5 * p.y.max(0.0))
        .collect();
    let swell = w.floats(swell.as_flattened_f32(), "VEC3");
    let idx: Vec<u16> = ball.indices.iter().map(|&i| i as u16).collect();
    let tris = w.indices(&idx);
    let mat = w.material(json!({"pbrMetallicRoughness":
        {"baseColorFactor": [0.9, 0.5, 0.3, 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.6}}));
    w.doc["meshes"] = json!([{"primitives": [{"attributes": {"POSITION": pos, "NORMAL": normals},
        "indices": tris, "material": mat, "targets": [{"POSITION": swell}]}]}]);
    let node = w.node(json!({"name": "ball", "mesh": 0}));
    w.root(node);
    let model = Model::from_bytes(&w.glb(), "ball.glb", None).unwrap();
    let size = UVec2::new(96, 96);
    let shot = |weight: f32| {
        let mut s = Scene::new(Color::rgb(20, 24, 32));
        // The same picture with the feature and without: the morph is
        // what is looked at, not its shadow on itself.
        #[cfg(feature = "shadows")]
        {
            s.renderer.shadows_3d.enabled = false;
        }
        let meshes = s.renderer.add_model(&model).unwrap();
        meshes
            .instantiate(&model, &mut s.file, "b", Affine3A::IDENTITY)
            .unwrap();
        let mut pose = zoetrope::model::Pose::rest(&model);
        pose.weights_mut(0).unwrap()[0] = weight;
        s.renderer
            .pose_model(&model, &meshes, &s.file, "b", &pose)
            .unwrap();
        s.file.put(
            "sun",
            [zoetrope::Primitive::Light(zoetrope::Light::new(
                zoetrope::LightKind::Directional,
                3.0,
            ))],
        );
        let sun = zoetrope::glam::Quat::from_rotation_arc(
            Vec3::NEG_Z,
            Vec3::new(-0.4, -0.6, -1.0).normalize(),
        );
        s.file
            .set_transform("sun", Affine3A::from_quat(sun))
            .unwrap();
        s.renderer.camera_3d = Some(Camera3d::perspective(
            Vec3::new(0.0, 0.3, 4.5),
            Vec3::new(0.0, 0.1, 0.0),
            45f32.to_radians(),
        ));
        s.render(size)
    };
    let (none, half, full) = (shot(0.0), shot(0.5), shot(1.0));
    support::check("morph_ball_half", &half);
    // Width of the lit ball along a row: where it is not background.
    let width = |img: &image::RgbaImage, y: u32| {
        (0..size.x)
            .filter(|&x| img.get_pixel(x, y).0[..3] != [20, 24, 32])
            .count()
    };
    let upper = |img: &image::RgbaImage| width(img, 36);
    assert!(upper(&none) < upper(&half) && upper(&half) < upper(&full));
    assert!(upper(&half) > width(&half, 66), "wider above than below");
}

/// `as_flattened` for glam vectors: their floats end to end.
trait Flat {
    fn as_flattened_f32(&self) -> &[f32];
}

impl Flat for Vec<Vec3> {
    fn as_flattened_f32(&self) -> &[f32] {
        bytemuck::cast_slice(self)
    }
}
