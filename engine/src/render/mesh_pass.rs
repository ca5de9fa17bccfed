//! The 3D pass: meshes uploaded once and drawn instanced under a
//! [`Camera3d`], depth-buffered with reversed depth, lit by the frame's
//! lights (see `mesh.wgsl`), before the 2D batches are drawn over them.
//!
//! Opaque and cut-out meshes are drawn first, grouped by mesh (one
//! instanced draw a mesh, whatever segments show it); blended ones after,
//! farthest first, testing depth without writing it.

use std::collections::HashMap;

use glam::{UVec2, Vec3, Vec4};

mod deform;
mod draw;
mod gpu_types;
mod material;
mod pipelines;
#[cfg(feature = "shadows")]
mod shadow_maps;
#[cfg(feature = "shadows")]
pub(crate) mod shadow_plan;
#[cfg(feature = "shadows")]
mod shadow_reach;
mod tiles;
mod upload;

use super::batch::{LightDraw, MeshDraw};
use super::buffer::GrowingBuffer;
use crate::model::{Material, Model, Sampler};
use crate::primitive::MeshId;
use crate::primitive::{Color, LightKind};
use crate::view::Camera3d;
pub(crate) use draw::Frame3d;
use gpu_types::*;
use material::{GpuMaterial, write_level};
use pipelines::*;
use upload::*;

/// The most lights a frame is lit by; further ones are left out (the
/// first in drawing order count).
pub const MAX_LIGHTS: usize = 8;
const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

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
    shadows: ShadowReads,
    /// Meshes given a new shape so far ([`MeshPass::reshape`]): in the
    /// shadow maps' key, as the draws alone do not show it.
    #[cfg(feature = "shadows")]
    reshapes: u64,
    /// Whether the device deforms skinned and morphing parts (made with
    /// the first one that needs it), and the parts posed since the last
    /// frame, to deform before it draws.
    gpu_deform: bool,
    deformer: Option<deform::Deformer>,
    deforms: Vec<MeshId>,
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
            shadows: ShadowReads::default(),
            #[cfg(feature = "shadows")]
            reshapes: 0,
            gpu_deform: deform::supported(&device.limits()),
            deformer: None,
            deforms: Vec::new(),
        }
    }

    /// The places and normals of deformed mesh `id`'s vertices as the GPU
    /// holds them, its pending deforming run first.
    pub(crate) fn read_deformed(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        id: MeshId,
    ) -> Result<Vec<(Vec3, Vec3)>, String> {
        let mut encoder = device.create_command_encoder(&Default::default());
        self.run_deforms(device, &mut encoder);
        let mesh = self
            .meshes
            .get(id.0 as usize)
            .and_then(Option::as_ref)
            .filter(|m| m.deform.is_some())
            .ok_or("no such mesh is deformed on the GPU")?;
        let size = mesh.vertices.size();
        let out = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("deformed readback"),
            size,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        encoder.copy_buffer_to_buffer(&mesh.vertices, 0, &out, 0, size);
        queue.submit([encoder.finish()]);
        let slice = out.slice(..);
        let (tx, rx) = std::sync::mpsc::channel();
        slice.map_async(wgpu::MapMode::Read, move |r| {
            let _ = tx.send(r);
        });
        device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| e.to_string())?;
        rx.recv()
            .map_err(|e| e.to_string())?
            .map_err(|e| e.to_string())?;
        let mapped = slice.get_mapped_range().map_err(|e| e.to_string())?;
        let vertices: &[Vertex] = bytemuck::cast_slice(&mapped);
        Ok(vertices
            .iter()
            .map(|v| (Vec3::from(v.position), Vec3::from(v.normal)))
            .collect())
    }

    /// Whether mesh `id` is deformed on the GPU.
    pub(crate) fn deforms_on_gpu(&self, id: MeshId) -> bool {
        self.meshes
            .get(id.0 as usize)
            .and_then(Option::as_ref)
            .is_some_and(|m| m.deform.is_some())
    }

    /// Poses mesh `id` on the GPU before the next frame draws: bent by
    /// `matrices` (a skin's, from `Skin::joint_matrices`) and morphed by
    /// `weights` (the file's read at `defaults`), into the shape whose
    /// bounds, flatness and convexity the CPU found. False where the
    /// mesh is not deformed on the GPU (the caller reshapes it then).
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn deform(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        id: MeshId,
        matrices: Option<&[glam::Affine3A]>,
        weights: &[f32],
        defaults: &[f32],
        shape: (crate::mesh::Aabb, bool, bool),
    ) -> bool {
        let Some(mesh) = self.meshes.get_mut(id.0 as usize).and_then(Option::as_mut) else {
            return false;
        };
        let Some(d) = mesh.deform.as_mut() else {
            return false;
        };
        d.set(device, queue, matrices, weights, defaults);
        (mesh.bounds, mesh.flat, mesh.convex) = shape;
        if !self.deforms.contains(&id) {
            self.deforms.push(id);
        }
        // Shadow maps drawn from the old shape are stale.
        #[cfg(feature = "shadows")]
        {
            self.reshapes += 1;
        }
        true
    }

    /// Records the deforming of every part posed since the last frame.
    pub(crate) fn run_deforms(
        &mut self,
        device: &wgpu::Device,
        encoder: &mut wgpu::CommandEncoder,
    ) {
        if self.deforms.is_empty() {
            return;
        }
        let deformer = self
            .deformer
            .get_or_insert_with(|| deform::Deformer::new(device));
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("deform"),
            timestamp_writes: None,
        });
        for id in self.deforms.drain(..) {
            if let Some(mesh) = self.meshes.get_mut(id.0 as usize).and_then(Option::as_mut)
                && let Some(mut d) = mesh.deform.take()
            {
                d.record(device, deformer, mesh, &mut pass);
                mesh.deform = Some(d);
            }
        }
    }

    /// Uploads `model`'s images, materials and mesh parts and registers
    /// them (the parts' geometry in `store`, for picking).
    pub(crate) fn add_model(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        model: &Model,
        store: &mut crate::mesh::MeshStore,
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
                let usage = deform::vertex_usage(part);
                let extras = pipeline.features & EXTRA_FEATURES != 0;
                let mut gpu = GpuMesh {
                    vertices: interleaved(
                        device,
                        queue,
                        "mesh vertices",
                        part.positions.len(),
                        usage,
                        vertex_of(part),
                    ),
                    // Colours (white where it has none) and tangents.
                    extras: extras.then(|| {
                        interleaved(
                            device,
                            queue,
                            "mesh colours, tangents and second uvs",
                            part.positions.len(),
                            usage,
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
                    flat: crate::mesh::is_flat(&part.positions),
                    convex: crate::mesh::is_convex(&part.positions, &part.indices),
                    pipeline,
                    deform: None,
                };
                if self.gpu_deform {
                    gpu.deform = deform::Deform::new(device, queue, part, extras);
                }
                // Picking's copy, made here too: it is the rest of a
                // part's cost.
                let geometry = crate::mesh::MeshGeometry {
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
        store: &mut crate::mesh::MeshStore,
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
        bounds: crate::mesh::Aabb,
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
        mesh.flat = crate::mesh::is_flat(&part.positions);
        mesh.convex = crate::mesh::is_convex(&part.positions, &part.indices);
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
        store: &mut crate::mesh::MeshStore,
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

    /// True when `draw` can be drawn (its mesh has GPU data).
    pub(crate) fn has_gpu_mesh(&self, draw: &MeshDraw) -> bool {
        self.meshes
            .get(draw.mesh.0 as usize)
            .is_some_and(Option::is_some)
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
