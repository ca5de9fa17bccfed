//! The display file's spatial index: every segment's world bounds (its
//! primitives' bounds under its composed transform) in a bounding-box
//! tree, one for the world and one for the screen layer, kept up to date
//! as segments are built, replaced, moved, re-parented and deleted, so
//! picking and view queries visit only what can be under them.
//!
//! Visibility and detectability do not move a segment in the index: the
//! query checks them, so hiding a thousand segments costs nothing here.
//!
//! A view draws the segments its rectangle meets and, always, those whose
//! place between ticks or whose reach the index cannot say: the screen
//! layer, meshes and lights (3D, placed by another camera), interpolated
//! segments and their descendants (drawn between two places), 2D shadow
//! casters (their shadows fall into view from outside it), and segments
//! whose bounds are not finite.

use glam::{Affine3A, Vec2};

use crate::mesh::Aabb;

use super::tree::Tree;
use super::{DisplayFile, OrderKey, SegmentId, order_key};
use crate::primitive::{Rect, to_affine2};

/// Where a segment is in the index.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(super) enum Place {
    /// Nowhere: it has no bounds (no primitives, or only meshes and
    /// lights).
    #[default]
    Nowhere,
    /// In its layer's tree, at this leaf, with these tight world bounds.
    Leaf(u32, Rect),
    /// In the list every query visits: its world bounds are not finite.
    Loose,
}

/// The trees and the list.
#[derive(Clone, Debug, Default)]
pub(super) struct Spatial {
    world: Tree<Rect>,
    screen: Tree<Rect>,
    /// Meshes' world boxes (see `solid.rs`).
    pub(super) meshes: Tree<Aabb>,
    loose: Vec<u32>,
    /// What every view draws (see the module's notes).
    pub(super) always: Vec<u32>,
}

const NOT_ALWAYS: u32 = u32::MAX;

impl Spatial {
    fn tree(&mut self, screen: bool) -> &mut Tree<Rect> {
        if screen {
            &mut self.screen
        } else {
            &mut self.world
        }
    }
}

impl DisplayFile {
    /// Brings `slot`'s place in the index, and its descendants', up to
    /// date with their bounds and transforms.
    pub(super) fn refresh(&mut self, slot: u32) {
        let mut stack: smallvec::SmallVec<[u32; 8]> = smallvec::smallvec![slot];
        while let Some(s) = stack.pop() {
            self.refresh_one(s);
            stack.extend(self.seg(s).children.iter().copied());
        }
    }

    fn refresh_one(&mut self, slot: u32) {
        if self.open == Some(slot) {
            // Indexed when it closes (a replacement never is: it is
            // invisible until it takes its original's place).
            return;
        }
        let seg = self.seg(slot);
        let (screen, place, placed_in_screen) =
            (seg.attributes.screen, seg.place, seg.placed_in_screen);
        let (transform, interpolated) = self.index_transform(slot);
        let bounds = seg
            .bounds
            .map(|b| b.grow(seg.reach).transformed(&to_affine2(&transform)));
        let unplaceable = self.place_solid(slot, &transform);
        let seg = self.seg(slot);
        let always = !seg.primitives.is_empty()
            && (screen
                || seg.lit
                || seg.solid_unknown
                || unplaceable
                || interpolated
                || seg.attributes.casts_shadow
                || bounds.is_some_and(|b| !b.is_finite()));
        self.set_always(slot, always);
        match bounds {
            None => self.unplace_bounds(slot),
            Some(b) if !b.is_finite() => {
                if place != Place::Loose {
                    self.unplace_bounds(slot);
                    self.spatial.loose.push(slot);
                    self.seg_mut(slot).place = Place::Loose;
                }
            }
            Some(b) => {
                // Grown by a hair, so the point a pick maps into the
                // segment's local bounds is never outside its world box
                // by a rounding error.
                let extent = (b.max - b.min).max_element();
                let scale = b.min.abs().max(b.max.abs()).max_element();
                let b = b.grow(1e-5 * (extent + scale) + f32::MIN_POSITIVE);
                let leaf = match place {
                    Place::Leaf(leaf, was) if placed_in_screen == screen => {
                        self.spatial.tree(screen).update(leaf, b, &was);
                        leaf
                    }
                    _ => {
                        self.unplace_bounds(slot);
                        self.spatial.tree(screen).insert(slot, b)
                    }
                };
                let seg = self.seg_mut(slot);
                seg.place = Place::Leaf(leaf, b);
                seg.placed_in_screen = screen;
            }
        }
    }

    /// Puts a segment in the list every view draws, or takes it out.
    fn set_always(&mut self, slot: u32, always: bool) {
        let at = self.seg(slot).always_at;
        if always == (at != NOT_ALWAYS) {
            return;
        }
        if always {
            self.seg_mut(slot).always_at = self.spatial.always.len() as u32;
            self.spatial.always.push(slot);
        } else {
            self.spatial.always.swap_remove(at as usize);
            if let Some(&moved) = self.spatial.always.get(at as usize) {
                self.seg_mut(moved).always_at = at;
            }
            self.seg_mut(slot).always_at = NOT_ALWAYS;
        }
    }

