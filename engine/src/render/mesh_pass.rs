//! The 3D pass: meshes uploaded once and drawn instanced under a
//! [`Camera3d`], depth-buffered with reversed depth, lit by the frame's
//! lights (see `mesh.wgsl`), before the 2D batches are drawn over them.
//!
//! Opaque and cut-out meshes are drawn first, grouped by mesh (one
//! instanced draw a mesh, whatever segments show it); blended ones after,
//! farthest first, testing depth without writing it.

use std::collections::HashMap;

use bytemuck::{Pod, Zeroable};
use glam::{UVec2, Vec3, Vec4};

mod material;
#[cfg(feature = "shadows")]
mod shadow_maps;
#[cfg(feature = "shadows")]
pub(crate) mod shadow_plan;
mod tiles;

use super::buffer::GrowingBuffer;
use super::camera3d::Camera3d;
use super::encode::{LightDraw, MeshDraw};
use crate::Color;
use crate::model::{LightKind, Material, Model, Sampler};
use crate::primitive::MeshId;
use material::{GpuMaterial, write_level};

/// The most lights a frame is lit by; further ones are left out (the
/// first in drawing order count).
pub const MAX_LIGHTS: usize = 8;
const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub(crate) struct Vertex {
    position: [f32; 3],
    normal: [f32; 3],
    uv: [f32; 2],
}

/// What only pipelines with vertex colours, a normal map or a texture
/// on the second coordinate set fetch, in a buffer of its own: other
/// parts neither upload nor store it.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
struct VertexExtra {
    color: [f32; 4],
    tangent: [f32; 4],
    uv1: [f32; 2],
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
struct Instance {
    /// The world transform's first three rows (the fourth is 0, 0, 0, 1):
    /// the normal matrix is worked out from them in the vertex stage,
    /// where three cross products cost less than fetching it (and the
    /// bytes uploaded are fewer: 56 an instance instead of 128).
    rows: [[f32; 4]; 3],
    tint: [u8; 4],
    /// 1 when highlighted.
    highlight: f32,
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
struct LightGpu {
    position: [f32; 4],
    direction: [f32; 4],
    /// Half floats (see `half_words`): the colour, then the way to it.
    color: [u32; 4],
    cone: [f32; 4],
}

/// Eight numbers as half floats two to a word, as mesh.wgsl's
/// `unpack2x16float` reads them (the first of a pair in the low half),
/// clamped to what a half holds. A fragment shader on llvmpipe fetches
/// each word of a uniform lane by lane: two numbers a word halve that.
fn half_words(v: [f32; 8]) -> [u32; 4] {
    let half = |v: f32| u32::from(half::f16::from_f32(v.clamp(-65504.0, 65504.0)).to_bits());
    std::array::from_fn(|k| half(v[2 * k]) | half(v[2 * k + 1]) << 16)
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
struct SceneGpu {
    clip_from_world: [[f32; 4]; 4],
    eye: [f32; 4],
    ambient: [f32; 4],
    lights: [LightGpu; MAX_LIGHTS],
    /// The lights of the tile drawn with this slot.
    tile: tiles::TileGpu,
}

/// The scene buffer's slots, one a tile, are this far apart.
const SCENE_SLOT: u64 = std::mem::size_of::<SceneGpu>().next_multiple_of(256) as u64;

const VERTEX_ATTRIBUTES: [wgpu::VertexAttribute; 3] =
    wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x2];
const EXTRA_ATTRIBUTES: [wgpu::VertexAttribute; 3] =
    wgpu::vertex_attr_array![3 => Float32x4, 4 => Float32x4, 10 => Float32x2];
/// Pipelines that read [`VertexExtra`] (vertex buffer 2).
const EXTRA_FEATURES: u32 = VERTEX_COLOURS | NORMAL_MAP | SECOND_UV;
const INSTANCE_ATTRIBUTES: [wgpu::VertexAttribute; 5] = wgpu::vertex_attr_array![
    5 => Float32x4, 6 => Float32x4, 7 => Float32x4, 8 => Unorm8x4, 9 => Float32
];

/// One uploaded mesh part.
struct GpuMesh {
    vertices: wgpu::Buffer,
    /// Colours and tangents, where the pipeline reads them.
    extras: Option<wgpu::Buffer>,
    indices: wgpu::Buffer,
    index_count: u32,
    material: usize,
    /// Bounds in the mesh's space, for fitting shadow maps and tiles.
    bounds: crate::model::Aabb,
    /// The material's pipeline, with the vertex-colour bit when the part
    /// has `COLOR_0`.
    pipeline: Pipeline,
}

/// A model's mesh parts on the GPU with their picking geometry, mesh by
/// mesh, before they are registered ([`MeshPass::register`]).
pub(crate) struct UploadedParts {
    meshes: Vec<Vec<(crate::model::MeshGeometry, GpuMesh)>>,
}

/// Which pipeline family a material is drawn by.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub(super) enum Pass {
    /// Depth-tested and written, no discard (early depth test).
    #[default]
    Opaque = 0,
    /// As opaque, cutting out below the material's alpha cutoff.
    Mask = 1,
    /// Blended, farthest first, depth tested but not written.
    Blend = 2,
}

/// What a pipeline is specialised for. On a software rasterizer both
/// sides of a branch run (under a mask), so a texture a material lacks
/// would still be sampled, and a shader that may discard loses the early
/// depth test: each material's pipeline is compiled with exactly what it
/// uses (override constants), so the driver drops the rest.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub(super) struct Pipeline {
    /// Blended ones sort last.
    pass: Pass,
    /// The shader's `features` bits: textures used, unlit.
    features: u32,
    /// Back faces drawn.
    double_sided: bool,
    /// Every light of the frame is directional: the falloff and cone
    /// arithmetic is compiled out (most outdoor scenes have only a sun).
    suns_only: bool,
    /// What the shadow code reads (only with the `shadows` feature;
    /// without, always 0): `MAPS`, `CONTACT`, and which kinds of maps
    /// (`SUN_MAPS`, `SPOT_MAPS`, `POINT_MAPS`). Fixed per pipeline, as
    /// `features`: on a software rasterizer code behind a branch (or a
    /// loop of no turns) costs every pixel it is compiled for.
    shadows: u8,
    /// How many lights the tile drawn has (see `tiles`): the shader's
    /// light loop is compiled for that count. A count in a uniform would
    /// be one too, by lavapipe, but afresh (and slowly) whenever it
    /// changes between draws.
    lights: u8,
    /// Some instance drawn by it is tinted or highlighted: tint and
    /// highlight are handed to its fragments (else they are constants,
    /// one varying fewer at every vertex and fragment).
    look: bool,
    /// Its instances' transforms mirror (a negative determinant): their
    /// triangles wind the other way round, so front faces are clockwise
    /// (as glTF asks).
    mirrored: bool,
    /// The material's metallic factor is 0, so its specular colour is
    /// the same grey 0.04 for every pixel: the Fresnel term is worked out
    /// once, not per channel (a constant the compiler folds, as a
    /// hand-written shader for one material would).
    dielectric: bool,
}

