//! Soft 2D shadows (the `shadows` feature): the segments that [cast
//! shadows](crate::Attributes::casts_shadow) are drawn into an occluder
//! mask, jump flooding makes it a distance field, and each light's rays
//! are marched through the field into a light map that multiplies the
//! world layer (the screen layer, the HUD, is drawn after, unlit), in the
//! tiles where it is below 1 (elsewhere it would leave the scene as it
//! is), or all at once where most tiles are. See shadow.wgsl for the
//! passes.
//!
//! The field's cost does not depend on how many occluders there are:
//! one mask draw, then at most `floor(log2(side))` jumps over the field,
//! the first seeding from the mask (as few as know clearances as far as
//! the march needs: [`jumps`]), against per-texel-per-occluder fields
//! (bevy_light_2d's and others').

use std::sync::Arc;
use std::sync::atomic::{AtomicU8, Ordering};

use glam::{Affine2, UVec2, Vec2, Vec3};

use super::encode::LightDraw;
use super::{Camera2d, Renderer, Viewport, texture_2d};
use crate::model::LightKind;

/// How the 2D shadow pass lights a frame: [`Renderer::shadows`].
///
/// It runs on frames with at least one light and no 3D camera. Lights
/// are [`Primitive::Light`](crate::Primitive::Light)s anywhere in the
/// display file, so they move, hide and follow parents as segments do: a
/// light sits at its segment's origin; spot and directional lights shine
/// along the segment's +Y (down the screen), turned with it; its
/// [`radius`](crate::model::Light::radius) softens its shadows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shadows2d {
    /// Draw lights and shadows at all (on by default).
    pub enabled: bool,
    /// Light where no light reaches, linear RGB (0 black shadows, 1 no
    /// shadows). Light adds up to 1 at most: lights reveal the scene as
    /// drawn, they do not brighten it.
    pub ambient: Vec3,
    /// The distance field's and light map's size as a fraction of the
    /// viewport's (0.25 by default: a texel per 4x4 pixels, the light map
    /// smoothed back up; hard shadows get edges that soft; 1.0 for exact
    /// ones). The pass's cost goes with the texels.
    pub resolution: f32,
    /// Ray-march steps per texel and light at most.
    pub max_steps: u32,
}

impl Default for Shadows2d {
    fn default() -> Self {
        Shadows2d {
            enabled: true,
            ambient: Vec3::splat(0.4),
            resolution: 0.25,
            max_steps: 64,
        }
    }
}

/// Lights a frame's shadow pass takes at most (the rest are ignored).
pub const MAX_LIGHTS_2D: usize = 64;
/// The distance field's longest side at most, in texels.
pub const MAX_FIELD_SIDE: u32 = 4096;
/// Jump-flood steps at most (the step's uniform slots).
const MAX_JUMPS: usize = 13;
/// Uniform offsets are aligned to this.
const SLOT: u64 = 256;
/// A composite tile's side in target pixels, about: small enough to
/// leave most lit ground out, large enough that the tiles' quads cost
/// nothing beside their pixels.
const TILE_PIXELS: f32 = 32.0;
/// The share of shaded tiles from which the composite multiplies the
/// whole viewport at once: a tile's quad costs more than its pixels (its
/// diagonal is shaded twice, and each is set up), so when most are
/// shaded, one triangle over them all is cheaper. At 1280x720 on
/// lavapipe the quads cost about 1 ms with next to none shaded and 6
/// with all, the whole viewport 4.3: even at about two thirds. The
/// pixels it adds are multiplied by exactly 1.
const WHOLE_SHARE: f32 = 2.0 / 3.0;

