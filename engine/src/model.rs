//! glTF 2.0 models as plain data: meshes, materials, images, the node
//! tree, cameras, lights, animations and skins, read from `.gltf`
//! (embedded or beside its `.bin` and images) and `.glb` files.
//!
//! Loading touches no GPU, so it is tested and fuzzed on its own like the
//! other loaders; [`Renderer::add_model`](crate::Renderer::add_model)
//! uploads a model ([`Renderer::load_model`](crate::Renderer::load_model)
//! reads and uploads one, its meshes uploading while its images decode),
//! and [`ModelMeshes::instantiate`] turns its nodes into
//! segments of a [`DisplayFile`](crate::DisplayFile), one per node, so
//! visibility, highlighting, picking and scripts work on 3D parts exactly
//! as on 2D ones.
//!
//! Every size read from a file is bounded before anything is allocated:
//! files up to [`MAX_FILE_BYTES`], images up to [`MAX_IMAGE_SIDE`] texels
//! a side, every accessor must lie inside its buffer, and what a whole
//! model may ask to be read is capped ([`MAX_MODEL_VERTICES`],
//! [`MAX_MODEL_INDICES`], [`MAX_MODEL_TEXELS`]): a small file can name
//! far more than it holds. A malformed file
//! is a [`ModelError`] naming it and what is wrong.
//!
//! ```no_run
//! let model = zoetrope::model::Model::load("assets/box.gltf")?;
//! println!("{} meshes, {} nodes", model.meshes.len(), model.nodes.len());
//! # Ok::<(), zoetrope::model::ModelError>(())
//! ```

mod animation;
mod animator;
mod error;
mod geometry;
mod ik;
mod instance;
mod limits;
mod load;
mod material;
mod morph;
mod pose;
mod shapes;
mod skin;

use glam::{Affine3A, Vec2, Vec3, Vec4};

use crate::mesh::Aabb;
use crate::primitive::Light;
use crate::view::Projection;

pub use animation::{Animation, Channel, Interpolation, Keyed, Keys, Mark, MorphKeys, Property};
pub use animator::{
    Animator, Blend, BlendSpace, ClipEvent, Mask, Motion, Play, Repeat, RootMotion,
};
pub use error::ModelError;
pub use ik::{Reach, chain, look_at, two_bone};
pub use instance::ModelMeshes;
pub use limits::{Limit, Limits};
pub use material::{AlphaMode, Filter, Material, Sampler, TextureRef, UvTransform, Wrap};
pub use pose::{MAX_POSE_WEIGHTS, Pose};

pub(crate) use morph::morph_steps;
pub use skin::Skin;
pub(crate) use skin::posings;

/// The largest model file (`.gltf`, `.glb`, `.bin`) read: 512 MiB.
pub const MAX_FILE_BYTES: u64 = 512 << 20;
/// The longest image side accepted, in texels.
pub const MAX_IMAGE_SIDE: u32 = 8192;
/// The deepest node tree accepted (deeper is taken for a cycle).
pub const MAX_NODE_DEPTH: usize = 256;
/// The most vertices one model's meshes may read, morph targets included
/// (32 Mi: up to 2 GiB of vertex data). Counted before reading, since
/// a small file can describe far more than it holds: a sparse accessor
/// without a buffer view is zeros but for its few changes, and any
/// number of primitives may read the same accessor.
pub const MAX_MODEL_VERTICES: u64 = 1 << 25;
/// The most triangle indices one model's meshes may read (128 Mi).
pub const MAX_MODEL_INDICES: u64 = 1 << 27;
/// The most primitives one model's meshes may hold (1 Mi), counted from
/// the file's mesh list before any is read: each costs a part of its own
/// while it is read, however few vertices it has.
pub const MAX_MODEL_PRIMITIVES: usize = 1 << 20;
/// The most texels one model's images may decode to (512 Mi, 2 GiB of
/// RGBA: eight images of the largest side), summed from their headers
/// before any is decoded. Any number of images may name the same
/// bytes, and an image of one colour compresses a thousandfold.
pub const MAX_MODEL_TEXELS: u64 = 1 << 29;
/// The most animation keys one model may read, times and values counted
/// alike (8 Mi: a hundred bones keyed at 60 Hz for over twenty minutes).
/// Counted before reading, as any number of channels may read the same
/// accessor.
pub const MAX_ANIMATION_KEYS: u64 = 1 << 23;