/// The `features` bits of a material's textures (one a slot).
const TEXTURES: u32 = 31;
/// The textures that colour the surface or set its roughness: base
/// colour and metallic-roughness.
const SURFACE_TEXTURES: u32 = 3;
/// The `features` bit of a mesh with vertex colours.
const VERTEX_COLOURS: u32 = 64;
/// The `features` bit of a material with a normal map.
const NORMAL_MAP: u32 = 4;
/// The `features` bit of a material with a texture on coordinate set 1;
/// bit 8 + k says texture slot k is one.
const SECOND_UV: u32 = 128;
/// `Pipeline::shadows` bits: shadow maps read; contact shadows marched.
#[cfg(feature = "shadows")]
const MAPS: u8 = 1;
#[cfg(feature = "shadows")]
const CONTACT: u8 = 2;
/// `Pipeline::shadows` bits: the frame has cascades, spot maps, cube
/// faces (mesh_shadow.wgsl's `map_kinds`, shifted).
#[cfg(feature = "shadows")]
const SUN_MAPS: u8 = 4;
#[cfg(feature = "shadows")]
const SPOT_MAPS: u8 = 8;
#[cfg(feature = "shadows")]
const POINT_MAPS: u8 = 16;

/// What the 3D pass drew, for [`FrameStats`](super::FrameStats).
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Drawn {
    pub draw_calls: u32,
    pub instances: u32,
    pub bytes: u64,
}

pub(crate) struct MeshPass {
    scene_buffer: wgpu::Buffer,
    /// Group 0 for each tile: the scene and the tile's slot.
    scene_groups: Vec<wgpu::BindGroup>,
    tiles: Vec<tiles::Tile>,
    material_layout: wgpu::BindGroupLayout,
    shader: wgpu::ShaderModule,
    layout: wgpu::PipelineLayout,
    format: wgpu::TextureFormat,
    /// By what a material uses (see [`Pipeline`]), made with its first
    /// material.
    pipelines: HashMap<Pipeline, wgpu::RenderPipeline>,
    instances: GrowingBuffer,
    depth: Option<(UVec2, wgpu::TextureView)>,
    /// By mesh id (the store's numbering): `None` for ids registered
    /// without GPU data.
    meshes: Vec<Option<GpuMesh>>,
    materials: Vec<GpuMaterial>,
    /// The lighting every material's glow was last written for (`None`
    /// once a material is added).
    glows_for: Option<Lighting>,
    white: wgpu::TextureView,
    flat_normal: wgpu::TextureView,
    samplers: HashMap<Sampler, wgpu::Sampler>,
    scratch: Vec<(Pipeline, f32, usize)>,
    /// The frame's instanced draws: instance range, pipeline, mesh.
    runs: Vec<(std::ops::Range<u32>, Pipeline, MeshId)>,
    staged: Vec<Instance>,
    /// Whether the last frame's lights were all directional: the
    /// pipelines a new model's parts are made with first.
    suns_only: bool,
    #[cfg(feature = "shadows")]
    shadow_maps: shadow_maps::ShadowMaps,
    /// This frame's casters as bytes (see `ShadowMaps::encode`).
    #[cfg(feature = "shadows")]
    shadow_key: Vec<u8>,
    /// What the last frame's shadows read (as `suns_only`).
    shadows: u8,
    /// Meshes given a new shape so far ([`MeshPass::reshape`]): in the
    /// shadow maps' key, as the draws alone do not show it.
    #[cfg(feature = "shadows")]
    reshapes: u64,
}

