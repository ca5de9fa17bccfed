//! Morphing and skinning on the GPU (`deform.wgsl`): a part that morph
//! targets or joints move keeps its vertices as read in storage buffers,
//! and a compute pass writes the posed ones into the part's own vertex
//! buffers before the frame draws, so skinned and still parts share one
//! draw path (and the shadow maps read the posed shape too).

#[allow(clippy::wildcard_imports)]
use super::*;
use bytemuck::{Pod, Zeroable};
use glam::Affine3A;

// The flags of deform.wgsl.
const SKINNED: u32 = 1;
const NORMAL_DELTAS: u32 = 2;
const TANGENT_DELTAS: u32 = 4;
const EXTRAS: u32 = 8;
const EIGHT: u32 = 16;
const WORKGROUP: u32 = 64;

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
struct Params {
    vertices: u32,
    active: u32,
    joints: u32,
    flags: u32,
    influence_at: u32,
    positions_at: u32,
    normals_at: u32,
    tangents_at: u32,
    joints_at: u32,
    pad: [u32; 3],
}

/// The compute pipeline, made with the pass.
pub(super) struct Deformer {
    layout: wgpu::BindGroupLayout,
    pipeline: wgpu::ComputePipeline,
}

impl Deformer {
    pub(super) fn new(device: &wgpu::Device) -> Deformer {
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("deform.wgsl"),
            source: wgpu::ShaderSource::Wgsl(include_str!("../deform.wgsl").into()),
        });
        let storage = |binding, read_only| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::COMPUTE,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Storage { read_only },
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        };
        let mut entries = vec![wgpu::BindGroupLayoutEntry {
            binding: 0,
            visibility: wgpu::ShaderStages::COMPUTE,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        }];
        entries.extend((1..=2).map(|b| storage(b, true)));
        entries.extend((3..=4).map(|b| storage(b, false)));
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("deform"),
            entries: &entries,
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("deform"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some("deform"),
            layout: Some(&pipeline_layout),
            module: &shader,
            entry_point: Some("deform"),
            compilation_options: Default::default(),
            cache: None,
        });
        Deformer { layout, pipeline }
    }
}

/// Whether a device of `limits` can deform on the GPU: compute shaders
/// (none where the limits allow no workgroup, as on WebGL2) and the four
/// storage buffers `deform.wgsl` binds.
pub(crate) fn supported(limits: &wgpu::Limits) -> bool {
    limits.max_compute_workgroups_per_dimension > 0
        && limits.max_compute_invocations_per_workgroup >= WORKGROUP
        && limits.max_storage_buffers_per_shader_stage >= 4
}

/// A part's vertices as read, and what moves them.
pub(super) struct Deform {
    vertices: u32,
    params: wgpu::Buffer,
    /// The vertices as read, their joints and weights, and the targets'
    /// changes (see `deform.wgsl`).
    statics: wgpu::Buffer,
    /// The frame's active targets and joint matrices, grown as needed
    /// (the bind group made anew then).
    dynamics: wgpu::Buffer,
    /// Bound for the extras of a part that has none.
    spare: wgpu::Buffer,
    group: Option<wgpu::BindGroup>,
    params_cpu: Params,
    /// How many morph targets the part has.
    targets: usize,
}

/// The storage usage a deformable part's vertex buffers need (and the
/// copy out that reads the posed vertices back), and nothing for the
/// rest.
pub(super) fn vertex_usage(part: &crate::model::MeshPart) -> wgpu::BufferUsages {
    if deformable(part) {
        wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC
    } else {
        wgpu::BufferUsages::empty()
    }
}

/// A part that joints or morph targets can move.
pub(super) fn deformable(part: &crate::model::MeshPart) -> bool {
    !part.joints.is_empty() || part.targets.count > 0
}