/// What [`Model::load_with`] hands on before the images are decoded.
#[derive(Clone, Copy, Debug)]
pub struct MeshesRead<'a> {
    /// The model's meshes, as [`Model::meshes`] will hold them.
    pub meshes: &'a [Mesh],
    /// Its materials, as [`Model::materials`] will hold them.
    pub materials: &'a [Material],
    /// How many images [`Model::images`] will hold.
    pub images: usize,
}

/// A loaded model: everything a renderer needs, in CPU memory.
#[derive(Clone, Debug, Default)]
pub struct Model {
    /// The file it came from, for messages.
    pub path: String,
    /// Meshes, in the file's order.
    pub meshes: Vec<Mesh>,
    /// Materials, in the file's order. A part with no material uses
    /// [`Material::default`].
    pub materials: Vec<Material>,
    /// Decoded images, RGBA8.
    pub images: Vec<ModelImage>,
    /// Nodes, in the file's order.
    pub nodes: Vec<Node>,
    /// The nodes at the top of the scene shown (the default scene, else
    /// the first, else every node without a parent).
    pub roots: Vec<usize>,
    /// Cameras, in the file's order.
    pub cameras: Vec<Projection>,
    /// Lights (`KHR_lights_punctual`), in the file's order.
    pub lights: Vec<Light>,
    /// Animations of the nodes' translation, rotation and scale, in the
    /// file's order ([`Animation::apply`] poses an instance).
    pub animations: Vec<Animation>,
    /// Skins, in the file's order: the joints that bend the meshes of
    /// the nodes that name them
    /// ([`Renderer::pose_skins`](crate::Renderer::pose_skins)).
    pub skins: Vec<Skin>,
    /// Joint limits the file declares in its nodes' `extras`
    /// (`{"limit": "hinge axis 1 0 0 range -2.4 0"}`, a limits file's
    /// line without the joint's name: see [`Limits::parse`]), by node
    /// index: where [`Limits::new`] starts.
    pub limits: Vec<(usize, Limit)>,
}

/// A glTF mesh: parts that each have their own material.
#[derive(Clone, Debug, Default)]
pub struct Mesh {
    /// Its name, or `mesh{index}`.
    pub name: String,
    /// Its triangle lists.
    pub parts: Vec<MeshPart>,
    /// One weight a morph target, as the file sets them: where an
    /// [`Animator`] starts (empty without morph targets).
    pub weights: Vec<f32>,
}

/// A list of triangles with one material. Attributes are per vertex, all
/// as long as `positions`; `indices` holds three a triangle.
#[derive(Clone, Debug, Default)]
pub struct MeshPart {
    /// Positions, in the mesh's space (morph targets applied at their
    /// default weights).
    pub positions: Vec<Vec3>,
    /// Unit normals (flat ones generated when the file has none).
    pub normals: Vec<Vec3>,
    /// Tangents with handedness in `w` (generated when a normal map
    /// needs them and the file has none; else empty).
    pub tangents: Vec<Vec4>,
    /// Texture coordinates set 0 (empty when absent).
    pub uvs: Vec<Vec2>,
    /// Texture coordinates set 1 (empty when absent): what a texture
    /// whose [`tex_coord`](crate::model::TextureRef::tex_coord) is 1
    /// samples (set 0 where the part has none).
    pub uvs1: Vec<Vec2>,
    /// Vertex colours, linear RGBA (empty when absent).
    pub colors: Vec<Vec4>,
    /// The four joints that move each vertex (`JOINTS_0`), as indices
    /// into the [`Skin::joints`] of the node showing the part (empty when
    /// the part is not skinned; see [`MeshPart::skinned`]).
    pub joints: Vec<[u16; 4]>,
    /// How much each of those joints moves it (`WEIGHTS_0`); with
    /// [`weights1`](MeshPart::weights1) summing to 1 (made so on load;
    /// all zero leaves the vertex unbent).
    pub weights: Vec<Vec4>,
    /// Four more joints a vertex (`JOINTS_1`: eight in all), empty when
    /// the part has none.
    pub joints1: Vec<[u16; 4]>,
    /// How much those move it (`WEIGHTS_1`).
    pub weights1: Vec<Vec4>,
    /// Its morph targets: what each adds to the vertices at weight 1.
    pub targets: MorphTargets,
    /// Three vertex indices a triangle.
    pub indices: Vec<u32>,
    /// Index into [`Model::materials`], `None` for the default material.
    pub material: Option<usize>,
    /// Bounds of `positions`.
    pub bounds: Aabb,
}

