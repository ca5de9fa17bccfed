//! The 3D pass on lavapipe: glTF models made in code, instantiated as
//! segments, lit and drawn under a `Camera3d`, against committed
//! references — and measured facts: a unit cube's pixel coverage, the
//! depth order of overlapping meshes, what `pick_ray` finds.

#[path = "support/gltf.rs"]
mod gltf_writer;
mod support;

use gltf_writer::Writer;
use serde_json::json;
use support::Scene;
use zoetrope::Camera3d;
use zoetrope::glam::{Affine3A, Quat, UVec2, Vec2, Vec3};
use zoetrope::model::Model;
use zoetrope::{Color, Primitive};
use zoetrope::{Light, LightKind};

const SIZE: UVec2 = UVec2::new(160, 120);
const SKY: Color = Color::rgb(30, 40, 60);

fn scene() -> Scene {
    Scene::new(SKY)
}

/// Puts a light segment `name` at `t`.
fn light(s: &mut Scene, name: &str, light: Light, t: Affine3A) {
    s.segment(name, vec![Primitive::Light(light)]);
    s.file.set_transform(name, t).unwrap();
}

/// A sun shining down `dir`.
fn sun(dir: Vec3, intensity: f32) -> (Light, Affine3A) {
    let rot = Quat::from_rotation_arc(Vec3::NEG_Z, dir.normalize());
    (
        Light::new(LightKind::Directional, intensity),
        Affine3A::from_quat(rot),
    )
}

fn load(w: &Writer, name: &str) -> Model {
    Model::from_bytes(&w.embedded(), name, None).unwrap()
}

/// A red cube with a checker texture, lit by a sun from the upper right
/// front: three faces in three shades.
#[test]
fn lit_textured_cube() {
    let mut s = scene();
    let mut w = Writer::new();
    let tex = w.png_texture(
        &checker(8, 255, 120),
        8,
        8,
        Some(json!({"magFilter": 9728, "minFilter": 9728})),
    );
    let mat = w.material(json!({"pbrMetallicRoughness": {
        "baseColorFactor": [0.9, 0.2, 0.15, 1], "metallicFactor": 0, "roughnessFactor": 0.6,
        "baseColorTexture": {"index": tex}}}));
    let mesh = w.cube(0.5, Some(mat));
    let n = w.node(json!({"name": "box", "mesh": mesh}));
    w.root(n);
    let model = load(&w, "cube.gltf");
    let meshes = s.renderer.add_model(&model).unwrap();
    let names = meshes
        .instantiate(&model, &mut s.file, "crate", Affine3A::IDENTITY)
        .unwrap();
    assert_eq!(names, vec!["crate/box"]);
    let (l, t) = sun(Vec3::new(-0.4, -1.0, -0.7), 3.0);
    light(&mut s, "sun", l, t);
    let camera = Camera3d::perspective(Vec3::new(1.6, 1.3, 2.2), Vec3::ZERO, 50f32.to_radians());
    s.renderer.camera_3d = Some(camera);
    let img = s.render(SIZE);
    support::check("model_lit_cube", &img);
    // The sun falls on the top most squarely (n.l 0.79), then the +z
    // face (0.55), then +x (0.31): mean red over each face's middle.
    let face = |centre: Vec3| mean_red(&img, pixel_of(&camera, centre), 4);
    let (top, front, side) = (
        face(Vec3::Y * 0.5),
        face(Vec3::Z * 0.5),
        face(Vec3::X * 0.5),
    );
    println!("top {top} front {front} side {side}");
    assert!(
        top > front + 10.0 && front > side + 10.0,
        "top {top} front {front} side {side}"
    );
    assert_eq!(
        img.get_pixel(2, 2).0,
        [30, 40, 60, 255],
        "sky at the corner"
    );
}

/// A `side`x`side` opaque grey checker of single texels, `even` where
/// x + y is even and `odd` elsewhere, as RGBA.
fn checker(side: u32, even: u8, odd: u8) -> Vec<u8> {
    (0..side * side)
        .flat_map(|i| {
            let v = if (i % side + i / side).is_multiple_of(2) {
                even
            } else {
                odd
            };
            [v, v, v, 255]
        })
        .collect()
}

/// Where a world point lands on the `SIZE` target, in pixels.
fn pixel_of(camera: &Camera3d, p: Vec3) -> Vec2 {
    let ndc = camera.clip_from_world(SIZE).project_point3(p);
    Vec2::new(
        (ndc.x + 1.0) * 0.5 * SIZE.x as f32,
        (1.0 - ndc.y) * 0.5 * SIZE.y as f32,
    )
}

/// The colour of the pixel a world point lands on.
fn color_at(img: &image::RgbaImage, camera: &Camera3d, p: Vec3) -> [u8; 4] {
    let q = pixel_of(camera, p);
    img.get_pixel(q.x as u32, q.y as u32).0
}

/// Mean red over the square of pixels `r` round `c`.
fn mean_red(img: &image::RgbaImage, c: Vec2, r: i32) -> f32 {
    let mut sum = 0.0;
    let mut n = 0.0;
    for dy in -r..=r {
        for dx in -r..=r {
            let (x, y) = (c.x as i32 + dx, c.y as i32 + dy);
            sum += f32::from(img.get_pixel(x as u32, y as u32).0[0]);
            n += 1.0;
        }
    }
    sum / n
}

/// An unlit material of `rgba` (linear), optionally blended.
fn flat(w: &mut Writer, rgba: [f32; 4], mode: &str) -> usize {
    w.doc["extensionsUsed"] = json!(["KHR_materials_unlit"]);
    w.material(json!({"pbrMetallicRoughness": {"baseColorFactor": rgba},
        "alphaMode": mode, "extensions": {"KHR_materials_unlit": {}}}))
}

/// A model of one unlit cube of side `2h` and colour `rgba`, added to
/// the renderer and instantiated as `name` at `t`.
fn add_cube(s: &mut Scene, name: &str, h: f32, rgba: [f32; 4], mode: &str, t: Affine3A) {
    add_cube_of(s, name, h, |w| flat(w, rgba, mode), t);
}

/// A model of one cube of side `2h` and the material `material` writes,
/// added to the renderer and instantiated as `name` at `t`.
fn add_cube_of(
    s: &mut Scene,
    name: &str,
    h: f32,
    material: impl FnOnce(&mut Writer) -> usize,
    t: Affine3A,
) {
    let mut w = Writer::new();
    let mat = material(&mut w);
    let mesh = w.cube(h, Some(mat));
    let n = w.node(json!({"name": "cube", "mesh": mesh}));
    w.root(n);
    let model = load(&w, "cube.gltf");
    let meshes = s.renderer.add_model(&model).unwrap();
    meshes.instantiate(&model, &mut s.file, name, t).unwrap();
}

fn not_sky(img: &image::RgbaImage) -> usize {
    img.pixels().filter(|p| p.0 != SKY.to_array()).count()
}

