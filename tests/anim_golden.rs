//! Golden images of animation: a cel clip over ticks, a palette-cycled
//! waterfall at two ticks, and a morph's in-between.

mod support;

use std::sync::Arc;

use support::{H, Scene, W};
use zoetrope::anim::{Clip, ClipPlayer, Cycle, Morph, Palette, PaletteAnimator, PlayMode, Rule};
use zoetrope::glam::{UVec2, Vec2};
use zoetrope::{Color, Primitive, Sprite};

const SKY: Color = Color::rgb(40, 60, 110);

/// A sheet of four 8x8 cels: a bar that climbs one quarter per cel, each
/// cel in its own colour.
fn sheet() -> Vec<u8> {
    let colors = [[230, 60, 60], [60, 200, 80], [70, 110, 240], [240, 210, 50]];
    let mut px = vec![0u8; 32 * 8 * 4];
    for (cel, color) in colors.iter().enumerate() {
        for y in 0..8 {
            for x in 0..8 {
                let i = ((y * 32) + cel * 8 + x) * 4;
                let lit = y >= 6 - cel * 2 && (2..6).contains(&x);
                let c = if lit { *color } else { [30, 30, 30] };
                px[i..i + 4].copy_from_slice(&[c[0], c[1], c[2], 255]);
            }
        }
    }
    px
}

/// A looping clip of 3 ticks a cel, shown after 0, 3, 6, 9 and 12 ticks.
#[test]
fn cel_clip_over_ticks() {
    let mut s = Scene::new(SKY);
    let image = s
        .renderer
        .add_sheet(&sheet(), UVec2::new(32, 8), UVec2::splat(8))
        .unwrap();
    let clip = Arc::new(Clip::uniform("climb", &[0, 1, 2, 3], 3, PlayMode::Loop));
    let mut player = ClipPlayer::new(clip);
    let mut cels = Vec::new();
    let mut strip = Vec::new();
    for tick in 0..=12 {
        if tick % 3 == 0 {
            cels.push(player.cel());
            let mut sprite = Sprite::new(
                image,
                Vec2::new(4.0 + cels.len() as f32 * 17.0 - 17.0, 24.0),
                Vec2::splat(16.0),
            );
            sprite.cel = player.cel();
            strip.push(Primitive::Sprite(sprite));
        }
        player.advance();
    }
    // The first advance only starts the clip: cel k shows for ticks 3k+1..=3k+3.
    assert_eq!(cels, [0, 0, 1, 2, 3]);
    s.segment("strip", strip);
    let img = s.render(UVec2::new(W, H));
    assert_eq!(img.get_pixel(4 + 17 * 4 + 6, 24 + 2).0, [240, 210, 50, 255]);
    support::check("anim_cels", &img);
}

/// The waterfall: index rows 16..=23 in a diagonal band; only the palette
/// moves it.
fn waterfall() -> (Vec<u8>, Palette) {
    let (w, h) = (32usize, 48usize);
    let mut indices = vec![1u8; w * h];
    for y in 0..h {
        for x in 8..24 {
            indices[y * w + x] = 16 + ((y + x / 4) % 8) as u8;
        }
    }
    let mut palette = Palette([Color::TRANSPARENT; 256]);
    palette.0[1] = Color::rgb(90, 80, 70); // rock
    for i in 0..8u8 {
        let k = i * 24;
        palette.0[16 + usize::from(i)] = Color::rgb(40 + k / 2, 90 + k / 2, 200 + k / 5);
    }
    (indices, palette)
}

/// Colour cycling at two ticks: 8 steps a second, so 15 ticks is 2 steps.
#[test]
fn palette_cycled_waterfall() {
    let mut s = Scene::new(SKY);
    let (indices, palette) = waterfall();
    let id = s.renderer.add_palette(&palette.0).unwrap();
    let image = s
        .renderer
        .add_indexed(&indices, UVec2::new(32, 48), UVec2::new(32, 48), id)
        .unwrap();
    s.segment(
        "waterfall",
        vec![Primitive::Sprite(Sprite::new(
            image,
            Vec2::new(32.0, 8.0),
            Vec2::new(32.0, 48.0),
        ))],
    );
    let mut anim = PaletteAnimator::new(palette, 60);
    anim.cycles.push(Cycle::new(16, 23, 8.0));
    let mut frames = Vec::new();
    for (tick, name) in [(0, "anim_waterfall_0"), (15, "anim_waterfall_15")] {
        let p = anim.palette(tick);
        s.renderer.set_palette(id, &p.0);
        let img = s.render(UVec2::new(W, H));
        support::check(name, &img);
        frames.push(img);
    }
    // Texel (8, 0) has index 18: at tick 15 it shows what entry 16 held.
    let texel = |img: &image::RgbaImage| img.get_pixel(32 + 8, 8).0;
    assert_eq!(texel(&frames[0]), palette.0[18].to_array());
    assert_eq!(texel(&frames[1]), palette.0[16].to_array());
    // The rock, outside the range, never changes.
    assert_eq!(frames[0].get_pixel(33, 9), frames[1].get_pixel(33, 9));
}

