//! Golden images of every primitive kind and display-file attribute,
//! rendered offscreen on whatever adapter exists (lavapipe in CI).

mod support;

use support::{H, Scene, W};

use std::f32::consts::FRAC_PI_6;

use image::RgbaImage;
use zoetrope::glam::{UVec2, Vec2};
use zoetrope::{
    Color, ImageId, LineCap, LineJoin, LineStyle, Offscreen, Primitive, Sprite, SpriteParams, Text,
};

const SKY: Color = Color::rgb(40, 60, 110);

/// An 8x8 test card: four coloured quadrants, a white top-left texel and
/// a transparent bottom-right one.
fn card() -> Vec<u8> {
    let mut px = Vec::new();
    for y in 0..8 {
        for x in 0..8 {
            let c = match (x < 4, y < 4) {
                (true, true) => [220, 40, 40, 255],
                (false, true) => [40, 200, 60, 255],
                (true, false) => [40, 80, 230, 255],
                (false, false) => [240, 220, 40, 255],
            };
            let c = if (x, y) == (0, 0) {
                [255, 255, 255, 255]
            } else if (x, y) == (7, 7) {
                [0, 0, 0, 0]
            } else {
                c
            };
            px.extend_from_slice(&c);
        }
    }
    px
}

fn quad(x: f32, y: f32, w: f32, h: f32, color: Color) -> Primitive {
    Primitive::rect(Vec2::new(x, y), Vec2::new(w, h), color)
}

fn pixel(img: &RgbaImage, x: u32, y: u32) -> [u8; 4] {
    img.get_pixel(x, y).0
}

/// Sprites at integer zoom keep exact texels; tint, flip and rotation.
#[test]
fn sprite() {
    let mut s = Scene::new(SKY);
    let card = s.renderer.add_image(&card(), UVec2::new(8, 8)).unwrap();
    let sprite = |p: SpriteParams| Primitive::Sprite(Sprite::ex(card, p));
    s.segment(
        "sprites",
        vec![
            sprite(SpriteParams {
                pos: Vec2::new(4.0, 4.0),
                size: Vec2::splat(16.0),
                ..Default::default()
            }),
            sprite(SpriteParams {
                pos: Vec2::new(28.0, 4.0),
                size: Vec2::splat(16.0),
                flip_x: true,
                tint: Color::rgb(128, 128, 128),
                ..Default::default()
            }),
            sprite(SpriteParams {
                pos: Vec2::new(56.0, 8.0),
                size: Vec2::splat(16.0),
                pivot: Vec2::splat(0.5),
                rotation: FRAC_PI_6,
                scale: Vec2::splat(1.5),
                ..Default::default()
            }),
            sprite(SpriteParams {
                pos: Vec2::new(4.0, 36.0),
                size: Vec2::new(32.0, 16.0),
                tint: Color::rgba(255, 255, 255, 128),
                ..Default::default()
            }),
        ],
    );
    let img = s.render(UVec2::new(W, H));
    // Exact texels at 2x: the white corner texel is 2x2 pixels at (4, 4).
    assert_eq!(pixel(&img, 4, 4), [255, 255, 255, 255]);
    assert_eq!(pixel(&img, 5, 5), [255, 255, 255, 255]);
    assert_eq!(pixel(&img, 6, 4), [220, 40, 40, 255]);
    // The transparent texel shows the sky.
    assert_eq!(pixel(&img, 18, 18), SKY.to_array());
    // Flipped and tinted: the white texel is now top-right, at half brightness.
    assert_eq!(pixel(&img, 43, 4), [128, 128, 128, 255]);
    support::check("sprite", &img);
}