impl MeshPass {
    pub(crate) fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        format: wgpu::TextureFormat,
    ) -> MeshPass {
        // The shadow functions the light loop calls: the real ones with
        // the feature, ones that let every light through without.
        #[cfg(feature = "shadows")]
        let shadow_source = include_str!("mesh_shadow.wgsl");
        #[cfg(not(feature = "shadows"))]
        let shadow_source = include_str!("mesh_unshadowed.wgsl");
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("mesh.wgsl"),
            source: wgpu::ShaderSource::Wgsl(
                format!("{}\n{shadow_source}", include_str!("mesh.wgsl")).into(),
            ),
        });
        let uniform = |binding| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        };
        let scene_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("3d scene"),
            entries: &[uniform(0)],
        });
        let mut entries = vec![uniform(0)];
        for b in 1..=5 {
            entries.push(wgpu::BindGroupLayoutEntry {
                binding: b,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: super::texture_binding(),
                count: None,
            });
        }
        for b in 6..=10 {
            entries.push(wgpu::BindGroupLayoutEntry {
                binding: b,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                count: None,
            });
        }
        let material_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("3d material"),
            entries: &entries,
        });
        let scene_buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("3d scene"),
            size: SCENE_SLOT * tiles::MAX_TILES as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        // A group a tile, each with its slot of the scene buffer: the scene
        // and the tile's lights together (the tile as a uniform buffer of
        // its own, a fourth in the fragment stage with shadows, crashed
        // lavapipe 22.3).
        let scene_groups = (0..tiles::MAX_TILES as u64)
            .map(|k| {
                device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("3d scene"),
                    layout: &scene_layout,
                    entries: &[wgpu::BindGroupEntry {
                        binding: 0,
                        resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                            buffer: &scene_buffer,
                            offset: SCENE_SLOT * k,
                            size: wgpu::BufferSize::new(std::mem::size_of::<SceneGpu>() as u64),
                        }),
                    }],
                })
            })
            .collect();
        #[cfg(feature = "shadows")]
        let shadow_maps = shadow_maps::ShadowMaps::new(device);
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("3d"),
            bind_group_layouts: &[
                Some(&scene_layout),
                Some(&material_layout),
                #[cfg(feature = "shadows")]
                Some(&shadow_maps.layout),
            ],
            immediate_size: 0,
        });
        let one = |label, texel: [u8; 4], format| {
            let t = super::texture_2d(
                device,
                label,
                UVec2::ONE,
                format,
                wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            );
            write_level(queue, &t, 0, UVec2::ONE, &texel);
            t.create_view(&Default::default())
        };
        MeshPass {
            white: one("white", [255; 4], wgpu::TextureFormat::Rgba8Unorm),
            flat_normal: one(
                "flat normal",
                [128, 128, 255, 255],
                wgpu::TextureFormat::Rgba8Unorm,
            ),
            scene_buffer,
            scene_groups,
            tiles: Vec::new(),
            material_layout,
            shader,
            layout,
            format,
            pipelines: HashMap::new(),
            instances: GrowingBuffer::new("mesh instances"),
            depth: None,
            meshes: Vec::new(),
            materials: Vec::new(),
            glows_for: None,
            samplers: HashMap::new(),
            scratch: Vec::new(),
            runs: Vec::new(),
            staged: Vec::new(),
            suns_only: false,
            #[cfg(feature = "shadows")]
            shadow_maps,
            #[cfg(feature = "shadows")]
            shadow_key: Vec::new(),
            shadows: 0,
            #[cfg(feature = "shadows")]
            reshapes: 0,
        }
    }

    /// Uploads `model`'s images, materials and mesh parts and registers
    /// them (the parts' geometry in `store`, for picking).
    pub(crate) fn add_model(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        model: &Model,
        store: &mut crate::model::MeshStore,
    ) -> crate::model::ModelMeshes {
        // Textures upload on a second thread while this one uploads the
        // meshes: mip chains and texel copies are half of a textured
        // model's upload, and the two share nothing.
        let (parts, textures) = std::thread::scope(|s| {
            let worker = s.spawn(|| material::upload_textures(device, queue, model));
            let parts = self.upload_parts(device, queue, model.meshes_read());
            let textures = worker.join().unwrap_or_else(|_| {
                log::error!("{}: uploading its textures failed", model.path);
                HashMap::new()
            });
            (parts, textures)
        });
        self.register(device, queue, model, parts, &textures, store)
    }

    /// Uploads each mesh part and makes its pipeline; nothing is
    /// registered until [`MeshPass::register`], so a model whose images
    /// fail after this leaves nothing behind.
    pub(crate) fn upload_parts(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        read: crate::model::MeshesRead<'_>,
    ) -> UploadedParts {
        let default = Material::default();
        let mut meshes = Vec::with_capacity(read.meshes.len());
        for mesh in read.meshes {
            let mut parts = Vec::with_capacity(mesh.parts.len());
            for part in &mesh.parts {
                // A material index past the model's is the default one,
                // which comes after them.
                let index = part
                    .material
                    .filter(|&i| i < read.materials.len())
                    .unwrap_or(read.materials.len());
                let m = read.materials.get(index).unwrap_or(&default);
                let mut pipeline = Pipeline {
                    suns_only: self.suns_only,
                    shadows: self.shadows,
                    ..material::pipeline_of(m, read.images)
                };
                if !part.colors.is_empty() {
                    pipeline.features |= VERTEX_COLOURS;
                }
                self.make_pipeline(device, pipeline);
                let gpu = GpuMesh {
                    vertices: interleaved(
                        device,
                        queue,
                        "mesh vertices",
                        part.positions.len(),
                        vertex_of(part),
                    ),
                    // Colours (white where it has none) and tangents.
                    extras: (pipeline.features & EXTRA_FEATURES != 0).then(|| {
                        interleaved(
                            device,
                            queue,
                            "mesh colours, tangents and second uvs",
                            part.positions.len(),
                            extra_of(part),
                        )
                    }),
                    indices: buffer_with(
                        device,
                        queue,
                        "mesh indices",
                        bytemuck::cast_slice(&part.indices),
                        wgpu::BufferUsages::INDEX,
                    ),
                    index_count: part.indices.len() as u32,
                    material: index,
                    bounds: part.bounds,
                    pipeline,
                };
                // Picking's copy, made here too: it is the rest of a
                // part's cost.
                let geometry = crate::model::MeshGeometry {
                    positions: part.positions.clone(),
                    indices: part.indices.clone(),
                    bounds: part.bounds,
                };
                parts.push((geometry, gpu));
            }
            meshes.push(parts);
        }
        // The copies start now, while the caller goes on.
        queue.submit([]);
        UploadedParts { meshes }
    }

    /// Uploads `model`'s textures and registers `parts`, uploaded from
    /// its meshes before its images were decoded.
    pub(crate) fn add_uploaded(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        model: &Model,
        parts: UploadedParts,
        store: &mut crate::model::MeshStore,
    ) -> crate::model::ModelMeshes {
        let textures = material::upload_textures(device, queue, model);
        self.register(device, queue, model, parts, &textures, store)
    }

    /// Rewrites mesh `id`'s vertices with `part`'s, which must have as
    /// many, and its bounds with `bounds`; its triangles, material and
    /// pipeline stay.
    pub(crate) fn reshape(
        &mut self,
        queue: &wgpu::Queue,
        id: MeshId,
        part: &crate::model::MeshPart,
        bounds: crate::model::Aabb,
    ) -> Result<(), String> {
        let mesh = self
            .meshes
            .get_mut(id.0 as usize)
            .and_then(Option::as_mut)
            .ok_or("no such mesh is registered")?;
        let had = mesh.vertices.size() as usize / std::mem::size_of::<Vertex>();
        let n = part.positions.len();
        if n != had {
            return Err(format!("it has {had} vertices, the new shape {n}"));
        }
        let vertices: Vec<Vertex> = (0..n).map(vertex_of(part)).collect();
        queue.write_buffer(&mesh.vertices, 0, bytemuck::cast_slice(&vertices));
        if let Some(extras) = &mesh.extras {
            let extra: Vec<VertexExtra> = (0..n).map(extra_of(part)).collect();
            queue.write_buffer(extras, 0, bytemuck::cast_slice(&extra));
        }
        mesh.bounds = bounds;
        // Shadow maps drawn from the old shape are stale.
        #[cfg(feature = "shadows")]
        {
            self.reshapes += 1;
        }
        Ok(())
    }

    /// Registers uploaded parts with `model`'s materials (their bind
    /// groups made over `textures`), giving each part its id in `store`.
    fn register(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        model: &Model,
        parts: UploadedParts,
        textures: &HashMap<(usize, bool), wgpu::TextureView>,
        store: &mut crate::model::MeshStore,
    ) -> crate::model::ModelMeshes {
        let first_material = self.materials.len();
        let default = Material::default();
        for m in model.materials.iter().chain(std::iter::once(&default)) {
            let group = self.material(device, queue, m, textures);
            self.materials.push(group);
        }
        self.glows_for = None;
        let parts = parts
            .meshes
            .into_iter()
            .map(|mesh| {
                mesh.into_iter()
                    .map(|(geometry, mut gpu)| {
                        gpu.material += first_material;
                        let id = store.add(geometry);
                        let at = id.0 as usize;
                        if self.meshes.len() <= at {
                            self.meshes.resize_with(at + 1, || None);
                        }
                        self.meshes[at] = Some(gpu);
                        id
                    })
                    .collect()
            })
            .collect();
        crate::model::ModelMeshes { parts }
    }

    /// Makes the pipeline for `key` if it is not made yet.
    fn make_pipeline(&mut self, device: &wgpu::Device, key: Pipeline) {
        if self.pipelines.contains_key(&key) {
            return;
        }
        let blend = key.pass == Pass::Blend;
        let label = format!(
            "mesh {:?} {:#x}{}",
            key.pass,
            key.features,
            if key.double_sided {
                " double-sided"
            } else {
                ""
            }
        );
        let extras = key.features & EXTRA_FEATURES != 0;
        // The entry points with tint and highlight varyings.
        let looked = key.look || extras;
        let constants = [
            ("cutout", f64::from(u8::from(key.pass == Pass::Mask))),
            ("blended", f64::from(u8::from(key.pass == Pass::Blend))),
            ("features", f64::from(key.features)),
            ("suns_only", f64::from(u8::from(key.suns_only))),
            ("tile_lights", f64::from(key.lights)),
            ("encode", f64::from(u8::from(!self.format.is_srgb()))),
            ("double_sided", f64::from(u8::from(key.double_sided))),
            ("dielectric", f64::from(u8::from(key.dielectric))),
            ("looked", f64::from(u8::from(looked))),
            (
                "fixed_surface",
                f64::from(u8::from(!looked && key.features & SURFACE_TEXTURES == 0)),
            ),
            // Finding which lights reach a pixel first pays only where a
            // tile has several, some of which may not shine there (every
            // loop runs at least once, under a mask if need be).
            (
                "reach_first",
                f64::from(u8::from(
                    key.lights > 1 && (key.shadows != 0 || !key.suns_only),
                )),
            ),
            #[cfg(feature = "shadows")]
            ("shadow_maps_on", f64::from(key.shadows & MAPS)),
            #[cfg(feature = "shadows")]
            ("contact_on", f64::from((key.shadows & CONTACT) >> 1)),
            #[cfg(feature = "shadows")]
            (
                "map_kinds",
                f64::from((key.shadows & (SUN_MAPS | SPOT_MAPS | POINT_MAPS)) >> 2),
            ),
        ];
        // Each pipeline fetches and hands on only what its material and
        // instances use (see mesh.wgsl's BareIn): without vertex
        // colours, a normal map or a second uv set no colour, tangent or
        // second uv; untinted and unhighlighted, no tint or highlight;
        // without textures no uv either. A declared attribute is fetched,
        // read or not.
        let (vs, fs, attributes): (_, _, &[wgpu::VertexAttribute]) = if extras {
            ("mesh_vs", "mesh_fs", &VERTEX_ATTRIBUTES)
        } else if key.look {
            ("mesh_plain_vs", "mesh_plain_fs", &VERTEX_ATTRIBUTES[..3])
        } else if key.features & TEXTURES != 0 {
            ("mesh_uv_vs", "mesh_uv_fs", &VERTEX_ATTRIBUTES[..3])
        } else {
            ("mesh_bare_vs", "mesh_bare_fs", &VERTEX_ATTRIBUTES[..2])
        };
        // The rows, and the tint and highlight where they are read.
        let per_instance = &INSTANCE_ATTRIBUTES[..if looked { 5 } else { 3 }];
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some(&label),
            layout: Some(&self.layout),
            vertex: wgpu::VertexState {
                module: &self.shader,
                entry_point: Some(vs),
                compilation_options: Default::default(),
                buffers: &[
                    Some(wgpu::VertexBufferLayout {
                        array_stride: std::mem::size_of::<Vertex>() as u64,
                        step_mode: wgpu::VertexStepMode::Vertex,
                        attributes,
                    }),
                    Some(wgpu::VertexBufferLayout {
                        array_stride: std::mem::size_of::<Instance>() as u64,
                        step_mode: wgpu::VertexStepMode::Instance,
                        attributes: per_instance,
                    }),
                    extras.then_some(wgpu::VertexBufferLayout {
                        array_stride: std::mem::size_of::<VertexExtra>() as u64,
                        step_mode: wgpu::VertexStepMode::Vertex,
                        attributes: &EXTRA_ATTRIBUTES,
                    }),
                ],
            },
            primitive: wgpu::PrimitiveState {
                topology: wgpu::PrimitiveTopology::TriangleList,
                front_face: if key.mirrored {
                    wgpu::FrontFace::Cw
                } else {
                    wgpu::FrontFace::Ccw
                },
                cull_mode: (!key.double_sided).then_some(wgpu::Face::Back),
                ..Default::default()
            },
            depth_stencil: Some(wgpu::DepthStencilState {
                format: DEPTH_FORMAT,
                depth_write_enabled: Some(!blend),
                // Reversed depth: nearer is greater.
                depth_compare: Some(wgpu::CompareFunction::Greater),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: &self.shader,
                entry_point: Some(fs),
                compilation_options: wgpu::PipelineCompilationOptions {
                    constants: &constants,
                    ..Default::default()
                },
                targets: &[Some(wgpu::ColorTargetState {
                    format: self.format,
                    blend: blend.then_some(wgpu::BlendState::ALPHA_BLENDING),
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        });
        self.pipelines.insert(key, pipeline);
    }

    /// True when `draw` can be drawn (its mesh has GPU data).
    pub(crate) fn knows(&self, draw: &MeshDraw) -> bool {
        self.meshes
            .get(draw.mesh.0 as usize)
            .is_some_and(Option::is_some)
    }

    /// Records the 3D pass into `encoder`: clears `target` to `clear`
    /// and the depth buffer, then draws `draws` lit by `lights`.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn draw(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        target: &wgpu::TextureView,
        size: UVec2,
        clear: wgpu::Color,
        camera: &Camera3d,
        lighting: &Lighting,
        draws: &[MeshDraw],
        lights: &[LightDraw],
        #[cfg(feature = "shadows")] shadows: &shadow_plan::Shadows3d,
    ) -> Drawn {
        let mut drawn = Drawn::default();
        if self.glows_for != Some(*lighting) {
            for m in &self.materials {
                m.light(queue, lighting);
            }
            self.glows_for = Some(*lighting);
        }
        let mut scene = scene(camera, size, lighting, lights);
        // Every mesh's world bounds (the lights' tiles are cut to them),
        // and the casters' (opaque and cut-out: how deep shadow maps reach).
        let (mut bounds, mut casters) = (crate::model::Aabb::EMPTY, crate::model::Aabb::EMPTY);
        for d in draws {
            if let Some(Some(mesh)) = self.meshes.get(d.mesh.0 as usize) {
                // An empty box stays empty (its corners infinite).
                let b = mesh.bounds.transformed(&d.world);
                if b.min.is_finite() && b.max.is_finite() {
                    bounds = bounds.union(b);
                    if mesh.pipeline.pass != Pass::Blend {
                        casters = casters.union(b);
                    }
                }
            }
        }
        #[cfg(not(feature = "shadows"))]
        let _ = casters;
        self.tiles = tiles::tiles(lights, &camera.clip_from_world(size), size, bounds);
        let all = scene.lights;
        for (k, t) in self.tiles.iter().enumerate() {
            // Each tile's lights first to last (see mesh.wgsl's Scene).
            scene.tile = t.gpu;
            let count = t.gpu.count[0] as usize;
            for (slot, &i) in scene.lights.iter_mut().zip(t.gpu.lights.iter().take(count)) {
                *slot = all[i as usize];
            }
            queue.write_buffer(
                &self.scene_buffer,
                SCENE_SLOT * k as u64,
                bytemuck::bytes_of(&scene),
            );
            drawn.bytes += std::mem::size_of::<SceneGpu>() as u64;
        }

        // Order: opaque and cut-out grouped by pipeline then mesh; blended
        // farthest first (a pipeline sorts by its pass first).
        let view = camera.view();
        let suns_only = lights
            .iter()
            .take(MAX_LIGHTS)
            .all(|l| l.light.kind == LightKind::Directional);
        self.suns_only = suns_only;
        #[cfg(feature = "shadows")]
        let plan = shadow_plan::plan(shadows, camera, size, lights, casters);
        #[cfg(feature = "shadows")]
        let shadows = if plan.layers > 0 { MAPS } else { 0 }
            | if plan.gpu.contact[2] > 0.0 {
                CONTACT
            } else {
                0
            }
            // Kinds 1, 2, 3 (directional, spot, point) as bits 4, 8, 16.
            | plan
                .gpu
                .lights
                .iter()
                .filter(|l| l.index[1] > 0 && l.index[2] > 0)
                .fold(0, |k, l| k | SUN_MAPS << (l.index[1] - 1));
        #[cfg(not(feature = "shadows"))]
        let shadows = 0;
        self.shadows = shadows;
        self.scratch.clear();
        for (i, d) in draws.iter().enumerate() {
            let Some(Some(mesh)) = self.meshes.get(d.mesh.0 as usize) else {
                continue;
            };
            let pipeline = Pipeline {
                suns_only,
                shadows,
                look: d.highlighted || d.tint != Color::WHITE,
                mirrored: d.world.matrix3.determinant() < 0.0,
                ..mesh.pipeline
            };
            let depth = view.transform_point3(d.world.translation.into()).z;
            self.scratch.push((pipeline, depth, i));
        }
        order_draws(&mut self.scratch, |i| draws[i].mesh);
        // A change of lights may need pipelines not made yet (once).
        let mut counts: Vec<u8> = self.tiles.iter().map(|t| t.gpu.count[0] as u8).collect();
        counts.sort_unstable();
        counts.dedup();
        let mut last = None;
        for k in 0..self.scratch.len() {
            let key = self.scratch[k].0;
            if last != Some(key) {
                for &lights in &counts {
                    self.make_pipeline(device, Pipeline { lights, ..key });
                }
                last = Some(key);
            }
        }
        self.staged.clear();
        self.staged
            .extend(self.scratch.iter().map(|&(_, _, i)| instance(&draws[i])));
        drawn.bytes += self
            .instances
            .write(device, queue, bytemuck::cast_slice(&self.staged));
        drawn.instances = self.staged.len() as u32;
        // Runs of one pipeline and mesh: one instanced draw each.
        self.runs.clear();
        let mut start = 0;
        while start < self.scratch.len() {
            let (pipeline, _, i) = self.scratch[start];
            let mesh_id = draws[i].mesh;
            let mut end = start + 1;
            while end < self.scratch.len()
                && self.scratch[end].0 == pipeline
                && draws[self.scratch[end].2].mesh == mesh_id
            {
                end += 1;
            }
            self.runs
                .push((start as u32..end as u32, pipeline, mesh_id));
            start = end;
        }
        #[cfg(feature = "shadows")]
        {
            let clip = camera.clip_from_world(size);
            drawn.bytes += self.shadow_maps.prepare(device, queue, &plan, size, clip);
            // What the depth passes draw, as bytes: the maps and the
            // prepass are drawn again only when it or their view changes.
            let key = &mut self.shadow_key;
            key.clear();
            key.extend_from_slice(bytemuck::cast_slice(&self.staged));
            key.extend_from_slice(&self.reshapes.to_le_bytes());
            for (range, p, id) in &self.runs {
                let caster = u32::from(p.pass != Pass::Blend);
                key.extend_from_slice(bytemuck::cast_slice(&[
                    range.start,
                    range.end,
                    id.0,
                    caster,
                ]));
            }
            if let Some(instances) = self.instances.buffer() {
                // Blended meshes cast no shadow.
                let casters: Vec<shadow_maps::DepthDraw<'_>> = self
                    .runs
                    .iter()
                    .filter(|(_, p, _)| p.pass != Pass::Blend)
                    .filter_map(|(range, _, id)| {
                        let mesh = self.meshes.get(id.0 as usize)?.as_ref()?;
                        Some(shadow_maps::DepthDraw {
                            vertices: &mesh.vertices,
                            indices: &mesh.indices,
                            index_count: mesh.index_count,
                            instances: range.clone(),
                        })
                    })
                    .collect();
                drawn.draw_calls += self.shadow_maps.encode(
                    encoder,
                    &plan,
                    clip,
                    &self.shadow_key,
                    instances,
                    &casters,
                );
            }
        }

        if self.depth.as_ref().is_none_or(|(s, _)| *s != size) {
            let t = super::texture_2d(
                device,
                "depth",
                size,
                DEPTH_FORMAT,
                wgpu::TextureUsages::RENDER_ATTACHMENT,
            );
            self.depth = Some((size, t.create_view(&Default::default())));
        }
        let Some((_, depth)) = &self.depth else {
            return drawn;
        };
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("3d"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: target,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(clear),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: depth,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(0.0),
                    store: wgpu::StoreOp::Discard,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        let Some(instances) = self.instances.buffer() else {
            return drawn;
        };
        #[cfg(feature = "shadows")]
        {
            let Some(group) = self.shadow_maps.group() else {
                return drawn;
            };
            pass.set_bind_group(2, group, &[]);
        }
        pass.set_vertex_buffer(1, instances.slice(..));
        for (k, tile) in self.tiles.iter().enumerate() {
            let [x, y, w, h] = tile.rect;
            pass.set_scissor_rect(x, y, w, h);
            pass.set_bind_group(0, &self.scene_groups[k], &[]);
            for (range, pipeline, mesh_id) in &self.runs {
                let Some(Some(mesh)) = self.meshes.get(mesh_id.0 as usize) else {
                    continue;
                };
                let key = Pipeline {
                    lights: tile.gpu.count[0] as u8,
                    ..*pipeline
                };
                let Some(p) = self.pipelines.get(&key) else {
                    continue;
                };
                pass.set_pipeline(p);
                pass.set_bind_group(1, &self.materials[mesh.material].bind_group, &[]);
                pass.set_vertex_buffer(0, mesh.vertices.slice(..));
                if let Some(extras) = &mesh.extras {
                    pass.set_vertex_buffer(2, extras.slice(..));
                }
                pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..mesh.index_count, 0, range.clone());
                drawn.draw_calls += 1;
            }
        }
        drawn
    }
}

/// How the 3D pass lights and exposes a frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lighting {
    /// Light from everywhere, linear RGB, added to every lit surface.
    pub ambient: Vec3,
    /// Multiplies the light before tonemapping.
    pub exposure: f32,
}

