//! Mesh parts read from accessors: each accessor checked against its
//! buffer before the `gltf` crate's reader touches it (the reader slices
//! and asserts, so a lying file would panic it), then normals and
//! tangents made where the file has none.

use glam::{Vec2, Vec3, Vec4};
use gltf::accessor::{DataType, Dimensions, Item};

use super::{Aabb, MAX_MODEL_INDICES, MAX_MODEL_VERTICES, MeshPart, MorphTargets};

/// Why an accessor cannot be read, for the message.
type Why = String;

/// Checks that every byte `acc` reads lies inside its buffer view and the
/// view inside its buffer, and that its type is one of `want`.
pub(super) fn check(
    acc: &gltf::Accessor<'_>,
    want: &[(DataType, Dimensions)],
    buffers: &[Vec<u8>],
) -> Result<(), Why> {
    let name = format!("accessor {}", acc.index());
    if !want.contains(&(acc.data_type(), acc.dimensions())) {
        return Err(format!(
            "{name} is {:?} {:?}, not what the attribute needs",
            acc.data_type(),
            acc.dimensions()
        ));
    }
    let size = acc.size();
    if acc.count() == 0 {
        return Err(format!("{name} has no elements"));
    }
    if let Some(view) = acc.view() {
        span(&view, acc.offset(), acc.count(), size, buffers)
            .map_err(|w| format!("{name}: {w}"))?;
    } else if acc.sparse().is_none() {
        return Err(format!("{name} has no buffer view"));
    }
    if let Some(sparse) = acc.sparse() {
        let n = sparse.count();
        if n == 0 || n > acc.count() {
            return Err(format!(
                "{name}: sparse count {n} of {} elements",
                acc.count()
            ));
        }
        let (i, v) = (sparse.indices(), sparse.values());
        span(&i.view(), i.offset(), n, i.index_type().size(), buffers)
            .map_err(|w| format!("{name}: sparse indices: {w}"))?;
        span(&v.view(), v.offset(), n, size, buffers)
            .map_err(|w| format!("{name}: sparse values: {w}"))?;
    }
    Ok(())
}

/// Checks that `count` elements of `size` bytes from `offset` in `view`
/// lie inside it, and it inside its buffer.
fn span(
    view: &gltf::buffer::View<'_>,
    offset: usize,
    count: usize,
    size: usize,
    buffers: &[Vec<u8>],
) -> Result<(), Why> {
    let stride = view.stride().unwrap_or(size);
    if stride < size {
        return Err(format!(
            "stride {stride} is less than an element's {size} bytes"
        ));
    }
    let end = stride
        .checked_mul(count - 1)
        .and_then(|n| n.checked_add(size))
        .and_then(|n| n.checked_add(offset));
    if end.is_none_or(|e| e > view.length()) {
        return Err(format!(
            "{count} elements of {size} bytes from byte {offset} pass the end of buffer view {} ({} bytes)",
            view.index(),
            view.length()
        ));
    }
    let buffer = buffers.get(view.buffer().index()).map_or(0, Vec::len);
    let view_end = view.offset().checked_add(view.length());
    if view_end.is_none_or(|e| e > buffer) {
        return Err(format!(
            "buffer view {} passes the end of buffer {} ({buffer} bytes)",
            view.index(),
            view.buffer().index()
        ));
    }
    Ok(())
}