/// Cels of a sheet: each cel of a 4-cel sheet drawn once.
#[test]
fn cel_from_atlas() {
    let mut s = Scene::new(SKY);
    let mut sheet = Vec::new();
    let colors = [
        [255, 0, 0, 255],
        [0, 255, 0, 255],
        [0, 0, 255, 255],
        [255, 255, 255, 255],
    ];
    for y in 0..16 {
        for x in 0..16 {
            let cel = (y / 8) * 2 + x / 8;
            let border = x % 8 == 0 || y % 8 == 0;
            sheet.extend_from_slice(if border {
                &[0, 0, 0, 255]
            } else {
                &colors[cel]
            });
        }
    }
    let id = s
        .renderer
        .add_sheet(&sheet, UVec2::new(16, 16), UVec2::splat(8))
        .unwrap();
    let cels = (0..4)
        .map(|cel| {
            Primitive::Sprite(Sprite::ex(
                id,
                SpriteParams {
                    pos: Vec2::new(4.0 + cel as f32 * 22.0, 20.0),
                    size: Vec2::splat(16.0),
                    cel,
                    ..Default::default()
                },
            ))
        })
        .collect();
    s.segment("cels", cels);
    let img = s.render(UVec2::new(W, H));
    for (cel, c) in colors.iter().enumerate() {
        assert_eq!(pixel(&img, 4 + cel as u32 * 22 + 8, 28), *c, "cel {cel}");
    }
    support::check("cel_from_atlas", &img);
}

/// A palette-indexed sprite takes its colours from the palette, and
/// rewriting the palette recolours it without touching the indices.
#[test]
fn palette_indexed_sprite() {
    let mut s = Scene::new(SKY);
    let mut palette = [Color::TRANSPARENT; 256];
    for (i, c) in palette.iter_mut().enumerate().skip(1) {
        let k = (i % 16) as u8;
        *c = Color::rgb(k * 16, 255 - k * 16, 128);
    }
    let pal = s.renderer.add_palette(&palette).unwrap();
    // 16x8 stripes of indices 0..16 (index 0 transparent).
    let indices: Vec<u8> = (0..8).flat_map(|_| 0..16u8).collect();
    let id = s
        .renderer
        .add_indexed(&indices, UVec2::new(16, 8), UVec2::new(16, 8), pal)
        .unwrap();
    s.segment(
        "waterfall",
        vec![Primitive::Sprite(Sprite::new(
            id,
            Vec2::new(0.0, 8.0),
            Vec2::new(96.0, 48.0),
        ))],
    );
    let before = s.render(UVec2::new(W, H));
    assert_eq!(
        pixel(&before, 2, 20),
        SKY.to_array(),
        "index 0 is transparent"
    );
    assert_eq!(pixel(&before, 6 * 5 + 2, 20), palette[5].to_array());
    support::check("palette_before", &before);
    // Cycle the palette by one step.
    let mut cycled = palette;
    cycled[1..16].rotate_left(1);
    s.renderer.set_palette(pal, &cycled);
    let after = s.render(UVec2::new(W, H));
    assert_eq!(pixel(&after, 6 * 5 + 2, 20), palette[6].to_array());
    support::check("palette_after", &after);
}

/// Concave polygon fill and wide polylines.
#[test]
fn polygon_and_polyline() {
    let mut s = Scene::new(SKY);
    let l = Primitive::polygon(
        vec![
            Vec2::new(4.0, 4.0),
            Vec2::new(40.0, 4.0),
            Vec2::new(40.0, 20.0),
            Vec2::new(20.0, 20.0),
            Vec2::new(20.0, 56.0),
            Vec2::new(4.0, 56.0),
        ],
        Color::rgb(70, 160, 60),
    );
    let zigzag = Primitive::polyline(
        vec![
            Vec2::new(48.0, 56.0),
            Vec2::new(60.0, 12.0),
            Vec2::new(72.0, 56.0),
            Vec2::new(88.0, 12.0),
        ],
        4.0,
        Color::rgb(250, 250, 250),
    );
    let veil = quad(30.0, 30.0, 40.0, 20.0, Color::rgba(255, 0, 0, 128));
    s.segment("shapes", vec![l, zigzag, veil]);
    let img = s.render(UVec2::new(W, H));
    assert_eq!(pixel(&img, 10, 10), [70, 160, 60, 255], "inside the L");
    // Half-transparent red over sky: (255 + 40) / 2, (0 + 60) / 2, (0 + 110) / 2.
    let veiled = pixel(&img, 60, 34);
    assert!(
        veiled[0].abs_diff(148) <= 2 && veiled[1].abs_diff(30) <= 2 && veiled[2].abs_diff(55) <= 2,
        "{veiled:?}"
    );
    assert_eq!(
        pixel(&img, 34, 26),
        SKY.to_array(),
        "the notch of the L is empty"
    );
    support::check("polygon_and_polyline", &img);
}

