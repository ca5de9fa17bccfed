//! The shadow pass's part in a frame: planned, encoded before the
//! world is drawn, composited over it, its shaded share read back.

#[allow(clippy::wildcard_imports)]
use super::*;

impl Renderer {
    /// Whether this frame draws 2D shadows: on, lights, no 3D camera.
    pub(crate) fn shadows_active(&self) -> bool {
        self.shadows.enabled
            && self.camera_3d.is_none()
            && !self.frame.lights.is_empty()
            && self.shadow_storage
    }

    /// Uploads the frame's lights and the field's settings; `None` when
    /// the frame draws no shadows.
    pub(crate) fn plan_shadows(&mut self, camera: &Camera2d, target_size: UVec2) -> Option<Plan> {
        if !self.shadows_active() {
            return None;
        }
        let viewport = camera.viewport(target_size);
        if viewport.size.min_element() < 1.0 {
            return None;
        }
        let field = field_size(viewport.size, self.shadows.resolution);
        let pass = self
            .shadow_pass
            .get_or_insert_with(|| ShadowPass::new(&self.device, self.format));
        let tile = tile_texels(self.shadows.resolution);
        pass.sized(&self.device, &self.queue, self.format, (field, tile));
        pass.take_shaded_share();
        let to_field = Affine2::from_scale(field.as_vec2() / viewport.size)
            * Affine2::from_translation(-viewport.origin)
            * camera.pixels_from_world(target_size);
        let lights = gpu_lights(&self.frame.lights, &to_field);
        let longest = field.as_vec2().length();
        let jumps = jumps(field.max_element(), reach_wanted(&lights, longest));
        let reach = (1u32 << jumps) - 1;
        let s = &self.shadows;
        let params = Params {
            size: field.to_array(),
            count: lights.len() as u32,
            max_steps: s.max_steps.clamp(1, 1024),
            ambient: [s.ambient.x, s.ambient.y, s.ambient.z, 0.0],
            extent: [longest, reach as f32, 0.0, 0.0],
            tile: [tile, 0, 0, 0],
        };
        // A still scene (or one whose occluders stand still while lights
        // move) skips what would come out the same.
        let vp = [
            viewport.origin.x,
            viewport.origin.y,
            viewport.size.x,
            viewport.size.y,
        ];
        let tile_uv = tile as f32 / field.as_vec2();
        let tiles_across = tile_grid(field, tile).x as f32;
        let composite = [vp, [tiles_across, tile_uv.x, tile_uv.y, 0.0]];
        let field_key = hash_of(&[
            &self.frame.shadow_key().to_le_bytes(),
            bytemuck::cast_slice(&to_field.to_cols_array()),
            bytemuck::cast_slice(&field.to_array()),
            bytemuck::cast_slice(&vp),
            &jumps.to_le_bytes(),
        ]);
        let light_key = hash_of(&[
            &field_key.to_le_bytes(),
            bytemuck::bytes_of(&params),
            bytemuck::cast_slice(&lights),
        ]);
        let build_field = pass.field_key != Some(field_key);
        let relight = pass.light_key != Some(light_key);
        (pass.field_key, pass.light_key) = (Some(field_key), Some(light_key));
        pass.jumps = jumps;
        // What the keys cover is on the GPU already when they match (the
        // viewport is in the field's key, so in the light's).
        if relight {
            self.queue
                .write_buffer(&pass.params, 0, bytemuck::bytes_of(&params));
            self.queue
                .write_buffer(&pass.lights, 0, bytemuck::cast_slice(&lights));
            self.queue
                .write_buffer(&pass.composite_uniform, 0, bytemuck::cast_slice(&composite));
        }
        Some(Plan {
            viewport,
            build_field,
            relight,
        })
    }

