//! The segmented display file: Zoetrope's scene graph (the story is on
//! [`DisplayFile`]).

mod attributes;
mod error;
mod fenwick;
mod handle;
mod interpolation;
mod pick;
mod solid;
mod spatial;
mod table;
mod tree;

pub use attributes::Attributes;
pub use error::SegmentError;
pub use handle::{SegmentId, SegmentKey};
pub use interpolation::lerp_transform;
pub use table::{RowState, SegmentRow};

use std::collections::{BTreeMap, HashMap};

use glam::Affine3A;
use smallvec::SmallVec;

use crate::mesh::Aabb;
use crate::primitive::{Color, MeshId, Primitive, Rect};
use fenwick::Fenwick;

/// The first location of the display file, as the textbook numbers them.
pub const FIRST_LOCATION: usize = 1;

/// Deleted rows are dropped from the table once there are at least this
/// many and they outnumber the live rows.
pub const PURGE_MIN_DELETED: usize = 64;

type Result<T> = std::result::Result<T, SegmentError>;

/// A visible segment as the renderer reads it.
#[derive(Clone, Copy, Debug)]
pub struct SegmentView<'a> {
    /// Segment name.
    pub name: &'a str,
    /// Its handle: kept through rename and replace, never given to
    /// another segment. A renderer keys what it keeps of a segment by it
    /// (cheaper than comparing names).
    pub id: SegmentId,
    /// Its primitives, in local space.
    pub primitives: &'a [Primitive],
    /// Local-to-world transform: the parent chain's transforms composed
    /// with the segment's own.
    pub transform: Affine3A,
    /// Drawn with a highlight.
    pub highlighted: bool,
    /// Its priority.
    pub priority: i32,
    /// Its tint composed with its ancestors'.
    pub tint: Color,
    /// In the screen layer (see [`Attributes::screen`]).
    pub screen: bool,
    /// Casts 2D shadows (see [`Attributes::casts_shadow`]).
    pub casts_shadow: bool,
    /// Changes whenever the segment's primitives or attributes change (or
    /// an ancestor's transform or visibility), so a renderer may cache
    /// what it builds from a segment.
    pub revision: u64,
}

/// Where a segment comes in drawing order (see [`DisplayFile::visible`]).
type OrderKey = (bool, i32, u64);

fn order_key(a: &Attributes, born: u64) -> OrderKey {
    (a.screen, a.priority, born)
}

#[derive(Clone, Debug)]
struct Segment {
    name: Box<str>,
    row: usize,
    born: u64,
    /// Inline when one (a model's node, an actor's cel): a frame that
    /// encodes a moved segment then finds its primitive beside its
    /// attributes, not in a heap block of its own (a cache miss each, over
    /// thousands of segments).
    primitives: SmallVec<[Primitive; 1]>,
    bounds: Option<Rect>,
    attributes: Attributes,
    parent: Option<SegmentId>,
    revision: u64,
    /// The transform at the start of the current tick, for interpolated
    /// segments; `None` until a tick starts (then drawn where it is).
    previous: Option<Affine3A>,
    /// Set on a replacement under construction: the original it replaces.
    replaces: Option<u32>,
    /// Set on an original while its replacement is being built.
    replaced_by: Option<u32>,
    /// The live segments whose parent it is, so moving it moves their
    /// places in the spatial index too.
    children: Vec<u32>,
    /// Its place in the spatial index.
    place: spatial::Place,
    /// Which layer's tree its leaf is in.
    placed_in_screen: bool,
    /// How far (local units) its drawing may reach past its bounds: a
    /// polyline's mitred corner.
    reach: f32,
    /// Holds a light (every view draws it).
    lit: bool,
    /// Its meshes' bounds (local space), where the file knows them
    /// ([`DisplayFile::set_mesh_bounds`]).
    solid: Option<Aabb>,
    /// Holds a mesh whose bounds the file does not know (every view
    /// draws it, every ray tries it).
    solid_unknown: bool,
    /// Its place in the meshes' tree: leaf and tight world box.
    place_3d: Option<(u32, Aabb)>,
    /// Its place in the list every view draws (`u32::MAX`: not there).
    always_at: u32,
}

