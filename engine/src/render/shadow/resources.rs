//! The shadow pass's GPU objects: pipelines, layouts, and the textures
//! and buffers sized to the field, made anew when the field's size
//! changes.

#[allow(clippy::wildcard_imports)]
use super::*;

/// The GPU side of the shadow pass, made on the first frame that needs it.
pub(crate) struct ShadowPass {
    pub(super) seed: wgpu::RenderPipeline,
    pub(super) jump: wgpu::RenderPipeline,
    /// The first jump, which takes its seeds from the mask.
    pub(super) first_jump: wgpu::RenderPipeline,
    pub(super) light: wgpu::RenderPipeline,
    pub(super) composite: wgpu::RenderPipeline,
    /// The composite over the whole viewport at once, for frames whose
    /// tiles are mostly shaded.
    pub(super) composite_whole: wgpu::RenderPipeline,
    /// The share of the composite's tiles the light map shaded, as last
    /// read back (a frame or more late).
    pub(super) shaded_share: Option<f32>,
    pub(super) layouts: Layouts,
    pub(super) sampler: wgpu::Sampler,
    pub(super) params: wgpu::Buffer,
    pub(super) steps: wgpu::Buffer,
    pub(super) lights: wgpu::Buffer,
    pub(super) composite_uniform: wgpu::Buffer,
    pub(super) params_group: wgpu::BindGroup,
    pub(super) sized: Option<SizedResources>,
    /// Jumps the field was last flooded with.
    pub(super) jumps: u32,
    /// What the field and the light map were last made from (see
    /// [`Plan`]): equal, they are still right.
    pub(super) field_key: Option<u64>,
    pub(super) light_key: Option<u64>,
}

/// The bind group layouts of shadow.wgsl's groups, and the composite's.
pub(super) struct Layouts {
    pub(super) params: wgpu::BindGroupLayout,
    pub(super) mask: wgpu::BindGroupLayout,
    pub(super) seeds: wgpu::BindGroupLayout,
    pub(super) light: wgpu::BindGroupLayout,
    pub(super) composite: wgpu::BindGroupLayout,
}

/// What depends on the field's size.
pub(super) struct SizedResources {
    pub(super) size: UVec2,
    /// A composite tile's side in texels.
    pub(super) tile: u32,
    pub(super) mask: wgpu::TextureView,
    /// The seeds, flooded back and forth between the two.
    pub(super) seeds: [wgpu::TextureView; 2],
    pub(super) light_map: wgpu::TextureView,
    /// A flag per tile: the light map is below 1 in it (shadow.wgsl).
    pub(super) shaded: wgpu::Buffer,
    /// The flags, copied out to be read on the CPU.
    pub(super) shaded_read: wgpu::Buffer,
    /// Where that copy stands: [`READ_IDLE`] and on.
    pub(super) read_state: Arc<AtomicU8>,
    pub(super) mask_group: wgpu::BindGroup,
    /// Reading seeds A, and B.
    pub(super) seeds_groups: [wgpu::BindGroup; 2],
    /// Lighting from seeds A, and B.
    pub(super) light_groups: [wgpu::BindGroup; 2],
    pub(super) composite_group: wgpu::BindGroup,
}

pub(super) fn fragment_entry(binding: u32, ty: wgpu::BindingType) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::FRAGMENT,
        ty,
        count: None,
    }
}

pub(super) fn uniform(has_dynamic_offset: bool) -> wgpu::BindingType {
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
pub(super) fn storage_buffer(read_only: bool) -> wgpu::BindingType {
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

pub(super) fn texture(sample_type: wgpu::TextureSampleType) -> wgpu::BindingType {
    wgpu::BindingType::Texture {
        sample_type,
        view_dimension: wgpu::TextureViewDimension::D2,
        multisampled: false,
    }
}

/// The field's render targets.
pub(super) const SEED_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R32Uint;
pub(super) const LIGHT_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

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
                    crate::render::layout_entry(0, uniform(false)),
                    crate::render::layout_entry(1, crate::render::texture_binding()),
                    crate::render::layout_entry(
                        2,
                        wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                    ),
                    crate::render::layout_entry(3, storage_buffer(true)),
                ],
            ),
        };
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("zoetrope shadows"),
            source: wgpu::ShaderSource::Wgsl(include_str!("../shadow.wgsl").into()),
        });
        let composite_module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("zoetrope shadow composite"),
            source: wgpu::ShaderSource::Wgsl(include_str!("../shadow_composite.wgsl").into()),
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
    pub(super) fn take_shaded_share(&mut self) {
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
    pub(super) fn sized(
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
        self.sized = Some(SizedResources {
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
pub(super) fn field_pass<'e>(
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

pub(super) fn entry(binding: u32, resource: wgpu::BindingResource<'_>) -> wgpu::BindGroupEntry<'_> {
    wgpu::BindGroupEntry { binding, resource }
}
