//! Writing glTF files in code, for the model tests, benches and fuzz
//! seeds: a document built with `serde_json` over one binary buffer,
//! saved embedded (base64), beside a `.bin`, or as `.glb`.

#![allow(dead_code)]

use base64::Engine;
use serde_json::{Value, json};

/// A glTF document being built.
pub struct Writer {
    /// The document; `buffers` is filled in when saved.
    pub doc: Value,
    /// The one buffer's bytes.
    pub bin: Vec<u8>,
}

impl Default for Writer {
    fn default() -> Self {
        Writer::new()
    }
}

impl Writer {
    pub fn new() -> Writer {
        Writer {
            doc: json!({
                "asset": {"version": "2.0", "generator": "zoetrope tests"},
                "accessors": [], "bufferViews": [], "meshes": [], "nodes": [],
                "materials": [], "scenes": [{"nodes": []}], "scene": 0,
            }),
            bin: Vec::new(),
        }
    }

    fn push(&mut self, key: &str, v: Value) -> usize {
        let a = self.doc[key]
            .as_array_mut()
            .unwrap_or_else(|| panic!("{key} is not an array"));
        a.push(v);
        a.len() - 1
    }

    /// A buffer view over `bytes`, 4-byte aligned.
    pub fn view(&mut self, bytes: &[u8]) -> usize {
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
        let offset = self.bin.len();
        self.bin.extend_from_slice(bytes);
        self.push(
            "bufferViews",
            json!({"buffer": 0, "byteOffset": offset, "byteLength": bytes.len()}),
        )
    }

    /// A float accessor of `kind` ("VEC3", ...) over `data`.
    pub fn floats(&mut self, data: &[f32], kind: &str) -> usize {
        let n = match kind {
            "SCALAR" => 1,
            "VEC2" => 2,
            "VEC3" => 3,
            "MAT4" => 16,
            _ => 4,
        };
        let view = self.view(bytemuck::cast_slice(data));
        let mut acc = json!({"bufferView": view, "componentType": 5126,
            "count": data.len() / n, "type": kind});
        if kind == "VEC3" {
            let (mut lo, mut hi) = ([f32::MAX; 3], [f32::MIN; 3]);
            for p in data.chunks_exact(3) {
                for k in 0..3 {
                    lo[k] = lo[k].min(p[k]);
                    hi[k] = hi[k].max(p[k]);
                }
            }
            acc["min"] = json!(lo);
            acc["max"] = json!(hi);
        }
        self.push("accessors", acc)
    }

    /// A u16 index accessor.
    pub fn indices(&mut self, data: &[u16]) -> usize {
        let view = self.view(bytemuck::cast_slice(data));
        self.push(
            "accessors",
            json!({"bufferView": view, "componentType": 5123, "count": data.len(), "type": "SCALAR"}),
        )
    }

    /// A material; returns its index.
    pub fn material(&mut self, m: Value) -> usize {
        self.push("materials", m)
    }

    /// A mesh of one primitive with these attributes, indices and
    /// material.
    pub fn mesh(
        &mut self,
        attributes: Value,
        indices: Option<usize>,
        material: Option<usize>,
    ) -> usize {
        let mut p = json!({"attributes": attributes});
        if let Some(i) = indices {
            p["indices"] = json!(i);
        }
        if let Some(m) = material {
            p["material"] = json!(m);
        }
        self.push("meshes", json!({"primitives": [p]}))
    }

    /// A node; a node with no parent should also be made a root.
    pub fn node(&mut self, n: Value) -> usize {
        self.push("nodes", n)
    }

    /// Makes node `n` a root of the scene.
    pub fn root(&mut self, n: usize) {
        self.doc["scenes"][0]["nodes"]
            .as_array_mut()
            .unwrap()
            .push(json!(n));
    }

    /// An embedded PNG image and a texture of it; returns the texture.
    pub fn png_texture(&mut self, rgba: &[u8], w: u32, h: u32, sampler: Option<Value>) -> usize {
        let mut png = Vec::new();
        image::RgbaImage::from_raw(w, h, rgba.to_vec())
            .unwrap()
            .write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
            .unwrap();
        let view = self.view(&png);
        for key in ["images", "textures", "samplers"] {
            if self.doc.get(key).is_none() {
                self.doc[key] = json!([]);
            }
        }
        let image = self.push(
            "images",
            json!({"bufferView": view, "mimeType": "image/png"}),
        );
        let mut t = json!({"source": image});
        if let Some(s) = sampler {
            t["sampler"] = json!(self.push("samplers", s));
        }
        self.push("textures", t)
    }

