//! The 3D pass's data as the GPU reads it: vertices, instances, lights
//! and the scene uniform, and the vertex layouts that describe them.

#[allow(clippy::wildcard_imports)]
use super::*;
use bytemuck::{Pod, Zeroable};

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub(crate) struct Vertex {
    pub(super) position: [f32; 3],
    pub(super) normal: [f32; 3],
    pub(super) uv: [f32; 2],
}

/// What only pipelines with vertex colours, a normal map or a texture
/// on the second coordinate set fetch, in a buffer of its own: other
/// parts neither upload nor store it.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub(super) struct VertexExtra {
    pub(super) color: [f32; 4],
    pub(super) tangent: [f32; 4],
    pub(super) uv1: [f32; 2],
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub(super) struct Instance {
    /// The world transform's first three rows (the fourth is 0, 0, 0, 1):
    /// the normal matrix is worked out from them in the vertex stage,
    /// where three cross products cost less than fetching it (and the
    /// bytes uploaded are fewer: 56 an instance instead of 128).
    pub(super) rows: [[f32; 4]; 3],
    pub(super) tint: [u8; 4],
    /// 1 when highlighted.
    pub(super) highlight: f32,
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub(super) struct LightGpu {
    pub(super) position: [f32; 4],
    pub(super) direction: [f32; 4],
    /// Half floats (see `half_words`): the colour, then the way to it.
    pub(super) color: [u32; 4],
    pub(super) cone: [f32; 4],
}

/// Eight numbers as half floats two to a word, as mesh.wgsl's
/// `unpack2x16float` reads them (the first of a pair in the low half),
/// clamped to what a half holds. A fragment shader on llvmpipe fetches
/// each word of a uniform lane by lane: two numbers a word halve that.
pub(super) fn half_words(v: [f32; 8]) -> [u32; 4] {
    let half = |v: f32| u32::from(half::f16::from_f32(v.clamp(-65504.0, 65504.0)).to_bits());
    std::array::from_fn(|k| half(v[2 * k]) | half(v[2 * k + 1]) << 16)
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub(super) struct SceneGpu {
    pub(super) clip_from_world: [[f32; 4]; 4],
    pub(super) eye: [f32; 4],
    pub(super) ambient: [f32; 4],
    pub(super) lights: [LightGpu; MAX_LIGHTS],
    /// The lights of the tile drawn with this slot.
    pub(super) tile: tiles::TileGpu,
}

/// The scene buffer's slots, one a tile, are this far apart.
pub(super) const SCENE_SLOT: u64 = std::mem::size_of::<SceneGpu>().next_multiple_of(256) as u64;

pub(super) const VERTEX_ATTRIBUTES: [wgpu::VertexAttribute; 3] =
    wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x2];
pub(super) const EXTRA_ATTRIBUTES: [wgpu::VertexAttribute; 3] =
    wgpu::vertex_attr_array![3 => Float32x4, 4 => Float32x4, 10 => Float32x2];
/// Pipelines that read [`VertexExtra`] (vertex buffer 2).
pub(super) const EXTRA_FEATURES: u32 = VERTEX_COLOURS | NORMAL_MAP | SECOND_UV;
pub(super) const INSTANCE_ATTRIBUTES: [wgpu::VertexAttribute; 5] = wgpu::vertex_attr_array![
    5 => Float32x4, 6 => Float32x4, 7 => Float32x4, 8 => Unorm8x4, 9 => Float32
];

/// One uploaded mesh part.
pub(super) struct GpuMesh {
    pub(super) vertices: wgpu::Buffer,
    /// Colours and tangents, where the pipeline reads them.
    pub(super) extras: Option<wgpu::Buffer>,
    pub(super) indices: wgpu::Buffer,
    pub(super) index_count: u32,
    pub(super) material: usize,
    /// Bounds in the mesh's space, for fitting shadow maps and tiles.
    pub(super) bounds: crate::mesh::Aabb,
    /// All in one plane: it shadows nothing of itself (see
    /// `shadow_reach`).
    pub(super) flat: bool,
    /// A convex solid (see `crate::mesh::is_convex`).
    pub(super) convex: bool,
    /// The material's pipeline, with the vertex-colour bit when the part
    /// has `COLOR_0`.
    pub(super) pipeline: Pipeline,
    /// Where joints or morph targets move it on the GPU, its vertices as
    /// read and what moves them.
    pub(super) deform: Option<super::deform::Deform>,
}

/// A model's mesh parts on the GPU with their picking geometry, mesh by
/// mesh, before they are registered ([`MeshPass::register`]).
pub(crate) struct UploadedParts {
    pub(super) meshes: Vec<Vec<(crate::mesh::MeshGeometry, GpuMesh)>>,
}

#[cfg(test)]
mod tests {
    use super::half_words;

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
