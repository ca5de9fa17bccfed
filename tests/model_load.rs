//! Reading glTF: the three ways a file holds its data, the attribute
//! forms (indexed or not, strided, sparse, normalised), materials, the
//! node tree, cameras and lights — and every malformed file an error
//! naming it and what is wrong.

#[path = "support/gltf.rs"]
mod gltf_writer;

use gltf_writer::Writer;
use serde_json::json;
use zoetrope::glam::{Vec2, Vec3, Vec4};
use zoetrope::model::{AlphaMode, Model, ModelError, Wrap};
use zoetrope::{LightKind, Projection};

fn tmp(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("zoetrope-model-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn cube_writer() -> Writer {
    let mut w = Writer::new();
    let m = w.cube(0.5, None);
    let n = w.node(json!({"name": "box", "mesh": m}));
    w.root(n);
    w
}

/// One cube, saved embedded, beside a .bin and as .glb, reads the same.
#[test]
fn three_containers_read_alike() {
    let w = cube_writer();
    let dir = tmp("containers");
    let embedded = Model::from_bytes(&w.embedded(), "cube.gltf", None).unwrap();
    let with_bin = Model::load(w.save_with_bin(&dir, "cube")).unwrap();
    std::fs::write(dir.join("cube.glb"), w.glb()).unwrap();
    let glb = Model::load(dir.join("cube.glb")).unwrap();
    for m in [&embedded, &with_bin, &glb] {
        assert_eq!(m.meshes.len(), 1);
        let p = &m.meshes[0].parts[0];
        assert_eq!((p.positions.len(), p.indices.len()), (24, 36));
        assert_eq!(p.bounds.min, Vec3::splat(-0.5));
        assert_eq!(p.bounds.max, Vec3::splat(0.5));
        assert_eq!(p.normals[0], Vec3::X);
        assert_eq!(p.uvs[0], Vec2::new(0.0, 1.0));
        assert!(p.tangents.is_empty(), "no normal map, no tangents");
        assert_eq!(m.nodes[0].name, "box");
        assert_eq!(m.roots, vec![0]);
    }
    assert_eq!(
        embedded.meshes[0].parts[0].positions,
        glb.meshes[0].parts[0].positions
    );
}

/// No indices and no normals: triangles in order, flat normals made.
/// Interleaved (strided) positions and colours, u8 indices, normalised
/// u8 colours and a sparse accessor all read.
#[test]
fn attribute_forms() {
    let mut w = Writer::new();
    // A triangle in z = 0, wound counter-clockwise seen from +z.
    let tri = w.floats(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0], "VEC3");
    let a = w.mesh(json!({"POSITION": tri}), None, None);
    // Interleaved: position (12 bytes) then RGBA u8 (4), stride 16.
    let mut bytes = Vec::new();
    for (p, c) in [
        ([0.0f32, 0.0, 1.0], [255u8, 0, 0, 255]),
        ([2.0, 0.0, 1.0], [0, 255, 0, 255]),
        ([0.0, 2.0, 1.0], [0, 0, 255, 51]),
    ] {
        bytes.extend(bytemuck::cast_slice(&p));
        bytes.extend(c);
    }
    let view = w.view(&bytes);
    w.doc["bufferViews"][view]["byteStride"] = json!(16);
    w.doc["accessors"].as_array_mut().unwrap().extend([
        json!({"bufferView": view, "componentType": 5126, "count": 3, "type": "VEC3",
               "min": [0, 0, 1], "max": [2, 2, 1]}),
        json!({"bufferView": view, "byteOffset": 12, "componentType": 5121, "normalized": true,
               "count": 3, "type": "VEC4"}),
    ]);
    let (pos, col) = (tri + 1, tri + 2);
    let idx = w.view(&[0u8, 2, 1, 0]);
    w.doc["accessors"]
        .as_array_mut()
        .unwrap()
        .push(json!({"bufferView": idx, "componentType": 5121, "count": 3, "type": "SCALAR"}));
    let b = w.mesh(
        json!({"POSITION": pos, "COLOR_0": col}),
        Some(tri + 3),
        None,
    );
    // Sparse: three zero positions, the second replaced by (5, 6, 7).
    let si = w.view(&1u16.to_le_bytes());
    let sv = w.view(bytemuck::cast_slice(&[5.0f32, 6.0, 7.0]));
    w.doc["accessors"].as_array_mut().unwrap().push(json!({
        "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [5, 6, 7],
        "sparse": {"count": 1, "indices": {"bufferView": si, "componentType": 5123},
                   "values": {"bufferView": sv}}
    }));
    let c = w.mesh(json!({"POSITION": tri + 4}), None, None);
    for m in [a, b, c] {
        let n = w.node(json!({"mesh": m}));
        w.root(n);
    }
    let model = Model::from_bytes(&w.embedded(), "forms.gltf", None).unwrap();
    let a = &model.meshes[0].parts[0];
    assert_eq!(a.indices, vec![0, 1, 2]);
    assert_eq!(
        a.normals,
        vec![Vec3::Z; 3],
        "flat normals of a face toward +z"
    );
    // Without normals each triangle gets its own vertices, in index order.
    let b = &model.meshes[1].parts[0];
    assert_eq!(b.positions[1], Vec3::new(0.0, 2.0, 1.0));
    assert!(
        (b.colors[1] - Vec4::new(0.0, 0.0, 1.0, 0.2)).length() < 1e-6,
        "51 / 255"
    );
    assert_eq!(b.colors[2], Vec4::new(0.0, 1.0, 0.0, 1.0));
    assert_eq!(b.indices, vec![0, 1, 2]);
    assert_eq!(
        b.normals,
        vec![Vec3::NEG_Z; 3],
        "wound clockwise seen from +z"
    );
    let c = &model.meshes[2].parts[0];
    assert_eq!(c.positions[0], Vec3::ZERO);
    assert_eq!(c.positions[1], Vec3::new(5.0, 6.0, 7.0));
    assert_eq!(model.nodes[2].name, "node2");
}

