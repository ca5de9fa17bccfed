//! Recording the 3D pass: lights cut into tiles, draws ordered and
//! instanced, shadows planned, one pass into the target.

#[allow(clippy::wildcard_imports)]
use super::*;
use glam::UVec2;

/// Where the 3D pass draws this frame, and what: the arguments of
/// [`MeshPass::draw`] that change from frame to frame.
pub(crate) struct Frame3d<'a> {
    /// The target, of `size`, cleared to `clear` first.
    pub target: &'a wgpu::TextureView,
    pub size: UVec2,
    pub clear: wgpu::Color,
    pub camera: &'a Camera3d,
    pub lighting: &'a Lighting,
    /// The meshes, in drawing order.
    pub draws: &'a [MeshDraw],
    pub lights: &'a [LightDraw],
    #[cfg(feature = "shadows")]
    pub shadows: &'a shadow_plan::Shadows3d,
}

impl MeshPass {
    /// Records the 3D pass into `encoder`: clears the frame's target and
    /// the depth buffer, then draws its meshes lit by its lights.
    pub(crate) fn draw(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        frame: &Frame3d<'_>,
    ) -> Drawn {
        let Frame3d {
            target,
            size,
            clear,
            camera,
            lighting,
            draws,
            lights,
            #[cfg(feature = "shadows")]
            shadows,
        } = *frame;
        let mut drawn = Drawn::default();
        if self.glows_for != Some(*lighting) {
            for m in &self.materials {
                m.light(queue, lighting);
            }
            self.glows_for = Some(*lighting);
        }
        let mut scene = scene(camera, size, lighting, lights);
        // Every mesh's world bounds (the lights' tiles are cut to them),
        // and each caster's (opaque and cut-out) by draw.
        let mut bounds = crate::mesh::Aabb::EMPTY;
        #[cfg(feature = "shadows")]
        let mut caster_of: Vec<Option<shadow_reach::Caster>> = Vec::with_capacity(draws.len());
        let mut boxes: Vec<crate::mesh::Aabb> = Vec::with_capacity(draws.len());
        for d in draws {
            let mut caster = None;
            let mut b = crate::mesh::Aabb::EMPTY;
            if let Some(Some(mesh)) = self.meshes.get(d.mesh.0 as usize) {
                // An empty box stays empty (its corners infinite).
                b = mesh.bounds.transformed(&d.world);
                if b.min.is_finite() && b.max.is_finite() {
                    bounds = bounds.union(b);
                }
                if mesh.pipeline.pass != Pass::Blend {
                    let alone = mesh.flat || (mesh.convex && !mesh.pipeline.double_sided);
                    caster = Some((mesh.flat, !alone));
                }
            }
            #[cfg(feature = "shadows")]
            {
                caster_of.push(caster.map(|(flat, shadows_itself)| shadow_reach::Caster {
                    bounds: b,
                    flat,
                    shadows_itself,
                }));
            }
            #[cfg(not(feature = "shadows"))]
            let _ = caster;
            boxes.push(b);
        }
        let clip = camera.clip_from_world(size);
        // Which casters throw a shadow (the maps hold them, and are fitted
        // to their box), where shadows may fall and on which meshes.
        #[cfg(feature = "shadows")]
        let (mut plan, casting, reach) = {
            let shining = &lights[..lights.len().min(MAX_LIGHTS)];
            let casting = shadow_reach::casting(shining, &caster_of, bounds);
            let boxed = casting
                .iter()
                .flatten()
                .map(|c| c.bounds)
                .filter(|b| b.min.is_finite() && b.max.is_finite())
                .fold(crate::mesh::Aabb::EMPTY, crate::mesh::Aabb::union);
            let plan = shadow_plan::plan(shadows, camera, size, lights, boxed, bounds);
            let mapped: Vec<bool> = plan
                .gpu
                .lights
                .iter()
                .map(|l| l.index[1] > 0 && l.index[2] > 0)
                .collect();
            let view_row = glam::Vec4::from_array(plan.gpu.view_row);
            let reach = shadow_reach::reach(
                lights, &mapped, &casting, &boxes, bounds, &clip, view_row, size,
            );
            (plan, casting, reach)
        };
        #[cfg(feature = "shadows")]
        let shadowed = {
            mark_unread(&mut plan, reach.depths, reach.rect.is_some());
            let sun = plan.gpu.sun[0] as usize;
            plan.gpu.sun[3] = plan.gpu.lights[sun.min(MAX_LIGHTS - 1)].index[3];
            reach.rect
        };
        #[cfg(not(feature = "shadows"))]
        let shadowed = None;
        self.tiles = tiles::tiles(lights, &clip, size, bounds, shadowed);
        // Where the hard sun is in each tile's lights (its place plus one).
        #[cfg(feature = "shadows")]
        let sun_slots: Vec<u8> = self
            .tiles
            .iter()
            .map(|t| {
                let count = t.gpu.count[0] as usize;
                t.gpu.lights[..count.min(MAX_LIGHTS)]
                    .iter()
                    .position(|&i| plan.gpu.sun[2] > 0 && i == plan.gpu.sun[0])
                    .map_or(0, |k| k as u8 + 1)
            })
            .collect();
        #[cfg(not(feature = "shadows"))]
        let sun_slots = vec![0u8; self.tiles.len()];
        let all = scene.lights;
        for (k, t) in self.tiles.iter().enumerate() {
            // Each tile's lights first to last (see mesh.wgsl's Scene).
            scene.tile = t.gpu;
            let count = t.gpu.count[0] as usize;
            for (slot, &i) in scene.lights.iter_mut().zip(t.gpu.lights.iter().take(count)) {
                *slot = all[i as usize];
            }
            queue.write_buffer(
                &self.scene_buffer,
                SCENE_SLOT * k as u64,
                bytemuck::bytes_of(&scene),
            );
            drawn.bytes += std::mem::size_of::<SceneGpu>() as u64;
        }

        // Order: opaque and cut-out grouped by pipeline then mesh; blended
        // farthest first (a pipeline sorts by its pass first).
        let view = camera.view();
        let suns_only = lights
            .iter()
            .take(MAX_LIGHTS)
            .all(|l| l.light.kind == LightKind::Directional);
        self.suns_only = suns_only;
        // The hard sun is read by its own path; the other lights with
        // maps by the general one.
        #[cfg(feature = "shadows")]
        let hard_sun = (plan.gpu.sun[2] > 0).then_some(plan.gpu.sun[0] as usize);
        #[cfg(feature = "shadows")]
        let shadows = plan
            .gpu
            .lights
            .iter()
            .enumerate()
            .filter(|&(i, l)| l.index[1] > 0 && l.index[2] > 0 && Some(i) != hard_sun)
            .fold(
                ShadowReads {
                    contact: plan.gpu.contact[2] > 0.0,
                    hard_sun: hard_sun.is_some(),
                    ..ShadowReads::default()
                },
                |reads, (_, l)| ShadowReads {
                    maps: true,
                    ..reads.with_kind(l.index[1])
                },
            );
        #[cfg(not(feature = "shadows"))]
        let shadows = ShadowReads::default();
        self.shadows = shadows;
        self.scratch.clear();
        for (i, d) in draws.iter().enumerate() {
            let Some(Some(mesh)) = self.meshes.get(d.mesh.0 as usize) else {
                continue;
            };
            // A mesh no shadow can fall on never reads the maps.
            #[cfg(feature = "shadows")]
            let shadows = if reach.receives.get(i).copied().unwrap_or(true) {
                shadows
            } else {
                shadows.outside_shadows()
            };
            let pipeline = Pipeline {
                suns_only,
                shadows,
                look: d.highlighted || d.tint != Color::WHITE,
                mirrored: d.world.matrix3.determinant() < 0.0,
                ..mesh.pipeline
            };
            let depth = view.transform_point3(d.world.translation.into()).z;
            self.scratch.push((pipeline, depth, i));
        }
        order_draws(&mut self.scratch, |i| draws[i].mesh);
        // A change of lights may need pipelines not made yet (once).
        let mut counts: Vec<(u8, bool, u8)> = self
            .tiles
            .iter()
            .zip(&sun_slots)
            .map(|(t, &sun)| (t.gpu.count[0] as u8, t.shadowed, sun))
            .collect();
        counts.sort_unstable();
        counts.dedup();
        let mut last = None;
        for k in 0..self.scratch.len() {
            let key = self.scratch[k].0;
            if last != Some(key) {
                for &(lights, shadowed, sun) in &counts {
                    self.make_pipeline(device, tile_pipeline(key, lights, shadowed, sun));
                }
                last = Some(key);
            }
        }
        self.staged.clear();
        self.staged
            .extend(self.scratch.iter().map(|&(_, _, i)| instance(&draws[i])));
        drawn.bytes += self
            .instances
            .write(device, queue, bytemuck::cast_slice(&self.staged));
        drawn.instances = self.staged.len() as u32;
        // Runs of one pipeline and mesh: one instanced draw each.
        self.runs.clear();
        let mut start = 0;
        while start < self.scratch.len() {
            let (pipeline, _, i) = self.scratch[start];
            let mesh_id = draws[i].mesh;
            let mut end = start + 1;
            while end < self.scratch.len()
                && self.scratch[end].0 == pipeline
                && draws[self.scratch[end].2].mesh == mesh_id
            {
                end += 1;
            }
            self.runs
                .push((start as u32..end as u32, pipeline, mesh_id));
            start = end;
        }
        // Where on the target each run can land: a tile it misses does
        // not draw it (the tiles round a shadowed rectangle are thin
        // bands most meshes miss; each draw's vertices and triangles
        // would be set up again in each).
        let run_rects: Vec<Option<[f32; 4]>> = self
            .runs
            .iter()
            .map(|(range, _, _)| {
                let b = self.scratch[range.start as usize..range.end as usize]
                    .iter()
                    .map(|&(_, _, i)| boxes[i])
                    .fold(crate::mesh::Aabb::EMPTY, crate::mesh::Aabb::union);
                if !(b.min.is_finite() && b.max.is_finite()) {
                    return None;
                }
                match tiles::pixel_rect(b.corners(), &clip, size) {
                    Some(rect) => rect,
                    // Off the target: in no tile.
                    None => Some([0.0; 4]),
                }
            })
            .collect();
        #[cfg(feature = "shadows")]
        {
            // A run casts when one of its instances throws a shadow.
            let run_casts: Vec<bool> = self
                .runs
                .iter()
                .map(|(range, _, _)| {
                    self.scratch[range.start as usize..range.end as usize]
                        .iter()
                        .any(|&(_, _, i)| casting[i].is_some())
                })
                .collect();
            drawn.bytes += self.shadow_maps.prepare(device, queue, &plan, size, clip);
            // What the depth passes draw, as bytes: the maps and the
            // prepass are drawn again only when it or their view changes.
            let key = &mut self.shadow_key;
            key.clear();
            key.extend_from_slice(bytemuck::cast_slice(&self.staged));
            key.extend_from_slice(&self.reshapes.to_le_bytes());
            for ((range, p, id), &casts) in self.runs.iter().zip(&run_casts) {
                // Blended 0 (in no depth pass), in the prepass 1, in
                // the maps too 2.
                let caster = u32::from(p.pass != Pass::Blend) + u32::from(casts);
                key.extend_from_slice(bytemuck::cast_slice(&[
                    range.start,
                    range.end,
                    id.0,
                    caster,
                ]));
            }
            if let Some(instances) = self.instances.buffer() {
                // Blended meshes cast no shadow.
                let casters: Vec<shadow_maps::DepthDraw<'_>> = self
                    .runs
                    .iter()
                    .zip(&run_casts)
                    .filter(|((_, p, _), _)| p.pass != Pass::Blend)
                    .filter_map(|((range, _, id), &casts)| {
                        let mesh = self.meshes.get(id.0 as usize)?.as_ref()?;
                        Some(shadow_maps::DepthDraw {
                            vertices: &mesh.vertices,
                            indices: &mesh.indices,
                            index_count: mesh.index_count,
                            instances: range.clone(),
                            casts,
                        })
                    })
                    .collect();
                drawn.draw_calls += self.shadow_maps.encode(
                    encoder,
                    &plan,
                    clip,
                    &self.shadow_key,
                    instances,
                    &casters,
                );
            }
        }

        if self.depth.as_ref().is_none_or(|(s, _)| *s != size) {
            let t = crate::render::texture_2d(
                device,
                "depth",
                size,
                DEPTH_FORMAT,
                wgpu::TextureUsages::RENDER_ATTACHMENT,
            );
            self.depth = Some((size, t.create_view(&Default::default())));
        }
        let Some((_, depth)) = &self.depth else {
            return drawn;
        };
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("3d"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: target,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(clear),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: depth,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(0.0),
                    store: wgpu::StoreOp::Discard,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        let Some(instances) = self.instances.buffer() else {
            return drawn;
        };
        #[cfg(feature = "shadows")]
        {
            let Some(group) = self.shadow_maps.group() else {
                return drawn;
            };
            pass.set_bind_group(2, group, &[]);
        }
        pass.set_vertex_buffer(1, instances.slice(..));
        for (k, (tile, &sun)) in self.tiles.iter().zip(&sun_slots).enumerate() {
            let [x, y, w, h] = tile.rect;
            pass.set_scissor_rect(x, y, w, h);
            pass.set_bind_group(0, &self.scene_groups[k], &[]);
            for ((range, pipeline, mesh_id), rect) in self.runs.iter().zip(&run_rects) {
                if rect.is_some_and(|r| !tiles::overlaps(&r, [x, y, x + w, y + h])) {
                    continue;
                }
                let Some(Some(mesh)) = self.meshes.get(mesh_id.0 as usize) else {
                    continue;
                };
                let key = tile_pipeline(*pipeline, tile.gpu.count[0] as u8, tile.shadowed, sun);
                let Some(p) = self.pipelines.get(&key) else {
                    continue;
                };
                pass.set_pipeline(p);
                pass.set_bind_group(1, &self.materials[mesh.material].bind_group, &[]);
                pass.set_vertex_buffer(0, mesh.vertices.slice(..));
                if let Some(extras) = &mesh.extras {
                    pass.set_vertex_buffer(2, extras.slice(..));
                }
                pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..mesh.index_count, 0, range.clone());
                drawn.draw_calls += 1;
            }
        }
        drawn
    }
}

