//! glTF skins: joints and weights read, a mesh bent by its joints'
//! segments (positions worked out by hand, picked and drawn where they
//! went), and files whose skins lie refused naming the file and the skin.

#[path = "support/gltf.rs"]
mod gltf_writer;
mod support;

use gltf_writer::Writer;
use serde_json::json;
use support::Scene;
use zoetrope::Camera3d;
use zoetrope::Color;
use zoetrope::glam::{Affine3A, UVec2, Vec3, Vec4};
use zoetrope::model::{Model, ModelError};

fn close(a: Vec3, b: Vec3) -> bool {
    (a - b).abs().max_element() < 1e-5
}

use gltf_writer::{accessor, arm};

fn load(w: &Writer) -> Result<Model, ModelError> {
    Model::from_bytes(&w.glb(), "arm.glb", None)
}

#[test]
fn joints_weights_and_binds_are_read() {
    let model = load(&arm()).unwrap();
    assert_eq!(model.skins.len(), 1);
    let skin = &model.skins[0];
    assert_eq!(
        (skin.name.as_str(), skin.joints.as_slice()),
        ("arm", &[0, 1][..])
    );
    assert_eq!(
        skin.inverse_binds[1].translation,
        Vec3::new(0.0, -1.0, 0.0).into()
    );
    assert_eq!(model.nodes[2].skin, Some(0));
    assert_eq!(model.nodes[0].skin, None);
    let part = &model.meshes[0].parts[0];
    assert_eq!(part.joints[2], [0, 1, 0, 0]);
    assert_eq!(part.weights[2], Vec4::new(0.5, 0.5, 0.0, 0.0));
    assert_eq!(part.weights[4], Vec4::new(1.0, 0.0, 0.0, 0.0));
}

/// The elbow turned a quarter about +Z: the top row swings to x = -1,
/// the middle row goes half way (linear blend skinning), the bottom row
/// stays; all in the body segment's space, which the renderer then
/// places (10 along +X, then the instance's 5 along +Z).
#[test]
fn a_bent_elbow_moves_the_mesh_where_it_is_drawn_and_picked() {
    let model = load(&arm()).unwrap();
    let mut s = Scene::new(Color::BLACK);
    let meshes = s.renderer.add_model(&model).unwrap();
    let root = Affine3A::from_translation(Vec3::new(0.0, 0.0, 5.0));
    meshes
        .instantiate(&model, &mut s.file, "arm", root)
        .unwrap();
    let turn = Affine3A::from_translation(Vec3::Y)
        * Affine3A::from_rotation_z(std::f32::consts::FRAC_PI_2);
    s.file.set_transform("arm/elbow", turn).unwrap();
    let id = meshes.parts[0][0];
    let before = s.renderer.meshes().get(id).unwrap().positions.clone();
    assert_eq!(before[4], Vec3::new(-0.5, 2.0, 0.0), "unposed: as bound");
    // A ray down -Z through where the bent forearm goes (x = -0.75,
    // y = 1, in the world) meets nothing before posing.
    let (o, d) = (Vec3::new(-0.75, 1.0, 10.0), Vec3::NEG_Z);
    assert_eq!(s.file.pick_ray(o, d, s.renderer.meshes()), None);

    s.renderer
        .pose_skins(&model, &meshes, &s.file, "arm")
        .unwrap();
    let p = &s.renderer.meshes().get(id).unwrap().positions;
    let body = |x: f32, y: f32| Vec3::new(x - 10.0, y, 0.0);
    let want = [
        body(-0.5, 0.0),
        body(0.5, 0.0),
        // Half of (-0.5, 1) and half of it turned about the elbow, (0, 0.5).
        body(-0.25, 0.75),
        body(0.25, 1.25),
        body(-1.0, 0.5),
        body(-1.0, 1.5),
    ];
    for (i, (got, want)) in p.iter().zip(want).enumerate() {
        assert!(close(*got, want), "vertex {i}: {got} for {want}");
    }
    let (name, t) = s
        .file
        .pick_ray(o, d, s.renderer.meshes())
        .expect("the forearm is hit");
    assert_eq!(name, "arm/body");
    assert!((t - 5.0).abs() < 1e-4, "{t}");

    // Drawn there: looking down -Z from in front of the arm, the bent tip
    // is lit to the left of the elbow, where the straight arm is not.
    let size = UVec2::new(64, 64);
    s.renderer.camera_3d = Some(Camera3d::perspective(
        Vec3::new(0.0, 1.0, 12.0),
        Vec3::new(0.0, 1.0, 5.0),
        40f32.to_radians(),
    ));
    let img = s.render(size);
    let clip = s.renderer.camera_3d.unwrap().clip_from_world(size);
    let at = |x: f32, y: f32| {
        let c = clip * Vec3::new(x, y, 5.0).extend(1.0);
        let ndc = c.truncate() / c.w;
        let px = ((ndc.x + 1.0) * 0.5 * size.x as f32) as u32;
        let py = ((1.0 - ndc.y) * 0.5 * size.y as f32) as u32;
        *img.get_pixel(px, py)
    };
    assert!(
        at(-0.75, 1.0)[0] > 128,
        "the bent forearm is drawn: {:?}",
        at(-0.75, 1.0)
    );
    assert_eq!(
        at(0.0, 1.9)[0],
        0,
        "where the straight forearm was is clear"
    );
    assert!(at(0.0, 0.25)[0] > 128, "the upper arm stays");
}