/// The even-odd rule: a self-intersecting star has a hollow centre, a
/// ring inside an outline is a hole; joins (miter, round, bevel) and caps
/// (butt, square, round) of wide polylines.
#[test]
fn even_odd_fill_joins_and_caps() {
    let mut s = Scene::new(SKY);
    let star: Vec<Vec2> = (0..5)
        .map(|i| {
            let a = (i * 2) as f32 * std::f32::consts::TAU / 5.0 - std::f32::consts::FRAC_PI_2;
            Vec2::new(18.0, 18.0) + 15.0 * Vec2::from_angle(a)
        })
        .collect();
    let frame = Primitive::polygon_with_holes(
        vec![
            Vec2::new(40.0, 4.0),
            Vec2::new(68.0, 4.0),
            Vec2::new(68.0, 32.0),
            Vec2::new(40.0, 4.0 + 28.0),
        ],
        vec![vec![
            Vec2::new(48.0, 12.0),
            Vec2::new(60.0, 12.0),
            Vec2::new(60.0, 24.0),
            Vec2::new(48.0, 24.0),
        ]],
        Color::rgb(230, 160, 40),
    );
    let mut shapes = vec![Primitive::polygon(star, Color::rgb(250, 214, 80)), frame];
    for (i, (join, cap)) in [
        (LineJoin::Miter, LineCap::Butt),
        (LineJoin::Round, LineCap::Round),
        (LineJoin::Bevel, LineCap::Square),
    ]
    .into_iter()
    .enumerate()
    {
        let x = 8.0 + i as f32 * 30.0;
        shapes.push(Primitive::polyline_ex(
            vec![
                Vec2::new(x, 58.0),
                Vec2::new(x + 8.0, 42.0),
                Vec2::new(x + 18.0, 58.0),
            ],
            5.0,
            Color::rgba(250, 250, 250, 200),
            LineStyle { join, cap },
        ));
    }
    s.segment("shapes", shapes);
    let img = s.render(UVec2::new(W, H));
    assert_eq!(
        pixel(&img, 18, 18),
        SKY.to_array(),
        "the star's centre is out"
    );
    assert_eq!(
        pixel(&img, 18, 6),
        [250, 214, 80, 255],
        "its top point is in"
    );
    assert_eq!(pixel(&img, 54, 18), SKY.to_array(), "the hole is out");
    assert_eq!(pixel(&img, 44, 18), [230, 160, 40, 255], "the frame is in");
    // Picking agrees at the same points.
    for (x, y) in [(18, 18), (18, 6), (54, 18), (44, 18)] {
        let p = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
        let drawn = pixel(&img, x, y) != SKY.to_array();
        assert_eq!(s.file.pick(p).is_some(), drawn, "({x}, {y})");
    }
    support::check("even_odd_joins_caps", &img);
}

/// Text in the shipped bitmap font, at 1x and 2x.
#[test]
fn text() {
    let mut s = Scene::new(SKY);
    s.segment(
        "text",
        vec![
            Primitive::Text(Text::new("Hello,", Vec2::new(2.0, 2.0), 8.0, Color::WHITE)),
            Primitive::Text(Text::new(
                "Meadow!",
                Vec2::new(2.0, 12.0),
                8.0,
                Color::rgb(250, 210, 60),
            )),
            Primitive::Text(Text::new(
                "ZOE",
                Vec2::new(2.0, 28.0),
                16.0,
                Color::rgb(120, 220, 255),
            )),
        ],
    );
    let img = s.render(UVec2::new(W, H));
    // 'H' at (2,2): its left stem is the cell's column 1, rows 0..7.
    assert_eq!(pixel(&img, 3, 2), [255, 255, 255, 255]);
    assert_eq!(pixel(&img, 2, 2), SKY.to_array());
    support::check("text", &img);
}

