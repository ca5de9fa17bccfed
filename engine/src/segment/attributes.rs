//! The attributes GKS lets a program set on a segment.

use glam::{Affine3A, Vec3};

use super::{DisplayFile, Result, SegmentError, SegmentKey, order_key};
use crate::primitive::Color;

/// The attributes of a segment that GKS lets a program set.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Attributes {
    /// Drawn at all. A hidden segment's descendants are hidden too.
    pub visible: bool,
    /// Drawn with a highlight (an outline the renderer chooses).
    pub highlighted: bool,
    /// Drawing order: higher priorities are drawn later, on top; equal
    /// priorities are drawn in creation order.
    pub priority: i32,
    /// Can be picked.
    pub detectable: bool,
    /// Segment transformation, applied after the parent's (if any).
    pub transform: Affine3A,
    /// Multiplies the colour of every primitive (and of the descendants'):
    /// white leaves them as they are; alpha fades the segment.
    pub tint: Color,
    /// Drawn between where it was at the start of the last tick and where
    /// it is now, by the frame's alpha, so it moves smoothly on displays
    /// faster than the tick rate (see [`DisplayFile::begin_tick`]). Its
    /// descendants follow.
    pub interpolated: bool,
    /// In the screen layer: drawn after every world segment, in
    /// virtual-screen pixels that ignore the camera's pan, zoom and tilt,
    /// scaled by whole numbers so text and pixel art stay crisp at any
    /// window size ([`Camera2d::screen_layer`](crate::Camera2d::screen_layer)
    /// says where it lands). For HUDs, menus and speech. Priorities order
    /// the layer's segments among themselves. Picked by
    /// [`DisplayFile::pick_screen`], not [`DisplayFile::pick`]. Not
    /// inherited: a child follows its parent's transform but lives in its
    /// own layer.
    pub screen: bool,
    /// Casts 2D shadows: its polygons, polylines and shapes by their
    /// area, its sprites by their alpha (where it is at least half), block
    /// the lights of the renderer's shadow pass (the `shadows` feature).
    /// World segments only; not inherited. (In 3D every opaque and
    /// cut-out mesh casts; see `Renderer::shadows_3d`.)
    pub casts_shadow: bool,
}

impl Attributes {
    /// The default attributes, in the [screen layer](Self::screen): for a
    /// HUD segment made with [`DisplayFile::put`].
    pub fn screen_layer() -> Attributes {
        Attributes {
            screen: true,
            ..Attributes::default()
        }
    }
}

impl Default for Attributes {
    fn default() -> Self {
        Attributes {
            visible: true,
            highlighted: false,
            priority: 0,
            detectable: true,
            transform: Affine3A::IDENTITY,
            tint: Color::WHITE,
            interpolated: false,
            screen: false,
            casts_shadow: false,
        }
    }
}

/// The transform placing a thing at `eye` with its −Z towards `target`
/// (see [`DisplayFile::look_at`]).
pub(crate) fn looking_at(eye: Vec3, target: Vec3) -> Affine3A {
    let forward = target - eye;
    if !forward.is_finite() || forward.length_squared() < 1e-12 {
        return Affine3A::from_translation(eye);
    }
    let forward = forward.normalize();
    let up = if forward.cross(Vec3::Y).length_squared() < 1e-6 {
        Vec3::Z
    } else {
        Vec3::Y
    };
    // Its −Z (lights', cameras' forward) onto the way to the target, its
    // +Y onto as much of up as that leaves.
    glam::camera::model::look_to_affine3a(eye, forward, up, Vec3::NEG_Z, Vec3::Y)
}

impl DisplayFile {
    /// A live segment's attributes (what [`row`](Self::row) reports,
    /// without finding its start).
    pub fn attributes(&self, segment: impl SegmentKey) -> Option<Attributes> {
        let slot = self.lookup(segment).ok()?;
        Some(self.seg(slot).attributes)
    }

    /// Shows or hides a segment (and with it its descendants).
    pub fn set_visibility(&mut self, segment: impl SegmentKey, visible: bool) -> Result<()> {
        let slot = self.lookup(segment)?;
        self.update_attributes(slot, |a| a.visible = visible);
        Ok(())
    }

