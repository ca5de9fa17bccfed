//! Soft 3D shadows (the `shadows` feature): goldens of a cube on a plane
//! under a sun and a spot light, with and without contact shadows; the
//! contact line of a cube resting on the ground shadowed; no acne on a
//! plane lit at 80° from its normal; determinism.

#![cfg(feature = "shadows")]

#[path = "support/gltf.rs"]
mod gltf_writer;
mod support;

use gltf_writer::Writer;
use image::RgbaImage;
use serde_json::json;
use support::Scene;
use support::lights::{aimed, spot, sun};
use zoetrope::Camera3d;
use zoetrope::Color;
use zoetrope::Primitive;
use zoetrope::glam::{Affine3A, Quat, UVec2, Vec2, Vec3, Vec4};
use zoetrope::model::{Material, MeshPart, Model};
use zoetrope::render::Shadows3d;
use zoetrope::{Light, LightKind};

const SIZE: UVec2 = UVec2::new(320, 240);
const SKY: Color = Color::rgb(30, 40, 60);

/// Adds a cube of side 2h and base colour `rgba` to the renderer and
/// the file as `name` at `t`.
fn add_cube(s: &mut Scene, name: &str, h: f32, rgba: [f32; 4], t: Affine3A) {
    let mut w = Writer::new();
    let mat = w.material(json!({"pbrMetallicRoughness": {
        "baseColorFactor": rgba, "metallicFactor": 0, "roughnessFactor": 0.8}}));
    let mesh = w.cube(h, Some(mat));
    let n = w.node(json!({"name": "cube", "mesh": mesh}));
    w.root(n);
    let model = Model::from_bytes(&w.embedded(), "cube.gltf", None).unwrap();
    let meshes = s.renderer.add_model(&model).unwrap();
    meshes.instantiate(&model, &mut s.file, name, t).unwrap();
}

/// Red crates of side 1 at their centres, named.
fn add_crates(s: &mut Scene, crates: &[(&str, Vec3)]) {
    for &(name, at) in crates {
        add_cube(
            s,
            name,
            0.5,
            [0.85, 0.2, 0.15, 1.0],
            Affine3A::from_translation(at),
        );
    }
}

/// A pale ground slab whose top is y = 0, `half` to each side.
fn add_ground(s: &mut Scene, half: f32) {
    let t = Affine3A::from_scale_rotation_translation(
        Vec3::new(half, 0.05, half),
        Quat::IDENTITY,
        Vec3::new(0.0, -0.05, 0.0),
    );
    add_cube(s, "ground", 1.0, [0.8, 0.8, 0.75, 1.0], t);
}

fn add_light(s: &mut Scene, name: &str, light: Light, t: Affine3A) {
    s.segment(name, vec![Primitive::Light(light)]);
    s.file.set_transform(name, t).unwrap();
}

/// A light at `at` shining towards `to` (lights shine down their −Z).
/// The test scene: a red cube resting on the ground, a sun from the
/// upper left and a spot light from the right.
fn cube_on_plane(contact: bool) -> (Scene, Camera3d) {
    let mut s = Scene::new(SKY);
    add_ground(&mut s, 4.0);
    add_cube(
        &mut s,
        "box",
        0.5,
        [0.85, 0.2, 0.15, 1.0],
        Affine3A::from_rotation_translation(Quat::from_rotation_y(0.5), Vec3::new(0.0, 0.5, 0.0)),
    );
    add_light(
        &mut s,
        "sun",
        sun(0.03, 1.2),
        aimed(Vec3::new(-3.0, 4.0, 1.0), Vec3::ZERO),
    );
    add_light(
        &mut s,
        "spot",
        spot(0.15, 12.0),
        aimed(Vec3::new(2.5, 2.5, 2.0), Vec3::new(-0.7, 0.0, -0.6)),
    );
    // A thin tile lying on the ground: a contact the maps are too
    // coarse for.
    add_cube(
        &mut s,
        "tile",
        1.0,
        [0.2, 0.45, 0.8, 1.0],
        Affine3A::from_scale_rotation_translation(
            Vec3::new(0.3, 0.02, 0.2),
            Quat::from_rotation_y(-0.3),
            Vec3::new(1.1, 0.02, 0.6),
        ),
    );
    // Pebbles: small contacts too.
    for (i, (x, z)) in [(0.3f32, 1.2f32), (0.55, 1.0), (-0.6, 1.1)]
        .iter()
        .enumerate()
    {
        add_cube(
            &mut s,
            &format!("pebble{i}"),
            0.06,
            [0.9, 0.8, 0.3, 1.0],
            Affine3A::from_rotation_translation(
                Quat::from_rotation_y(*x * 3.0),
                Vec3::new(*x, 0.06, *z),
            ),
        );
    }
    // Coarse maps (a cheap setting: 256², drawn at half that since the
    // sun's four cascades and the spot make five), where contact shadows
    // show most.
    s.renderer.shadows_3d = Shadows3d {
        contact,
        map_size: 256,
        ..Shadows3d::default()
    };
    let camera = Camera3d::perspective(Vec3::new(0.8, 2.6, 4.2), Vec3::new(-0.3, 0.2, -0.2), 0.8);
    s.renderer.camera_3d = Some(camera);
    (s, camera)
}