const F32: DataType = DataType::F32;
/// A vertex attribute of `$dims`: floats, or any integer type that
/// `KHR_mesh_quantization` allows, normalised or not (read by
/// [`floats`]). Read whether or not the file names the extension: the
/// integers mean one thing either way.
macro_rules! quantized {
    ($dims:expr) => {
        &[
            (F32, $dims),
            (DataType::I8, $dims),
            (DataType::U8, $dims),
            (DataType::I16, $dims),
            (DataType::U16, $dims),
        ]
    };
}
const VEC2: &[(DataType, Dimensions)] = quantized!(Dimensions::Vec2);
pub(super) const VEC3: &[(DataType, Dimensions)] = quantized!(Dimensions::Vec3);
pub(super) const VEC4: &[(DataType, Dimensions)] = quantized!(Dimensions::Vec4);
/// Morph-target weights in an animation: floats, or quantized integers.
pub(super) const SCALAR: &[(DataType, Dimensions)] = quantized!(Dimensions::Scalar);
const COLOR: &[(DataType, Dimensions)] = &[
    (F32, Dimensions::Vec3),
    (F32, Dimensions::Vec4),
    (DataType::U8, Dimensions::Vec3),
    (DataType::U8, Dimensions::Vec4),
    (DataType::U16, Dimensions::Vec3),
    (DataType::U16, Dimensions::Vec4),
];
/// Which joints move a vertex: unsigned integers, never normalised.
const JOINTS: &[(DataType, Dimensions)] = &[
    (DataType::U8, Dimensions::Vec4),
    (DataType::U16, Dimensions::Vec4),
];
/// How much each joint moves it: floats, or normalised unsigned integers.
const WEIGHTS: &[(DataType, Dimensions)] = &[
    (F32, Dimensions::Vec4),
    (DataType::U8, Dimensions::Vec4),
    (DataType::U16, Dimensions::Vec4),
];
const INDEX: &[(DataType, Dimensions)] = &[
    (DataType::U8, Dimensions::Scalar),
    (DataType::U16, Dimensions::Scalar),
    (DataType::U32, Dimensions::Scalar),
];

/// What a model's meshes may still read: vertices (morph targets'
/// included) and triangle indices, taken before each primitive is read.
pub(super) struct Budget {
    vertices: u64,
    indices: u64,
}

impl Budget {
    /// A whole model's: [`MAX_MODEL_VERTICES`], [`MAX_MODEL_INDICES`].
    pub(super) fn new() -> Budget {
        Budget {
            vertices: MAX_MODEL_VERTICES,
            indices: MAX_MODEL_INDICES,
        }
    }

    fn take(&mut self, vertices: u64, indices: u64) -> Result<(), Why> {
        if vertices > self.vertices {
            return Err(format!(
                "it would read {vertices} vertices, past the {MAX_MODEL_VERTICES} a model may read in all"
            ));
        }
        if indices > self.indices {
            return Err(format!(
                "it would read {indices} indices, past the {MAX_MODEL_INDICES} a model may read in all"
            ));
        }
        self.vertices -= vertices;
        self.indices -= indices;
        Ok(())
    }
}

