//! View culling: a frame drawn from what the spatial index says is in
//! view is the frame drawn from every segment, pixel for pixel, through
//! pans, zooms, tilts, edits, parents, highlights, interpolation and the
//! screen layer, while it encodes a fraction of the segments.

mod support;

use support::Scene;

use image::RgbaImage;
use zoetrope::glam::{Affine3A, UVec2, Vec2, Vec3};
use zoetrope::{Attributes, Camera2d, Color, LineJoin, LineStyle, Primitive, Sprite};

const SIZE: UVec2 = UVec2::new(320, 180);

/// A small deterministic generator (the test must repeat).
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> u32 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 33) as u32
    }
    fn below(&mut self, n: u32) -> u32 {
        self.next() % n
    }
    fn unit(&mut self) -> f32 {
        self.below(10_000) as f32 / 10_000.0
    }
}

fn colour(r: &mut Lcg) -> Color {
    Color::rgba(
        r.below(256) as u8,
        r.below(256) as u8,
        r.below(256) as u8,
        [255, 255, 160][r.below(3) as usize],
    )
}

/// One of the primitive kinds, about `at`.
fn thing(r: &mut Lcg, card: zoetrope::ImageId, at: Vec2) -> Primitive {
    match r.below(5) {
        0 => Primitive::Sprite(Sprite::new(card, at, Vec2::splat(4.0 + r.below(12) as f32))),
        1 => Primitive::circle(at, 2.0 + r.below(8) as f32, colour(r)),
        2 => Primitive::rect(
            at,
            Vec2::new(3.0 + r.below(20) as f32, 2.0 + r.below(6) as f32),
            colour(r),
        ),
        // A sharp mitred corner reaches well past the points' bounds.
        3 => Primitive::polyline_ex(
            vec![at, at + Vec2::new(12.0, 1.5), at + Vec2::new(0.0, 3.0)],
            2.0 + r.below(3) as f32,
            colour(r),
            LineStyle {
                join: LineJoin::Miter,
                ..LineStyle::default()
            },
        ),
        _ => Primitive::text("zoetrope", at, 6.0 + r.below(6) as f32, colour(r)),
    }
}

/// A world 40 screens wide of 3,000 segments, some in groups under a
/// turned parent, some highlighted, hidden, interpolated; and a HUD.
fn world(s: &mut Scene) -> Vec<String> {
    let card = s
        .renderer
        .add_image(&[200u8, 90, 40, 255].repeat(64), UVec2::new(8, 8))
        .unwrap();
    let mut r = Lcg(7);
    let mut names = Vec::new();
    for g in 0..20 {
        let group = format!("group{g}");
        s.file.put(&group, []);
        let at = Vec3::new(r.below(2400) as f32, r.below(700) as f32, 0.0);
        s.file
            .set_transform(
                &group,
                Affine3A::from_translation(at) * Affine3A::from_rotation_z(r.unit() * 6.0),
            )
            .unwrap();
    }
    for i in 0..3000 {
        let name = format!("s{i}");
        let at = Vec2::new(r.below(2400) as f32, r.below(700) as f32);
        let prims: Vec<Primitive> = (0..1 + r.below(3))
            .map(|_| thing(&mut r, card, at))
            .collect();
        s.file.put(&name, prims);
        match r.below(20) {
            0 => s.file.set_highlighting(&name, true).unwrap(),
            1 => s.file.set_visibility(&name, false).unwrap(),
            2 | 3 => {
                let group = format!("group{}", r.below(20));
                s.file.set_parent(&name, Some(&group)).unwrap();
                let local = Vec3::new(
                    r.below(200) as f32 - 100.0,
                    r.below(200) as f32 - 100.0,
                    0.0,
                );
                s.file
                    .set_transform(&name, Affine3A::from_translation(local - at.extend(0.0)))
                    .unwrap();
            }
            4 => s.file.set_priority(&name, r.below(5) as i32 - 2).unwrap(),
            _ => {}
        }
        names.push(name);
    }
    // Ten movers, interpolated between two far places.
    for i in 0..10 {
        let name = format!("mover{i}");
        s.file
            .put(&name, [Primitive::circle(Vec2::ZERO, 6.0, Color::WHITE)]);
        s.file.set_interpolated(&name, true).unwrap();
        s.file.begin_tick();
        s.file
            .set_transform(
                &name,
                Affine3A::from_translation(Vec3::new(100.0 + 60.0 * i as f32, 80.0, 0.0)),
            )
            .unwrap();
        s.file.begin_tick();
        s.file
            .set_transform(
                &name,
                Affine3A::from_translation(Vec3::new(2000.0 - 60.0 * i as f32, 300.0, 0.0)),
            )
            .unwrap();
    }
    // Just right of the first view, its points' bounds outside the view
    // (and its margin), its mitred tip inside, 1.93 widths past the joint.
    let spike = Primitive::polyline_ex(
        vec![
            Vec2::new(370.6, 79.65),
            Vec2::new(332.0, 90.0),
            Vec2::new(370.6, 100.35),
        ],
        10.0,
        Color::rgb(250, 250, 0),
        LineStyle {
            join: LineJoin::Miter,
            ..LineStyle::default()
        },
    );
    let on_top = Attributes {
        priority: 10,
        ..Attributes::default()
    };
    s.file.put_with("spike", on_top, [spike]);
    let hud = Primitive::text("score 12", Vec2::splat(4.0), 8.0, Color::WHITE);
    s.file.put_with("hud", Attributes::screen_layer(), [hud]);
    names
}