/// A unit cube face-on: under an orthographic camera 60 pixels to the
/// unit it covers exactly 60 x 60 pixels; under a 60-degree perspective
/// from 5 units its front face covers what the pinhole formula says.
#[test]
fn unit_cube_coverage() {
    let mut s = scene();
    add_cube(
        &mut s,
        "c",
        0.5,
        [1.0, 1.0, 1.0, 1.0],
        "OPAQUE",
        Affine3A::IDENTITY,
    );
    s.renderer.camera_3d = Some(Camera3d::orthographic(
        Vec3::new(0.0, 0.0, 5.0),
        Vec3::ZERO,
        1.0,
    ));
    assert_eq!(not_sky(&s.render(SIZE)), 3600);
    let fov = 60f32.to_radians();
    s.renderer.camera_3d = Some(Camera3d::perspective(
        Vec3::new(0.0, 0.0, 5.0),
        Vec3::ZERO,
        fov,
    ));
    // The front face at distance 4.5 spans 0.5 / 4.5 of tan(30 degrees)
    // of the half height (60 pixels) each way.
    let side = 2.0 * 60.0 * (0.5 / 4.5) / (fov / 2.0).tan();
    let got = not_sky(&s.render(SIZE)) as f32;
    assert!(
        (got - side * side).abs() < 2.0 * side,
        "{got} pixels against {}",
        side * side
    );
}

/// The depth buffer, not drawing order, decides: a near red cube put in
/// the file first still hides the far green one where they overlap.
#[test]
fn depth_order_of_overlapping_meshes() {
    let mut s = scene();
    let near = Affine3A::from_translation(Vec3::new(-0.3, 0.0, 1.0));
    let far = Affine3A::from_translation(Vec3::new(0.3, 0.0, -1.0));
    add_cube(&mut s, "near", 0.5, [1.0, 0.0, 0.0, 1.0], "OPAQUE", near);
    add_cube(&mut s, "far", 0.5, [0.0, 1.0, 0.0, 1.0], "OPAQUE", far);
    let camera = Camera3d::perspective(Vec3::new(0.0, 0.0, 6.0), Vec3::ZERO, 0.8);
    s.renderer.camera_3d = Some(camera);
    let img = s.render(SIZE);
    let at = |p: Vec3| color_at(&img, &camera, p);
    assert_eq!(
        at(Vec3::new(0.0, 0.0, 1.5)),
        [255, 0, 0, 255],
        "overlap: the near one"
    );
    assert_eq!(
        at(Vec3::new(0.75, 0.0, -0.5)),
        [0, 255, 0, 255],
        "the far one's free side"
    );
    // And the pick agrees: the nearer segment, at the distance of its face.
    let (o, d) = camera.ray(pixel_of(&camera, Vec3::new(0.0, 0.0, 1.5)), SIZE);
    let (name, t) = s.file.pick_ray(o, d, s.renderer.meshes()).unwrap();
    assert_eq!(name, "near/cube");
    let hit = o + d * t;
    assert!((hit.z - 1.5).abs() < 1e-3, "{hit}");
    let (o, d) = camera.ray(Vec2::new(2.0, 2.0), SIZE);
    assert_eq!(s.file.pick_ray(o, d, s.renderer.meshes()), None);
    s.file.set_detectability("near/cube", false).unwrap();
    let (o, d) = camera.ray(pixel_of(&camera, Vec3::new(0.05, 0.0, 1.5)), SIZE);
    assert_eq!(
        s.file.pick_ray(o, d, s.renderer.meshes()).map(|p| p.0),
        Some("far/cube")
    );
}

/// Blended meshes are sorted back to front whatever the file's order,
/// and a MASK material cuts out below its cutoff: a white opaque cube
/// behind a half-red pane behind a half-blue pane, the blue put in the
/// file first; and a masked quad with holes in front of it all.
#[test]
fn mask_and_blend_ordered() {
    let mut s = scene();
    let pane = |z: f32| {
        Affine3A::from_scale_rotation_translation(
            Vec3::new(1.0, 1.0, 0.01),
            Quat::IDENTITY,
            Vec3::new(0.0, 0.0, z),
        )
    };
    add_cube(
        &mut s,
        "blue",
        0.6,
        [0.0, 0.0, 1.0, 0.5],
        "BLEND",
        pane(1.0),
    );
    add_cube(&mut s, "red", 0.6, [1.0, 0.0, 0.0, 0.5], "BLEND", pane(0.5));
    add_cube(
        &mut s,
        "white",
        0.4,
        [1.0, 1.0, 1.0, 1.0],
        "OPAQUE",
        Affine3A::IDENTITY,
    );
    // A masked quad: a 4x4 texture, alpha 255 and 0 in a checker.
    let mut w = Writer::new();
    let mut texels = Vec::new();
    for y in 0..4 {
        for x in 0..4 {
            texels.extend([255, 255, 0, if (x + y) % 2 == 0 { 255 } else { 0 }]);
        }
    }
    let tex = w.png_texture(
        &texels,
        4,
        4,
        Some(json!({"magFilter": 9728, "minFilter": 9728})),
    );
    w.doc["extensionsUsed"] = json!(["KHR_materials_unlit"]);
    let mat = w.material(
        json!({"pbrMetallicRoughness": {"baseColorTexture": {"index": tex}},
        "alphaMode": "MASK", "alphaCutoff": 0.5, "extensions": {"KHR_materials_unlit": {}}}),
    );
    let mesh = w.cube(0.5, Some(mat));
    let n = w.node(
        json!({"name": "mask", "mesh": mesh, "translation": [1.6, 0, 1.5], "scale": [1, 1, 0.01]}),
    );
    w.root(n);
    let model = load(&w, "mask.gltf");
    let m = s.renderer.add_model(&model).unwrap();
    m.instantiate(&model, &mut s.file, "fence", Affine3A::IDENTITY)
        .unwrap();
    let camera = Camera3d::perspective(Vec3::new(0.0, 0.0, 6.0), Vec3::ZERO, 0.8);
    s.renderer.camera_3d = Some(camera);
    let img = s.render(SIZE);
    support::check("model_mask_blend", &img);
    let at = |p: Vec3| color_at(&img, &camera, p);
    // Over white: red at half (255, 128, 128), then blue at half over
    // that — the other order would give (191, 64, 128).
    let mid = at(Vec3::new(0.0, 0.0, 1.0));
    let want = [128.0, 64.0, 191.0];
    for (g, w) in mid.iter().zip(want) {
        assert!((f32::from(*g) - w).abs() <= 3.0, "{mid:?}");
    }
    // The mask's opaque texel at its top-left quarter, a hole beside it.
    assert_eq!(at(Vec3::new(1.6 - 0.375, 0.375, 1.5)), [255, 255, 0, 255]);
    assert_ne!(at(Vec3::new(1.6 - 0.125, 0.375, 1.5))[0..2], [255, 255]);
}

