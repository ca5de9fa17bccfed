//! The 3D pass's shadow maps on the GPU (the `shadows` feature): one
//! depth-texture array the lights' layers are drawn into (depth only,
//! the frame's own instance buffer), the camera's depth prepass for
//! contact shadows, and the bind group mesh_shadow.wgsl reads them by.

use glam::UVec2;
use wgpu::util::DeviceExt;

use super::shadow_plan::{MAX_SHADOW_MAPS, ShadowPlan, ShadowsGpu};
use super::{DEPTH_FORMAT, INSTANCE_ATTRIBUTES, Instance, Vertex};

/// Uniform offsets are aligned to this.
const SLOT: u64 = 256;
/// The prepass's slot, after the layers'.
const CAMERA_SLOT: usize = MAX_SHADOW_MAPS;
/// Loop counts the shader reads at run time (see mesh_shadow.wgsl's
/// `knobs`): once, blocker-search taps, filter taps, contact steps.
const KNOBS: [u32; 4] = [1, 4, 16, 4];

/// One instanced draw of a mesh: what the depth passes repeat per view.
pub(super) struct DepthDraw<'a> {
    pub vertices: &'a wgpu::Buffer,
    pub indices: &'a wgpu::Buffer,
    pub index_count: u32,
    pub instances: std::ops::Range<u32>,
    /// It throws a shadow: drawn into the maps (the camera's depth
    /// prepass draws every depth draw).
    pub casts: bool,
}

pub(super) struct ShadowMaps {
    pub layout: wgpu::BindGroupLayout,
    uniform: wgpu::Buffer,
    /// mesh_shadow.wgsl's `knobs`.
    knobs: wgpu::Buffer,
    slots: wgpu::Buffer,
    slot_group: wgpu::BindGroup,
    /// Into the maps: standard depth, nearer wins.
    map_pipeline: wgpu::RenderPipeline,
    /// Into the prepass: the camera's reversed depth.
    prepass_pipeline: wgpu::RenderPipeline,
    cmp: wgpu::Sampler,
    point: wgpu::Sampler,
    /// Side and layer count, the layers' views, the array's view.
    maps: Option<(u32, u32, Vec<wgpu::TextureView>, wgpu::TextureView)>,
    scene_depth: Option<(UVec2, wgpu::TextureView)>,
    /// What `group` was made with (made anew when a texture is).
    group: Option<wgpu::BindGroup>,
    /// The casters (their meshes, instances and places) as bytes, as
    /// last drawn, and a count that goes up whenever they change.
    casters: Vec<u8>,
    generation: u64,
    /// What each layer, and the prepass, holds: the view's matrix and the
    /// casters' generation (`None`: nothing yet, or a new texture).
    layer_views: Vec<Option<([[f32; 4]; 4], u64)>>,
    prepass_view: Option<([[f32; 4]; 4], u64)>,
}