/// Materials: factors, textures with their samplers and transforms,
/// alpha modes, double-sided, unlit; and the default for none.
#[test]
fn materials() {
    let mut w = Writer::new();
    let tex = w.png_texture(
        &[255, 255, 255, 255].repeat(4),
        2,
        2,
        Some(json!({"magFilter": 9728, "minFilter": 9728, "wrapS": 33071, "wrapT": 33648})),
    );
    w.doc["extensionsUsed"] = json!(["KHR_materials_unlit", "KHR_texture_transform"]);
    let plain = w.material(json!({
        "name": "paint",
        "pbrMetallicRoughness": {"baseColorFactor": [1, 0.5, 0.25, 1], "metallicFactor": 0.0,
            "roughnessFactor": 0.4,
            "baseColorTexture": {"index": tex, "extensions": {"KHR_texture_transform":
                {"offset": [0.5, 0], "scale": [2, 2], "rotation": 0.0}}}},
        "normalTexture": {"index": tex, "scale": 0.5},
        "emissiveFactor": [0.1, 0.2, 0.3],
        "alphaMode": "MASK", "alphaCutoff": 0.3, "doubleSided": true,
    }));
    let glass = w.material(json!({"alphaMode": "BLEND", "emissiveFactor": [1, 0.5, 0],
        "extensions": {"KHR_materials_unlit": {},
            "KHR_materials_emissive_strength": {"emissiveStrength": 4.0}}}));
    for m in [Some(plain), Some(glass), None] {
        let mesh = w.cube(0.5, m);
        let n = w.node(json!({"mesh": mesh}));
        w.root(n);
    }
    let model = Model::from_bytes(&w.embedded(), "materials.gltf", None).unwrap();
    let p = &model.materials[0];
    assert_eq!(p.name, "paint");
    assert_eq!(p.base_color, Vec4::new(1.0, 0.5, 0.25, 1.0));
    assert_eq!((p.metallic, p.roughness), (0.0, 0.4));
    assert_eq!(p.alpha, AlphaMode::Mask(0.3));
    assert!(p.double_sided && !p.unlit);
    assert_eq!(p.emissive, Vec3::new(0.1, 0.2, 0.3));
    let t = p.base_color_texture.unwrap();
    assert_eq!(t.image, 0);
    assert_eq!(
        (t.sampler.wrap_u, t.sampler.wrap_v),
        (Wrap::ClampToEdge, Wrap::MirroredRepeat)
    );
    assert!(!t.sampler.mipmaps);
    assert_eq!(t.transform.offset, Vec2::new(0.5, 0.0));
    assert_eq!(p.normal_scale, 0.5);
    assert_eq!(model.images[0].size, zoetrope::glam::UVec2::new(2, 2));
    // The normal map asks for tangents, so the cube got them.
    assert_eq!(model.meshes[0].parts[0].tangents.len(), 24);
    let g = &model.materials[1];
    assert_eq!(g.alpha, AlphaMode::Blend);
    assert!(g.unlit);
    assert_eq!(
        g.emissive,
        Vec3::new(4.0, 2.0, 0.0),
        "factor times strength"
    );
    assert_eq!(model.meshes[2].parts[0].material, None);
}

