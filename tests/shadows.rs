//! Soft 2D shadows (the `shadows` feature): goldens of a point light over
//! three occluders (small and large light) and a spot light; the
//! penumbra's width against the geometry; determinism; the field's pass
//! count; the composite's tiles against the light map's filtering; a
//! letterboxed viewport.

#![cfg(feature = "shadows")]

mod support;

use image::RgbaImage;
use zoetrope::glam::{Affine3A, UVec2, Vec2, Vec3, vec2};
use zoetrope::render::Shadows2d;
use zoetrope::{Camera2d, Color, DisplayFile, Gpu, Offscreen, Primitive, Renderer};
use zoetrope::{Light, LightKind};

const SIZE: UVec2 = UVec2::new(320, 180);

fn light(kind: LightKind, radius: f32) -> Primitive {
    let mut l = Light::new(kind, 1.0);
    l.radius = radius;
    Primitive::Light(l)
}

/// A display file of a `color` floor the size of the target.
fn floor_of(color: Color) -> DisplayFile {
    let mut file = DisplayFile::new();
    file.put(
        "floor",
        [Primitive::rect(Vec2::ZERO, SIZE.as_vec2(), color)],
    );
    file
}

/// A pale floor.
fn floor() -> DisplayFile {
    floor_of(Color::rgb(230, 226, 214))
}

/// A pale floor and three occluders (a square, a disc, a triangle), and
/// `light` at `at`, turned by `angle`.
fn three_occluders(light: Primitive, at: Vec2, angle: f32) -> DisplayFile {
    let mut file = floor();
    file.put(
        "square",
        [Primitive::rect(
            vec2(150.0, 40.0),
            vec2(24.0, 24.0),
            Color::rgb(70, 90, 160),
        )],
    );
    file.put(
        "disc",
        [Primitive::circle(
            vec2(120.0, 130.0),
            14.0,
            Color::rgb(160, 70, 60),
        )],
    );
    file.put(
        "triangle",
        [Primitive::polygon(
            vec![vec2(220.0, 100.0), vec2(250.0, 140.0), vec2(205.0, 145.0)],
            Color::rgb(60, 140, 80),
        )],
    );
    for name in ["square", "disc", "triangle"] {
        file.set_casts_shadow(name, true).unwrap();
    }
    file.put("light", [light]);
    file.set_transform(
        "light",
        Affine3A::from_translation(at.extend(0.0)) * Affine3A::from_rotation_z(angle),
    )
    .unwrap();
    file
}

fn render(gpu: &Gpu, file: &DisplayFile, shadows: Shadows2d) -> (RgbaImage, u32) {
    let mut r = Renderer::new(gpu, zoetrope::render::OFFSCREEN_FORMAT);
    r.shadows = shadows;
    let target = Offscreen::new(gpu, SIZE);
    let camera = Camera2d::new(SIZE.x as f32, SIZE.y as f32);
    r.render(file, &camera, target.view(), SIZE);
    (target.read(gpu).unwrap(), r.shadow_field_passes())
}

fn gpu() -> Gpu {
    Gpu::headless().expect("a graphics adapter (install mesa-vulkan-drivers)")
}

#[test]
fn point_light_over_three_occluders() {
    let gpu = gpu();
    let at = vec2(90.0, 70.0);
    let (hard, passes) = render(
        &gpu,
        &three_occluders(light(LightKind::Point, 0.0), at, 0.0),
        Shadows2d::default(),
    );
    support::check("shadows_point_hard", &hard);
    let (soft, _) = render(
        &gpu,
        &three_occluders(light(LightKind::Point, 12.0), at, 0.0),
        Shadows2d::default(),
    );
    support::check("shadows_point_soft", &soft);
    // 80x45 texels at a quarter of the resolution: the 3 jumps (the
    // first seeding from the mask) that know clearances to 7 texels, as far as a ray across
    // open ground needs (the diagonal over 16, 5.7) and more than the
    // light's radius (0).
    assert_eq!(passes, 3, "three jumps, the first seeding");
    assert!(passes as f32 <= 80f32.log2() + 2.0);
}

