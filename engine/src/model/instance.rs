//! A model's nodes as segments of a display file.

use glam::Affine3A;

use super::Model;
use crate::primitive::{Color, MeshId, Primitive};
use crate::segment::{DisplayFile, SegmentError, SegmentId};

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

    /// Adds `model`'s scene to `file` under one new segment `name`, an
    /// empty group at the origin whose children are the model's top
    /// nodes (`{name}/{node name}`, as [`instantiate`](Self::instantiate)
    /// names them): the game then moves, turns, hides or tints the whole
    /// model through `name` alone. Returns the names made, `name` first.
    /// On an error (a name in use) nothing is added.
    ///
    /// ```
    /// use zoetrope::DisplayFile;
    /// use zoetrope::glam::{Affine3A, Vec3};
    /// use zoetrope::model::{Material, MeshPart, Model, ModelMeshes};
    ///
    /// let model = Model::of_parts("box", vec![MeshPart::cube(0.5)], Material::default());
    /// let meshes = ModelMeshes::default(); // a renderer's add_model gives the real ones
    /// let mut file = DisplayFile::new();
    /// assert_eq!(meshes.place(&model, &mut file, "crate")?, ["crate", "crate/box"]);
    /// file.set_transform("crate", Affine3A::from_translation(Vec3::X))?;
    /// assert_eq!(file.row("crate/box").unwrap().parent, Some("crate"));
    /// # Ok::<(), zoetrope::SegmentError>(())
    /// ```
    pub fn place(
        &self,
        model: &Model,
        file: &mut DisplayFile,
        name: &str,
    ) -> Result<Vec<String>, SegmentError> {
        file.create(name)?;
        let placed = file.close().and_then(|()| {
            let names = self.instantiate(model, file, name, Affine3A::IDENTITY)?;
            for &top in &model.roots {
                let top = format!("{name}/{}", model.nodes[top].name);
                file.set_parent(&top, Some(name))?;
            }
            Ok(names)
        });
        match placed {
            Ok(names) => Ok(std::iter::once(name.to_owned()).chain(names).collect()),
            Err(e) => {
                let _ = file.delete(name);
                Err(e)
            }
        }
    }

    /// The handles of the node segments of `model`'s instance `prefix`
    /// (as [`instantiate`](Self::instantiate) or [`place`](Self::place)
    /// named them), by node index; `None` for a node with no segment.
    /// Found once, by name: a game keeps them and poses the instance
    /// every tick through [`Pose::apply_ids`](super::Pose::apply_ids).
    ///
    /// ```
    /// use zoetrope::DisplayFile;
    /// use zoetrope::glam::Affine3A;
    /// use zoetrope::model::{Material, MeshPart, Model, ModelMeshes, Pose};
    ///
    /// let model = Model::of_parts("box", vec![MeshPart::cube(0.5)], Material::default());
    /// let meshes = ModelMeshes::default();
    /// let mut file = DisplayFile::new();
    /// meshes.place(&model, &mut file, "crate")?;
    /// let ids = ModelMeshes::node_ids(&model, &file, "crate");
    /// assert_eq!(file.name(ids[0].unwrap()), Some("crate/box"));
    /// Pose::rest(&model).apply_ids(&model, &mut file, &ids, Affine3A::IDENTITY)?;
    /// # Ok::<(), zoetrope::SegmentError>(())
    /// ```
    pub fn node_ids(model: &Model, file: &DisplayFile, prefix: &str) -> Vec<Option<SegmentId>> {
        model
            .nodes
            .iter()
            .map(|node| file.id(&format!("{prefix}/{}", node.name)))
            .collect()
    }

    /// Tells `file` the bounds of the model's rigid parts, so its spatial
    /// index finds them (skinned and morphing parts change shape: the
    /// file is left not knowing theirs, so they are always tried).
    fn tell_bounds(&self, model: &Model, file: &mut DisplayFile) {
        for (ids, mesh) in self.parts.iter().zip(&model.meshes) {
            for (&id, part) in ids.iter().zip(&mesh.parts) {
                let rigid = part.joints.is_empty() && part.targets.count == 0;
                if rigid && file.mesh_bounds(id).is_none() {
                    file.set_mesh_bounds(id, part.bounds);
                }
            }
        }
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
        self.tell_bounds(model, file);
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
