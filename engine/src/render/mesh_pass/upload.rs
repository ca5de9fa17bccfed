//! Putting mesh parts into GPU buffers: vertices interleaved, the extras
//! only parts that use them carry.

#[allow(clippy::wildcard_imports)]
use super::*;
use bytemuck::Pod;

/// Vertex `i` of `part` as the vertex buffer holds it: its place,
/// normal and uvs.
pub(super) fn vertex_of(part: &crate::model::MeshPart) -> impl Fn(usize) -> Vertex + '_ {
    |i| Vertex {
        position: part.positions[i].to_array(),
        normal: part.normals.get(i).copied().unwrap_or(Vec3::Z).to_array(),
        uv: part.uvs.get(i).copied().unwrap_or_default().to_array(),
    }
}

/// Vertex `i`'s colour, tangent and second uvs as the extra buffer
/// holds them.
pub(super) fn extra_of(part: &crate::model::MeshPart) -> impl Fn(usize) -> VertexExtra + '_ {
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
/// `usage` adds to the vertex and copy usages (storage, for a part the
/// GPU deforms).
pub(super) fn interleaved<T: Pod>(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    label: &str,
    count: usize,
    usage: wgpu::BufferUsages,
    item: impl Fn(usize) -> T,
) -> wgpu::Buffer {
    let bytes = (count * std::mem::size_of::<T>()) as u64;
    let b = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: bytes.max(4),
        usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST | usage,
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
pub(super) fn buffer_with(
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
