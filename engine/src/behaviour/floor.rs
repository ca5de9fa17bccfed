//! Walkable floors: SCUMM-style walk boxes.
//!
//! A floor is a set of convex boxes. Boxes that share part of an edge are
//! neighbours, and the shared part is their gate. Next hops say which box
//! to enter next on the way to another: ScummVM keeps a box matrix rebuilt
//! by Floyd–Warshall, cubic in the boxes (a minute for 4,096 of them, and
//! again at every door that locks). Here each destination's column of
//! that matrix is found when a route first asks for it, by Dijkstra from
//! the destination over the gates (distance centre to gate middle to
//! centre), and kept until a box is locked or unlocked: loading costs
//! finding the gates, a lock costs forgetting the columns. A route crosses each gate at the point nearest the
//! target that the gate allows, and is then smoothed by dropping every
//! waypoint the walker can see past. Targets off the floor are clamped to
//! the nearest point of an unlocked box. The file format is on
//! [`Floor::parse`].
//!
//! A box may carry heights, one a corner on one plane: a floor under a
//! 3D world climbs hills and ramps, and [`Floor::height_at`] says how
//! high the ground stands under a point. Neighbours must meet at the
//! same height along their gate, so a walker never jumps.

use glam::{Vec2, Vec3};

use thiserror::Error;

use crate::model::MeshPart;
use crate::primitive::{Color, Primitive};

mod parse;
mod slope;

use slope::Slope;

use super::id::{BoxId, typed_index};

const NONE: u16 = u16::MAX;
const EPS: f32 = 1e-3;

/// A convex walkable area.
#[derive(Clone, Debug, PartialEq)]
pub struct WalkBox {
    /// Its name (for doors and messages).
    pub name: String,
    /// Corners of a convex polygon, in either winding.
    pub points: Vec<Vec2>,
    /// Scale of actors standing in it (smaller further away).
    pub scale: f32,
    /// A locked box cannot be entered (a closed door).
    pub locked: bool,
    /// Not drawn in debug views; walkable all the same.
    pub invisible: bool,
    /// The ground's height at each corner, in world units above the
    /// floor's plane: empty for a flat box at 0, one for a flat box at
    /// that height, or one a corner, the corners on one plane (a ramp).
    pub heights: Vec<f32>,
}

typed_index!(BoxId indexes WalkBox);

impl WalkBox {
    /// A box of `points` at actor scale 1.
    pub fn new(name: &str, points: Vec<Vec2>) -> Self {
        WalkBox {
            name: name.to_owned(),
            points,
            scale: 1.0,
            locked: false,
            invisible: false,
            heights: Vec::new(),
        }
    }

    /// The box with `heights` (see [`heights`](Self::heights)).
    pub fn with_heights(mut self, heights: Vec<f32>) -> Self {
        self.heights = heights;
        self
    }

    /// True when `p` is inside or on the edge.
    pub fn contains(&self, p: Vec2) -> bool {
        let n = self.points.len();
        let sign = self.winding();
        (0..n).all(|i| {
            let (a, b) = (self.points[i], self.points[(i + 1) % n]);
            (b - a).perp_dot(p - a) * sign >= -EPS * (b - a).length()
        })
    }

    /// The point of the box nearest `p` (`p` itself when inside).
    pub fn nearest(&self, p: Vec2) -> Vec2 {
        if self.contains(p) {
            return p;
        }
        let n = self.points.len();
        (0..n)
            .map(|i| closest_on_segment(p, self.points[i], self.points[(i + 1) % n]))
            .min_by(|a, b| a.distance_squared(p).total_cmp(&b.distance_squared(p)))
            .unwrap_or(p)
    }

    fn winding(&self) -> f32 {
        let n = self.points.len();
        let area: f32 = (0..n)
            .map(|i| self.points[i].perp_dot(self.points[(i + 1) % n]))
            .sum();
        area.signum()
    }

    fn is_convex(&self) -> bool {
        let n = self.points.len();
        if n < 3 {
            return false;
        }
        let sign = self.winding();
        sign != 0.0
            && (0..n).all(|i| {
                let (a, b, c) = (
                    self.points[i],
                    self.points[(i + 1) % n],
                    self.points[(i + 2) % n],
                );
                (b - a).perp_dot(c - b) * sign >= -EPS
            })
    }