/// The node tree: parents from children, names made unique, transforms
/// composed; cameras and lights read.
#[test]
fn nodes_cameras_lights() {
    let mut w = Writer::new();
    let mesh = w.cube(0.5, None);
    w.doc["extensionsUsed"] = json!(["KHR_lights_punctual"]);
    w.doc["extensions"] = json!({"KHR_lights_punctual": {"lights": [
        {"type": "spot", "color": [1, 0.5, 0], "intensity": 20, "range": 9,
         "spot": {"innerConeAngle": 0.2, "outerConeAngle": 0.5}},
        {"type": "directional", "intensity": 3},
    ]}});
    w.doc["cameras"] = json!([
        {"type": "perspective", "perspective": {"yfov": 0.7, "znear": 0.1, "zfar": 50}},
        {"type": "orthographic", "orthographic": {"xmag": 2, "ymag": 1.5, "znear": 0, "zfar": 10}},
    ]);
    let child = w.node(json!({"name": "arm", "mesh": mesh, "translation": [2, 0, 0]}));
    let twin = w.node(json!({"name": "arm", "mesh": mesh}));
    let lamp = w.node(json!({"name": "lamp", "extensions": {"KHR_lights_punctual": {"light": 0}}}));
    let eye = w.node(json!({"name": "eye", "camera": 1}));
    let top = w.node(json!({"name": "body", "children": [child, twin, lamp, eye],
        "rotation": [0, 0.70710677, 0, 0.70710677]}));
    w.root(top);
    let model = Model::from_bytes(&w.embedded(), "tree.gltf", None).unwrap();
    assert_eq!(model.nodes[child].parent, Some(top));
    assert_eq!(model.nodes[twin].name, "arm#1");
    let world = model.world_transforms();
    // A quarter turn about y carries +x to -z.
    let p = world[child].transform_point3(Vec3::ZERO);
    assert!((p - Vec3::new(0.0, 0.0, -2.0)).length() < 1e-5, "{p}");
    assert_eq!(model.nodes[lamp].light, Some(0));
    assert_eq!(
        model.lights[0].kind,
        LightKind::Spot {
            inner: 0.2,
            outer: 0.5
        }
    );
    assert_eq!(
        (model.lights[0].intensity, model.lights[0].range),
        (20.0, Some(9.0))
    );
    assert_eq!(model.lights[1].kind, LightKind::Directional);
    assert_eq!(
        model.cameras[0],
        Projection::Perspective {
            yfov: 0.7,
            aspect: None,
            near: 0.1,
            far: Some(50.0)
        }
    );
    assert!(matches!(
        model.cameras[1],
        Projection::Orthographic {
            xmag: 2.0,
            ymag: 1.5,
            ..
        }
    ));
    let b = model.bounds();
    assert!(
        (b.max.x - 0.5).abs() < 1e-5 && (b.min.z + 2.5).abs() < 1e-5,
        "{b:?}"
    );
}

/// A PNG whose header claims `w` x `h` (and nothing after).
fn png_header(w: u32, h: u32) -> Vec<u8> {
    fn crc(bytes: &[u8]) -> u32 {
        let mut c = !0u32;
        for &b in bytes {
            c ^= u32::from(b);
            for _ in 0..8 {
                c = if c & 1 != 0 {
                    0xEDB8_8320 ^ (c >> 1)
                } else {
                    c >> 1
                };
            }
        }
        !c
    }
    let mut ihdr = b"IHDR".to_vec();
    ihdr.extend(w.to_be_bytes());
    ihdr.extend(h.to_be_bytes());
    ihdr.extend([8, 6, 0, 0, 0]);
    let mut png = b"\x89PNG\r\n\x1a\n".to_vec();
    png.extend(13u32.to_be_bytes());
    png.extend(&ihdr);
    png.extend(crc(&ihdr).to_be_bytes());
    png
}

