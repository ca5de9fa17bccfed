//! A small `.glb` writer over `gltf-json`'s types: meshes of coloured
//! triangles (optionally skinned, with morph targets), nodes, skins and
//! key-framed clips, all in one binary buffer.

use gltf::json::{self, Index, validation::Checked::Valid, validation::USize64};
use zoetrope::glam::{Mat4, Quat, Vec3, Vec4};

/// The sine of `a`, worked in f64 and rounded once: the same bytes
/// whether the compiler folds it (release) or the library computes it
/// (debug), which f32's sine is not, so the committed files can be
/// checked against a rebuild.
pub fn sin(a: f32) -> f32 {
    f64::from(a).sin() as f32
}

/// The cosine of `a`, as [`sin`] is worked.
pub fn cos(a: f32) -> f32 {
    f64::from(a).cos() as f32
}

/// A turn of `angle` radians about unit `axis`, worked as [`sin`] is.
pub fn turn(axis: Vec3, angle: f32) -> Quat {
    let (s, c) = (f64::from(angle) * 0.5).sin_cos();
    let v = axis * s as f32;
    Quat::from_xyzw(v.x, v.y, v.z, c as f32)
}

/// Vertices and triangles of one primitive, built up shape by shape.
#[derive(Default)]
pub struct Shape {
    pub positions: Vec<Vec3>,
    pub normals: Vec<Vec3>,
    pub colors: Vec<Vec4>,
    /// The one joint each vertex follows (a skinned shape only).
    pub joints: Vec<u16>,
    pub indices: Vec<u32>,
    /// Per morph target, each vertex's displacement.
    pub targets: Vec<Vec<Vec3>>,
}

impl Shape {
    /// A box of half extents `half` about `center`, flat shaded, every
    /// vertex following `joint`.
    pub fn cuboid(&mut self, center: Vec3, half: Vec3, color: Vec4, joint: u16) -> usize {
        let first = self.positions.len();
        for axis in 0..3 {
            for sign in [-1.0f32, 1.0] {
                let n =
                    Vec3::from_array(std::array::from_fn(|i| if i == axis { sign } else { 0.0 }));
                let u = Vec3::from_array(std::array::from_fn(|i| {
                    if i == (axis + 1) % 3 { 1.0 } else { 0.0 }
                }));
                let v = n.cross(u);
                let base = self.positions.len() as u32;
                for (a, b) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                    self.positions.push(center + (n + u * a + v * b) * half);
                    self.normals.push(n);
                    self.colors.push(color);
                    self.joints.push(joint);
                }
                self.indices
                    .extend([base, base + 1, base + 2, base, base + 2, base + 3]);
            }
        }
        first
    }

    /// A faceted ball of `radius` about `center`: `rings` bands of
    /// `rings * 2` quads.
    pub fn ball(&mut self, center: Vec3, radius: Vec3, rings: u32, color: Vec4, joint: u16) {
        let seg = rings * 2;
        let point = |ring: u32, s: u32| {
            let phi = std::f32::consts::PI * ring as f32 / rings as f32;
            let theta = std::f32::consts::TAU * s as f32 / seg as f32;
            Vec3::new(sin(phi) * cos(theta), cos(phi), sin(phi) * sin(theta))
        };
        for ring in 0..rings {
            for s in 0..seg {
                let quad = [
                    point(ring, s),
                    point(ring, s + 1),
                    point(ring + 1, s + 1),
                    point(ring + 1, s),
                ];
                let n = ((quad[0] + quad[1] + quad[2] + quad[3]) * 0.25).normalize_or(Vec3::Y);
                let base = self.positions.len() as u32;
                for p in quad {
                    self.positions.push(center + p * radius);
                    self.normals.push(n);
                    self.colors.push(color);
                    self.joints.push(joint);
                }
                // Wound counter-clockwise seen from outside, so the
                // outside is the front face.
                self.indices
                    .extend([base, base + 1, base + 2, base, base + 2, base + 3]);
            }
        }
    }

    /// A triangular prism: a gable roof over `x` from `-half.x` to
    /// `half.x`, eaves at `half.z` either side, ridge `height` above.
    pub fn roof(&mut self, base: Vec3, half: Vec3, height: f32, color: Vec4) {
        let p = |x: f32, y: f32, z: f32| base + Vec3::new(x, y, z);
        let (x, z) = (half.x, half.z);
        let faces: [[Vec3; 4]; 2] = [
            [
                p(-x, 0.0, z),
                p(x, 0.0, z),
                p(x, height, 0.0),
                p(-x, height, 0.0),
            ],
            [
                p(x, 0.0, -z),
                p(-x, 0.0, -z),
                p(-x, height, 0.0),
                p(x, height, 0.0),
            ],
        ];
        for quad in faces {
            let n = (quad[1] - quad[0]).cross(quad[3] - quad[0]).normalize();
            let b = self.positions.len() as u32;
            for q in quad {
                self.positions.push(q);
                self.normals.push(n);
                self.colors.push(color);
                self.joints.push(0);
            }
            self.indices.extend([b, b + 1, b + 2, b, b + 2, b + 3]);
        }
        for (sx, tri) in [
            (-1.0f32, [p(-x, 0.0, -z), p(-x, 0.0, z), p(-x, height, 0.0)]),
            (1.0, [p(x, 0.0, z), p(x, 0.0, -z), p(x, height, 0.0)]),
        ] {
            let b = self.positions.len() as u32;
            for q in tri {
                self.positions.push(q);
                self.normals.push(Vec3::X * sx);
                self.colors.push(color);
                self.joints.push(0);
            }
            self.indices.extend([b, b + 1, b + 2]);
        }
    }
}