fn frame(s: &mut Scene, culled: bool) -> (RgbaImage, u32) {
    s.renderer.view_culling = culled;
    let target = zoetrope::Offscreen::new(&s.gpu, SIZE);
    let stats = s.renderer.render(&s.file, &s.camera, target.view(), SIZE);
    (target.read(&s.gpu).unwrap(), stats.segments)
}

fn check_same(s: &mut Scene, what: &str) -> (u32, u32) {
    let (culled, drawn) = frame(s, true);
    let (all, every) = frame(s, false);
    let (again, _) = frame(s, true);
    let differing =
        |a: &RgbaImage, b: &RgbaImage| a.pixels().zip(b.pixels()).filter(|(x, y)| x != y).count();
    assert_eq!(
        differing(&culled, &all),
        0,
        "{what}: culled frame differs from the whole one"
    );
    assert_eq!(
        differing(&again, &all),
        0,
        "{what}: culled again after a whole frame differs"
    );
    (drawn, every)
}

#[test]
fn culled_frames_equal_whole_frames() {
    let mut s = Scene::new(Color::rgb(30, 40, 60));
    let names = world(&mut s);
    s.camera = Camera2d::new(SIZE.x as f32, SIZE.y as f32);
    let mut r = Lcg(99);
    let views = [
        (Vec2::new(160.0, 90.0), 1.0, 0.0),
        (Vec2::new(900.0, 350.0), 2.0, 0.0),
        (Vec2::new(1200.0, 300.0), 0.5, 0.4),
        (Vec2::new(2300.0, 650.0), 1.5, -1.1),
        (Vec2::new(600.0, 200.0), 3.0, 2.5),
        (Vec2::new(1500.0, 200.0), 0.25, 0.0),
    ];
    let mut fewer = 0;
    for (step, &(center, zoom, tilt)) in views.iter().enumerate() {
        s.camera.center = center;
        s.camera.zoom = zoom;
        s.camera.tilt = tilt;
        s.renderer.alpha = [0.0, 0.5, 1.0][step % 3];
        // Edits between frames: moves, replacements, deletes, hides.
        for _ in 0..40 {
            let name = &names[r.below(names.len() as u32) as usize];
            let at = Vec3::new(r.below(2400) as f32, r.below(700) as f32, 0.0);
            let _ = match r.below(4) {
                0 => s.file.set_transform(name, Affine3A::from_translation(at)),
                1 => s
                    .file
                    .replace_with(
                        name,
                        [Primitive::rect(
                            at.truncate(),
                            Vec2::splat(9.0),
                            Color::BLACK,
                        )],
                    )
                    .map(drop),
                2 => s.file.set_visibility(name, r.below(2) == 0),
                _ => s.file.delete(name),
            };
        }
        let (drawn, every) = check_same(&mut s, &format!("view {step}"));
        if drawn * 4 < every {
            fewer += 1;
        }
    }
    assert!(
        fewer >= 3,
        "culling left most segments in most views ({fewer} of 6 drew under a quarter)"
    );
}