/// Reads one triangle-list primitive of a mesh, with the mesh's default
/// morph `weights`, out of `budget`; tangents made from the uv set
/// `tangent_set` where the file has none (its normal map's, when it has
/// one); `quantized` when the file uses
/// `KHR_mesh_quantization` (else integer attributes count as
/// normalised). `Ok(None)` for points and lines (not drawn).
pub(super) fn read(
    prim: &gltf::Primitive<'_>,
    weights: &[f32],
    buffers: &[Vec<u8>],
    tangent_set: Option<u32>,
    quantized: bool,
    budget: &mut Budget,
) -> Result<Option<MeshPart>, Why> {
    use gltf::Semantic;
    use gltf::mesh::Mode;
    if !matches!(
        prim.mode(),
        Mode::Triangles | Mode::TriangleStrip | Mode::TriangleFan
    ) {
        return Ok(None);
    }
    let attr = |s: &Semantic, want| -> Result<Option<gltf::Accessor<'_>>, Why> {
        prim.get(s)
            .map(|a| check(&a, want, buffers).map(|()| a))
            .transpose()
    };
    let position = attr(&Semantic::Positions, VEC3)?.ok_or("a primitive has no POSITION")?;
    attr(&Semantic::Normals, VEC3)?;
    attr(&Semantic::Tangents, VEC4)?;
    attr(&Semantic::TexCoords(0), VEC2)?;
    attr(&Semantic::TexCoords(1), VEC2)?;
    attr(&Semantic::Colors(0), COLOR)?;
    for set in [0, 1] {
        attr(&Semantic::Joints(set), JOINTS)?;
        attr(&Semantic::Weights(set), WEIGHTS)?;
    }
    if let Some(i) = prim.indices() {
        check(&i, INDEX, buffers)?;
    }
    for t in prim.morph_targets() {
        for a in [t.positions(), t.normals(), t.tangents()]
            .into_iter()
            .flatten()
        {
            check(&a, VEC3, buffers)?;
            if a.count() != position.count() {
                return Err(format!(
                    "morph target accessor {} is not as long as POSITION",
                    a.index()
                ));
            }
        }
    }
    let n = position.count();
    let same_length = |a: Option<gltf::Accessor<'_>>, what: &str| match a {
        Some(a) if a.count() != n => {
            Err(format!("{what} has {} elements, POSITION {n}", a.count()))
        }
        _ => Ok(()),
    };
    same_length(prim.get(&Semantic::Normals), "NORMAL")?;
    same_length(prim.get(&Semantic::Tangents), "TANGENT")?;
    same_length(prim.get(&Semantic::TexCoords(0)), "TEXCOORD_0")?;
    same_length(prim.get(&Semantic::TexCoords(1)), "TEXCOORD_1")?;
    same_length(prim.get(&Semantic::Colors(0)), "COLOR_0")?;
    same_length(prim.get(&Semantic::Joints(0)), "JOINTS_0")?;
    same_length(prim.get(&Semantic::Weights(0)), "WEIGHTS_0")?;
    same_length(prim.get(&Semantic::Joints(1)), "JOINTS_1")?;
    same_length(prim.get(&Semantic::Weights(1)), "WEIGHTS_1")?;
    // What this primitive reads, counted before any of it is: every
    // morph target's changes (kept, to morph by animated weights), and
    // the triangles' indices (a list is kept as read; a strip or fan of
    // k indices is also made into k - 2 triangles).
    let target_reads: u64 = prim
        .morph_targets()
        .map(|t| {
            u64::from(t.positions().is_some())
                + u64::from(t.normals().is_some())
                + u64::from(t.tangents().is_some())
        })
        .sum();
    let index_count = prim.indices().map_or(n, |i| i.count()) as u64;
    let index_reads = match prim.mode() {
        gltf::mesh::Mode::Triangles => index_count,
        _ => index_count + 3 * index_count.saturating_sub(2),
    };
    budget.take(n as u64 * (1 + target_reads), index_reads)?;

    let reader = prim.reader(|b| buffers.get(b.index()).map(Vec::as_slice));
    let vec3s =
        |a: Option<gltf::Accessor<'_>>| a.and_then(|a| floats::<3, Vec3>(&a, buffers, quantized));
    let mut positions = vec3s(prim.get(&Semantic::Positions)).ok_or("POSITION cannot be read")?;
    let mut normals = vec3s(prim.get(&Semantic::Normals)).unwrap_or_default();
    let targets = morph_targets(prim, n, &vec3s)?;
    // At the mesh's default weights: what is drawn without an animator.
    for (t, &w) in weights.iter().enumerate().take(targets.count) {
        if w == 0.0 || !w.is_finite() {
            continue;
        }
        let of = |d: &[Vec3]| d.get(t * n..(t + 1) * n).map(<[Vec3]>::to_vec);
        if let Some(d) = of(&targets.positions) {
            for (v, d) in positions.iter_mut().zip(d) {
                *v += d * w;
            }
        }
        if let Some(d) = of(&targets.normals) {
            for (v, d) in normals.iter_mut().zip(d) {
                *v += d * w;
            }
        }
    }
    if positions.len() != n || positions.iter().any(|p| !p.is_finite()) {
        return Err("POSITION holds a value that is not a finite number".into());
    }
    let tangents = prim
        .get(&Semantic::Tangents)
        .and_then(|a| floats::<4, Vec4>(&a, buffers, quantized))
        .unwrap_or_default();
    let uv_set = |set: u32| {
        prim.get(&Semantic::TexCoords(set))
            .and_then(|a| floats::<2, Vec2>(&a, buffers, quantized))
            .unwrap_or_default()
    };
    let (uvs, uvs1) = (uv_set(0), uv_set(1));
    let colors: Vec<Vec4> = reader
        .read_colors(0)
        .map(|it| it.into_rgba_f32().map(Vec4::from).collect())
        .unwrap_or_default();
    // Joints and weights come as a pair: one without the other binds
    // nothing. The second set only adds to the first.
    let set = |k: u32| match (reader.read_joints(k), reader.read_weights(k)) {
        (Some(j), Some(w)) => (
            j.into_u16().collect::<Vec<_>>(),
            w.into_f32().map(Vec4::from).collect::<Vec<_>>(),
        ),
        _ => (Vec::new(), Vec::new()),
    };
    let (joints, mut weights) = set(0);
    let (joints1, mut weights1) = if joints.is_empty() {
        (Vec::new(), Vec::new())
    } else {
        set(1)
    };
    normalise_all(&mut weights, &mut weights1);
    let listed: Vec<u32> = match reader.read_indices() {
        Some(i) => i.into_u32().collect(),
        None => (0..n as u32).collect(),
    };
    if let Some(bad) = listed.iter().find(|&&i| i as usize >= n) {
        return Err(format!("index {bad} is out of range: {n} vertices"));
    }
    let indices = match prim.mode() {
        // A list already: whole triangles only, no copy.
        gltf::mesh::Mode::Triangles => {
            let mut listed = listed;
            listed.truncate(listed.len() / 3 * 3);
            listed
        }
        mode => triangles(mode, &listed),
    };
    let mut part = MeshPart {
        bounds: Aabb::of(&positions),
        positions,
        normals,
        tangents,
        uvs,
        uvs1,
        colors,
        joints,
        weights,
        joints1,
        weights1,
        targets,
        indices,
        material: prim.material().index(),
    };
    clean(&mut part);
    if part.normals.is_empty() {
        flat_normals(&mut part);
    }
    if let Some(set) = tangent_set
        && part.tangents.is_empty()
    {
        // The set the normal map samples: the second where it names it
        // and the part has it (else the map samples the first too).
        let uvs = if set == 1 && !part.uvs1.is_empty() {
            &part.uvs1
        } else {
            &part.uvs
        };
        if !uvs.is_empty() {
            part.tangents = tangents_from_uvs(&part, uvs);
        }
    }
    Ok(Some(part))
}

