//! The renderer's 3D entry points: uploading models, the meshes' CPU
//! geometry for picking, and running the 3D pass before the 2D batches.

use glam::UVec2;

use super::{RenderError, Renderer, mesh_pass, to_wgpu};

impl Renderer {
    /// The registered meshes' geometry, for
    /// [`DisplayFile::pick_ray`](crate::DisplayFile::pick_ray).
    pub fn meshes(&self) -> &crate::mesh::MeshStore {
        &self.mesh_store
    }

    /// Uploads a model's meshes, materials and images; the handles it
    /// returns put the model into display files
    /// ([`ModelMeshes::instantiate`](crate::model::ModelMeshes::instantiate)),
    /// as many times as wanted, sharing the GPU data. An image larger
    /// than the device takes is an error, and then nothing is registered.
    pub fn add_model(
        &mut self,
        model: &crate::model::Model,
    ) -> Result<crate::model::ModelMeshes, RenderError> {
        self.fits_device(model)?;
        let pass = made(&mut self.mesh_pass, &self.device, &self.queue, self.format);
        let meshes = pass.add_model(&self.device, &self.queue, model, &mut self.mesh_store);
        self.kept.model(model);
        // Start the copies now rather than with the next frame: the GPU
        // works while the game goes on, and a renderer dropped before it
        // draws does not keep its uploads alive.
        self.queue.submit([]);
        Ok(meshes)
    }

    /// Uploads `model` ([`add_model`](Self::add_model)) and puts it into
    /// `file` as one group segment `name`
    /// ([`ModelMeshes::place`](crate::model::ModelMeshes::place)): what a
    /// game does with each model it shows once. Returns the handles, to
    /// place it again. If placing fails (a name in use) the model stays
    /// uploaded.
    pub fn place_model(
        &mut self,
        model: &crate::model::Model,
        file: &mut crate::DisplayFile,
        name: &str,
    ) -> Result<crate::model::ModelMeshes, RenderError> {
        let meshes = self.add_model(model)?;
        meshes.place(model, file, name)?;
        Ok(meshes)
    }

    /// Reads a `.gltf` or `.glb` file, uploads it and puts it into `file`
    /// as one group segment `name`, in one call. To play its animations
    /// or place it again, [`load_model`](Self::load_model) and
    /// [`ModelMeshes::place`](crate::model::ModelMeshes::place) instead,
    /// which keep the model and its handles.
    pub fn place_model_file(
        &mut self,
        path: impl AsRef<std::path::Path>,
        file: &mut crate::DisplayFile,
        name: &str,
    ) -> Result<(), RenderError> {
        let (model, meshes) = self.load_model(path)?;
        meshes.place(&model, file, name)?;
        Ok(())
    }

    /// Reads a `.gltf` or `.glb` file ([`Model::load`](crate::model::Model::load))
    /// and uploads it ([`Renderer::add_model`]), uploading its meshes
    /// while its images still decode, so that most of the upload hides
    /// behind the decode. Any error, in the file or in uploading it,
    /// leaves nothing registered.
    pub fn load_model(
        &mut self,
        path: impl AsRef<std::path::Path>,
    ) -> Result<(crate::model::Model, crate::model::ModelMeshes), RenderError> {
        let (device, queue) = (&self.device, &self.queue);
        let pass = made(&mut self.mesh_pass, device, queue, self.format);
        let (model, parts) =
            crate::model::Model::load_with(path, |read| pass.upload_parts(device, queue, read))?;
        self.fits_device(&model)?;
        let pass = made(&mut self.mesh_pass, &self.device, &self.queue, self.format);
        let meshes = pass.add_uploaded(
            &self.device,
            &self.queue,
            &model,
            parts,
            &mut self.mesh_store,
        );
        self.kept.model(&model);
        self.queue.submit([]);
        Ok((model, meshes))
    }

    /// Gives mesh part `id` a new shape: `part`'s vertices (positions,
    /// normals, uvs, colours, tangents), as many as it had; its triangles
    /// and material stay, and its bounds are made from the positions
    /// (`part.bounds` is not read). For meshes bent on the CPU (skins,
    /// morphs): drawing, shadows, culling and picking all take the new
    /// shape.
    pub fn reshape_mesh(
        &mut self,
        id: crate::MeshId,
        part: &crate::model::MeshPart,
    ) -> Result<(), RenderError> {
        let bounds = crate::mesh::Aabb::of(&part.positions);
        let reshaped = match (self.mesh_pass.as_mut(), self.mesh_store.get_mut(id)) {
            (Some(pass), Some(geometry)) => pass.reshape(&self.queue, id, part, bounds).map(|()| {
                geometry.positions.clone_from(&part.positions);
                geometry.bounds = bounds;
                self.kept.reshaped(id, part);
            }),
            _ => Err("no such mesh is registered".to_owned()),
        };
        reshaped.map_err(|reason| RenderError::Reshape { id: id.0, reason })
    }

    /// Bends an instance's skinned meshes as its joints' segments are drawn
    /// from `file` now ([`alpha`](Self::alpha) of the way through the tick
    /// for interpolated ones) (after [`Animation::apply`](crate::model::Animation::apply)
    /// has moved them, say): every node of `model` with a skin and a mesh,
    /// instantiated under `prefix` with `meshes`, has its parts reshaped
    /// ([`Renderer::reshape_mesh`]). Instances that share `meshes` share
    /// the shape, so give each posed instance its own
    /// ([`Renderer::add_model`] once each). Nodes whose segments are gone
    /// are passed over.
    pub fn pose_skins(
        &mut self,
        model: &crate::model::Model,
        meshes: &crate::model::ModelMeshes,
        file: &crate::DisplayFile,
        prefix: &str,
    ) -> Result<(), RenderError> {
        self.pose_parts(model, meshes, file, prefix, None)
    }

