//! A model's pose: every node's translation, rotation and scale, and the
//! morph weights of the mesh it shows, as clips and blends leave them.
//!
//! A pose is plain data, one entry a node, so an
//! [`Animator`](super::Animator) samples and blends clips into it without
//! a display file, and the world transforms come from it in one pass down
//! the tree (each node's from its parent's, no lookups by name).

use glam::{Affine3A, Quat, Vec3};

use super::Model;
use crate::segment::{DisplayFile, SegmentError, SegmentId};

/// The most morph weights a model's nodes may hold together (16 Mi):
/// a mesh may declare a million targets in a few megabytes of JSON, and
/// every node showing it holds a weight for each. Checked at load.
pub const MAX_POSE_WEIGHTS: usize = 1 << 24;

/// Every node's local translation, rotation and scale, and the morph
/// weights of the mesh it shows, by node index.
///
/// ```
/// use zoetrope::glam::{Quat, Vec3};
/// use zoetrope::model::{Material, MeshPart, Model, Pose};
///
/// let model = Model::of_parts("box", vec![MeshPart::cube(0.5)], Material::default());
/// let mut pose = Pose::rest(&model);
/// pose.set_translation(0, Vec3::new(0.0, 2.0, 0.0));
/// pose.set_rotation(0, Quat::from_rotation_y(1.0));
/// let world = pose.world(&model);
/// assert_eq!(world[0].translation, Vec3::new(0.0, 2.0, 0.0).into());
/// ```
#[derive(Debug, PartialEq)]
pub struct Pose {
    /// Per node, its translation from its parent.
    pub translations: Vec<Vec3>,
    /// Per node, its rotation.
    pub rotations: Vec<Quat>,
    /// Per node, its scale.
    pub scales: Vec<Vec3>,
    /// Every node's morph weights end to end; [`Pose::weights`] gives
    /// one node's.
    pub(super) weights: Vec<f32>,
    /// Where each node's weights start in `weights`, and (last) where
    /// the last node's end: one more than the nodes.
    pub(super) starts: Vec<usize>,
    /// Per node, whether anything set its transform: an unmoved node
    /// keeps the file's matrix, which a translation, rotation and scale
    /// cannot always say (a shear).
    moved: Vec<bool>,
    /// The scene's nodes, each after its parent, with its parent: the
    /// order world transforms are composed in.
    order: Vec<(usize, Option<usize>)>,
}

impl Clone for Pose {
    fn clone(&self) -> Self {
        Pose {
            translations: self.translations.clone(),
            rotations: self.rotations.clone(),
            scales: self.scales.clone(),
            weights: self.weights.clone(),
            starts: self.starts.clone(),
            moved: self.moved.clone(),
            order: self.order.clone(),
        }
    }

    // Field by field, into the room already held: an animator resets
    // its pose from the rest pose every tick, and a derived `clone_from`
    // would allocate all seven lists anew each time.
    fn clone_from(&mut self, from: &Self) {
        self.translations.clone_from(&from.translations);
        self.rotations.clone_from(&from.rotations);
        self.scales.clone_from(&from.scales);
        self.weights.clone_from(&from.weights);
        self.starts.clone_from(&from.starts);
        self.moved.clone_from(&from.moved);
        self.order.clone_from(&from.order);
    }
}

impl Pose {
    /// `model` as its file stands: each node's transform, each mesh's
    /// morph weights.
    pub fn rest(model: &Model) -> Pose {
        let n = model.nodes.len();
        let mut pose = Pose {
            translations: Vec::with_capacity(n),
            rotations: Vec::with_capacity(n),
            scales: Vec::with_capacity(n),
            weights: Vec::new(),
            starts: Vec::with_capacity(n + 1),
            moved: vec![false; n],
            order: Vec::with_capacity(n),
        };
        // Down from the top nodes; a tree read from a file has no cycle,
        // the bound guards one built in code.
        let mut stack: Vec<usize> = model.roots.iter().rev().copied().collect();
        while let Some(i) = stack.pop() {
            let Some(node) = model.nodes.get(i) else {
                continue;
            };
            if pose.order.len() == n {
                break;
            }
            pose.order.push((i, node.parent));
            stack.extend(node.children.iter().rev());
        }
        for node in &model.nodes {
            let (s, r, t) = node.transform.to_scale_rotation_translation();
            pose.translations.push(t);
            pose.rotations.push(r);
            pose.scales.push(s);
            pose.starts.push(pose.weights.len());
            // At most MAX_POSE_WEIGHTS in all: checked at load, and a
            // model built in code holds what it was given.
            if let Some(mesh) = node.mesh.and_then(|m| model.meshes.get(m)) {
                // The node's own weights where it has as many as the mesh
                // has targets (a file's are checked at load).
                match &node.weights {
                    Some(w) if w.len() == mesh.weights.len() => pose.weights.extend_from_slice(w),
                    _ => pose.weights.extend_from_slice(&mesh.weights),
                }
            }
        }
        pose.starts.push(pose.weights.len());
        pose
    }

