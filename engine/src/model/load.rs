//! Reading a glTF file and what it refers to: buffers (the GLB chunk,
//! base64 data URIs, `.bin` files beside it), images, and the parts the
//! other files of this module turn into model data.

use std::path::{Path, PathBuf};

use base64::Engine;
use glam::{Affine3A, Mat4, UVec2, Vec3};

use super::{
    MAX_FILE_BYTES, MAX_IMAGE_SIDE, MAX_MODEL_TEXELS, MAX_NODE_DEPTH, Mesh, Model, ModelError,
    ModelImage, Node, geometry, material,
};
use crate::primitive::{Light, LightKind};
use crate::view::Projection;

/// The extension whose integer attributes geometry.rs reads.
const QUANTIZATION: &str = "KHR_mesh_quantization";

pub(super) fn load<R: Send>(
    path: &Path,
    meshes_read: impl FnOnce(super::MeshesRead<'_>) -> R + Send,
) -> Result<(Model, R), ModelError> {
    let name = path.display().to_string();
    let bytes =
        crate::file::read_bounded(path, MAX_FILE_BYTES).map_err(|source| ModelError::Read {
            path: name.clone(),
            source,
        })?;
    from_bytes(
        &bytes,
        &name,
        Some(path.parent().unwrap_or(Path::new("."))),
        meshes_read,
    )
}

/// Reads a model from a file's bytes; `meshes_read` is called with the
/// meshes and materials on a second thread as soon as they are read,
/// while this one still decodes the images.
pub(super) fn from_bytes<R: Send>(
    bytes: &[u8],
    path: &str,
    dir: Option<&Path>,
    meshes_read: impl FnOnce(super::MeshesRead<'_>) -> R + Send,
) -> Result<(Model, R), ModelError> {
    let format = |reason: String| ModelError::Format {
        path: path.to_owned(),
        reason: first_problems(reason),
    };
    // The gltf crate subtracts the header's size from the length a GLB
    // header gives without checking it (an overflow panic): checked here.
    if let Some(length) = bytes
        .strip_prefix(b"glTF")
        .and_then(|rest| rest.get(4..8))
        .map(|l| u32::from_le_bytes([l[0], l[1], l[2], l[3]]))
        && length < 12
    {
        return Err(format(format!(
            "the GLB header says the file is {length} bytes, less than the header's 12"
        )));
    }
    let gltf::Gltf { document, mut blob } =
        gltf::Gltf::from_slice_without_validation(bytes).map_err(|e| format(e.to_string()))?;
    // gltf-json's own validation indexes the POSITION accessor without a
    // bounds check (a panic on a dangling index): checked here first.
    let root = document.as_json();
    for (m, mesh) in root.meshes.iter().enumerate() {
        for p in &mesh.primitives {
            for (semantic, index) in &p.attributes {
                if index.value() >= root.accessors.len() {
                    return Err(format(format!(
                        "mesh {m}: attribute {semantic:?} refers to accessor {}, of {}",
                        index.value(),
                        root.accessors.len()
                    )));
                }
            }
        }
    }
    // And its image accessor unwraps: an image needs a uri, or a buffer
    // view with a MIME type.
    for (i, img) in root.images.iter().enumerate() {
        let ok = match img.buffer_view {
            Some(_) => img.mime_type.is_some(),
            None => img.uri.is_some(),
        };
        if !ok {
            return Err(format(format!(
                "image {i} needs a uri, or a buffer view and a mimeType"
            )));
        }
    }
    // KHR_mesh_quantization only widens the types an attribute's accessor
    // may have, and those are read here (geometry.rs); the gltf crate
    // would refuse a file that requires it.
    let mut root = document.into_json();
    root.extensions_required.retain(|e| e != QUANTIZATION);
    let document = gltf::Document::from_json(root).map_err(|e| format(e.to_string()))?;
    let doc = &document;
    let refs = Refs { path, dir };
    let mut buffers = Vec::new();
    for b in doc.buffers() {
        let data = match b.source() {
            gltf::buffer::Source::Bin => blob.take().ok_or_else(|| {
                ModelError::data(
                    path,
                    format!("buffer {} is the GLB chunk, which is missing", b.index()),
                )
            })?,
            gltf::buffer::Source::Uri(uri) => refs.read(uri, &format!("buffer {}", b.index()))?,
        };
        if data.len() < b.length() {
            return Err(ModelError::data(
                path,
                format!(
                    "buffer {} holds {} bytes, fewer than the {} it declares",
                    b.index(),
                    data.len(),
                    b.length()
                ),
            ));
        }
        buffers.push(data);
    }
    let materials: Vec<_> = doc
        .materials()
        .enumerate()
        .map(|(i, m)| material::read(m, i))
        .collect();
    // Without KHR_mesh_quantization, integer attributes and keys are
    // normalised whether or not the file says so (the core spec allows
    // no other kind).
    let quantized = doc.extensions_used().any(|e| e == QUANTIZATION);
    // Animations are read first: cheap beside the meshes and images, and
    // a file refused for them has then uploaded and decoded nothing.
    let animations = super::animation::read(doc, &buffers, quantized, path)?;
    let (skins, node_skins) = super::skin::read(doc, &buffers, path)?;
    // The meshes are read (and handed on) on a second thread while this
    // one decodes the images: decoding is most of a textured model's load
    // and the two share nothing but the buffers. The decode stays on the
    // running thread because it is the longer: a new thread may wait a
    // few milliseconds for a core.
    let image_count = doc.images().len();
    let (images, meshes) = std::thread::scope(|s| {
        let meshes = s.spawn(|| {
            let meshes = meshes(doc, &materials, &buffers, quantized, path)?;
            let handed = meshes_read(super::MeshesRead {
                meshes: &meshes,
                materials: &materials,
                images: image_count,
            });
            Ok((meshes, handed))
        });
        let images = refs.images(doc, &buffers);
        // A panic there is a bug (a dependency's or the hook's): reported,
        // not passed on.
        let meshes = meshes.join().unwrap_or_else(|_| {
            Err(ModelError::data(
                path,
                "reading the meshes failed".to_owned(),
            ))
        });
        (images, meshes)
    });
    let (images, (meshes, handed)) = (images?, meshes?);
    let (mut nodes, roots) = nodes(doc, path)?;
    for (node, skin) in nodes.iter_mut().zip(node_skins) {
        node.skin = skin;
    }
    let cameras = doc.cameras().map(|c| projection(&c)).collect();
    let lights = doc
        .lights()
        .map(|ls| ls.map(|l| light(&l)).collect())
        .unwrap_or_default();
    let model = Model {
        path: path.to_owned(),
        meshes,
        materials,
        images,
        nodes,
        roots,
        cameras,
        lights,
        animations,
        skins,
        limits: joint_limits(doc, path)?,
    };
    super::skin::check_joints(&model).map_err(|w| ModelError::data(path, w))?;
    super::pose::check_weights(&model).map_err(|w| ModelError::data(path, w))?;
    Ok((model, handed))
}

/// The gltf crate's validation lists every problem, joined by "; ": a
/// skin of a million bad joints makes a message of tens of megabytes.
/// The first few are kept, and how many more there were.
fn first_problems(reason: String) -> String {
    const KEEP: usize = 4;
    let problems: Vec<&str> = reason.split("; ").collect();
    if problems.len() <= KEEP {
        return reason;
    }
    format!(
        "{}; and {} more",
        problems[..KEEP].join("; "),
        problems.len() - KEEP
    )
}

/// Every mesh's triangle parts, in file order; `quantized` when the file
/// uses `KHR_mesh_quantization`.
fn meshes(
    doc: &gltf::Document,
    materials: &[super::Material],
    buffers: &[Vec<u8>],
    quantized: bool,
    path: &str,
) -> Result<Vec<Mesh>, ModelError> {
    let primitives: usize = doc.meshes().map(|m| m.primitives().len()).sum();
    if primitives > super::MAX_MODEL_PRIMITIVES {
        return Err(ModelError::data(
            path,
            format!(
                "it has {primitives} mesh primitives, past the {} a model may hold",
                super::MAX_MODEL_PRIMITIVES
            ),
        ));
    }
    let mut meshes = Vec::new();
    let mut budget = geometry::Budget::new();
    for m in doc.meshes() {
        let weights = m.weights().unwrap_or(&[]);
        let mut parts = Vec::new();
        for (k, prim) in m.primitives().enumerate() {
            let tangent_set = prim
                .material()
                .index()
                .and_then(|i| materials.get(i))
                .and_then(|m| m.normal_texture.as_ref())
                .map(|t| t.tex_coord);
            let part = geometry::read(&prim, weights, buffers, tangent_set, quantized, &mut budget)
                .map_err(|w| {
                    ModelError::data(path, format!("mesh {} primitive {k}: {w}", m.index()))
                })?;
            parts.extend(part);
        }
        let parts = geometry::merge_rigid(parts, materials);
        // One weight a morph target, as the file sets them (zero where
        // it does not).
        let targets = m.primitives().next().map_or(0, |p| p.morph_targets().len());
        let weights = (0..targets)
            .map(|i| {
                weights
                    .get(i)
                    .copied()
                    .filter(|w| w.is_finite())
                    .unwrap_or(0.0)
            })
            .collect();
        meshes.push(Mesh {
            name: m
                .name()
                .map_or_else(|| format!("mesh{}", m.index()), str::to_owned),
            parts,
            weights,
        });
    }
    Ok(meshes)
}

/// Where references in the file are looked up.
struct Refs<'a> {
    path: &'a str,
    dir: Option<&'a Path>,
}

impl Refs<'_> {
    /// The bytes a URI names: a base64 data URI, or a file relative to the
    /// model's folder.
    fn read(&self, uri: &str, what: &str) -> Result<Vec<u8>, ModelError> {
        if let Some(rest) = uri.strip_prefix("data:") {
            let Some((_, data)) = rest.split_once(";base64,") else {
                return Err(ModelError::data(
                    self.path,
                    format!("{what}: a data URI that is not base64"),
                ));
            };
            return base64::engine::general_purpose::STANDARD
                .decode(data)
                .map_err(|e| ModelError::data(self.path, format!("{what}: bad base64: {e}")));
        }
        let file = self.file(uri, what)?;
        crate::file::read_bounded(&file, MAX_FILE_BYTES).map_err(|source| ModelError::Read {
            path: format!("{} ({what}, {})", self.path, file.display()),
            source,
        })
    }

    /// The file a relative URI names (percent-escapes decoded).
    fn file(&self, uri: &str, what: &str) -> Result<PathBuf, ModelError> {
        let Some(dir) = self.dir else {
            return Err(ModelError::data(
                self.path,
                format!("{what} refers to the file {uri:?}, and this model has no folder"),
            ));
        };
        if uri.contains("://") || Path::new(uri).is_absolute() {
            return Err(ModelError::data(
                self.path,
                format!("{what}: only data URIs and relative paths are read, not {uri:?}"),
            ));
        }
        Ok(dir.join(percent_decode(uri)))
    }

    /// The encoded bytes of image `img`: a buffer view's or a URI's.
    fn image_bytes<'b>(
        &self,
        img: &gltf::Image<'_>,
        buffers: &'b [Vec<u8>],
    ) -> Result<std::borrow::Cow<'b, [u8]>, ModelError> {
        match img.source() {
            gltf::image::Source::View { view, .. } => {
                let (start, len) = (view.offset(), view.length());
                buffers
                    .get(view.buffer().index())
                    .and_then(|b| b.get(start..start.checked_add(len)?))
                    .map(std::borrow::Cow::Borrowed)
                    .ok_or_else(|| {
                        self.image_error(
                            img.index(),
                            format!("buffer view {} passes its buffer's end", view.index()),
                        )
                    })
            }
            gltf::image::Source::Uri { uri, .. } => Ok(std::borrow::Cow::Owned(
                self.read(uri, &format!("image {}", img.index()))?,
            )),
        }
    }

    /// Every image's bytes, their sizes (from their headers) summed
    /// against [`MAX_MODEL_TEXELS`] before any is decoded, then decoded.
    fn images(
        &self,
        doc: &gltf::Document,
        buffers: &[Vec<u8>],
    ) -> Result<Vec<ModelImage>, ModelError> {
        let mut encoded = Vec::new();
        let mut texels = 0u64;
        for img in doc.images() {
            let bytes = self.image_bytes(&img, buffers)?;
            let (w, h) = reader(&bytes)
                .and_then(|r| r.into_dimensions().map_err(|e| e.to_string()))
                .map_err(|reason| self.image_error(img.index(), reason))?;
            if w.max(h) > MAX_IMAGE_SIDE {
                return Err(self.image_error(
                    img.index(),
                    format!(
                        "it is {w}x{h}, past the {MAX_IMAGE_SIDE} texels a side an image may have"
                    ),
                ));
            }
            texels += u64::from(w) * u64::from(h);
            if texels > MAX_MODEL_TEXELS {
                return Err(self.image_error(
                    img.index(),
                    format!(
                        "with it the model's images hold {texels} texels, past the {MAX_MODEL_TEXELS} a model may decode"
                    ),
                ));
            }
            encoded.push(bytes);
        }
        encoded
            .iter()
            .enumerate()
            .map(|(index, bytes)| decode(bytes).map_err(|reason| self.image_error(index, reason)))
            .collect()
    }

    fn image_error(&self, index: usize, reason: String) -> ModelError {
        ModelError::Image {
            path: self.path.to_owned(),
            index,
            reason,
        }
    }
}

