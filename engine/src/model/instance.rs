//! A model's nodes as segments of a display file.

use glam::Affine3A;

use super::Model;
use crate::primitive::{Color, MeshId, Primitive};
use crate::segment::{DisplayFile, SegmentError};

/// The renderer's handles for a model's meshes, from
/// [`Renderer::add_model`](crate::Renderer::add_model): one [`MeshId`] a
/// mesh part. Instantiating the same model twice shares them (and the GPU
/// buffers behind them).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ModelMeshes {
    /// Per glTF mesh, the ids of its parts.
    pub parts: Vec<Vec<MeshId>>,
}

impl ModelMeshes {
    /// Adds `model`'s scene to `file`: one segment a node, named
    /// `{prefix}/{node name}`, holding its meshes' parts (and its light),
    /// with the node's transform and its parent's segment as parent. Top
    /// nodes get `root` as their transform (where the model stands).
    /// Returns the segment names, parents before children. On an error
    /// (a name in use, a segment left open) nothing is added.
    pub fn instantiate(
        &self,
        model: &Model,
        file: &mut DisplayFile,
        prefix: &str,
        root: Affine3A,
    ) -> Result<Vec<String>, SegmentError> {
        let mut made = Vec::new();
        let result = self.add(model, file, prefix, root, &mut made);
        if result.is_err() {
            for name in made.iter().rev() {
                let _ = file.delete(name);
            }
        }
        result.map(|()| made)
    }

    fn add(
        &self,
        model: &Model,
        file: &mut DisplayFile,
        prefix: &str,
        root: Affine3A,
        made: &mut Vec<String>,
    ) -> Result<(), SegmentError> {
        let name = |i: usize| format!("{prefix}/{}", model.nodes[i].name);
        let mut stack: Vec<usize> = model.roots.iter().rev().copied().collect();
        while let Some(i) = stack.pop() {
            let node = &model.nodes[i];
            let seg = name(i);
            file.create(&seg)?;
            made.push(seg.clone());
            let parts = node.mesh.and_then(|m| self.parts.get(m));
            file.extend(parts.into_iter().flatten().map(|&mesh| Primitive::Mesh {
                mesh,
                transform: Affine3A::IDENTITY,
                tint: Color::WHITE,
            }))?;
            if let Some(light) = node.light.and_then(|l| model.lights.get(l)) {
                file.append(Primitive::Light(*light))?;
            }
            file.close()?;
            match node.parent {
                Some(p) => {
                    file.set_transform(&seg, node.transform)?;
                    file.set_parent(&seg, Some(&name(p)))?;
                }
                None => file.set_transform(&seg, root * node.transform)?,
            }
            stack.extend(node.children.iter().rev());
        }
        Ok(())
    }
}