impl Default for Lighting {
    fn default() -> Self {
        Lighting {
            ambient: Vec3::splat(0.08),
            exposure: 1.0,
        }
    }
}

/// Vertex `i` of `part` as the vertex buffer holds it: its place,
/// normal and uvs.
fn vertex_of(part: &crate::model::MeshPart) -> impl Fn(usize) -> Vertex + '_ {
    |i| Vertex {
        position: part.positions[i].to_array(),
        normal: part.normals.get(i).copied().unwrap_or(Vec3::Z).to_array(),
        uv: part.uvs.get(i).copied().unwrap_or_default().to_array(),
    }
}

/// Vertex `i`'s colour, tangent and second uvs as the extra buffer
/// holds them.
fn extra_of(part: &crate::model::MeshPart) -> impl Fn(usize) -> VertexExtra + '_ {
    |i| VertexExtra {
        color: part.colors.get(i).copied().unwrap_or(Vec4::ONE).to_array(),
        tangent: part
            .tangents
            .get(i)
            .copied()
            .unwrap_or(Vec4::ZERO)
            .to_array(),
        // Set 0 where the part has no set 1.
        uv1: part
            .uvs1
            .get(i)
            .or(part.uvs.get(i))
            .copied()
            .unwrap_or_default()
            .to_array(),
    }
}

