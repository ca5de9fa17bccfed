//! Skins (glTF skinning): the joints that bend a mesh, their inverse
//! bind matrices, and mesh parts posed by them on the CPU.
//!
//! A skin's joints are nodes, so once instantiated they are segments
//! like any other: an [`Animation`](super::Animation) (or a script) moves
//! them, and [`Renderer::pose_skins`](crate::Renderer::pose_skins) bends
//! the meshes to follow. Posing on the CPU keeps the mesh pass one kind
//! of draw; a small game's characters have a few thousand vertices.

use glam::{Affine3A, Mat4, Vec3, Vec4};
use gltf::accessor::{DataType, Dimensions};

use super::{Aabb, MeshPart, Model, ModelError, geometry};
use crate::segment::DisplayFile;

/// A glTF skin.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Skin {
    /// Its name, or `skin{index}`.
    pub name: String,
    /// The joints' nodes (indices into [`Model::nodes`]); a vertex's
    /// [`MeshPart::joints`] index this list.
    pub joints: Vec<usize>,
    /// Per joint, from the mesh's space into the joint's at the bind pose
    /// (identity where the file gives none).
    pub inverse_binds: Vec<Affine3A>,
}

impl Skin {
    /// The matrices that carry a vertex of a mesh this skin binds into
    /// the space of the node showing it, whose world transform is
    /// `mesh_world`, given each joint node's world transform (`None`
    /// leaves what that joint moves unbent, as the file gives it). One
    /// matrix a joint (fewer where `inverse_binds` is short). glTF
    /// ignores the showing
    /// node's own transform for a skinned mesh: the joints place it, and
    /// this undoes the transform the node's segment is drawn with.
    pub fn joint_matrices(
        &self,
        mesh_world: Affine3A,
        joint_world: impl Fn(usize) -> Option<Affine3A>,
    ) -> Vec<Affine3A> {
        // A node scaled to nothing draws nothing: any matrices will do.
        let to_mesh = Some(mesh_world.inverse())
            .filter(|m| m.is_finite())
            .unwrap_or(Affine3A::IDENTITY);
        self.joints
            .iter()
            .zip(&self.inverse_binds)
            .map(|(&node, bind)| match joint_world(node) {
                Some(world) => to_mesh * world * *bind,
                None => to_mesh * mesh_world,
            })
            .collect()
    }
}

impl MeshPart {
    /// This part bent by its joints: each vertex moved by the weighted sum
    /// of the `matrices` its [`joints`](MeshPart::joints) name (from
    /// [`Skin::joint_matrices`]), its normal and tangent turned alike,
    /// and the bounds made anew. A vertex with no weight, or naming a
    /// joint past `matrices`, and a part without joints stay as they are.
    pub fn skinned(&self, matrices: &[Affine3A]) -> MeshPart {
        let mut out = self.clone();
        if self.joints.len() != self.positions.len() || self.weights.len() != self.positions.len() {
            return out;
        }
        let eight = self.joints1.len() == self.positions.len()
            && self.weights1.len() == self.positions.len();
        for (i, (joints, weights)) in self.joints.iter().zip(&self.weights).enumerate() {
            let more = eight.then(|| (&self.joints1[i], self.weights1[i]));
            let Some(m) = blend(matrices, joints, *weights, more) else {
                continue;
            };
            let p = m.transform_point3(self.positions[i]);
            if !p.is_finite() {
                continue;
            }
            out.positions[i] = p;
            if let Some(n) = self.normals.get(i) {
                // Joints in a skin turn and scale evenly in practice; an
                // uneven scale bends normals a little, not enough to
                // warrant the inverse transpose per vertex.
                out.normals[i] = m.transform_vector3(*n).try_normalize().unwrap_or(*n);
            }
            if let Some(t) = self.tangents.get(i) {
                let turned = m.transform_vector3(t.truncate()).try_normalize();
                out.tangents[i] = turned.map_or(*t, |v| v.extend(t.w));
            }
        }
        out.bounds = Aabb::of(&out.positions);
        out
    }
}

/// The weighted sum of a vertex's joint matrices (its first four joints,
/// and `more` where it has eight); `None` where its weights are nothing
/// or a weighted joint is past `matrices`.
fn blend(
    matrices: &[Affine3A],
    joints: &[u16; 4],
    weights: Vec4,
    more: Option<(&[u16; 4], Vec4)>,
) -> Option<Affine3A> {
    let mut sum = Mat4::ZERO;
    let mut total = 0.0;
    let second = more.map(|(j, w)| j.iter().zip(w.to_array()));
    for (&j, w) in joints
        .iter()
        .zip(weights.to_array())
        .chain(second.into_iter().flatten())
    {
        if w == 0.0 {
            continue;
        }
        sum += Mat4::from(*matrices.get(usize::from(j))?) * w;
        total += w;
    }
    (total > 0.0).then(|| Affine3A::from_mat4(sum * total.recip()))
}