    /// Turns a segment's highlight on or off.
    pub fn set_highlighting(&mut self, segment: impl SegmentKey, highlighted: bool) -> Result<()> {
        let slot = self.lookup(segment)?;
        self.update_attributes(slot, |a| a.highlighted = highlighted);
        Ok(())
    }

    /// Makes a segment pickable or not.
    pub fn set_detectability(&mut self, segment: impl SegmentKey, detectable: bool) -> Result<()> {
        let slot = self.lookup(segment)?;
        self.update_attributes(slot, |a| a.detectable = detectable);
        Ok(())
    }

    /// Sets a segment's tint (see [`Attributes::tint`]).
    pub fn set_tint(&mut self, segment: impl SegmentKey, tint: Color) -> Result<()> {
        let slot = self.lookup(segment)?;
        self.update_attributes(slot, |a| a.tint = tint);
        Ok(())
    }

    /// Makes a segment cast 2D shadows or not (see
    /// [`Attributes::casts_shadow`]).
    pub fn set_casts_shadow(&mut self, segment: impl SegmentKey, casts: bool) -> Result<()> {
        let slot = self.lookup(segment)?;
        self.update_attributes(slot, |a| a.casts_shadow = casts);
        Ok(())
    }

    /// Sets a segment's transformation.
    pub fn set_transform(&mut self, segment: impl SegmentKey, transform: Affine3A) -> Result<()> {
        let slot = self.lookup(segment)?;
        self.update_attributes(slot, |a| a.transform = transform);
        Ok(())
    }

    /// Places a segment at `eye`, turned so its −Z (where lights shine
    /// and cameras look) points at `target` and its +Y is as near up
    /// (+Y, or +Z when looking straight up or down) as that allows; its
    /// scale is lost. `eye == target` keeps it unturned.
    ///
    /// ```
    /// use zoetrope::glam::Vec3;
    /// use zoetrope::{DisplayFile, Light, LightKind, Primitive};
    ///
    /// let mut file = DisplayFile::new();
    /// file.put("lamp", [Primitive::Light(Light::new(LightKind::Spot { inner: 0.3, outer: 0.5 }, 40.0))]);
    /// file.look_at("lamp", Vec3::new(0.0, 4.0, 2.0), Vec3::ZERO)?;
    /// let t = file.row("lamp").unwrap().attributes.transform;
    /// let down = t.transform_vector3(Vec3::NEG_Z);
    /// assert!((down - Vec3::new(0.0, -4.0, -2.0).normalize()).length() < 1e-6);
    /// # Ok::<(), zoetrope::SegmentError>(())
    /// ```
    pub fn look_at(&mut self, segment: impl SegmentKey, eye: Vec3, target: Vec3) -> Result<()> {
        self.set_transform(segment, looking_at(eye, target))
    }

    /// Marks a segment as drawn between ticks (see
    /// [`Attributes::interpolated`]); it starts from where it is.
    pub fn set_interpolated(&mut self, segment: impl SegmentKey, interpolated: bool) -> Result<()> {
        let slot = self.lookup(segment)?;
        self.update_attributes(slot, |a| a.interpolated = interpolated);
        self.seg_mut(slot).previous = None;
        Ok(())
    }

    /// Starts a fixed step: every interpolated segment remembers its
    /// transform, and frames drawn until the next tick blend from there to
    /// wherever the step moves it. Call it first in every update; without
    /// it, interpolated segments are drawn where they are. O(segments).
    ///
    /// ```
    /// use zoetrope::glam::{Affine3A, Vec3};
    /// use zoetrope::DisplayFile;
    ///
    /// let mut file = DisplayFile::new();
    /// file.create("ball")?;
    /// file.close()?;
    /// file.set_interpolated("ball", true)?;
    /// for x in [0.0, 10.0] {
    ///     file.begin_tick();
    ///     file.set_transform("ball", Affine3A::from_translation(Vec3::new(x, 0.0, 0.0)))?;
    /// }
    /// // A quarter of a step after the second tick: a quarter of the way.
    /// let drawn = file.visible_at(0.25).next().unwrap().transform;
    /// assert_eq!(drawn.translation.x, 2.5);
    /// # Ok::<(), zoetrope::SegmentError>(())
    /// ```
    pub fn begin_tick(&mut self) {
        for seg in self.slots.iter_mut().filter_map(|s| s.segment.as_mut()) {
            if seg.attributes.interpolated {
                seg.previous = Some(seg.attributes.transform);
            }
        }
    }