/// Where a world point lands on the `SIZE` target, in pixels.
fn pixel_of(camera: &Camera3d, p: Vec3) -> Vec2 {
    let ndc = camera.clip_from_world(SIZE).project_point3(p);
    Vec2::new(
        (ndc.x + 1.0) * 0.5 * SIZE.x as f32,
        (1.0 - ndc.y) * 0.5 * SIZE.y as f32,
    )
}

fn luma(img: &RgbaImage, q: Vec2) -> f32 {
    let p = img.get_pixel(q.x as u32, q.y as u32).0;
    0.2126 * f32::from(p[0]) + 0.7152 * f32::from(p[1]) + 0.0722 * f32::from(p[2])
}

fn dump(name: &str, img: &RgbaImage) {
    if std::env::var_os("ZOETROPE_DUMP").is_some() {
        img.save(format!("/tmp/{name}.png")).unwrap();
    }
}

/// The test scene, with and without contact shadows: the sun's hard
/// shadow falls to the right, the large spot light's softer one to the
/// upper left (looked at).
#[test]
fn cube_on_plane_goldens() {
    for (contact, name) in [
        (true, "shadows_3d_cube"),
        (false, "shadows_3d_cube_no_contact"),
    ] {
        let (mut s, _) = cube_on_plane(contact);
        let img = s.render(SIZE);
        dump(name, &img);
        support::check(name, &img);
    }
}

/// The same scene renders bit-identically twice (a fresh renderer each).
#[test]
fn deterministic() {
    let a = cube_on_plane(true).0.render(SIZE);
    let b = cube_on_plane(true).0.render(SIZE);
    assert!(a == b, "two renders of one scene differ");
}

/// Where the spot and the sun are hidden by the cube the ground is
/// darker than where nothing is in the way: both lights' maps work.
#[test]
fn both_lights_cast() {
    let (mut s, camera) = cube_on_plane(true);
    let lit = s.render(SIZE);
    s.file.set_visibility("box/cube", false).unwrap();
    let bare = s.render(SIZE);
    // Behind the cube from each light, on the ground: a unit from the
    // cube's centre, away from the light.
    let behind = |from: Vec3| Vec3::new(-from.x, 0.0, -from.z).normalize();
    for (light, at) in [
        ("sun", Vec3::new(-3.0, 4.0, 1.0)),
        ("spot", Vec3::new(2.5, 2.5, 2.0)),
    ] {
        let q = pixel_of(&camera, behind(at));
        let (shadowed, open) = (luma(&lit, q), luma(&bare, q));
        println!("{light}: {shadowed} under the cube's shadow, {open} without the cube");
        assert!(shadowed < open * 0.85, "{light}: {shadowed} vs {open}");
    }
}

/// A scene for the contact line: a cube resting exactly on the ground,
/// the sun from +x at 35° above the horizon, the camera on the shadow
/// side.
fn resting_cube(maps: bool, contact: bool) -> (Scene, Camera3d) {
    let mut s = Scene::new(SKY);
    add_ground(&mut s, 4.0);
    add_cube(
        &mut s,
        "box",
        0.5,
        [0.85, 0.2, 0.15, 1.0],
        Affine3A::from_translation(Vec3::new(0.0, 0.5, 0.0)),
    );
    let e = 35f32.to_radians();
    let at = Vec3::new(e.cos(), e.sin(), 0.0) * 5.0;
    add_light(&mut s, "sun", sun(0.01, 3.0), aimed(at, Vec3::ZERO));
    s.renderer.shadows_3d = Shadows3d {
        enabled: maps,
        contact,
        ..Shadows3d::default()
    };
    let camera = Camera3d::perspective(Vec3::new(-3.0, 2.0, 1.5), Vec3::new(0.0, 0.3, 0.0), 0.8);
    s.renderer.camera_3d = Some(camera);
    (s, camera)
}