/// The elements of `acc` (checked) as floats: floats as they are;
/// integers (`KHR_mesh_quantization`, when `quantized`) as they are, or
/// where normalised (always, when not `quantized`: the core spec's only
/// integer attributes, uvs, are) mapped onto -1..1 (signed, the most
/// negative clamped) or 0..1. Collected straight into `O` (a glam
/// vector): a model's attributes are most of its load.
pub(super) fn floats<const N: usize, O: From<[f32; N]>>(
    acc: &gltf::Accessor<'_>,
    buffers: &[Vec<u8>],
    quantized: bool,
) -> Option<Vec<O>>
where
    [f32; N]: Item,
    [i8; N]: Item,
    [u8; N]: Item,
    [i16; N]: Item,
    [u16; N]: Item,
{
    let normalized = acc.normalized() || !quantized;
    match acc.data_type() {
        F32 => convert(acc, buffers, |x: f32| x),
        DataType::I8 if normalized => {
            convert(acc, buffers, |x: i8| (f32::from(x) / 127.0).max(-1.0))
        }
        DataType::U8 if normalized => convert(acc, buffers, |x: u8| f32::from(x) / 255.0),
        DataType::I16 if normalized => {
            convert(acc, buffers, |x: i16| (f32::from(x) / 32767.0).max(-1.0))
        }
        DataType::U16 if normalized => convert(acc, buffers, |x: u16| f32::from(x) / 65535.0),
        DataType::I8 => convert(acc, buffers, |x: i8| f32::from(x)),
        DataType::U8 => convert(acc, buffers, |x: u8| f32::from(x)),
        DataType::I16 => convert(acc, buffers, |x: i16| f32::from(x)),
        DataType::U16 => convert(acc, buffers, |x: u16| f32::from(x)),
        _ => None,
    }
}

