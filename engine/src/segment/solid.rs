//! Meshes in the spatial index: each mesh's bounds in its own space (the
//! file learns them from whoever registers the mesh), each segment's
//! meshes' box in world space in a tree of 3D boxes, and the queries it
//! serves: rays (picking), points (nearest) and a 3D view's volume.
//!
//! A segment holding a mesh whose bounds the file does not know, or
//! whose world box is not finite, stays on the list every view draws and
//! every ray tries: correct, only not found any faster. Skinned and
//! morphing parts are left so (their shape moves past any box of their
//! rest pose).

use glam::{Vec2, Vec3};

use super::{DisplayFile, Segment, SegmentId};
use crate::mesh::{Aabb, MeshGeometry, MeshStore, ray_box, ray_mesh};
use crate::primitive::{MeshId, Primitive};

/// What one primitive adds to its segment's meshes' box.
pub(super) enum Solid {
    /// Nothing: not a mesh.
    None,
    /// A mesh with these bounds in the segment's space.
    Known(Aabb),
    /// A mesh the file knows no bounds of.
    Unknown,
}

impl Solid {
    pub(super) fn add_to(self, seg: &mut Segment) {
        match self {
            Solid::None => {}
            Solid::Known(b) => {
                seg.solid = Some(seg.solid.map_or(b, |s| s.union(b)));
            }
            Solid::Unknown => seg.solid_unknown = true,
        }
    }
}

/// True when both corners are finite.
fn finite(b: &Aabb) -> bool {
    b.min.is_finite() && b.max.is_finite()
}

impl DisplayFile {
    /// Tells the file the bounds of mesh `mesh` in its own space, so the
    /// segments drawing it are found by rays and culled by 3D views
    /// through the spatial index; until then they are tried by every ray
    /// and drawn by every view. [`ModelMeshes::instantiate`](crate::model::ModelMeshes::instantiate)
    /// tells it for the rigid parts it places; a game that gives a mesh a
    /// new shape ([`Renderer::reshape_mesh`](crate::Renderer::reshape_mesh))
    /// tells it again, or calls [`forget_mesh_bounds`](Self::forget_mesh_bounds).
    /// Telling it what it knows costs a lookup; a change brings every
    /// segment that draws the mesh up to date (a pass over the file).
    pub fn set_mesh_bounds(&mut self, mesh: MeshId, bounds: Aabb) {
        if self.mesh_bounds.get(&mesh) == Some(&bounds) {
            return;
        }
        self.mesh_bounds.insert(mesh, bounds);
        self.resolve_meshes(|m| m == mesh);
    }

    /// Forgets mesh `mesh`'s bounds: the segments drawing it are tried by
    /// every ray and drawn by every view from now on (for a mesh whose
    /// shape changes every frame).
    pub fn forget_mesh_bounds(&mut self, mesh: MeshId) {
        if self.mesh_bounds.remove(&mesh).is_some() {
            self.resolve_meshes(|m| m == mesh);
        }
    }

    /// Tells the file the bounds of every mesh in `meshes` (one pass over
    /// the file for all that changed).
    pub fn learn_meshes(&mut self, meshes: &MeshStore) {
        let mut changed = Vec::new();
        for i in 0..meshes.len() as u32 {
            let id = MeshId(i);
            if let Some(g) = meshes.get(id)
                && self.mesh_bounds.get(&id) != Some(&g.bounds)
            {
                self.mesh_bounds.insert(id, g.bounds);
                changed.push(id);
            }
        }
        if !changed.is_empty() {
            changed.sort_unstable();
            self.resolve_meshes(|m| changed.binary_search(&m).is_ok());
        }
    }

    /// The bounds the file knows of `mesh`.
    pub fn mesh_bounds(&self, mesh: MeshId) -> Option<Aabb> {
        self.mesh_bounds.get(&mesh).copied()
    }

