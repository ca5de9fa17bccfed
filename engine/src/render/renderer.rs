//! The renderer: the GPU objects of the 2D passes, and a frame's path
//! from a display file through encoding, culling and upload to the draw.

use super::batch::{Batch, BatchKind};
use super::buffer::GrowingBuffer;
use super::encode::{Frame, FrameStats};
use super::{
    ATLAS_SIZE, Camera2d, Camera3d, Gpu, Images, Lighting, SHAPE_LAYOUT, SPRITE_LAYOUT,
    background_quad, font, layout_entry, mesh_pass, texture_2d, texture_binding, timer, to_wgpu,
};
#[cfg(feature = "shadows")]
use super::{Shadows2d, Shadows3d, shadow};
use glam::{UVec2, Vec2};

use crate::primitive::Color;
use crate::segment::DisplayFile;

/// Frames in a row culling may find nothing before it rests.
const CULL_MISSES_BEFORE_REST: u32 = 8;
/// While it rests, culling is tried one frame in this many.
const CULL_RETRY_EVERY: u64 = 16;

/// Bytes of one view matrix.
const MATRIX_BYTES: u64 = std::mem::size_of::<glam::Mat4>() as u64;
/// Where the screen layer's matrix starts in the uniform buffer: 256 is
/// the largest `min_uniform_buffer_offset_alignment` wgpu allows.
const UNIFORM_STRIDE: u64 = 256;

/// Number of palette rows (each 256 colours) a renderer holds.
pub const MAX_PALETTES: u32 = 64;

/// A 256-entry colour table for palette-indexed images.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Default)]
pub struct PaletteId(pub u32);