/// COLOR_0 multiplies the base colour and is interpolated across the
/// triangle: an unlit triangle red, green and blue at its corners.
#[test]
fn vertex_colours() {
    let mut s = scene();
    let mut w = Writer::new();
    let pos = w.floats(&[-1.0, -1.0, 0.0, 1.0, -1.0, 0.0, 0.0, 1.0, 0.0], "VEC3");
    let col = w.floats(
        &[1.0, 0.0, 0.0, 1.0, 0.0, 1.0, 0.0, 1.0, 0.0, 0.0, 1.0, 1.0],
        "VEC4",
    );
    let mat = flat(&mut w, [1.0; 4], "OPAQUE");
    let mesh = w.mesh(json!({"POSITION": pos, "COLOR_0": col}), None, Some(mat));
    let n = w.node(json!({"name": "tri", "mesh": mesh}));
    w.root(n);
    let model = load(&w, "tri.gltf");
    let m = s.renderer.add_model(&model).unwrap();
    m.instantiate(&model, &mut s.file, "t", Affine3A::IDENTITY)
        .unwrap();
    let camera = Camera3d::orthographic(Vec3::new(0.0, 0.0, 3.0), Vec3::ZERO, 1.1);
    s.renderer.camera_3d = Some(camera);
    let img = s.render(SIZE);
    support::check("model_vertex_colours", &img);
    let at = |p: Vec3| color_at(&img, &camera, p);
    let red = at(Vec3::new(-0.9, -0.93, 0.0));
    assert!(red[0] > 230 && red[1] < 60 && red[2] < 60, "{red:?}");
    let blue = at(Vec3::new(0.0, 0.9, 0.0));
    assert!(blue[2] > 230 && blue[0] < 60, "{blue:?}");
}

/// A node hierarchy: a parent turned a quarter about y carries its
/// child, two units out along its x, to -z in the world; turning the
/// parent's segment turns the child with it.
#[test]
fn hierarchy_with_rotated_parent() {
    let mut s = scene();
    let mut w = Writer::new();
    let red = flat(&mut w, [1.0, 0.2, 0.2, 1.0], "OPAQUE");
    let blue = flat(&mut w, [0.2, 0.3, 1.0, 1.0], "OPAQUE");
    let body = w.cube(0.5, Some(red));
    let arm = w.cube(0.25, Some(blue));
    let child = w.node(json!({"name": "arm", "mesh": arm, "translation": [2, 0, 0]}));
    let top = w.node(json!({"name": "body", "mesh": body, "children": [child],
        "rotation": [0, 0.70710677, 0, 0.70710677]}));
    w.root(top);
    let model = load(&w, "robot.gltf");
    let m = s.renderer.add_model(&model).unwrap();
    let names = m
        .instantiate(&model, &mut s.file, "robot", Affine3A::IDENTITY)
        .unwrap();
    assert_eq!(names, vec!["robot/body", "robot/arm"]);
    assert_eq!(s.file.row("robot/arm").unwrap().parent, Some("robot/body"));
    // From above, x to the right and -z up the image.
    let mut camera = Camera3d::orthographic(Vec3::new(0.0, 6.0, 0.0), Vec3::ZERO, 3.0);
    camera.up = Vec3::NEG_Z;
    s.renderer.camera_3d = Some(camera);
    let img = s.render(SIZE);
    support::check("model_hierarchy", &img);
    let at = |img: &image::RgbaImage, p: Vec3| color_at(img, &camera, p);
    assert_eq!(at(&img, Vec3::new(0.0, 0.5, -2.0))[2], 255, "the arm at -z");
    assert_eq!(
        at(&img, Vec3::new(2.0, 0.5, 0.0)),
        SKY.to_array(),
        "not at +x"
    );
    // Turn the body back: the arm follows to +x.
    s.file
        .set_transform("robot/body", Affine3A::IDENTITY)
        .unwrap();
    let img = s.render(SIZE);
    assert_eq!(at(&img, Vec3::new(2.0, 0.5, 0.0))[2], 255, "the arm at +x");
}

/// glTF camera nodes as cameras: a perspective and an orthographic one,
/// each posed by its node, seeing the same cube.
#[test]
fn both_gltf_camera_kinds() {
    let mut s = scene();
    let mut w = Writer::new();
    let mat = w.material(
        json!({"pbrMetallicRoughness": {"baseColorFactor": [0.2, 0.6, 0.9, 1],
        "metallicFactor": 0, "roughnessFactor": 0.5}}),
    );
    let mesh = w.cube(0.5, Some(mat));
    w.doc["cameras"] = json!([
        {"type": "perspective", "perspective": {"yfov": 0.9, "znear": 0.1, "zfar": 20}},
        {"type": "orthographic", "orthographic": {"xmag": 1.2, "ymag": 1.2, "znear": 0.1, "zfar": 20}},
    ]);
    let cube = w.node(json!({"name": "cube", "mesh": mesh}));
    // Both up and to the right, looking back at the origin: a turn of
    // 30 degrees about x (down) after 35 about y.
    let q = Quat::from_rotation_y(35f32.to_radians()) * Quat::from_rotation_x(-30f32.to_radians());
    let eye = q * Vec3::new(0.0, 0.0, 4.0);
    let rot = q.to_array();
    let persp = w.node(
        json!({"name": "persp", "camera": 0, "rotation": rot, "translation": eye.to_array()}),
    );
    let ortho = w.node(
        json!({"name": "ortho", "camera": 1, "rotation": rot, "translation": eye.to_array()}),
    );
    for n in [cube, persp, ortho] {
        w.root(n);
    }
    let model = load(&w, "cams.gltf");
    let m = s.renderer.add_model(&model).unwrap();
    m.instantiate(&model, &mut s.file, "m", Affine3A::IDENTITY)
        .unwrap();
    let (l, t) = sun(Vec3::new(-0.3, -1.0, -0.5), 3.0);
    light(&mut s, "sun", l, t);
    let world = model.world_transforms();
    for (node, name) in [
        (persp, "model_camera_perspective"),
        (ortho, "model_camera_orthographic"),
    ] {
        let projection = model.cameras[model.nodes[node].camera.unwrap()];
        let camera = Camera3d::from_transform(&world[node], projection);
        assert!((camera.eye - eye).length() < 1e-5);
        s.renderer.camera_3d = Some(camera);
        let img = s.render(SIZE);
        support::check(name, &img);
        // The cube's centre is the image's centre.
        assert_ne!(img.get_pixel(80, 60).0, SKY.to_array(), "{name}");
    }
}