#[derive(Clone, Debug, Default)]
struct Slot {
    generation: u32,
    segment: Option<Segment>,
}

#[derive(Clone, Debug)]
enum Row {
    Live(u32),
    Deleted(Box<str>),
}

/// A display file and its segment table: Zoetrope's scene graph.
///
/// A display file is a list of drawing commands ([`Primitive`]s) divided
/// into named *segments*, as in GKS and the classic textbooks. A game
/// builds each object of a picture (the hills, the sun, the tree, the bird)
/// as a segment, then changes the picture by segment operations: hide,
/// raise, move, delete, or replace a segment with a new version of itself.
/// The renderer reads the visible segments in priority order, and picking
/// asks which segment is under a point.
///
/// # The segment table
///
/// Each segment has a row in the table: name, start, size, visibility and
/// the other attributes. Locations are numbered from
/// [`FIRST_LOCATION`] (1) as in the textbook, segments lie one after the
/// other in the order they were created, and the free index is one past the
/// last command. Deleting a segment leaves its row with size 0 and moves
/// every later segment's start back by the deleted size — exactly the
/// textbook's Table 10.3.1.
///
/// # Cost
///
/// The textbook's delete moves every later command. Here each segment owns
/// its primitives and starts are prefix sums kept in a Fenwick tree, so
/// delete, replace, rename and attribute changes cost O(size of the segment
/// touched + log of the number of segments), whatever the size of the file,
/// while [`DisplayFile::rows`] still reports textbook starts. Rows of
/// deleted segments are dropped from the table once they outnumber the live
/// ones (and number at least [`PURGE_MIN_DELETED`]), so a game that deletes
/// and re-creates segments every tick does not grow the table.
///
/// # Double buffering
///
/// [`DisplayFile::begin_replace`] builds a new version of a segment under a
/// temporary name, invisibly. When it is closed, it takes the original's
/// name, attributes and place in one step, so no frame ever shows a
/// half-built segment (the textbook's Table 10.3.2).
///
/// ```
/// use zoetrope::{Color, DisplayFile, Primitive};
/// use zoetrope::glam::Vec2;
///
/// let mut file = DisplayFile::new();
/// file.create("sun")?;
/// file.append(Primitive::polygon(
///     vec![Vec2::new(0.0, 0.0), Vec2::new(4.0, 0.0), Vec2::new(2.0, 3.0)],
///     Color::rgb(255, 200, 0),
/// ))?;
/// file.close()?;
/// assert_eq!(file.pick(Vec2::new(2.0, 1.0)), Some("sun"));
///
/// // Move the sun: build the new version, then swap it in.
/// file.begin_replace("sun")?;
/// file.append(Primitive::polygon(
///     vec![Vec2::new(10.0, 0.0), Vec2::new(14.0, 0.0), Vec2::new(12.0, 3.0)],
///     Color::rgb(255, 200, 0),
/// ))?;
/// assert_eq!(file.pick(Vec2::new(12.0, 1.0)), None); // not shown yet
/// file.close()?;
/// assert_eq!(file.pick(Vec2::new(12.0, 1.0)), Some("sun"));
/// # Ok::<(), zoetrope::SegmentError>(())
/// ```
#[derive(Clone, Debug, Default)]
pub struct DisplayFile {
    slots: Vec<Slot>,
    free_slots: Vec<u32>,
    names: HashMap<compact_str::CompactString, u32, foldhash::fast::RandomState>,
    rows: Vec<Row>,
    sizes: Fenwick,
    total: usize,
    deleted_rows: usize,
    /// Drawing order: world before screen layer, then priority, then
    /// creation.
    order: BTreeMap<OrderKey, u32>,
    open: Option<u32>,
    next_born: u64,
    revision: u64,
    identity: crate::identity::Identity,
    spatial: spatial::Spatial,
    /// Meshes' bounds in their own space, by id.
    mesh_bounds: HashMap<MeshId, Aabb, foldhash::fast::RandomState>,
}

impl DisplayFile {
    /// An empty display file.
    pub fn new() -> Self {
        Self::default()
    }

    // ----- building --------------------------------------------------------