/// Marks the cascades of `plan`'s suns that no shadow falls in (none
/// falls nearer or farther than `depths`, the camera's view depths; `None`
/// where it cannot say): the shader takes them as lit. Then marks as
/// unread the layers no pixel reads (those, and every layer when no
/// shadow falls `anywhere`): their maps are not drawn (each one a
/// software rasterizer would clear, texel by texel).
#[cfg(feature = "shadows")]
fn mark_unread(plan: &mut shadow_plan::ShadowPlan, depths: Option<(f32, f32)>, anywhere: bool) {
    if !anywhere {
        plan.unread = u32::MAX;
        return;
    }
    let Some((near, far)) = depths else {
        return;
    };
    let splits = plan.gpu.splits;
    for light in plan.gpu.lights.iter_mut().filter(|l| l.index[1] == 1) {
        let mut empty = 0;
        for c in 0..(light.index[2] as usize).min(4) {
            let from = if c == 0 {
                f32::NEG_INFINITY
            } else {
                splits[c - 1]
            };
            if far < from || near > splits[c] {
                empty |= 1 << c;
            }
        }
        light.index[3] = empty;
        plan.unread |= empty << light.index[0];
    }
}

/// The pipeline `key` is drawn with in a tile of `lights` lights, where
/// a shadow may fall (`shadowed`) or not, the hard sun its light `sun`
/// (its place plus one; 0 none).
fn tile_pipeline(key: Pipeline, lights: u8, shadowed: bool, sun: u8) -> Pipeline {
    let shadows = if shadowed {
        key.shadows
    } else {
        key.shadows.outside_shadows()
    };
    Pipeline {
        lights,
        shadows,
        sun: if shadows.hard_sun { sun } else { 0 },
        ..key
    }
}