/// A mesh part's morph targets, each a change to every vertex's position
/// (and normal and tangent, where the file gives them) at weight 1, held
/// target after target: target `t`'s change to vertex `v` is at
/// `t * vertices + v`. glTF's answer to the seed's polygon morphing
/// ([`anim::Morph`](crate::anim::Morph)): where that equalises two key
/// outlines and moves each vertex between them, a mesh carries its key
/// shapes as offsets of the same vertices, and any number of them blend
/// by weight at once.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MorphTargets {
    /// How many targets.
    pub count: usize,
    /// The position changes (empty when no target moves positions).
    pub positions: Vec<Vec3>,
    /// The normal changes (empty when none changes normals).
    pub normals: Vec<Vec3>,
    /// The tangent changes (empty when none changes tangents).
    pub tangents: Vec<Vec3>,
}

impl Model {
    /// A model of one mesh part on one node named `name`, in `material`
    /// (a [`Material`], or a [`Color`](crate::Color) for a plain one):
    /// a shape made in code ([`MeshPart::plane`], [`MeshPart::sphere`]...)
    /// ready for [`Renderer::place_model`](crate::Renderer::place_model).
    ///
    /// ```
    /// use zoetrope::Color;
    /// use zoetrope::model::{MeshPart, Model};
    ///
    /// let ground = Model::of_part("ground", MeshPart::plane(20.0, 20.0), Color::rgb(90, 150, 70));
    /// assert_eq!(ground.materials[0].metallic, 0.0);
    /// ```
    pub fn of_part(name: &str, part: MeshPart, material: impl Into<Material>) -> Model {
        Model::of_parts(name, vec![part], material.into())
    }

    /// A model of one mesh (the parts given, each with material `0`) on
    /// one node named `name`, with `material` as its only material.
    pub fn of_parts(name: &str, parts: Vec<MeshPart>, material: Material) -> Model {
        let parts = parts
            .into_iter()
            .map(|p| MeshPart {
                material: Some(0),
                ..p
            })
            .collect();
        Model {
            path: name.to_owned(),
            meshes: vec![Mesh {
                name: name.to_owned(),
                parts,
                weights: Vec::new(),
            }],
            materials: vec![material],
            nodes: vec![Node {
                name: name.to_owned(),
                parent: None,
                children: Vec::new(),
                transform: Affine3A::IDENTITY,
                mesh: Some(0),
                camera: None,
                light: None,
                skin: None,
                weights: None,
            }],
            roots: vec![0],
            ..Model::default()
        }
    }