/// Where the copy of the shaded flags stands: nothing asked; copied by a
/// frame's commands, to be mapped once they are submitted; being mapped;
/// mapped, to be read.
const READ_IDLE: u8 = 0;
const READ_COPIED: u8 = 1;
const READ_MAPPING: u8 = 2;
const READ_MAPPED: u8 = 3;

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Params {
    size: [u32; 2],
    count: u32,
    max_steps: u32,
    ambient: [f32; 4],
    // x the longest ray (the field's diagonal); y the clearance known
    // where jump flooding found no occluder (its reach).
    extent: [f32; 4],
    // x a composite tile's side in texels.
    tile: [u32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
struct GpuLight {
    at: [f32; 4],
    dir: [f32; 4],
    color: [f32; 4],
}

/// The GPU side of the shadow pass, made on the first frame that needs it.
pub(crate) struct ShadowPass {
    seed: wgpu::RenderPipeline,
    jump: wgpu::RenderPipeline,
    /// The first jump, which takes its seeds from the mask.
    first_jump: wgpu::RenderPipeline,
    light: wgpu::RenderPipeline,
    composite: wgpu::RenderPipeline,
    /// The composite over the whole viewport at once, for frames whose
    /// tiles are mostly shaded.
    composite_whole: wgpu::RenderPipeline,
    /// The share of the composite's tiles the light map shaded, as last
    /// read back (a frame or more late).
    shaded_share: Option<f32>,
    layouts: Layouts,
    sampler: wgpu::Sampler,
    params: wgpu::Buffer,
    steps: wgpu::Buffer,
    lights: wgpu::Buffer,
    composite_uniform: wgpu::Buffer,
    params_group: wgpu::BindGroup,
    sized: Option<Sized>,
    /// Jumps the field was last flooded with.
    jumps: u32,
    /// What the field and the light map were last made from (see
    /// [`Plan`]): equal, they are still right.
    field_key: Option<u64>,
    light_key: Option<u64>,
}

/// The bind group layouts of shadow.wgsl's groups, and the composite's.
struct Layouts {
    params: wgpu::BindGroupLayout,
    mask: wgpu::BindGroupLayout,
    seeds: wgpu::BindGroupLayout,
    light: wgpu::BindGroupLayout,
    composite: wgpu::BindGroupLayout,
}

/// What depends on the field's size.
struct Sized {
    size: UVec2,
    /// A composite tile's side in texels.
    tile: u32,
    mask: wgpu::TextureView,
    /// The seeds, flooded back and forth between the two.
    seeds: [wgpu::TextureView; 2],
    light_map: wgpu::TextureView,
    /// A flag per tile: the light map is below 1 in it (shadow.wgsl).
    shaded: wgpu::Buffer,
    /// The flags, copied out to be read on the CPU.
    shaded_read: wgpu::Buffer,
    /// Where that copy stands: [`READ_IDLE`] and on.
    read_state: Arc<AtomicU8>,
    mask_group: wgpu::BindGroup,
    /// Reading seeds A, and B.
    seeds_groups: [wgpu::BindGroup; 2],
    /// Lighting from seeds A, and B.
    light_groups: [wgpu::BindGroup; 2],
    composite_group: wgpu::BindGroup,
}

/// What a frame's shadow pass needs, worked out before drawing.
pub(crate) struct Plan {
    viewport: Viewport,
    /// The occluders (or the view of them) changed: mask and field anew.
    build_field: bool,
    /// The field or the lights changed: the light map anew.
    relight: bool,
}

/// Which seeds texture a flood of `jumps` ends in: it starts in A and
/// each jump crosses over.
fn flooded_into(jumps: u32) -> usize {
    jumps as usize % 2
}

/// A hash of `parts`.
fn key(parts: &[&[u8]]) -> u64 {
    use std::hash::{Hash, Hasher};
    let mut h = std::collections::hash_map::DefaultHasher::new();
    parts.hash(&mut h);
    h.finish()
}

fn fragment_entry(binding: u32, ty: wgpu::BindingType) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::FRAGMENT,
        ty,
        count: None,
    }
}

fn uniform(has_dynamic_offset: bool) -> wgpu::BindingType {
    wgpu::BindingType::Buffer {
        ty: wgpu::BufferBindingType::Uniform,
        has_dynamic_offset,
        min_binding_size: None,
    }
}

/// Storage, not uniforms, for what the field's shaders branch
/// and loop on: lavapipe specialises a shader on the uniform values its
/// control flow reads and keeps every variant it compiles, so uniforms
/// that change each frame (a moving light) cost a compile and memory
/// that is never given back (about 600 KB a frame, measured). Storage
/// is read lane by lane, though, so shaders copy what they read often
/// out of it once. The lights are in a uniform buffer: read at the light
/// loop's index, not at a fixed place, they are not specialised on
/// (Meadow's soak: 136.6 / 136.6 / 136.7 MB at frames 1,000 / 2,000 /
/// 3,000 with its sun moving). Written only by the light pass, which
/// marks the tiles it shades.
fn storage_buffer(read_only: bool) -> wgpu::BindingType {
    wgpu::BindingType::Buffer {
        ty: wgpu::BufferBindingType::Storage { read_only },
        has_dynamic_offset: false,
        min_binding_size: None,
    }
}

/// Whether an adapter runs the pass: storage buffers in every stage (the
/// settings, read in fragment shaders; the shaded tiles, written by the
/// light pass and read by the composite's vertex shader).
pub(crate) fn storage_suffices(adapter: &wgpu::Adapter, device: &wgpu::Device) -> bool {
    let flags =
        wgpu::DownlevelFlags::VERTEX_STORAGE | wgpu::DownlevelFlags::FRAGMENT_WRITABLE_STORAGE;
    device.limits().max_storage_buffers_per_shader_stage >= 4
        && adapter.get_downlevel_capabilities().flags.contains(flags)
}

fn texture(sample_type: wgpu::TextureSampleType) -> wgpu::BindingType {
    wgpu::BindingType::Texture {
        sample_type,
        view_dimension: wgpu::TextureViewDimension::D2,
        multisampled: false,
    }
}