    /// What `prim` adds to its segment's meshes' box.
    pub(super) fn solid_of(&self, prim: &Primitive) -> Solid {
        let Primitive::Mesh {
            mesh, transform, ..
        } = prim
        else {
            return Solid::None;
        };
        match self.mesh_bounds.get(mesh) {
            // An empty mesh draws nothing: nothing to place.
            Some(b) if b.is_empty() => Solid::None,
            Some(b) => Solid::Known(b.transformed(transform)),
            None => Solid::Unknown,
        }
    }

    /// Works out again the meshes' boxes of the segments drawing a mesh
    /// `changed` accepts, and brings their places up to date.
    fn resolve_meshes(&mut self, changed: impl Fn(MeshId) -> bool) {
        for slot in 0..self.slots.len() as u32 {
            let Some(seg) = self.slots[slot as usize].segment.as_ref() else {
                continue;
            };
            let draws = seg
                .primitives
                .iter()
                .any(|p| matches!(p, Primitive::Mesh { mesh, .. } if changed(*mesh)));
            if !draws {
                continue;
            }
            let solids: Vec<Solid> = seg.primitives.iter().map(|p| self.solid_of(p)).collect();
            let revision = self.bump();
            let seg = self.seg_mut(slot);
            seg.solid = None;
            seg.solid_unknown = false;
            for s in solids {
                s.add_to(seg);
            }
            seg.revision = revision;
            self.refresh(slot);
        }
    }

    /// Puts `slot`'s meshes' world box (under `transform`) in the tree,
    /// or takes it out; true when the box cannot be placed (not finite:
    /// the segment goes on the list every view draws).
    pub(super) fn place_solid(&mut self, slot: u32, transform: &glam::Affine3A) -> bool {
        let seg = self.seg(slot);
        let world = seg.solid.map(|b| b.transformed(transform));
        match world {
            Some(b) if finite(&b) => {
                // Grown by a hair, as the 2D boxes are (spatial.rs).
                let extent = (b.max - b.min).max_element();
                let scale = b.min.abs().max(b.max.abs()).max_element();
                let hair = 1e-5 * (extent + scale) + f32::MIN_POSITIVE;
                let b = Aabb {
                    min: b.min - hair,
                    max: b.max + hair,
                };
                let leaf = match seg.place_3d {
                    Some((leaf, was)) => {
                        self.spatial.meshes.update(leaf, b, &was);
                        leaf
                    }
                    None => self.spatial.meshes.insert(slot, b),
                };
                self.seg_mut(slot).place_3d = Some((leaf, b));
                false
            }
            other => {
                self.unplace_solid(slot);
                other.is_some()
            }
        }
    }

    /// Takes `slot`'s meshes' box out of the tree.
    pub(super) fn unplace_solid(&mut self, slot: u32) {
        if let Some((leaf, _)) = self.seg_mut(slot).place_3d.take() {
            self.spatial.meshes.remove(leaf);
        }
    }

    /// The box round the world boxes of the visible meshes whose boxes
    /// `within` accepts, and whether a visible segment draws meshes whose
    /// place the index cannot say (on the list every view draws).
    pub(crate) fn meshes_within(&self, within: impl Fn(&Aabb) -> bool) -> (Option<Aabb>, bool) {
        let mut found: Option<Aabb> = None;
        self.spatial.meshes.query(&within, |slot| {
            if let Some((_, tight)) = self.seg(slot).place_3d
                && within(&tight)
                && self.world(slot, 1.0).is_some()
            {
                found = Some(found.map_or(tight, |f| f.union(tight)));
            }
        });
        let unknown = self
            .spatial
            .always
            .iter()
            .copied()
            .chain(self.open)
            .any(|s| {
                let seg = self.seg(s);
                (seg.solid_unknown || seg.solid.is_some()) && self.world(s, 1.0).is_some()
            });
        (found, unknown)
    }

    /// True when a visible segment has a mesh in the tree (where a view
    /// that drew none of them has left one out). Stops at the first.
    /// A file without meshes answers at once: the tree's leaves are
    /// walked, not the file's segments.
    pub(crate) fn any_visible_mesh(&self) -> bool {
        self.spatial
            .meshes
            .items()
            .any(|slot| self.world(slot, 1.0).is_some())
    }