/// `acc`'s elements, arrays of `N` components of `T`, each component
/// mapped by `f`.
fn convert<T: Copy, const N: usize, O: From<[f32; N]>>(
    acc: &gltf::Accessor<'_>,
    buffers: &[Vec<u8>],
    f: impl Fn(T) -> f32,
) -> Option<Vec<O>>
where
    [T; N]: Item,
{
    let data = |b: gltf::Buffer<'_>| buffers.get(b.index()).map(Vec::as_slice);
    let elements = gltf::accessor::Iter::<[T; N]>::new(acc.clone(), data)?;
    Some(elements.map(|e| O::from(e.map(&f))).collect())
}

/// A scalar accessor's elements (morph weights in an animation) as
/// floats: floats as they are, integers normalised as the core spec has
/// them (signed onto -1..1, the most negative clamped; unsigned onto
/// 0..1).
pub(super) fn unit_scalars(acc: &gltf::Accessor<'_>, buffers: &[Vec<u8>]) -> Option<Vec<f32>> {
    fn each<T: Item + Copy>(
        acc: &gltf::Accessor<'_>,
        buffers: &[Vec<u8>],
        f: impl Fn(T) -> f32,
    ) -> Option<Vec<f32>> {
        let data = |b: gltf::Buffer<'_>| buffers.get(b.index()).map(Vec::as_slice);
        Some(
            gltf::accessor::Iter::<T>::new(acc.clone(), data)?
                .map(f)
                .collect(),
        )
    }
    match acc.data_type() {
        F32 => each(acc, buffers, |x: f32| x),
        DataType::I8 => each(acc, buffers, |x: i8| (f32::from(x) / 127.0).max(-1.0)),
        DataType::U8 => each(acc, buffers, |x: u8| f32::from(x) / 255.0),
        DataType::I16 => each(acc, buffers, |x: i16| (f32::from(x) / 32767.0).max(-1.0)),
        DataType::U16 => each(acc, buffers, |x: u16| f32::from(x) / 65535.0),
        _ => None,
    }
}

/// A float scalar accessor's elements (animation times).
pub(super) fn scalars(acc: &gltf::Accessor<'_>, buffers: &[Vec<u8>]) -> Option<Vec<f32>> {
    let data = |b: gltf::Buffer<'_>| buffers.get(b.index()).map(Vec::as_slice);
    Some(gltf::accessor::Iter::<f32>::new(acc.clone(), data)?.collect())
}

/// Strips and fans as lists of three indices a triangle.
fn triangles(mode: gltf::mesh::Mode, i: &[u32]) -> Vec<u32> {
    use gltf::mesh::Mode;
    match mode {
        Mode::TriangleStrip => (2..i.len())
            .flat_map(|k| {
                if k % 2 == 0 {
                    [i[k - 2], i[k - 1], i[k]]
                } else {
                    [i[k - 1], i[k - 2], i[k]]
                }
            })
            .collect(),
        Mode::TriangleFan => (2..i.len()).flat_map(|k| [i[0], i[k - 1], i[k]]).collect(),
        _ => i[..i.len() / 3 * 3].to_vec(),
    }
}