    /// The cube from -h to h on each axis as a mesh with normals and
    /// uvs (each face the whole texture), 24 vertices, 12 triangles.
    pub fn cube(&mut self, h: f32, material: Option<usize>) -> usize {
        let (p, n, uv, idx) = cube(h);
        let attributes = json!({
            "POSITION": self.floats(&p, "VEC3"),
            "NORMAL": self.floats(&n, "VEC3"),
            "TEXCOORD_0": self.floats(&uv, "VEC2"),
        });
        let i = self.indices(&idx);
        self.mesh(attributes, Some(i), material)
    }

    fn finished(&self, uri: Option<String>) -> Value {
        let mut doc = self.doc.clone();
        let mut buffer = json!({"byteLength": self.bin.len()});
        if let Some(u) = uri {
            buffer["uri"] = json!(u);
        }
        doc["buffers"] = json!([buffer]);
        doc
    }

    /// The document with its buffer as a base64 data URI.
    pub fn embedded(&self) -> Vec<u8> {
        let b64 = base64::engine::general_purpose::STANDARD.encode(&self.bin);
        let doc = self.finished(Some(format!("data:application/octet-stream;base64,{b64}")));
        serde_json::to_vec_pretty(&doc).unwrap()
    }

    /// The document referring to its buffer as the file `name.bin`.
    pub fn with_bin_uri(&self, name: &str) -> Vec<u8> {
        serde_json::to_vec_pretty(&self.finished(Some(format!("{name}.bin")))).unwrap()
    }

    /// Writes `dir/name.gltf` and `dir/name.bin`; returns the `.gltf`.
    pub fn save_with_bin(&self, dir: &std::path::Path, name: &str) -> std::path::PathBuf {
        let doc = self.finished(Some(format!("{name}.bin")));
        std::fs::write(dir.join(format!("{name}.bin")), &self.bin).unwrap();
        let path = dir.join(format!("{name}.gltf"));
        std::fs::write(&path, serde_json::to_vec_pretty(&doc).unwrap()).unwrap();
        path
    }

    /// The document as a GLB: header, JSON chunk, BIN chunk.
    pub fn glb(&self) -> Vec<u8> {
        let mut json = serde_json::to_vec(&self.finished(None)).unwrap();
        while !json.len().is_multiple_of(4) {
            json.push(b' ');
        }
        let mut bin = self.bin.clone();
        while !bin.len().is_multiple_of(4) {
            bin.push(0);
        }
        let total = 12 + 8 + json.len() + 8 + bin.len();
        let mut out = Vec::with_capacity(total);
        out.extend(b"glTF");
        out.extend(2u32.to_le_bytes());
        out.extend((total as u32).to_le_bytes());
        out.extend((json.len() as u32).to_le_bytes());
        out.extend(b"JSON");
        out.extend(&json);
        out.extend((bin.len() as u32).to_le_bytes());
        out.extend(b"BIN\0");
        out.extend(&bin);
        out
    }
}