    /// A model of bare nodes, a skeleton made in code (a procedural rig,
    /// a test): `joints` each named, under the parent given by its index
    /// in `joints` (`None` for a top node), at its place from that
    /// parent. A parent index that is not an earlier joint makes a top
    /// node, so the tree has no cycle.
    ///
    /// ```
    /// use zoetrope::glam::Vec3;
    /// use zoetrope::model::Model;
    ///
    /// let arm = Model::skeleton(&[
    ///     ("shoulder", None, Vec3::new(0.2, 1.4, 0.0)),
    ///     ("elbow", Some(0), Vec3::new(0.0, -0.3, 0.0)),
    ///     ("hand", Some(1), Vec3::new(0.0, -0.3, 0.0)),
    /// ]);
    /// assert_eq!(arm.nodes[1].children, [2]);
    /// assert_eq!(arm.roots, [0]);
    /// ```
    pub fn skeleton(joints: &[(&str, Option<usize>, Vec3)]) -> Model {
        let parent = |j: usize| joints[j].1.filter(|&p| p < j);
        let mut nodes: Vec<Node> = joints
            .iter()
            .enumerate()
            .map(|(j, (name, _, at))| Node {
                name: (*name).to_owned(),
                parent: parent(j),
                children: Vec::new(),
                transform: Affine3A::from_translation(*at),
                mesh: None,
                camera: None,
                light: None,
                skin: None,
                weights: None,
            })
            .collect();
        for j in 0..nodes.len() {
            if let Some(p) = parent(j) {
                nodes[p].children.push(j);
            }
        }
        Model {
            path: "skeleton".to_owned(),
            nodes,
            roots: (0..joints.len()).filter(|&j| parent(j).is_none()).collect(),
            ..Model::default()
        }
    }
}

/// A decoded image.
#[derive(Clone, Debug, Default)]
pub struct ModelImage {
    /// Width and height in texels.
    pub size: glam::UVec2,
    /// RGBA8 texels, rows top to bottom.
    pub rgba: Vec<u8>,
}

/// A node of the scene tree.
#[derive(Clone, Debug)]
pub struct Node {
    /// Its name, or `node{index}`; unique within the model (a repeated
    /// name gets `#index` appended), as segment names must be.
    pub name: String,
    /// Its parent's index.
    pub parent: Option<usize>,
    /// Its children's indices.
    pub children: Vec<usize>,
    /// Its transform relative to its parent.
    pub transform: Affine3A,
    /// The mesh it shows.
    pub mesh: Option<usize>,
    /// The camera it carries (looking down its −Z).
    pub camera: Option<usize>,
    /// The light it carries (shining down its −Z).
    pub light: Option<usize>,
    /// The skin that bends its mesh (an index into [`Model::skins`]).
    pub skin: Option<usize>,
    /// Its own morph weights for its mesh, one a target, where the file
    /// gives them (glTF's `node.weights`, which override the mesh's
    /// [`Mesh::weights`] for this node): where [`Pose::rest`] starts it.
    /// A mesh drawn without a pose ([`Renderer::pose_model`](crate::Renderer::pose_model))
    /// shows the mesh's own.
    pub weights: Option<Vec<f32>>,
}

impl Model {
    /// Reads a `.gltf` or `.glb` file and everything it refers to.
    pub fn load(path: impl AsRef<std::path::Path>) -> Result<Model, ModelError> {
        load::load(path.as_ref(), |_| ()).map(|(model, ())| model)
    }

    /// Reads a model as [`Model::load`] does, calling `meshes_read` with
    /// its meshes and materials on a second thread as soon as they are
    /// read, while the images still decode: a renderer uploads them in
    /// that time ([`Renderer::load_model`](crate::Renderer::load_model)).
    /// What it returns comes back with the model; when the load fails
    /// after it was called, it is dropped.
    pub fn load_with<R: Send>(
        path: impl AsRef<std::path::Path>,
        meshes_read: impl FnOnce(MeshesRead<'_>) -> R + Send,
    ) -> Result<(Model, R), ModelError> {
        load::load(path.as_ref(), meshes_read)
    }

    /// Reads a model from the bytes of a `.gltf` or `.glb` file; relative
    /// references are looked up under `dir` (`None`: only embedded data
    /// is allowed). `path` names it in errors.
    pub fn from_bytes(
        bytes: &[u8],
        path: &str,
        dir: Option<&std::path::Path>,
    ) -> Result<Model, ModelError> {
        load::from_bytes(bytes, path, dir, |_| ()).map(|(model, ())| model)
    }

    /// What [`Model::load_with`] hands on, for a model already loaded.
    pub(crate) fn meshes_read(&self) -> MeshesRead<'_> {
        MeshesRead {
            meshes: &self.meshes,
            materials: &self.materials,
            images: self.images.len(),
        }
    }