/// Draws display files. See the [module docs](crate::render).
///
/// ```
/// use zoetrope::glam::{UVec2, Vec2};
/// use zoetrope::{Camera2d, Color, DisplayFile, Gpu, Offscreen, Primitive, Renderer};
///
/// let gpu = Gpu::headless()?; // lavapipe where there is no GPU
/// let mut renderer = Renderer::new(&gpu, zoetrope::render::OFFSCREEN_FORMAT);
/// renderer.clear_color = Color::BLACK;
/// let mut file = DisplayFile::new();
/// file.put("sun", [Primitive::circle(Vec2::new(16.0, 8.0), 6.0, Color::rgb(250, 214, 80))]);
/// let target = Offscreen::new(&gpu, UVec2::new(64, 32)); // the 32x16 screen at 2x
/// renderer.render(&file, &Camera2d::new(32.0, 16.0), target.view(), target.size());
/// let image = target.read(&gpu)?;
/// assert_eq!(image.get_pixel(32, 16).0, [250, 214, 80, 255]);
/// assert_eq!(image.get_pixel(2, 2).0, [0, 0, 0, 255]);
/// # Ok::<(), zoetrope::RenderError>(())
/// ```
pub struct Renderer {
    pub(super) device: wgpu::Device,
    pub(super) queue: wgpu::Queue,
    pub(super) format: wgpu::TextureFormat,
    pub(super) pipelines: [wgpu::RenderPipeline; BatchKind::ALL.len()],
    pub(super) uniforms: wgpu::Buffer,
    pub(super) bind_group: wgpu::BindGroup,
    pub(super) atlas: wgpu::Texture,
    pub(super) index_atlas: wgpu::Texture,
    pub(super) palettes: wgpu::Texture,
    pub(super) palette_count: u32,
    pub(super) sprite_buffer: GrowingBuffer,
    pub(super) shape_buffer: GrowingBuffer,
    pub(super) background_buffer: GrowingBuffer,
    pub(super) images: Images,
    pub(super) frame: Frame,
    pub(super) adapter: String,
    pub(super) timer: Option<timer::GpuTimer>,
    pub(super) time_gpu: bool,
    /// Frames in a row whose culling found nothing to drop.
    pub(super) fruitless: u32,
    /// Frames encoded, to retry culling now and then after fruitless ones.
    pub(super) frames: u64,
    /// The 3D pass, made when the first model is added.
    pub(super) mesh_pass: Option<mesh_pass::MeshPass>,
    pub(super) mesh_store: crate::mesh::MeshStore,
    /// What was registered, to upload again on a new device.
    pub(super) kept: super::kept::Kept,
    /// The camera meshes are drawn through; `None` draws no meshes (they
    /// count as skipped). The 3D pass fills the whole target, under the
    /// 2D batches.
    pub camera_3d: Option<Camera3d>,
    /// Ambient light and exposure of the 3D pass.
    pub lighting: Lighting,
    /// Colour of the virtual screen where nothing is drawn.
    pub clear_color: Color,
    /// Colour of the letterbox bars.
    pub letterbox_color: Color,
    /// Skip sprites that nearer opaque sprites hide entirely. The picture
    /// is the same either way. It costs the CPU about 90 ns a sprite and
    /// saves the rasterizer every hidden texel, so it starts on where the
    /// rasterizer is the CPU (lavapipe, llvmpipe: 10,000 overlapping
    /// sprites draw 2.8x faster) and off on GPUs, where fill is cheap and
    /// the CPU time would likely outweigh it (not measured: no GPU here).
    pub occlusion_culling: bool,
    /// Leaves out of the frame the world segments wholly outside the 2D
    /// camera's view, and the meshes wholly outside the 3D camera's
    /// frustum that cannot shadow into it either (found by the display
    /// file's spatial index, so a frame's cost follows what is in view,
    /// not the size of the world). On by default; the picture is the
    /// same either way, but for shadow maps, which are fitted to the
    /// casters drawn and so may come out sharper.
    pub view_culling: bool,
    /// How far the clock is past the last tick, as a fraction of a step:
    /// [interpolated](crate::Attributes::interpolated) segments are drawn
    /// that far from where the tick found them towards where they are.
    /// The app sets it from [`FixedClock::alpha`](crate::FixedClock::alpha)
    /// before every frame's `prepare`, so a game reads it there to draw its
    /// own state in between ticks. 1.0 (the default) draws the current state.
    pub alpha: f32,
    /// Skinned and morphing meshes are posed on the GPU (a compute pass
    /// writes their vertices before the frame draws), where the device
    /// has compute shaders; picking's copy of their places is still made
    /// on the CPU. False poses them wholly on the CPU, as devices
    /// without compute shaders do. On by default on GPUs; off where the
    /// rasterizer is the CPU (lavapipe), where the compute pass is the
    /// same CPU's work at a driver's extra cost: 100 characters of 2,016
    /// vertices took 1.5x their unposed frame so and 1.1x posed on the
    /// CPU (benches/README.md, `characters`).
    pub gpu_deform: bool,
    /// Lights and soft shadows of 2D frames (the `shadows` feature).
    #[cfg(feature = "shadows")]
    pub shadows: Shadows2d,
    /// Shadow maps and contact shadows of 3D frames (the `shadows`
    /// feature).
    #[cfg(feature = "shadows")]
    pub shadows_3d: Shadows3d,
    #[cfg(feature = "shadows")]
    pub(super) shadow_pass: Option<shadow::ShadowPass>,
    /// The adapter has what the 2D shadow pass needs: storage buffers
    /// read in vertex shaders and written in fragment shaders.
    #[cfg(feature = "shadows")]
    pub(super) shadow_storage: bool,
}

impl Drop for Renderer {
    /// wgpu holds whatever a queued write touches until the next submit:
    /// without one, a renderer dropped before drawing (a loader, a test)
    /// would keep its atlases and uploads alive as long as the device.
    fn drop(&mut self) {
        self.queue.submit([]);
    }
}