fn camera_scene(s: &mut Scene) {
    s.segment(
        "ground",
        vec![quad(0.0, 40.0, 96.0, 24.0, Color::rgb(70, 150, 60))],
    );
    s.segment(
        "house",
        vec![
            quad(30.0, 20.0, 24.0, 20.0, Color::rgb(200, 180, 150)),
            Primitive::polygon(
                vec![
                    Vec2::new(26.0, 20.0),
                    Vec2::new(58.0, 20.0),
                    Vec2::new(42.0, 8.0),
                ],
                Color::rgb(160, 40, 40),
            ),
        ],
    );
}

/// Pan, zoom and tilt; world_to_screen agrees with what is drawn.
#[test]
fn camera_pan_zoom_tilt() {
    let mut s = Scene::new(SKY);
    camera_scene(&mut s);
    s.camera.center = Vec2::new(42.0, 28.0);
    s.camera.zoom = 2.0;
    let zoomed = s.render(UVec2::new(W, H));
    let roof = s
        .camera
        .world_to_screen(Vec2::new(42.0, 14.0), UVec2::new(W, H));
    assert_eq!(
        pixel(&zoomed, roof.x as u32, roof.y as u32),
        [160, 40, 40, 255]
    );
    support::check("camera_zoom", &zoomed);
    s.camera.tilt = FRAC_PI_6;
    s.camera.zoom = 1.0;
    s.camera.center = Vec2::new(48.0, 32.0);
    let tilted = s.render(UVec2::new(W, H));
    let wall = s
        .camera
        .world_to_screen(Vec2::new(42.0, 30.0), UVec2::new(W, H));
    assert_eq!(
        pixel(&tilted, wall.x as u32, wall.y as u32),
        [200, 180, 150, 255]
    );
    support::check("camera_tilt", &tilted);
}

/// Priority decides what is on top; hidden segments are not drawn;
/// highlighted segments get an outline.
#[test]
fn priority_hidden_and_highlight() {
    let mut s = Scene::new(SKY);
    s.segment(
        "red",
        vec![quad(10.0, 10.0, 30.0, 30.0, Color::rgb(220, 40, 40))],
    );
    s.segment(
        "blue",
        vec![quad(25.0, 25.0, 30.0, 30.0, Color::rgb(40, 80, 230))],
    );
    s.segment("ghost", vec![quad(60.0, 10.0, 20.0, 20.0, Color::WHITE)]);
    s.segment(
        "tree",
        vec![quad(66.0, 40.0, 10.0, 16.0, Color::rgb(30, 110, 40))],
    );
    s.file.set_priority("red", 1).unwrap();
    s.file.set_visibility("ghost", false).unwrap();
    s.file.set_highlighting("tree", true).unwrap();
    let img = s.render(UVec2::new(W, H));
    assert_eq!(
        pixel(&img, 30, 30),
        [220, 40, 40, 255],
        "red has the higher priority"
    );
    assert_eq!(pixel(&img, 50, 50), [40, 80, 230, 255]);
    assert_eq!(pixel(&img, 70, 20), SKY.to_array(), "ghost is hidden");
    assert_eq!(
        pixel(&img, 63, 45),
        zoetrope::render::bench::HIGHLIGHT.to_array(),
        "outline left of the tree"
    );
    support::check("priority_hidden_highlight", &img);
}

/// A 96x64 virtual screen in a 160x80 target: bars left and right, the
/// picture scaled to 120x80 in the middle.
#[test]
fn letterboxing() {
    let mut s = Scene::new(SKY);
    camera_scene(&mut s);
    s.renderer.letterbox_color = Color::rgb(10, 10, 10);
    let size = UVec2::new(160, 80);
    let img = s.render(size);
    assert_eq!(pixel(&img, 5, 40), [10, 10, 10, 255], "left bar");
    assert_eq!(pixel(&img, 155, 40), [10, 10, 10, 255], "right bar");
    assert_eq!(pixel(&img, 25, 5), SKY.to_array(), "inside, sky");
    assert_eq!(pixel(&img, 80, 75), [70, 150, 60, 255], "inside, ground");
    let ground = s.camera.screen_to_world(Vec2::new(80.0, 75.0), size);
    assert!(ground.y > 40.0 && ground.y < 64.0, "{ground}");
    support::check("letterbox", &img);
}

