//! A renderer dropped before it draws gives its GPU memory back.
//!
//! wgpu keeps whatever a queued write touches alive until the next
//! submit; a renderer that uploaded a model and was dropped without
//! drawing a frame (a loader, a tool, a test) used to keep its atlases
//! and uploads as long as the device lived.
//! One test in its own binary, so no other test's memory is counted.

use zoetrope::glam::UVec2;
use zoetrope::model::{Material, MeshPart, Model, ModelImage, TextureRef};
use zoetrope::{Gpu, Renderer};

/// Resident memory of this process in MiB (Linux).
fn resident_mib() -> Option<u64> {
    let statm = std::fs::read_to_string("/proc/self/statm").ok()?;
    let pages: u64 = statm.split_whitespace().nth(1)?.parse().ok()?;
    Some(pages * 4096 / (1 << 20))
}

#[test]
fn dropped_renderers_free_their_uploads() {
    let gpu = Gpu::headless().expect("a graphics adapter (install mesa-vulkan-drivers)");
    let material = Material {
        base_color_texture: Some(TextureRef {
            image: 0,
            tex_coord: 0,
            sampler: Default::default(),
            transform: Default::default(),
        }),
        ..Material::default()
    };
    let mut model = Model::of_parts("textured cube", vec![MeshPart::cube(0.5)], material);
    // 1024x1024: 4 MiB of texels and 1.3 MiB of mips a renderer.
    model.images.push(ModelImage {
        size: UVec2::splat(1024),
        rgba: vec![200; 1024 * 1024 * 4],
    });
    let round = || {
        let mut r = Renderer::new(&gpu, zoetrope::render::OFFSCREEN_FORMAT);
        r.add_model(&model).expect("the model uploads");
        drop(r);
        gpu.device
            .poll(wgpu::PollType::wait_indefinitely())
            .expect("the GPU finishes");
    };
    // Allocators keep freed memory for reuse: measure after a few rounds.
    for _ in 0..3 {
        round();
    }
    let Some(before) = resident_mib() else {
        eprintln!("no /proc/self/statm: not measured");
        return;
    };
    const ROUNDS: u64 = 16;
    for _ in 0..ROUNDS {
        round();
    }
    let after = resident_mib().unwrap_or(before);
    // Kept, each round holds about 8 MiB more (measured: 115 -> 250 MiB
    // over 16 rounds); given back, next to nothing. Allow the allocator
    // its slack.
    assert!(
        after < before + 96,
        "resident memory grew from {before} MiB to {after} MiB over {ROUNDS} renderers"
    );
}