    /// How many nodes it holds.
    pub fn len(&self) -> usize {
        self.translations.len()
    }

    /// Whether it holds no node.
    pub fn is_empty(&self) -> bool {
        self.translations.is_empty()
    }

    /// Sets node `node`'s translation (nothing for a node it lacks).
    pub fn set_translation(&mut self, node: usize, t: Vec3) {
        if let Some(v) = self.translations.get_mut(node) {
            *v = t;
            self.moved[node] = true;
        }
    }

    /// Sets node `node`'s rotation (nothing for a node it lacks).
    pub fn set_rotation(&mut self, node: usize, r: Quat) {
        if let Some(v) = self.rotations.get_mut(node) {
            *v = r;
            self.moved[node] = true;
        }
    }

    /// Sets node `node`'s scale (nothing for a node it lacks).
    pub fn set_scale(&mut self, node: usize, s: Vec3) {
        if let Some(v) = self.scales.get_mut(node) {
            *v = s;
            self.moved[node] = true;
        }
    }

    /// Node `node`'s morph weights, one a target of its mesh (empty for
    /// a node without morph targets, or one it lacks).
    pub fn weights(&self, node: usize) -> &[f32] {
        self.weight_range(node)
            .and_then(|r| self.weights.get(r))
            .unwrap_or(&[])
    }

    /// Node `node`'s morph weights to change; `None` for a node it lacks.
    pub fn weights_mut(&mut self, node: usize) -> Option<&mut [f32]> {
        let r = self.weight_range(node)?;
        self.weights.get_mut(r)
    }

    /// Every node's morph weights, end to end in node order.
    pub fn all_weights(&self) -> &[f32] {
        &self.weights
    }

    pub(super) fn weight_range(&self, node: usize) -> Option<std::ops::Range<usize>> {
        Some(*self.starts.get(node)?..*self.starts.get(node + 1)?)
    }

    /// Whether anything set node `node`'s transform since it was made
    /// at rest.
    pub fn is_moved(&self, node: usize) -> bool {
        self.moved.get(node).copied().unwrap_or(false)
    }

    /// Node `node`'s transform and weights set to `from`'s (a pose of
    /// the same model), its moved mark left as it is.
    pub(super) fn copy_node(&mut self, from: &Pose, node: usize) {
        let (Some(t), Some(r), Some(s)) = (
            from.translations.get(node),
            from.rotations.get(node),
            from.scales.get(node),
        ) else {
            return;
        };
        if let (Some(dt), Some(dr), Some(ds)) = (
            self.translations.get_mut(node),
            self.rotations.get_mut(node),
            self.scales.get_mut(node),
        ) {
            (*dt, *dr, *ds) = (*t, *r, *s);
        }
        if let (Some(src), Some(dst)) = (
            from.weight_range(node).and_then(|r| from.weights.get(r)),
            self.weight_range(node),
        ) && let Some(dst) = self.weights.get_mut(dst)
            && dst.len() == src.len()
        {
            dst.copy_from_slice(src);
        }
    }

    /// Marks node `node` as moved (its transform set in place).
    pub(super) fn touch(&mut self, node: usize) {
        if let Some(m) = self.moved.get_mut(node) {
            *m = true;
        }
    }

    /// Node `node`'s transform from its parent: its translation,
    /// rotation and scale once moved, the file's matrix before.
    pub fn local(&self, model: &Model, node: usize) -> Affine3A {
        match (self.is_moved(node), model.nodes.get(node)) {
            (false, Some(n)) => n.transform,
            _ => Affine3A::from_scale_rotation_translation(
                self.scales.get(node).copied().unwrap_or(Vec3::ONE),
                self.rotations.get(node).copied().unwrap_or(Quat::IDENTITY),
                self.translations.get(node).copied().unwrap_or(Vec3::ZERO),
            ),
        }
    }

    /// Each node's transform from the model's space: composed once from
    /// its parent's, down from the scene's top nodes. Nodes outside the
    /// scene are left at identity.
    pub fn world(&self, model: &Model) -> Vec<Affine3A> {
        let mut out = Vec::new();
        self.world_into(model, Affine3A::IDENTITY, &mut out);
        out
    }