#[test]
fn spot_light() {
    let gpu = gpu();
    let l = support::lights::spot(6.0, 1.0);
    // At the top left, turned to shine down and to the right.
    let file = three_occluders(Primitive::Light(l), vec2(60.0, 10.0), -0.9);
    let (image, _) = render(&gpu, &file, Shadows2d::default());
    support::check("shadows_spot", &image);
}

#[test]
fn the_same_scene_renders_the_same_twice() {
    let gpu = gpu();
    let file = three_occluders(light(LightKind::Point, 12.0), vec2(90.0, 70.0), 0.0);
    let (a, _) = render(&gpu, &file, Shadows2d::default());
    let (b, _) = render(&gpu, &file, Shadows2d::default());
    assert!(a == b, "two renders of one scene differ");
}

/// The composite leaves out the tiles (8x8 texels at a quarter, 32x32
/// pixels) where the light map is 1, but the light map is filtered: a
/// pixel by a tile's edge takes in the texel across it. A box whose hard
/// shadow falls straight down, its sides on tile edges: the pixels just
/// outside it, in tiles with no shaded texel, are dimmed as filtering
/// says, and the next ones are left as drawn.
#[test]
fn the_composite_reaches_past_a_shaded_tile() {
    let gpu = gpu();
    let mut file = floor_of(Color::WHITE);
    // x 128..192: field texels 32..48, tile columns 4 and 5.
    file.put(
        "box",
        [Primitive::rect(
            vec2(128.0, 40.0),
            vec2(64.0, 20.0),
            Color::BLACK,
        )],
    );
    file.set_casts_shadow("box", true).unwrap();
    // A directional light shines down the screen.
    file.put("sun", [light(LightKind::Directional, 0.0)]);
    let (image, _) = render(&gpu, &file, Shadows2d::default());
    // The light map holds display values: 1 lit, ambient 0.4 encoded in
    // the shadow (a white floor shows them as they are).
    let shade = (0.4f32.powf(1.0 / 2.2) * 255.0).round() / 255.0;
    let expect = |shaded_weight: f32| 255.0 * (1.0 - shaded_weight * (1.0 - shade));
    for y in [100, 140, 170] {
        let red = |x: u32| f32::from(image.get_pixel(x, y)[0]);
        // Pixel centres x + 0.5 over 4 pixels a texel: 127.5 is 0.375 of
        // a texel past the lit centre at 31.5 toward the shaded at 32.5.
        for (x, w) in [(126, 0.125), (127, 0.375), (192, 0.375), (193, 0.125)] {
            assert!(
                (red(x) - expect(w)).abs() <= 3.0,
                "pixel ({x}, {y}): {} where filtering gives {}",
                red(x),
                expect(w)
            );
        }
        assert_eq!(red(124), 255.0, "lit ground is left as drawn");
        assert_eq!(red(196), 255.0, "lit ground is left as drawn");
        assert!((red(160) - 255.0 * shade).abs() <= 2.0, "in the shadow");
    }
}

/// Where most tiles are shaded (a lamp of short range in the dark), the
/// composite goes over the whole viewport at once from the frame after
/// the share is read back; where most are lit, tile by tile. Either way
/// the frame is the same to the bit: a lit pixel is multiplied by 1.
#[test]
fn a_mostly_shaded_frame_is_composited_whole() {
    let gpu = gpu();
    let target = Offscreen::new(&gpu, SIZE);
    let camera = Camera2d::new(SIZE.x as f32, SIZE.y as f32);
    let mut lamp = Light::new(LightKind::Point, 1.0);
    lamp.radius = 4.0;
    lamp.range = Some(70.0);
    for (light, whole) in [
        (Primitive::Light(lamp), true),
        (light(LightKind::Point, 4.0), false),
    ] {
        let file = three_occluders(light, vec2(90.0, 70.0), 0.0);
        let mut r = Renderer::new(&gpu, zoetrope::render::OFFSCREEN_FORMAT);
        r.render(&file, &camera, target.view(), SIZE);
        let tiled = target.read(&gpu).unwrap();
        assert_eq!(r.shadow_shaded_share(), None, "nothing read back yet");
        // Read back by now (reading the target waited for the GPU).
        r.render(&file, &camera, target.view(), SIZE);
        let share = r.shadow_shaded_share().expect("the share is read back");
        assert_eq!(share >= 2.0 / 3.0, whole, "share {share}");
        assert!(
            target.read(&gpu).unwrap() == tiled,
            "share {share}: frames differ"
        );
    }
}