/// A 2D HUD over the 3D scene: a screen-layer bar and text drawn after
/// the 3D pass, over the cube, in the same frame.
#[test]
fn hud_over_3d() {
    let mut s = scene();
    add_cube(
        &mut s,
        "c",
        0.5,
        [0.9, 0.9, 0.9, 1.0],
        "OPAQUE",
        Affine3A::IDENTITY,
    );
    s.renderer.camera_3d = Some(Camera3d::perspective(
        Vec3::new(1.5, 1.2, 2.5),
        Vec3::ZERO,
        0.9,
    ));
    s.segment(
        "bar",
        vec![
            Primitive::rounded_rect(
                Vec2::new(4.0, 44.0),
                Vec2::new(88.0, 16.0),
                3.0,
                Color::rgba(20, 20, 20, 200),
            ),
            Primitive::Text(zoetrope::Text::new(
                "HUD OVER 3D",
                Vec2::new(8.0, 48.0),
                8.0,
                Color::rgb(255, 220, 0),
            )),
        ],
    );
    s.file.set_screen("bar", true).unwrap();
    let img = s.render(SIZE);
    support::check("model_hud", &img);
    // The layer is 1x, centred: the bar spans y 72..88. Its glass (alpha
    // 200) over the cube (243) gives 68, over the sky (30) 22.
    assert_eq!(img.get_pixel(80, 86).0, [68, 68, 68, 255]);
    assert_eq!(img.get_pixel(120, 86).0, [22, 25, 29, 255]);
    assert_eq!(
        img.get_pixel(80, 70).0,
        [243, 243, 243, 255],
        "the cube above the bar"
    );
}

/// A normal-mapped plane under a point light that moves: the map's
/// left half leans its normals towards -x, its right half towards +x, so
/// whichever half leans towards the light is the bright one (tangents
/// generated from the uvs, as the file has none).
#[test]
fn normal_map_under_moving_point_light() {
    let mut s = scene();
    let mut w = Writer::new();
    let pos = w.floats(
        &[
            -1.0, 0.0, -1.0, 1.0, 0.0, -1.0, 1.0, 0.0, 1.0, -1.0, 0.0, 1.0,
        ],
        "VEC3",
    );
    let nrm = w.floats(&[0.0, 1.0, 0.0].repeat(4), "VEC3");
    let uv = w.floats(&[0.0, 0.0, 1.0, 0.0, 1.0, 1.0, 0.0, 1.0], "VEC2");
    // Tangent-space (-0.6, 0, 0.8) and (0.6, 0, 0.8), encoded.
    let map = [26, 128, 230, 255, 230, 128, 230, 255];
    let tex = w.png_texture(
        &map,
        2,
        1,
        Some(json!({"magFilter": 9728, "minFilter": 9728})),
    );
    let mat = w.material(
        json!({"pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.8, 0.8, 1],
        "metallicFactor": 0, "roughnessFactor": 0.9}, "normalTexture": {"index": tex}}),
    );
    let idx = w.indices(&[0, 2, 1, 0, 3, 2]);
    let mesh = w.mesh(
        json!({"POSITION": pos, "NORMAL": nrm, "TEXCOORD_0": uv}),
        Some(idx),
        Some(mat),
    );
    let n = w.node(json!({"name": "floor", "mesh": mesh}));
    w.root(n);
    let model = load(&w, "floor.gltf");
    assert_eq!(model.meshes[0].parts[0].tangents.len(), 4);
    let m = s.renderer.add_model(&model).unwrap();
    m.instantiate(&model, &mut s.file, "f", Affine3A::IDENTITY)
        .unwrap();
    let mut lamp = Light::new(LightKind::Point, 8.0);
    lamp.color = Vec3::new(1.0, 0.9, 0.7);
    light(
        &mut s,
        "lamp",
        lamp,
        Affine3A::from_translation(Vec3::new(-2.0, 1.0, 0.0)),
    );
    let camera = Camera3d::perspective(Vec3::new(0.0, 3.0, 2.5), Vec3::ZERO, 0.9);
    s.renderer.camera_3d = Some(camera);
    let halves = |img: &image::RgbaImage| {
        (
            mean_red(img, pixel_of(&camera, Vec3::new(-0.5, 0.0, 0.0)), 3),
            mean_red(img, pixel_of(&camera, Vec3::new(0.5, 0.0, 0.0)), 3),
        )
    };
    let img = s.render(SIZE);
    support::check("model_normal_map_light_left", &img);
    let (l, r) = halves(&img);
    assert!(l > r + 40.0, "light on the left: {l} against {r}");
    s.file
        .set_transform("lamp", Affine3A::from_translation(Vec3::new(2.0, 1.0, 0.0)))
        .unwrap();
    let img = s.render(SIZE);
    support::check("model_normal_map_light_right", &img);
    let (l, r) = halves(&img);
    assert!(r > l + 40.0, "light on the right: {l} against {r}");
}

/// Fifty instances of one model are one instanced draw, share one mesh
/// id (one set of GPU buffers), and a segment hidden is not drawn.
#[test]
fn instances_share_one_draw() {
    let mut s = scene();
    let model = Model::of_parts(
        "cube",
        vec![zoetrope::model::MeshPart::cube(0.2)],
        Default::default(),
    );
    let meshes = s.renderer.add_model(&model).unwrap();
    for i in 0..50 {
        let t = Affine3A::from_translation(Vec3::new(
            (i % 10) as f32 * 0.5 - 2.25,
            (i / 10) as f32 * 0.5 - 1.0,
            0.0,
        ));
        meshes
            .instantiate(&model, &mut s.file, &format!("c{i}"), t)
            .unwrap();
    }
    let ids: std::collections::HashSet<_> = (0..50)
        .flat_map(|i| s.file.primitives(format!("c{i}/cube")).unwrap().to_vec())
        .map(|p| match p {
            Primitive::Mesh { mesh, .. } => mesh,
            other => panic!("{other:?}"),
        })
        .collect();
    assert_eq!(ids.len(), 1);
    s.renderer.camera_3d = Some(Camera3d::perspective(
        Vec3::new(0.0, 0.0, 6.0),
        Vec3::ZERO,
        1.0,
    ));
    let target = zoetrope::Offscreen::new(&s.gpu, SIZE);
    let stats = s.renderer.render(&s.file, &s.camera, target.view(), SIZE);
    assert_eq!(
        (stats.draw_calls, stats.instances, stats.skipped),
        (1, 50, 0)
    );
    s.file.set_visibility("c7/cube", false).unwrap();
    let stats = s.renderer.render(&s.file, &s.camera, target.view(), SIZE);
    assert_eq!((stats.draw_calls, stats.instances), (1, 49));
    // With no 3D camera the meshes are skipped, not drawn.
    s.renderer.camera_3d = None;
    let stats = s.renderer.render(&s.file, &s.camera, target.view(), SIZE);
    assert_eq!((stats.draw_calls, stats.skipped), (0, 49));
}