/// A segment's transform composed with its ancestors' as frames draw
/// them `alpha` of the way through the tick (hidden or not), `None` when
/// there is no such segment.
fn world_of(file: &DisplayFile, name: &str, alpha: f32) -> Option<Affine3A> {
    let mut row = file.row(name)?;
    let mut world = file.drawn_transform(name, alpha)?;
    // Parents form no cycle; the bound only guards that.
    for _ in 0..file.len() {
        let Some(parent) = row.parent else {
            return Some(world);
        };
        row = file.row(parent)?;
        world = file.drawn_transform(parent, alpha)? * world;
    }
    Some(world)
}

/// Every node's segment's transform composed with its ancestors' as
/// frames draw them `alpha` of the way through the tick (an interpolated
/// joint between where the tick found it and where it is; hidden or
/// not), by node index; `None` where the
/// segment is gone. Each is composed once from its parent's: a segment
/// still under its node's parent's costs one lookup, and only the top
/// nodes (and any the game moved elsewhere) walk their chain.
fn node_worlds(
    model: &Model,
    file: &DisplayFile,
    prefix: &str,
    alpha: f32,
) -> Vec<Option<Affine3A>> {
    let names: Vec<String> = model
        .nodes
        .iter()
        .map(|n| format!("{prefix}/{}", n.name))
        .collect();
    let mut world: Vec<Option<Affine3A>> = vec![None; model.nodes.len()];
    let mut stack: Vec<usize> = model.roots.clone();
    // A tree read from a file has no cycle; the bound guards one built
    // in code.
    let mut left = model.nodes.len();
    while let Some(i) = stack.pop() {
        let (Some(node), Some(name)) = (model.nodes.get(i), names.get(i)) else {
            continue;
        };
        if left == 0 {
            break;
        }
        left -= 1;
        stack.extend(&node.children);
        let Some(row) = file.row(name) else {
            continue;
        };
        let under_parent = node.parent.and_then(|p| {
            let parent = world.get(p).copied().flatten()?;
            (row.parent == Some(names[p].as_str())).then_some(parent)
        });
        world[i] = match (under_parent, file.drawn_transform(name, alpha)) {
            (Some(parent), Some(own)) => Some(parent * own),
            _ => world_of(file, name, alpha),
        };
    }
    world
}

/// How one mesh of an instance is posed this frame: what bends it and
/// what morphs it.
pub(crate) struct Posing<'a> {
    /// The mesh (an index into [`Model::meshes`]).
    pub(crate) mesh: usize,
    /// Its skin's matrices (see [`Skin::joint_matrices`]), for a skinned
    /// mesh.
    pub(crate) matrices: Option<Vec<Affine3A>>,
    /// Its morph weights, for a mesh a pose morphs.
    pub(crate) weights: Option<&'a [f32]>,
}

/// How an instance's skinned and morphing meshes are posed, as its
/// joints' segments are drawn in `file` `alpha` of the way through the
/// tick and (with a `pose`) by its nodes' morph weights: one a mesh that a skin bends or `pose` morphs. A mesh that
/// several such nodes show is posed by the first (their segments share
/// it): bending it for each would cost a node's worth of vertices for
/// every node.
pub(crate) fn posings<'a>(
    model: &Model,
    file: &DisplayFile,
    prefix: &str,
    pose: Option<&'a super::Pose>,
    alpha: f32,
) -> Vec<Posing<'a>> {
    let mut out = Vec::new();
    let morphs = |m: &super::Mesh| pose.is_some() && !m.weights.is_empty();
    if model.skins.is_empty() && !model.meshes.iter().any(morphs) {
        return out;
    }
    let world = node_worlds(model, file, prefix, alpha);
    let mut done = vec![false; model.meshes.len()];
    for (i, node) in model.nodes.iter().enumerate() {
        let Some((m, mesh)) = node
            .mesh
            .and_then(|m| model.meshes.get(m).map(|mesh| (m, mesh)))
        else {
            continue;
        };
        let skin = node.skin.and_then(|s| model.skins.get(s));
        let Some(mesh_world) = world[i] else {
            continue;
        };
        if skin.is_none() && !morphs(mesh) || std::mem::replace(&mut done[m], true) {
            continue;
        }
        out.push(Posing {
            mesh: m,
            matrices: skin
                .map(|skin| skin.joint_matrices(mesh_world, |j| world.get(j).copied().flatten())),
            weights: pose.filter(|_| morphs(mesh)).map(|p| p.weights(i)),
        });
    }
    out
}

