//! An offscreen render target that reads back into an RGBA image: the
//! headless path of the demo, golden-image tests and benches.

use glam::UVec2;

use super::{Gpu, RenderError};

/// A texture to render into and read back.
pub struct Offscreen {
    texture: wgpu::Texture,
    view: wgpu::TextureView,
    size: UVec2,
}

/// The texture format offscreen targets use.
pub const OFFSCREEN_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

impl Offscreen {
    /// A `size` target in [`OFFSCREEN_FORMAT`]. Zero sizes are taken as 1.
    pub fn new(gpu: &Gpu, size: UVec2) -> Offscreen {
        Offscreen::with_format(gpu, size, OFFSCREEN_FORMAT)
    }

    /// A `size` target in `format`, one of the 8-bit RGBA/BGRA formats (a
    /// window surface's, to draw offscreen exactly what a window shows).
    /// Zero sizes are taken as 1.
    pub fn with_format(gpu: &Gpu, size: UVec2, format: wgpu::TextureFormat) -> Offscreen {
        let size = size.max(UVec2::ONE);
        let texture = super::texture_2d(
            &gpu.device,
            "offscreen target",
            size,
            format,
            wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        );
        let view = texture.create_view(&Default::default());
        Offscreen {
            texture,
            view,
            size,
        }
    }

    /// The view to render into.
    pub fn view(&self) -> &wgpu::TextureView {
        &self.view
    }

    /// Size in pixels.
    pub fn size(&self) -> UVec2 {
        self.size
    }

    /// Waits for the GPU and copies the target into an RGBA image.
    pub fn read(&self, gpu: &Gpu) -> Result<image::RgbaImage, RenderError> {
        read_texture(gpu, &self.texture)
    }
}

/// The bytes a row of `width` 8-bit RGBA texels takes in a buffer that
/// a texture is copied from or into (rows are aligned for copies).
pub(crate) fn padded_row(width: u32) -> u32 {
    (width * 4).next_multiple_of(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT)
}

/// Waits for the GPU and copies `texture` (8-bit RGBA or BGRA, with
/// `COPY_SRC` usage) into an RGBA image: offscreen targets and window
/// frames alike.
pub(crate) fn read_texture(
    gpu: &Gpu,
    texture: &wgpu::Texture,
) -> Result<image::RgbaImage, RenderError> {
    let size = UVec2::new(texture.width(), texture.height());
    let row = size.x * 4;
    let padded = padded_row(size.x);
    let buffer = gpu.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("readback"),
        size: u64::from(padded) * u64::from(size.y),
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut encoder = gpu.device.create_command_encoder(&Default::default());
    encoder.copy_texture_to_buffer(
        texture.as_image_copy(),
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(padded),
                rows_per_image: Some(size.y),
            },
        },
        texture.size(),
    );
    gpu.queue.submit([encoder.finish()]);
    let slice = buffer.slice(..);
    let (tx, rx) = std::sync::mpsc::channel();
    slice.map_async(wgpu::MapMode::Read, move |r| {
        let _ = tx.send(r);
    });
    let fail = |e: String| RenderError::Readback(e);
    gpu.device
        .poll(wgpu::PollType::wait_indefinitely())
        .map_err(|e| fail(e.to_string()))?;
    rx.recv()
        .map_err(|e| fail(e.to_string()))?
        .map_err(|e| fail(e.to_string()))?;
    let mapped = slice.get_mapped_range().map_err(|e| fail(e.to_string()))?;
    let mut pixels = Vec::with_capacity((row * size.y) as usize);
    for line in mapped.chunks_exact(padded as usize) {
        pixels.extend_from_slice(&line[..row as usize]);
    }
    drop(mapped);
    if matches!(
        texture.format(),
        wgpu::TextureFormat::Bgra8Unorm | wgpu::TextureFormat::Bgra8UnormSrgb
    ) {
        for px in pixels.chunks_exact_mut(4) {
            px.swap(0, 2);
        }
    }
    buffer.unmap();
    image::RgbaImage::from_raw(size.x, size.y, pixels).ok_or_else(|| fail("short readback".into()))
}