impl Renderer {
    /// A renderer drawing into targets of `format` (one of the 8-bit
    /// RGBA/BGRA formats).
    pub fn new(gpu: &Gpu, format: wgpu::TextureFormat) -> Renderer {
        let device = gpu.device.clone();
        let shader = device.create_shader_module(wgpu::include_wgsl!("shader.wgsl"));
        // An sRGB target blends in linear light: the colour tables then
        // decode as they are sampled (see the module docs).
        let linear_light = format.is_srgb();
        let colours = if linear_light {
            wgpu::TextureFormat::Rgba8UnormSrgb
        } else {
            wgpu::TextureFormat::Rgba8Unorm
        };
        let texture = |label, size: UVec2, format| {
            texture_2d(
                &device,
                label,
                size,
                format,
                wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            )
        };
        let atlas = texture("rgba atlas", UVec2::splat(ATLAS_SIZE), colours);
        let index_atlas = texture(
            "index atlas",
            UVec2::splat(ATLAS_SIZE),
            wgpu::TextureFormat::R8Unorm,
        );
        let palettes = texture("palettes", UVec2::new(256, MAX_PALETTES), colours);
        // Two matrices, the camera's and the screen layer's, each at an
        // offset uniform buffers may be bound at (a dynamic offset picks).
        let uniforms = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("view uniforms"),
            size: 2 * UNIFORM_STRIDE,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("nearest"),
            ..Default::default()
        });
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("zoetrope 2d"),
            entries: &[
                layout_entry(
                    0,
                    wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: true,
                        min_binding_size: wgpu::BufferSize::new(MATRIX_BYTES),
                    },
                ),
                layout_entry(1, texture_binding()),
                layout_entry(2, texture_binding()),
                layout_entry(3, texture_binding()),
                layout_entry(
                    4,
                    wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                ),
            ],
        });
        let view = |t: &wgpu::Texture| t.create_view(&Default::default());
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("zoetrope 2d"),
            layout: &layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                        buffer: &uniforms,
                        offset: 0,
                        size: wgpu::BufferSize::new(MATRIX_BYTES),
                    }),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(&view(&atlas)),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::TextureView(&view(&index_atlas)),
                },
                wgpu::BindGroupEntry {
                    binding: 3,
                    resource: wgpu::BindingResource::TextureView(&view(&palettes)),
                },
                wgpu::BindGroupEntry {
                    binding: 4,
                    resource: wgpu::BindingResource::Sampler(&sampler),
                },
            ],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("zoetrope 2d"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let pipeline = |kind: BatchKind| {
            let (vs, fs, layout, topology) = if kind.is_sprites() {
                let fs = match kind {
                    BatchKind::SpritesOpaque => "sprite_opaque_fs",
                    BatchKind::SpritesCutout => "sprite_cutout_fs",
                    BatchKind::SpritesIndexed => "sprite_indexed_fs",
                    BatchKind::SpritesIndexedBlended => "sprite_indexed_blend_fs",
                    _ => "sprite_blend_fs",
                };
                (
                    "sprite_vs",
                    fs,
                    SPRITE_LAYOUT,
                    wgpu::PrimitiveTopology::TriangleStrip,
                )
            } else {
                (
                    "shape_vs",
                    "shape_fs",
                    SHAPE_LAYOUT,
                    wgpu::PrimitiveTopology::TriangleList,
                )
            };
            let label = format!("{kind:?}");
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(&label),
                layout: Some(&pipeline_layout),
                vertex: wgpu::VertexState {
                    module: &shader,
                    entry_point: Some(vs),
                    compilation_options: wgpu::PipelineCompilationOptions {
                        constants: &[("linear_light", if linear_light { 1.0 } else { 0.0 })],
                        ..Default::default()
                    },
                    buffers: &[Some(layout)],
                },
                primitive: wgpu::PrimitiveState {
                    topology,
                    ..Default::default()
                },
                depth_stencil: None,
                multisample: Default::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &shader,
                    entry_point: Some(fs),
                    compilation_options: Default::default(),
                    targets: &[Some(wgpu::ColorTargetState {
                        format,
                        blend: kind
                            .blends()
                            .then_some(wgpu::BlendState::PREMULTIPLIED_ALPHA_BLENDING),
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        let pipelines = BatchKind::ALL.map(pipeline);
        let mut renderer = Renderer {
            sprite_buffer: GrowingBuffer::new("sprite instances"),
            shape_buffer: GrowingBuffer::new("shape vertices"),
            background_buffer: GrowingBuffer::new("background"),
            device,
            queue: gpu.queue.clone(),
            format,
            pipelines,
            uniforms,
            bind_group,
            atlas,
            index_atlas,
            palettes,
            palette_count: 0,
            images: Images::default(),
            frame: Frame::default(),
            adapter: gpu.adapter_summary(),
            timer: timer::GpuTimer::new(&gpu.device, &gpu.queue),
            time_gpu: false,
            fruitless: 0,
            frames: 0,
            mesh_pass: None,
            mesh_store: crate::mesh::MeshStore::default(),
            kept: Default::default(),
            camera_3d: None,
            lighting: Lighting::default(),
            clear_color: Color::BLACK,
            occlusion_culling: gpu.adapter.get_info().device_type == wgpu::DeviceType::Cpu,
            view_culling: true,
            letterbox_color: Color::BLACK,
            alpha: 1.0,
            gpu_deform: gpu.adapter.get_info().device_type != wgpu::DeviceType::Cpu,
            #[cfg(feature = "shadows")]
            shadows: Shadows2d::default(),
            #[cfg(feature = "shadows")]
            // Contact shadows cost a software rasterizer about as much
            // as the rest of a small scene's frame (benches/README.md,
            // `walk3d`): off there unless a game turns them on.
            shadows_3d: Shadows3d {
                contact: gpu.adapter.get_info().device_type != wgpu::DeviceType::Cpu,
                ..Shadows3d::default()
            },
            #[cfg(feature = "shadows")]
            shadow_pass: None,
            #[cfg(feature = "shadows")]
            shadow_storage: shadow::storage_suffices(&gpu.adapter, &gpu.device),
        };
        let (w, h, pixels) = font::sheet();
        let font = renderer
            .add_sheet(&pixels, UVec2::new(w, h), UVec2::splat(font::CELL))
            .expect("the font sheet fits in an empty atlas");
        renderer.images.set_font(font);
        renderer
    }

    /// The texture format this renderer draws into.
    pub fn format(&self) -> wgpu::TextureFormat {
        self.format
    }

    /// The adapter drawing, in one line (see [`Gpu::adapter_summary`]).
    pub fn adapter(&self) -> &str {
        &self.adapter
    }

    /// How long the GPU took over a recent frame's 2D pass, from timestamp
    /// queries; `None` when the adapter has none (or none is back yet).
    pub fn gpu_time(&self) -> Option<std::time::Duration> {
        self.timer.as_ref().and_then(timer::GpuTimer::last)
    }

    /// True when the adapter times passes with timestamp queries.
    pub fn has_gpu_timing(&self) -> bool {
        self.timer.is_some()
    }

    /// Times the 2D pass on the GPU from now on (off by default: the
    /// queries cost a little every frame). No effect without
    /// [`has_gpu_timing`](Self::has_gpu_timing).
    pub fn set_gpu_timing(&mut self, on: bool) {
        self.time_gpu = on;
    }

    /// What the last frame drew: segments, primitives, draw calls,
    /// instances, bytes uploaded (read in `prepare`, it is the frame
    /// before the one being prepared).
    pub fn stats(&self) -> FrameStats {
        self.frame.stats
    }

    #[doc(hidden)]
    /// The registered images.
    pub fn images(&self) -> &Images {
        &self.images
    }

    #[doc(hidden)]
    /// Builds the frame's instance data from `file` without drawing it
    /// (what [`render`](Self::render) does first; benches time it alone).
    pub fn encode(&mut self, file: &DisplayFile) -> &Frame {
        self.frame.encode_at(file, &self.images, self.alpha, None);
        &self.frame
    }

    #[doc(hidden)]
    /// What [`render`](Self::render) draws of `file` through `camera` on a
    /// `target_size` surface: the encoded frame, less the sprites that
    /// [occlusion culling](Self::occlusion_culling) finds hidden.
    pub fn encode_for(
        &mut self,
        file: &DisplayFile,
        camera: &Camera2d,
        target_size: UVec2,
    ) -> &Frame {
        // Highlight outlines reach 1.5 of their width (world units) past
        // a segment's bounds; a virtual pixel more for rounding.
        let margin = 2.0 * super::encode::HIGHLIGHT_WIDTH + 1.0 / camera.zoom.abs().max(1e-6);
        let view = self.view_culling.then(|| super::view_volume::ViewVolume {
            rect: camera.world_in_view().grow(margin),
            solids: self.solids_in_view(file, target_size),
        });
        self.frame
            .encode_at(file, &self.images, self.alpha, view.as_ref());
        self.frames += 1;
        // Culling pays only where opaque sprites can hide something, and
        // only while it finds something: a frame with no opaque sprite
        // skips it, and after CULL_MISSES_BEFORE_REST frames that dropped nothing it is
        // tried one frame in CULL_RETRY_EVERY (the picture is the same either way).
        let worth_it = self.frame.has_occluders()
            && (self.fruitless < CULL_MISSES_BEFORE_REST
                || self.frames.is_multiple_of(CULL_RETRY_EVERY));
        if self.occlusion_culling && worth_it {
            let started = std::time::Instant::now();
            let culled = self.frame.cull_hidden(
                &camera.pixels_from_world(target_size),
                target_size,
                camera.viewport(target_size),
            );
            self.frame.stats.cull_time = started.elapsed();
            self.frame.stats.culling_ran = true;
            self.fruitless = if culled == 0 { self.fruitless + 1 } else { 0 };
        }
        &self.frame
    }

    /// Draws the visible segments of `file` through `camera` into `target`,
    /// a view of a texture of `target_size` in this renderer's format.
    pub fn render(
        &mut self,
        file: &DisplayFile,
        camera: &Camera2d,
        target: &wgpu::TextureView,
        target_size: UVec2,
    ) -> FrameStats {
        self.encode_for(file, camera, target_size);
        let frame = &self.frame;
        let mut uploaded = 0;
        uploaded += self.sprite_buffer.write_changed(
            &self.device,
            &self.queue,
            &frame.sprites,
            frame.changed_sprites.clone(),
        );
        uploaded += self.shape_buffer.write_changed(
            &self.device,
            &self.queue,
            &frame.shapes,
            frame.changed_shapes.clone(),
        );
        self.frame.changed_sprites = None;
        self.frame.changed_shapes = None;
        let clip = camera.clip_from_world();
        self.queue
            .write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&clip));
        let layer = camera.clip_from_layer(target_size);
        self.queue
            .write_buffer(&self.uniforms, UNIFORM_STRIDE, bytemuck::bytes_of(&layer));
        uploaded += 2 * MATRIX_BYTES;

        let vp = camera.viewport(target_size);
        let full = vp.origin == Vec2::ZERO && vp.size == target_size.as_vec2();
        if !full {
            let background = background_quad(camera, self.clear_color);
            uploaded += self.background_buffer.write(
                &self.device,
                &self.queue,
                bytemuck::cast_slice(&background),
            );
        }
        let mut encoder = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("zoetrope frame"),
            });
        let timed = self.time_gpu && self.timer.as_mut().is_some_and(timer::GpuTimer::ready);
        if let Some(pass) = self.mesh_pass.as_mut() {
            pass.run_deforms(&self.device, &mut encoder);
        }
        let drew_3d = self.draw_3d(&mut encoder, target, target_size);
        #[cfg(feature = "shadows")]
        let shadows = self.plan_shadows(camera, target_size);
        #[cfg(feature = "shadows")]
        if let Some(plan) = &shadows {
            self.encode_shadows(&mut encoder, plan);
        }
        #[cfg(not(feature = "shadows"))]
        let shadows: Option<()> = None;
        let frame = &self.frame;
        // Over a 3D pass with nothing 2D to add, a 2D pass would only load
        // and store the whole target again: a full-screen copy on a
        // software rasterizer. A timed frame keeps it: it carries the
        // timestamps resolved below.
        if drew_3d.is_none() || !frame.batches.is_empty() || timed || shadows.is_some() {
            let clear = if full {
                self.clear_color
            } else {
                self.letterbox_color
            };
            // Over the 3D pass, the 2D batches keep what it drew.
            let load = match drew_3d {
                Some(_) => wgpu::LoadOp::Load,
                None => wgpu::LoadOp::Clear(to_wgpu(clear, self.format.is_srgb())),
            };
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("2d"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: target,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load,
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: None,
                timestamp_writes: if timed {
                    self.timer.as_ref().map(timer::GpuTimer::writes)
                } else {
                    None
                },
                occlusion_query_set: None,
                multiview_mask: None,
            });
            if vp.size.min_element() >= 1.0 {
                pass.set_viewport(vp.origin.x, vp.origin.y, vp.size.x, vp.size.y, 0.0, 1.0);
                pass.set_bind_group(0, &self.bind_group, &[0]);
                if !full
                    && drew_3d.is_none()
                    && let Some(b) = self.background_buffer.buffer()
                {
                    // The clear colour fills only the virtual screen; the
                    // pass cleared the whole target to the letterbox colour.
                    pass.set_pipeline(&self.pipelines[BatchKind::ShapesOpaque as usize]);
                    pass.set_vertex_buffer(0, b.slice(..));
                    pass.draw(0..6, 0..1);
                }
                // The world, lit (the screen layer, drawn last, is not).
                let world = frame.batches.partition_point(|b| !b.screen);
                let mut draw_calls = self.draw_batches(&mut pass, &frame.batches[..world]);
                #[cfg(feature = "shadows")]
                if let Some(plan) = &shadows {
                    self.composite_shadows(&mut pass, plan);
                    pass.set_viewport(vp.origin.x, vp.origin.y, vp.size.x, vp.size.y, 0.0, 1.0);
                    pass.set_bind_group(0, &self.bind_group, &[0]);
                }
                draw_calls += self.draw_batches(&mut pass, &frame.batches[world..]);
                debug_assert_eq!(draw_calls, frame.batches.len() as u32);
            }
        }
        if timed && let Some(t) = &self.timer {
            t.resolve(&mut encoder);
        }
        self.queue.submit([encoder.finish()]);
        #[cfg(feature = "shadows")]
        self.read_shaded_after_submit();
        if timed && let Some(t) = &mut self.timer {
            t.start_read();
        }
        let frame = &self.frame;
        let mut stats = frame.stats;
        stats.bytes_uploaded += uploaded;
        let meshes = frame.meshes.len() as u32;
        match drew_3d {
            Some(d) => {
                stats.draw_calls += d.draw_calls;
                stats.instances += d.instances;
                stats.bytes_uploaded += d.bytes;
                stats.skipped += meshes - d.instances;
                stats.primitives -= meshes - d.instances;
            }
            None => {
                stats.skipped += meshes;
                stats.primitives -= meshes;
            }
        }
        self.frame.stats.bytes_uploaded = 0;
        stats
    }
}

impl Renderer {
    /// Records `batches` (drawing order; bind group 0 set to the world's
    /// matrix): pipelines, buffers, and the layer's matrix where they
    /// cross into the screen layer. Returns the draw calls recorded.
    pub(super) fn draw_batches(&self, pass: &mut wgpu::RenderPass<'_>, batches: &[Batch]) -> u32 {
        let mut draw_calls = 0;
        let mut screen = false;
        for batch in batches {
            if batch.screen != screen {
                screen = batch.screen;
                let offset = if screen { UNIFORM_STRIDE as u32 } else { 0 };
                pass.set_bind_group(0, &self.bind_group, &[offset]);
            }
            pass.set_pipeline(&self.pipelines[batch.kind as usize]);
            let buffer = if batch.kind.is_sprites() {
                self.sprite_buffer.buffer()
            } else {
                self.shape_buffer.buffer()
            };
            let Some(b) = buffer else {
                continue;
            };
            pass.set_vertex_buffer(0, b.slice(..));
            if batch.kind.is_sprites() {
                pass.draw(0..4, batch.range.clone());
            } else {
                pass.draw(batch.range.clone(), 0..1);
            }
            draw_calls += 1;
        }
        draw_calls
    }
}