/// Contact shadows: with the maps off, the ground along the base of the
/// cube's shaded side is dark with contact shadows and lit without;
/// on the lit side it is lit either way.
#[test]
fn contact_line_is_shadowed() {
    let lit_ground =
        |img: &RgbaImage, camera: &Camera3d| luma(img, pixel_of(camera, Vec3::new(-0.8, 0.0, 1.2)));
    let mut results = Vec::new();
    for (maps, contact) in [(false, true), (false, false), (true, true)] {
        let (mut s, camera) = resting_cube(maps, contact);
        let img = s.render(SIZE);
        dump(&format!("resting_{maps}_{contact}"), &img);
        let open = lit_ground(&img, &camera);
        let line: Vec<f32> = [-0.53, -0.56, -0.6]
            .iter()
            .flat_map(|&x| {
                [-0.3, 0.0, 0.3].map(|z| luma(&img, pixel_of(&camera, Vec3::new(x, 0.0, z))))
            })
            .collect();
        let worst = line.iter().cloned().fold(0.0, f32::max);
        println!("maps {maps} contact {contact}: lit ground {open}, contact line at most {worst}");
        results.push((open, worst));
    }
    let (open, worst) = results[0];
    assert!(
        worst < open * 0.6,
        "contact shadows: the line {worst} against {open}"
    );
    let (open, worst) = results[1];
    assert!(
        worst > open * 0.9,
        "no contact shadows, no maps: the line {worst} is lit like {open}"
    );
    let (open, worst) = results[2];
    assert!(
        worst < open * 0.6,
        "maps and contact: the line {worst} against {open}"
    );
}

/// No acne: a plane lit 80° from its normal (the sun 10° above the
/// horizon), from two sides, under a camera looking across it: no pixel
/// of the lit plane is darker than 98% of the median of its 5x5
/// neighbourhood, with contact shadows on and off (without the normal
/// offset it fails at 88%).
#[test]
fn no_acne_at_grazing_light() {
    for contact in [true, false] {
        for azimuth in [0.3f32, 2.2] {
            let mut s = Scene::new(SKY);
            add_ground(&mut s, 6.0);
            let e = 10f32.to_radians();
            let at = Vec3::new(azimuth.cos() * e.cos(), e.sin(), azimuth.sin() * e.cos()) * 5.0;
            add_light(&mut s, "sun", sun(0.01, 6.0), aimed(at, Vec3::ZERO));
            s.renderer.shadows_3d = Shadows3d {
                contact,
                ..Shadows3d::default()
            };
            let camera =
                Camera3d::perspective(Vec3::new(0.0, 2.0, 5.0), Vec3::new(0.0, 0.0, 0.0), 0.9);
            s.renderer.camera_3d = Some(camera);
            let img = s.render(SIZE);
            dump(&format!("acne_{contact}_{azimuth}"), &img);
            // The ground's pixels well inside its edges.
            let mut checked = 0;
            let mut worst = f32::MAX;
            for y in 2..SIZE.y - 2 {
                for x in 2..SIZE.x - 2 {
                    let mut around = Vec::new();
                    let mut ground = true;
                    for dy in -2i32..=2 {
                        for dx in -2i32..=2 {
                            let p = img.get_pixel((x as i32 + dx) as u32, (y as i32 + dy) as u32);
                            ground &= p.0[..3] != SKY.to_array()[..3];
                            around.push(luma(
                                &img,
                                Vec2::new((x as i32 + dx) as f32, (y as i32 + dy) as f32),
                            ));
                        }
                    }
                    if !ground {
                        continue;
                    }
                    let v = luma(&img, Vec2::new(x as f32, y as f32));
                    around.sort_by(f32::total_cmp);
                    let median = around[around.len() / 2];
                    checked += 1;
                    worst = worst.min(v / median.max(1.0));
                    // The issue asks for 90%; held to 98% (the faint
                    // rings of a receiver-plane bias with the wrong sign
                    // reached 97%).
                    assert!(
                        v >= 0.98 * median,
                        "contact {contact}, azimuth {azimuth}: pixel ({x}, {y}) {v} against its neighbours' median {median}"
                    );
                }
            }
            println!(
                "contact {contact}, azimuth {azimuth}: {checked} pixels, darkest {worst:.3} of its neighbours' median"
            );
            assert!(checked > 20_000, "{checked} ground pixels checked");
        }
    }
}