/// Attributes that are not finite numbers become harmless ones (a NaN
/// normal would blacken a pixel, not break anything); normals are made
/// unit length.
fn clean(part: &mut MeshPart) {
    for n in &mut part.normals {
        *n = n.try_normalize().unwrap_or(Vec3::Z);
    }
    for t in &mut part.tangents {
        if !t.is_finite() {
            *t = Vec4::new(1.0, 0.0, 0.0, 1.0);
        }
    }
    for uv in part.uvs.iter_mut().chain(&mut part.uvs1) {
        if !uv.is_finite() {
            *uv = Vec2::ZERO;
        }
    }
    for c in &mut part.colors {
        if !c.is_finite() {
            *c = Vec4::ONE;
        }
    }
}

/// Gives every triangle its own three vertices with the face's normal:
/// glTF's rule for a mesh without normals.
fn flat_normals(part: &mut MeshPart) {
    let old = std::mem::take(part);
    let pick = |v: &Vec<Vec2>, i: u32| v.get(i as usize).copied();
    for tri in old.indices.chunks_exact(3) {
        let [a, b, c] = [tri[0], tri[1], tri[2]].map(|i| old.positions[i as usize]);
        let n = (b - a).cross(c - a).try_normalize().unwrap_or(Vec3::Z);
        for &i in tri {
            part.indices.push(part.positions.len() as u32);
            part.positions.push(old.positions[i as usize]);
            part.normals.push(n);
            if let Some(uv) = pick(&old.uvs, i) {
                part.uvs.push(uv);
            }
            if let Some(uv) = pick(&old.uvs1, i) {
                part.uvs1.push(uv);
            }
            if let Some(c) = old.colors.get(i as usize) {
                part.colors.push(*c);
            }
            if let Some(t) = old.tangents.get(i as usize) {
                part.tangents.push(*t);
            }
            if let (Some(j), Some(w)) = (old.joints.get(i as usize), old.weights.get(i as usize)) {
                part.joints.push(*j);
                part.weights.push(*w);
            }
            if let (Some(j), Some(w)) = (old.joints1.get(i as usize), old.weights1.get(i as usize))
            {
                part.joints1.push(*j);
                part.weights1.push(*w);
            }
        }
    }
    // Each target's changes follow the vertices they were split into.
    let (n, split) = (old.positions.len(), &old.indices);
    let follow = |d: &[Vec3]| -> Vec<Vec3> {
        if d.is_empty() {
            return Vec::new();
        }
        (0..old.targets.count)
            .flat_map(|t| split.iter().map(move |&i| d[t * n + i as usize]))
            .collect()
    };
    part.targets = MorphTargets {
        count: old.targets.count,
        positions: follow(&old.targets.positions),
        normals: follow(&old.targets.normals),
        tangents: follow(&old.targets.tangents),
    };
    part.material = old.material;
    part.bounds = old.bounds;
}

/// The parts of one mesh with their rigid, opaque parts of one material
/// and the same attributes made one: a part is a draw (and buffers of
/// its own), so a mesh of many small primitives costs what its vertices
/// cost, not what its count does. Parts that skins or morph targets move,
/// and blended ones (drawn in depth order, part by part), stay as they
/// are; the order of what is left is kept (merged parts stand where the
/// first of them stood).
pub(super) fn merge_rigid(parts: Vec<MeshPart>, materials: &[super::Material]) -> Vec<MeshPart> {
    if parts.len() < 2 {
        return parts;
    }
    let blended = |part: &MeshPart| {
        part.material
            .and_then(|i| materials.get(i))
            .is_some_and(|m| matches!(m.alpha, super::AlphaMode::Blend))
    };
    // What must agree for two parts to be one.
    let kind = |p: &MeshPart| {
        (
            p.material,
            !p.normals.is_empty(),
            !p.tangents.is_empty(),
            !p.uvs.is_empty(),
            !p.uvs1.is_empty(),
            !p.colors.is_empty(),
        )
    };
    let mut out: Vec<MeshPart> = Vec::with_capacity(parts.len());
    let mut open: Vec<(_, usize)> = Vec::new();
    for part in parts {
        let rigid = part.joints.is_empty() && part.targets.count == 0 && !blended(&part);
        let into = rigid
            .then(|| {
                open.iter()
                    .find(|(k, _)| *k == kind(&part))
                    .map(|&(_, at)| at)
            })
            .flatten();
        match into {
            Some(at) => append_part(&mut out[at], part),
            None => {
                if rigid {
                    open.push((kind(&part), out.len()));
                }
                out.push(part);
            }
        }
    }
    out
}