impl Deform {
    /// The buffers for `part`, or `None` when it is not deformable or
    /// its targets pass what one storage binding may hold (the CPU
    /// deforms it then).
    pub(super) fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        part: &crate::model::MeshPart,
        extras: bool,
    ) -> Option<Deform> {
        if !deformable(part) {
            return None;
        }
        let n = part.positions.len();
        let source: Vec<f32> = (0..n)
            .flat_map(|i| {
                let p = part.positions[i];
                let nrm = part.normals.get(i).copied().unwrap_or(Vec3::Z);
                let t = part.tangents.get(i).copied().unwrap_or(Vec4::ZERO);
                [p.x, p.y, p.z, nrm.x, nrm.y, nrm.z, t.x, t.y, t.z, t.w]
            })
            .collect();
        let skinned = part.joints.len() == n && part.weights.len() == n;
        let eight = skinned && part.joints1.len() == n && part.weights1.len() == n;
        let influence: Vec<u32> = if skinned {
            (0..n)
                .flat_map(|i| {
                    let (j1, w1) = if eight {
                        (part.joints1[i], part.weights1[i])
                    } else {
                        ([0; 4], Vec4::ZERO)
                    };
                    let j = part.joints[i].into_iter().chain(j1).map(u32::from);
                    let w = part.weights[i]
                        .to_array()
                        .into_iter()
                        .chain(w1.to_array())
                        .map(f32::to_bits);
                    j.chain(w).collect::<Vec<u32>>()
                })
                .collect()
        } else {
            Vec::new()
        };
        let t = &part.targets;
        // Everything as words, one after another.
        let mut statics: Vec<u32> = source.iter().map(|f| f.to_bits()).collect();
        let influence_at = statics.len() as u32;
        statics.extend(&influence);
        let mut push = |d: &[Vec3]| -> u32 {
            let at = statics.len() as u32;
            statics.extend(d.iter().flat_map(|v| v.to_array()).map(f32::to_bits));
            at
        };
        let positions_at = push(&t.positions);
        let normals_at = push(&t.normals);
        let tangents_at = push(&t.tangents);
        let limit = device.limits().max_storage_buffer_binding_size;
        if (statics.len() as u64) * 4 > limit || statics.len() > u32::MAX as usize {
            return None;
        }
        let storage = |label, bytes: &[u8]| {
            buffer_with(device, queue, label, bytes, wgpu::BufferUsages::STORAGE)
        };
        let mut flags = 0;
        if skinned {
            flags |= SKINNED;
        }
        if !t.normals.is_empty() {
            flags |= NORMAL_DELTAS;
        }
        if !t.tangents.is_empty() {
            flags |= TANGENT_DELTAS;
        }
        if extras {
            flags |= EXTRAS;
        }
        if eight {
            flags |= EIGHT;
        }
        let params_cpu = Params {
            vertices: n as u32,
            flags,
            influence_at,
            positions_at,
            normals_at,
            tangents_at,
            ..Params::default()
        };
        Some(Deform {
            vertices: n as u32,
            params: buffer_with(
                device,
                queue,
                "deform params",
                bytemuck::bytes_of(&params_cpu),
                wgpu::BufferUsages::UNIFORM,
            ),
            statics: storage("deform statics", bytemuck::cast_slice(&statics)),
            dynamics: storage("deform dynamics", &[0; 64]),
            spare: storage("deform spare", &[0; 16]),
            group: None,
            params_cpu,
            targets: t.count,
        })
    }

    /// Writes this frame's joint matrices and morph weights (each
    /// target's weight less the file's, the zero ones left out).
    pub(super) fn set(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        matrices: Option<&[Affine3A]>,
        weights: &[f32],
        defaults: &[f32],
    ) {
        // Only targets the part has: a longer list (a mesh whose parts
        // hold fewer targets than its first) would read past the changes.
        let active: Vec<[u32; 2]> = crate::model::morph_steps(self.targets, weights, defaults)
            .map(|(k, by)| [k as u32, by.to_bits()])
            .collect();
        let rows: Vec<[f32; 4]> = matrices
            .unwrap_or(&[])
            .iter()
            .flat_map(|m| {
                let (x, y, z, t) = (
                    m.matrix3.x_axis,
                    m.matrix3.y_axis,
                    m.matrix3.z_axis,
                    m.translation,
                );
                [
                    [x.x, y.x, z.x, t.x],
                    [x.y, y.y, z.y, t.y],
                    [x.z, y.z, z.z, t.z],
                ]
            })
            .collect();
        // The active pairs, then (four-word aligned) the joints' rows.
        let mut words: Vec<u32> = active.iter().flatten().copied().collect();
        words.resize(words.len().next_multiple_of(4), 0);
        let joints_at = words.len() as u32;
        words.extend(rows.iter().flatten().map(|f| f.to_bits()));
        let bytes: &[u8] = bytemuck::cast_slice(&words);
        if bytes.len() as u64 > self.dynamics.size() {
            self.dynamics = buffer_with(
                device,
                queue,
                "deform dynamics",
                bytes,
                wgpu::BufferUsages::STORAGE,
            );
            self.group = None;
        } else if !bytes.is_empty() {
            queue.write_buffer(&self.dynamics, 0, bytes);
        }
        self.params_cpu = Params {
            active: active.len() as u32,
            joints: (rows.len() / 3) as u32,
            joints_at,
            ..self.params_cpu
        };
        queue.write_buffer(&self.params, 0, bytemuck::bytes_of(&self.params_cpu));
    }

    /// Records the deforming of `mesh`'s vertices into `pass`.
    pub(super) fn record(
        &mut self,
        device: &wgpu::Device,
        deformer: &Deformer,
        mesh: &GpuMesh,
        pass: &mut wgpu::ComputePass<'_>,
    ) {
        let extras = mesh.extras.as_ref().unwrap_or(&self.spare);
        let group = self.group.get_or_insert_with(|| {
            fn bind(binding: u32, buffer: &wgpu::Buffer) -> wgpu::BindGroupEntry<'_> {
                wgpu::BindGroupEntry {
                    binding,
                    resource: buffer.as_entire_binding(),
                }
            }
            device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("deform"),
                layout: &deformer.layout,
                entries: &[
                    bind(0, &self.params),
                    bind(1, &self.statics),
                    bind(2, &self.dynamics),
                    bind(3, &mesh.vertices),
                    bind(4, extras),
                ],
            })
        });
        pass.set_pipeline(&deformer.pipeline);
        pass.set_bind_group(0, &*group, &[]);
        pass.dispatch_workgroups(self.vertices.div_ceil(WORKGROUP), 1, 1);
    }
}