/// The Khronos SimpleSkin sample: a strip two units tall whose upper
/// joint (at y = 1) swings about +Z, keyed every half second; a vertex
/// at height y is bound y/2 to that joint and the rest to the lower one,
/// whose bind it never leaves. One second in, the swing is a quarter
/// turn: every vertex goes to the blend of where it was and where the
/// quarter turn about (0, 1) takes it.
#[test]
fn the_public_simple_skin_bends_with_its_animation() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/models/SimpleSkin.gltf");
    let model = Model::load(path).unwrap();
    assert_eq!(model.skins[0].joints, [1, 2]);
    assert_eq!(model.nodes[0].skin, Some(0));
    let mut s = Scene::new(Color::BLACK);
    let meshes = s.renderer.add_model(&model).unwrap();
    meshes
        .instantiate(&model, &mut s.file, "skin", Affine3A::IDENTITY)
        .unwrap();
    model.animations[0]
        .apply(&model, &mut s.file, "skin", Affine3A::IDENTITY, 1.0)
        .unwrap();
    s.renderer
        .pose_skins(&model, &meshes, &s.file, "skin")
        .unwrap();
    let bind = &model.meshes[0].parts[0].positions;
    let bent = &s
        .renderer
        .meshes()
        .get(meshes.parts[0][0])
        .unwrap()
        .positions;
    assert_eq!(bind.len(), bent.len());
    for (v, got) in bind.iter().zip(bent) {
        let turned = Vec3::new(1.0 - v.y, 1.0 + v.x, v.z);
        let w = v.y / 2.0;
        let want = *v * (1.0 - w) + turned * w;
        assert!(close(*got, want), "{v} went to {got}, not {want}");
    }
    // The top row went all the way: (±0.5, 2) to (-1, 1.5) and (-1, 0.5).
    assert!(bent.iter().any(|p| close(*p, Vec3::new(-1.0, 1.5, 0.0))));
    assert!(bent.iter().any(|p| close(*p, Vec3::new(-1.0, 0.5, 0.0))));
}

/// The arm as `edit` leaves it, loaded: the error it is refused with.
fn refused(edit: impl FnOnce(&mut Writer)) -> String {
    let mut w = arm();
    edit(&mut w);
    load(&w).expect_err("refused").to_string()
}

/// Points the arm's attribute `name` at accessor `acc`.
fn set_attribute(w: &mut Writer, name: &str, acc: usize) {
    w.doc["meshes"][0]["primitives"][0]["attributes"][name] = json!(acc);
}