    /// Where a ray from `origin` along `dir` first hits `slot`'s meshes,
    /// within `max`, if the segment is visible and detectable.
    fn ray_hits(
        &self,
        slot: u32,
        (origin, dir): (Vec3, Vec3),
        meshes: &MeshStore,
        max: f32,
    ) -> Option<f32> {
        let seg = self.seg(slot);
        if !seg.attributes.detectable || !seg.solid_unknown && seg.solid.is_none() {
            return None;
        }
        let (seg_t, _, _) = self.world(slot, 1.0)?;
        let mut best: Option<f32> = None;
        for prim in &seg.primitives {
            let Primitive::Mesh {
                mesh, transform, ..
            } = prim
            else {
                continue;
            };
            let Some(geometry): Option<&MeshGeometry> = meshes.get(*mesh) else {
                continue;
            };
            let to_local = (seg_t * *transform).inverse();
            let (o, d) = (
                to_local.transform_point3(origin),
                to_local.transform_vector3(dir),
            );
            if !o.is_finite() || !d.is_finite() {
                continue;
            }
            // The same parameter t along the local ray is the same point
            // on the world ray: distances compare directly.
            if let Some(t) = ray_mesh(o, d, geometry, best.unwrap_or(max)) {
                best = Some(best.map_or(t, |b| b.min(t)));
            }
        }
        best
    }