/// Highlighting and tinting work on 3D parts: a highlighted instance
/// turns towards the highlight yellow, a tinted one loses what its tint
/// takes, and an untouched neighbour of the same mesh keeps every pixel
/// (the looked-at instances are drawn by another pipeline, which hands
/// tint and highlight to its fragments; the rest hand on neither).
#[test]
fn highlight_and_tint_on_meshes() {
    let mut s = scene();
    let model = Model::of_parts(
        "cube",
        vec![zoetrope::model::MeshPart::cube(0.3)],
        Default::default(),
    );
    let meshes = s.renderer.add_model(&model).unwrap();
    let at = |i: usize| Vec3::new(i as f32 - 1.0, 0.0, 0.0);
    for i in 0..3 {
        meshes
            .instantiate(
                &model,
                &mut s.file,
                &format!("c{i}"),
                Affine3A::from_translation(at(i)),
            )
            .unwrap();
    }
    let (l, t) = sun(Vec3::new(-0.3, -1.0, -0.5), 3.0);
    light(&mut s, "sun", l, t);
    let camera = Camera3d::perspective(Vec3::new(0.0, 1.5, 4.0), Vec3::ZERO, 0.8);
    s.renderer.camera_3d = Some(camera);
    let target = zoetrope::Offscreen::new(&s.gpu, SIZE);
    s.renderer.render(&s.file, &s.camera, target.view(), SIZE);
    let plain = target.read(&s.gpu).unwrap();
    s.file.set_highlighting("c1/cube", true).unwrap();
    s.file
        .set_tint("c2/cube", Color::rgb(255, 64, 255))
        .unwrap();
    let stats = s.renderer.render(&s.file, &s.camera, target.view(), SIZE);
    assert_eq!(stats.instances, 3);
    let looked = target.read(&s.gpu).unwrap();
    // The cubes' top faces, where the sun falls.
    let top = |i: usize| at(i) + Vec3::new(0.0, 0.3, 0.0);
    let [r0, g0, b0, _] = color_at(&plain, &camera, top(1));
    let [r1, g1, b1, _] = color_at(&looked, &camera, top(1));
    assert!(
        r1 >= r0 && g1 >= g0 && b1 + 40 < b0,
        "{:?} -> {:?}",
        (r0, g0, b0),
        (r1, g1, b1)
    );
    let [r0, g0, b0, _] = color_at(&plain, &camera, top(2));
    let [r1, g1, b1, _] = color_at(&looked, &camera, top(2));
    assert!(
        (r1, b1) == (r0, b0) && g1 + 60 < g0,
        "{:?} -> {:?}",
        (r0, g0, b0),
        (r1, g1, b1)
    );
    // Left of the middle cube's outline every pixel is as it was.
    let left = (pixel_of(&camera, at(1) - Vec3::new(0.7, 0.0, 0.0)).x) as u32;
    for y in 0..SIZE.y {
        for x in 0..left {
            assert_eq!(plain.get_pixel(x, y), looked.get_pixel(x, y), "{x},{y}");
        }
    }
}

/// A mirrored instance (a negative scale, as glTF files use for the other
/// half of a symmetric model) draws its outside, lit as the unmirrored
/// one: its triangles wind the other way, and its normals turn with it.
#[test]
fn mirrored_instances_draw_their_outside() {
    let draw = |scale: Vec3| {
        let mut s = scene();
        let model = Model::of_parts(
            "cube",
            vec![zoetrope::model::MeshPart::cube(0.5)],
            Default::default(),
        );
        let meshes = s.renderer.add_model(&model).unwrap();
        meshes
            .instantiate(&model, &mut s.file, "c", Affine3A::from_scale(scale))
            .unwrap();
        let (l, t) = sun(Vec3::new(-0.4, -1.0, -0.6), 3.0);
        light(&mut s, "sun", l, t);
        s.renderer.camera_3d = Some(Camera3d::perspective(
            Vec3::new(1.5, 1.8, 3.0),
            Vec3::ZERO,
            0.9,
        ));
        s.render(SIZE)
    };
    let plain = draw(Vec3::ONE);
    assert!(not_sky(&plain) > 1000);
    for scale in [
        Vec3::new(-1.0, 1.0, 1.0),
        Vec3::new(1.0, -1.0, -1.0),
        Vec3::NEG_ONE,
    ] {
        let d = support::difference(&plain, &draw(scale));
        assert!(
            d.differing <= 40,
            "scale {scale}: {} pixels differ",
            d.differing
        );
    }
}

/// A quad seen from behind: culled when single-sided, drawn (lit from
/// the side seen) when double-sided.
#[test]
fn double_sided() {
    for (double, drawn) in [(false, 0), (true, 1)] {
        let mut s = scene();
        let mut w = Writer::new();
        let pos = w.floats(&[-1.0, -1.0, 0.0, 1.0, -1.0, 0.0, 0.0, 1.0, 0.0], "VEC3");
        let mat = w.material(json!({"doubleSided": double,
            "pbrMetallicRoughness": {"metallicFactor": 0}}));
        let mesh = w.mesh(json!({"POSITION": pos}), None, Some(mat));
        let n = w.node(json!({"mesh": mesh}));
        w.root(n);
        let model = load(&w, "quad.gltf");
        let m = s.renderer.add_model(&model).unwrap();
        m.instantiate(&model, &mut s.file, "q", Affine3A::IDENTITY)
            .unwrap();
        let (l, t) = sun(Vec3::new(0.0, 0.0, 1.0), 3.0);
        light(&mut s, "sun", l, t);
        // From -z, looking at the back, the sun behind the eye.
        s.renderer.camera_3d = Some(Camera3d::perspective(
            Vec3::new(0.0, 0.0, -3.0),
            Vec3::ZERO,
            1.0,
        ));
        let img = s.render(SIZE);
        let covered = not_sky(&img);
        assert_eq!(
            covered > 1000,
            drawn == 1,
            "double-sided {double}: {covered} pixels"
        );
        if double {
            assert!(img.get_pixel(80, 60).0[0] > 150, "lit from the side seen");
        }
    }
}

/// A spot light lights its cone and not beyond: a floor under a spot
/// pointing straight down, bright under it, dark a cone's width away.
#[test]
fn spot_light_cone() {
    let mut s = scene();
    let floor = Model::of_parts(
        "floor",
        vec![zoetrope::model::MeshPart::cube(1.0)],
        zoetrope::model::Material {
            metallic: 0.0,
            ..Default::default()
        },
    );
    let m = s.renderer.add_model(&floor).unwrap();
    let flat = Affine3A::from_scale(Vec3::new(3.0, 0.05, 3.0));
    m.instantiate(&floor, &mut s.file, "floor", flat).unwrap();
    let spot = Light::new(
        LightKind::Spot {
            inner: 0.25,
            outer: 0.35,
        },
        40.0,
    );
    let down = Affine3A::from_rotation_translation(
        Quat::from_rotation_x(-std::f32::consts::FRAC_PI_2),
        Vec3::new(0.0, 2.0, 0.0),
    );
    light(&mut s, "spot", spot, down);
    let camera = Camera3d::perspective(Vec3::new(0.0, 5.0, 3.0), Vec3::ZERO, 0.9);
    s.renderer.camera_3d = Some(camera);
    let img = s.render(SIZE);
    support::check("model_spot_light", &img);
    // The cone's edge on the floor (y 0.05, 1.95 below): tan(0.3) * 1.95.
    let inside = mean_red(&img, pixel_of(&camera, Vec3::new(0.0, 0.05, 0.0)), 2);
    let outside = mean_red(&img, pixel_of(&camera, Vec3::new(1.2, 0.05, 0.0)), 2);
    assert!(
        inside > outside + 60.0,
        "inside {inside}, outside {outside}"
    );
}