impl ShadowMaps {
    pub(super) fn new(device: &wgpu::Device) -> ShadowMaps {
        let entry = |binding, ty| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty,
            count: None,
        };
        let depth_texture = |dim| wgpu::BindingType::Texture {
            sample_type: wgpu::TextureSampleType::Depth,
            view_dimension: dim,
            multisampled: false,
        };
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("3d shadows"),
            entries: &[
                // The hard sun's vertices read where its maps look.
                wgpu::BindGroupLayoutEntry {
                    visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                    ..entry(
                        0,
                        wgpu::BindingType::Buffer {
                            ty: wgpu::BufferBindingType::Uniform,
                            has_dynamic_offset: false,
                            min_binding_size: None,
                        },
                    )
                },
                entry(1, depth_texture(wgpu::TextureViewDimension::D2Array)),
                entry(
                    2,
                    wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Comparison),
                ),
                entry(
                    3,
                    wgpu::BindingType::Sampler(wgpu::SamplerBindingType::NonFiltering),
                ),
                entry(4, depth_texture(wgpu::TextureViewDimension::D2)),
                entry(
                    5,
                    wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Storage { read_only: true },
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    },
                ),
            ],
        });
        let uniform = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("3d shadows"),
            size: std::mem::size_of::<ShadowsGpu>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let knobs = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("shadow knobs"),
            contents: bytemuck::cast_slice(&KNOBS),
            usage: wgpu::BufferUsages::STORAGE,
        });
        let slots = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("shadow views"),
            size: SLOT * (CAMERA_SLOT as u64 + 1),
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let slot_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("shadow view"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: true,
                    min_binding_size: wgpu::BufferSize::new(64),
                },
                count: None,
            }],
        });
        let slot_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("shadow view"),
            layout: &slot_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                    buffer: &slots,
                    offset: 0,
                    size: wgpu::BufferSize::new(64),
                }),
            }],
        });
        let shader = device.create_shader_module(wgpu::include_wgsl!("../shadow_depth.wgsl"));
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("shadow depth"),
            bind_group_layouts: &[Some(&slot_layout)],
            immediate_size: 0,
        });
        let pipeline = |label, compare| {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(label),
                layout: Some(&pipeline_layout),
                vertex: wgpu::VertexState {
                    module: &shader,
                    entry_point: Some("depth_vs"),
                    compilation_options: Default::default(),
                    buffers: &[
                        Some(wgpu::VertexBufferLayout {
                            array_stride: std::mem::size_of::<Vertex>() as u64,
                            step_mode: wgpu::VertexStepMode::Vertex,
                            attributes: &wgpu::vertex_attr_array![0 => Float32x3],
                        }),
                        Some(wgpu::VertexBufferLayout {
                            array_stride: std::mem::size_of::<Instance>() as u64,
                            step_mode: wgpu::VertexStepMode::Instance,
                            attributes: &INSTANCE_ATTRIBUTES[..3],
                        }),
                    ],
                },
                // Both sides: a single-sided plane still casts, and a
                // closed mesh's far side keeps thin walls from leaking.
                primitive: wgpu::PrimitiveState {
                    topology: wgpu::PrimitiveTopology::TriangleList,
                    cull_mode: None,
                    ..Default::default()
                },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: DEPTH_FORMAT,
                    depth_write_enabled: Some(true),
                    depth_compare: Some(compare),
                    stencil: Default::default(),
                    bias: Default::default(),
                }),
                multisample: Default::default(),
                fragment: None,
                multiview_mask: None,
                cache: None,
            })
        };
        let map_pipeline = pipeline("shadow map", wgpu::CompareFunction::Less);
        let prepass_pipeline = pipeline("depth prepass", wgpu::CompareFunction::Greater);
        let clamp = wgpu::AddressMode::ClampToEdge;
        let cmp = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("shadow compare"),
            address_mode_u: clamp,
            address_mode_v: clamp,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            // Lit where the receiver is no farther than the stored depth.
            compare: Some(wgpu::CompareFunction::LessEqual),
            ..Default::default()
        });
        let point = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("shadow point"),
            address_mode_u: clamp,
            address_mode_v: clamp,
            ..Default::default()
        });
        ShadowMaps {
            layout,
            uniform,
            knobs,
            slots,
            slot_group,
            map_pipeline,
            prepass_pipeline,
            cmp,
            point,
            maps: None,
            scene_depth: None,
            group: None,
            casters: Vec::new(),
            generation: 0,
            layer_views: Vec::new(),
            prepass_view: None,
        }
    }

    /// Makes the textures `plan` needs for a `size` target and writes
    /// what the shaders read; `camera` is the prepass's world-to-clip.
    /// Returns the bytes written.
    pub(super) fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        plan: &ShadowPlan,
        size: UVec2,
        camera: glam::Mat4,
    ) -> u64 {
        let side = plan.gpu.map[0] as u32;
        // A layer at least (the array view's binding needs one), and room
        // for the most a frame plans, so lights coming and going do not
        // remake it.
        let layers = plan.layers.max(1) as u32;
        if self
            .maps
            .as_ref()
            .is_none_or(|(s, n, _, _)| *s != side || *n < layers)
        {
            let texture = device.create_texture(&wgpu::TextureDescriptor {
                label: Some("shadow maps"),
                size: wgpu::Extent3d {
                    width: side,
                    height: side,
                    depth_or_array_layers: layers,
                },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: DEPTH_FORMAT,
                usage: wgpu::TextureUsages::RENDER_ATTACHMENT
                    | wgpu::TextureUsages::TEXTURE_BINDING,
                view_formats: &[],
            });
            let views = (0..layers)
                .map(|k| {
                    texture.create_view(&wgpu::TextureViewDescriptor {
                        dimension: Some(wgpu::TextureViewDimension::D2),
                        base_array_layer: k,
                        array_layer_count: Some(1),
                        ..Default::default()
                    })
                })
                .collect();
            let array = texture.create_view(&wgpu::TextureViewDescriptor {
                dimension: Some(wgpu::TextureViewDimension::D2Array),
                ..Default::default()
            });
            self.maps = Some((side, layers, views, array));
            self.group = None;
            self.layer_views = vec![None; layers as usize];
        }
        // The prepass is the target's size; without contact shadows a
        // texel stands in for it.
        let depth_size = if plan.gpu.contact[2] > 0.0 {
            size
        } else {
            UVec2::ONE
        };
        if self
            .scene_depth
            .as_ref()
            .is_none_or(|(s, _)| *s != depth_size)
        {
            let t = crate::render::texture_2d(
                device,
                "depth prepass",
                depth_size,
                DEPTH_FORMAT,
                wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
            );
            self.scene_depth = Some((depth_size, t.create_view(&Default::default())));
            self.group = None;
            self.prepass_view = None;
        }
        queue.write_buffer(&self.uniform, 0, bytemuck::bytes_of(&plan.gpu));
        let mut written = std::mem::size_of::<ShadowsGpu>() as u64;
        for k in 0..plan.layers {
            queue.write_buffer(
                &self.slots,
                SLOT * k as u64,
                bytemuck::bytes_of(&plan.gpu.layers[k].clip_from_world),
            );
            written += 64;
        }
        queue.write_buffer(
            &self.slots,
            SLOT * CAMERA_SLOT as u64,
            bytemuck::bytes_of(&camera.to_cols_array_2d()),
        );
        written += 64;
        if self.group.is_none()
            && let (Some((_, _, _, array)), Some((_, depth))) = (&self.maps, &self.scene_depth)
        {
            self.group = Some(device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("3d shadows"),
                layout: &self.layout,
                entries: &[
                    wgpu::BindGroupEntry {
                        binding: 0,
                        resource: self.uniform.as_entire_binding(),
                    },
                    wgpu::BindGroupEntry {
                        binding: 1,
                        resource: wgpu::BindingResource::TextureView(array),
                    },
                    wgpu::BindGroupEntry {
                        binding: 2,
                        resource: wgpu::BindingResource::Sampler(&self.cmp),
                    },
                    wgpu::BindGroupEntry {
                        binding: 3,
                        resource: wgpu::BindingResource::Sampler(&self.point),
                    },
                    wgpu::BindGroupEntry {
                        binding: 4,
                        resource: wgpu::BindingResource::TextureView(depth),
                    },
                    wgpu::BindGroupEntry {
                        binding: 5,
                        resource: self.knobs.as_entire_binding(),
                    },
                ],
            }));
        }
        written
    }

    /// The group mesh_shadow.wgsl reads (after [`prepare`](Self::prepare)).
    pub(super) fn group(&self) -> Option<&wgpu::BindGroup> {
        self.group.as_ref()
    }

    /// Draws `draws` into each of the plan's layers and, with contact
    /// shadows, into the camera's prepass (`camera` its world-to-clip) —
    /// each only if what it holds is out of date: `casters` describes the
    /// draws (their meshes, instances and places) as bytes, and while
    /// neither they nor a view's matrix change, the view keeps what it
    /// has (a lamp's map while the camera moves, all of them in a still
    /// scene). Returns the draw calls.
    pub(super) fn encode(
        &mut self,
        encoder: &mut wgpu::CommandEncoder,
        plan: &ShadowPlan,
        camera: glam::Mat4,
        casters: &[u8],
        instances: &wgpu::Buffer,
        draws: &[DepthDraw<'_>],
    ) -> u32 {
        let mut calls = 0;
        if casters != self.casters.as_slice() {
            self.casters.clear();
            self.casters.extend_from_slice(casters);
            self.generation += 1;
        }
        let generation = self.generation;
        let Some((_, _, views, _)) = &self.maps else {
            return 0;
        };
        let mut run = |view: &wgpu::TextureView, slot: usize, clear: f32, prepass: bool| {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some(if prepass {
                    "depth prepass"
                } else {
                    "shadow map"
                }),
                color_attachments: &[],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(clear),
                        store: wgpu::StoreOp::Store,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_pipeline(if prepass {
                &self.prepass_pipeline
            } else {
                &self.map_pipeline
            });
            pass.set_bind_group(0, &self.slot_group, &[(SLOT * slot as u64) as u32]);
            pass.set_vertex_buffer(1, instances.slice(..));
            for d in draws.iter().filter(|d| prepass || d.casts) {
                pass.set_vertex_buffer(0, d.vertices.slice(..));
                pass.set_index_buffer(d.indices.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..d.index_count, 0, d.instances.clone());
                calls += 1;
            }
        };
        for (k, view) in views.iter().enumerate().take(plan.layers) {
            if plan.unread & (1 << k) != 0 {
                // No pixel reads it this frame: drawn when one does.
                self.layer_views[k] = None;
                continue;
            }
            let now = Some((plan.gpu.layers[k].clip_from_world, generation));
            if self.layer_views[k] != now {
                run(view, k, 1.0, false);
                self.layer_views[k] = now;
            }
        }
        let now = Some((camera.to_cols_array_2d(), generation));
        if plan.gpu.contact[2] > 0.0
            && let Some((_, depth)) = &self.scene_depth
            && self.prepass_view != now
        {
            run(depth, CAMERA_SLOT, 0.0, true);
            self.prepass_view = now;
        }
        calls
    }
}