/// A point light's six maps: the cube's shadow falls on every side of
/// it, away from the light, whichever face of the light's cube sees it.
#[test]
fn point_light_casts_all_round() {
    let mut s = Scene::new(SKY);
    add_ground(&mut s, 4.0);
    for (i, (x, z)) in [(1.2, 0.0), (-1.2, 0.0), (0.0, 1.2), (0.0, -1.2)]
        .iter()
        .enumerate()
    {
        add_cube(
            &mut s,
            &format!("c{i}"),
            0.25,
            [0.5, 0.5, 0.5, 1.0],
            Affine3A::from_translation(Vec3::new(*x, 0.25, *z)),
        );
    }
    let mut light = Light::new(LightKind::Point, 20.0);
    light.radius = 0.05;
    add_light(
        &mut s,
        "bulb",
        light,
        Affine3A::from_translation(Vec3::new(0.0, 1.0, 0.0)),
    );
    let camera = Camera3d::perspective(Vec3::new(0.0, 6.0, 0.01), Vec3::ZERO, 1.0);
    s.renderer.camera_3d = Some(camera);
    let img = s.render(SIZE);
    dump("point_light", &img);
    for (x, z) in [(2.0f32, 0.0f32), (-2.0, 0.0), (0.0, 2.0), (0.0, -2.0)] {
        let behind = luma(&img, pixel_of(&camera, Vec3::new(x, 0.0, z)));
        // As far from the light, but beside the cube's shadow.
        let beside = luma(
            &img,
            pixel_of(
                &camera,
                Vec3::new(x * 0.7 + z * 0.7, 0.0, z * 0.7 + x * 0.7),
            ),
        );
        println!("({x}, {z}): {behind} behind a cube, {beside} beside");
        assert!(behind < beside * 0.7, "({x}, {z}): {behind} vs {beside}");
    }
}

/// PCSS: a slab 1 unit over the ground under a sun straight above casts
/// an edge whose penumbra widens with the sun's angular radius θ as the
/// geometry says: from the last point that sees none of the sun to the
/// first that sees all of it is 2·h·tan θ (h the height, 1.05 to the
/// slab's top), measured from straight above (240 pixels a unit) as where
/// the ground leaves the umbra's shade and where it reaches the lit
/// shade (a display value is not linear in light, so a 10%-90% width
/// would be skewed towards the lit side). Within 30%, narrower: the
/// filter's 16 taps reach 0.77 to 0.9 of its radius along an axis, so
/// the faintest tails are not sampled.
#[test]
fn penumbra_widens_with_the_light() {
    let mut widths = Vec::new();
    for radius in [0.02f32, 0.05, 0.1] {
        let mut s = Scene::new(SKY);
        add_ground(&mut s, 4.0);
        let slab = Affine3A::from_scale_rotation_translation(
            Vec3::new(1.0, 0.05, 1.0),
            Quat::IDENTITY,
            Vec3::new(0.0, 1.0, 0.0),
        );
        add_cube(&mut s, "slab", 1.0, [0.3, 0.3, 0.3, 1.0], slab);
        add_light(
            &mut s,
            "sun",
            sun(radius, 3.0),
            aimed(Vec3::new(0.0, 5.0, 0.0), Vec3::ZERO),
        );
        s.renderer.shadows_3d = Shadows3d {
            contact: false,
            ..Shadows3d::default()
        };
        let mut camera =
            Camera3d::orthographic(Vec3::new(1.0, 0.5, 0.0), Vec3::new(1.0, 0.0, 0.0), 2.0);
        camera.up = Vec3::NEG_Z;
        s.renderer.camera_3d = Some(camera);
        // Four times the usual size, so a pixel (1/240) is a small part
        // of the narrowest penumbra measured.
        let img = s.render(SIZE * 4);
        dump(&format!("penumbra_{radius}"), &img);
        // Along the row through z = 0, from under the slab out past its
        // edge at x = 1 (the slab's bottom is 0.95 up).
        let row: Vec<(f32, f32)> = (0..=400)
            .map(|k| {
                let x = 0.5 + k as f32 * 0.0025;
                (
                    x,
                    luma(&img, pixel_of(&camera, Vec3::new(x, 0.0, 0.0)) * 4.0),
                )
            })
            .collect();
        let dark = row[0].1;
        let lit = row[row.len() - 1].1;
        let first = |level: f32| {
            row.iter()
                .find(|(_, v)| *v >= level)
                .map(|(x, _)| *x)
                .unwrap()
        };
        let width = first(lit - 2.0) - first(dark + 2.0);
        let expected = 2.0 * 1.05 * radius.tan();
        println!(
            "radius {radius}: penumbra {width:.3} (geometry {expected:.3}), dark {dark} lit {lit}"
        );
        widths.push((width, expected));
    }
    for (width, expected) in &widths[1..] {
        assert!(
            *width <= *expected && *width > expected * 0.7,
            "penumbra {width} against {expected}"
        );
    }
    assert!(
        widths[0].0 < widths[1].0 && widths[1].0 < widths[2].0,
        "{widths:?}"
    );
}