/// A model the device cannot take (an image wider than its texture
/// limit) is refused whole: nothing of it is registered.
#[test]
fn refused_models_register_nothing() {
    let mut s = scene();
    let mut model = Model::of_parts(
        "wide",
        vec![zoetrope::model::MeshPart::cube(0.5)],
        Default::default(),
    );
    model.images.push(zoetrope::model::ModelImage {
        size: UVec2::new(20_000, 1),
        rgba: vec![255; 20_000 * 4],
    });
    let before = s.renderer.meshes().len();
    let e = s.renderer.add_model(&model).unwrap_err().to_string();
    assert!(e.starts_with("wide: image 0 is 20000x1"), "{e}");
    assert_eq!(s.renderer.meshes().len(), before);
}

/// A public model as published: Khronos' BoxTextured (glTF-Embedded,
/// CC-BY 4.0 Cesium; tests/models/README.md) — a parent node's matrix
/// turning the box, strided buffer views, a palette PNG through a
/// mipmapped sampler — framed by its bounds and lit by a sun.
#[test]
fn khronos_box_textured() {
    let mut s = scene();
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/models/BoxTextured.gltf");
    let model = Model::load(path).unwrap();
    assert_eq!(
        (model.nodes.len(), model.images[0].size),
        (2, UVec2::new(256, 256))
    );
    let m = s.renderer.add_model(&model).unwrap();
    let names = m
        .instantiate(&model, &mut s.file, "box", Affine3A::IDENTITY)
        .unwrap();
    assert_eq!(names, vec!["box/node0", "box/node1"]);
    let (l, t) = sun(Vec3::new(-0.4, -1.0, -0.6), 3.0);
    light(&mut s, "sun", l, t);
    let mut camera = Camera3d::perspective(Vec3::new(1.0, 0.8, 2.0), Vec3::ZERO, 1.0);
    camera.frame(&model.bounds());
    s.renderer.camera_3d = Some(camera);
    let img = s.render(SIZE);
    support::check("model_khronos_box_textured", &img);
    let (o, d) = camera.ray(zoetrope::glam::Vec2::new(80.0, 60.0), SIZE);
    assert_eq!(
        s.file.pick_ray(o, d, s.renderer.meshes()).map(|h| h.0),
        Some("box/node1")
    );
}

/// Lights with a range light only the tiles they reach (the pass is
/// drawn tile by tile): every ground point within 92% of a point
/// light's reach on the ground is brighter than the unlit ground, in
/// whichever tile it falls, and a point beyond every range is as dark as
/// the ground with no light at all.
#[test]
fn ranged_lights_light_all_they_reach() {
    let mut s = scene();
    let ground = Affine3A::from_scale_rotation_translation(
        Vec3::new(6.0, 0.05, 6.0),
        Quat::IDENTITY,
        Vec3::new(0.0, -0.05, 0.0),
    );
    let mut w = Writer::new();
    let mat = w.material(json!({"pbrMetallicRoughness": {
        "baseColorFactor": [0.8, 0.8, 0.8, 1], "metallicFactor": 0, "roughnessFactor": 0.9}}));
    let mesh = w.cube(1.0, Some(mat));
    let n = w.node(json!({"name": "slab", "mesh": mesh}));
    w.root(n);
    let model = load(&w, "ground.gltf");
    let meshes = s.renderer.add_model(&model).unwrap();
    meshes
        .instantiate(&model, &mut s.file, "ground", ground)
        .unwrap();
    // The ground with no light, for comparison.
    let camera = Camera3d::perspective(Vec3::new(0.0, 7.0, 5.0), Vec3::ZERO, 1.0);
    s.renderer.camera_3d = Some(camera);
    let dark = s.render(SIZE);
    let (range, height) = (2.5f32, 0.6f32);
    let places = [
        Vec3::new(-2.5, 0.0, -1.0),
        Vec3::new(2.0, 0.0, 1.5),
        Vec3::new(0.5, 0.0, -2.5),
    ];
    for (i, p) in places.iter().enumerate() {
        let mut l = Light::new(LightKind::Point, 3.0);
        l.range = Some(range);
        light(
            &mut s,
            &format!("bulb{i}"),
            l,
            Affine3A::from_translation(*p + Vec3::Y * height),
        );
    }
    let img = s.render(SIZE);
    let reach = (range * range - height * height).sqrt() * 0.92;
    let luma = |img: &image::RgbaImage, q: Vec2| {
        let p = img.get_pixel(q.x as u32, q.y as u32).0;
        u32::from(p[0]) + u32::from(p[1]) + u32::from(p[2])
    };
    let mut checked = 0;
    for p in &places {
        for k in 0..12 {
            let a = k as f32 * std::f32::consts::TAU / 12.0;
            let q = pixel_of(&camera, *p + Vec3::new(a.cos(), 0.0, a.sin()) * reach);
            if q.x < 0.0 || q.y < 0.0 || q.x >= SIZE.x as f32 || q.y >= SIZE.y as f32 {
                continue;
            }
            checked += 1;
            assert!(
                luma(&img, q) > luma(&dark, q) + 3,
                "at {q}: {} lit against {} unlit",
                luma(&img, q),
                luma(&dark, q)
            );
        }
    }
    assert!(checked > 20, "{checked} points checked");
    let beyond = pixel_of(&camera, Vec3::new(5.0, 0.0, -5.0));
    assert_eq!(
        img.get_pixel(beyond.x as u32, beyond.y as u32),
        dark.get_pixel(beyond.x as u32, beyond.y as u32)
    );
}

/// An unlit cube (its front face the whole texture) of a 64x64 checker
/// of single black and white texels, magnified by nearest and minified
/// through the mip chain.
fn checker_model() -> Writer {
    let mut w = Writer::new();
    let tex = w.png_texture(
        &checker(64, 255, 0),
        64,
        64,
        Some(json!({"magFilter": 9728, "minFilter": 9987})),
    );
    w.doc["extensionsUsed"] = json!(["KHR_materials_unlit"]);
    let mat = w.material(
        json!({"pbrMetallicRoughness": {"baseColorTexture": {"index": tex}},
        "extensions": {"KHR_materials_unlit": {}}}),
    );
    let mesh = w.cube(0.5, Some(mat));
    let n = w.node(json!({"name": "checker", "mesh": mesh}));
    w.root(n);
    w
}