/// 10,000 sprites of one image are one draw call.
#[test]
fn sprites_batch_into_one_draw() {
    let mut s = Scene::new(SKY);
    let card = s.renderer.add_image(&card(), UVec2::new(8, 8)).unwrap();
    let sprites = (0..10_000)
        .map(|i| {
            Primitive::Sprite(Sprite::new(
                card,
                Vec2::new((i % 90) as f32, (i / 90 % 60) as f32),
                Vec2::splat(4.0),
            ))
        })
        .collect();
    s.segment("many", sprites);
    s.segment(
        "missing",
        vec![Primitive::Sprite(Sprite::new(
            ImageId(999),
            Vec2::ZERO,
            Vec2::ONE,
        ))],
    );
    let target = Offscreen::new(&s.gpu, UVec2::new(W, H));
    // Every sprite drawn (sprites 5,400 on repeat earlier places, which
    // the cards' opaque middles would let culling drop): one draw.
    s.renderer.occlusion_culling = false;
    let stats = s
        .renderer
        .render(&s.file, &s.camera, target.view(), UVec2::new(W, H));
    assert_eq!(
        (stats.segments, stats.primitives, stats.skipped),
        (2, 10_000, 1)
    );
    assert_eq!(
        (stats.draw_calls, stats.instances, stats.culled),
        (1, 10_000, 0)
    );
    assert!(
        stats.bytes_uploaded >= 10_000 * 48,
        "{}",
        stats.bytes_uploaded
    );
}

/// Occlusion culling changes no pixel. A crowd of overlapping opaque,
/// cut-out, translucent and soft-edged sprites (translucent rims round
/// opaque middles, which hide what is under them) between shapes and
/// text renders the
/// same with it on and off under four cameras — plain, zoomed and panned
/// off the pixel grid, tilted, letterboxed into a wider target — and
/// drops sprites wherever nothing tilts.
#[test]
fn occlusion_culling_changes_no_pixel() {
    let mut s = Scene::new(SKY);
    let solid = |s: &mut Scene, c: [u8; 4]| {
        s.renderer
            .add_image(&c.repeat(4 * 4), UVec2::splat(4))
            .unwrap()
    };
    let images = [
        solid(&mut s, [200, 60, 40, 255]),
        solid(&mut s, [40, 160, 90, 255]),
        s.renderer.add_image(&card(), UVec2::new(8, 8)).unwrap(),
        solid(&mut s, [255, 255, 255, 110]),
        s.renderer
            .add_image(&soft_disc(), UVec2::splat(16))
            .unwrap(),
    ];
    // A fixed linear congruential sequence: the same crowd every run.
    let mut seed = 12_345u32;
    let mut next = move |n: u32| {
        seed = seed.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
        (seed >> 8) % n
    };
    for seg in 0..6 {
        let mut prims: Vec<Primitive> = (0..60)
            .map(|_| {
                let image = images[next(5) as usize];
                let at = Vec2::new(next(W) as f32, next(H) as f32) - 8.0;
                let size = Vec2::new(4.0 + next(40) as f32, 4.0 + next(30) as f32) * 0.75;
                Primitive::Sprite(Sprite::new(image, at, size))
            })
            .collect();
        prims.insert(
            30,
            quad(
                next(W) as f32,
                next(H) as f32,
                30.0,
                12.0,
                Color::rgb(90, 90, 20),
            ),
        );
        prims.push(Primitive::Text(Text::new(
            "HIDE",
            Vec2::new(10.0, 10.0 * seg as f32),
            8.0,
            Color::WHITE,
        )));
        s.segment(&format!("crowd{seg}"), prims);
    }
    let plain = s.camera;
    let mut zoomed = plain;
    zoomed.zoom = 1.37;
    zoomed.center += Vec2::new(7.3, -4.1);
    let mut tilted = plain;
    tilted.tilt = 0.2;
    let size = UVec2::new(W, H);
    for (name, camera, target) in [
        ("plain", plain, size),
        ("zoomed", zoomed, size),
        ("tilted", tilted, size),
        ("letterboxed", plain, UVec2::new(W * 2 + 37, H * 2)),
    ] {
        s.camera = camera;
        let mut shot = |cull: bool| {
            s.renderer.occlusion_culling = cull;
            let t = Offscreen::new(&s.gpu, target);
            let stats = s.renderer.render(&s.file, &s.camera, t.view(), target);
            (t.read(&s.gpu).unwrap(), stats)
        };
        let (all, drawn) = shot(false);
        let (culled, stats) = shot(true);
        assert!(all == culled, "{name}: culling changed the picture");
        assert_eq!(stats.instances + stats.culled, drawn.instances, "{name}");
        // Tilted, only sprites turned wholly off the target go.
        if name != "tilted" {
            assert!(stats.culled >= 20, "{name}: {stats:?}");
        }
    }
}