#[test]
fn lying_skins_are_refused_naming_the_file_and_skin() {
    // A vertex bound to a third joint of two.
    let e = refused(|w| {
        let joints: [[u8; 4]; 6] = [[2, 0, 0, 0]; 6];
        let view = w.view(bytemuck::cast_slice(&joints));
        let bad = accessor(
            w,
            json!({"bufferView": view, "componentType": 5121, "count": 6, "type": "VEC4"}),
        );
        set_attribute(w, "JOINTS_0", bad);
    });
    assert!(
        e.contains("arm.glb") && e.contains("bound to joint 2, but skin 0 has 2"),
        "{e}"
    );

    // A joint that is no node.
    let e = refused(|w| w.doc["skins"][0]["joints"] = json!([0, 9]));
    assert!(
        e.contains("arm.glb") && e.contains("skins[0].joints[1]"),
        "{e}"
    );

    // Fewer inverse bind matrices than joints.
    let e = refused(|w| {
        let one = w.floats(&zoetrope::glam::Mat4::IDENTITY.to_cols_array(), "MAT4");
        w.doc["skins"][0]["inverseBindMatrices"] = json!(one);
    });
    assert!(
        e.contains("skin 0: 1 inverse bind matrices for 2 joints"),
        "{e}"
    );

    // A matrix that is not finite.
    let e = refused(|w| {
        let mut m = [0.0f32; 32];
        m[0] = f32::NAN;
        let nan = w.floats(&m, "MAT4");
        w.doc["skins"][0]["inverseBindMatrices"] = json!(nan);
    });
    assert!(
        e.contains("skin 0: an inverse bind matrix is not finite"),
        "{e}"
    );

    // Joints given as floats.
    let e = refused(|w| {
        let f = w.floats(&[0.0; 24], "VEC4");
        set_attribute(w, "JOINTS_0", f);
    });
    assert!(
        e.contains("arm.glb") && e.contains("not what the attribute needs"),
        "{e}"
    );

    // Weights shorter than the positions.
    let e = refused(|w| {
        let f = w.floats(&[1.0; 8], "VEC4");
        set_attribute(w, "WEIGHTS_0", f);
    });
    assert!(e.contains("WEIGHTS_0 has 2 elements, POSITION 6"), "{e}");

    // A skin of no joints, and a node naming a skin past the list.
    assert!(refused(|w| w.doc["skins"][0]["joints"] = json!([])).contains("arm.glb"));
    assert!(refused(|w| w.doc["nodes"][2]["skin"] = json!(3)).contains("arm.glb"));

    // A million joints in a file of three nodes: as many nodes named
    // again and again, or past the last; no cap of its own, and nothing
    // allocated for them before they are found out.
    let e = refused(|w| w.doc["skins"][0]["joints"] = json!(vec![0; 1_000_000]));
    assert!(e.ends_with("skin 0 names node 0 twice"), "{e}");
    let million: Vec<usize> = (0..1_000_000).collect();
    let e = refused(|w| w.doc["skins"][0]["joints"] = json!(million));
    assert!(e.len() < 400, "a line, not a list: {} bytes", e.len());
    assert!(
        e.contains("skins[0].joints[3]: Index out of bounds") && e.ends_with("and 999993 more"),
        "{e}"
    );
}