fn error_of(bytes: &[u8], name: &str, dir: Option<&std::path::Path>) -> String {
    match Model::from_bytes(bytes, name, dir) {
        Ok(_) => panic!("{name} loaded"),
        Err(e) => e.to_string(),
    }
}

/// Every malformed file is an error naming the file and what is wrong;
/// none panics, none allocates what its sizes claim.
#[test]
fn malformed_files() {
    let good = cube_writer();
    let embedded = good.embedded();
    let mut cases: Vec<(&str, Vec<u8>, &str)> = Vec::new();
    cases.push((
        "truncated.gltf",
        embedded[..embedded.len() / 2].to_vec(),
        "not valid glTF",
    ));
    let edit = |f: &dyn Fn(&mut Writer)| {
        let mut w = cube_writer();
        f(&mut w);
        w.embedded()
    };
    // A buffer shorter than what an accessor reads.
    cases.push((
        "short.gltf",
        edit(&|w| w.doc["accessors"][0]["count"] = json!(1000)),
        "pass the end",
    ));
    cases.push((
        "index.gltf",
        edit(&|w| {
            let v = w.doc["accessors"][3]["bufferView"].as_u64().unwrap() as usize;
            let off = w.doc["bufferViews"][v]["byteOffset"].as_u64().unwrap() as usize;
            w.bin[off..off + 2].copy_from_slice(&999u16.to_le_bytes());
        }),
        "index 999 is out of range",
    ));
    cases.push((
        "nan.gltf",
        edit(&|w| w.bin[0..4].copy_from_slice(&f32::NAN.to_le_bytes())),
        "not a finite number",
    ));
    cases.push((
        "cycle.gltf",
        edit(&|w| {
            w.doc["nodes"][0]["children"] = json!([1]);
            w.doc["nodes"]
                .as_array_mut()
                .unwrap()
                .push(json!({"children": [0]}));
        }),
        "cycle",
    ));
    cases.push((
        "self.gltf",
        edit(&|w| w.doc["nodes"][0]["children"] = json!([0])),
        "cycle",
    ));
    cases.push((
        "twice.gltf",
        edit(&|w| w.doc["scenes"][0]["nodes"] = json!([0, 0])),
        "listed twice",
    ));
    cases.push((
        "type.gltf",
        edit(&|w| w.doc["accessors"][0]["type"] = json!("SCALAR")),
        "not what the attribute needs",
    ));
    cases.push((
        "stride.gltf",
        edit(&|w| w.doc["bufferViews"][0]["byteStride"] = json!(4)),
        "stride 4",
    ));
    cases.push((
        "huge.gltf",
        edit(&|w| w.doc["bufferViews"][0]["byteOffset"] = json!(u64::MAX / 2)),
        "passes the end",
    ));
    // The embedded document with its buffer's data URI replaced.
    let with_uri = |uri: &str| {
        let mut doc: serde_json::Value = serde_json::from_slice(&embedded).unwrap();
        doc["buffers"][0]["uri"] = json!(uri);
        serde_json::to_vec(&doc).unwrap()
    };
    cases.push((
        "base64.gltf",
        with_uri("data:application/octet-stream;base64,@@not base64@@"),
        "bad base64",
    ));
    cases.push((
        "plain-uri.gltf",
        with_uri("data:text/plain,hello"),
        "not base64",
    ));
    cases.push((
        "giant-image.gltf",
        {
            let mut w = cube_writer();
            let view = w.view(&png_header(50_000, 50_000));
            w.doc["images"] = json!([{"bufferView": view, "mimeType": "image/png"}]);
            w.embedded()
        },
        "image 0",
    ));
    cases.push(("glb-short.glb", good.glb()[..40].to_vec(), "not valid glTF"));
    cases.push((
        "no-image-source.gltf",
        edit(&|w| w.doc["images"] = json!([{"name": "nothing"}])),
        "needs a uri",
    ));
    cases.push((
        "no-mime.gltf",
        edit(&|w| {
            let v = w.view(&[1, 2, 3, 4]);
            w.doc["images"] = json!([{"bufferView": v}]);
        }),
        "needs a uri, or a buffer view and a mimeType",
    ));
    let mut tiny = good.glb();
    tiny[8..12].copy_from_slice(&4u32.to_le_bytes());
    cases.push(("glb-tiny-length.glb", tiny, "less than the header's 12"));
    for (name, bytes, want) in &cases {
        let e = error_of(bytes, name, None);
        assert!(e.starts_with(name), "{name}: {e}");
        assert!(e.contains(want), "{name}: {e}");
    }
    // Files that are not there: the .bin, an image.
    let dir = tmp("missing");
    let path = good.save_with_bin(&dir, "cube");
    std::fs::remove_file(dir.join("cube.bin")).unwrap();
    let e = Model::load(&path).unwrap_err();
    assert!(matches!(e, ModelError::Read { .. }), "{e}");
    assert!(
        e.to_string().contains("cube.bin") && e.to_string().contains("buffer 0"),
        "{e}"
    );
    let mut w = cube_writer();
    w.doc["images"] = json!([{"uri": "gone.png"}]);
    let path = w.save_with_bin(&dir, "img");
    let e = Model::load(&path).unwrap_err().to_string();
    assert!(e.contains("gone.png") && e.contains("image 0"), "{e}");
    // Without a folder, a file reference is refused, not guessed.
    let e = error_of(&w.with_bin_uri("img"), "nodir.gltf", None);
    assert!(e.contains("no folder"), "{e}");
    let e = Model::load(dir.join("absent.gltf"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("absent.gltf"), "{e}");
}

/// The valid seeds a mutation starts from: an embedded cube with a
/// texture and material, and the same as GLB.
fn seeds() -> [Vec<u8>; 2] {
    let mut w = cube_writer();
    let tex = w.png_texture(&[200, 100, 50, 255].repeat(4), 2, 2, None);
    let mat = w.material(
        json!({"pbrMetallicRoughness": {"baseColorTexture": {"index": tex}},
        "normalTexture": {"index": tex}}),
    );
    w.doc["meshes"][0]["primitives"][0]["material"] = json!(mat);
    [w.embedded(), w.glb()]
}

/// Every number of a JSON text replaced at `at` (counting number tokens)
/// by `by`.
fn replace_number(text: &str, at: usize, by: &str) -> String {
    let mut out = String::new();
    let mut n = 0;
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        if c.is_ascii_digit() {
            let mut tok = c.to_string();
            while let Some(&d) = chars.peek() {
                if d.is_ascii_digit() || d == '.' || d == 'e' || d == '-' {
                    tok.push(d);
                    chars.next();
                } else {
                    break;
                }
            }
            out += if n == at { by } else { &tok };
            n += 1;
        } else {
            out.push(c);
        }
    }
    out
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(400))]
    /// Mutated files (bytes flipped, cut short, numbers of the JSON
    /// replaced by huge, negative, fractional or zero ones) in both
    /// containers: never a panic, and every error names the file.
    #[test]
    fn mutated_files_fail_cleanly(
        which in 0..2usize,
        flips in proptest::collection::vec((0.0f64..1.0, proptest::prelude::any::<u8>()), 0..4),
        cut in proptest::option::of(0.0f64..1.0),
        number in proptest::option::of((0usize..400, proptest::sample::select(vec![
            "0", "-1", "1e30", "4294967295", "18446744073709551615", "0.5", "-0.0", "99999999",
        ]))),
    ) {
        let mut bytes = seeds()[which].clone();
        if let Some((at, by)) = number
            && which == 0
        {
            bytes = replace_number(&String::from_utf8_lossy(&bytes), at, by).into_bytes();
        }
        for (at, b) in flips {
            let i = (at * bytes.len() as f64) as usize;
            if let Some(x) = bytes.get_mut(i) {
                *x = b;
            }
        }
        if let Some(c) = cut {
            bytes.truncate((c * bytes.len() as f64) as usize);
        }
        if let Err(e) = Model::from_bytes(&bytes, "mut.gltf", None) {
            let e = e.to_string();
            proptest::prop_assert!(e.starts_with("mut.gltf"), "{}", e);
        }
    }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(300))]
    /// Each of the cube's attribute accessors given any component type,
    /// normalised or not, any count, offset and stride (the forms
    /// `KHR_mesh_quantization` opens, and the lies around them): read or
    /// refused, never a panic, every error naming the file.
    #[test]
    fn attribute_types_and_strides_fail_cleanly(
        edits in proptest::collection::vec((
            0..3usize,
            proptest::sample::select(vec![5120u32, 5121, 5122, 5123, 5125, 5126]),
            proptest::prelude::any::<bool>(),
            proptest::option::of(0..40usize),
            proptest::option::of(0..16usize),
            proptest::option::of(0..64usize),
        ), 1..4),
    ) {
        let mut w = cube_writer();
        for (acc, kind, normalized, count, offset, stride) in edits {
            let a = &mut w.doc["accessors"][acc];
            a["componentType"] = json!(kind);
            a["normalized"] = json!(normalized);
            if let Some(c) = count {
                a["count"] = json!(c);
            }
            if let Some(o) = offset {
                a["byteOffset"] = json!(o);
            }
            if let Some(s) = stride {
                let view = a["bufferView"].as_u64().unwrap() as usize;
                w.doc["bufferViews"][view]["byteStride"] = json!(s);
            }
        }
        match Model::from_bytes(&w.glb(), "typed.glb", None) {
            Ok(m) => {
                let p = &m.meshes[0].parts[0];
                proptest::prop_assert!(p.positions.iter().all(|v| v.is_finite()));
            }
            Err(e) => {
                let e = e.to_string();
                proptest::prop_assert!(e.starts_with("typed.glb"), "{}", e);
            }
        }
    }
}