/// A reader of an encoded image, its format found from its bytes.
fn reader(bytes: &[u8]) -> Result<image::ImageReader<std::io::Cursor<&[u8]>>, String> {
    image::ImageReader::new(std::io::Cursor::new(bytes))
        .with_guessed_format()
        .map_err(|e| e.to_string())
}

/// Decodes an image into RGBA8, its size bounded before its texels are.
fn decode(bytes: &[u8]) -> Result<ModelImage, String> {
    let mut reader = reader(bytes)?;
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(MAX_IMAGE_SIDE);
    limits.max_image_height = Some(MAX_IMAGE_SIDE);
    limits.max_alloc = Some(u64::from(MAX_IMAGE_SIDE).pow(2) * 4 * 2);
    reader.limits(limits);
    // into_rgba8: no copy when the image is RGBA8 already.
    let decoded = reader.decode().map_err(|e| e.to_string())?.into_rgba8();
    Ok(ModelImage {
        size: UVec2::new(decoded.width(), decoded.height()),
        rgba: decoded.into_raw(),
    })
}

/// `%20` and friends as the bytes they stand for.
fn percent_decode(s: &str) -> String {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        let hex = |c: u8| (c as char).to_digit(16);
        match (
            b[i],
            b.get(i + 1).and_then(|&c| hex(c)),
            b.get(i + 2).and_then(|&c| hex(c)),
        ) {
            (b'%', Some(h), Some(l)) => {
                out.push((h * 16 + l) as u8);
                i += 3;
            }
            (c, ..) => {
                out.push(c);
                i += 1;
            }
        }
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// The joint limits the nodes' `extras` declare (`{"limit": "hinge axis
/// 1 0 0 range -2.4 0"}`), by node; a mistake in one is an error naming
/// the node, at its column.
fn joint_limits(
    doc: &gltf::Document,
    path: &str,
) -> Result<Vec<(usize, super::Limit)>, ModelError> {
    let mut out = Vec::new();
    for n in doc.nodes() {
        let Some(raw) = n.extras() else {
            continue;
        };
        let place = format!("node {}'s extras.limit", n.index());
        // Extras are the file's own business: only a `limit` member is
        // read, and extras that are not an object say nothing to us.
        let value: gltf::json::Value =
            gltf::json::deserialize::from_str(raw.get()).unwrap_or_default();
        let Some(limit) = value.get("limit") else {
            continue;
        };
        let Some(text) = limit.as_str() else {
            return Err(ModelError::data(
                path,
                format!("{place} is not a string like \"hinge axis 1 0 0 range -2.4 0\""),
            ));
        };
        let limit = super::limits::parse_extra(&place, text)
            .map_err(|e| ModelError::data(path, e.to_string()))?;
        out.push((n.index(), limit));
    }
    Ok(out)
}

/// The node tree: names made unique, parents set, cycles and nodes with
/// two parents refused; and the roots of the scene shown.
fn nodes(doc: &gltf::Document, path: &str) -> Result<(Vec<Node>, Vec<usize>), ModelError> {
    let mut nodes: Vec<Node> = Vec::new();
    let mut seen = std::collections::HashSet::new();
    for n in doc.nodes() {
        let base = n
            .name()
            .filter(|s| !s.is_empty())
            .map_or_else(|| format!("node{}", n.index()), str::to_owned);
        let name = if seen.insert(base.clone()) {
            base
        } else {
            let unique = format!("{base}#{}", n.index());
            seen.insert(unique.clone());
            unique
        };
        let m = Mat4::from_cols_array_2d(&n.transform().matrix());
        if !m.is_finite() {
            return Err(ModelError::data(
                path,
                format!("node {} has a transform that is not finite", n.index()),
            ));
        }
        let weights = match (n.weights(), n.mesh()) {
            (Some(w), Some(mesh)) => {
                let targets = mesh
                    .primitives()
                    .next()
                    .map_or(0, |p| p.morph_targets().len());
                if w.len() != targets {
                    return Err(ModelError::data(
                        path,
                        format!(
                            "node {} has {} morph weights for a mesh of {targets} targets",
                            n.index(),
                            w.len()
                        ),
                    ));
                }
                Some(
                    w.iter()
                        .map(|&x| if x.is_finite() { x } else { 0.0 })
                        .collect(),
                )
            }
            _ => None,
        };
        nodes.push(Node {
            name,
            parent: None,
            children: n.children().map(|c| c.index()).collect(),
            transform: Affine3A::from_mat4(m),
            mesh: n.mesh().map(|m| m.index()),
            camera: n.camera().map(|c| c.index()),
            light: n.light().map(|l| l.index()),
            skin: None,
            weights,
        });
    }
    for i in 0..nodes.len() {
        for c in nodes[i].children.clone() {
            if c == i || nodes[c].parent.is_some() {
                return Err(ModelError::data(
                    path,
                    format!("node {c} has two parents or is its own: the node tree has a cycle"),
                ));
            }
            nodes[c].parent = Some(i);
        }
    }
    // With one parent each, a cycle is a loop with no root above it:
    // walking up from any node must reach a root within the depth bound.
    for i in 0..nodes.len() {
        let (mut at, mut depth) = (i, 0);
        while let Some(p) = nodes[at].parent {
            at = p;
            depth += 1;
            if depth > MAX_NODE_DEPTH {
                return Err(ModelError::data(
                    path,
                    format!("node {i} is deeper than {MAX_NODE_DEPTH} or in a cycle"),
                ));
            }
        }
    }
    let scene = doc.default_scene().or_else(|| doc.scenes().next());
    let roots: Vec<usize> = match scene {
        Some(s) => s.nodes().map(|n| n.index()).collect(),
        None => (0..nodes.len())
            .filter(|&i| nodes[i].parent.is_none())
            .collect(),
    };
    if let Some(&r) = roots.iter().find(|&&r| nodes[r].parent.is_some()) {
        return Err(ModelError::data(
            path,
            format!("node {r} is a root of the scene and has a parent"),
        ));
    }
    // A root listed twice would be instantiated twice, its whole tree
    // each time: a short list of one big tree's root, repeated, would
    // ask for millions of segments.
    let mut listed = vec![false; nodes.len()];
    if let Some(&r) = roots
        .iter()
        .find(|&&r| std::mem::replace(&mut listed[r], true))
    {
        return Err(ModelError::data(
            path,
            format!("node {r} is listed twice among the scene's roots"),
        ));
    }
    Ok((nodes, roots))
}

/// A distance the file gives, finite and positive, else `default`.
fn positive(v: f32, default: f32) -> f32 {
    if v.is_finite() && v > 0.0 { v } else { default }
}

fn projection(c: &gltf::Camera<'_>) -> Projection {
    match c.projection() {
        gltf::camera::Projection::Perspective(p) => Projection::Perspective {
            yfov: positive(p.yfov(), 0.8).min(3.1),
            aspect: p.aspect_ratio().filter(|a| a.is_finite() && *a > 0.0),
            near: positive(p.znear(), 0.01),
            far: p.zfar().filter(|f| f.is_finite() && *f > p.znear()),
        },
        gltf::camera::Projection::Orthographic(o) => Projection::Orthographic {
            xmag: positive(o.xmag().abs(), 1.0),
            ymag: positive(o.ymag().abs(), 1.0),
            near: o.znear().max(0.0),
            far: positive(o.zfar(), 100.0).max(o.znear().max(0.0) + 1e-3),
        },
    }
}

fn light(l: &gltf::khr_lights_punctual::Light<'_>) -> Light {
    use gltf::khr_lights_punctual::Kind;
    let kind = match l.kind() {
        Kind::Directional => LightKind::Directional,
        Kind::Point => LightKind::Point,
        Kind::Spot {
            inner_cone_angle,
            outer_cone_angle,
        } => {
            let outer = positive(outer_cone_angle, std::f32::consts::FRAC_PI_4)
                .min(std::f32::consts::FRAC_PI_2);
            let inner = if inner_cone_angle.is_finite() {
                inner_cone_angle.clamp(0.0, outer * 0.999)
            } else {
                0.0
            };
            LightKind::Spot { inner, outer }
        }
    };
    let color = Vec3::from(l.color());
    Light {
        color: if color.is_finite() {
            color.max(Vec3::ZERO)
        } else {
            Vec3::ONE
        },
        intensity: positive(l.intensity(), 1.0),
        range: l.range().filter(|r| r.is_finite() && *r > 0.0),
        ..Light::new(kind, 1.0)
    }
}