/// No joint cap: 10,000 joints, a hundred chains of a hundred from one
/// root, each bound by its own vertex, load and bend; the tip of every
/// chain follows its whole chain.
#[test]
fn ten_thousand_joints_load_and_bend() {
    let (chains, long) = (100usize, 100usize);
    let n = chains * long;
    let mut w = Writer::new();
    // Joint c * long + k is k steps up chain c, which stands at x = c.
    let place = |c: usize, k: usize| Vec3::new(c as f32, k as f32 * 0.01, 0.0);
    let mut pos = Vec::new();
    let mut joints: Vec<[u16; 4]> = Vec::new();
    for c in 0..chains {
        for k in 0..long {
            pos.extend(place(c, k).to_array());
            joints.push([(c * long + k) as u16, 0, 0, 0]);
        }
    }
    let pos = w.floats(&pos, "VEC3");
    let view = w.view(bytemuck::cast_slice(&joints));
    let joints = accessor(
        &mut w,
        json!({"bufferView": view, "componentType": 5123, "count": n, "type": "VEC4"}),
    );
    let weights = w.floats(&[1.0, 0.0, 0.0, 0.0].repeat(n), "VEC4");
    // Normals given, so the vertices stay shared (one a joint).
    let normals = w.floats(&[0.0, 0.0, 1.0].repeat(n), "VEC3");
    let idx: Vec<u16> = (0..n as u16 - 2).flat_map(|i| [i, i + 1, i + 2]).collect();
    let tris = w.indices(&idx);
    let mesh = w.mesh(
        json!({"POSITION": pos, "NORMAL": normals, "JOINTS_0": joints, "WEIGHTS_0": weights}),
        Some(tris),
        None,
    );
    // Binds that undo each joint's place.
    let ibm: Vec<f32> = (0..n)
        .flat_map(|j| {
            let p = place(j / long, j % long);
            Mat4Cols::of(Affine3A::from_translation(-p))
        })
        .collect();
    let ibm = w.floats(&ibm, "MAT4");
    let first = w.doc["nodes"].as_array().unwrap().len();
    let root = first + n;
    for c in 0..chains {
        for k in 0..long {
            let at = if k == 0 {
                place(c, 0)
            } else {
                Vec3::new(0.0, 0.01, 0.0)
            };
            let mut node = json!({"name": format!("j{c}_{k}"), "translation": at.to_array()});
            if k + 1 < long {
                node["children"] = json!([first + c * long + k + 1]);
            }
            w.node(node);
        }
    }
    let heads: Vec<usize> = (0..chains).map(|c| first + c * long).collect();
    w.node(json!({"name": "root", "children": heads}));
    let body = w.node(json!({"name": "body", "mesh": mesh, "skin": 0}));
    w.doc["skins"] =
        json!([{"joints": (first..first + n).collect::<Vec<_>>(), "inverseBindMatrices": ibm}]);
    w.root(root);
    w.root(body);
    let model = Model::from_bytes(&w.glb(), "forest.glb", None).unwrap();
    assert_eq!(model.skins[0].joints.len(), n);
    // Every joint turned a hair about +Z: each chain curls; its tip
    // goes where walking the chain's turns takes it.
    let turn = Affine3A::from_rotation_z(0.02);
    let mut world = vec![Affine3A::IDENTITY; n];
    for c in 0..chains {
        let mut at = Affine3A::from_translation(place(c, 0)) * turn;
        world[c * long] = at;
        for k in 1..long {
            at = at * Affine3A::from_translation(Vec3::new(0.0, 0.01, 0.0)) * turn;
            world[c * long + k] = at;
        }
    }
    let m = model.skins[0].joint_matrices(Affine3A::IDENTITY, |j| world.get(j - first).copied());
    let bent = model.meshes[0].parts[0].skinned(&m);
    for c in [0, 37, 99] {
        let tip = c * long + long - 1;
        let want: Vec3 = world[tip].translation.into();
        assert!(
            close(bent.positions[tip], want),
            "chain {c}: {} for {want}",
            bent.positions[tip]
        );
        assert!(bent.positions[tip].x < c as f32 - 0.3, "curled");
    }
}

/// A matrix as glTF writes it: sixteen floats, column by column.
struct Mat4Cols;

impl Mat4Cols {
    fn of(a: Affine3A) -> [f32; 16] {
        zoetrope::glam::Mat4::from(a).to_cols_array()
    }
}

