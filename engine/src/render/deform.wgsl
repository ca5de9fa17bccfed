// Morphing and skinning on the GPU: each invocation takes one vertex of
// a mesh part as it was read (at the file's morph weights), adds the
// active morph targets' changes, bends it by the weighted sum of up to
// eight joint matrices, and writes its place, normal and tangent into
// the part's own vertex buffers, which every draw and shadow map then
// reads as any other mesh's. The CPU does the same for picking
// (`MeshPart::morphed`, `MeshPart::skinned`).

struct Params {
    vertices: u32,
    // How many (target, weight) pairs start `dynamics`.
    actives: u32,
    // How many joint matrices (three rows each) `dynamics` holds.
    joints: u32,
    flags: u32,
    // Where things start, in words: in `statics` the influences and the
    // position, normal and tangent changes; in `dynamics` the joints.
    influence_at: u32,
    positions_at: u32,
    normals_at: u32,
    tangents_at: u32,
    joints_at: u32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
}

const SKINNED: u32 = 1u;
const NORMAL_DELTAS: u32 = 2u;
const TANGENT_DELTAS: u32 = 4u;
const EXTRAS: u32 = 8u;
const EIGHT: u32 = 16u;

@group(0) @binding(0) var<uniform> params: Params;
// What stays, in one buffer (four storage buffers in all, what every
// device with compute shaders binds): per vertex its position (3),
// normal (3) and tangent (4) as read; then per vertex eight joints and
// the bits of their eight weights; then per target and vertex three
// floats of position change, then of normal, then of tangent.
@group(0) @binding(1) var<storage, read> statics: array<u32>;
// What each frame writes: the targets whose weight differs from the
// file's (index, and the bits of how much), then three rows a joint of
// the skin matrices of `Skin::joint_matrices`.
@group(0) @binding(2) var<storage, read> dynamics: array<u32>;
// The drawn vertex: position (3), normal (3), uv (2).
@group(0) @binding(3) var<storage, read_write> vertices: array<f32>;
// The drawn extras: colour (4), tangent (4), second uv (2).
@group(0) @binding(4) var<storage, read_write> extras: array<f32>;

fn float(at: u32) -> f32 {
    return bitcast<f32>(statics[at]);
}

fn delta(at: u32) -> vec3<f32> {
    return vec3<f32>(float(at), float(at + 1u), float(at + 2u));
}

fn row(at: u32) -> vec4<f32> {
    return bitcast<vec4<f32>>(vec4<u32>(dynamics[at], dynamics[at + 1u], dynamics[at + 2u], dynamics[at + 3u]));
}