/// The field's render targets.
const SEED_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R32Uint;
const LIGHT_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

impl ShadowPass {
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat) -> ShadowPass {
        let layout = |label: &str, entries: &[wgpu::BindGroupLayoutEntry]| {
            device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some(label),
                entries,
            })
        };
        let unfiltered = wgpu::TextureSampleType::Float { filterable: false };
        let layouts = Layouts {
            params: layout("shadow params", &[fragment_entry(0, storage_buffer(true))]),
            mask: layout("occluder mask", &[fragment_entry(0, texture(unfiltered))]),
            seeds: layout(
                "seeds",
                &[
                    fragment_entry(0, texture(wgpu::TextureSampleType::Uint)),
                    fragment_entry(1, uniform(true)),
                ],
            ),
            light: layout(
                "field and lights",
                &[
                    fragment_entry(0, texture(wgpu::TextureSampleType::Uint)),
                    // Read at the light loop's index (see shadow.wgsl).
                    fragment_entry(1, uniform(false)),
                    fragment_entry(2, storage_buffer(false)),
                ],
            ),
            composite: layout(
                "shadow composite",
                &[
                    super::layout_entry(0, uniform(false)),
                    super::layout_entry(1, super::texture_binding()),
                    super::layout_entry(
                        2,
                        wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                    ),
                    super::layout_entry(3, storage_buffer(true)),
                ],
            ),
        };
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("zoetrope shadows"),
            source: wgpu::ShaderSource::Wgsl(include_str!("shadow.wgsl").into()),
        });
        let composite_module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("zoetrope shadow composite"),
            source: wgpu::ShaderSource::Wgsl(include_str!("shadow_composite.wgsl").into()),
        });
        let encode = [("encode", if format.is_srgb() { 0.0 } else { 1.0 })];
        let pipeline = |label: &str,
                        module: &wgpu::ShaderModule,
                        (vs, fs): (&str, &str),
                        constants: &[(&str, f64)],
                        groups: &[Option<&wgpu::BindGroupLayout>],
                        target: wgpu::ColorTargetState| {
            let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some(label),
                bind_group_layouts: groups,
                immediate_size: 0,
            });
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(label),
                layout: Some(&layout),
                vertex: wgpu::VertexState {
                    module,
                    entry_point: Some(vs),
                    compilation_options: Default::default(),
                    buffers: &[],
                },
                fragment: Some(wgpu::FragmentState {
                    module,
                    entry_point: Some(fs),
                    compilation_options: wgpu::PipelineCompilationOptions {
                        constants,
                        ..Default::default()
                    },
                    targets: &[Some(target)],
                }),
                primitive: wgpu::PrimitiveState::default(),
                depth_stencil: None,
                multisample: wgpu::MultisampleState::default(),
                multiview_mask: None,
                cache: None,
            })
        };
        let l = &layouts;
        let field_pass = |label: &str,
                          (fs, constants): (&str, &[(&str, f64)]),
                          groups: &[Option<&wgpu::BindGroupLayout>],
                          f: wgpu::TextureFormat| {
            pipeline(
                label,
                &module,
                ("field_vs", fs),
                constants,
                groups,
                f.into(),
            )
        };
        let seed = field_pass(
            "shadow seed",
            ("seed_fs", &[]),
            &[Some(&l.params), Some(&l.mask)],
            SEED_FORMAT,
        );
        // Jumps read the mask's size; the first its seeds too.
        let jump_groups = [Some(&l.params), Some(&l.mask), Some(&l.seeds)];
        let jump = field_pass("shadow jump", ("jump_fs", &[]), &jump_groups, SEED_FORMAT);
        let first_jump = field_pass(
            "shadow first jump",
            ("jump_fs", &[("FIRST", 1.0)]),
            &jump_groups,
            SEED_FORMAT,
        );
        let light = field_pass(
            "shadow light",
            ("light_fs", &encode),
            &[Some(&l.params), None, None, Some(&l.light)],
            LIGHT_FORMAT,
        );
        let multiply = wgpu::ColorTargetState {
            format,
            // The scene times the light; its alpha kept.
            blend: Some(wgpu::BlendState {
                color: wgpu::BlendComponent {
                    src_factor: wgpu::BlendFactor::Zero,
                    dst_factor: wgpu::BlendFactor::Src,
                    operation: wgpu::BlendOperation::Add,
                },
                alpha: wgpu::BlendComponent {
                    src_factor: wgpu::BlendFactor::Zero,
                    dst_factor: wgpu::BlendFactor::One,
                    operation: wgpu::BlendOperation::Add,
                },
            }),
            write_mask: wgpu::ColorWrites::ALL,
        };
        let composite_with = |label: &str, vs: &str| {
            pipeline(
                label,
                &composite_module,
                (vs, "composite_fs"),
                &[],
                &[Some(&l.composite)],
                multiply.clone(),
            )
        };
        let composite = composite_with("shadow composite", "composite_vs");
        let composite_whole = composite_with("shadow composite, whole", "composite_whole_vs");
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("light map"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        let buffer = |label: &str, size: u64, usage: wgpu::BufferUsages| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size,
                usage: usage | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            })
        };
        let (uniform_use, storage_use) = (wgpu::BufferUsages::UNIFORM, wgpu::BufferUsages::STORAGE);
        let params = buffer(
            "shadow params",
            std::mem::size_of::<Params>() as u64,
            storage_use,
        );
        let params_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("shadow params"),
            layout: &layouts.params,
            entries: &[entry(0, params.as_entire_binding())],
        });
        ShadowPass {
            seed,
            jump,
            first_jump,
            light,
            composite,
            composite_whole,
            shaded_share: None,
            sampler,
            params,
            steps: buffer("jump steps", SLOT * MAX_JUMPS as u64, uniform_use),
            lights: buffer(
                "lights",
                (std::mem::size_of::<GpuLight>() * MAX_LIGHTS_2D) as u64,
                uniform_use,
            ),
            composite_uniform: buffer("shadow composite", 32, uniform_use),
            params_group,
            layouts,
            sized: None,
            jumps: 0,
            field_key: None,
            light_key: None,
        }
    }

    /// Reads the shaded flags' copy if it has mapped: the share of tiles
    /// shaded then.
    fn take_shaded_share(&mut self) {
        let Some(sized) = self.sized.as_ref() else {
            return;
        };
        if sized.read_state.load(Ordering::Acquire) != READ_MAPPED {
            return;
        }
        if let Ok(flags) = sized.shaded_read.slice(..).get_mapped_range() {
            let flags: &[u32] = bytemuck::cast_slice(&flags);
            let shaded = flags.iter().filter(|&&f| f != 0).count();
            self.shaded_share = Some(shaded as f32 / flags.len().max(1) as f32);
        }
        sized.shaded_read.unmap();
        sized.read_state.store(READ_IDLE, Ordering::Release);
    }

    /// The field's textures and jump steps for a `size` field.
    fn sized(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        format: wgpu::TextureFormat,
        (size, tile): (UVec2, u32),
    ) {
        if self
            .sized
            .as_ref()
            .is_some_and(|s| s.size == size && s.tile == tile)
        {
            return;
        }
        // New textures hold nothing yet.
        (self.field_key, self.light_key) = (None, None);
        // Slot k holds the step 2^k; a flood of n jumps runs slots n-1
        // down to 0.
        let mut steps = vec![0u8; SLOT as usize * MAX_JUMPS];
        for k in 0..MAX_JUMPS {
            steps[k * SLOT as usize..][..4].copy_from_slice(&(1u32 << k).to_le_bytes());
        }
        queue.write_buffer(&self.steps, 0, &steps);
        let target = |label: &str, format| {
            texture_2d(
                device,
                label,
                size,
                format,
                wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
            )
            .create_view(&Default::default())
        };
        let mask = target("occluder mask", format);
        let seeds = [
            target("seeds a", SEED_FORMAT),
            target("seeds b", SEED_FORMAT),
        ];
        let light_map = target("light map", LIGHT_FORMAT);
        let tiles = tile_grid(size, tile);
        let flag_bytes = u64::from(tiles.element_product()) * 4;
        let shaded = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("shaded tiles"),
            size: flag_bytes,
            usage: wgpu::BufferUsages::STORAGE
                | wgpu::BufferUsages::COPY_DST
                | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let shaded_read = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("shaded tiles, read back"),
            size: flag_bytes,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        self.shaded_share = None;
        let group =
            |label: &str, layout: &wgpu::BindGroupLayout, entries: &[wgpu::BindGroupEntry<'_>]| {
                device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some(label),
                    layout,
                    entries,
                })
            };
        let view = wgpu::BindingResource::TextureView;
        let step = wgpu::BindingResource::Buffer(wgpu::BufferBinding {
            buffer: &self.steps,
            offset: 0,
            size: wgpu::BufferSize::new(4),
        });
        let l = &self.layouts;
        let seeds_groups = [0, 1].map(|i| {
            group(
                "seeds",
                &l.seeds,
                &[entry(0, view(&seeds[i])), entry(1, step.clone())],
            )
        });
        self.sized = Some(Sized {
            mask_group: group("occluder mask", &l.mask, &[entry(0, view(&mask))]),
            light_groups: [0, 1].map(|i| {
                group(
                    "field and lights",
                    &l.light,
                    &[
                        entry(0, view(&seeds[i])),
                        entry(1, self.lights.as_entire_binding()),
                        entry(2, shaded.as_entire_binding()),
                    ],
                )
            }),
            composite_group: group(
                "shadow composite",
                &l.composite,
                &[
                    entry(0, self.composite_uniform.as_entire_binding()),
                    entry(1, view(&light_map)),
                    entry(2, wgpu::BindingResource::Sampler(&self.sampler)),
                    entry(3, shaded.as_entire_binding()),
                ],
            ),
            seeds_groups,
            shaded,
            shaded_read,
            read_state: Arc::new(AtomicU8::new(READ_IDLE)),
            size,
            tile,
            mask,
            seeds,
            light_map,
        });
    }
}