    /// Records the occluder mask, the distance field and the light map.
    pub(crate) fn encode_shadows(&self, encoder: &mut wgpu::CommandEncoder, plan: &Plan) {
        let Some(pass) = self.shadow_pass.as_ref() else {
            return;
        };
        let Some(sized) = pass.sized.as_ref() else {
            return;
        };
        if plan.build_field {
            let clear = Some(wgpu::Color::TRANSPARENT);
            let mut mask = field_pass(encoder, "occluder mask", &sized.mask, clear);
            mask.set_bind_group(0, &self.bind_group, &[0]);
            self.draw_batches(&mut mask, &self.frame.shadow_batches);
            drop(mask);
            // Each pass draws one triangle over its target; every texel is
            // written, so nothing needs clearing or loading. The first
            // jump seeds from the mask as it reads it; a field too small
            // to jump is only seeded. Jumps cross from seeds A to B and
            // back; the first writes B (its A group is bound, not read).
            let mut from = 0;
            if pass.jumps == 0 {
                let mut p = field_pass(encoder, "shadow seed", &sized.seeds[0], None);
                p.set_pipeline(&pass.seed);
                p.set_bind_group(0, &pass.params_group, &[]);
                p.set_bind_group(1, &sized.mask_group, &[]);
                p.draw(0..3, 0..1);
            }
            for slot in (0..pass.jumps).rev() {
                let to = 1 - from;
                let (label, pipeline) = if slot + 1 == pass.jumps {
                    ("shadow first jump", &pass.first_jump)
                } else {
                    ("shadow jump", &pass.jump)
                };
                let mut p = field_pass(encoder, label, &sized.seeds[to], None);
                p.set_pipeline(pipeline);
                p.set_bind_group(0, &pass.params_group, &[]);
                p.set_bind_group(1, &sized.mask_group, &[]);
                let offset = (u64::from(slot) * SLOT) as u32;
                p.set_bind_group(2, &sized.seeds_groups[from], &[offset]);
                p.draw(0..3, 0..1);
                from = to;
            }
            debug_assert_eq!(from, flooded_into(pass.jumps));
        }
        if plan.build_field || plan.relight {
            // The light pass marks the tiles it shades.
            encoder.clear_buffer(&sized.shaded, 0, None);
            let mut p = field_pass(encoder, "shadow light", &sized.light_map, None);
            p.set_pipeline(&pass.light);
            p.set_bind_group(0, &pass.params_group, &[]);
            p.set_bind_group(3, &sized.light_groups[flooded_into(pass.jumps)], &[]);
            p.draw(0..3, 0..1);
            drop(p);
            // How much it shaded, read back when the frame is done (one
            // copy in flight at a time): the next frames' composite is
            // drawn by it.
            let idle = sized.read_state.compare_exchange(
                READ_IDLE,
                READ_COPIED,
                Ordering::AcqRel,
                Ordering::Acquire,
            );
            if idle.is_ok() {
                encoder.copy_buffer_to_buffer(&sized.shaded, 0, &sized.shaded_read, 0, None);
            }
        }
    }

    /// After the frame's commands are submitted: starts mapping the
    /// shaded flags they copy, if they copy them.
    pub(crate) fn read_shaded_after_submit(&self) {
        let Some(sized) = self.shadow_pass.as_ref().and_then(|p| p.sized.as_ref()) else {
            return;
        };
        let state = &sized.read_state;
        let copied = state.compare_exchange(
            READ_COPIED,
            READ_MAPPING,
            Ordering::AcqRel,
            Ordering::Acquire,
        );
        if copied.is_ok() {
            let state = state.clone();
            sized
                .shaded_read
                .slice(..)
                .map_async(wgpu::MapMode::Read, move |r| {
                    let next = if r.is_ok() { READ_MAPPED } else { READ_IDLE };
                    state.store(next, Ordering::Release);
                });
        }
    }

    /// Multiplies what the pass has drawn so far by the light map, where
    /// it is below 1.
    pub(crate) fn composite_shadows(&self, pass: &mut wgpu::RenderPass<'_>, plan: &Plan) {
        let Some(shadows) = self.shadow_pass.as_ref() else {
            return;
        };
        let Some(sized) = shadows.sized.as_ref() else {
            return;
        };
        let vp = plan.viewport;
        pass.set_viewport(vp.origin.x, vp.origin.y, vp.size.x, vp.size.y, 0.0, 1.0);
        pass.set_bind_group(0, &sized.composite_group, &[]);
        if shadows.shaded_share.is_some_and(|s| s >= WHOLE_SHARE) {
            pass.set_pipeline(&shadows.composite_whole);
            pass.draw(0..3, 0..1);
        } else {
            pass.set_pipeline(&shadows.composite);
            let tiles = tile_grid(sized.size, sized.tile);
            pass.draw(0..6, 0..tiles.element_product());
        }
    }

    #[doc(hidden)]
    /// The share of the composite's tiles (about 32 pixels a side) that
    /// the light map shaded, as last read back from the GPU (a frame or
    /// more late, never waited for); `None` before any. From two thirds
    /// on, the composite multiplies the whole viewport in one triangle
    /// instead of tile by tile: the same pixels, for less.
    pub fn shadow_shaded_share(&self) -> Option<f32> {
        self.shadow_pass.as_ref().and_then(|p| p.shaded_share)
    }

    #[doc(hidden)]
    /// Passes the last shadowed frame's distance field took: the jumps
    /// (at most `floor(log2(side))`, fewer where the lights need less
    /// reach), the first seeding as it goes; 1 for a field a texel
    /// across (only seeded); 0 before any.
    pub fn shadow_field_passes(&self) -> u32 {
        self.shadow_pass
            .as_ref()
            .filter(|p| p.field_key.is_some())
            .map_or(0, |p| p.jumps.max(1))
    }
}