    /// Creates a segment at the end of the file and opens it: the
    /// primitives appended next go into it. Only one segment may be open.
    /// Returns its handle.
    pub fn create(&mut self, name: &str) -> Result<SegmentId> {
        self.check_can_open(name)?;
        let slot = self.insert_segment_row(name, Attributes::default(), None);
        Ok(self.handle(slot))
    }

    /// Appends a primitive to the open segment.
    pub fn append(&mut self, primitive: Primitive) -> Result<()> {
        let slot = self.open.ok_or(SegmentError::NoneOpen)?;
        let revision = self.bump();
        let solid = self.solid_of(&primitive);
        let seg = self.seg_mut(slot);
        seg.bounds = union_bounds(seg.bounds, primitive.bounds());
        seg.lit |= matches!(primitive, Primitive::Light(_));
        solid.add_to(seg);
        if let Primitive::Polyline { width, .. } = &primitive {
            seg.reach = seg.reach.max(2.0 * width.abs());
        }
        seg.primitives.push(primitive);
        seg.revision = revision;
        // The open segment joins the spatial index when it closes: until
        // then queries try it as it is (see `spatial.rs`).
        // The open segment is always the last row, so no start depends on
        // its size yet: the tree learns it when the segment closes.
        self.total += 1;
        Ok(())
    }

    /// Appends several primitives to the open segment.
    pub fn extend(&mut self, primitives: impl IntoIterator<Item = Primitive>) -> Result<()> {
        if self.open.is_none() {
            return Err(SegmentError::NoneOpen);
        }
        for p in primitives {
            self.append(p)?;
        }
        Ok(())
    }

    /// Closes the open segment. A replacement built by
    /// [`begin_replace`](Self::begin_replace) takes its original's place now.
    pub fn close(&mut self) -> Result<()> {
        let slot = self.open.take().ok_or(SegmentError::NoneOpen)?;
        let seg = self.seg(slot);
        if let Some(original) = seg.replaces {
            self.commit_replacement(slot, original);
        } else {
            let (row, size) = (seg.row, seg.primitives.len());
            self.sizes.add(row, size as isize);
            self.refresh(slot);
        }
        Ok(())
    }

    /// The name of the open segment, if any.
    pub fn open_segment(&self) -> Option<&str> {
        self.open.map(|s| &*self.seg(s).name)
    }

    /// Starts building a new version of `original` under the temporary name
    /// `"{original}~"`. See [`begin_replace_as`](Self::begin_replace_as).
    pub fn begin_replace(&mut self, original: impl SegmentKey) -> Result<()> {
        let slot = self.lookup(original)?;
        let temporary = format!("{}~", self.seg(slot).name);
        self.begin_replace_as(self.handle(slot), &temporary)
    }

    /// Starts building a new version of `original` under the name
    /// `temporary`: an invisible segment, open, at the end of the file.
    /// Closing it deletes the original's commands and gives the replacement
    /// the original's name, attributes, handle and place in the table, all
    /// at once.
    pub fn begin_replace_as(&mut self, original: impl SegmentKey, temporary: &str) -> Result<()> {
        self.check_can_open(temporary)?;
        let orig = self.lookup(original)?;
        let attributes = Attributes {
            visible: false,
            ..Attributes::default()
        };
        let temp = self.insert_segment_row(temporary, attributes, Some(orig));
        self.seg_mut(orig).replaced_by = Some(temp);
        Ok(())
    }

    /// Makes segment `name` hold exactly `primitives`: created when there is
    /// none, else replaced by double buffering (keeping its attributes and
    /// place in the table) — what a segment rebuilt every frame needs.
    /// A handle replaces its segment (it creates none: once the segment
    /// is deleted, [`SegmentError::Stale`]). Returns the segment's handle.
    pub fn replace_with(
        &mut self,
        segment: impl SegmentKey,
        primitives: impl IntoIterator<Item = Primitive>,
    ) -> Result<SegmentId> {
        let id = match (segment.slot_in(self), segment.new_name()) {
            (Ok(slot), _) => {
                self.replace_in_place(slot, primitives)?;
                return Ok(self.handle(slot));
            }
            (Err(_), Some(name)) => self.create(name)?,
            (Err(e), None) => return Err(e),
        };
        self.extend(primitives)?;
        self.close()?;
        Ok(id)
    }