@compute @workgroup_size(64)
fn deform(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if i >= params.vertices {
        return;
    }
    let s = i * 10u;
    var p = vec3<f32>(float(s), float(s + 1u), float(s + 2u));
    let n0 = vec3<f32>(float(s + 3u), float(s + 4u), float(s + 5u));
    let t0 = vec4<f32>(float(s + 6u), float(s + 7u), float(s + 8u), float(s + 9u));
    var n = n0;
    var t = t0.xyz;
    for (var k = 0u; k < params.actives; k = k + 1u) {
        let which = dynamics[2u * k];
        let w = bitcast<f32>(dynamics[2u * k + 1u]);
        let at = (which * params.vertices + i) * 3u;
        p = p + delta(params.positions_at + at) * w;
        if (params.flags & NORMAL_DELTAS) != 0u {
            n = n + delta(params.normals_at + at) * w;
        }
        if (params.flags & TANGENT_DELTAS) != 0u {
            t = t + delta(params.tangents_at + at) * w;
        }
    }
    if (params.flags & SKINNED) != 0u {
        // Four joints, or eight: their indices and weights in four
        // words each (a joint past the skin's counts for nothing).
        let b = params.influence_at + i * 16u;
        let last = max(params.joints, 1u) - 1u;
        let j0 = min(vec4<u32>(statics[b], statics[b + 1u], statics[b + 2u], statics[b + 3u]), vec4<u32>(last));
        let w0 = bitcast<vec4<f32>>(vec4<u32>(statics[b + 8u], statics[b + 9u], statics[b + 10u], statics[b + 11u]));
        var r0 = row(params.joints_at + j0.x * 12u) * w0.x + row(params.joints_at + j0.y * 12u) * w0.y
            + row(params.joints_at + j0.z * 12u) * w0.z + row(params.joints_at + j0.w * 12u) * w0.w;
        var r1 = row(params.joints_at + j0.x * 12u + 4u) * w0.x + row(params.joints_at + j0.y * 12u + 4u) * w0.y
            + row(params.joints_at + j0.z * 12u + 4u) * w0.z + row(params.joints_at + j0.w * 12u + 4u) * w0.w;
        var r2 = row(params.joints_at + j0.x * 12u + 8u) * w0.x + row(params.joints_at + j0.y * 12u + 8u) * w0.y
            + row(params.joints_at + j0.z * 12u + 8u) * w0.z + row(params.joints_at + j0.w * 12u + 8u) * w0.w;
        var total = dot(w0, vec4<f32>(1.0));
        if (params.flags & EIGHT) != 0u {
            let j1 = min(vec4<u32>(statics[b + 4u], statics[b + 5u], statics[b + 6u], statics[b + 7u]), vec4<u32>(last));
            let w1 = bitcast<vec4<f32>>(vec4<u32>(statics[b + 12u], statics[b + 13u], statics[b + 14u], statics[b + 15u]));
            r0 = r0 + row(params.joints_at + j1.x * 12u) * w1.x + row(params.joints_at + j1.y * 12u) * w1.y
                + row(params.joints_at + j1.z * 12u) * w1.z + row(params.joints_at + j1.w * 12u) * w1.w;
            r1 = r1 + row(params.joints_at + j1.x * 12u + 4u) * w1.x + row(params.joints_at + j1.y * 12u + 4u) * w1.y
                + row(params.joints_at + j1.z * 12u + 4u) * w1.z + row(params.joints_at + j1.w * 12u + 4u) * w1.w;
            r2 = r2 + row(params.joints_at + j1.x * 12u + 8u) * w1.x + row(params.joints_at + j1.y * 12u + 8u) * w1.y
                + row(params.joints_at + j1.z * 12u + 8u) * w1.z + row(params.joints_at + j1.w * 12u + 8u) * w1.w;
            total = total + dot(w1, vec4<f32>(1.0));
        }
        if total > 0.0 {
            r0 = r0 / total;
            r1 = r1 / total;
            r2 = r2 / total;
            let q = vec3<f32>(dot(r0, vec4<f32>(p, 1.0)), dot(r1, vec4<f32>(p, 1.0)), dot(r2, vec4<f32>(p, 1.0)));
            // As the CPU: a place that is not finite leaves the vertex.
            if all(abs(q) < vec3<f32>(3.0e38)) {
                p = q;
                n = vec3<f32>(dot(r0.xyz, n), dot(r1.xyz, n), dot(r2.xyz, n));
                t = vec3<f32>(dot(r0.xyz, t), dot(r1.xyz, t), dot(r2.xyz, t));
            }
        }
    }
    let v = i * 8u;
    vertices[v] = p.x;
    vertices[v + 1u] = p.y;
    vertices[v + 2u] = p.z;
    let len = length(n);
    let unit = select(n0, n / len, len > 1.0e-20);
    vertices[v + 3u] = unit.x;
    vertices[v + 4u] = unit.y;
    vertices[v + 5u] = unit.z;
    if (params.flags & EXTRAS) != 0u {
        let e = i * 10u;
        let tl = length(t);
        let tu = select(t0.xyz, t / tl, tl > 1.0e-20);
        extras[e + 4u] = tu.x;
        extras[e + 5u] = tu.y;
        extras[e + 6u] = tu.z;
    }
}