/// Weights that are negative, not numbers or nothing at all bend
/// nothing: those vertices stay where they were bound.
#[test]
fn vertices_without_weight_stay_put() {
    let mut w = arm();
    #[rustfmt::skip]
    let weights = w.floats(&[
        0.0, 0.0, 0.0, 0.0,  -1.0, 0.0, 0.0, 0.0,
        f32::NAN, 0.0, 0.0, 0.0,  0.0, 0.0, 0.0, 0.0,
        0.0, 0.0, 0.0, 0.0,  f32::INFINITY, 0.0, 0.0, 0.0,
    ], "VEC4");
    set_attribute(&mut w, "WEIGHTS_0", weights);
    let model = load(&w).unwrap();
    let part = &model.meshes[0].parts[0];
    assert!(
        part.weights.iter().all(|w| *w == Vec4::ZERO),
        "{:?}",
        part.weights
    );
    let bent = part.skinned(&[Affine3A::from_translation(Vec3::X); 2]);
    assert_eq!(bent.positions, part.positions);
}

/// A new shape must have as many vertices as the old, for a mesh that
/// is registered; otherwise the error says which and why, and the mesh
/// keeps its shape.
#[test]
fn reshaping_checks_the_mesh_and_its_size() {
    let model = load(&arm()).unwrap();
    let mut s = Scene::new(Color::BLACK);
    let meshes = s.renderer.add_model(&model).unwrap();
    let id = meshes.parts[0][0];
    let part = &model.meshes[0].parts[0];
    let mut short = part.clone();
    short.positions.truncate(3);
    let e = s.renderer.reshape_mesh(id, &short).unwrap_err().to_string();
    assert_eq!(
        e,
        format!(
            "mesh {} cannot be reshaped: it has 6 vertices, the new shape 3",
            id.0
        )
    );
    assert_eq!(
        s.renderer.meshes().get(id).unwrap().positions,
        part.positions
    );
    let e = s
        .renderer
        .reshape_mesh(zoetrope::MeshId(99), part)
        .unwrap_err()
        .to_string();
    assert_eq!(e, "mesh 99 cannot be reshaped: no such mesh is registered");
    // The same count: taken, its bounds made from its positions (the
    // part's own, left as they were, are not trusted).
    let mut moved = part.clone();
    for p in &mut moved.positions {
        *p += Vec3::Z;
    }
    s.renderer.reshape_mesh(id, &moved).unwrap();
    let g = s.renderer.meshes().get(id).unwrap();
    let bounds = zoetrope::mesh::Aabb::of(&moved.positions);
    assert_ne!(bounds, part.bounds);
    assert_eq!((g.positions.clone(), g.bounds), (moved.positions, bounds));
}