    /// Takes a segment out of the index.
    pub(super) fn unplace(&mut self, slot: u32) {
        self.set_always(slot, false);
        self.unplace_bounds(slot);
        self.unplace_solid(slot);
    }

    /// Takes a segment's bounds out of the index (its place is left for
    /// the caller to set).
    fn unplace_bounds(&mut self, slot: u32) {
        let seg = self.seg(slot);
        match seg.place {
            Place::Nowhere => {}
            Place::Leaf(leaf, _) => {
                let screen = seg.placed_in_screen;
                self.spatial.tree(screen).remove(leaf);
            }
            Place::Loose => {
                if let Some(i) = self.spatial.loose.iter().position(|&s| s == slot) {
                    self.spatial.loose.swap_remove(i);
                }
            }
        }
        self.seg_mut(slot).place = Place::Nowhere;
    }

    /// The segment's transform composed with its ancestors', visible or
    /// not (where the index keeps it), and whether it or an ancestor is
    /// interpolated.
    fn index_transform(&self, slot: u32) -> (Affine3A, bool) {
        let a = &self.seg(slot).attributes;
        let (mut transform, mut interpolated) = (a.transform, a.interpolated);
        let mut cursor = self.parent_of(slot);
        while let Some(p) = cursor {
            let a = &self.seg(p).attributes;
            transform = a.transform * transform;
            interpolated |= a.interpolated;
            cursor = self.parent_of(p);
        }
        (transform, interpolated)
    }

    /// The open segment's world bounds, for queries while it is built.
    fn open_bounds(&self) -> Option<(u32, Rect)> {
        let slot = self.open?;
        let seg = self.seg(slot);
        let b = seg.bounds?.grow(seg.reach);
        Some((
            slot,
            b.transformed(&to_affine2(&self.index_transform(slot).0)),
        ))
    }

    /// The segments of one layer whose boxes `hits` accepts (the loose
    /// ones and the open one always), in no order.
    fn candidates(&self, screen: bool, hits: impl Fn(&Rect) -> bool) -> Vec<u32> {
        let tree = if screen {
            &self.spatial.screen
        } else {
            &self.spatial.world
        };
        let mut found = Vec::new();
        tree.query(&hits, |slot| {
            if let Place::Leaf(_, tight) = self.seg(slot).place
                && hits(&tight)
            {
                found.push(slot);
            }
        });
        found.extend(
            self.spatial
                .loose
                .iter()
                .copied()
                .filter(|&s| self.seg(s).attributes.screen == screen),
        );
        if let Some((slot, b)) = self.open_bounds()
            && self.seg(slot).attributes.screen == screen
            && (hits(&b) || !b.is_finite())
        {
            found.push(slot);
        }
        found
    }

    pub(super) fn key_of(&self, slot: u32) -> OrderKey {
        let seg = self.seg(slot);
        order_key(&seg.attributes, seg.born)
    }

    /// Candidates in drawing order.
    fn in_order(&self, mut slots: Vec<u32>) -> Vec<u32> {
        slots.sort_unstable_by_key(|&s| self.key_of(s));
        slots
    }

    /// The topmost segment of one layer under `p`: the index's
    /// candidates tried from the top down.
    pub(super) fn pick_in(&self, screen: bool, p: Vec2) -> Option<&str> {
        let candidates = self.in_order(self.candidates(screen, |b| b.contains(p)));
        candidates
            .into_iter()
            .rev()
            .find(|&slot| self.hits_point(slot, screen, p))
            .map(|slot| &*self.seg(slot).name)
    }

    /// The visible world segments whose world bounds meet `rect`, in
    /// drawing order: what a view of `rect` needs to draw, or what lies
    /// in a selection box. Bounds are boxes: a segment may be listed
    /// whose primitives only come near.
    ///
    /// ```
    /// use zoetrope::glam::Vec2;
    /// use zoetrope::{Color, DisplayFile, Primitive, Rect};
    ///
    /// let mut file = DisplayFile::new();
    /// for i in 0..1000 {
    ///     let at = Vec2::new(i as f32 * 10.0, 0.0);
    ///     file.put(&format!("tree{i}"), [Primitive::circle(at, 4.0, Color::WHITE)]);
    /// }
    /// let view = Rect { min: Vec2::new(95.0, -5.0), max: Vec2::new(125.0, 5.0) };
    /// let names: Vec<_> = file.query_rect(view).iter().map(|&id| file.name(id).unwrap()).collect();
    /// assert_eq!(names, ["tree10", "tree11", "tree12"]);
    /// ```
    pub fn query_rect(&self, rect: Rect) -> Vec<SegmentId> {
        let meets = |b: &Rect| b.meets(&rect);
        self.in_order(self.candidates(false, meets))
            .into_iter()
            .filter(|&slot| self.world(slot, 1.0).is_some())
            .map(|slot| self.handle(slot))
            .collect()
    }