/// One key-framed channel: a node's translation, rotation or morph
/// weights at times in seconds, linear.
pub enum Keys {
    Translation(Vec<Vec3>),
    Rotation(Vec<Quat>),
    Weights(Vec<f32>),
}

/// A glTF document being built, and its one buffer.
pub struct Glb {
    root: json::Root,
    bin: Vec<u8>,
}

impl Glb {
    pub fn new() -> Glb {
        let mut root = json::Root::default();
        root.asset.generator = Some("orchard-assets (Zoetrope)".into());
        Glb {
            root,
            bin: Vec::new(),
        }
    }

    fn view(
        &mut self,
        bytes: &[u8],
        target: Option<json::buffer::Target>,
    ) -> Index<json::buffer::View> {
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
        let offset = self.bin.len();
        self.bin.extend_from_slice(bytes);
        self.root.push(json::buffer::View {
            buffer: Index::new(0),
            byte_length: USize64::from(bytes.len()),
            byte_offset: Some(USize64::from(offset)),
            byte_stride: None,
            extensions: None,
            extras: None,
            name: None,
            target: target.map(Valid),
        })
    }

    fn accessor(
        &mut self,
        bytes: &[u8],
        count: usize,
        component: json::accessor::ComponentType,
        kind: json::accessor::Type,
        bounds: Option<(json::Value, json::Value)>,
        target: Option<json::buffer::Target>,
    ) -> Index<json::Accessor> {
        let view = self.view(bytes, target);
        let (min, max) = bounds.unzip();
        self.root.push(json::Accessor {
            buffer_view: Some(view),
            byte_offset: None,
            count: USize64::from(count),
            component_type: Valid(json::accessor::GenericComponentType(component)),
            extensions: None,
            extras: None,
            type_: Valid(kind),
            min,
            max,
            name: None,
            normalized: false,
            sparse: None,
        })
    }