/// Renders `s` into `target`: the frame's draw calls and its pixels.
fn frame_into(s: &mut Scene, target: &zoetrope::Offscreen) -> (u32, RgbaImage) {
    let stats = s.renderer.render(&s.file, &s.camera, target.view(), SIZE);
    (stats.draw_calls, target.read(&s.gpu).unwrap())
}

/// While nothing the maps see changes, a frame draws no map again and
/// looks the same; moving a light draws them anew, moving the camera
/// only those that follow it; kept or not, the picture is a fresh
/// renderer's.
#[test]
fn still_scenes_keep_their_maps() {
    let (mut s, _) = cube_on_plane(true);
    let target = zoetrope::Offscreen::new(&s.gpu, SIZE);
    let frame = |s: &mut Scene| frame_into(s, &target);
    let (first, a) = frame(&mut s);
    let (second, b) = frame(&mut s);
    assert!(second < first, "{second} draw calls, then {first}");
    assert!(a == b, "the kept maps drew the same picture");
    s.file
        .set_transform(
            "spot",
            aimed(Vec3::new(2.0, 2.5, 2.0), Vec3::new(-0.7, 0.0, -0.6)),
        )
        .unwrap();
    let (third, c) = frame(&mut s);
    // Only the spot's map is drawn again.
    assert!(
        second < third && third < first,
        "{second} < {third} < {first}"
    );
    assert!(c != b, "the moved spot moved its shadow");
    // And the kept frame is the frame a fresh renderer draws.
    let (mut fresh, _) = cube_on_plane(true);
    fresh
        .file
        .set_transform(
            "spot",
            aimed(Vec3::new(2.0, 2.5, 2.0), Vec3::new(-0.7, 0.0, -0.6)),
        )
        .unwrap();
    let d = fresh.render(SIZE);
    let (kept, e) = frame(&mut s);
    assert!(kept < first);
    assert!(d == e && c == e, "kept maps against fresh ones");
    // A camera move redraws the sun's cascades and the prepass, not the
    // spot's map; the picture is a fresh renderer's.
    let mut camera = s.renderer.camera_3d.unwrap();
    camera.orbit(0.2, 0.0);
    s.renderer.camera_3d = Some(camera);
    fresh.renderer.camera_3d = Some(camera);
    let (moved, f) = frame(&mut s);
    assert!(kept < moved && moved < first, "{kept} < {moved} < {first}");
    assert!(f == fresh.render(SIZE), "kept spot map against a fresh one");
}

/// A mesh given a new shape (`Renderer::reshape_mesh`, as skinning does)
/// has its shadows drawn anew, though no segment changed: the frame is
/// a fresh renderer's with the same shape, not last frame's maps.
#[test]
fn a_reshaped_mesh_redraws_its_shadows() {
    // The box stretched to twice its height, in both renderers.
    let stretch = |s: &mut Scene| {
        let Some(&[Primitive::Mesh { mesh, .. }]) = s.file.primitives("box/cube") else {
            panic!("the box is one mesh");
        };
        let positions: Vec<Vec3> = s
            .renderer
            .meshes()
            .get(mesh)
            .unwrap()
            .positions
            .iter()
            .map(|p| *p * Vec3::new(1.0, 2.0, 1.0))
            .collect();
        let part = MeshPart {
            positions,
            ..MeshPart::default()
        };
        s.renderer.reshape_mesh(mesh, &part).unwrap();
    };
    let (mut s, _) = cube_on_plane(true);
    let target = zoetrope::Offscreen::new(&s.gpu, SIZE);
    let frame = |s: &mut Scene| frame_into(s, &target);
    let (first, _) = frame(&mut s);
    let (kept, before) = frame(&mut s);
    assert!(kept < first, "{kept} draw calls, then {first}");
    stretch(&mut s);
    let (redrawn, after) = frame(&mut s);
    assert!(redrawn > kept, "{redrawn} draw calls after {kept}");
    assert!(after != before, "the taller box casts a longer shadow");
    let (mut fresh, _) = cube_on_plane(true);
    stretch(&mut fresh);
    assert!(after == fresh.render(SIZE), "against a fresh renderer's");
}