/// A 16x16 disc, opaque within 6.5 texels of its centre and fading to
/// nothing over the next texel.
fn soft_disc() -> Vec<u8> {
    let mut rgba = Vec::new();
    for y in 0..16 {
        for x in 0..16 {
            let d = Vec2::new(x as f32 + 0.5, y as f32 + 0.5).distance(Vec2::splat(8.0));
            rgba.extend([230, 200, 40, ((7.5 - d).clamp(0.0, 1.0) * 255.0) as u8]);
        }
    }
    rgba
}

/// Painter's order survives the depth buffer: opaque primitives drawn
/// nearest first, blended ones after, in one batch or across several.
#[test]
fn painter_order_across_opaque_and_blended() {
    let mut s = Scene::new(SKY);
    s.renderer.clear_color = Color::BLACK;
    let solid = |s: &mut Scene, c: [u8; 4]| {
        s.renderer
            .add_image(&c.repeat(4 * 4), UVec2::splat(4))
            .unwrap()
    };
    let red = solid(&mut s, [255, 0, 0, 255]);
    let green = solid(&mut s, [0, 255, 0, 255]);
    let glass = solid(&mut s, [255, 255, 255, 128]);
    let sprite = |image, x, y, side| {
        Primitive::Sprite(Sprite::new(image, Vec2::new(x, y), Vec2::splat(side)))
    };
    s.segment(
        "stack",
        vec![
            sprite(red, 0.0, 0.0, 40.0),                         // 1: back
            sprite(green, 20.0, 0.0, 40.0),                      // 2: same batch, over red
            sprite(glass, 30.0, 20.0, 40.0),                     // 3: blended over both
            quad(50.0, 30.0, 20.0, 20.0, Color::rgb(0, 0, 255)), // 4: opaque over glass
            sprite(red, 80.0, 40.0, 10.0),                       // 5: a later opaque batch
        ],
    );
    let img = s.render(UVec2::new(W, H));
    let near = |got: [u8; 4], want: [u8; 3]| {
        got.iter()
            .zip(want)
            .all(|(&g, w)| (i32::from(g) - i32::from(w)).abs() <= 2)
    };
    for (x, y, want) in [
        (10, 10, [255, 0, 0]),     // red alone
        (25, 10, [0, 255, 0]),     // green over red
        (35, 30, [128, 255, 128]), // glass over green
        (25, 50, [0, 0, 0]),       // nothing
        (45, 50, [128, 128, 128]), // glass over black
        (60, 40, [0, 0, 255]),     // blue over glass
        (85, 45, [255, 0, 0]),     // last red over blue's neighbourhood
    ] {
        let got = pixel(&img, x, y);
        assert!(
            near(got, want),
            "pixel ({x}, {y}) is {got:?}, want {want:?}"
        );
    }
}