/// A render pass over all of `target`, cleared to `clear` or loaded.
fn field_pass<'e>(
    encoder: &'e mut wgpu::CommandEncoder,
    label: &str,
    target: &wgpu::TextureView,
    clear: Option<wgpu::Color>,
) -> wgpu::RenderPass<'e> {
    encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some(label),
        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
            view: target,
            depth_slice: None,
            resolve_target: None,
            ops: wgpu::Operations {
                load: clear.map_or(wgpu::LoadOp::Load, wgpu::LoadOp::Clear),
                store: wgpu::StoreOp::Store,
            },
        })],
        depth_stencil_attachment: None,
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    })
}

fn entry(binding: u32, resource: wgpu::BindingResource<'_>) -> wgpu::BindGroupEntry<'_> {
    wgpu::BindGroupEntry { binding, resource }
}

/// A [`Shadows2d::resolution`] made usable: within 0.01 to 1, 0.5 for
/// one that is not a number.
fn usable_resolution(resolution: f32) -> f32 {
    if resolution.is_finite() {
        resolution.clamp(0.01, 1.0)
    } else {
        0.5
    }
}

/// The field's size for a viewport: `resolution` of it, 1 texel at least,
/// [`MAX_FIELD_SIDE`] at most.
pub(crate) fn field_size(viewport: Vec2, resolution: f32) -> UVec2 {
    (viewport * usable_resolution(resolution))
        .ceil()
        .as_uvec2()
        .clamp(UVec2::ONE, UVec2::splat(MAX_FIELD_SIDE))
}

/// A composite tile's side in field texels for a field `resolution` of
/// the viewport: about [`TILE_PIXELS`], and 2 at least (the light pass
/// marks a texel's tiles by the corners one texel off).
fn tile_texels(resolution: f32) -> u32 {
    ((TILE_PIXELS * usable_resolution(resolution)).round() as u32).max(2)
}

/// Composite tiles across and down a `field` of `tile`-texel tiles (the
/// last row and column may be cut short).
fn tile_grid(field: UVec2, tile: u32) -> UVec2 {
    UVec2::new(field.x.div_ceil(tile), field.y.div_ceil(tile))
}

/// How many jump-flood steps a field whose longest side is `side` takes
/// to know clearances up to `reach` texels. The steps halve down to 1
/// (n of them, 2^(n-1) first, reach `2^n - 1`): as few as reach that, at
/// least one, and at most `floor(log2(side))` (the first at least half
/// the side). Each jump is a pass over the whole field, and the march
/// needs no more than that.
pub(crate) fn jumps(side: u32, reach: f32) -> u32 {
    let most = side.max(1).ilog2().min(MAX_JUMPS as u32);
    let reach = if reach.is_nan() {
        f32::MAX
    } else {
        reach.max(1.0)
    };
    (0..most)
        .find(|&n| ((1u32 << n) - 1) as f32 >= reach)
        .unwrap_or(most)
}

/// Ray-march steps a ray across the field takes at most where nothing is
/// near it: the field's reach is at least its diagonal over this.
const OPEN_STEPS: f32 = 16.0;

/// The clearance a frame's field must know (texels): enough for a ray
/// across open ground in [`OPEN_STEPS`] steps, and at least the least
/// clearance that leaves each light whole in the penumbra estimate
/// (k·h/t with k = 1/spread): a point light's or spot's radius, a
/// directional light's spread over the longest ray. Below it, a clearance
/// cut short would dim open ground.
fn reach_wanted(lights: &[GpuLight], longest: f32) -> f32 {
    lights
        .iter()
        .map(|l| {
            if l.at[3] == 2.0 {
                l.at[2] * longest
            } else {
                l.at[2]
            }
        })
        .fold(longest / OPEN_STEPS, f32::max)
}

/// A frame's lights in field texels. Lights at no finite place are
/// left out; a size, colour, intensity or range that is not a finite
/// number counts as none (so a bad value dims or hardens one light, never
/// the frame).
fn gpu_lights(lights: &[LightDraw], to_field: &Affine2) -> Vec<GpuLight> {
    let scale = to_field.matrix2.x_axis.length();
    let finite = |v: f32| if v.is_finite() { v.max(0.0) } else { 0.0 };
    lights
        .iter()
        .filter_map(|d| {
            let l = &d.light;
            let at = to_field.transform_point2(d.world.translation.truncate());
            if !at.is_finite() {
                return None;
            }
            let down = d.world.transform_vector3(Vec3::Y).truncate();
            let dir = to_field.transform_vector2(down).normalize_or(Vec2::Y);
            let radius = finite(l.radius);
            let (kind, size, cone) = match l.kind {
                LightKind::Point => (0.0, radius * scale, [0.0, 1.0]),
                LightKind::Spot { inner, outer } => {
                    let (ci, co) = (finite(inner).cos(), finite(outer).cos());
                    (1.0, radius * scale, [co, 1.0 / (ci - co).max(1e-4)])
                }
                LightKind::Directional => (2.0, radius.min(1.5).tan(), [0.0, 1.0]),
            };
            let c = l.color.to_array().map(finite);
            let i = finite(l.intensity);
            let range = l.range.map_or(0.0, finite) * scale;
            Some(GpuLight {
                at: [at.x, at.y, finite(size), kind],
                dir: [dir.x, dir.y, cone[0], cone[1]],
                color: [c[0] * i, c[1] * i, c[2] * i, finite(range)],
            })
        })
        .take(MAX_LIGHTS_2D)
        .collect()
}

impl Renderer {
    /// Whether this frame draws 2D shadows: on, lights, no 3D camera.
    pub(super) fn shadows_active(&self) -> bool {
        self.shadows.enabled
            && self.camera_3d.is_none()
            && !self.frame.lights.is_empty()
            && self.shadow_storage
    }

    /// Uploads the frame's lights and the field's settings; `None` when
    /// the frame draws no shadows.
    pub(super) fn plan_shadows(&mut self, camera: &Camera2d, target_size: UVec2) -> Option<Plan> {
        if !self.shadows_active() {
            return None;
        }
        let viewport = camera.viewport(target_size);
        if viewport.size.min_element() < 1.0 {
            return None;
        }
        let field = field_size(viewport.size, self.shadows.resolution);
        let pass = self
            .shadow_pass
            .get_or_insert_with(|| ShadowPass::new(&self.device, self.format));
        let tile = tile_texels(self.shadows.resolution);
        pass.sized(&self.device, &self.queue, self.format, (field, tile));
        pass.take_shaded_share();
        let to_field = Affine2::from_scale(field.as_vec2() / viewport.size)
            * Affine2::from_translation(-viewport.origin)
            * camera.pixels_from_world(target_size);
        let lights = gpu_lights(&self.frame.lights, &to_field);
        let longest = field.as_vec2().length();
        let jumps = jumps(field.max_element(), reach_wanted(&lights, longest));
        let reach = (1u32 << jumps) - 1;
        let s = &self.shadows;
        let params = Params {
            size: field.to_array(),
            count: lights.len() as u32,
            max_steps: s.max_steps.clamp(1, 1024),
            ambient: [s.ambient.x, s.ambient.y, s.ambient.z, 0.0],
            extent: [longest, reach as f32, 0.0, 0.0],
            tile: [tile, 0, 0, 0],
        };
        // A still scene (or one whose occluders stand still while lights
        // move) skips what would come out the same.
        let vp = [
            viewport.origin.x,
            viewport.origin.y,
            viewport.size.x,
            viewport.size.y,
        ];
        let tile_uv = tile as f32 / field.as_vec2();
        let tiles_across = tile_grid(field, tile).x as f32;
        let composite = [vp, [tiles_across, tile_uv.x, tile_uv.y, 0.0]];
        let field_key = key(&[
            &self.frame.shadow_key().to_le_bytes(),
            bytemuck::cast_slice(&to_field.to_cols_array()),
            bytemuck::cast_slice(&field.to_array()),
            bytemuck::cast_slice(&vp),
            &jumps.to_le_bytes(),
        ]);
        let light_key = key(&[
            &field_key.to_le_bytes(),
            bytemuck::bytes_of(&params),
            bytemuck::cast_slice(&lights),
        ]);
        let build_field = pass.field_key != Some(field_key);
        let relight = pass.light_key != Some(light_key);
        (pass.field_key, pass.light_key) = (Some(field_key), Some(light_key));
        pass.jumps = jumps;
        // What the keys cover is on the GPU already when they match (the
        // viewport is in the field's key, so in the light's).
        if relight {
            self.queue
                .write_buffer(&pass.params, 0, bytemuck::bytes_of(&params));
            self.queue
                .write_buffer(&pass.lights, 0, bytemuck::cast_slice(&lights));
            self.queue
                .write_buffer(&pass.composite_uniform, 0, bytemuck::cast_slice(&composite));
        }
        Some(Plan {
            viewport,
            build_field,
            relight,
        })
    }

    /// Records the occluder mask, the distance field and the light map.
    pub(super) fn encode_shadows(&self, encoder: &mut wgpu::CommandEncoder, plan: &Plan) {
        let Some(pass) = self.shadow_pass.as_ref() else {
            return;
        };
        let Some(sized) = pass.sized.as_ref() else {
            return;
        };
        if plan.build_field {
            let clear = Some(wgpu::Color::TRANSPARENT);
            let mut mask = field_pass(encoder, "occluder mask", &sized.mask, clear);
            mask.set_bind_group(0, &self.bind_group, &[0]);
            self.draw_batches(&mut mask, &self.frame.shadow_batches);
            drop(mask);
            // Each pass draws one triangle over its target; every texel is
            // written, so nothing needs clearing or loading. The first
            // jump seeds from the mask as it reads it; a field too small
            // to jump is only seeded. Jumps cross from seeds A to B and
            // back; the first writes B (its A group is bound, not read).
            let mut from = 0;
            if pass.jumps == 0 {
                let mut p = field_pass(encoder, "shadow seed", &sized.seeds[0], None);
                p.set_pipeline(&pass.seed);
                p.set_bind_group(0, &pass.params_group, &[]);
                p.set_bind_group(1, &sized.mask_group, &[]);
                p.draw(0..3, 0..1);
            }
            for slot in (0..pass.jumps).rev() {
                let to = 1 - from;
                let (label, pipeline) = if slot + 1 == pass.jumps {
                    ("shadow first jump", &pass.first_jump)
                } else {
                    ("shadow jump", &pass.jump)
                };
                let mut p = field_pass(encoder, label, &sized.seeds[to], None);
                p.set_pipeline(pipeline);
                p.set_bind_group(0, &pass.params_group, &[]);
                p.set_bind_group(1, &sized.mask_group, &[]);
                let offset = (u64::from(slot) * SLOT) as u32;
                p.set_bind_group(2, &sized.seeds_groups[from], &[offset]);
                p.draw(0..3, 0..1);
                from = to;
            }
            debug_assert_eq!(from, flooded_into(pass.jumps));
        }
        if plan.build_field || plan.relight {
            // The light pass marks the tiles it shades.
            encoder.clear_buffer(&sized.shaded, 0, None);
            let mut p = field_pass(encoder, "shadow light", &sized.light_map, None);
            p.set_pipeline(&pass.light);
            p.set_bind_group(0, &pass.params_group, &[]);
            p.set_bind_group(3, &sized.light_groups[flooded_into(pass.jumps)], &[]);
            p.draw(0..3, 0..1);
            drop(p);
            // How much it shaded, read back when the frame is done (one
            // copy in flight at a time): the next frames' composite is
            // drawn by it.
            let idle = sized.read_state.compare_exchange(
                READ_IDLE,
                READ_COPIED,
                Ordering::AcqRel,
                Ordering::Acquire,
            );
            if idle.is_ok() {
                encoder.copy_buffer_to_buffer(&sized.shaded, 0, &sized.shaded_read, 0, None);
            }
        }
    }

    /// After the frame's commands are submitted: starts mapping the
    /// shaded flags they copy, if they copy them.
    pub(super) fn read_shaded_after_submit(&self) {
        let Some(sized) = self.shadow_pass.as_ref().and_then(|p| p.sized.as_ref()) else {
            return;
        };
        let state = &sized.read_state;
        let copied = state.compare_exchange(
            READ_COPIED,
            READ_MAPPING,
            Ordering::AcqRel,
            Ordering::Acquire,
        );
        if copied.is_ok() {
            let state = state.clone();
            sized
                .shaded_read
                .slice(..)
                .map_async(wgpu::MapMode::Read, move |r| {
                    let next = if r.is_ok() { READ_MAPPED } else { READ_IDLE };
                    state.store(next, Ordering::Release);
                });
        }
    }

    /// Multiplies what the pass has drawn so far by the light map, where
    /// it is below 1.
    pub(super) fn composite_shadows(&self, pass: &mut wgpu::RenderPass<'_>, plan: &Plan) {
        let Some(shadows) = self.shadow_pass.as_ref() else {
            return;
        };
        let Some(sized) = shadows.sized.as_ref() else {
            return;
        };
        let vp = plan.viewport;
        pass.set_viewport(vp.origin.x, vp.origin.y, vp.size.x, vp.size.y, 0.0, 1.0);
        pass.set_bind_group(0, &sized.composite_group, &[]);
        if shadows.shaded_share.is_some_and(|s| s >= WHOLE_SHARE) {
            pass.set_pipeline(&shadows.composite_whole);
            pass.draw(0..3, 0..1);
        } else {
            pass.set_pipeline(&shadows.composite);
            let tiles = tile_grid(sized.size, sized.tile);
            pass.draw(0..6, 0..tiles.element_product());
        }
    }

    /// The share of the composite's tiles (about 32 pixels a side) that
    /// the light map shaded, as last read back from the GPU (a frame or
    /// more late, never waited for); `None` before any. From two thirds
    /// on, the composite multiplies the whole viewport in one triangle
    /// instead of tile by tile: the same pixels, for less.
    pub fn shadow_shaded_share(&self) -> Option<f32> {
        self.shadow_pass.as_ref().and_then(|p| p.shaded_share)
    }

    /// Passes the last shadowed frame's distance field took: the jumps
    /// (at most `floor(log2(side))`, fewer where the lights need less
    /// reach), the first seeding as it goes; 1 for a field a texel
    /// across (only seeded); 0 before any.
    pub fn shadow_field_passes(&self) -> u32 {
        self.shadow_pass
            .as_ref()
            .filter(|p| p.field_key.is_some())
            .map_or(0, |p| p.jumps.max(1))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jumps_halve_to_one_as_far_as_asked() {
        let all = f32::INFINITY;
        // 256 down to 1.
        assert_eq!(jumps(640, all), 9);
        assert_eq!(jumps(512, all), 9);
        assert_eq!(jumps(1, all), 0);
        for side in [2u32, 3, 100, 640, 1023, 4096] {
            let n = jumps(side, all);
            assert!(n as f32 <= (side as f32).log2());
            assert!((1u32 << n) > side / 2, "{side}");
        }
        // The fewest whose reach, 2^n - 1, is as far as asked: 16 down
        // to 1 reach 31.
        assert_eq!(jumps(320, 22.95), 5);
        assert_eq!(jumps(320, 31.0), 5);
        assert_eq!(jumps(320, 31.5), 6);
        assert_eq!(jumps(320, 0.0), 1, "one jump at least");
        assert_eq!(jumps(320, f32::NAN), 8);
    }

    #[test]
    fn reach_covers_open_ground_and_every_light() {
        let light = |size: f32, kind: f32| GpuLight {
            at: [0.0, 0.0, size, kind],
            dir: [0.0; 4],
            color: [1.0; 4],
        };
        // A 320x180 field: rays cross open ground in 16 steps.
        let longest = UVec2::new(320, 180).as_vec2().length();
        let open = longest / OPEN_STEPS;
        assert_eq!(reach_wanted(&[], longest), open);
        assert_eq!(reach_wanted(&[light(2.5, 0.0)], longest), open);
        // A spot of radius 40 texels, a sun 0.2 wide (tangent).
        assert_eq!(reach_wanted(&[light(40.0, 1.0)], longest), 40.0);
        let sun = reach_wanted(&[light(2.5, 0.0), light(0.2, 2.0)], longest);
        assert!((sun - 0.2 * longest).abs() < 1e-3, "{sun}");
    }

    #[test]
    fn bad_light_values_make_finite_lights() {
        use crate::model::Light;
        let mut bad = Light::new(
            LightKind::Spot {
                inner: f32::NAN,
                outer: 1.0,
            },
            f32::INFINITY,
        );
        bad.radius = f32::NAN;
        bad.range = Some(f32::NEG_INFINITY);
        bad.color = Vec3::new(f32::NAN, 1.0, -2.0);
        let at = |x: f32| LightDraw {
            light: bad,
            world: glam::Affine3A::from_translation(Vec3::new(x, 5.0, 0.0)),
        };
        let lights = gpu_lights(&[at(f32::NAN), at(3.0)], &Affine2::IDENTITY);
        assert_eq!(lights.len(), 1, "the light at no place is left out");
        let l = lights[0];
        for v in l.at.iter().chain(&l.dir).chain(&l.color) {
            assert!(v.is_finite(), "{l:?}");
        }
        assert_eq!(l.at[..3], [3.0, 5.0, 0.0]);
        // 65 lights: the first 64 are taken.
        let many: Vec<LightDraw> = (0..65).map(|i| at(i as f32)).collect();
        assert_eq!(gpu_lights(&many, &Affine2::IDENTITY).len(), MAX_LIGHTS_2D);
    }

    #[test]
    fn field_size_is_bounded() {
        assert_eq!(
            field_size(Vec2::new(1280.0, 720.0), 0.5),
            UVec2::new(640, 360)
        );
        assert_eq!(
            field_size(Vec2::new(1280.0, 720.0), f32::NAN),
            UVec2::new(640, 360)
        );
        assert_eq!(field_size(Vec2::new(1e6, 3.0), 1.0), UVec2::new(4096, 3));
        assert_eq!(field_size(Vec2::new(10.0, 10.0), 0.0), UVec2::ONE);
        // Tiles of about 32 pixels, 2 texels at least.
        assert_eq!(tile_texels(0.25), 8);
        assert_eq!(tile_texels(0.125), 4);
        assert_eq!(tile_texels(1.0), 32);
        assert_eq!(tile_texels(0.01), 2);
        assert_eq!(tile_texels(f32::NAN), 16);
    }
}