    /// A segment's transform composed with its ancestors' (where it is in
    /// the world, drawn or not); `None` for no such segment.
    pub fn world_transform(&self, segment: impl super::SegmentKey) -> Option<Affine3A> {
        let slot = segment.slot_in(self).ok()?;
        Some(self.index_transform(slot).0)
    }

    /// The visible segments a view of the world rectangle `view` draws,
    /// in drawing order, `alpha` of the way through the tick: those the
    /// rectangle meets, those whose meshes' world box `solids` accepts,
    /// and those every view draws.
    pub(crate) fn visible_in(
        &self,
        alpha: f32,
        view: Rect,
        solids: impl Fn(&Aabb) -> bool,
    ) -> impl Iterator<Item = super::SegmentView<'_>> + '_ {
        let meets = |b: &Rect| b.meets(&view);
        let mut slots = Vec::new();
        self.spatial.world.query(meets, |slot| {
            let seg = self.seg(slot);
            if let Place::Leaf(_, tight) = seg.place
                && seg.always_at == NOT_ALWAYS
                && meets(&tight)
            {
                slots.push(slot);
            }
        });
        self.spatial.meshes.query(&solids, |slot| {
            let seg = self.seg(slot);
            // Not twice: a segment the rectangle took already.
            let taken = matches!(seg.place, Place::Leaf(_, tight) if meets(&tight));
            if let Some((_, tight)) = seg.place_3d
                && seg.always_at == NOT_ALWAYS
                && !taken
                && solids(&tight)
            {
                slots.push(slot);
            }
        });
        slots.extend_from_slice(&self.spatial.always);
        // The open segment, not indexed yet, is drawn as it is.
        slots.extend(self.open);
        let slots = self.in_order(slots);
        slots
            .into_iter()
            .filter_map(move |slot| self.view(slot, alpha))
    }

    /// The visible world segment whose world box is nearest to `p`, and
    /// the distance.
    pub(super) fn nearest_in_world(&self, p: Vec2) -> Option<(u32, f32)> {
        let tight = |slot| match self.seg(slot).place {
            Place::Leaf(_, tight) => Some(tight),
            _ => None,
        };
        self.nearest_in(
            &self.spatial.world,
            |b| (p - p.clamp(b.min, b.max)).length(),
            tight,
        )
    }

    /// The visible segment of `tree` whose tight box (`tight`) is nearest
    /// by `distance`, and the distance; of two as near, the first in
    /// drawing order.
    pub(super) fn nearest_in<B: super::tree::TreeBox>(
        &self,
        tree: &Tree<B>,
        distance: impl Fn(&B) -> f32,
        tight: impl Fn(u32) -> Option<B>,
    ) -> Option<(u32, f32)> {
        let mut best: Option<(u32, f32)> = None;
        tree.nearest_first(
            f32::INFINITY,
            |b| Some(distance(b)),
            |slot| {
                let b = tight(slot)?;
                self.world(slot, 1.0)?;
                let d = distance(&b);
                let nearer = best.is_none_or(|(was, bd)| {
                    d < bd || d == bd && self.key_of(slot) < self.key_of(was)
                });
                if nearer {
                    best = Some((slot, d));
                }
                Some(d)
            },
        );
        best
    }

    /// The visible lights, with their segments' world transforms `alpha`
    /// of the way through the tick (what a frame will light with, known
    /// before it is encoded).
    pub(crate) fn lights_at(
        &self,
        alpha: f32,
    ) -> impl Iterator<Item = (Affine3A, crate::primitive::Light)> + '_ {
        self.spatial
            .always
            .iter()
            .filter(|&&s| self.seg(s).lit)
            .filter_map(move |&s| self.view(s, alpha))
            .flat_map(|v| {
                v.primitives.iter().filter_map(move |p| match p {
                    crate::primitive::Primitive::Light(l) => Some((v.transform, *l)),
                    _ => None,
                })
            })
    }

    /// True when `slot` is visible, detectable, in the layer and has a
    /// primitive under `p`: the exact test after the index's.
    pub(super) fn hits_point(&self, slot: u32, screen: bool, p: Vec2) -> bool {
        let seg = self.seg(slot);
        if !seg.attributes.detectable || seg.attributes.screen != screen {
            return false;
        }
        let Some(bounds) = seg.bounds else {
            return false;
        };
        let Some((transform, _, _)) = self.world(slot, 1.0) else {
            return false;
        };
        let local = to_affine2(&transform).inverse().transform_point2(p);
        local.is_finite()
            && bounds.contains(local)
            && seg.primitives.iter().any(|prim| prim.contains(local))
    }
}