/// The mip chain reaches the small levels: a checker of single texels
/// seen from afar (about nine texels a pixel) is the grey mean of its
/// texels, while close up (magnified, nearest) every pixel of it is
/// black or white — level 0 intact. A chain never written would sample
/// black far away; one written to the wrong level, the checker's
/// aliasing.
#[test]
fn mip_chain_reaches_the_small_levels() {
    let w = checker_model();
    let model = load(&w, "checker.gltf");
    let camera = Camera3d::perspective(Vec3::new(0.0, 0.0, 6.0), Vec3::ZERO, 0.8);
    let frame = |at: Vec3| {
        let mut s = scene();
        let m = s.renderer.add_model(&model).unwrap();
        let place = Affine3A::from_scale_rotation_translation(Vec3::ONE, Quat::IDENTITY, at);
        m.instantiate(&model, &mut s.file, "c", place).unwrap();
        s.renderer.camera_3d = Some(camera);
        s.render(SIZE)
    };
    let far = frame(Vec3::new(0.0, 0.0, -14.0));
    let grey = color_at(&far, &camera, Vec3::new(0.0, 0.0, -13.5));
    for c in &grey[..3] {
        assert!(c.abs_diff(128) <= 12, "far checker {grey:?}");
    }
    let near = frame(Vec3::new(0.0, 0.0, 4.5));
    let (mut black, mut white) = (0, 0);
    for y in 40..80 {
        for x in 60..100 {
            let p = near.get_pixel(x, y).0;
            match p[0] {
                0..=20 => black += 1,
                235..=255 => white += 1,
                _ => panic!("a grey pixel {p:?} at {x},{y} of the magnified checker"),
            }
        }
    }
    assert!(black > 400 && white > 400, "{black} black, {white} white");
}