    fn floats(
        &mut self,
        data: &[f32],
        kind: json::accessor::Type,
        bounds: bool,
    ) -> Index<json::Accessor> {
        use json::accessor::Type;
        let width = match kind {
            Type::Scalar => 1,
            Type::Vec3 => 3,
            Type::Vec4 => 4,
            Type::Mat4 => 16,
            _ => 2,
        };
        let count = data.len() / width;
        let bounds = bounds.then(|| {
            let mut lo = vec![f32::INFINITY; width];
            let mut hi = vec![f32::NEG_INFINITY; width];
            for item in data.chunks(width) {
                for (i, &x) in item.iter().enumerate() {
                    lo[i] = lo[i].min(x);
                    hi[i] = hi[i].max(x);
                }
            }
            (json::Value::from(lo), json::Value::from(hi))
        });
        let bytes: Vec<u8> = data.iter().flat_map(|f| f.to_le_bytes()).collect();
        self.accessor(
            &bytes,
            count,
            json::accessor::ComponentType::F32,
            kind,
            bounds,
            None,
        )
    }

    fn vec3s(&mut self, v: &[Vec3], bounds: bool) -> Index<json::Accessor> {
        let flat: Vec<f32> = v.iter().flat_map(|p| p.to_array()).collect();
        self.floats(&flat, json::accessor::Type::Vec3, bounds)
    }

    /// A mesh of one primitive; skinned shapes carry JOINTS_0 and
    /// WEIGHTS_0 (each vertex wholly its one joint's).
    pub fn mesh(&mut self, name: &str, shape: &Shape, skinned: bool) -> Index<json::Mesh> {
        use json::mesh::Semantic;
        let mut attributes = std::collections::BTreeMap::new();
        let positions = self.vec3s(&shape.positions, true);
        attributes.insert(Valid(Semantic::Positions), positions);
        let normals = self.vec3s(&shape.normals, false);
        attributes.insert(Valid(Semantic::Normals), normals);
        let colors: Vec<f32> = shape.colors.iter().flat_map(|c| c.to_array()).collect();
        let colors = self.floats(&colors, json::accessor::Type::Vec4, false);
        attributes.insert(Valid(Semantic::Colors(0)), colors);
        if skinned {
            let joints: Vec<u8> = shape
                .joints
                .iter()
                .flat_map(|&j| [j, 0, 0, 0])
                .flat_map(u16::to_le_bytes)
                .collect();
            let joints = self.accessor(
                &joints,
                shape.joints.len(),
                json::accessor::ComponentType::U16,
                json::accessor::Type::Vec4,
                None,
                Some(json::buffer::Target::ArrayBuffer),
            );
            attributes.insert(Valid(Semantic::Joints(0)), joints);
            let weights: Vec<f32> = shape
                .joints
                .iter()
                .flat_map(|_| [1.0, 0.0, 0.0, 0.0])
                .collect();
            let weights = self.floats(&weights, json::accessor::Type::Vec4, false);
            attributes.insert(Valid(Semantic::Weights(0)), weights);
        }
        let bytes: Vec<u8> = shape.indices.iter().flat_map(|i| i.to_le_bytes()).collect();
        let indices = self.accessor(
            &bytes,
            shape.indices.len(),
            json::accessor::ComponentType::U32,
            json::accessor::Type::Scalar,
            None,
            Some(json::buffer::Target::ElementArrayBuffer),
        );
        let targets = (!shape.targets.is_empty()).then(|| {
            shape
                .targets
                .iter()
                .map(|t| json::mesh::MorphTarget {
                    positions: Some(self.vec3s(t, true)),
                    normals: None,
                    tangents: None,
                })
                .collect::<Vec<_>>()
        });
        let weights = targets.as_ref().map(|t| vec![0.0; t.len()]);
        let primitive = json::mesh::Primitive {
            attributes,
            extensions: None,
            extras: None,
            indices: Some(indices),
            material: None,
            mode: Valid(json::mesh::Mode::Triangles),
            targets,
        };
        self.root.push(json::Mesh {
            extensions: None,
            extras: None,
            name: Some(name.into()),
            primitives: vec![primitive],
            weights,
        })
    }

    /// A node at `translation` (no turn), with an optional mesh and the
    /// `extras` JSON given (joint limits).
    pub fn node(
        &mut self,
        name: &str,
        translation: Vec3,
        mesh: Option<Index<json::Mesh>>,
        extras: Option<&str>,
    ) -> Index<json::Node> {
        let extras = extras.and_then(|e| json::extras::RawValue::from_string(e.to_owned()).ok());
        self.root.push(json::Node {
            camera: None,
            children: None,
            extensions: None,
            extras,
            matrix: None,
            mesh,
            name: Some(name.into()),
            rotation: None,
            scale: None,
            translation: (translation != Vec3::ZERO).then(|| translation.to_array()),
            skin: None,
            weights: None,
        })
    }

