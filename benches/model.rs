//! The 3D half, headless on lavapipe:
//!
//! - `load`: a generated 100k-triangle textured model (a 224x224-quad
//!   grid with normals and uvs, a 1024x1024 PNG) read from `.gltf` +
//!   `.bin` and uploaded (`Model::load` + `Renderer::add_model`, GPU work
//!   waited for), against `gltf::import` alone on the same file.
//! - `meshes`: N lit unit cubes on a grid at 1280x720, each turning a
//!   step an iteration, one sun, a 60-degree camera — the engine (display
//!   file → encode → upload → draw) against a minimal hand-written
//!   instanced-mesh renderer with the same lighting (`minimal_mesh/`), in
//!   the same run (`engine_by_handle`: each cube moved through its
//!   `SegmentId`). Each iteration waits for the GPU.
//! - `mesh_encode`: the CPU's part per mesh instance at 10k: the display
//!   file encoded to the frame's mesh list, still and with every
//!   instance moved by name first, and a whole frame into a 1x1 target
//!   (encode, sort, pack, upload, record; next to no fill).
//! - `mesh_encode/moved_encode_by_handle`: as `moved_encode`, each
//!   instance moved through its `SegmentId` (what a game's hot path
//!   does), not its name.
//! - `frustum`: 100k still cubes on the grid, one sun, seen from above
//!   by a camera that takes in about 2% of them: whole frames with view
//!   culling (the display file's 3D index) and without, against a scene
//!   of only the cubes the culled frame draws (the same picture); and
//!   `DisplayFile::pick_ray` at the cube nearest the middle, through the
//!   index and with every instance tried.
//! - `skin`: a skinned strip of N vertices on a chain of 32 joints, every
//!   joint turned a step an iteration: `pose` bends it on the CPU and
//!   uploads it (`Renderer::pose_skins`); `reshape` only uploads a shape
//!   of the same size (`Renderer::reshape_mesh`), the part of `pose`
//!   that is not the bending.

#[path = "../tests/support/gltf.rs"]
mod gltf_writer;
mod minimal_mesh;
mod skeleton;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use serde_json::json;
use zoetrope::Camera3d;
use zoetrope::glam::{Affine3A, UVec2, Vec3};
use zoetrope::model::{Material, MeshPart, Model};
use zoetrope::{Camera2d, DisplayFile, Gpu, Offscreen, Primitive, Renderer};
use zoetrope::{Light, LightKind};

const SIZE: UVec2 = UVec2::new(1280, 720);

fn wait(gpu: &Gpu) {
    gpu.device
        .poll(wgpu::PollType::wait_indefinitely())
        .expect("the GPU finishes");
}

/// Writes the 100k-triangle model; returns its `.gltf` path.
fn big_model(dir: &std::path::Path) -> std::path::PathBuf {
    const Q: usize = 224;
    let mut w = gltf_writer::Writer::new();
    let (mut p, mut n, mut uv, mut idx) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for y in 0..=Q {
        for x in 0..=Q {
            let (u, v) = (x as f32 / Q as f32, y as f32 / Q as f32);
            p.extend([u - 0.5, (u * 12.0).sin() * (v * 9.0).cos() * 0.05, v - 0.5]);
            n.extend([0.0, 1.0, 0.0]);
            uv.extend([u, v]);
        }
    }
    for y in 0..Q {
        for x in 0..Q {
            let i = (y * (Q + 1) + x) as u32;
            let r = (Q + 1) as u32;
            idx.extend([i, i + r, i + 1, i + 1, i + r, i + r + 1]);
        }
    }
    let mut texels = Vec::with_capacity(1024 * 1024 * 4);
    for y in 0..1024u32 {
        for x in 0..1024u32 {
            texels.extend([(x / 4) as u8, (y / 4) as u8, ((x ^ y) & 255) as u8, 255]);
        }
    }
    let tex = w.png_texture(&texels, 1024, 1024, None);
    let mat = w.material(json!({"pbrMetallicRoughness": {"baseColorTexture": {"index": tex}}}));
    let attributes = json!({
        "POSITION": w.floats(&p, "VEC3"),
        "NORMAL": w.floats(&n, "VEC3"),
        "TEXCOORD_0": w.floats(&uv, "VEC2"),
    });
    let view = w.view(bytemuck::cast_slice(&idx));
    w.doc["accessors"].as_array_mut().unwrap().push(
        json!({"bufferView": view, "componentType": 5125, "count": idx.len(), "type": "SCALAR"}),
    );
    let i = w.doc["accessors"].as_array().unwrap().len() - 1;
    let mesh = w.mesh(attributes, Some(i), Some(mat));
    let node = w.node(json!({"name": "terrain", "mesh": mesh}));
    w.root(node);
    w.save_with_bin(dir, "terrain")
}