/// `Renderer::load_model` (meshes uploaded while the images decode)
/// draws what `Model::load` + `add_model` draw, pixel for pixel; a file
/// whose image fails after its meshes were uploaded is an error naming
/// it, and leaves nothing registered.
#[test]
fn load_model_draws_as_add_model_and_fails_whole() {
    let dir = std::env::temp_dir().join(format!("zoetrope-load-model-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = checker_model().save_with_bin(&dir, "checker");
    let camera = Camera3d::perspective(Vec3::new(1.0, 0.8, 2.0), Vec3::ZERO, 1.0);
    let draw = |s: &mut Scene, model: &Model, m: &zoetrope::model::ModelMeshes| {
        m.instantiate(model, &mut s.file, "c", Affine3A::IDENTITY)
            .unwrap();
        s.renderer.camera_3d = Some(camera);
        s.render(SIZE)
    };
    let mut a = scene();
    let model = Model::load(&path).unwrap();
    let m = a.renderer.add_model(&model).unwrap();
    let want = draw(&mut a, &model, &m);
    let mut b = scene();
    let (model, m) = b.renderer.load_model(&path).unwrap();
    assert_eq!(m.parts.iter().flatten().count(), 1);
    let got = draw(&mut b, &model, &m);
    assert!(want == got, "load_model drew another picture");
    // The same file with its PNG's pixel data overwritten (the buffer
    // keeps its length, so the meshes read and upload first).
    let mut w = checker_model();
    let png_at = w.bin.windows(4).position(|b| b == b"IDAT").unwrap();
    w.bin[png_at + 4..png_at + 44].fill(0xa5);
    let bad = w.save_with_bin(&dir, "cut");
    let before = b.renderer.meshes().len();
    let e = b.renderer.load_model(&bad).unwrap_err().to_string();
    assert!(e.contains("cut.gltf") && e.contains("image 0"), "{e}");
    assert_eq!(b.renderer.meshes().len(), before, "nothing registered");
    let again = b.render(SIZE);
    assert!(again == got, "the failed load changed the frame");
    // An empty file and one cut off in its JSON: typed errors naming
    // them, nothing registered.
    std::fs::write(dir.join("empty.gltf"), b"").unwrap();
    let text = std::fs::read(&path).unwrap();
    std::fs::write(dir.join("half.gltf"), &text[..text.len() / 2]).unwrap();
    for name in ["empty.gltf", "half.gltf"] {
        let e = b.renderer.load_model(dir.join(name)).unwrap_err();
        assert!(
            matches!(e, zoetrope::RenderError::ModelFile(_)) && e.to_string().contains(name),
            "{e}"
        );
        assert_eq!(
            b.renderer.meshes().len(),
            before,
            "{name}: nothing registered"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Public models as published (tests/models/README.md), each the test
/// of one thing the generated ones also test: Khronos'
/// SimpleSparseAccessor lifts three vertices of a strip by a sparse
/// accessor (picked where only the lifted peaks reach), and
/// BoxVertexColors colours a unit cube by its corners' places (each
/// face's pixels ordered as its colours are).
#[test]
fn khronos_sparse_accessor_and_vertex_colours() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/models");
    let model = Model::load(format!("{dir}/SimpleSparseAccessor.gltf")).unwrap();
    // Without normals the strip is drawn flat-shaded, a vertex a
    // corner, so the lifted ones are looked for rather than indexed.
    let part = &model.meshes[0].parts[0];
    for lifted in [(1.0, 2.0), (3.0, 3.0), (5.0, 4.0)] {
        let v = Vec3::new(lifted.0, lifted.1, 0.0);
        assert!(part.positions.contains(&v), "{v} is a vertex");
    }
    assert_eq!(part.bounds.max, Vec3::new(6.0, 4.0, 0.0));
    let mut s = scene();
    let m = s.renderer.add_model(&model).unwrap();
    m.instantiate(&model, &mut s.file, "strip", Affine3A::IDENTITY)
        .unwrap();
    let camera = Camera3d::perspective(Vec3::new(3.0, 2.0, 8.0), Vec3::new(3.0, 2.0, 0.0), 1.0);
    let pick = |p: Vec3| {
        let (o, d) = camera.ray(pixel_of(&camera, p), SIZE);
        s.file.pick_ray(o, d, s.renderer.meshes()).map(|h| h.0)
    };
    assert_eq!(pick(Vec3::new(5.0, 3.0, 0.0)), Some("strip/node0"));
    assert_eq!(pick(Vec3::new(3.0, 2.5, 0.0)), Some("strip/node0"));
    assert_eq!(pick(Vec3::new(2.0, 1.5, 0.0)), None, "between the peaks");

    let model = Model::load(format!("{dir}/BoxVertexColors.gltf")).unwrap();
    let mut s = scene();
    let m = s.renderer.add_model(&model).unwrap();
    m.instantiate(&model, &mut s.file, "box", Affine3A::IDENTITY)
        .unwrap();
    let (l, t) = sun(Vec3::new(-0.5, -0.7, -0.6), 3.0);
    light(&mut s, "sun", l, t);
    let camera = Camera3d::perspective(Vec3::new(2.6, 2.2, 3.2), Vec3::splat(0.5), 1.0);
    s.renderer.camera_3d = Some(camera);
    let img = s.render(SIZE);
    // Near the +z face's (1, 0, 1) corner: magenta; near its (0, 1, 1)
    // corner: cyan; near the +x face's (1, 1, 0) corner: yellow.
    for (p, low) in [
        (Vec3::new(0.85, 0.15, 1.0), 1),
        (Vec3::new(0.15, 0.85, 1.0), 0),
        (Vec3::new(1.0, 0.85, 0.15), 2),
    ] {
        let c = color_at(&img, &camera, p).map(f32::from);
        let high = (0..3)
            .filter(|&k| k != low)
            .map(|k| c[k])
            .fold(f32::MAX, f32::min);
        assert!(c[low] < 0.6 * high && high > 60.0, "{p}: {c:?}");
    }
}

/// An untextured lit cube of `rgba` (linear) glowing `emissive`, as
/// `name` at `t`.
fn add_lit_cube(s: &mut Scene, name: &str, rgba: [f32; 4], emissive: [f32; 3], t: Affine3A) {
    let material = |w: &mut Writer| {
        w.material(json!({
            "pbrMetallicRoughness": {"baseColorFactor": rgba, "metallicFactor": 0, "roughnessFactor": 0.5},
            "emissiveFactor": emissive}))
    };
    add_cube_of(s, name, 0.5, material, t);
}

/// The ambient light and emission of an untextured material are worked
/// out per material when the lighting changes, not per pixel: a frame
/// drawn after the lighting changed, or after a model was added, is the
/// frame a renderer lit that way from the start draws. Opaque surfaces
/// are written fully opaque whatever their colour's alpha.
#[test]
fn lighting_changes_reach_untextured_materials() {
    use zoetrope::render::Lighting;
    let left = Affine3A::from_translation(Vec3::new(-0.8, 0.0, 0.0));
    let right = Affine3A::from_translation(Vec3::new(0.8, 0.0, 0.0));
    let camera = Camera3d::perspective(Vec3::new(0.0, 1.5, 4.0), Vec3::ZERO, 50f32.to_radians());
    let dim = Lighting::default();
    let bright = Lighting {
        ambient: Vec3::new(0.5, 0.3, 0.1),
        exposure: 1.6,
    };
    let setup = |s: &mut Scene| {
        add_lit_cube(s, "a", [0.2, 0.6, 0.3, 0.4], [0.0, 0.0, 0.2], left);
        let (l, t) = sun(Vec3::new(-0.3, -1.0, -0.5), 2.0);
        light(s, "sun", l, t);
        s.renderer.camera_3d = Some(camera);
    };
    // Drawn dim, then bright, then with a second model added.
    let mut s = scene();
    setup(&mut s);
    let first = s.render(SIZE);
    s.renderer.lighting = bright;
    let changed = s.render(SIZE);
    add_lit_cube(&mut s, "b", [0.7, 0.2, 0.2, 1.0], [0.3, 0.1, 0.0], right);
    let added = s.render(SIZE);

    let fresh = |lighting: Lighting, both: bool| {
        let mut s = scene();
        s.renderer.lighting = lighting;
        setup(&mut s);
        if both {
            add_lit_cube(&mut s, "b", [0.7, 0.2, 0.2, 1.0], [0.3, 0.1, 0.0], right);
        }
        s.render(SIZE)
    };
    assert_eq!(first, fresh(dim, false), "the first frame");
    assert_eq!(changed, fresh(bright, false), "after the lighting changed");
    assert_eq!(added, fresh(bright, true), "after a model was added");

    let at = |img: &image::RgbaImage, p: Vec3| color_at(img, &camera, p);
    let front = Vec3::new(-0.8, 0.0, 0.5);
    let (d, b) = (at(&first, front), at(&changed, front));
    println!("front face dim {d:?} bright {b:?}");
    assert!(
        b[0] > d[0] + 40 && b[1] > d[1] + 20,
        "more ambient light and exposure: {d:?} to {b:?}"
    );
    assert_eq!(
        d[3], 255,
        "an opaque surface of alpha 0.4 is written opaque"
    );
    let other = at(&added, Vec3::new(0.8, 0.0, 0.5));
    assert!(other[0] > other[2] + 60, "the added red cube: {other:?}");
}

/// Textures read the coordinate set their material names: `texCoord`
/// 1 samples `TEXCOORD_1`, and `KHR_texture_transform`'s `texCoord`
/// overrides the texture's own; a part without `TEXCOORD_1` samples set
/// 0. Here set 0 points every vertex at the red texel of a red | blue
/// texture and set 1 at the blue one, unlit, so the cube's colour says
/// which set was read.
#[test]
fn textures_read_the_coordinate_set_they_name() {
    let draw = |info: serde_json::Value, second_set: bool| {
        let mut w = Writer::new();
        w.doc["extensionsUsed"] = json!(["KHR_materials_unlit", "KHR_texture_transform"]);
        let tex = w.png_texture(
            &[255, 0, 0, 255, 0, 0, 255, 255],
            2,
            1,
            Some(json!({"magFilter": 9728, "minFilter": 9728})),
        );
        let mut info = info;
        info["index"] = json!(tex);
        let mat = w.material(json!({"pbrMetallicRoughness": {"baseColorTexture": info},
            "extensions": {"KHR_materials_unlit": {}}}));
        let (p, n, _, idx) = gltf_writer::cube(0.5);
        let set = |u: f32| -> Vec<f32> { (0..p.len() / 3).flat_map(|_| [u, 0.5]).collect() };
        let mut attributes = json!({
            "POSITION": w.floats(&p, "VEC3"),
            "NORMAL": w.floats(&n, "VEC3"),
            "TEXCOORD_0": w.floats(&set(0.25), "VEC2"),
        });
        if second_set {
            attributes["TEXCOORD_1"] = json!(w.floats(&set(0.75), "VEC2"));
        }
        let i = w.indices(&idx);
        let mesh = w.mesh(attributes, Some(i), Some(mat));
        let node = w.node(json!({"name": "cube", "mesh": mesh}));
        w.root(node);
        let model = load(&w, "sets.gltf");
        let mut s = scene();
        let m = s.renderer.add_model(&model).unwrap();
        m.instantiate(&model, &mut s.file, "c", Affine3A::IDENTITY)
            .unwrap();
        let camera = Camera3d::perspective(Vec3::new(0.0, 0.0, 3.0), Vec3::ZERO, 0.8);
        s.renderer.camera_3d = Some(camera);
        let img = s.render(SIZE);
        (model, color_at(&img, &camera, Vec3::new(0.0, 0.0, 0.5)))
    };
    let red = |c: [u8; 4]| c[0] > 200 && c[2] < 40;
    let blue = |c: [u8; 4]| c[2] > 200 && c[0] < 40;

    let (model, c) = draw(json!({}), true);
    assert_eq!(model.meshes[0].parts[0].uvs1.len(), 24);
    assert_eq!(model.materials[0].base_color_texture.unwrap().tex_coord, 0);
    assert!(red(c), "texCoord 0: {c:?}");
    let (model, c) = draw(json!({"texCoord": 1}), true);
    assert_eq!(model.materials[0].base_color_texture.unwrap().tex_coord, 1);
    assert!(blue(c), "texCoord 1: {c:?}");
    let (_, c) = draw(
        json!({"extensions": {"KHR_texture_transform": {"texCoord": 1}}}),
        true,
    );
    assert!(blue(c), "the transform's texCoord 1: {c:?}");
    let (_, c) = draw(json!({"texCoord": 1}), false);
    assert!(red(c), "texCoord 1 without TEXCOORD_1: {c:?}");
}