    /// What `begin_replace`, the appends and `close` do to `slot`, in one
    /// step: no one can see the replacement while it is built, so none is
    /// made (no temporary name, row or slot: a replace then costs the
    /// same in a file of any size, but for the size tree's O(log n)).
    fn replace_in_place(
        &mut self,
        slot: u32,
        primitives: impl IntoIterator<Item = Primitive>,
    ) -> Result<()> {
        if let Some(open) = self.open {
            return Err(SegmentError::AlreadyOpen {
                open: self.seg(open).name.to_string(),
                requested: self.seg(slot).name.to_string(),
            });
        }
        let primitives: SmallVec<[Primitive; 1]> = primitives.into_iter().collect();
        let (mut bounds, mut reach, mut lit) = (None, 0.0f32, false);
        for p in &primitives {
            bounds = union_bounds(bounds, p.bounds());
            lit |= matches!(p, Primitive::Light(_));
            if let Primitive::Polyline { width, .. } = p {
                reach = reach.max(2.0 * width.abs());
            }
        }
        let solids: SmallVec<[solid::Solid; 1]> =
            primitives.iter().map(|p| self.solid_of(p)).collect();
        let revision = self.bump();
        let new_size = primitives.len();
        let seg = self.seg_mut(slot);
        let old_size = seg.primitives.len();
        seg.primitives = primitives;
        seg.bounds = bounds;
        seg.reach = reach;
        seg.lit = lit;
        seg.solid = None;
        seg.solid_unknown = false;
        for s in solids {
            s.add_to(seg);
        }
        seg.revision = revision;
        let row = seg.row;
        self.sizes.add(row, new_size as isize - old_size as isize);
        self.total = self.total + new_size - old_size;
        self.refresh(slot);
        Ok(())
    }

    /// Makes segment `name` hold exactly `primitives`, whether it existed
    /// or not (its attributes kept, or the defaults for a new one):
    /// [`replace_with`](Self::replace_with) in a call that cannot fail in a
    /// correct program, so it returns nothing. Its only failures are
    /// programming errors — an empty name, or another segment left open —
    /// and those are logged and the call does nothing (and returns `None`;
    /// else the segment's handle).
    ///
    /// ```
    /// use zoetrope::glam::Vec2;
    /// use zoetrope::{Attributes, Color, DisplayFile, Primitive};
    ///
    /// let mut file = DisplayFile::new();
    /// file.put("sun", [Primitive::circle(Vec2::new(50.0, 40.0), 20.0, Color::WHITE)]);
    /// assert_eq!(file.pick(Vec2::new(50.0, 40.0)), Some("sun"));
    /// let score = Primitive::text("score: 1", Vec2::splat(4.0), 8.0, Color::WHITE);
    /// file.put_with("hud", Attributes::screen_layer(), [score]);
    /// assert!(file.row("hud").unwrap().attributes.screen);
    /// ```
    pub fn put(
        &mut self,
        name: &str,
        primitives: impl IntoIterator<Item = Primitive>,
    ) -> Option<SegmentId> {
        self.replace_with(name, primitives)
            .map_err(|e| log::error!("zoetrope: put segment {name:?}: {e}"))
            .ok()
    }

    /// [`put`](Self::put), and the segment's attributes set to `attributes`.
    pub fn put_with(
        &mut self,
        name: &str,
        attributes: Attributes,
        primitives: impl IntoIterator<Item = Primitive>,
    ) -> Option<SegmentId> {
        self.replace_with(name, primitives)
            .and_then(|id| self.set_attributes(id, attributes).map(|()| id))
            .map_err(|e| log::error!("zoetrope: put segment {name:?}: {e}"))
            .ok()
    }