/// A UV sphere of radius `r`: `rings` x `segments` quads, smooth normals,
/// counter-clockwise seen from outside.
fn sphere(r: f32, rings: u32, segments: u32) -> MeshPart {
    let mut part = MeshPart::default();
    for i in 0..=rings {
        let v = i as f32 / rings as f32 * std::f32::consts::PI;
        for j in 0..=segments {
            let u = j as f32 / segments as f32 * std::f32::consts::TAU;
            let n = Vec3::new(v.sin() * u.cos(), v.cos(), v.sin() * u.sin());
            part.positions.push(n * r);
            part.normals.push(n);
        }
    }
    let row = segments + 1;
    for i in 0..rings {
        for j in 0..segments {
            let (a, b) = (i * row + j, (i + 1) * row + j);
            part.indices.extend([a, a + 1, b, a + 1, b + 1, b]);
        }
    }
    part.bounds = zoetrope::mesh::Aabb::of(&part.positions);
    part
}

/// No acne on a curved surface: a sphere resting on the ground under a
/// sun 40° up, seen from the side: on the part of the sphere the sun
/// lights squarely (n·l over 0.3, found by casting each pixel's ray at
/// the sphere), no pixel is darker than 90% of its 5x5 neighbours'
/// median (the sphere's own shading changes far less than that over 5
/// pixels).
#[test]
fn no_acne_on_a_sphere() {
    // A soft sun (PCSS) and a hard one (placed at the vertices, where a
    // curved surface's normal offset is interpolated).
    for radius in [0.02, 0.0] {
        acne_free_sphere(radius);
    }
}

fn acne_free_sphere(radius: f32) {
    let mut s = Scene::new(SKY);
    let paint = Material {
        base_color: Vec4::new(0.8, 0.8, 0.8, 1.0),
        roughness: 0.9,
        ..Material::default()
    };
    add_ground(&mut s, 4.0);
    let ball = Model::of_parts("ball", vec![sphere(0.5, 48, 96)], paint);
    let meshes = s.renderer.add_model(&ball).unwrap();
    let centre = Vec3::Y * 0.5;
    meshes
        .instantiate(
            &ball,
            &mut s.file,
            "ball",
            Affine3A::from_translation(centre),
        )
        .unwrap();
    let mut sun = Light::new(LightKind::Directional, 3.0);
    sun.radius = radius;
    let e = 40f32.to_radians();
    let to_sun = Vec3::new(e.cos() * 0.8, e.sin(), e.cos() * 0.6).normalize();
    add_light(&mut s, "sun", sun, aimed(to_sun * 5.0, Vec3::ZERO));
    let camera = Camera3d::perspective(Vec3::new(0.6, 1.0, 2.2), centre, 0.7);
    s.renderer.camera_3d = Some(camera);
    let size = UVec2::new(320, 240);
    let img = s.render(size);
    dump("sphere", &img);
    let luma = |x: u32, y: u32| {
        let p = img.get_pixel(x, y).0;
        0.2126 * f32::from(p[0]) + 0.7152 * f32::from(p[1]) + 0.0722 * f32::from(p[2])
    };
    let mut checked = 0;
    for y in 2..size.y - 2 {
        for x in 2..size.x - 2 {
            // Every pixel of the 5x5 block on the squarely lit sphere.
            let lit = (-2i32..=2).all(|dy| {
                (-2i32..=2).all(|dx| {
                    let q = zoetrope::glam::Vec2::new(
                        (x as i32 + dx) as f32 + 0.5,
                        (y as i32 + dy) as f32 + 0.5,
                    );
                    let (o, d) = camera.ray(q, size);
                    let oc = o - centre;
                    let b = oc.dot(d);
                    let disc = b * b - (oc.length_squared() - 0.25);
                    disc > 0.0 && {
                        let n = (o + d * (-b - disc.sqrt()) - centre).normalize();
                        n.dot(to_sun) > 0.3
                    }
                })
            });
            if !lit {
                continue;
            }
            let mut around: Vec<f32> = (-2i32..=2)
                .flat_map(|dy| (-2i32..=2).map(move |dx| (dx, dy)))
                .map(|(dx, dy)| luma((x as i32 + dx) as u32, (y as i32 + dy) as u32))
                .collect();
            around.sort_by(f32::total_cmp);
            let median = around[12];
            let v = luma(x, y);
            checked += 1;
            assert!(
                v >= 0.9 * median,
                "radius {radius}: ({x}, {y}): {v} against its neighbours' median {median}"
            );
        }
    }
    println!("radius {radius}: {checked} pixels of the lit sphere checked");
    assert!(checked > 3000, "{checked}");
}