    /// [`pose_skins`](Self::pose_skins), and the morph targets of every
    /// mesh at `pose`'s weights (an
    /// [`Animator`](crate::model::Animator)'s, which also sets the
    /// joints' segments: [`Pose::apply`](crate::model::Pose::apply)).
    /// Meshes are morphed, then bent.
    pub fn pose_model(
        &mut self,
        model: &crate::model::Model,
        meshes: &crate::model::ModelMeshes,
        file: &crate::DisplayFile,
        prefix: &str,
        pose: &crate::model::Pose,
    ) -> Result<(), RenderError> {
        self.pose_parts(model, meshes, file, prefix, Some(pose))
    }

    fn pose_parts(
        &mut self,
        model: &crate::model::Model,
        meshes: &crate::model::ModelMeshes,
        file: &crate::DisplayFile,
        prefix: &str,
        pose: Option<&crate::model::Pose>,
    ) -> Result<(), RenderError> {
        // At the in-between frames draw: joints that are interpolated
        // segments pose the mesh where they are drawn, not at the tick.
        for posing in crate::model::posings(model, file, prefix, pose, self.alpha) {
            let Some(mesh) = model.meshes.get(posing.mesh) else {
                continue;
            };
            let ids = meshes.parts.get(posing.mesh).map_or(&[][..], Vec::as_slice);
            for (&id, part) in ids.iter().zip(&mesh.parts) {
                let on_gpu = self.gpu_deform
                    && self
                        .mesh_pass
                        .as_ref()
                        .is_some_and(|pass| pass.deforms_on_gpu(id));
                if !on_gpu {
                    self.reshape_mesh(id, &part.posed(&posing, &mesh.weights))?;
                    continue;
                }
                // The GPU poses what is drawn; the CPU only the places,
                // for picking and for the shape's bounds (which tiles
                // and shadow maps it reaches).
                let positions = part.posed_positions(&posing, &mesh.weights);
                let shape = (
                    crate::mesh::Aabb::of(&positions),
                    crate::mesh::is_flat(&positions),
                    crate::mesh::is_convex(&positions, &part.indices),
                );
                if let Some(pass) = self.mesh_pass.as_mut() {
                    pass.deform(
                        &self.device,
                        &self.queue,
                        id,
                        posing.matrices.as_deref(),
                        posing.weights.unwrap_or(&[]),
                        &mesh.weights,
                        shape,
                    );
                }
                if let Some(geometry) = self.mesh_store.get_mut(id) {
                    geometry.bounds = shape.0;
                    geometry.positions = positions;
                }
            }
        }
        Ok(())
    }

    /// The places and normals of mesh `id`'s vertices as the GPU posed
    /// them ([`gpu_deform`](Self::gpu_deform)), for tests that hold them
    /// against the CPU's; an error for a mesh the GPU does not pose.
    #[doc(hidden)]
    pub fn read_deformed(
        &mut self,
        id: crate::MeshId,
    ) -> Result<Vec<(glam::Vec3, glam::Vec3)>, RenderError> {
        let pass = self
            .mesh_pass
            .as_mut()
            .ok_or_else(|| RenderError::Readback("no 3D pass".into()))?;
        pass.read_deformed(&self.device, &self.queue, id)
            .map_err(RenderError::Readback)
    }

    /// An error naming the first image of `model` larger than the device
    /// takes.
    fn fits_device(&self, model: &crate::model::Model) -> Result<(), RenderError> {
        let max = self.device.limits().max_texture_dimension_2d;
        match model
            .images
            .iter()
            .enumerate()
            .find(|(_, img)| img.size.max_element() > max)
        {
            Some((i, img)) => Err(RenderError::Model {
                path: model.path.clone(),
                reason: format!(
                    "image {i} is {}x{}, more than the device's {max} a side",
                    img.size.x, img.size.y
                ),
            }),
            None => Ok(()),
        }
    }

    /// The 3D pass, when there are meshes, a camera and the pass.
    pub(super) fn draw_3d(
        &mut self,
        encoder: &mut wgpu::CommandEncoder,
        target: &wgpu::TextureView,
        size: UVec2,
    ) -> Option<mesh_pass::Drawn> {
        let camera = self.camera_3d.as_ref()?;
        let pass = self.mesh_pass.as_mut()?;
        let any = self.frame.meshes.iter().any(|d| pass.has_gpu_mesh(d));
        if !(any || self.frame.meshes_out_of_view) || size.min_element() == 0 {
            return None;
        }
        let frame = mesh_pass::Frame3d {
            target,
            size,
            clear: to_wgpu(self.clear_color, self.format.is_srgb()),
            camera,
            lighting: &self.lighting,
            draws: &self.frame.meshes,
            lights: &self.frame.lights,
            #[cfg(feature = "shadows")]
            shadows: &self.shadows_3d,
        };
        Some(pass.draw(&self.device, &self.queue, encoder, &frame))
    }
}

/// The 3D pass, made on first use.
fn made<'a>(
    slot: &'a mut Option<mesh_pass::MeshPass>,
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    format: wgpu::TextureFormat,
) -> &'a mut mesh_pass::MeshPass {
    slot.get_or_insert_with(|| mesh_pass::MeshPass::new(device, queue, format))
}