/// Writes a model of one mesh of `count` cube primitives (the same
/// accessors each); returns its `.gltf` path.
fn many_parts(dir: &std::path::Path, count: usize) -> std::path::PathBuf {
    let mut w = gltf_writer::Writer::new();
    let mesh = w.cube(0.5, None);
    let one = w.doc["meshes"][mesh]["primitives"][0].clone();
    w.doc["meshes"][mesh]["primitives"] = json!(vec![one; count]);
    let node = w.node(json!({"mesh": mesh}));
    w.root(node);
    w.save_with_bin(dir, "many_parts")
}

fn load(c: &mut Criterion) {
    let gpu = Gpu::headless().expect("a graphics adapter (install mesa-vulkan-drivers)");
    eprintln!("model bench on {}", gpu.adapter_summary());
    let dir = std::env::temp_dir().join(format!("zoetrope-bench-model-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = big_model(&dir);
    // A textured cube, so the warm-up makes the pipeline the big model's
    // material uses too.
    let textured = Material {
        base_color_texture: Some(zoetrope::model::TextureRef {
            image: 0,
            tex_coord: 0,
            sampler: Default::default(),
            transform: Default::default(),
        }),
        ..Material::default()
    };
    let mut cube = Model::of_parts("cube", vec![MeshPart::cube(0.5)], textured);
    cube.images.push(zoetrope::model::ModelImage {
        size: UVec2::splat(2),
        rgba: vec![255; 16],
    });
    let mut group = c.benchmark_group("load");
    group.sample_size(10);
    // Timed: the file read and uploaded, the GPU's copies waited for.
    // Not timed: a fresh renderer each time, its 3D pass and the textured
    // pipeline made with a cube first (llvmpipe compiles a pipeline in
    // tens of milliseconds), dropped after —
    // so uploads do not pile up in memory across iterations.
    let timed = |iters: u64, load: &dyn Fn(&mut Renderer)| {
        let mut total = std::time::Duration::ZERO;
        for _ in 0..iters {
            let mut r = Renderer::new(&gpu, zoetrope::render::OFFSCREEN_FORMAT);
            r.add_model(&cube).unwrap();
            wait(&gpu);
            let start = std::time::Instant::now();
            load(&mut r);
            wait(&gpu);
            total += start.elapsed();
        }
        total
    };
    group.bench_function("zoetrope_load_upload_100k", |b| {
        b.iter_custom(|iters| {
            timed(iters, &|r| {
                let model = Model::load(&path).unwrap();
                r.add_model(&model).unwrap();
            })
        })
    });
    // The same through `Renderer::load_model`, which uploads the meshes
    // while the image decodes.
    group.bench_function("zoetrope_load_model_100k", |b| {
        b.iter_custom(|iters| {
            timed(iters, &|r| {
                r.load_model(&path).unwrap();
            })
        })
    });
    group.bench_function("zoetrope_load_100k", |b| {
        b.iter(|| Model::load(&path).unwrap().meshes.len())
    });
    group.bench_function("gltf_import_100k", |b| {
        b.iter(|| gltf::import(&path).unwrap().1.len())
    });
    // A mesh of 20,000 primitives of 24 vertices each, all reading one
    // cube's accessors: what it costs to read and upload a model of
    // many parts (they are merged into one part a material).
    let many = many_parts(&dir, 20_000);
    // The same cubes uploaded as 20,000 parts (what the loader made of
    // such a file before it merged them) against one.
    let cubes = vec![MeshPart::cube(0.5); 20_000];
    let separate = Model::of_parts("separate", cubes, Material::default());
    let mut merged_part = MeshPart::cube(0.5);
    for k in 1..20_000u32 {
        let one = MeshPart::cube(0.5);
        merged_part
            .indices
            .extend(one.indices.iter().map(|i| i + 24 * k));
        merged_part.positions.extend(one.positions);
        merged_part.normals.extend(one.normals);
        merged_part.uvs.extend(one.uvs);
        merged_part.tangents.extend(one.tangents);
    }
    let merged = Model::of_parts("merged", vec![merged_part], Material::default());
    group.bench_function("add_model_20k_cubes_as_20k_parts", |b| {
        b.iter_custom(|iters| timed(iters, &|r| drop(r.add_model(&separate).unwrap())))
    });
    group.bench_function("add_model_20k_cubes_as_one_part", |b| {
        b.iter_custom(|iters| timed(iters, &|r| drop(r.add_model(&merged).unwrap())))
    });
    // A frame of each (320x180, the cubes on top of each other: next to
    // no fill, so what shows is what a draw costs).
    for (name, model) in [("frame_20k_parts", &separate), ("frame_one_part", &merged)] {
        let mut r = Renderer::new(&gpu, zoetrope::render::OFFSCREEN_FORMAT);
        let meshes = r.add_model(model).unwrap();
        let mut file = DisplayFile::new();
        meshes
            .instantiate(model, &mut file, "m", Affine3A::IDENTITY)
            .unwrap();
        r.camera_3d = Some(Camera3d::perspective(
            Vec3::new(0.0, 1.0, 30.0),
            Vec3::ZERO,
            0.5,
        ));
        let size = UVec2::new(320, 180);
        let target = Offscreen::new(&gpu, size);
        let hud = Camera2d::new(320.0, 180.0);
        group.bench_function(name, |b| {
            b.iter(|| {
                r.render(&file, &hud, target.view(), size);
                wait(&gpu);
            })
        });
    }
    group.bench_function("zoetrope_load_upload_20k_parts", |b| {
        b.iter_custom(|iters| {
            timed(iters, &|r| {
                let model = Model::load(&many).unwrap();
                r.add_model(&model).unwrap();
            })
        })
    });
    group.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

/// N cubes 1.6 apart on a square grid, turned by `angle`.
fn grid(n: usize, angle: f32) -> Vec<Affine3A> {
    let side = (n as f32).sqrt().ceil() as usize;
    (0..n)
        .map(|i| {
            let at = Vec3::new((i % side) as f32, 0.0, (i / side) as f32) * 1.6
                - Vec3::new(side as f32 - 1.0, 0.0, side as f32 - 1.0) * 0.8;
            Affine3A::from_translation(at) * Affine3A::from_rotation_y(angle)
        })
        .collect()
}

fn camera(n: usize) -> Camera3d {
    let reach = (n as f32).sqrt().ceil() * 1.6;
    Camera3d::perspective(
        Vec3::new(0.0, reach * 0.55, reach * 0.95),
        Vec3::ZERO,
        60f32.to_radians(),
    )
}

/// A renderer holding N cube segments and a sun; returns it, the file
/// and the cube segments' names.
fn cube_scene(gpu: &Gpu, n: usize) -> (Renderer, DisplayFile, Vec<String>) {
    let (mut r, file, names) = cubes_at(gpu, &grid(n, 0.0));
    r.camera_3d = Some(camera(n));
    (r, file, names)
}

/// A renderer holding a cube segment at each of `places` and a sun, no
/// camera yet.
fn cubes_at(gpu: &Gpu, places: &[Affine3A]) -> (Renderer, DisplayFile, Vec<String>) {
    let mut r = Renderer::new(gpu, zoetrope::render::OFFSCREEN_FORMAT);
    let paint = Material {
        base_color: zoetrope::glam::Vec4::new(0.8, 0.35, 0.2, 1.0),
        metallic: 0.0,
        roughness: 0.5,
        ..Material::default()
    };
    let model = Model::of_parts("cube", vec![MeshPart::cube(0.5)], paint);
    let meshes = r.add_model(&model).unwrap();
    let mut file = DisplayFile::new();
    let mut names = Vec::new();
    for (i, t) in places.iter().enumerate() {
        names.extend(
            meshes
                .instantiate(&model, &mut file, &format!("c{i}"), *t)
                .unwrap(),
        );
    }
    let sun = zoetrope::glam::Quat::from_rotation_arc(Vec3::NEG_Z, sun_dir());
    file.put(
        "sun",
        [Primitive::Light(Light::new(LightKind::Directional, 3.0))],
    );
    file.set_transform("sun", Affine3A::from_quat(sun)).unwrap();
    (r, file, names)
}

/// Turns the grid of cube segments `names` a step further, by name as a
/// game would.
fn turn(file: &mut DisplayFile, names: &[String], angle: &mut f32) {
    *angle += 0.02;
    for (name, t) in names.iter().zip(grid(names.len(), *angle)) {
        file.set_transform(name, t).unwrap();
    }
}

/// `turn`, through the segments' handles.
fn turn_ids(file: &mut DisplayFile, ids: &[zoetrope::SegmentId], angle: &mut f32) {
    *angle += 0.02;
    for (&id, t) in ids.iter().zip(grid(ids.len(), *angle)) {
        file.set_transform(id, t).unwrap();
    }
}

fn sun_dir() -> Vec3 {
    Vec3::new(-0.4, -1.0, -0.6).normalize()
}

fn meshes(c: &mut Criterion) {
    let gpu = Gpu::headless().expect("a graphics adapter (install mesa-vulkan-drivers)");
    let mut group = c.benchmark_group("meshes");
    group.sample_size(10);
    let part = MeshPart::cube(0.5);
    let cube: Vec<[f32; 6]> = part
        .positions
        .iter()
        .zip(&part.normals)
        .map(|(p, n)| [p.x, p.y, p.z, n.x, n.y, n.z])
        .collect();
    for n in [1_000usize, 10_000] {
        let (mut r, mut file, names) = cube_scene(&gpu, n);
        let target = Offscreen::new(&gpu, SIZE);
        let hud = Camera2d::new(SIZE.x as f32, SIZE.y as f32);
        let mut angle = 0.0f32;
        group.bench_function(BenchmarkId::new("engine", n), |b| {
            b.iter(|| {
                turn(&mut file, &names, &mut angle);
                r.render(&file, &hud, target.view(), SIZE);
                wait(&gpu);
            })
        });
        let ids: Vec<_> = names.iter().map(|n| file.id(n).unwrap()).collect();
        group.bench_function(BenchmarkId::new("engine_by_handle", n), |b| {
            b.iter(|| {
                turn_ids(&mut file, &ids, &mut angle);
                r.render(&file, &hud, target.view(), SIZE);
                wait(&gpu);
            })
        });
        // Without shadow maps, as the minimal renderer draws.
        #[cfg(feature = "shadows")]
        {
            r.shadows_3d.enabled = false;
            group.bench_function(BenchmarkId::new("engine_by_handle_unshadowed", n), |b| {
                b.iter(|| {
                    turn_ids(&mut file, &ids, &mut angle);
                    r.render(&file, &hud, target.view(), SIZE);
                    wait(&gpu);
                })
            });
        }
        let cam = camera(n);
        let minimal = minimal_mesh::MinimalMesh::new(
            &gpu.device,
            zoetrope::render::OFFSCREEN_FORMAT,
            SIZE,
            &cube,
            &part.indices,
            n,
            cam.clip_from_world(SIZE),
            cam.eye,
            sun_dir(),
            3.0,
        );
        group.bench_function(BenchmarkId::new("minimal", n), |b| {
            b.iter(|| {
                angle += 0.02;
                minimal.draw(&gpu.device, &gpu.queue, &grid(n, angle));
                wait(&gpu);
            })
        });
    }
    group.finish();
}

fn mesh_encode(c: &mut Criterion) {
    let gpu = Gpu::headless().expect("a graphics adapter (install mesa-vulkan-drivers)");
    let n = 10_000;
    let (mut r, file, _) = cube_scene(&gpu, n);
    let mut group = c.benchmark_group("mesh_encode");
    group.sample_size(20);
    group.throughput(Throughput::Elements(n as u64));
    group.bench_function(BenchmarkId::new("encode", n), |b| {
        b.iter(|| r.encode(&file).meshes().len())
    });
    // As a game moves them: every cube's transform set by name, then
    // the file encoded (each segment changed is encoded anew).
    let (mut moving, mut file_moving, names) = cube_scene(&gpu, n);
    let mut angle = 0.0f32;
    group.bench_function(BenchmarkId::new("moved_encode", n), |b| {
        b.iter(|| {
            turn(&mut file_moving, &names, &mut angle);
            moving.encode(&file_moving).meshes().len()
        })
    });
    let ids: Vec<_> = names.iter().map(|n| file_moving.id(n).unwrap()).collect();
    group.bench_function(BenchmarkId::new("moved_encode_by_handle", n), |b| {
        b.iter(|| {
            turn_ids(&mut file_moving, &ids, &mut angle);
            moving.encode(&file_moving).meshes().len()
        })
    });
    let tiny = Offscreen::new(&gpu, UVec2::ONE);
    let hud = Camera2d::new(1.0, 1.0);
    group.bench_function(BenchmarkId::new("frame_1x1", n), |b| {
        b.iter(|| {
            r.render(&file, &hud, tiny.view(), UVec2::ONE);
            wait(&gpu);
        })
    });
    group.finish();
}

/// The camera of the `frustum` group: above the middle of the grid,
/// looking down on about the 1,000-cube grid's area.
fn from_above() -> Camera3d {
    Camera3d::perspective(Vec3::new(0.0, 40.0, 12.0), Vec3::ZERO, 60f32.to_radians())
}

fn frustum(c: &mut Criterion) {
    let gpu = Gpu::headless().expect("a graphics adapter (install mesa-vulkan-drivers)");
    let mut group = c.benchmark_group("frustum");
    group.sample_size(10);
    let target = Offscreen::new(&gpu, SIZE);
    let hud = Camera2d::new(SIZE.x as f32, SIZE.y as f32);
    let n = 100_000;
    let (mut big, mut file, names) = cube_scene(&gpu, n);
    big.camera_3d = Some(from_above());
    // The cubes the big frame draws (in view, or shadowing into it),
    // alone: the same picture with nothing to leave out.
    let drawn: Vec<Affine3A> = big
        .encode_for(&file, &hud, SIZE)
        .meshes()
        .iter()
        .map(|m| m.world)
        .collect();
    let (mut alone, alone_file, _) = cubes_at(&gpu, &drawn);
    alone.camera_3d = Some(from_above());
    eprintln!("frustum: {n} cubes, {} drawn", drawn.len());
    group.bench_function(BenchmarkId::new("frame_alone", drawn.len()), |b| {
        b.iter(|| {
            alone.render(&alone_file, &hud, target.view(), SIZE);
            wait(&gpu);
        })
    });
    group.bench_function(BenchmarkId::new("frame", n), |b| {
        b.iter(|| {
            big.render(&file, &hud, target.view(), SIZE);
            wait(&gpu);
        })
    });
    big.view_culling = false;
    group.bench_function(BenchmarkId::new("frame_unculled", n), |b| {
        b.iter(|| {
            big.render(&file, &hud, target.view(), SIZE);
            wait(&gpu);
        })
    });
    // From the eye to the cube nearest the middle (the middle of an even
    // grid is a gap).
    let middle = grid(n, 0.0)
        .iter()
        .map(|t| Vec3::from(t.translation))
        .min_by(|a, b| a.length().total_cmp(&b.length()))
        .unwrap();
    let o = from_above().eye;
    let d = (middle - o).normalize();
    assert!(file.pick_ray(o, d, big.meshes()).is_some());
    group.bench_function(BenchmarkId::new("pick_ray", n), |b| {
        b.iter(|| file.pick_ray(o, d, big.meshes()).map(|h| h.1))
    });
    if let Some(Primitive::Mesh { mesh, .. }) = file.primitives(&names[0]).unwrap().first() {
        let mesh = *mesh;
        file.forget_mesh_bounds(mesh);
    }
    group.bench_function(BenchmarkId::new("pick_ray_unindexed", n), |b| {
        b.iter(|| file.pick_ray(o, d, big.meshes()).map(|h| h.1))
    });
    group.finish();
}

/// A strip of `n` vertices (two columns) rising up a chain of `joints`
/// joints a unit apart, each vertex bound to the two joints nearest it;
/// the mesh on its own node. Returns the model.
fn skinned_strip(n: usize, joints: usize) -> Model {
    use zoetrope::glam::Vec4;
    use zoetrope::mesh::Aabb;
    use zoetrope::model::{Mesh, Node, Skin};
    let rows = n / 2;
    let mut part = MeshPart::default();
    for r in 0..rows {
        let y = r as f32 / rows as f32 * joints as f32;
        let j = (y.floor() as usize).min(joints - 1);
        let next = (j + 1).min(joints - 1);
        let f = y - j as f32;
        for x in [-0.5, 0.5] {
            part.positions.push(Vec3::new(x, y, 0.0));
            part.normals.push(Vec3::Z);
            part.joints.push([j as u16, next as u16, 0, 0]);
            part.weights.push(Vec4::new(1.0 - f, f, 0.0, 0.0));
        }
        if r + 1 < rows {
            let a = (2 * r) as u32;
            part.indices.extend([a, a + 1, a + 3, a, a + 3, a + 2]);
        }
    }
    part.bounds = Aabb::of(&part.positions);
    let node = |name: String, transform: Affine3A, children: Vec<usize>| Node {
        name,
        parent: None,
        children,
        transform,
        mesh: None,
        camera: None,
        light: None,
        skin: None,
        weights: None,
    };
    let mut nodes: Vec<Node> = (0..joints)
        .map(|i| {
            let up = if i == 0 { Vec3::ZERO } else { Vec3::Y };
            let children = if i + 1 < joints { vec![i + 1] } else { vec![] };
            Node {
                parent: i.checked_sub(1),
                ..node(format!("j{i}"), Affine3A::from_translation(up), children)
            }
        })
        .collect();
    let mut body = node("body".into(), Affine3A::IDENTITY, vec![]);
    (body.mesh, body.skin) = (Some(0), Some(0));
    nodes.push(body);
    Model {
        path: "strip".into(),
        meshes: vec![Mesh {
            name: "strip".into(),
            parts: vec![part],
            weights: Vec::new(),
        }],
        roots: vec![0, joints],
        skins: vec![Skin {
            name: "chain".into(),
            joints: (0..joints).collect(),
            inverse_binds: (0..joints)
                .map(|i| Affine3A::from_translation(Vec3::new(0.0, -(i as f32), 0.0)))
                .collect(),
        }],
        nodes,
        ..Model::default()
    }
}

fn skin(c: &mut Criterion) {
    let gpu = Gpu::headless().expect("a graphics adapter (install mesa-vulkan-drivers)");
    let mut group = c.benchmark_group("skin");
    group.sample_size(20);
    for n in [1_000usize, 10_000] {
        let model = skinned_strip(n, 32);
        let mut r = Renderer::new(&gpu, zoetrope::render::OFFSCREEN_FORMAT);
        let meshes = r.add_model(&model).unwrap();
        let mut file = DisplayFile::new();
        meshes
            .instantiate(&model, &mut file, "s", Affine3A::IDENTITY)
            .unwrap();
        group.throughput(Throughput::Elements(n as u64));
        let mut angle = 0.0f32;
        group.bench_function(BenchmarkId::new("pose", n), |b| {
            b.iter(|| {
                angle += 0.01;
                for i in 1..32 {
                    let t = Affine3A::from_translation(Vec3::Y) * Affine3A::from_rotation_z(angle);
                    file.set_transform(format!("s/j{i}"), t).unwrap();
                }
                r.pose_skins(&model, &meshes, &file, "s").unwrap();
                wait(&gpu);
            })
        });
        let part = &model.meshes[0].parts[0];
        group.bench_function(BenchmarkId::new("reshape", n), |b| {
            b.iter(|| {
                r.reshape_mesh(meshes.parts[0][0], part).unwrap();
                wait(&gpu);
            })
        });
    }
    group.finish();
}

/// 100 characters of 60 joints and 2,016 vertices each on a 10x10 grid,
/// each playing its clip from its own start, at 1280x720 with a sun:
/// drawn as bound (`unskinned`: the frame alone), and animated and posed
/// each frame on the GPU (`gpu`) and on the CPU (`cpu`: bent and
/// uploaded as before).
fn characters(c: &mut Criterion) {
    use zoetrope::model::{Animator, Play};
    let gpu = Gpu::headless().expect("a graphics adapter (install mesa-vulkan-drivers)");
    let mut group = c.benchmark_group("characters");
    group.sample_size(10);
    let model = skeleton::character(60);
    let target = Offscreen::new(&gpu, SIZE);
    let hud = Camera2d::new(SIZE.x as f32, SIZE.y as f32);
    for (name, deform) in [
        ("unskinned", None),
        ("gpu", Some(true)),
        ("cpu", Some(false)),
    ] {
        let mut r = Renderer::new(&gpu, zoetrope::render::OFFSCREEN_FORMAT);
        r.gpu_deform = deform.unwrap_or(true);
        let mut file = DisplayFile::new();
        let mut people = Vec::new();
        for i in 0..100 {
            let meshes = r.add_model(&model).unwrap();
            let at = Vec3::new(
                (i % 10) as f32 * 6.0 - 27.0,
                0.0,
                (i / 10) as f32 * 6.0 - 27.0,
            );
            let root = Affine3A::from_translation(at);
            let prefix = format!("c{i}");
            meshes
                .instantiate(&model, &mut file, &prefix, root)
                .unwrap();
            let mut a = Animator::new(&model, 60);
            a.play(0, Play::clip(0).from(i as f32 * 0.01), 0).unwrap();
            people.push((prefix, root, meshes, a));
        }
        let (l, t) = (Light::new(LightKind::Directional, 3.0), sun_dir());
        file.put("sun", [Primitive::Light(l)]);
        let sun = zoetrope::glam::Quat::from_rotation_arc(Vec3::NEG_Z, t);
        file.set_transform("sun", Affine3A::from_quat(sun)).unwrap();
        r.camera_3d = Some(Camera3d::perspective(
            Vec3::new(0.0, 45.0, 75.0),
            Vec3::new(0.0, 5.0, 0.0),
            50f32.to_radians(),
        ));
        group.bench_function(name, |b| {
            b.iter(|| {
                if deform.is_some() {
                    for (prefix, root, meshes, a) in &mut people {
                        a.tick(&model);
                        a.pose().apply(&model, &mut file, prefix, *root).unwrap();
                        r.pose_model(&model, meshes, &file, prefix, a.pose())
                            .unwrap();
                    }
                }
                r.render(&file, &hud, target.view(), SIZE);
                wait(&gpu);
            })
        });
    }
    group.finish();
}

criterion_group!(
    benches,
    load,
    meshes,
    mesh_encode,
    frustum,
    skin,
    characters
);
criterion_main!(benches);