/// A cube's positions, normals, uvs and indices: four vertices a face,
/// counter-clockwise seen from outside.
pub fn cube(h: f32) -> (Vec<f32>, Vec<f32>, Vec<f32>, Vec<u16>) {
    let (mut p, mut n, mut uv, mut idx) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    // Each face: its normal and two axes spanning it (u across, v up).
    let faces: [([f32; 3], [f32; 3], [f32; 3]); 6] = [
        ([1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]),
        ([-1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]),
        ([0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]),
        ([0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]),
        ([0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
        ([0.0, 0.0, -1.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
    ];
    for (f, (normal, u, v)) in faces.iter().enumerate() {
        for (a, b) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
            for k in 0..3 {
                p.push(h * (normal[k] + a * u[k] + b * v[k]));
            }
            n.extend(normal);
            // v down the image: the face's "up" is v = 0.
            uv.extend([(a + 1.0) * 0.5, (1.0 - b) * 0.5]);
        }
        let o = (f * 4) as u16;
        idx.extend([o, o + 1, o + 2, o, o + 2, o + 3]);
    }
    (p, n, uv, idx)
}

/// An arm two units long up +Y, half a unit wide: rows of two vertices
/// at y = 0, 1 and 2. The shoulder (joint 0, at the origin) holds the
/// bottom row, the elbow (joint 1, at y = 1, its child) the top, and the
/// middle row is half each (weights given as 2 and 2, made 0.5 on load).
/// The mesh hangs on its own node, placed 10 along +X: glTF ignores a
/// skinned mesh's node transform, and so must the posing.
pub fn arm() -> Writer {
    let mut w = Writer::new();
    #[rustfmt::skip]
    let pos = w.floats(&[
        -0.5, 0.0, 0.0,  0.5, 0.0, 0.0,
        -0.5, 1.0, 0.0,  0.5, 1.0, 0.0,
        -0.5, 2.0, 0.0,  0.5, 2.0, 0.0,
    ], "VEC3");
    // Normals given, so the vertices stay shared (without them each
    // triangle gets its own, flat).
    let normals = w.floats(&[0.0, 0.0, 1.0].repeat(6), "VEC3");
    let joints: [[u8; 4]; 6] = [
        [0, 0, 0, 0],
        [0, 0, 0, 0],
        [0, 1, 0, 0],
        [0, 1, 0, 0],
        [1, 0, 0, 0],
        [1, 0, 0, 0],
    ];
    let view = w.view(bytemuck::cast_slice(&joints));
    let joints = accessor(
        &mut w,
        json!({"bufferView": view, "componentType": 5121, "count": 6, "type": "VEC4"}),
    );
    #[rustfmt::skip]
    let weights = w.floats(&[
        1.0, 0.0, 0.0, 0.0,  1.0, 0.0, 0.0, 0.0,
        2.0, 2.0, 0.0, 0.0,  2.0, 2.0, 0.0, 0.0,
        1.0, 0.0, 0.0, 0.0,  1.0, 0.0, 0.0, 0.0,
    ], "VEC4");
    let tris = w.indices(&[0, 1, 3, 0, 3, 2, 2, 3, 5, 2, 5, 4]);
    let mat = w.material(
        json!({"pbrMetallicRoughness": {"baseColorFactor": [1, 1, 1, 1]},
        "emissiveFactor": [1, 1, 1]}),
    );
    let mesh = w.mesh(
        json!({"POSITION": pos, "NORMAL": normals, "JOINTS_0": joints, "WEIGHTS_0": weights}),
        Some(tris),
        Some(mat),
    );
    #[rustfmt::skip]
    let ibm = w.floats(&[
        1.0, 0.0, 0.0, 0.0,  0.0, 1.0, 0.0, 0.0,  0.0, 0.0, 1.0, 0.0,  0.0, 0.0, 0.0, 1.0,
        1.0, 0.0, 0.0, 0.0,  0.0, 1.0, 0.0, 0.0,  0.0, 0.0, 1.0, 0.0,  0.0, -1.0, 0.0, 1.0,
    ], "MAT4");
    let shoulder = w.node(json!({"name": "shoulder"}));
    let elbow = w.node(json!({"name": "elbow", "translation": [0.0, 1.0, 0.0]}));
    w.doc["nodes"][shoulder]["children"] = json!([elbow]);
    let body =
        w.node(json!({"name": "body", "mesh": mesh, "skin": 0, "translation": [10.0, 0.0, 0.0]}));
    w.doc["skins"] =
        json!([{"name": "arm", "joints": [shoulder, elbow], "inverseBindMatrices": ibm}]);
    w.root(shoulder);
    w.root(body);
    w
}

/// Adds accessor `a` as written; returns its index.
pub fn accessor(w: &mut Writer, a: Value) -> usize {
    let list = w.doc["accessors"].as_array_mut().unwrap();
    list.push(a);
    list.len() - 1
}

/// A sampler and its channel, for [`clip`].
pub struct Keyed<'a> {
    /// The node it moves.
    pub node: usize,
    /// `translation`, `rotation`, `scale` or `weights`.
    pub path: &'a str,
    /// Key times, seconds.
    pub times: &'a [f32],
    /// Key values, flat.
    pub values: &'a [f32],
    /// The output accessor's type (`VEC3`, `VEC4`, `SCALAR`).
    pub kind: &'a str,
    /// `STEP`, `LINEAR` or `CUBICSPLINE`.
    pub interpolation: &'a str,
}

/// Adds an animation named `name` of these channels to `w`.
pub fn clip(w: &mut Writer, name: &str, channels: &[Keyed<'_>]) {
    let mut samplers = Vec::new();
    let mut chans = Vec::new();
    for (i, c) in channels.iter().enumerate() {
        let input = w.floats(c.times, "SCALAR");
        let output = w.floats(c.values, c.kind);
        samplers.push(json!({"input": input, "output": output, "interpolation": c.interpolation}));
        chans.push(json!({"sampler": i, "target": {"node": c.node, "path": c.path}}));
    }
    if w.doc.get("animations").is_none() {
        w.doc["animations"] = json!([]);
    }
    w.doc["animations"]
        .as_array_mut()
        .unwrap()
        .push(json!({"name": name, "samplers": samplers, "channels": chans}));
}

/// A ball of `joints` joints in a ring about +Y, each vertex bound to all
/// eight nearest by weights that fall off with distance (JOINTS_0,
/// JOINTS_1), and three morph targets: a bulge, a squash and a twist.
pub fn skinned_ball(joints: usize) -> Writer {
    let ball = zoetrope::model::MeshPart::sphere(1.0, 24);
    let n = ball.positions.len();
    let mut w = Writer::new();
    let flat =
        |v: &[zoetrope::glam::Vec3]| -> Vec<f32> { v.iter().flat_map(|p| p.to_array()).collect() };
    let pos = w.floats(&flat(&ball.positions), "VEC3");
    let normals = w.floats(&flat(&ball.normals), "VEC3");
    let ring = |j: usize| {
        let a = j as f32 / joints as f32 * std::f32::consts::TAU;
        zoetrope::glam::Vec3::new(a.cos(), 0.0, a.sin())
    };
    let (mut set0, mut set1) = (Vec::new(), Vec::new());
    let (mut w0, mut w1) = (Vec::new(), Vec::new());
    for p in &ball.positions {
        let mut near: Vec<(f32, usize)> = (0..joints).map(|j| (p.distance(ring(j)), j)).collect();
        near.sort_by(|a, b| a.0.total_cmp(&b.0));
        let weight = |d: f32| 1.0 / (0.1 + d * d);
        for (k, (d, j)) in near.iter().take(8).enumerate() {
            let (js, ws) = if k < 4 {
                (&mut set0, &mut w0)
            } else {
                (&mut set1, &mut w1)
            };
            js.push(*j as u16);
            ws.push(weight(*d));
        }
    }
    let joints_of = |w: &mut Writer, data: &[u16]| {
        let view = w.view(bytemuck::cast_slice(data));
        let list = w.doc["accessors"].as_array_mut().unwrap();
        list.push(json!({"bufferView": view, "componentType": 5123, "count": n, "type": "VEC4"}));
        list.len() - 1
    };
    let (j0, j1) = (joints_of(&mut w, &set0), joints_of(&mut w, &set1));
    let (w0, w1) = (w.floats(&w0, "VEC4"), w.floats(&w1, "VEC4"));
    let bulge: Vec<zoetrope::glam::Vec3> = ball
        .positions
        .iter()
        .map(|p| *p * 0.3 * p.y.max(0.0))
        .collect();
    let squash: Vec<zoetrope::glam::Vec3> = ball
        .positions
        .iter()
        .map(|p| zoetrope::glam::Vec3::new(0.2 * p.x, -0.4 * p.y, 0.2 * p.z))
        .collect();
    let twist: Vec<zoetrope::glam::Vec3> = ball
        .positions
        .iter()
        .map(|p| zoetrope::glam::Vec3::new(-p.z, 0.0, p.x) * 0.3 * p.y)
        .collect();
    let tip: Vec<zoetrope::glam::Vec3> = ball
        .normals
        .iter()
        .map(|n| zoetrope::glam::Vec3::new(n.y, 0.0, 0.0) * 0.5)
        .collect();
    let targets: Vec<Value> = vec![
        json!({"POSITION": w.floats(&flat(&bulge), "VEC3"), "NORMAL": w.floats(&flat(&tip), "VEC3")}),
        json!({"POSITION": w.floats(&flat(&squash), "VEC3")}),
        json!({"POSITION": w.floats(&flat(&twist), "VEC3")}),
    ];
    let idx: Vec<u16> = ball.indices.iter().map(|&i| i as u16).collect();
    let tris = w.indices(&idx);
    let mat = w.material(json!({"pbrMetallicRoughness":
        {"baseColorFactor": [0.4, 0.7, 0.9, 1.0], "metallicFactor": 0.0}}));
    w.doc["meshes"] = json!([{"primitives": [{"attributes": {"POSITION": pos, "NORMAL": normals,
        "JOINTS_0": j0, "WEIGHTS_0": w0, "JOINTS_1": j1, "WEIGHTS_1": w1},
        "indices": tris, "material": mat, "targets": targets}], "weights": [0.0, 0.25, 0.0]}]);
    let first = w.doc["nodes"].as_array().unwrap().len();
    for j in 0..joints {
        let node = w.node(json!({"name": format!("j{j}"), "translation": ring(j).to_array()}));
        w.root(node);
    }
    let ibm: Vec<f32> = (0..joints)
        .flat_map(|j| zoetrope::glam::Mat4::from_translation(-ring(j)).to_cols_array())
        .collect();
    let ibm = w.floats(&ibm, "MAT4");
    w.doc["skins"] = json!([{"joints": (first..first + joints).collect::<Vec<_>>(), "inverseBindMatrices": ibm}]);
    let body = w.node(json!({"name": "body", "mesh": 0, "skin": 0}));
    w.root(body);
    w
}