    /// [`world`](Self::world) into `out` (reused, so a game posing every
    /// tick allocates nothing), with the top nodes placed by `root`.
    pub fn world_into(&self, model: &Model, root: Affine3A, out: &mut Vec<Affine3A>) {
        out.clear();
        out.resize(model.nodes.len(), Affine3A::IDENTITY);
        for &(i, parent) in &self.order {
            let parent = parent.and_then(|p| out.get(p)).copied().unwrap_or(root);
            let local = match (self.moved.get(i), model.nodes.get(i)) {
                (Some(false), Some(n)) => n.transform,
                _ => match (
                    self.scales.get(i),
                    self.rotations.get(i),
                    self.translations.get(i),
                ) {
                    (Some(&s), Some(&r), Some(&t)) => {
                        Affine3A::from_scale_rotation_translation(s, r, t)
                    }
                    _ => Affine3A::IDENTITY,
                },
            };
            if let Some(w) = out.get_mut(i) {
                *w = parent * local;
            }
        }
    }

    /// Sets the segments of the instance of `model` named `prefix` (made
    /// by [`ModelMeshes::instantiate`](super::ModelMeshes::instantiate)
    /// with the same `root`) to this pose: each node's segment gets its
    /// local transform (its parent's segment carries the rest), a top
    /// node's after `root`, and a node nothing moved the file's, so one a
    /// clip let go of goes back. A segment already so is left alone, so
    /// what did not move is not drawn anew. Nodes without a segment are
    /// passed over.
    pub fn apply(
        &self,
        model: &Model,
        file: &mut DisplayFile,
        prefix: &str,
        root: Affine3A,
    ) -> Result<(), SegmentError> {
        self.apply_nodes(model, file, prefix, root, false)
    }

    /// [`apply`](Self::apply) through the handles of the instance's node
    /// segments, by node index (what
    /// [`ModelMeshes::node_ids`](super::ModelMeshes::node_ids) returns):
    /// no segment names built or hashed, for characters posed every tick.
    /// A stale handle is an error; a node without one is passed over.
    pub fn apply_ids(
        &self,
        model: &Model,
        file: &mut DisplayFile,
        ids: &[Option<SegmentId>],
        root: Affine3A,
    ) -> Result<(), SegmentError> {
        self.apply_with(model, file, root, false, |i, _| {
            ids.get(i).copied().flatten()
        })
    }

    /// [`apply`](Self::apply), to the moved nodes alone where
    /// `only_moved` (what [`Animation::apply`](super::Animation::apply)
    /// promises: the nodes its channels do not move are the game's).
    pub(super) fn apply_nodes(
        &self,
        model: &Model,
        file: &mut DisplayFile,
        prefix: &str,
        root: Affine3A,
        only_moved: bool,
    ) -> Result<(), SegmentError> {
        let mut name = String::new();
        self.apply_with(model, file, root, only_moved, |i, file| {
            name.clear();
            name.push_str(prefix);
            name.push('/');
            name.push_str(&model.nodes[i].name);
            file.id(&name)
        })
    }

    /// Sets each node's segment, which `segment_of` finds by node index.
    fn apply_with(
        &self,
        model: &Model,
        file: &mut DisplayFile,
        root: Affine3A,
        only_moved: bool,
        mut segment_of: impl FnMut(usize, &DisplayFile) -> Option<SegmentId>,
    ) -> Result<(), SegmentError> {
        for (i, node) in model.nodes.iter().enumerate() {
            if only_moved && !self.is_moved(i) {
                continue;
            }
            let Some(id) = segment_of(i, file) else {
                continue;
            };
            let Some(attributes) = file.attributes(id) else {
                return Err(SegmentError::Stale(id));
            };
            let local = self.local(model, i);
            let t = match node.parent {
                Some(_) => local,
                None => root * local,
            };
            if attributes.transform != t {
                file.set_transform(id, t)?;
            }
        }
        Ok(())
    }
}

/// Checks that the morph weights of every node together stay under
/// [`MAX_POSE_WEIGHTS`], counted without allocating them.
pub(super) fn check_weights(model: &Model) -> Result<(), String> {
    let mut total = 0usize;
    for node in &model.nodes {
        let targets = node
            .mesh
            .and_then(|m| model.meshes.get(m))
            .map_or(0, |m| m.weights.len());
        total = total.saturating_add(targets);
        if total > MAX_POSE_WEIGHTS {
            return Err(format!(
                "its nodes hold more than {MAX_POSE_WEIGHTS} morph weights"
            ));
        }
    }
    Ok(())
}