/// Where shadows are worked out (see the 3D pass's `shadow_reach`): a
/// flat lawn under a sun, alone, draws exactly as with shadows off (it
/// can shadow nothing, so nothing reads the maps); with crates on it,
/// a crate floating over another darkens the lower one's top (a convex
/// crate reads the maps where another's shadow may reach it), while the
/// lawn far from every crate stays exactly as without shadows.
#[test]
fn shadows_fall_only_where_casters_reach() {
    let scene = |crates: bool, shadows: bool| {
        let mut s = Scene::new(SKY);
        let lawn = Model::of_part("lawn", MeshPart::plane(12.0, 12.0), Color::rgb(96, 150, 70));
        s.renderer.place_model(&lawn, &mut s.file, "lawn").unwrap();
        if crates {
            add_crates(
                &mut s,
                &[
                    ("high", Vec3::new(0.0, 2.5, 0.0)),
                    ("low", Vec3::new(0.0, 0.5, 0.0)),
                    ("alone", Vec3::new(2.0, 0.5, 0.0)),
                ],
            );
        }
        add_light(
            &mut s,
            "sun",
            sun(0.01, 3.0),
            aimed(Vec3::new(0.2, 5.0, 0.1), Vec3::ZERO),
        );
        s.renderer.shadows_3d.enabled = shadows;
        let camera = Camera3d::perspective(Vec3::new(0.0, 5.0, 6.0), Vec3::new(0.5, 0.5, 0.0), 0.9);
        s.renderer.camera_3d = Some(camera);
        (s.render(SIZE), camera)
    };
    let (lone, _) = scene(false, true);
    let (bare, _) = scene(false, false);
    assert!(lone == bare, "a lone lawn drew otherwise with shadows on");
    let (lit, camera) = scene(true, true);
    let (open, _) = scene(true, false);
    dump("reach_crates", &lit);
    let low = pixel_of(&camera, Vec3::new(0.0, 1.0, 0.2));
    let alone = pixel_of(&camera, Vec3::new(2.0, 1.0, 0.2));
    let (under, top) = (luma(&lit, low), luma(&lit, alone));
    println!("the low crate's top {under}, the lone crate's {top}");
    assert!(under < top * 0.6, "{under} against {top}");
    assert!((top - luma(&open, alone)).abs() < 2.0);
    for corner in [Vec3::new(-3.0, 0.0, 1.5), Vec3::new(4.0, 0.0, -2.0)] {
        let q = pixel_of(&camera, corner);
        let (x, y) = (q.x as u32, q.y as u32);
        assert_eq!(lit.get_pixel(x, y), open.get_pixel(x, y), "{corner}");
    }
}