    fn centroid(&self) -> Vec2 {
        self.points.iter().copied().sum::<Vec2>() / self.points.len() as f32
    }
}

/// Where two neighbouring boxes meet.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gate {
    /// The neighbour.
    pub to: BoxId,
    /// One end of the shared edge.
    pub a: Vec2,
    /// The other end.
    pub b: Vec2,
}

/// Why a floor could not be built or a route found.
#[derive(Clone, Debug, Error, PartialEq)]
#[non_exhaustive]
pub enum FloorError {
    /// A box is not a convex polygon of at least 3 corners.
    #[error("walk box {0} is not a convex polygon of 3 or more corners")]
    NotConvex(String),
    /// More boxes than a floor holds.
    #[error("a floor holds at most {max} boxes; this one has {got}")]
    TooManyBoxes {
        /// The limit.
        max: usize,
        /// Boxes given.
        got: usize,
    },
    /// Every box is locked, or the floor is empty.
    #[error("there is no unlocked walk box to stand in")]
    NoFloor,
    /// A box's heights are not one for all or one a corner, not finite,
    /// or not on one plane.
    #[error("walk box {name}: {why}")]
    Heights {
        /// The box.
        name: String,
        /// What is wrong with them.
        why: String,
    },
    /// Two neighbours meet at different heights along their gate: a
    /// walker crossing it would jump.
    #[error(
        "walk boxes {from} and {to} meet at different heights ({from_height} against {to_height} at {at})"
    )]
    Step {
        /// One box.
        from: String,
        /// Its neighbour.
        to: String,
        /// The first box's height at the gate's point that differs most.
        from_height: f32,
        /// The neighbour's height there.
        to_height: f32,
        /// The point, on the floor.
        at: Vec2,
    },
    /// No route joins the two boxes (a locked box is in the way?).
    #[error("no way from walk box {from} to walk box {to}")]
    Unreachable {
        /// The start's box.
        from: String,
        /// The target's box.
        to: String,
    },
}

/// A route: waypoints to walk through, the last being the target.
#[derive(Clone, Debug, PartialEq)]
pub struct Route {
    /// Points to walk to in order; the last is the (clamped) target.
    pub waypoints: Vec<Vec2>,
    /// The boxes the route passes through, start to target.
    pub boxes: Vec<BoxId>,
    /// Why the route stops short, when it does: the target lies where no
    /// way leads (beyond a locked door), so the route ends at the nearest
    /// point that can be reached, as SCUMM walks to the closest spot.
    pub short: Option<FloorError>,
}

/// Walk boxes, their gates and the next hops found so far.
#[derive(Clone, Debug)]
pub struct Floor {
    boxes: Vec<WalkBox>,
    gates: Vec<Vec<Gate>>,
    /// For each destination, once asked for: every box's next hop towards
    /// it (`NONE`: no way).
    towards: Vec<std::sync::OnceLock<Box<[u16]>>>,
    /// Each box's winding (+1 or −1), for containment tests.
    sign: Vec<f32>,
    /// Each box's ground plane.
    slopes: Vec<Slope>,
    revision: u64,
}

impl Floor {
    /// The most boxes a floor holds (hops are stored in 16 bits).
    pub const MAX_BOXES: usize = 4096;

