//! Every target format draws the same picture. Window surfaces are often
//! BGRA (X11 and Wayland on Mesa offer only BGRA), offscreen targets RGBA;
//! llvmpipe's linear rasteriser once swapped red and blue in whole 64x64
//! tiles of BGRA targets, which headless tests could not see.

use image::RgbaImage;
use zoetrope::glam::{UVec2, Vec2};
use zoetrope::wgpu;
use zoetrope::{Camera2d, Color, DisplayFile, Gpu, Offscreen, Primitive, Renderer, Sprite};

const SIZE: UVec2 = UVec2::new(640, 360);

/// A scene with what the linear rasteriser takes its fast path on: large
/// opaque rectangles, opaque and translucent sprites, a translucent veil
/// over everything (Meadow's closing fade).
fn scene(renderer: &mut Renderer) -> DisplayFile {
    // A 16x16 image, red at the top, blue at the bottom: a swap shows.
    let pixels: Vec<u8> = (0..16 * 16)
        .flat_map(|i| {
            let y = (i / 16) as u8;
            [240 - y * 12, 40 + y * 4, 20 + y * 14, 255]
        })
        .collect();
    let image = renderer.add_image(&pixels, UVec2::splat(16)).unwrap();
    let soft: Vec<u8> = (0..16 * 16)
        .flat_map(|i| [200, 60, 30, if i % 3 == 0 { 128 } else { 255 }])
        .collect();
    let soft = renderer.add_image(&soft, UVec2::splat(16)).unwrap();
    let mut file = DisplayFile::new();
    file.create("ground").unwrap();
    file.append(Primitive::rect(
        Vec2::ZERO,
        Vec2::new(640.0, 200.0),
        Color::rgb(90, 150, 230),
    ))
    .unwrap();
    file.append(Primitive::rect(
        Vec2::new(0.0, 200.0),
        Vec2::new(640.0, 160.0),
        Color::rgb(110, 180, 80),
    ))
    .unwrap();
    file.close().unwrap();
    file.create("sprites").unwrap();
    file.append(Primitive::Sprite(Sprite::new(
        image,
        Vec2::ZERO,
        Vec2::new(640.0, 120.0),
    )))
    .unwrap();
    for i in 0..12 {
        let at = Vec2::new(20.0 + i as f32 * 50.0, 150.0 + (i % 3) as f32 * 40.0);
        file.append(Primitive::Sprite(Sprite::new(image, at, Vec2::splat(32.0))))
            .unwrap();
        file.append(Primitive::Sprite(Sprite::new(
            soft,
            at + Vec2::new(16.0, 60.0),
            Vec2::splat(24.0),
        )))
        .unwrap();
    }
    file.close().unwrap();
    file.create("veil").unwrap();
    file.append(Primitive::rect(
        Vec2::ZERO,
        Vec2::new(640.0, 360.0),
        Color::rgba(10, 10, 30, 120),
    ))
    .unwrap();
    file.close().unwrap();
    file
}

fn draw(gpu: &Gpu, format: wgpu::TextureFormat) -> RgbaImage {
    let mut renderer = Renderer::new(gpu, format);
    renderer.clear_color = Color::rgb(20, 24, 40);
    let file = scene(&mut renderer);
    let camera = Camera2d::new(SIZE.x as f32, SIZE.y as f32);
    let target = Offscreen::with_format(gpu, SIZE, format);
    renderer.render(&file, &camera, target.view(), SIZE);
    target.read(gpu).unwrap()
}

/// RGBA and BGRA targets give the same pixels, every one of them.
#[test]
fn bgra_and_rgba_targets_draw_the_same_pixels() {
    let gpu = Gpu::headless().expect("a graphics adapter (install mesa-vulkan-drivers)");
    let rgba = draw(&gpu, wgpu::TextureFormat::Rgba8Unorm);
    let bgra = draw(&gpu, wgpu::TextureFormat::Bgra8Unorm);
    let differing: Vec<(u32, u32)> = rgba
        .enumerate_pixels()
        .filter(|&(x, y, p)| {
            let q = bgra.get_pixel(x, y);
            (0..4).any(|c| p[c].abs_diff(q[c]) > 1)
        })
        .map(|(x, y, _)| (x, y))
        .collect();
    assert!(
        differing.is_empty(),
        "{} pixels differ, first at {:?}: rgba {:?}, bgra {:?} ({})",
        differing.len(),
        differing[0],
        rgba.get_pixel(differing[0].0, differing[0].1),
        bgra.get_pixel(differing[0].0, differing[0].1),
        gpu.adapter_summary()
    );
}