/// A hard sun (radius 0: its shadows placed at the vertices and read by
/// one comparison) over a wide ground seen from low down, so its
/// cascades are several: a crate near the camera and one far off each
/// shadow the ground behind them, sharply (from the umbra's shade to the
/// lit ground within a few pixels), while a shadowed spot light in the
/// same tiles still casts its own shadow through the general path.
#[test]
fn a_hard_sun_casts_near_and_far_beside_a_spot() {
    let scene = |crates: bool| {
        let mut s = Scene::new(SKY);
        add_ground(&mut s, 20.0);
        if crates {
            add_crates(
                &mut s,
                &[
                    ("near", Vec3::new(0.0, 0.5, 6.0)),
                    ("far", Vec3::new(0.0, 0.5, -10.0)),
                ],
            );
            add_cube(
                &mut s,
                "lamp_post",
                0.25,
                [0.3, 0.3, 0.8, 1.0],
                Affine3A::from_translation(Vec3::new(4.0, 0.25, 2.0)),
            );
        }
        add_light(
            &mut s,
            "sun",
            sun(0.0, 2.5),
            aimed(Vec3::new(3.0, 4.0, 0.0), Vec3::ZERO),
        );
        add_light(
            &mut s,
            "spot",
            spot(0.05, 30.0),
            aimed(Vec3::new(4.0, 3.0, 4.0), Vec3::new(4.0, 0.0, 0.0)),
        );
        s.renderer.shadows_3d = Shadows3d {
            contact: false,
            ..Shadows3d::default()
        };
        let camera =
            Camera3d::perspective(Vec3::new(0.0, 5.0, 11.0), Vec3::new(0.0, 0.0, -1.0), 0.9);
        s.renderer.camera_3d = Some(camera);
        (s, camera)
    };
    let (mut with, camera) = scene(true);
    let lit = with.render(SIZE);
    let bare = scene(false).0.render(SIZE);
    dump("hard_sun", &lit);
    // Behind each crate from the sun (shining along -x, 4 down for 3
    // across), on the ground.
    for (what, at) in [
        ("near", Vec3::new(-0.9, 0.0, 6.0)),
        ("far", Vec3::new(-0.9, 0.0, -10.0)),
        ("spot's post", Vec3::new(4.0, 0.0, 1.2)),
    ] {
        let q = pixel_of(&camera, at);
        let (shadowed, open) = (luma(&lit, q), luma(&bare, q));
        println!("{what}: {shadowed} in the shadow, {open} without the crates");
        assert!(shadowed < open * 0.8, "{what}: {shadowed} vs {open}");
    }
    // Across the near crate's shadow edge on the ground, along x at its
    // middle: umbra to lit within 4 pixels (PCSS's narrowest filter
    // alone spreads it over more at this map's texels).
    let row: Vec<f32> = (0..SIZE.x)
        .map(|x| {
            luma(
                &lit,
                Vec2::new(x as f32, pixel_of(&camera, Vec3::new(-1.0, 0.0, 6.0)).y),
            )
        })
        .collect();
    let open = luma(&bare, pixel_of(&camera, Vec3::new(-3.0, 0.0, 6.0)));
    let dark = luma(&lit, pixel_of(&camera, Vec3::new(-0.9, 0.0, 6.0)));
    let left = pixel_of(&camera, Vec3::new(-2.5, 0.0, 6.0)).x as usize;
    let right = pixel_of(&camera, Vec3::new(-0.9, 0.0, 6.0)).x as usize;
    let within = |lo: f32, hi: f32| {
        row[left..=right]
            .iter()
            .filter(|v| **v > lo && **v < hi)
            .count()
    };
    let edge = within(dark + 0.1 * (open - dark), open - 0.1 * (open - dark));
    println!("near crate's edge: {edge} pixels between {dark} and {open}");
    assert!(edge <= 4, "{edge} pixels in the edge");
}

/// A mesh is drawn only in the tiles it can land in: a lone crate on a
/// lawn under a sun cuts the frame into five tiles round its shadow's
/// rectangle; the lawn is drawn in all five, the crate only in the one
/// over it, and its shadow map once: 7 draw calls (11 if every tile drew
/// every mesh), the crate and its shadow drawn all the same.
#[test]
fn meshes_are_drawn_only_in_the_tiles_they_reach() {
    let mut s = Scene::new(SKY);
    let lawn = Model::of_part("lawn", MeshPart::plane(12.0, 12.0), Color::rgb(96, 150, 70));
    s.renderer.place_model(&lawn, &mut s.file, "lawn").unwrap();
    add_crates(&mut s, &[("crate", Vec3::new(0.0, 0.5, 0.0))]);
    add_light(
        &mut s,
        "sun",
        sun(0.0, 3.0),
        aimed(Vec3::new(2.0, 5.0, 1.0), Vec3::ZERO),
    );
    let camera = Camera3d::perspective(Vec3::new(0.0, 5.0, 6.0), Vec3::ZERO, 0.9);
    s.renderer.camera_3d = Some(camera);
    let target = zoetrope::Offscreen::new(&s.gpu, SIZE);
    let (calls, img) = frame_into(&mut s, &target);
    assert_eq!(calls, 7);
    // The crate's shadow on the lawn, away from the sun, and the lawn
    // beyond it.
    let shade = luma(&img, pixel_of(&camera, Vec3::new(-0.7, 0.0, -0.4)));
    let open = luma(&img, pixel_of(&camera, Vec3::new(-3.0, 0.0, -2.0)));
    assert!(shade < open * 0.8, "{shade} vs {open}");
    let top = luma(&img, pixel_of(&camera, Vec3::new(0.0, 1.0, 0.0)));
    assert!(top > open * 0.5, "the crate's top {top}");
}