    /// Builds a floor: finds the gates and the next hops.
    pub fn new(boxes: Vec<WalkBox>) -> Result<Floor, FloorError> {
        if boxes.len() > Self::MAX_BOXES {
            return Err(FloorError::TooManyBoxes {
                max: Self::MAX_BOXES,
                got: boxes.len(),
            });
        }
        if let Some(b) = boxes.iter().find(|b| !b.is_convex()) {
            return Err(FloorError::NotConvex(b.name.clone()));
        }
        let slopes = boxes
            .iter()
            .map(|b| {
                Slope::of(b).map_err(|why| FloorError::Heights {
                    name: b.name.clone(),
                    why,
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        let n = boxes.len();
        let mut gates = vec![Vec::new(); n];
        for i in 0..n {
            for j in i + 1..n {
                if let Some((a, b)) = shared_edge(&boxes[i], &boxes[j]) {
                    if let Some((at, from_height, to_height)) = slopes[i].step(&slopes[j], a, b) {
                        return Err(FloorError::Step {
                            from: boxes[i].name.clone(),
                            to: boxes[j].name.clone(),
                            from_height,
                            to_height,
                            at,
                        });
                    }
                    gates[i].push(Gate {
                        to: BoxId::at(j),
                        a,
                        b,
                    });
                    gates[j].push(Gate {
                        to: BoxId::at(i),
                        a,
                        b,
                    });
                }
            }
        }
        let sign = boxes.iter().map(WalkBox::winding).collect();
        let mut floor = Floor {
            boxes,
            gates,
            towards: Vec::new(),
            sign,
            slopes,
            revision: 0,
        };
        floor.rebuild();
        Ok(floor)
    }

    pub(super) fn empty() -> Floor {
        Floor {
            boxes: Vec::new(),
            gates: Vec::new(),
            towards: Vec::new(),
            sign: Vec::new(),
            slopes: Vec::new(),
            revision: 0,
        }
    }

    /// The boxes.
    pub fn boxes(&self) -> &[WalkBox] {
        &self.boxes
    }

    /// The boxes as filled polygons of `color`, locked ones at half its
    /// alpha: the ground of a quick game, or the floor shown over a
    /// finished one while tuning it.
    pub fn draw(&self, color: Color) -> Vec<Primitive> {
        let locked = Color {
            a: color.a / 2,
            ..color
        };
        self.boxes
            .iter()
            .map(|b| Primitive::polygon(b.points.clone(), if b.locked { locked } else { color }))
            .collect()
    }

    /// The gates of box `id`.
    pub fn gates(&self, id: BoxId) -> &[Gate] {
        self.gates.get(id.index()).map_or(&[], Vec::as_slice)
    }

    /// The box named `name`.
    pub fn find(&self, name: &str) -> Option<BoxId> {
        self.boxes
            .iter()
            .position(|b| b.name == name)
            .map(BoxId::at)
    }

    /// Changes whenever a box is locked or unlocked.
    pub fn revision(&self) -> u64 {
        self.revision
    }

    /// Locks or unlocks box `id`; next hops are found afresh from then on.
    /// Unknown ids are ignored.
    pub fn set_locked(&mut self, id: BoxId, locked: bool) {
        if let Some(b) = self.boxes.get_mut(id.index())
            && b.locked != locked
        {
            b.locked = locked;
            self.rebuild();
        }
    }

    /// The next box on the way from `from` to `to`: `to` itself when they
    /// are neighbours, `None` when no way joins them or either is locked.
    pub fn next_hop(&self, from: BoxId, to: BoxId) -> Option<BoxId> {
        self.hop(from.index(), to.index()).map(BoxId::at)
    }

    /// [`next_hop`](Self::next_hop) by plain index.
    fn hop(&self, from: usize, to: usize) -> Option<usize> {
        let n = self.boxes.len();
        if from >= n || to >= n {
            return None;
        }
        let h = self.towards[to].get_or_init(|| self.hops_towards(to))[from];
        (h != NONE).then_some(usize::from(h))
    }

    /// The unlocked box holding `p`; with a `hint` (the box an actor was in)
    /// it and its neighbours are tried first.
    pub fn box_at(&self, p: Vec2, hint: Option<BoxId>) -> Option<BoxId> {
        let walkable = |i: usize| !self.boxes[i].locked && self.inside(i, p);
        if let Some(h) = hint.map(BoxId::index).filter(|&h| h < self.boxes.len()) {
            if walkable(h) {
                return Some(BoxId::at(h));
            }
            if let Some(g) = self.gates[h].iter().find(|g| walkable(g.to.index())) {
                return Some(g.to);
            }
        }
        (0..self.boxes.len()).find(|&i| walkable(i)).map(BoxId::at)
    }

    /// The nearest point of any unlocked box to `p`, and that box.
    pub fn clamp(&self, p: Vec2) -> Option<(BoxId, Vec2)> {
        if let Some(b) = self.box_at(p, None) {
            return Some((b, p));
        }
        self.boxes
            .iter()
            .enumerate()
            .filter(|(_, b)| !b.locked)
            .map(|(i, b)| (BoxId::at(i), b.nearest(p)))
            .min_by(|a, b| a.1.distance_squared(p).total_cmp(&b.1.distance_squared(p)))
    }

    /// Actor scale at `p` (1 off the floor).
    pub fn scale_at(&self, p: Vec2, hint: Option<BoxId>) -> f32 {
        self.box_at(p, hint).map_or(1.0, |b| self.boxes[b].scale)
    }

    /// How high the ground stands at `p`: the plane of the unlocked box
    /// holding it (`hint` as in [`box_at`](Self::box_at)), or, off the
    /// floor, of the box nearest; 0 on a floor with no unlocked box.
    ///
    /// ```
    /// use zoetrope::behaviour::Floor;
    /// use zoetrope::glam::Vec2;
    ///
    /// // A ramp 4 long rising 1, then a landing.
    /// let floor: Floor = "box ramp 1  0 0  4 0  4 2  0 2  heights 0 1 1 0
    ///                     box top  1  4 0  6 0  6 2  4 2  heights 1"
    ///     .parse()?;
    /// assert_eq!(floor.height_at(Vec2::new(1.0, 1.0), None), 0.25);
    /// assert_eq!(floor.height_at(Vec2::new(5.0, 1.0), None), 1.0);
    /// # Ok::<(), zoetrope::source::SourceError>(())
    /// ```
    pub fn height_at(&self, p: Vec2, hint: Option<BoxId>) -> f32 {
        let at = self
            .box_at(p, hint)
            .map(|b| (b, p))
            .or_else(|| self.clamp(p));
        at.map_or(0.0, |(b, q)| self.slopes[b.index()].at(q))
    }

    /// The ground of the boxes `keep` chooses, as a mesh in the world of
    /// [`ground_root`](super::ground_root) (floor point (x, y) at its
    /// height h is world (x, h, y)): each box a fan of triangles facing
    /// up, its normal its plane's, uvs one a world unit. What a 3D game
    /// draws its hills with, so the ground shown is the ground walked on.
    pub fn mesh(&self, keep: impl Fn(&WalkBox) -> bool) -> MeshPart {
        let mut part = MeshPart::default();
        for (b, slope) in self.boxes.iter().zip(&self.slopes) {
            if !keep(b) {
                continue;
            }
            let first = part.positions.len() as u32;
            let normal = slope.normal();
            for &p in &b.points {
                part.positions.push(Vec3::new(p.x, slope.at(p), p.y));
                part.normals.push(normal);
                part.uvs.push(p);
            }
            // Counter-clockwise seen from above (+Y) whichever way the
            // corners wind: floor +y is world +z, so a clockwise floor
            // polygon faces up.
            let flip = b.winding() > 0.0;
            for i in 1..b.points.len() as u32 - 1 {
                let (j, k) = if flip { (i + 1, i) } else { (i, i + 1) };
                part.indices.extend([first, first + j, first + k]);
            }
        }
        part.bounds = crate::mesh::Aabb::of(&part.positions);
        part
    }

    /// A route from `from` to as near `to` as can be reached: to `to`
    /// clamped onto the floor, or, when no way leads there, to the nearest
    /// point of the boxes that can be reached (with [`Route::short`] saying
    /// why). Fails only on a floor with no unlocked box.
    pub fn route(&self, from: Vec2, to: Vec2) -> Result<Route, FloorError> {
        let (start_box, start) = self.clamp(from).ok_or(FloorError::NoFloor)?;
        let (end_box, mut target) = self.clamp(to).ok_or(FloorError::NoFloor)?;
        let (start_box, mut end_box) = (start_box.index(), end_box.index());
        let mut short = None;
        if end_box != start_box && self.hop(start_box, end_box).is_none() {
            short = Some(FloorError::Unreachable {
                from: self.boxes[start_box].name.clone(),
                to: self.boxes[end_box].name.clone(),
            });
            let reachable = self.reachable_from(start_box);
            (end_box, target) = reachable
                .iter()
                .map(|&b| (b, self.boxes[b].nearest(to)))
                .min_by(|a, b| {
                    a.1.distance_squared(to)
                        .total_cmp(&b.1.distance_squared(to))
                })
                .unwrap_or((start_box, start));
        }
        let mut boxes = vec![start_box];
        let mut points = vec![start];
        let mut at = start_box;
        while at != end_box {
            let next = self
                .hop(at, end_box)
                .ok_or_else(|| FloorError::Unreachable {
                    from: self.boxes[start_box].name.clone(),
                    to: self.boxes[end_box].name.clone(),
                })?;
            let gate = self.gates[at]
                .iter()
                .find(|g| g.to.index() == next)
                .copied()
                .ok_or_else(|| FloorError::Unreachable {
                    from: self.boxes[at].name.clone(),
                    to: self.boxes[next].name.clone(),
                })?;
            points.push(gate_point(&gate, target));
            boxes.push(next);
            at = next;
        }
        points.push(target);
        let waypoints = self.smooth(&points, &boxes);
        Ok(Route {
            waypoints,
            boxes: boxes.into_iter().map(BoxId::at).collect(),
            short,
        })
    }

    /// The boxes a walker in `start` can reach, `start` first: a
    /// breadth-first search over the gates of unlocked boxes, linear in
    /// boxes and gates.
    fn reachable_from(&self, start: usize) -> Vec<usize> {
        let mut seen = vec![false; self.boxes.len()];
        let mut order = vec![start];
        seen[start] = true;
        let mut i = 0;
        while let Some(&b) = order.get(i) {
            i += 1;
            for g in &self.gates[b] {
                let to = g.to.index();
                if !seen[to] && !self.boxes[to].locked {
                    seen[to] = true;
                    order.push(to);
                }
            }
        }
        order
    }

    /// Drops waypoints the walker can see past: from each kept point, walk
    /// forward while the next point is still in a straight line of sight,
    /// and keep the last one that was.
    fn smooth(&self, points: &[Vec2], boxes: &[usize]) -> Vec<Vec2> {
        let mut on_route = vec![false; self.boxes.len()];
        for &b in boxes {
            on_route[b] = true;
        }
        let mut out = Vec::new();
        let mut anchor = 0usize;
        let mut j = 1;
        while j < points.len() {
            // Point k is on the gate from boxes[k - 1] into boxes[k] (the
            // first in boxes[0], the last in the last box): try those first.
            let hint = &boxes[anchor.saturating_sub(1).min(boxes.len() - 1)..];
            let hint = &hint[..hint.len().min(2)];
            if j + 1 < points.len()
                && self.clear_line(points[anchor], points[j + 1], hint, boxes, &on_route)
            {
                j += 1;
                continue;
            }
            out.push(points[j]);
            anchor = j;
            j += 1;
        }
        if out.is_empty() {
            out.push(points[points.len() - 1]);
        }
        out
    }

    /// True when the segment stays inside the route's `boxes` (`on_route`
    /// marks them): it is followed box by box, clipped against each convex
    /// box, and must leave each one into another of them. The boxes in
    /// `hint` are tried first for `a`, and a box's neighbours first for
    /// where the segment leaves it, so a long corridor costs a step a box
    /// instead of a search of the route.
    fn clear_line(
        &self,
        a: Vec2,
        b: Vec2,
        hint: &[usize],
        boxes: &[usize],
        on_route: &[bool],
    ) -> bool {
        let d = b - a;
        let len = d.length();
        if len <= EPS {
            return true;
        }
        // A hair past each exit point, to land in the next box.
        let nudge = 0.01 / len;
        let Some(mut current) = hint
            .iter()
            .chain(boxes)
            .copied()
            .find(|&i| self.inside(i, a))
        else {
            return false;
        };
        let mut t = 0.0;
        for _ in 0..=boxes.len() {
            t = self.exit(current, a, d).max(t);
            if t >= 1.0 {
                return true;
            }
            let q = a + d * (t + nudge).min(1.0);
            let into = |i: usize| i != current && on_route[i] && self.inside(i, q);
            // Through a gate as a rule; across a corner into a box that
            // only touches this one, rarely.
            let next = self.gates[current]
                .iter()
                .map(|g| g.to.index())
                .find(|&i| into(i))
                .or_else(|| boxes.iter().copied().find(|&i| into(i)));
            match next {
                Some(next) => current = next,
                None => return false,
            }
        }
        false
    }

    /// How far along `a + t d` the segment stays in box `i` (from `a`,
    /// which is inside): the smallest `t` at which it crosses an edge
    /// outwards, 1 or more when it never leaves before `b`.
    fn exit(&self, i: usize, a: Vec2, d: Vec2) -> f32 {
        let pts = &self.boxes[i].points;
        let sign = self.sign[i];
        let n = pts.len();
        let mut t_max = f32::INFINITY;
        for k in 0..n {
            let (p, q) = (pts[k], pts[(k + 1) % n]);
            let e = q - p;
            let rate = e.perp_dot(d) * sign;
            if rate < 0.0 {
                let now = e.perp_dot(a - p) * sign;
                t_max = t_max.min(now.max(0.0) / -rate);
            }
        }
        t_max
    }

    /// `WalkBox::contains` with the box's winding cached.
    fn inside(&self, i: usize, p: Vec2) -> bool {
        let pts = &self.boxes[i].points;
        let sign = self.sign[i];
        let n = pts.len();
        (0..n).all(|k| {
            let (a, b) = (pts[k], pts[(k + 1) % n]);
            (b - a).perp_dot(p - a) * sign >= -EPS * (b - a).length()
        })
    }

    /// Forgets every next hop found (a box was locked or unlocked).
    fn rebuild(&mut self) {
        self.revision += 1;
        self.towards = (0..self.boxes.len())
            .map(|_| std::sync::OnceLock::new())
            .collect();
    }

    /// Every box's next hop towards `to`: Dijkstra from `to` over the
    /// gates between unlocked boxes; ties go to the lower box index, so
    /// routes are the same on every run.
    fn hops_towards(&self, to: usize) -> Box<[u16]> {
        use std::cmp::Reverse;
        use std::collections::BinaryHeap;
        let n = self.boxes.len();
        let mut hop = vec![NONE; n].into_boxed_slice();
        if self.boxes[to].locked {
            return hop;
        }
        let centre = |i: usize| self.boxes[i].centroid();
        let mut dist = vec![f32::INFINITY; n];
        dist[to] = 0.0;
        hop[to] = to as u16;
        // f32 distances are finite and non-negative, so their bits order
        // like the numbers.
        let mut queue = BinaryHeap::from([Reverse((0u32, to))]);
        while let Some(Reverse((bits, v))) = queue.pop() {
            if f32::from_bits(bits) > dist[v] {
                continue;
            }
            for g in &self.gates[v] {
                let u = g.to.index();
                if self.boxes[u].locked {
                    continue;
                }
                let mid = (g.a + g.b) * 0.5;
                let d = dist[v] + centre(u).distance(mid) + mid.distance(centre(v));
                if d < dist[u] {
                    dist[u] = d;
                    hop[u] = v as u16;
                    queue.push(Reverse((d.to_bits(), u)));
                }
            }
        }
        hop
    }
}

/// The point of the gate nearest `target`, kept off the gate's ends so a
/// walker does not scrape a corner.
fn gate_point(g: &Gate, target: Vec2) -> Vec2 {
    let len = g.a.distance(g.b);
    let margin = (len * 0.5).min(4.0) / len.max(EPS);
    let (a, b) = (g.a.lerp(g.b, margin), g.b.lerp(g.a, margin));
    closest_on_segment(target, a, b)
}

fn closest_on_segment(p: Vec2, a: Vec2, b: Vec2) -> Vec2 {
    let ab = b - a;
    let len2 = ab.length_squared();
    if len2 <= 0.0 {
        return a;
    }
    a + ab * ((p - a).dot(ab) / len2).clamp(0.0, 1.0)
}

/// The part of an edge two boxes share, if any (collinear edges that
/// overlap by more than a hair).
fn shared_edge(p: &WalkBox, q: &WalkBox) -> Option<(Vec2, Vec2)> {
    let (np, nq) = (p.points.len(), q.points.len());
    for i in 0..np {
        let (a, b) = (p.points[i], p.points[(i + 1) % np]);
        let ab = b - a;
        let len = ab.length();
        if len <= EPS {
            continue;
        }
        for j in 0..nq {
            let (c, d) = (q.points[j], q.points[(j + 1) % nq]);
            if ab.perp_dot(c - a).abs() > EPS * len || ab.perp_dot(d - a).abs() > EPS * len {
                continue;
            }
            let t = |x: Vec2| (x - a).dot(ab) / (len * len);
            let (tc, td) = (t(c), t(d));
            let (lo, hi) = (tc.min(td).max(0.0), tc.max(td).min(1.0));
            if (hi - lo) * len > EPS * 10.0 {
                return Some((a + ab * lo, a + ab * hi));
            }
        }
    }
    None
}