/// Letterboxed into a wider target (the virtual screen 40 pixels in from
/// each side), the lit frame is the same frame, moved: field, light map
/// and composite tiles follow the viewport, not the target.
#[test]
fn shadows_follow_a_letterboxed_viewport() {
    let gpu = gpu();
    let file = three_occluders(light(LightKind::Point, 12.0), vec2(90.0, 70.0), 0.0);
    let (plain, _) = render(&gpu, &file, Shadows2d::default());
    let wide = UVec2::new(SIZE.x + 80, SIZE.y);
    let mut r = Renderer::new(&gpu, zoetrope::render::OFFSCREEN_FORMAT);
    r.letterbox_color = Color::rgb(255, 0, 255);
    let target = Offscreen::new(&gpu, wide);
    let camera = Camera2d::new(SIZE.x as f32, SIZE.y as f32);
    r.render(&file, &camera, target.view(), wide);
    let boxed = target.read(&gpu).unwrap();
    assert_eq!(
        boxed.get_pixel(10, 90).0,
        [255, 0, 255, 255],
        "the letterbox"
    );
    let moved = image::imageops::crop_imm(&boxed, 40, 0, SIZE.x, SIZE.y).to_image();
    assert!(plain == moved, "the letterboxed frame is another picture");
}

/// Without lights the pass does nothing: the picture is the plain one.
#[test]
fn no_light_no_pass() {
    let gpu = gpu();
    let mut file = three_occluders(light(LightKind::Point, 0.0), Vec2::ZERO, 0.0);
    file.delete("light").unwrap();
    let (lit, passes) = render(&gpu, &file, Shadows2d::default());
    let (plain, _) = render(
        &gpu,
        &file,
        Shadows2d {
            enabled: false,
            ..Default::default()
        },
    );
    assert_eq!(passes, 0);
    assert!(lit == plain);
    let _ = Vec3::ZERO;
}

/// A point light of radius `r` level with the end of a thin wall 60
/// pixels away; the light reaching the column 240 pixels from the light,
/// down from the wall's shadow edge (fraction of the light, 0..1).
fn profile_behind_a_wall(gpu: &Gpu, r: f32) -> Vec<f32> {
    let mut file = floor_of(Color::WHITE);
    file.put(
        "wall",
        [Primitive::rect(
            vec2(100.0, 0.0),
            vec2(4.0, 100.0),
            Color::BLACK,
        )],
    );
    file.set_casts_shadow("wall", true).unwrap();
    file.put("light", [light(LightKind::Point, r)]);
    file.set_transform(
        "light",
        Affine3A::from_translation(Vec3::new(40.0, 100.0, 0.0)),
    )
    .unwrap();
    let shadows = Shadows2d {
        ambient: Vec3::ZERO,
        resolution: 1.0,
        ..Default::default()
    };
    let (image, _) = render(gpu, &file, shadows);
    // The composite multiplies display values by the light's; white
    // floor: the pixel is the light, encoded.
    (0..SIZE.y)
        .map(|y| (f32::from(image.get_pixel(280, y)[0]) / 255.0).powf(2.2))
        .collect()
}

/// Where `profile` first rises through `level`, interpolated.
fn crossing(profile: &[f32], level: f32) -> f32 {
    let i = profile
        .windows(2)
        .position(|w| w[0] < level && w[1] >= level)
        .expect("the profile crosses the level");
    i as f32 + (level - profile[i]) / (profile[i + 1] - profile[i])
}