impl MeshPart {
    /// This part as `posing` poses it: morphed, then bent.
    pub(crate) fn posed(&self, posing: &Posing<'_>, defaults: &[f32]) -> MeshPart {
        let morphed = match posing.weights {
            Some(w) if self.targets.count > 0 => std::borrow::Cow::Owned(self.morphed(w, defaults)),
            _ => std::borrow::Cow::Borrowed(self),
        };
        match &posing.matrices {
            Some(m) => morphed.skinned(m),
            None => morphed.into_owned(),
        }
    }

    /// Only the places of [`posed`](Self::posed)'s vertices (what picking
    /// needs), where the GPU poses the rest.
    pub(crate) fn posed_positions(&self, posing: &Posing<'_>, defaults: &[f32]) -> Vec<Vec3> {
        let mut positions = self.positions.clone();
        let n = positions.len();
        if let Some(w) = posing.weights {
            for (k, by) in super::morph::morph_steps(self.targets.count, w, defaults) {
                if let Some(delta) = self.targets.positions.get(k * n..(k + 1) * n) {
                    for (p, d) in positions.iter_mut().zip(delta) {
                        *p += *d * by;
                    }
                }
            }
        }
        let (Some(m), true) = (
            &posing.matrices,
            self.joints.len() == n && self.weights.len() == n,
        ) else {
            return positions;
        };
        let eight = self.joints1.len() == n && self.weights1.len() == n;
        for (i, p) in positions.iter_mut().enumerate() {
            let more = eight.then(|| (&self.joints1[i], self.weights1[i]));
            if let Some(b) = blend(m, &self.joints[i], self.weights[i], more) {
                let q = b.transform_point3(*p);
                if q.is_finite() {
                    *p = q;
                }
            }
        }
        positions
    }
}

/// The parts of an instance's skinned and morphing meshes, posed on the
/// CPU (see [`posings`]): per mesh, its index and each part posed. For
/// the tests here; the renderer poses from the posings.
#[cfg(test)]
fn posed_parts(model: &Model, file: &DisplayFile, prefix: &str) -> Vec<(usize, Vec<MeshPart>)> {
    posings(model, file, prefix, None, 1.0)
        .into_iter()
        .map(|p| {
            let mesh = &model.meshes[p.mesh];
            (
                p.mesh,
                mesh.parts
                    .iter()
                    .map(|part| part.posed(&p, &mesh.weights))
                    .collect(),
            )
        })
        .collect()
}

/// Every skin of `doc`, its joints and inverse bind matrices checked,
/// and each node's skin.
pub(super) fn read(
    doc: &gltf::Document,
    buffers: &[Vec<u8>],
    path: &str,
) -> Result<(Vec<Skin>, Vec<Option<usize>>), ModelError> {
    let root = doc.as_json();
    let bad = |what: String| ModelError::data(path, what);
    let mut skins = Vec::new();
    for (i, s) in root.skins.iter().enumerate() {
        // No cap but the file's: each joint is a node of its own, so a
        // skin has no more joints than the file has nodes.
        if s.joints.is_empty() {
            return Err(bad(format!("skin {i} has no joints")));
        }
        let mut named = vec![false; root.nodes.len()];
        let mut joints = Vec::with_capacity(s.joints.len().min(root.nodes.len()));
        for j in s.joints.iter().map(|j| j.value()) {
            match named.get_mut(j) {
                None => {
                    return Err(bad(format!(
                        "skin {i} names node {j} of {} as a joint",
                        root.nodes.len()
                    )));
                }
                Some(true) => return Err(bad(format!("skin {i} names node {j} twice"))),
                Some(seen) => *seen = true,
            }
            joints.push(j);
        }
        let inverse_binds = match s.inverse_bind_matrices {
            None => vec![Affine3A::IDENTITY; joints.len()],
            Some(a) => {
                let acc = doc.accessors().nth(a.value()).ok_or_else(|| {
                    bad(format!(
                        "skin {i}: inverse bind matrices accessor {a} of none such"
                    ))
                })?;
                inverse_binds(&acc, buffers, joints.len())
                    .map_err(|w| bad(format!("skin {i}: {w}")))?
            }
        };
        skins.push(Skin {
            name: s.name.clone().unwrap_or_else(|| format!("skin{i}")),
            joints,
            inverse_binds,
        });
    }
    let mut of_node = Vec::with_capacity(root.nodes.len());
    for (i, n) in root.nodes.iter().enumerate() {
        let skin = n.skin.map(|s| s.value());
        if let Some(s) = skin.filter(|&s| s >= skins.len()) {
            return Err(bad(format!("node {i} has skin {s} of {}", skins.len())));
        }
        of_node.push(skin);
    }
    Ok((skins, of_node))
}