/// Files with morph targets, skins and animations load and stand at
/// rest: the mesh's default weights applied (and kept for a pose), the
/// skin read (its mesh binds no vertex to it), the weights animation
/// read.
#[test]
fn morphs_skins_animations_at_rest() {
    let mut w = Writer::new();
    let pos = w.floats(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0], "VEC3");
    let up = w.floats(&[0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0], "VEC3");
    w.doc["meshes"] = json!([{"primitives": [{"attributes": {"POSITION": pos},
        "targets": [{"POSITION": up}]}], "weights": [0.5]}]);
    let times = w.floats(&[0.0, 1.0], "SCALAR");
    let weights = w.floats(&[0.0, 1.0], "SCALAR");
    let ibm = w.floats(
        &[
            1.0, 0., 0., 0., 0., 1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1.,
        ],
        "MAT4",
    );
    let joint = w.node(json!({"name": "bone"}));
    let body = w.node(json!({"name": "body", "mesh": 0, "skin": 0}));
    w.doc["skins"] = json!([{"joints": [joint], "inverseBindMatrices": ibm}]);
    w.doc["animations"] = json!([{"channels": [{"sampler": 0, "target": {"node": body, "path": "weights"}}],
        "samplers": [{"input": times, "output": weights}]}]);
    w.root(joint);
    w.root(body);
    let model = Model::from_bytes(&w.embedded(), "rest.gltf", None).unwrap();
    let p = &model.meshes[0].parts[0];
    assert!(
        p.positions.iter().all(|v| (v.z - 0.5).abs() < 1e-6),
        "{:?}",
        p.positions
    );
    assert_eq!(model.nodes[body].mesh, Some(0));
    assert_eq!(model.meshes[0].weights, [0.5]);
    assert!(matches!(
        model.animations[0].channels[0].property,
        zoetrope::model::Property::Weights(_)
    ));
}