    /// Makes `child` a child of `parent`.
    pub fn adopt(&mut self, parent: Index<json::Node>, child: Index<json::Node>) {
        let node = &mut self.root.nodes[parent.value()];
        node.children.get_or_insert_with(Vec::new).push(child);
    }

    /// A skin over `joints` (in their rest places `world`), worn by the
    /// mesh node `wearer`.
    pub fn skin(
        &mut self,
        wearer: Index<json::Node>,
        joints: &[Index<json::Node>],
        world: &[Vec3],
    ) {
        let inverse: Vec<f32> = world
            .iter()
            .flat_map(|p| Mat4::from_translation(-*p).to_cols_array())
            .collect();
        let ibm = self.floats(&inverse, json::accessor::Type::Mat4, false);
        let skin = self.root.push(json::Skin {
            extensions: None,
            extras: None,
            inverse_bind_matrices: Some(ibm),
            joints: joints.to_vec(),
            name: None,
            skeleton: joints.first().copied(),
        });
        self.root.nodes[wearer.value()].skin = Some(skin);
    }

    /// A clip named `name`: each channel's keys at `times` seconds.
    pub fn clip(&mut self, name: &str, times: &[f32], channels: Vec<(Index<json::Node>, Keys)>) {
        use json::animation::{Channel, Property, Sampler, Target};
        let input = self.floats(times, json::accessor::Type::Scalar, true);
        let mut samplers = Vec::new();
        let mut out = Vec::new();
        for (node, keys) in channels {
            let (output, path) = match &keys {
                Keys::Translation(v) => (self.vec3s(v, false), Property::Translation),
                Keys::Rotation(q) => {
                    let flat: Vec<f32> = q.iter().flat_map(|q| q.to_array()).collect();
                    (
                        self.floats(&flat, json::accessor::Type::Vec4, false),
                        Property::Rotation,
                    )
                }
                Keys::Weights(w) => (
                    self.floats(w, json::accessor::Type::Scalar, false),
                    Property::MorphTargetWeights,
                ),
            };
            samplers.push(Sampler {
                extensions: None,
                extras: None,
                input,
                interpolation: Valid(json::animation::Interpolation::Linear),
                output,
            });
            out.push(Channel {
                sampler: Index::new(samplers.len() as u32 - 1),
                target: Target {
                    extensions: None,
                    extras: None,
                    node,
                    path: Valid(path),
                },
                extensions: None,
                extras: None,
            });
        }
        self.root.push(json::Animation {
            extensions: None,
            extras: None,
            channels: out,
            name: Some(name.into()),
            samplers,
        });
    }

    /// The `.glb` bytes, `tops` the scene's top nodes.
    pub fn finish(
        mut self,
        tops: &[Index<json::Node>],
    ) -> Result<Vec<u8>, Box<dyn std::error::Error>> {
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
        self.root.push(json::Buffer {
            byte_length: USize64::from(self.bin.len()),
            extensions: None,
            extras: None,
            name: None,
            uri: None,
        });
        let scene = self.root.push(json::Scene {
            extensions: None,
            extras: None,
            name: None,
            nodes: tops.to_vec(),
        });
        self.root.scene = Some(scene);
        let mut text = json::serialize::to_vec(&self.root)?;
        while !text.len().is_multiple_of(4) {
            text.push(b' ');
        }
        let glb = gltf::binary::Glb {
            header: gltf::binary::Header {
                magic: *b"glTF",
                version: 2,
                length: (12 + 8 + text.len() + 8 + self.bin.len()) as u32,
            },
            json: std::borrow::Cow::Owned(text),
            bin: Some(std::borrow::Cow::Owned(self.bin)),
        };
        Ok(glb.to_vec()?)
    }
}