/// A triangle, its in-between with an octagon at t = 0.5, and the octagon.
#[test]
fn morph_inbetween() {
    let mut s = Scene::new(SKY);
    let triangle = [
        Vec2::new(0.0, -12.0),
        Vec2::new(11.0, 8.0),
        Vec2::new(-11.0, 8.0),
    ];
    let octagon: Vec<Vec2> = (0..8)
        .map(|i| {
            Vec2::from_angle(i as f32 * std::f32::consts::FRAC_PI_4 - std::f32::consts::FRAC_PI_2)
                * 13.0
        })
        .collect();
    let m = Morph::new(&triangle, &octagon, Rule::Edges).unwrap();
    assert_eq!(m.from().len(), 8);
    let at = |t: f32, x: f32, color| {
        let pts: Vec<Vec2> = m
            .at(t)
            .into_iter()
            .map(|p| p + Vec2::new(x, 32.0))
            .collect();
        Primitive::polygon(pts, color)
    };
    s.segment(
        "morph",
        vec![
            at(0.0, 16.0, Color::rgb(230, 80, 60)),
            at(0.5, 48.0, Color::rgb(200, 160, 60)),
            at(1.0, 80.0, Color::rgb(90, 200, 90)),
        ],
    );
    let img = s.render(UVec2::new(W, H));
    support::check("anim_morph", &img);
}

/// An indexed PNG brings its own colour table (tRNS alpha included) and
/// unpacks 4-bit indices; an RGB PNG or a missing file is an error naming
/// the file.
#[test]
fn palette_from_indexed_png() {
    use zoetrope::anim::IndexedImage;
    let dir = std::env::temp_dir().join(format!("zoetrope-indexed-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("sky.png");
    {
        let file = std::io::BufWriter::new(std::fs::File::create(&path).unwrap());
        let mut enc = png::Encoder::new(file, 3, 2);
        enc.set_color(png::ColorType::Indexed);
        enc.set_depth(png::BitDepth::Four);
        enc.set_palette(vec![0, 0, 0, 200, 30, 30, 30, 200, 30]);
        enc.set_trns(vec![0]);
        let mut w = enc.write_header().unwrap();
        // Rows of three 4-bit indices: 0 1 2 / 2 1 0 (padded to bytes).
        w.write_image_data(&[0x01, 0x20, 0x21, 0x00]).unwrap();
    }
    let img = IndexedImage::load(&path).unwrap();
    assert_eq!(img.size, UVec2::new(3, 2));
    assert_eq!(img.indices, [0, 1, 2, 2, 1, 0]);
    assert_eq!(img.palette.0[0], Color::TRANSPARENT);
    assert_eq!(img.palette.0[1], Color::rgb(200, 30, 30));
    assert_eq!(img.palette.0[2], Color::rgb(30, 200, 30));

    let rgb = dir.join("rgb.png");
    image::RgbImage::new(2, 2).save(&rgb).unwrap();
    let err = IndexedImage::load(&rgb).unwrap_err().to_string();
    assert!(
        err.starts_with(&format!("{}: not a palette-indexed PNG", rgb.display())),
        "{err}"
    );
    let missing = dir.join("missing.png");
    let err = IndexedImage::load(&missing).unwrap_err().to_string();
    assert!(
        err.starts_with(&format!("{}: ", missing.display())),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// A segment's tint fades everything in it, and its children.
#[test]
fn segment_tint_fades() {
    let mut s = Scene::new(Color::BLACK);
    s.segment(
        "panel",
        vec![Primitive::rect(
            Vec2::ZERO,
            Vec2::splat(40.0),
            Color::rgb(200, 100, 0),
        )],
    );
    s.segment(
        "child",
        vec![Primitive::rect(
            Vec2::new(50.0, 0.0),
            Vec2::splat(40.0),
            Color::WHITE,
        )],
    );
    s.file.set_parent("child", Some("panel")).unwrap();
    s.file
        .set_tint("panel", Color::rgba(255, 255, 255, 128))
        .unwrap();
    let img = s.render(UVec2::new(W, H));
    let near = |got: [u8; 4], want: [u8; 3]| got.iter().zip(want).all(|(&g, w)| g.abs_diff(w) <= 2);
    assert!(
        near(img.get_pixel(20, 20).0, [100, 50, 0]),
        "{:?}",
        img.get_pixel(20, 20)
    );
    assert!(
        near(img.get_pixel(70, 20).0, [128, 128, 128]),
        "{:?}",
        img.get_pixel(70, 20)
    );
}