/// Puts `part`'s vertices and triangles after `into`'s (their
/// attributes agree, see `merge_rigid`).
fn append_part(into: &mut MeshPart, part: MeshPart) {
    let base = into.positions.len() as u32;
    into.positions.extend(part.positions);
    into.normals.extend(part.normals);
    into.tangents.extend(part.tangents);
    into.uvs.extend(part.uvs);
    into.uvs1.extend(part.uvs1);
    into.colors.extend(part.colors);
    into.indices.extend(part.indices.iter().map(|i| i + base));
    into.bounds = into.bounds.union(part.bounds);
}

/// Per-vertex tangents from the directions of the texture coordinates
/// `uvs` (one a vertex of `part`) across each triangle, averaged and made
/// perpendicular to the normal, with the handedness in `w`: `normal ×
/// tangent · w` points up the image (where v decreases), which is +Y of a
/// glTF normal map.
fn tangents_from_uvs(part: &MeshPart, uvs: &[Vec2]) -> Vec<Vec4> {
    let n = part.positions.len();
    let (mut tan, mut bit) = (vec![Vec3::ZERO; n], vec![Vec3::ZERO; n]);
    for tri in part.indices.chunks_exact(3) {
        let [a, b, c] = [tri[0], tri[1], tri[2]].map(|i| i as usize);
        let (e1, e2) = (
            part.positions[b] - part.positions[a],
            part.positions[c] - part.positions[a],
        );
        let uv = |i: usize| uvs.get(i).copied().unwrap_or(Vec2::ZERO);
        let (d1, d2) = (uv(b) - uv(a), uv(c) - uv(a));
        let det = d1.x * d2.y - d2.x * d1.y;
        if det.abs() < 1e-12 {
            continue;
        }
        let t = (e1 * d2.y - e2 * d1.y) / det;
        let s = (e2 * d1.x - e1 * d2.x) / det;
        for i in [a, b, c] {
            tan[i] += t;
            bit[i] -= s;
        }
    }
    (0..n)
        .map(|i| {
            let nrm = part.normals[i];
            let t = (tan[i] - nrm * nrm.dot(tan[i]))
                .try_normalize()
                .unwrap_or_else(|| nrm.any_orthonormal_vector());
            let w = if nrm.cross(t).dot(bit[i]) < 0.0 {
                -1.0
            } else {
                1.0
            };
            t.extend(w)
        })
        .collect()
}

