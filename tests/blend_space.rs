//! Where colours blend: in display space on a linear target (the default,
//! colours as authored), in linear light on an sRGB one. Opaque pixels
//! are the same in both; a half-transparent white over black is 128 in
//! display space and 188 (sRGB of 0.5) in linear light; each has its
//! golden image.

mod support;

use support::{H, W};
use zoetrope::glam::{UVec2, Vec2};
use zoetrope::{Camera2d, Color, DisplayFile, Gpu, Offscreen, Primitive, Renderer, Sprite};

/// A black and a green ground, a half-white square and a soft red sprite
/// over both, and an opaque blue disc: drawn into a target of `format`.
fn draw(format: zoetrope::wgpu::TextureFormat) -> image::RgbaImage {
    let gpu = Gpu::headless().expect("a graphics adapter");
    let mut renderer = Renderer::new(&gpu, format);
    renderer.clear_color = Color::BLACK;
    let glow: Vec<u8> = (0..16)
        .flat_map(|i| [255, 40, 40, (i * 17) as u8])
        .collect();
    let glow = renderer.add_image(&glow, UVec2::new(16, 1)).unwrap();
    let mut file = DisplayFile::new();
    file.put(
        "ground",
        [Primitive::rect(
            Vec2::new(48.0, 0.0),
            Vec2::new(48.0, 64.0),
            Color::rgb(40, 160, 60),
        )],
    );
    file.put(
        "veil",
        [Primitive::rect(
            Vec2::new(8.0, 8.0),
            Vec2::new(80.0, 16.0),
            Color::rgba(255, 255, 255, 128),
        )],
    );
    file.put(
        "glow",
        [Primitive::Sprite(Sprite::new(
            glow,
            Vec2::new(8.0, 32.0),
            Vec2::new(80.0, 12.0),
        ))],
    );
    file.put(
        "disc",
        [Primitive::circle(
            Vec2::new(48.0, 54.0),
            6.0,
            Color::rgb(40, 60, 220),
        )],
    );
    let size = UVec2::new(W, H);
    let target = Offscreen::with_format(&gpu, size, format);
    renderer.render(
        &file,
        &Camera2d::new(W as f32, H as f32),
        target.view(),
        size,
    );
    target.read(&gpu).unwrap()
}

#[test]
fn display_space_and_linear_light() {
    use zoetrope::wgpu::TextureFormat;
    let display = draw(TextureFormat::Rgba8Unorm);
    let linear = draw(TextureFormat::Rgba8UnormSrgb);
    support::check("blend_display_space", &display);
    support::check("blend_linear_light", &linear);
    let px = |img: &image::RgbaImage, x, y| img.get_pixel(x, y).0;
    // Half white over black.
    let over_black = (px(&display, 20, 16)[0], px(&linear, 20, 16)[0]);
    assert!((127..=129).contains(&over_black.0), "{over_black:?}");
    assert!((186..=190).contains(&over_black.1), "{over_black:?}");
    // Opaque pixels: the same in both.
    assert_eq!(px(&display, 48, 54), px(&linear, 48, 54));
    assert_eq!(px(&display, 70, 60), px(&linear, 70, 60));
    assert_eq!(px(&display, 70, 60), [40, 160, 60, 255]);
    // Clear colour and untouched ground agree too.
    assert_eq!(px(&display, 2, 60), px(&linear, 2, 60));
}