    /// Each node's transform from the model's space: its parents' composed
    /// with its own.
    pub fn world_transforms(&self) -> Vec<Affine3A> {
        let mut world = vec![Affine3A::IDENTITY; self.nodes.len()];
        let mut stack: Vec<(usize, Affine3A)> = self
            .roots
            .iter()
            .map(|&r| (r, Affine3A::IDENTITY))
            .collect();
        while let Some((i, parent)) = stack.pop() {
            let w = parent * self.nodes[i].transform;
            world[i] = w;
            stack.extend(self.nodes[i].children.iter().map(|&c| (c, w)));
        }
        world
    }

    /// The bounds of every mesh the scene shows, in the model's space.
    pub fn bounds(&self) -> Aabb {
        let world = self.world_transforms();
        let mut b = Aabb::EMPTY;
        for (node, w) in self.nodes.iter().zip(&world) {
            if let Some(m) = node.mesh.and_then(|m| self.meshes.get(m)) {
                for part in &m.parts {
                    b = b.union(part.bounds.transformed(w));
                }
            }
        }
        b
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{Quat, Vec3A};

    /// A carried box is the box round its eight corners carried (mirrored,
    /// sheared, scaled and turned), and an empty one stays empty.
    #[test]
    fn carried_box_holds_its_carried_corners() {
        let b = Aabb {
            min: Vec3::new(-1.0, 0.5, -2.0),
            max: Vec3::new(3.0, 1.5, 0.25),
        };
        let shear = Affine3A::from_cols(
            Vec3A::new(1.0, 0.3, 0.0),
            Vec3A::new(0.0, 1.0, 0.0),
            Vec3A::new(0.2, 0.0, 1.0),
            Vec3A::ZERO,
        );
        for t in [
            Affine3A::IDENTITY,
            Affine3A::from_scale_rotation_translation(
                Vec3::new(-2.0, 0.5, 3.0),
                Quat::from_euler(glam::EulerRot::XYZ, 0.3, -1.1, 2.0),
                Vec3::new(5.0, -7.0, 0.5),
            ),
            shear * Affine3A::from_rotation_y(0.7),
        ] {
            let corners: Vec<Vec3> = (0..8)
                .map(|i| {
                    t.transform_point3(Vec3::new(
                        if i & 1 == 0 { b.min.x } else { b.max.x },
                        if i & 2 == 0 { b.min.y } else { b.max.y },
                        if i & 4 == 0 { b.min.z } else { b.max.z },
                    ))
                })
                .collect();
            let want = Aabb::of(&corners);
            let got = b.transformed(&t);
            assert!(got.min.abs_diff_eq(want.min, 1e-5), "{got:?} {want:?}");
            assert!(got.max.abs_diff_eq(want.max, 1e-5), "{got:?} {want:?}");
        }
        assert!(
            Aabb::EMPTY
                .transformed(&Affine3A::from_scale(Vec3::splat(2.0)))
                .is_empty()
        );
    }

    /// Every triangle of the cube faces outwards (counter-clockwise seen
    /// from outside) and lies on the face its normals say.
    #[test]
    fn cube_faces_outwards() {
        let c = MeshPart::cube(0.5);
        assert_eq!((c.positions.len(), c.indices.len()), (24, 36));
        for t in c.indices.chunks_exact(3) {
            let [a, b, d] = [t[0], t[1], t[2]].map(|i| c.positions[i as usize]);
            let n = (b - a).cross(d - a).normalize();
            assert_eq!(n, c.normals[t[0] as usize]);
            assert!((a.dot(n) - 0.5).abs() < 1e-6);
        }
        assert_eq!(c.bounds.max, Vec3::splat(0.5));
    }
}