/// A vertex buffer of `count` items of `item`, written straight into
/// the queue's staging memory (no list of their own in between).
fn interleaved<T: Pod>(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    label: &str,
    count: usize,
    item: impl Fn(usize) -> T,
) -> wgpu::Buffer {
    let bytes = (count * std::mem::size_of::<T>()) as u64;
    let b = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: bytes.max(4),
        usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let Some(size) = std::num::NonZeroU64::new(bytes) else {
        return b;
    };
    match queue.write_buffer_with(&b, 0, size) {
        Some(mut view) => {
            // In runs of a few hundred, so the staging memory is written
            // by whole copies; the mapping is write-only.
            const RUN: usize = 256;
            let mut run = Vec::with_capacity(RUN);
            let mut out = view.slice(..);
            for start in (0..count).step_by(RUN) {
                run.clear();
                run.extend((start..count.min(start + RUN)).map(&item));
                let bytes: &[u8] = bytemuck::cast_slice(&run);
                let Some(mut slot) = out.split_off(..bytes.len()) else {
                    break;
                };
                slot.copy_from_slice(bytes);
            }
        }
        None => {
            let items: Vec<T> = (0..count).map(item).collect();
            queue.write_buffer(&b, 0, bytemuck::cast_slice(&items));
        }
    }
    b
}