/// Puts a frame's draws in the order they are drawn. Each is its
/// pipeline, the view-space z of its origin (looking down -z: more
/// negative is farther) and its index, whose mesh `mesh_of` gives.
/// Opaque and cut-out draws first, grouped by pipeline and mesh (one
/// instanced draw each) and nearest first within a group: the depth test
/// then turns away what they hide before it is shaded (on a software
/// rasterizer whole blocks of pixels; 1,000 cubes drawn far to near took
/// 8% more rasterizer time). Blended draws last, farthest first.
fn order_draws(scratch: &mut [(Pipeline, f32, usize)], mesh_of: impl Fn(usize) -> MeshId) {
    let blended = |p: &Pipeline| p.pass == Pass::Blend;
    scratch.sort_by(|a, b| {
        let (pa, pb) = (blended(&a.0), blended(&b.0));
        pa.cmp(&pb).then_with(|| {
            if pa {
                a.1.total_cmp(&b.1)
            } else {
                (a.0, mesh_of(a.2)).cmp(&(b.0, mesh_of(b.2)))
            }
        })
    });
    // Depth sorted group by group, on depth alone: cheap, and from one
    // frame to the next the order barely changes, which the stable sort
    // takes in one pass.
    let same = |a: &(Pipeline, f32, usize), b: &(Pipeline, f32, usize)| {
        !blended(&a.0) && (a.0, mesh_of(a.2)) == (b.0, mesh_of(b.2))
    };
    for group in scratch.chunk_by_mut(same) {
        if !blended(&group[0].0) {
            group.sort_by(|a, b| b.1.total_cmp(&a.1));
        }
    }
}