/// Every target's changes of `prim` (`n` vertices), flat, target by
/// target; a target without an attribute others have changes it by
/// nothing. The sizes were counted against the budget.
fn morph_targets(
    prim: &gltf::Primitive<'_>,
    n: usize,
    vec3s: &dyn Fn(Option<gltf::Accessor<'_>>) -> Option<Vec<Vec3>>,
) -> Result<MorphTargets, Why> {
    let count = prim.morph_targets().len();
    let mut out = MorphTargets {
        count,
        ..MorphTargets::default()
    };
    let has = |f: fn(&gltf::mesh::MorphTarget<'_>) -> bool| prim.morph_targets().any(|t| f(&t));
    let wanted = [
        has(|t| t.positions().is_some()),
        has(|t| t.normals().is_some()),
        has(|t| t.tangents().is_some()),
    ];
    for (k, flat) in [&mut out.positions, &mut out.normals, &mut out.tangents]
        .into_iter()
        .enumerate()
    {
        if !wanted[k] {
            continue;
        }
        flat.reserve_exact(count * n);
        for t in prim.morph_targets() {
            let acc = [t.positions(), t.normals(), t.tangents()][k].clone();
            match acc {
                Some(a) => {
                    let d = vec3s(Some(a)).ok_or("a morph target cannot be read")?;
                    if d.len() != n || d.iter().any(|v| !v.is_finite()) {
                        return Err(
                            "a morph target holds a value that is not a finite number".into()
                        );
                    }
                    flat.extend(d);
                }
                None => flat.extend(std::iter::repeat_n(Vec3::ZERO, n)),
            }
        }
    }
    Ok(out)
}

/// Both sets of a vertex's weights made to sum to 1 together (see
/// [`normalised`]); a second set as long as the first, or none.
fn normalise_all(first: &mut [Vec4], second: &mut Vec<Vec4>) {
    if second.len() != first.len() {
        second.clear();
    }
    if second.is_empty() {
        for w in first.iter_mut() {
            *w = normalised(*w);
        }
        return;
    }
    let clean = |w: Vec4| {
        Vec4::from_array(
            w.to_array()
                .map(|x| if x.is_finite() { x.max(0.0) } else { 0.0 }),
        )
    };
    for (a, b) in first.iter_mut().zip(second.iter_mut()) {
        let (x, y) = (clean(*a), clean(*b));
        let sum = x.element_sum() + y.element_sum();
        (*a, *b) = if sum > 0.0 && sum.is_finite() {
            (x / sum, y / sum)
        } else {
            (Vec4::ZERO, Vec4::ZERO)
        };
    }
}

/// A vertex's weights made to sum to 1: a weight that is negative or not
/// a number is none, and a vertex with none stays unbent (all zero).
pub(super) fn normalised(w: Vec4) -> Vec4 {
    let w = Vec4::from_array(
        w.to_array()
            .map(|x| if x.is_finite() { x.max(0.0) } else { 0.0 }),
    );
    let sum = w.element_sum();
    if sum > 0.0 && sum.is_finite() {
        w / sum
    } else {
        Vec4::ZERO
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Strips alternate their winding so every triangle faces the same
    /// way; fans share the first vertex.
    #[test]
    fn strips_and_fans() {
        use gltf::mesh::Mode;
        assert_eq!(
            triangles(Mode::TriangleStrip, &[0, 1, 2, 3]),
            vec![0, 1, 2, 2, 1, 3]
        );
        assert_eq!(
            triangles(Mode::TriangleFan, &[0, 1, 2, 3]),
            vec![0, 1, 2, 0, 2, 3]
        );
        assert_eq!(triangles(Mode::Triangles, &[0, 1, 2, 3]), vec![0, 1, 2]);
    }

    /// A quad in the xy plane with u along x and v down y: tangents point
    /// along +x; flat normals along +z.
    #[test]
    fn generated_normals_and_tangents() {
        let mut part = MeshPart {
            positions: vec![
                Vec3::new(0.0, 0.0, 0.0),
                Vec3::new(1.0, 0.0, 0.0),
                Vec3::new(1.0, 1.0, 0.0),
                Vec3::new(0.0, 1.0, 0.0),
            ],
            uvs: vec![
                Vec2::new(0.0, 1.0),
                Vec2::new(1.0, 1.0),
                Vec2::new(1.0, 0.0),
                Vec2::new(0.0, 0.0),
            ],
            indices: vec![0, 1, 2, 0, 2, 3],
            ..Default::default()
        };
        flat_normals(&mut part);
        assert_eq!(part.positions.len(), 6);
        assert!(part.normals.iter().all(|n| (*n - Vec3::Z).length() < 1e-6));
        let t = tangents_from_uvs(&part, &part.uvs);
        for t in t {
            assert!((t.truncate() - Vec3::X).length() < 1e-5, "{t}");
            // Up the image is +y, and z × x = +y.
            assert_eq!(t.w, 1.0);
        }
    }
}