/// A PNG on disk loads as a sheet of cels and draws its texels; a missing
/// or corrupt file is an error naming the file, and registers nothing.
#[test]
fn load_image_from_png() {
    let dir = std::env::temp_dir().join(format!("zoetrope-load-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let png = dir.join("card.png");
    RgbaImage::from_raw(8, 8, card())
        .unwrap()
        .save(&png)
        .unwrap();
    let mut s = Scene::new(SKY);
    let before = s.renderer.images().len();
    let sheet = s.renderer.load_image(&png, Some(UVec2::new(4, 4))).unwrap();
    assert_eq!(s.renderer.images().cel_size(sheet), Some(UVec2::new(4, 4)));
    let cel = |cel, x| {
        let mut sprite = Sprite::new(sheet, Vec2::new(x, 4.0), Vec2::splat(8.0));
        sprite.cel = cel;
        Primitive::Sprite(sprite)
    };
    s.segment("cels", vec![cel(0, 4.0), cel(3, 20.0)]);
    let img = s.render(UVec2::new(W, H));
    assert_eq!(pixel(&img, 4, 4), [255, 255, 255, 255]); // cel 0's white texel
    assert_eq!(pixel(&img, 6, 6), [220, 40, 40, 255]);
    assert_eq!(pixel(&img, 21, 5), [240, 220, 40, 255]); // cel 3: yellow quadrant
    assert_eq!(pixel(&img, 27, 11), SKY.to_array()); // its transparent texel

    let missing = dir.join("missing.png");
    let err = s.renderer.load_image(&missing, None).unwrap_err();
    assert!(
        err.to_string()
            .starts_with(&format!("{}: ", missing.display())),
        "{err}"
    );
    let corrupt = dir.join("corrupt.png");
    std::fs::write(&corrupt, b"\x89PNG\r\n\x1a\nnot really").unwrap();
    let err = s.renderer.load_image(&corrupt, None).unwrap_err();
    assert!(
        err.to_string()
            .starts_with(&format!("{}: ", corrupt.display())),
        "{err}"
    );
    assert_eq!(s.renderer.images().len(), before + 1);
    std::fs::remove_dir_all(&dir).ok();
}

/// A 1280x720 frame of 16x16 sprites over bands of colour, without the
/// sprites listed in `missing`.
fn crowd(missing: &[usize]) -> RgbaImage {
    let mut s = Scene::new(SKY);
    s.camera = zoetrope::Camera2d::new(1280.0, 720.0);
    let card = s.renderer.add_image(&card(), UVec2::new(8, 8)).unwrap();
    let bands = (0..6)
        .map(|i| {
            let shade = 60 + i as u8 * 30;
            quad(
                0.0,
                i as f32 * 120.0,
                1280.0,
                120.0,
                Color::rgb(shade, 150, 90),
            )
        })
        .collect();
    s.segment("bands", bands);
    let sprites = (0..300)
        .filter(|i| !missing.contains(i))
        .map(|i| {
            let at = Vec2::new((i % 20) as f32 * 62.0 + 12.0, (i / 20) as f32 * 46.0 + 8.0);
            Primitive::Sprite(Sprite::new(card, at, Vec2::splat(16.0)))
        })
        .collect();
    s.segment("sprites", sprites);
    s.render(UVec2::new(1280, 720))
}

/// A whole 1280x720 frame matches its reference, and the same frame with
/// one 16x16 sprite missing, or a 4x4 block repainted, does not: the
/// comparison allows a handful of pixels, not a fraction of the frame
/// (0.5% was 4,608 pixels, 18 sprites' worth).
#[test]
fn a_missing_sprite_fails_the_golden() {
    support::check("crowd", &crowd(&[]));
    let (why, _) = support::compare("crowd", &crowd(&[137]))
        .expect_err("a frame without sprite 137 must not match the reference");
    assert!(why.contains("pixels differ"), "{why}");
    // The sprite is 256 pixels; its transparent corner texel (2x2 pixels)
    // shows the band whether the sprite is there or not. The band shows
    // through next to the sprite's outer ring and its corner, so those
    // could be an edge a pixel over; the 14x14 interior less the 4 pixels
    // touching the corner cannot.
    let reference = support::reference("crowd").unwrap();
    let d = support::difference(&reference, &crowd(&[137]));
    assert_eq!(d.differing, 16 * 16 - 4);
    assert_eq!(d.unexplained, 14 * 14 - 4);
    // A 4x4 block of the frame repainted fails too: four pixels without
    // an edge to explain them.
    let mut patched = crowd(&[]);
    for y in 300..304 {
        for x in 600..604 {
            patched.put_pixel(x, y, image::Rgba([0, 0, 0, 255]));
        }
    }
    assert!(support::compare("crowd", &patched).is_err());
}