    /// Segment `name`'s own transform as frames draw it `alpha` of the
    /// way through the tick (see [`begin_tick`](Self::begin_tick)): where
    /// it is, unless it is interpolated. `None` for no such segment.
    pub fn drawn_transform(&self, segment: impl SegmentKey, alpha: f32) -> Option<Affine3A> {
        let slot = self.lookup(segment).ok()?;
        Some(self.seg(slot).drawn_transform(alpha))
    }

    /// Draws a segment where it is until the next tick, not on its way
    /// there: call it after a teleport, so frames do not show the jump.
    pub fn snap(&mut self, segment: impl SegmentKey) -> Result<()> {
        let slot = self.lookup(segment)?;
        self.seg_mut(slot).previous = None;
        Ok(())
    }

    /// Sets a segment's priority (higher is drawn on top).
    pub fn set_priority(&mut self, segment: impl SegmentKey, priority: i32) -> Result<()> {
        let slot = self.lookup(segment)?;
        self.reorder(slot, |a| a.priority = priority);
        Ok(())
    }

    /// Moves a segment into the screen layer or back into the world (see
    /// [`Attributes::screen`]).
    pub fn set_screen(&mut self, segment: impl SegmentKey, screen: bool) -> Result<()> {
        let slot = self.lookup(segment)?;
        self.reorder(slot, |a| a.screen = screen);
        Ok(())
    }

    /// Sets all of a segment's attributes at once.
    pub fn set_attributes(
        &mut self,
        segment: impl SegmentKey,
        attributes: Attributes,
    ) -> Result<()> {
        let slot = self.lookup(segment)?;
        self.reorder(slot, |a| *a = attributes);
        Ok(())
    }

    /// Changes attributes that decide drawing order, and the order with them.
    fn reorder(&mut self, slot: u32, change: impl FnOnce(&mut Attributes)) {
        let seg = self.seg(slot);
        let (old, born) = (seg.attributes, seg.born);
        let mut attributes = old;
        change(&mut attributes);
        self.order.remove(&order_key(&old, born));
        self.order.insert(order_key(&attributes, born), slot);
        self.update_attributes(slot, |a| *a = attributes);
    }

    /// Makes `parent` the parent of `child` (or detaches `child` with
    /// `None`, which [`detach`](Self::detach) says without a type): the
    /// child's transform then applies after the parent's, and hiding the
    /// parent hides the child. A parent that is deleted leaves its
    /// children at the root.
    pub fn set_parent(
        &mut self,
        child: impl SegmentKey,
        parent: Option<impl SegmentKey>,
    ) -> Result<()> {
        let child_slot = self.lookup(child)?;
        let parent_ref = match parent {
            None => None,
            Some(p) => {
                let p_slot = self.lookup(p)?;
                let mut cursor = Some(p_slot);
                while let Some(s) = cursor {
                    if s == child_slot {
                        return Err(SegmentError::ParentCycle {
                            child: self.seg(child_slot).name.to_string(),
                            parent: self.seg(p_slot).name.to_string(),
                        });
                    }
                    cursor = self.parent_of(s);
                }
                Some(self.handle(p_slot))
            }
        };
        let revision = self.bump();
        self.leave_parent(child_slot);
        if let Some(p) = parent_ref {
            self.seg_mut(p.slot).children.push(child_slot);
        }
        let seg = self.seg_mut(child_slot);
        seg.parent = parent_ref;
        seg.revision = revision;
        self.refresh(child_slot);
        Ok(())
    }

    /// Detaches `child` from its parent: it stands at the root, its own
    /// transform now in world space.
    pub fn detach(&mut self, child: impl SegmentKey) -> Result<()> {
        self.set_parent(child, None::<super::SegmentId>)
    }

    fn update_attributes(&mut self, slot: u32, f: impl FnOnce(&mut Attributes)) {
        let revision = self.bump();
        let seg = self.seg_mut(slot);
        let before = seg.attributes;
        f(&mut seg.attributes);
        seg.revision = revision;
        // Only where it is, and what says a view must always draw it,
        // change its place in the index.
        let a = &seg.attributes;
        if a.transform != before.transform
            || a.screen != before.screen
            || a.interpolated != before.interpolated
            || a.casts_shadow != before.casts_shadow
        {
            self.refresh(slot);
        }
    }
}