/// A skin's inverse bind matrices: `joints` of them at least, finite.
fn inverse_binds(
    acc: &gltf::Accessor<'_>,
    buffers: &[Vec<u8>],
    joints: usize,
) -> Result<Vec<Affine3A>, String> {
    geometry::check(acc, &[(DataType::F32, Dimensions::Mat4)], buffers)?;
    if acc.count() < joints {
        return Err(format!(
            "{} inverse bind matrices for {joints} joints",
            acc.count()
        ));
    }
    let data = |b: gltf::Buffer<'_>| buffers.get(b.index()).map(Vec::as_slice);
    let mats: Vec<Affine3A> = gltf::accessor::Iter::<[[f32; 4]; 4]>::new(acc.clone(), data)
        .ok_or("its inverse bind matrices cannot be read")?
        .take(joints)
        .map(|m| Affine3A::from_mat4(Mat4::from_cols_array_2d(&m)))
        .collect();
    if mats.iter().any(|m| !m.is_finite()) {
        return Err("an inverse bind matrix is not finite".into());
    }
    Ok(mats)
}

/// Checks that every weighted joint of every part a skinned node shows
/// is one of its skin's. Each mesh's highest weighted joint is found
/// once: any number of nodes may show one mesh, and walking its vertices
/// for each would let a small file ask for billions of steps.
pub(super) fn check_joints(model: &Model) -> Result<(), String> {
    let highest: Vec<Option<(usize, usize)>> = model.meshes.iter().map(highest_joint).collect();
    for (i, node) in model.nodes.iter().enumerate() {
        let (Some(s), Some(m)) = (node.skin, node.mesh) else {
            continue;
        };
        let (Some(skin), Some(&top)) = (model.skins.get(s), highest.get(m)) else {
            continue;
        };
        if let Some((k, j)) = top.filter(|&(_, j)| j >= skin.joints.len()) {
            return Err(format!(
                "node {i}: mesh {m} part {k} is bound to joint {j}, but skin {s} has {}",
                skin.joints.len()
            ));
        }
    }
    Ok(())
}

/// The highest joint any vertex of `mesh` gives weight to, and the part
/// it is in.
fn highest_joint(mesh: &super::Mesh) -> Option<(usize, usize)> {
    let mut top: Option<(usize, usize)> = None;
    for (k, part) in mesh.parts.iter().enumerate() {
        let sets = part.joints.iter().zip(&part.weights);
        for (joints, weights) in sets.chain(part.joints1.iter().zip(&part.weights1)) {
            for (&j, w) in joints.iter().zip(weights.to_array()) {
                if w != 0.0 && top.is_none_or(|(_, t)| usize::from(j) > t) {
                    top = Some((k, usize::from(j)));
                }
            }
        }
    }
    top
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Mesh, ModelMeshes, Node};
    use glam::Vec3;

    /// One mesh of two vertices bound to joint `bound`, shown by `shows`
    /// nodes that all name the skin of one joint (node 0).
    fn shared(shows: usize, bound: u16) -> Model {
        let part = MeshPart {
            positions: vec![Vec3::ZERO, Vec3::X],
            joints: vec![[0, 0, 0, 0], [bound, 0, 0, 0]],
            weights: vec![Vec4::X; 2],
            ..MeshPart::default()
        };
        let node = |name: String, mesh, skin| Node {
            name,
            parent: None,
            children: Vec::new(),
            transform: Affine3A::IDENTITY,
            mesh,
            camera: None,
            light: None,
            skin,
            weights: None,
        };
        let mut nodes = vec![node("joint".into(), None, None)];
        nodes.extend((0..shows).map(|i| node(format!("body{i}"), Some(0), Some(0))));
        Model {
            meshes: vec![Mesh {
                name: "m".into(),
                parts: vec![part],
                weights: Vec::new(),
            }],
            roots: (0..nodes.len()).collect(),
            nodes,
            skins: vec![Skin {
                name: "s".into(),
                joints: vec![0],
                inverse_binds: vec![Affine3A::IDENTITY],
            }],
            ..Model::default()
        }
    }

    #[test]
    fn a_shared_mesh_is_checked_and_posed_once() {
        let model = shared(3, 0);
        assert_eq!(check_joints(&model), Ok(()));
        let mut file = DisplayFile::new();
        ModelMeshes::default()
            .instantiate(&model, &mut file, "m", Affine3A::IDENTITY)
            .unwrap();
        let posed = posed_parts(&model, &file, "m");
        assert_eq!(posed.len(), 1, "three nodes, one mesh");
        assert_eq!(posed[0].0, 0);
        // The first body's segment gone, the next poses it.
        file.delete("m/body0").unwrap();
        assert_eq!(posed_parts(&model, &file, "m").len(), 1);
        let bad = shared(3, 4);
        assert_eq!(
            check_joints(&bad),
            Err("node 1: mesh 0 part 0 is bound to joint 4, but skin 0 has 1".into())
        );
    }
}