    /// Copies the primitives of `source` into the open segment, transformed
    /// by `source`'s own segment transformation and then by `transform`
    /// (GKS INSERT SEGMENT).
    pub fn insert(&mut self, source: impl SegmentKey, transform: Affine3A) -> Result<()> {
        let open = self.open.ok_or(SegmentError::NoneOpen)?;
        let src = self.lookup(source)?;
        if src == open {
            return Err(SegmentError::InsertIntoItself(
                self.seg(src).name.to_string(),
            ));
        }
        let src_seg = self.seg(src);
        let t = transform * src_seg.attributes.transform;
        let copies: Vec<Primitive> = src_seg
            .primitives
            .iter()
            .map(|p| p.transformed(&t))
            .collect();
        self.extend(copies)
    }

    // ----- deleting and renaming ----------------------------------------

    /// Deletes a segment: its commands go, its row stays with size 0, every
    /// later segment starts `size` locations earlier, and its name is free.
    /// Deleting a segment with no commands moves nothing else.
    /// Its handle is refused from then on ([`SegmentError::Stale`]).
    pub fn delete(&mut self, segment: impl SegmentKey) -> Result<()> {
        let slot = self.lookup(segment)?;
        let seg = self.seg(slot);
        if self.open == Some(slot) {
            return Err(SegmentError::DeleteOpen(seg.name.to_string()));
        }
        if seg.replaced_by.is_some() {
            return Err(SegmentError::BeingReplaced(seg.name.to_string()));
        }
        // An empty segment moves no later one (the seed's "no need to
        // delete a zero-size segment"), but it goes all the same: its name
        // is free, as after any delete.
        self.remove_segment(slot);
        self.purge_deleted_rows();
        Ok(())
    }

    /// Deletes every segment: all sizes become 0 and the free index goes
    /// back to the first location. Fails, changing nothing, while a
    /// segment is open.
    pub fn delete_all(&mut self) -> Result<()> {
        if let Some(open) = self.open {
            return Err(SegmentError::DeleteOpen(self.seg(open).name.to_string()));
        }
        let live: Vec<u32> = self
            .rows
            .iter()
            .filter_map(|r| match r {
                Row::Live(s) => Some(*s),
                Row::Deleted(_) => None,
            })
            .collect();
        for slot in live {
            self.remove_segment(slot);
        }
        self.purge_deleted_rows();
        Ok(())
    }

    /// Gives a segment a new name (GKS RENAME SEGMENT). Its place and
    /// attributes and handle stay.
    pub fn rename(&mut self, old: impl SegmentKey, new: &str) -> Result<()> {
        let slot = self.lookup(old)?;
        if *self.seg(slot).name == *new {
            return Ok(());
        }
        self.check_free_name(new)?;
        let old = std::mem::replace(&mut self.seg_mut(slot).name, new.into());
        self.names.remove(&*old);
        self.names.insert(new.into(), slot);
        let revision = self.bump();
        self.seg_mut(slot).revision = revision;
        Ok(())
    }

    // ----- reading ---------------------------------------------------------

    /// The primitives of a live segment.
    pub fn primitives(&self, segment: impl SegmentKey) -> Option<&[Primitive]> {
        let slot = segment.slot_in(self).ok()?;
        Some(&self.seg(slot).primitives)
    }

    /// Number of live segments.
    pub fn len(&self) -> usize {
        self.names.len()
    }