/// Eight influences: the arm's middle row bound through both sets, the
/// shoulder by JOINTS_0 and the elbow by JOINTS_1 (weights 3 and 1,
/// made 0.75 and 0.25 across the two sets), blends the two joints'
/// matrices as four influences would.
#[test]
fn eight_influences_blend_across_both_sets() {
    let mut w = arm();
    let set = |w: &mut Writer, data: &[[u8; 4]; 6]| {
        let view = w.view(bytemuck::cast_slice(data));
        accessor(
            w,
            json!({"bufferView": view, "componentType": 5121, "count": 6, "type": "VEC4"}),
        )
    };
    let first = [
        [0, 0, 0, 0],
        [0, 0, 0, 0],
        [0, 0, 0, 0],
        [0, 0, 0, 0],
        [1, 0, 0, 0],
        [1, 0, 0, 0],
    ];
    let more = [
        [0, 0, 0, 0],
        [0, 0, 0, 0],
        [1, 0, 0, 0],
        [1, 0, 0, 0],
        [0, 0, 0, 0],
        [0, 0, 0, 0],
    ];
    let (j0, j1) = (set(&mut w, &first), set(&mut w, &more));
    #[rustfmt::skip]
    let w0 = w.floats(&[
        1.0, 0.0, 0.0, 0.0,  1.0, 0.0, 0.0, 0.0,
        3.0, 0.0, 0.0, 0.0,  3.0, 0.0, 0.0, 0.0,
        1.0, 0.0, 0.0, 0.0,  1.0, 0.0, 0.0, 0.0,
    ], "VEC4");
    #[rustfmt::skip]
    let w1 = w.floats(&[
        0.0, 0.0, 0.0, 0.0,  0.0, 0.0, 0.0, 0.0,
        1.0, 0.0, 0.0, 0.0,  1.0, 0.0, 0.0, 0.0,
        0.0, 0.0, 0.0, 0.0,  0.0, 0.0, 0.0, 0.0,
    ], "VEC4");
    set_attribute(&mut w, "JOINTS_0", j0);
    set_attribute(&mut w, "WEIGHTS_0", w0);
    set_attribute(&mut w, "JOINTS_1", j1);
    set_attribute(&mut w, "WEIGHTS_1", w1);
    let model = load(&w).unwrap();
    let part = &model.meshes[0].parts[0];
    assert_eq!(part.weights[2], Vec4::new(0.75, 0.0, 0.0, 0.0));
    assert_eq!(
        (part.joints1[2], part.weights1[2]),
        ([1, 0, 0, 0], Vec4::new(0.25, 0.0, 0.0, 0.0))
    );
    // The elbow a quarter turn about +Z at (0, 1): the middle row's
    // vertex (-0.5, 1) is 0.75 of itself and 0.25 of (0, 0.5).
    let turn = Affine3A::from_translation(Vec3::Y)
        * Affine3A::from_rotation_z(std::f32::consts::FRAC_PI_2);
    let world = [Affine3A::IDENTITY, turn];
    let m = model.skins[0].joint_matrices(Affine3A::IDENTITY, |j| world.get(j).copied());
    let bent = part.skinned(&m);
    let want = Vec3::new(-0.5, 1.0, 0.0) * 0.75 + Vec3::new(0.0, 0.5, 0.0) * 0.25;
    assert!(
        close(bent.positions[2], want),
        "{} for {want}",
        bent.positions[2]
    );
    assert!(close(bent.positions[4], Vec3::new(-1.0, 0.5, 0.0)));
    // A second set naming a joint the skin lacks is refused.
    let bad = [
        [0, 0, 0, 0],
        [0, 0, 0, 0],
        [7, 0, 0, 0],
        [7, 0, 0, 0],
        [0, 0, 0, 0],
        [0, 0, 0, 0],
    ];
    let j = set(&mut w, &bad);
    set_attribute(&mut w, "JOINTS_1", j);
    let msg = load(&w).unwrap_err().to_string();
    assert!(
        msg.contains("is bound to joint 7, but skin 0 has 2"),
        "{msg}"
    );
}

/// An interpolated elbow turned a quarter this tick: a frame drawn half
/// way through the tick (`Renderer::alpha` 0.5) bends the arm as the
/// elbow is drawn then, an eighth of a turn, not where the tick left it.
#[test]
fn a_skinned_mesh_is_posed_at_the_drawn_in_between() {
    let model = load(&arm()).unwrap();
    let id_at = |turn: f32, alpha: f32, interpolated: bool| {
        let mut s = Scene::new(Color::BLACK);
        let meshes = s.renderer.add_model(&model).unwrap();
        meshes
            .instantiate(&model, &mut s.file, "arm", Affine3A::IDENTITY)
            .unwrap();
        s.file.set_interpolated("arm/elbow", interpolated).unwrap();
        s.file.begin_tick();
        let t = Affine3A::from_translation(Vec3::Y) * Affine3A::from_rotation_z(turn);
        s.file.set_transform("arm/elbow", t).unwrap();
        s.renderer.alpha = alpha;
        s.renderer
            .pose_skins(&model, &meshes, &s.file, "arm")
            .unwrap();
        s.renderer
            .meshes()
            .get(meshes.parts[0][0])
            .unwrap()
            .positions
            .clone()
    };
    let quarter = std::f32::consts::FRAC_PI_2;
    let half_way = id_at(quarter, 0.5, true);
    let eighth = id_at(quarter / 2.0, 1.0, false);
    let at_tick = id_at(quarter, 0.5, false);
    for (i, (got, want)) in half_way.iter().zip(&eighth).enumerate() {
        assert!(close(*got, *want), "vertex {i}: {got} for {want}");
    }
    assert!(
        !close(half_way[4], at_tick[4]),
        "not where the tick left it"
    );
}