/// A small file can describe far more than it holds: an accessor with no
/// buffer view (sparse, the rest zeros) of a billion elements, one
/// accessor read by thousands of primitives, one highly compressible
/// image named by dozens of images. Each is refused before it is read,
/// naming the file, instead of asking for gigabytes.
#[test]
fn amplifying_files_are_refused() {
    // A billion positions, all zero but one, in a few hundred bytes.
    let mut w = cube_writer();
    let one = w.view(bytemuck::cast_slice(&[0u32]));
    let value = w.view(bytemuck::cast_slice(&[1.0f32, 2.0, 3.0]));
    w.doc["accessors"][0] = json!({
        "componentType": 5126, "count": 1_000_000_000u64, "type": "VEC3",
        "min": [0.0, 0.0, 0.0], "max": [1.0, 2.0, 3.0],
        "sparse": {"count": 1,
            "indices": {"bufferView": one, "componentType": 5125},
            "values": {"bufferView": value}},
    });
    // The cube's other attributes have 24 elements: only POSITION stays.
    w.doc["meshes"][0]["primitives"][0]["attributes"] = json!({"POSITION": 0});
    w.doc["meshes"][0]["primitives"][0]
        .as_object_mut()
        .unwrap()
        .remove("indices");
    let e = error_of(&w.embedded(), "sparse-billion.gltf", None);
    assert!(e.starts_with("sparse-billion.gltf"), "{e}");
    assert!(e.contains("vertices"), "{e}");

    // 100,000 vertices read by 2,000 primitives: 200 million vertices.
    let mut w = Writer::new();
    let grid: Vec<f32> = (0..100_000)
        .flat_map(|i| [(i % 300) as f32, (i / 300) as f32, 0.0])
        .collect();
    let p = w.floats(&grid, "VEC3");
    let prims: Vec<_> = (0..2_000)
        .map(|_| json!({"attributes": {"POSITION": p}}))
        .collect();
    w.doc["meshes"] = json!([{"primitives": prims}]);
    let n = w.node(json!({"mesh": 0}));
    w.root(n);
    let e = error_of(&w.embedded(), "shared-accessor.gltf", None);
    assert!(e.starts_with("shared-accessor.gltf"), "{e}");
    assert!(e.contains("vertices"), "{e}");

    // One 8192x8192 PNG of one colour (a few hundred KB) named by 64
    // images: 16 GiB of texels.
    let mut w = cube_writer();
    let mut png = Vec::new();
    image::RgbaImage::from_pixel(8192, 8192, image::Rgba([9, 9, 9, 255]))
        .write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
        .unwrap();
    let view = w.view(&png);
    w.doc["images"] = json!(vec![
        json!({"bufferView": view, "mimeType": "image/png"});
        64
    ]);
    let e = error_of(&w.glb(), "many-images.glb", None);
    assert!(e.starts_with("many-images.glb"), "{e}");
    assert!(e.contains("texels"), "{e}");
}