    /// True when no segment is live.
    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }

    /// Changes whenever anything in the file changes.
    pub fn revision(&self) -> u64 {
        self.revision
    }

    /// Unique among live display files (a clone gets its own), so a
    /// renderer keeping per-segment work knows it sees the same file.
    pub(crate) fn identity(&self) -> u64 {
        self.identity.get()
    }

    /// The visible segments in drawing order — priority, then creation —
    /// with their composed transforms: what the renderer draws.
    pub fn visible(&self) -> impl Iterator<Item = SegmentView<'_>> + '_ {
        self.visible_at(1.0)
    }

    /// [`visible`](Self::visible), with interpolated segments `alpha` of
    /// the way from their transform at the start of the tick to their
    /// current one (0: where the tick found them; 1: where they are).
    pub fn visible_at(&self, alpha: f32) -> impl Iterator<Item = SegmentView<'_>> + '_ {
        self.order
            .values()
            .filter_map(move |&slot| self.view(slot, alpha))
    }

    fn seg(&self, slot: u32) -> &Segment {
        self.slots[slot as usize]
            .segment
            .as_ref()
            .expect("slot referenced by the table holds a segment")
    }

    fn seg_mut(&mut self, slot: u32) -> &mut Segment {
        self.slots[slot as usize]
            .segment
            .as_mut()
            .expect("slot referenced by the table holds a segment")
    }

    fn bump(&mut self) -> u64 {
        self.revision += 1;
        self.revision
    }

    fn lookup(&self, segment: impl SegmentKey) -> Result<u32> {
        segment.slot_in(self)
    }

    fn check_free_name(&self, name: &str) -> Result<()> {
        if name.is_empty() {
            return Err(SegmentError::EmptyName);
        }
        if self.names.contains_key(name) {
            return Err(SegmentError::NameInUse(name.to_owned()));
        }
        Ok(())
    }

    fn check_can_open(&self, name: &str) -> Result<()> {
        if let Some(open) = self.open {
            return Err(SegmentError::AlreadyOpen {
                open: self.seg(open).name.to_string(),
                requested: name.to_owned(),
            });
        }
        self.check_free_name(name)
    }

    fn parent_of(&self, slot: u32) -> Option<u32> {
        let r = self.seg(slot).parent?;
        let s = &self.slots[r.slot as usize];
        (s.generation == r.generation && s.segment.is_some()).then_some(r.slot)
    }

    /// Appends a new open segment's row; returns its slot.
    fn insert_segment_row(
        &mut self,
        name: &str,
        attributes: Attributes,
        replaces: Option<u32>,
    ) -> u32 {
        let born = self.next_born;
        self.next_born += 1;
        let revision = self.bump();
        let segment = Segment {
            name: name.into(),
            row: self.rows.len(),
            born,
            primitives: SmallVec::new(),
            bounds: None,
            attributes,
            parent: None,
            revision,
            previous: None,
            replaces,
            replaced_by: None,
            children: Vec::new(),
            place: spatial::Place::Nowhere,
            placed_in_screen: false,
            reach: 0.0,
            lit: false,
            solid: None,
            solid_unknown: false,
            place_3d: None,
            always_at: u32::MAX,
        };
        let slot = match self.free_slots.pop() {
            Some(s) => {
                self.slots[s as usize].segment = Some(segment);
                s
            }
            None => {
                self.slots.push(Slot {
                    generation: 0,
                    segment: Some(segment),
                });
                (self.slots.len() - 1) as u32
            }
        };
        self.rows.push(Row::Live(slot));
        self.sizes.push_zero();
        self.names.insert(name.into(), slot);
        self.order.insert(order_key(&attributes, born), slot);
        self.open = Some(slot);
        slot
    }

    /// The replacement's commands become the original's; the replacement's
    /// row (always the last: nothing can be created while it is open) goes.
    fn commit_replacement(&mut self, temp: u32, original: u32) {
        let revision = self.bump();
        self.unlink(temp);
        let t = self.free_slot(temp);
        debug_assert_eq!(t.row + 1, self.rows.len());
        self.names.remove(&*t.name);
        self.order.remove(&order_key(&t.attributes, t.born));
        self.rows.pop();
        self.sizes.pop_zero();
        let new_size = t.primitives.len();
        let seg = self.seg_mut(original);
        let old_size = seg.primitives.len();
        seg.primitives = t.primitives;
        seg.bounds = t.bounds;
        seg.reach = t.reach;
        seg.lit = t.lit;
        seg.solid = t.solid;
        seg.solid_unknown = t.solid_unknown;
        seg.replaced_by = None;
        seg.revision = revision;
        let row = seg.row;
        self.sizes.add(row, new_size as isize - old_size as isize);
        // The replacement's size was counted in the total while it was built.
        self.total -= old_size;
        self.refresh(original);
    }

    /// Removes a live segment, leaving a deleted row in its place.
    fn remove_segment(&mut self, slot: u32) {
        self.bump();
        self.unlink(slot);
        let seg = self.free_slot(slot);
        self.names.remove(&*seg.name);
        self.order.remove(&order_key(&seg.attributes, seg.born));
        let size = seg.primitives.len();
        self.sizes.add(seg.row, -(size as isize));
        self.total -= size;
        self.rows[seg.row] = Row::Deleted(seg.name);
        self.deleted_rows += 1;
    }

    /// Takes a segment out of the spatial index and its parent's
    /// children; its children stand at the root from now on, and move
    /// there in the index.
    fn unlink(&mut self, slot: u32) {
        self.unplace(slot);
        self.leave_parent(slot);
        let children = std::mem::take(&mut self.seg_mut(slot).children);
        for child in children {
            self.seg_mut(child).parent = None;
            self.refresh(child);
        }
    }

    /// Takes `slot` out of its parent's children (its `parent` is left
    /// for the caller to set).
    pub(super) fn leave_parent(&mut self, slot: u32) {
        if let Some(p) = self.parent_of(slot) {
            let siblings = &mut self.seg_mut(p).children;
            if let Some(i) = siblings.iter().position(|&c| c == slot) {
                siblings.swap_remove(i);
            }
        }
    }

    fn free_slot(&mut self, slot: u32) -> Segment {
        let s = &mut self.slots[slot as usize];
        s.generation = s.generation.wrapping_add(1);
        self.free_slots.push(slot);
        s.segment
            .take()
            .expect("slot referenced by the table holds a segment")
    }

    /// Drops deleted rows once they outnumber live ones: O(rows), after at
    /// least as many deletions, so O(1) amortized per deletion.
    fn purge_deleted_rows(&mut self) {
        if self.deleted_rows < PURGE_MIN_DELETED || self.deleted_rows <= self.names.len() {
            return;
        }
        let rows = std::mem::take(&mut self.rows);
        for row in rows {
            if let Row::Live(slot) = row {
                let index = self.rows.len();
                self.seg_mut(slot).row = index;
                self.rows.push(Row::Live(slot));
            }
        }
        let sizes: Vec<usize> = self
            .rows
            .iter()
            .map(|r| match r {
                Row::Live(s) if self.open != Some(*s) => self.seg(*s).primitives.len(),
                _ => 0,
            })
            .collect();
        self.sizes.rebuild(sizes);
        self.deleted_rows = 0;
    }

    /// Composed transform (interpolated segments `alpha` of the way from
    /// the tick's start), tint and the newest revision along the parent
    /// chain, or `None` when the segment or an ancestor is hidden.
    fn world(&self, slot: u32, alpha: f32) -> Option<(Affine3A, Color, u64)> {
        let seg = self.seg(slot);
        if !seg.attributes.visible {
            return None;
        }
        let mut transform = seg.drawn_transform(alpha);
        let mut tint = seg.attributes.tint;
        let mut revision = seg.revision;
        let mut cursor = self.parent_of(slot);
        while let Some(p) = cursor {
            let parent = self.seg(p);
            if !parent.attributes.visible {
                return None;
            }
            transform = parent.drawn_transform(alpha) * transform;
            tint = tint.modulate(parent.attributes.tint);
            revision = revision.max(parent.revision);
            cursor = self.parent_of(p);
        }
        Some((transform, tint, revision))
    }

    fn view(&self, slot: u32, alpha: f32) -> Option<SegmentView<'_>> {
        let (transform, tint, revision) = self.world(slot, alpha)?;
        let seg = self.seg(slot);
        Some(SegmentView {
            name: &seg.name,
            id: self.handle(slot),
            primitives: &seg.primitives,
            transform,
            highlighted: seg.attributes.highlighted,
            priority: seg.attributes.priority,
            tint,
            screen: seg.attributes.screen,
            casts_shadow: seg.attributes.casts_shadow,
            revision,
        })
    }
}

impl Segment {
    /// Its own transform as drawn `alpha` of the way through a tick.
    pub(super) fn drawn_transform(&self, alpha: f32) -> Affine3A {
        match self.previous {
            Some(from) if self.attributes.interpolated => {
                lerp_transform(&from, &self.attributes.transform, alpha)
            }
            _ => self.attributes.transform,
        }
    }
}

fn union_bounds(a: Option<Rect>, b: Option<Rect>) -> Option<Rect> {
    match (a, b) {
        (Some(a), Some(b)) => Some(a.union(b)),
        (a, None) => a,
        (None, b) => b,
    }
}