/// A buffer holding `bytes` (padded to a whole, non-zero number of
/// words, as copies and bindings need), written through the queue.
fn buffer_with(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    label: &str,
    bytes: &[u8],
    usage: wgpu::BufferUsages,
) -> wgpu::Buffer {
    let b = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: (bytes.len() as u64).next_multiple_of(4).max(4),
        usage: usage | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    queue.write_buffer(&b, 0, bytes);
    b
}

/// Puts a frame's draws in the order they are drawn. Each is its
/// pipeline, the view-space z of its origin (looking down -z: more
/// negative is farther) and its index, whose mesh `mesh_of` gives.
/// Opaque and cut-out draws first, grouped by pipeline and mesh (one
/// instanced draw each) and nearest first within a group: the depth test
/// then turns away what they hide before it is shaded (on a software
/// rasterizer whole blocks of pixels; 1,000 cubes drawn far to near took
/// 8% more rasterizer time). Blended draws last, farthest first.
fn order_draws(scratch: &mut [(Pipeline, f32, usize)], mesh_of: impl Fn(usize) -> MeshId) {
    let blended = |p: &Pipeline| p.pass == Pass::Blend;
    scratch.sort_by(|a, b| {
        let (pa, pb) = (blended(&a.0), blended(&b.0));
        pa.cmp(&pb).then_with(|| {
            if pa {
                a.1.total_cmp(&b.1)
            } else {
                (a.0, mesh_of(a.2)).cmp(&(b.0, mesh_of(b.2)))
            }
        })
    });
    // Depth sorted group by group, on depth alone: cheap, and from one
    // frame to the next the order barely changes, which the stable sort
    // takes in one pass.
    let same = |a: &(Pipeline, f32, usize), b: &(Pipeline, f32, usize)| {
        !blended(&a.0) && (a.0, mesh_of(a.2)) == (b.0, mesh_of(b.2))
    };
    for group in scratch.chunk_by_mut(same) {
        if !blended(&group[0].0) {
            group.sort_by(|a, b| b.1.total_cmp(&a.1));
        }
    }
}