/// `KHR_mesh_quantization` (what gltfpack writes by default): positions
/// as plain i16, normals as normalised i8, uvs as normalised u16, in a
/// file that requires the extension, read as the float cube reads.
#[test]
fn quantized_attributes_read_as_floats() {
    let (p, n, uv, idx) = gltf_writer::cube(0.5);
    let mut w = Writer::new();
    let ints = |v: &[f32], scale: f32| -> Vec<f32> { v.iter().map(|x| x * scale).collect() };
    let positions: Vec<i16> = ints(&p, 100.0).iter().map(|&x| x as i16).collect();
    // i8 normals padded to 4 bytes a vertex, as the spec's alignment asks.
    let normals: Vec<i8> = n
        .chunks(3)
        .flat_map(|c| {
            [
                (c[0] * 127.0) as i8,
                (c[1] * 127.0) as i8,
                (c[2] * 127.0) as i8,
                0,
            ]
        })
        .collect();
    let uvs: Vec<u16> = uv.iter().map(|&x| (x * 65535.0) as u16).collect();
    let pv = w.view(bytemuck::cast_slice(&positions));
    let nv = w.view(bytemuck::cast_slice(&normals));
    w.doc["bufferViews"][nv]["byteStride"] = json!(4);
    let uvv = w.view(bytemuck::cast_slice(&uvs));
    let count = positions.len() / 3;
    w.doc["accessors"] = json!([
        {"bufferView": pv, "componentType": 5122, "count": count, "type": "VEC3",
            "min": [-50, -50, -50], "max": [50, 50, 50]},
        {"bufferView": nv, "componentType": 5120, "normalized": true, "count": count,
            "type": "VEC3"},
        {"bufferView": uvv, "componentType": 5123, "normalized": true, "count": count,
            "type": "VEC2"},
    ]);
    let i = w.indices(&idx);
    let m = w.mesh(
        json!({"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2}),
        Some(i),
        None,
    );
    let node = w.node(json!({"mesh": m, "scale": [0.01, 0.01, 0.01]}));
    w.root(node);
    w.doc["extensionsUsed"] = json!(["KHR_mesh_quantization"]);
    w.doc["extensionsRequired"] = json!(["KHR_mesh_quantization"]);
    let model = Model::from_bytes(&w.glb(), "quantized.glb", None).unwrap();
    let part = &model.meshes[0].parts[0];
    let float = Model::from_bytes(&cube_writer().embedded(), "cube.gltf", None).unwrap();
    let want = &float.meshes[0].parts[0];
    let scaled: Vec<Vec3> = want.positions.iter().map(|v| *v * 100.0).collect();
    assert_eq!(part.positions, scaled);
    assert_eq!(part.normals, want.normals, "127 as i8 normalised is 1");
    assert_eq!(part.uvs, want.uvs, "65535 as u16 normalised is 1");
    assert_eq!(part.bounds.max, Vec3::splat(50.0));
    assert_eq!(part.indices, want.indices);
    // Integer uvs not marked normalised: as integers under the
    // extension, normalised without it (the core spec's only kind).
    w.doc["accessors"][2]["normalized"] = json!(false);
    let raw = Model::from_bytes(&w.glb(), "quantized.glb", None).unwrap();
    assert_eq!(raw.meshes[0].parts[0].uvs[0], Vec2::new(0.0, 65535.0));
    let mut core = Writer {
        doc: w.doc.clone(),
        bin: w.bin.clone(),
    };
    for key in ["extensionsUsed", "extensionsRequired"] {
        core.doc.as_object_mut().unwrap().remove(key);
    }
    let core = Model::from_bytes(&core.glb(), "core.glb", None).unwrap();
    assert_eq!(core.meshes[0].parts[0].uvs, want.uvs);
    w.doc["accessors"][2]["normalized"] = json!(true);
    // The most negative normalised i8 is -1, not past it.
    let at = w.doc["bufferViews"][nv]["byteOffset"].as_u64().unwrap() as usize;
    w.bin[at] = (-128i8) as u8;
    let model = Model::from_bytes(&w.glb(), "quantized.glb", None).unwrap();
    assert_eq!(
        model.meshes[0].parts[0].normals[0],
        Vec3::new(-1.0, 0.0, 0.0)
    );
}

/// Tangents made for a normal map follow the uv set the map samples: a
/// quad facing +Z whose first set runs u along +X and whose second runs
/// u along +Y gets tangents along +Y when the map reads set 1, along +X
/// when it reads set 0.
#[test]
fn made_tangents_follow_the_normal_maps_uv_set() {
    for (set, want) in [(1, Vec3::Y), (0, Vec3::X)] {
        let mut w = Writer::new();
        let p = w.floats(&[0., 0., 0., 1., 0., 0., 1., 1., 0., 0., 1., 0.], "VEC3");
        let n = w.floats(&[0., 0., 1., 0., 0., 1., 0., 0., 1., 0., 0., 1.], "VEC3");
        let uv0 = w.floats(&[0., 1., 1., 1., 1., 0., 0., 0.], "VEC2");
        // The first set turned a quarter: u grows up the quad.
        let uv1 = w.floats(&[0., 0., 0., 1., 1., 1., 1., 0.], "VEC2");
        let idx = w.indices(&[0, 1, 2, 0, 2, 3]);
        let flat = w.png_texture(&[128, 128, 255, 255], 1, 1, None);
        let mat = w.material(json!({"normalTexture": {"index": flat, "texCoord": set}}));
        let attributes = json!({"POSITION": p, "NORMAL": n, "TEXCOORD_0": uv0, "TEXCOORD_1": uv1});
        let mesh = w.mesh(attributes, Some(idx), Some(mat));
        let node = w.node(json!({"mesh": mesh}));
        w.root(node);
        let model = Model::from_bytes(&w.glb(), "quad.glb", None).unwrap();
        let part = &model.meshes[0].parts[0];
        assert_eq!(part.tangents.len(), 4);
        for t in &part.tangents {
            assert!((t.truncate() - want).length() < 1e-5, "set {set}: {t}");
        }
    }
}