fn instance(d: &MeshDraw) -> Instance {
    let (m, t) = (d.world.matrix3, d.world.translation);
    let row = |i: usize| [m.x_axis[i], m.y_axis[i], m.z_axis[i], t[i]];
    Instance {
        rows: [row(0), row(1), row(2)],
        tint: d.tint.to_array(),
        highlight: if d.highlighted { 1.0 } else { 0.0 },
    }
}

fn scene(camera: &Camera3d, size: UVec2, lighting: &Lighting, lights: &[LightDraw]) -> SceneGpu {
    let mut s = SceneGpu {
        clip_from_world: camera.clip_from_world(size).to_cols_array_2d(),
        eye: camera.eye.extend(1.0).to_array(),
        // Exposed here, not per pixel (see mesh.wgsl's Scene).
        ambient: (lighting.ambient * lighting.exposure)
            .extend(lighting.exposure)
            .to_array(),
        ..Default::default()
    };
    for (n, l) in lights.iter().take(MAX_LIGHTS).enumerate() {
        let pos = l.position();
        let dir = l.direction();
        // See the shader's Light: one layout for every kind.
        let (position, cone) = match l.light.kind {
            LightKind::Directional => ((-dir).extend(0.0), [0.0, 0.0, 1.0, 0.0]),
            LightKind::Point => (pos.extend(1.0), [0.0, 0.0, 1.0, 0.0]),
            LightKind::Spot { inner, outer } => {
                let (ci, co) = (inner.cos(), outer.cos());
                (pos.extend(1.0), [co, 1.0 / (ci - co).max(1e-4), 0.0, 0.0])
            }
        };
        let inv_range2 = l.light.range.map_or(0.0, |r| 1.0 / (r * r));
        s.lights[n] = LightGpu {
            position: position.to_array(),
            direction: dir.extend(inv_range2).to_array(),
            color: {
                let c = l.light.color * (l.light.intensity * lighting.exposure);
                let to = -dir;
                half_words([c.x, c.y, c.z, to.x, to.y, to.z, 0.0, 0.0])
            },
            cone,
        };
    }
    s
}

#[cfg(test)]
mod tests {
    use super::order_draws;
    use crate::primitive::MeshId;
    use crate::render::mesh_pass::{Pass, Pipeline};

    /// Opaque draws grouped by pipeline and mesh, nearest first in each
    /// group; blended ones after them all, farthest first.
    #[test]
    fn draws_go_nearest_first_and_blended_farthest_first() {
        let opaque = Pipeline::default();
        let textured = Pipeline {
            features: 1,
            ..opaque
        };
        let blend = Pipeline {
            pass: Pass::Blend,
            ..opaque
        };
        // (pipeline, view z, index); the index's mesh is index / 10.
        let mut draws = vec![
            (blend, -2.0, 30),
            (opaque, -5.0, 10),
            (textured, -9.0, 0),
            (opaque, -1.0, 11),
            (blend, -4.0, 31),
            (opaque, -3.0, 12),
            (opaque, -0.5, 20),
            (textured, -2.0, 1),
        ];
        order_draws(&mut draws, |i| MeshId(i as u32 / 10));
        let order: Vec<usize> = draws.iter().map(|d| d.2).collect();
        assert_eq!(order, [11, 12, 10, 20, 1, 0, 31, 30]);
    }
}