    /// The segments a ray can hit that the tree does not hold: those on
    /// the list every view draws (unknown or unplaceable bounds) and the
    /// open one.
    fn unplaced_solids(&self) -> impl Iterator<Item = u32> + '_ {
        self.spatial
            .always
            .iter()
            .copied()
            .chain(self.open)
            .filter(|&s| self.seg(s).place_3d.is_none())
    }

    /// The visible, detectable segment whose meshes the ray hits first,
    /// and where (see [`pick_ray`](Self::pick_ray)): nearest boxes first
    /// through the tree, stopping at the first box beyond the best hit.
    /// On equal distances the one first in drawing order wins.
    pub(super) fn first_ray_hit(
        &self,
        ray: (Vec3, Vec3),
        meshes: &MeshStore,
    ) -> Option<(u32, f32)> {
        let mut best: Option<(u32, f32)> = None;
        let consider = |slot: u32, t: f32, best: &mut Option<(u32, f32)>| {
            let better = match *best {
                None => true,
                Some((b, bt)) => t < bt || t == bt && self.key_of(slot) < self.key_of(b),
            };
            if better {
                *best = Some((slot, t));
            }
        };
        for slot in self.unplaced_solids() {
            let max = best.map_or(f32::INFINITY, |b| b.1);
            if let Some(t) = self.ray_hits(slot, ray, meshes, max) {
                consider(slot, t, &mut best);
            }
        }
        let (o, d) = ray;
        let limit = best.map_or(f32::INFINITY, |b| b.1);
        let best = std::cell::Cell::new(best);
        self.spatial.meshes.nearest_first(
            limit,
            |b| ray_box(o, d, b, f32::INFINITY),
            |slot| {
                let (_, tight) = self.seg(slot).place_3d?;
                let mut now = best.get();
                let max = now.map_or(f32::INFINITY, |b| b.1);
                ray_box(o, d, &tight, max)?;
                let t = self.ray_hits(slot, ray, meshes, max)?;
                consider(slot, t, &mut now);
                best.set(now);
                Some(t)
            },
        );
        best.get()
    }

    /// Every visible, detectable segment whose meshes a ray from `origin`
    /// along `dir` hits, nearest first, with the distance along the ray
    /// to its first hit (in units of `dir`'s length): what a bullet
    /// passes through, or everything under the cursor. Only segments
    /// whose boxes the ray meets are tried.
    ///
    /// ```
    /// use zoetrope::glam::{Affine3A, Vec3};
    /// use zoetrope::mesh::{MeshGeometry, MeshStore};
    /// use zoetrope::model::MeshPart;
    /// use zoetrope::{Color, DisplayFile, Primitive};
    ///
    /// let cube = MeshPart::cube(0.5);
    /// let mut store = MeshStore::default();
    /// let mesh = store.add(MeshGeometry {
    ///     positions: cube.positions.clone(),
    ///     indices: cube.indices.clone(),
    ///     bounds: cube.bounds,
    /// });
    /// let mut file = DisplayFile::new();
    /// file.set_mesh_bounds(mesh, cube.bounds);
    /// for i in 0..3 {
    ///     let name = format!("crate{i}");
    ///     file.put(&name, [Primitive::Mesh { mesh, transform: Affine3A::IDENTITY, tint: Color::WHITE }]);
    ///     file.set_transform(&name, Affine3A::from_translation(Vec3::new(0.0, 0.0, -3.0 * i as f32)))?;
    /// }
    /// let hits = file.query_ray(Vec3::new(0.0, 0.0, 5.0), Vec3::NEG_Z, &store);
    /// let names: Vec<_> = hits.iter().map(|&(id, _)| file.name(id).unwrap()).collect();
    /// assert_eq!(names, ["crate0", "crate1", "crate2"]);
    /// assert!((hits[0].1 - 4.5).abs() < 1e-4);
    /// # Ok::<(), zoetrope::SegmentError>(())
    /// ```
    pub fn query_ray(&self, origin: Vec3, dir: Vec3, meshes: &MeshStore) -> Vec<(SegmentId, f32)> {
        let mut slots: Vec<u32> = self.unplaced_solids().collect();
        self.spatial.meshes.query(
            |b| ray_box(origin, dir, b, f32::INFINITY).is_some(),
            |slot| {
                if let Some((_, tight)) = self.seg(slot).place_3d
                    && ray_box(origin, dir, &tight, f32::INFINITY).is_some()
                {
                    slots.push(slot);
                }
            },
        );
        slots.sort_unstable();
        slots.dedup();
        let mut hits: Vec<(u32, f32)> = slots
            .into_iter()
            .filter_map(|s| {
                let t = self.ray_hits(s, (origin, dir), meshes, f32::INFINITY)?;
                Some((s, t))
            })
            .collect();
        hits.sort_by(|a, b| {
            a.1.total_cmp(&b.1)
                .then(self.key_of(a.0).cmp(&self.key_of(b.0)))
        });
        hits.into_iter().map(|(s, t)| (self.handle(s), t)).collect()
    }

    /// The visible segment whose meshes' world box is nearest to `p`,
    /// and the distance to it (0 inside): the nearest tree to the
    /// player. Only meshes whose bounds the file knows take part.
    pub fn nearest_solid(&self, p: Vec3) -> Option<(SegmentId, f32)> {
        let distance = |b: &Aabb| (p - p.clamp(b.min, b.max)).length();
        let tight = |slot| self.seg(slot).place_3d.map(|(_, b)| b);
        self.nearest_in(&self.spatial.meshes, distance, tight)
            .map(|(s, d)| (self.handle(s), d))
    }

    /// The visible world segment whose 2D world bounds are nearest to
    /// `p`, and the distance to them (0 inside): the nearest tile, coin
    /// or enemy. Segments whose bounds are not finite do not take part.
    ///
    /// ```
    /// use zoetrope::glam::Vec2;
    /// use zoetrope::{Color, DisplayFile, Primitive};
    ///
    /// let mut file = DisplayFile::new();
    /// for i in 0..100 {
    ///     let at = Vec2::new(i as f32 * 10.0, 0.0);
    ///     file.put(&format!("coin{i}"), [Primitive::circle(at, 1.0, Color::WHITE)]);
    /// }
    /// let (id, d) = file.nearest(Vec2::new(424.0, 3.0)).unwrap();
    /// assert_eq!(file.name(id), Some("coin42"));
    /// assert!((d - Vec2::new(3.0, 2.0).length()).abs() < 1e-2);
    /// ```
    pub fn nearest(&self, p: Vec2) -> Option<(SegmentId, f32)> {
        self.nearest_in_world(p).map(|(s, d)| (self.handle(s), d))
    }
}