/// A grid of cubes on a floor under a sun, seen from low down one side:
/// most of the grid is outside the frustum.
fn orchard(
    s: &mut Scene,
) -> (
    Vec<String>,
    zoetrope::model::ModelMeshes,
    zoetrope::model::Model,
) {
    use zoetrope::model::{Material, MeshPart, Model};
    let model = Model::of_parts("cube", vec![MeshPart::cube(0.4)], Material::default());
    let meshes = s.renderer.add_model(&model).unwrap();
    let mut names = Vec::new();
    for i in 0..24 {
        for j in 0..24 {
            let name = format!("c{i}.{j}");
            let at = Vec3::new(i as f32 * 2.0 - 24.0, 0.4, j as f32 * -2.0);
            meshes
                .instantiate(&model, &mut s.file, &name, Affine3A::from_translation(at))
                .unwrap();
            names.push(format!("{name}/cube"));
        }
    }
    s.file.put(
        "sun",
        [Primitive::Light(zoetrope::Light::sun(Vec3::new(
            0.3, -1.0, -0.4,
        )))],
    );
    (names, meshes, model)
}

fn frame_3d(s: &mut Scene, culled: bool) -> (RgbaImage, usize) {
    s.renderer.view_culling = culled;
    let meshes = s
        .renderer
        .encode_for(&s.file, &s.camera, SIZE)
        .meshes()
        .len();
    (frame(s, culled).0, meshes)
}

#[test]
fn culled_3d_frames_equal_whole_frames() {
    let mut s = Scene::new(Color::rgb(90, 140, 200));
    // Shadow maps are fitted to the casters drawn, so only without them
    // is the picture the same to the pixel (shadows are tested below).
    #[cfg(feature = "shadows")]
    {
        s.renderer.shadows_3d.enabled = false;
    }
    let (names, _, _) = orchard(&mut s);
    let mut r = Lcg(7);
    let views = [
        (Vec3::new(-20.0, 6.0, -2.0), Vec3::new(-20.0, 0.0, -6.0)),
        (Vec3::new(0.0, 30.0, 20.0), Vec3::new(0.0, 0.0, -20.0)),
        (Vec3::new(10.0, 8.0, -30.0), Vec3::new(10.0, 0.0, -34.0)),
        (Vec3::new(10.0, 1.5, -10.0), Vec3::new(30.0, 0.0, -30.0)),
        (Vec3::new(-5.0, 2.0, -50.0), Vec3::new(-5.0, 0.0, -60.0)),
    ];
    let mut fewer = 0;
    for (step, &(eye, target)) in views.iter().enumerate() {
        s.renderer.camera_3d = Some(zoetrope::Camera3d::perspective(eye, target, 0.9));
        for _ in 0..30 {
            let name = &names[r.below(names.len() as u32) as usize];
            let at = Vec3::new(
                r.below(48) as f32 - 24.0,
                0.4 + r.unit(),
                -(r.below(48) as f32),
            );
            let _ = match r.below(3) {
                0 => s.file.set_transform(name, Affine3A::from_translation(at)),
                1 => s.file.set_visibility(name, r.below(2) == 0),
                _ => s.file.delete(name),
            };
        }
        let (culled, drawn) = frame_3d(&mut s, true);
        let (all, every) = frame_3d(&mut s, false);
        let differing = culled
            .pixels()
            .zip(all.pixels())
            .filter(|(a, b)| a != b)
            .count();
        assert_eq!(
            differing, 0,
            "view {step}: culled 3D frame differs ({drawn} of {every})"
        );
        assert!(drawn <= every);
        if drawn * 4 < every {
            fewer += 1;
        }
    }
    assert!(fewer >= 3, "the frustum kept most cubes in most views");
    assert!(fewer < views.len(), "one view sees the whole grid");
}