fn instance(d: &MeshDraw) -> Instance {
    let (m, t) = (d.world.matrix3, d.world.translation);
    let row = |i: usize| [m.x_axis[i], m.y_axis[i], m.z_axis[i], t[i]];
    Instance {
        rows: [row(0), row(1), row(2)],
        tint: d.tint.to_array(),
        highlight: if d.highlighted { 1.0 } else { 0.0 },
    }
}

fn scene(camera: &Camera3d, size: UVec2, lighting: &Lighting, lights: &[LightDraw]) -> SceneGpu {
    let mut s = SceneGpu {
        clip_from_world: camera.clip_from_world(size).to_cols_array_2d(),
        eye: camera.eye.extend(1.0).to_array(),
        // Exposed here, not per pixel (see mesh.wgsl's Scene).
        ambient: (lighting.ambient * lighting.exposure)
            .extend(lighting.exposure)
            .to_array(),
        ..Default::default()
    };
    for (n, l) in lights.iter().take(MAX_LIGHTS).enumerate() {
        let pos = l.position();
        let dir = l.direction();
        // See the shader's Light: one layout for every kind.
        let (position, cone) = match l.light.kind {
            LightKind::Directional => ((-dir).extend(0.0), [0.0, 0.0, 1.0, 0.0]),
            LightKind::Point => (pos.extend(1.0), [0.0, 0.0, 1.0, 0.0]),
            LightKind::Spot { inner, outer } => {
                let (ci, co) = (inner.cos(), outer.cos());
                (pos.extend(1.0), [co, 1.0 / (ci - co).max(1e-4), 0.0, 0.0])
            }
        };
        let inv_range2 = l.light.range.map_or(0.0, |r| 1.0 / (r * r));
        s.lights[n] = LightGpu {
            position: position.to_array(),
            direction: dir.extend(inv_range2).to_array(),
            color: {
                let c = l.light.color * (l.light.intensity * lighting.exposure);
                let to = -dir;
                half_words([c.x, c.y, c.z, to.x, to.y, to.z, 0.0, 0.0])
            },
            cone,
        };
    }
    s
}