/// The penumbra (where part of the light is hidden) is as wide as the
/// light's radius times how much farther the receiver is than the
/// occluder: R · (d_r − d_b) / d_b, within 15%, for three radii.
#[test]
fn penumbra_width_follows_the_geometry() {
    let gpu = gpu();
    let (d_r, d_b) = (240.0, 60.0);
    for r in [4.0, 8.0, 12.0] {
        let profile = profile_behind_a_wall(&gpu, r);
        // Dark under the wall's shadow, lit well below it.
        assert!(profile[60] < 0.02, "{r}: {}", profile[60]);
        assert!(profile[170] > 0.98, "{r}: {}", profile[170]);
        // The estimate is linear across the penumbra: its middle half
        // spans half of it.
        let width = 2.0 * (crossing(&profile, 0.75) - crossing(&profile, 0.25));
        let geometric = r * (d_r - d_b) / d_b;
        assert!(
            (width / geometric - 1.0).abs() <= 0.15,
            "radius {r}: penumbra {width:.1} px, geometry says {geometric:.1}"
        );
    }
}

/// Occlusion culling and 2D shadows together: culling drops sprites
/// that opaque ones hide, which moves the instances the shadow mask
/// draws; an occluder hidden under an opaque sprite still casts. The
/// frame with culling on equals the frame with it off, pixel for pixel,
/// and culling dropped sprites.
#[test]
fn culling_keeps_the_shadow_mask() {
    let gpu = gpu();
    let mut r = Renderer::new(&gpu, zoetrope::render::OFFSCREEN_FORMAT);
    let solid = |r: &mut Renderer, c: [u8; 4]| r.add_image(&c.repeat(16), UVec2::splat(4)).unwrap();
    let (red, green, post) = (
        solid(&mut r, [200, 60, 40, 255]),
        solid(&mut r, [40, 160, 90, 255]),
        solid(&mut r, [90, 70, 50, 255]),
    );
    let mut file = floor();
    // Sprites that a wall over them hides (culled), then occluders: a
    // post under the wall (hidden, casting) and posts in the open.
    let sprite =
        |image, at: Vec2, size: Vec2| Primitive::Sprite(zoetrope::Sprite::new(image, at, size));
    let hidden: Vec<Primitive> = (0..12)
        .map(|k| {
            let image = if k % 2 == 0 { red } else { green };
            let at = vec2(20.0 + (k % 4) as f32 * 10.0, 20.0 + (k / 4) as f32 * 10.0);
            sprite(image, at, vec2(8.0, 8.0))
        })
        .collect();
    file.put("hidden", hidden);
    file.put(
        "buried post",
        [sprite(post, vec2(40.0, 40.0), vec2(6.0, 6.0))],
    );
    let posts: Vec<Primitive> = (0..6)
        .map(|k| {
            let at = vec2(150.0 + k as f32 * 22.0, 60.0 + (k % 3) as f32 * 30.0);
            sprite(post, at, vec2(8.0, 14.0))
        })
        .collect();
    file.put("posts", posts);
    file.put("wall", [sprite(green, vec2(15.0, 15.0), vec2(50.0, 40.0))]);
    // The wall itself casts nothing: what falls beyond it is the buried
    // post's shadow.
    for name in ["buried post", "posts"] {
        file.set_casts_shadow(name, true).unwrap();
    }
    file.put("light", [light(LightKind::Point, 6.0)]);
    file.set_transform(
        "light",
        Affine3A::from_translation(Vec3::new(120.0, 100.0, 0.0)),
    )
    .unwrap();
    let camera = Camera2d::new(SIZE.x as f32, SIZE.y as f32);
    let mut shot = |cull: bool| {
        r.occlusion_culling = cull;
        let target = Offscreen::new(&gpu, SIZE);
        let stats = r.render(&file, &camera, target.view(), SIZE);
        (target.read(&gpu).unwrap(), stats)
    };
    let (all, _) = shot(false);
    let (culled, stats) = shot(true);
    assert!(stats.culled >= 12, "{stats:?}");
    assert!(all == culled, "culling changed the lit picture");
    // And the posts cast: just behind the last post, away from the
    // light, the floor is darker than the open floor near the light.
    let red_at = |x, y| i32::from(culled.get_pixel(x, y).0[0]);
    let (shade, open) = (red_at(270, 128), red_at(100, 40));
    assert!(
        shade < open - 40,
        "{shade} in the shadow, {open} in the open"
    );
    // The post under the wall casts past the wall's corner.
    let buried = red_at(5, 15);
    assert!(
        buried < open - 40,
        "{buried} beyond the wall, {open} in the open"
    );
}