#[cfg(feature = "shadows")]
#[test]
fn a_caster_outside_the_frustum_still_throws_its_shadow_in() {
    use zoetrope::model::{Material, MeshPart, Model};
    let mut s = Scene::new(Color::rgb(90, 140, 200));
    let cube = Model::of_parts("cube", vec![MeshPart::cube(1.0)], Material::default());
    let m = s.renderer.add_model(&cube).unwrap();
    let boxed = |half: Vec3, at: Vec3| {
        Affine3A::from_scale_rotation_translation(half, Default::default(), at)
    };
    // Ground in tiles, so what is in view is a few of them.
    for i in 0..8 {
        for j in 0..8 {
            let at = Vec3::new(i as f32 * 5.0 - 17.5, -0.1, j as f32 * 5.0 - 17.5);
            let tile = boxed(Vec3::new(2.5, 0.1, 2.5), at);
            m.instantiate(&cube, &mut s.file, &format!("tile{i}.{j}"), tile)
                .unwrap();
        }
    }
    // Well to the left of the view, the sun low from the left: its
    // shadow lies across the ground the camera looks at.
    let tower = boxed(Vec3::new(0.5, 4.0, 0.5), Vec3::new(-9.0, 4.0, 0.0));
    m.instantiate(&cube, &mut s.file, "tower", tower).unwrap();
    // Far down the other way: no shadow of it can reach the view.
    let post = boxed(Vec3::splat(0.5), Vec3::new(9.0, 0.5, 15.0));
    m.instantiate(&cube, &mut s.file, "post", post).unwrap();
    s.file.put(
        "sun",
        [Primitive::Light(zoetrope::Light::sun(Vec3::new(
            1.0, -0.5, 0.0,
        )))],
    );
    s.renderer.camera_3d = Some(zoetrope::Camera3d::perspective(
        Vec3::new(0.0, 6.0, 0.5),
        Vec3::ZERO,
        0.7,
    ));
    let has = |s: &mut Scene, x: f32| {
        let frame = s.renderer.encode_for(&s.file, &s.camera, SIZE);
        frame
            .meshes()
            .iter()
            .any(|m| (m.world.translation.x - x).abs() < 1e-3)
    };
    let (culled, drawn) = frame_3d(&mut s, true);
    s.renderer.view_culling = true;
    assert!(
        has(&mut s, -9.0),
        "the tower is drawn (into the shadow map)"
    );
    assert!(!has(&mut s, 9.0), "the post is not");
    let (all, every) = frame_3d(&mut s, false);
    assert_eq!(every, 66);
    assert!(drawn < 20, "{drawn} of {every} meshes drawn");
    // The shadow crosses the middle of the picture; the lit floor is
    // beside it. Both frames show it.
    let luma = |img: &RgbaImage, x: u32, y: u32| {
        let p = img.get_pixel(x, y).0;
        p[0] as u32 + p[1] as u32 + p[2] as u32
    };
    for img in [&culled, &all] {
        let (shade, lit) = (
            luma(img, SIZE.x / 2, SIZE.y / 2),
            luma(img, SIZE.x / 2, SIZE.y / 8),
        );
        assert!(shade * 2 < lit, "shadow {shade} against lit {lit}");
    }
    // Turned away from the sun's side, the tower is left out.
    s.file.put(
        "sun",
        [Primitive::Light(zoetrope::Light::sun(Vec3::new(
            -1.0, -0.5, 0.0,
        )))],
    );
    s.renderer.view_culling = true;
    assert!(
        !has(&mut s, -9.0),
        "a caster that cannot shadow the view is culled"
    );
}