#[cfg(test)]
mod tests {
    use super::{MeshId, Pass, Pipeline, half_words, order_draws};

    /// Opaque draws grouped by pipeline and mesh, nearest first in each
    /// group; blended ones after them all, farthest first.
    #[test]
    fn draws_go_nearest_first_and_blended_farthest_first() {
        let opaque = Pipeline::default();
        let textured = Pipeline {
            features: 1,
            ..opaque
        };
        let blend = Pipeline {
            pass: Pass::Blend,
            ..opaque
        };
        // (pipeline, view z, index); the index's mesh is index / 10.
        let mut draws = vec![
            (blend, -2.0, 30),
            (opaque, -5.0, 10),
            (textured, -9.0, 0),
            (opaque, -1.0, 11),
            (blend, -4.0, 31),
            (opaque, -3.0, 12),
            (opaque, -0.5, 20),
            (textured, -2.0, 1),
        ];
        order_draws(&mut draws, |i| MeshId(i as u32 / 10));
        let order: Vec<usize> = draws.iter().map(|d| d.2).collect();
        assert_eq!(order, [11, 12, 10, 20, 1, 0, 31, 30]);
    }

    /// Pairs go low half first, as WGSL's `unpack2x16float` reads them;
    /// what a half cannot hold is clamped, not made infinite.
    #[test]
    fn half_words_pack_pairs_low_first() {
        let w = half_words([1.0, -2.0, 0.5, 70000.0, -1e9, 0.0, 0.25, 65504.0]);
        assert_eq!(w[0], 0x3c00 | 0xc000 << 16);
        assert_eq!(w[1], 0x3800 | 0x7bff << 16);
        assert_eq!(w[2], 0xfbff);
        assert_eq!(w[3], 0x3400 | 0x7bff << 16);
    }
}
