//! A goal being carried out: walks round others and along the floor's
//! routes, the acts at the end of them, speech, sequences.

use glam::{Vec2, Vec3};

use super::{REACH_TICKS, Reaching, Stage, heading_of, lifted};
use crate::anim::{CostumePlayer, Direction};
use crate::behaviour::arm::{Arm, ground_root, on_floor};
use crate::behaviour::floor::FloorError;
use crate::behaviour::goal::{Event, Goal, GoalFailure, Status};
use crate::behaviour::id::{ActorId, ItemId};

/// A goal being carried out.
#[derive(Clone, Debug)]
pub(super) enum ActiveGoal {
    Start(Goal),
    Done,
    Walk(Walk),
    ItemAction(ItemAction),
    ReachFor(ReachFor),
    Say(u32),
    Sequence {
        rest: Vec<Goal>,
        current: Box<ActiveGoal>,
    },
    Together(Vec<ActiveGoal>),
}

#[derive(Clone, Debug)]
pub(super) struct Walk {
    target: Vec2,
    run: bool,
    waypoints: Vec<Vec2>,
    next: usize,
    revision: u64,
    /// Why the walk ends short of its target, when it does.
    short: Option<FloorError>,
    /// Stepped round someone last tick: find the way again from here.
    slid: bool,
    /// Ticks in a row it has barely moved.
    stuck: u32,
}

/// A reach: the walk to a stance the hand reaches from, then the hand
/// raised over [`REACH_TICKS`].
#[derive(Clone, Debug)]
pub(super) struct ReachFor {
    point: Vec3,
    walk: Option<Walk>,
    /// Ticks since the hand began to rise (0 while walking).
    raised: u32,
}

/// Ticks a walker may stand blocked by others before it gives up.
const STUCK_TICKS: u32 = 60;

/// The part of pick up / use / give after the walk.
#[derive(Clone, Debug)]
pub(super) enum ItemActionKind {
    PickUp(ItemId),
    Use { item: String, target: String },
    Give { item: String, to: ActorId },
}

#[derive(Clone, Debug)]
pub(super) struct ItemAction {
    kind: ItemActionKind,
    walk: Option<Walk>,
    face: Vec2,
    /// Set once the act has begun (the clip started, or none to play).
    playing: bool,
    /// A costume clip for the act is playing.
    clip: bool,
    done: bool,
}

impl ActiveGoal {
    pub(super) fn new(goal: Goal) -> ActiveGoal {
        ActiveGoal::Start(goal)
    }

    /// Runs one tick of the task for actor `id`.
    pub(super) fn tick(
        &mut self,
        stage: &mut Stage,
        id: ActorId,
        grabbed: bool,
        events: &mut Vec<Event>,
    ) -> Status {
        if let ActiveGoal::Start(goal) = self {
            match start(
                std::mem::replace(goal, Goal::Sequence(Vec::new())),
                stage,
                id,
                events,
            ) {
                Ok(task) => *self = task,
                Err(reason) => return Status::Failed(reason),
            }
        }
        match self {
            ActiveGoal::Start(_) | ActiveGoal::Done => Status::Succeeded,
            ActiveGoal::Walk(w) => w.tick(stage, id, events),
            ActiveGoal::ItemAction(a) => a.tick(stage, id, grabbed, events),
            ActiveGoal::ReachFor(r) => r.tick(stage, id, events),
            ActiveGoal::Say(left) => {
                *left = left.saturating_sub(1);
                if *left == 0 {
                    Status::Succeeded
                } else {
                    Status::Running
                }
            }
            ActiveGoal::Sequence { rest, current } => loop {
                match current.tick(stage, id, grabbed, events) {
                    Status::Succeeded if !rest.is_empty() => {
                        **current = ActiveGoal::new(rest.remove(0));
                        // Instant goals (face) chain on the same tick; others
                        // start on the next.
                        if !matches!(**current, ActiveGoal::Start(Goal::Face(_))) {
                            return Status::Running;
                        }
                    }
                    other => return other,
                }
            },
            ActiveGoal::Together(tasks) => {
                let mut all = true;
                for t in tasks.iter_mut() {
                    match t.tick(stage, id, grabbed, events) {
                        Status::Running => all = false,
                        Status::Succeeded => *t = ActiveGoal::Done,
                        f @ Status::Failed(_) => return f,
                    }
                }
                if all {
                    Status::Succeeded
                } else {
                    Status::Running
                }
            }
        }
    }
}

/// Interprets a goal into its component motions, or fails at once.
fn start(
    goal: Goal,
    stage: &mut Stage,
    id: ActorId,
    events: &mut Vec<Event>,
) -> Result<ActiveGoal, GoalFailure> {
    // Using or giving an item needs the actor to carry it.
    let carried = |stage: &Stage, item: &String| {
        let actor = &stage.actors[id];
        if actor.inventory.contains(item) {
            Ok(())
        } else {
            Err(GoalFailure::NotCarrying {
                actor: actor.name.clone(),
                item: item.clone(),
            })
        }
    };
    Ok(match goal {
        Goal::WalkTo(p) => ActiveGoal::Walk(Walk::new(stage, id, p, false)?),
        Goal::RunTo(p) => ActiveGoal::Walk(Walk::new(stage, id, p, true)?),
        Goal::Face(d) => {
            let a = &mut stage.actors[id];
            a.facing = d;
            a.heading = heading_of(d);
            a.animate("idle");
            ActiveGoal::Done
        }
        Goal::PickUp(name) => {
            let i = stage
                .item_index(&name)
                .ok_or_else(|| GoalFailure::NoSuch(name.clone()))?;
            let item = &stage.items[i];
            if !item.portable {
                return Err(GoalFailure::CannotPickUp(name.clone()));
            }
            if item.holder.is_some() {
                return Err(GoalFailure::AlreadyTaken(name.clone()));
            }
            let (approach, face) = (item.approach, item.pos);
            ActiveGoal::ItemAction(ItemAction::new(
                stage,
                id,
                ItemActionKind::PickUp(i),
                approach,
                face,
            )?)
        }
        Goal::Use { item, target } => {
            carried(stage, &item)?;
            let t = stage
                .item(&target)
                .ok_or_else(|| GoalFailure::NoSuch(target.clone()))?;
            let (approach, face) = (t.approach, t.pos);
            ActiveGoal::ItemAction(ItemAction::new(
                stage,
                id,
                ItemActionKind::Use { item, target },
                approach,
                face,
            )?)
        }
        Goal::Give { item, to } => {
            carried(stage, &item)?;
            let other = stage
                .actor(&to)
                .ok_or_else(|| GoalFailure::NoSuch(to.clone()))?;
            let (me, them) = (stage.actors[id].pos, stage.actors[other].pos);
            // Stand a step short of them, on our side: apart by both
            // radii and a hand's gap of two-thirds of them again (20
            // units for Meadow's radius-6 people, 1.2 m for people
            // 0.35 m round), whatever units the floor is in.
            let room = stage.actors[id].radius + stage.actors[other].radius;
            let approach = them + (me - them).normalize_or(Vec2::X) * (room + room * 2.0 / 3.0);
            ActiveGoal::ItemAction(ItemAction::new(
                stage,
                id,
                ItemActionKind::Give { item, to: other },
                approach,
                them,
            )?)
        }
        Goal::ReachFor(point) => ActiveGoal::ReachFor(ReachFor::new(stage, id, point)?),
        Goal::Say { text, ticks } => {
            stage.actors[id].speech = Some((text.clone(), ticks.max(1)));
            events.push(Event::Said { actor: id, text });
            ActiveGoal::Say(ticks.max(1))
        }
        Goal::Sequence(mut goals) => {
            if goals.is_empty() {
                return Ok(ActiveGoal::Done);
            }
            let first = goals.remove(0);
            ActiveGoal::Sequence {
                rest: goals,
                current: Box::new(ActiveGoal::new(first)),
            }
        }
        Goal::Together(goals) => {
            ActiveGoal::Together(goals.into_iter().map(ActiveGoal::new).collect())
        }
    })
}

/// What stands in a walker's way this tick.
enum Obstruction {
    /// No one.
    Clear,
    /// Someone: this step slides round them instead.
    Around(Vec2),
    /// Someone, and there is no sliding past.
    Blocked,
    /// Someone standing on the target: as near as it gets.
    Reached,
}

impl Stage {
    /// Whether actor `id` stepping `step` from `from` would walk into
    /// another, and what to do instead: slide along them (the step's part
    /// that does not close in, kept at full length, so walkers round each
    /// other without slowing), stop, or, when the other stands where the
    /// walk ends, call it arrived.
    fn make_way(&self, id: ActorId, from: Vec2, step: Vec2, target: Option<Vec2>) -> Obstruction {
        let me = &self.actors[id];
        if self.crowd.max_radius <= 0.0 {
            return Obstruction::Clear;
        }
        let mut step = step;
        let mut changed = false;
        for other in self.crowd.near(from) {
            let Some(o) = self.actors.get(other.index()) else {
                continue;
            };
            let room = me.radius + o.radius;
            if other == id || room <= 0.0 || from.distance(o.pos) >= room + step.length() {
                continue;
            }
            let away = (from - o.pos).normalize_or(Vec2::X);
            let closing = step.dot(away) < 0.0;
            if !closing || (from + step).distance(o.pos) >= room {
                continue;
            }
            // A walk ending within a twelfth of the room past touching
            // them has arrived (1 unit for Meadow's people).
            if target.is_some_and(|t| t.distance(o.pos) < room + room / 12.0) {
                return Obstruction::Reached;
            }
            let length = step.length();
            let along = step - away * step.dot(away);
            let slide = if along.length() > 1e-4 * length {
                along.normalize() * length
            } else {
                away.perp() * length // head-on: step to the left
            };
            if (from + slide).distance(o.pos) < from.distance(o.pos) - 1e-3 {
                return Obstruction::Blocked;
            }
            step = slide;
            changed = true;
        }
        if changed {
            Obstruction::Around(step)
        } else {
            Obstruction::Clear
        }
    }

    /// The actor nearest `id` within a step or so of touching, if any.
    fn blocker(&self, id: ActorId) -> Option<ActorId> {
        let me = &self.actors[id];
        // A step, and a sixth of its radius more (1 unit for Meadow's).
        let reach = me.run_speed.max(me.walk_speed) + me.radius / 6.0;
        self.crowd
            .near(me.pos)
            .filter(|&o| o != id && o.index() < self.actors.len())
            .map(|o| {
                (
                    o,
                    me.pos.distance(self.actors[o].pos) - me.radius - self.actors[o].radius,
                )
            })
            .filter(|(_, gap)| *gap < reach)
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(o, _)| o)
    }
}

impl Walk {
    fn new(stage: &Stage, id: ActorId, target: Vec2, run: bool) -> Result<Walk, FloorError> {
        let from = stage.actors[id].pos;
        let route = stage.floor.route(from, target)?;
        Ok(Walk {
            target,
            run,
            waypoints: route.waypoints,
            next: 0,
            revision: stage.floor.revision(),
            short: route.short,
            slid: false,
            stuck: 0,
        })
    }

    fn tick(&mut self, stage: &mut Stage, id: ActorId, events: &mut Vec<Event>) -> Status {
        if stage.floor.revision() != self.revision {
            // A door opened or closed: find the way again from here.
            if let Err(reason) = self.reroute(stage, id) {
                return Status::Failed(GoalFailure::WayBlocked(reason));
            }
        }
        let a = &stage.actors[id];
        let from = a.pos;
        let hint = stage.floor.box_at(from, a.box_hint);
        let scale = hint.map_or(1.0, |b| stage.floor.boxes()[b].scale);
        let speed = if self.run { a.run_speed } else { a.walk_speed } * scale;
        let mut budget = speed;
        let (mut at, mut next) = (from, self.next);
        let mut heading = None;
        while budget > 0.0 {
            let Some(&goal) = self.waypoints.get(next) else {
                break;
            };
            let to = goal - at;
            let d = to.length();
            heading = Direction::of(to).or(heading);
            if d <= budget {
                at = goal;
                budget -= d;
                next += 1;
            } else {
                at += to * (budget / d);
                budget = 0.0;
            }
        }
        match stage.make_way(id, from, at - from, self.waypoints.last().copied()) {
            Obstruction::Clear if self.slid => {
                // Past whoever it stepped round, off its line: the way on
                // from here, found once the way is clear.
                self.slid = false;
                if let Err(reason) = self.reroute(stage, id) {
                    return Status::Failed(GoalFailure::WayBlocked(reason));
                }
                // And on along it this tick (slid is false now: once).
                return self.tick(stage, id, events);
            }
            Obstruction::Clear => self.next = next,
            Obstruction::Around(step) if stage.floor.box_at(from + step, hint).is_some() => {
                at = from + step;
                self.slid = true;
            }
            Obstruction::Around(_) | Obstruction::Blocked => at = from,
            Obstruction::Reached => {
                events.push(Event::Arrived {
                    actor: id,
                    at: from,
                });
                return self.outcome();
            }
        }
        let height = stage.floor.height_at(at, hint);
        let a = &mut stage.actors[id];
        // Facing the way of the leg walked last (or of the slide).
        let heading = if self.slid {
            Direction::of(at - from)
        } else {
            heading
        };
        if let Some(dir) = heading {
            a.facing = dir;
        }
        if at != from {
            a.heading = (at.y - from.y).atan2(at.x - from.x);
        }
        a.pos = at;
        a.height = height;
        // Where the tick found it: next tick's search starts there.
        a.box_hint = hint;
        self.stuck = if at.distance(from) < 0.05 * speed {
            self.stuck + 1
        } else {
            0
        };
        if self.next >= self.waypoints.len() && budget > 0.0 {
            // There with steps to spare: arrived, not walking.
            events.push(Event::Arrived { actor: id, at });
            return self.outcome();
        }
        if self.stuck >= STUCK_TICKS {
            a.animate("idle");
            let by = stage
                .blocker(id)
                .map_or("someone".into(), |b| stage.actors[b].name.clone());
            return Status::Failed(GoalFailure::BlockedBy(by));
        }
        a.animate(if self.run { "run" } else { "walk" });
        if self.next >= self.waypoints.len() {
            events.push(Event::Arrived { actor: id, at });
            return self.outcome();
        }
        Status::Running
    }

    /// Finds the way to the target again from where the walker stands,
    /// keeping count of the ticks it has been stuck.
    fn reroute(&mut self, stage: &Stage, id: ActorId) -> Result<(), FloorError> {
        let stuck = self.stuck;
        *self = Walk {
            stuck,
            ..Walk::new(stage, id, self.target, self.run)?
        };
        Ok(())
    }

    /// How a walk that has stopped went: to its target, or as near as the
    /// floor allowed.
    fn outcome(&self) -> Status {
        match &self.short {
            None => Status::Succeeded,
            Some(why) => Status::Failed(GoalFailure::StoppedShort(why.clone())),
        }
    }
}

impl ItemAction {
    fn new(
        stage: &Stage,
        id: ActorId,
        kind: ItemActionKind,
        approach: Vec2,
        face: Vec2,
    ) -> Result<ItemAction, GoalFailure> {
        Ok(ItemAction {
            kind,
            walk: Some(Walk::new(stage, id, approach, false)?),
            face,
            playing: false,
            clip: false,
            done: false,
        })
    }

    fn tick(
        &mut self,
        stage: &mut Stage,
        id: ActorId,
        grabbed: bool,
        events: &mut Vec<Event>,
    ) -> Status {
        if let Some(w) = &mut self.walk {
            match w.tick(stage, id, events) {
                Status::Succeeded => self.walk = None,
                other => return other,
            }
            return Status::Running;
        }
        if !self.playing {
            self.playing = true;
            let a = &mut stage.actors[id];
            a.face_point(self.face);
            let clip = match self.kind {
                ItemActionKind::PickUp(_) => "pickup",
                ItemActionKind::Use { .. } => "use",
                ItemActionKind::Give { .. } => "give",
            };
            a.animate("idle");
            let facing = a.facing;
            self.clip = a.costume.as_mut().is_some_and(|c| c.play(clip, facing));
            if !self.clip {
                // Nothing to wait for: act now.
                return self.act(stage, id, events);
            }
            return Status::Running;
        }
        if grabbed
            && !self.done
            && let f @ Status::Failed(_) = self.act(stage, id, events)
        {
            return f;
        }
        let finished = stage.actors[id]
            .costume
            .as_ref()
            .is_none_or(CostumePlayer::finished);
        if finished {
            // A clip without a `grab` cel still completes the act.
            if !self.done {
                return self.act(stage, id, events);
            }
            return Status::Succeeded;
        }
        Status::Running
    }

    /// Does the thing: takes, uses or hands over the item.
    fn act(&mut self, stage: &mut Stage, id: ActorId, events: &mut Vec<Event>) -> Status {
        self.done = true;
        match &self.kind {
            ItemActionKind::PickUp(i) => {
                let item = &mut stage.items[*i];
                if item.holder.is_some() {
                    return Status::Failed(GoalFailure::AlreadyTaken(item.name.clone()));
                }
                item.holder = Some(id);
                stage.actors[id].inventory.push(item.name.clone());
                events.push(Event::PickedUp {
                    actor: id,
                    item: item.name.clone(),
                });
            }
            ItemActionKind::Use { item, target } => events.push(Event::Used {
                actor: id,
                item: item.clone(),
                target: target.clone(),
            }),
            ItemActionKind::Give { item, to } => {
                let inv = &mut stage.actors[id].inventory;
                let Some(at) = inv.iter().position(|i| i == item) else {
                    return Status::Failed(GoalFailure::NoLongerCarrying {
                        actor: stage.actors[id].name.clone(),
                        item: item.clone(),
                    });
                };
                inv.remove(at);
                stage.actors[*to].inventory.push(item.clone());
                if let Some(i) = stage.item_index(item) {
                    stage.items[i].holder = Some(*to);
                }
                events.push(Event::Gave {
                    actor: id,
                    item: item.clone(),
                    to: *to,
                });
            }
        }
        let still_playing = self.clip
            && stage.actors[id]
                .costume
                .as_ref()
                .is_some_and(|c| !c.finished());
        if still_playing {
            Status::Running
        } else {
            Status::Succeeded
        }
    }
}

/// Fractions of the arm's length, nearest the comfortable first, that a
/// stance may stand its shoulder from the point: a bent arm first, a
/// straight one and one right under the point last.
const STANCES: [f32; 6] = [0.7, 0.5, 0.85, 0.3, 0.95, 0.1];

impl ReachFor {
    fn new(stage: &Stage, id: ActorId, point: Vec3) -> Result<ReachFor, GoalFailure> {
        let a = &stage.actors[id];
        let arm = a
            .arm
            .as_ref()
            .ok_or_else(|| GoalFailure::NoArm(a.name.clone()))?;
        if !point.is_finite() {
            return Err(GoalFailure::OutOfReach);
        }
        let stance = stance(stage, id, arm, point).ok_or(GoalFailure::OutOfReach)?;
        let walk = if stance == a.pos {
            None
        } else {
            Some(Walk::new(stage, id, stance, false)?)
        };
        Ok(ReachFor {
            point,
            walk,
            raised: 0,
        })
    }

    fn tick(&mut self, stage: &mut Stage, id: ActorId, events: &mut Vec<Event>) -> Status {
        if let Some(w) = &mut self.walk {
            match w.tick(stage, id, events) {
                Status::Running => return Status::Running,
                // Short of the stance (someone stood there): the reach is
                // judged from where the walk ended.
                Status::Succeeded | Status::Failed(GoalFailure::StoppedShort(_)) => {
                    self.walk = None;
                }
                failed => return failed,
            }
        }
        let a = &mut stage.actors[id];
        if self.raised == 0 {
            a.face_point(on_floor(self.point));
            a.animate("idle");
            let reaches = a
                .arm
                .as_ref()
                .is_some_and(|arm| arm.reaches(a.root(), self.point));
            if !reaches {
                return Status::Failed(GoalFailure::OutOfReach);
            }
        }
        self.raised += 1;
        a.reaching = Some(Reaching {
            point: self.point,
            weight: self.raised as f32 / REACH_TICKS as f32,
        });
        if self.raised < REACH_TICKS {
            return Status::Running;
        }
        events.push(Event::Reached {
            actor: id,
            at: self.point,
        });
        Status::Succeeded
    }
}

/// Where actor `id` should stand for `arm` to reach `point`: where it
/// stands, when the hand reaches from there facing the point; else the
/// first of [`STANCES`] on the line from the point back towards the actor
/// (as near as the floor lets it come) that reaches; `None` when none
/// does.
fn stance(stage: &Stage, id: ActorId, arm: &Arm, point: Vec3) -> Option<Vec2> {
    let a = &stage.actors[id];
    let target = on_floor(point);
    let reaches_from = |feet: Vec2| {
        let v = target - feet;
        let heading = if v.length_squared() > 0.0 {
            v.y.atan2(v.x)
        } else {
            a.heading
        };
        let root = lifted(
            ground_root(feet, heading),
            stage.floor.height_at(feet, None),
        );
        arm.reaches(root, point)
    };
    if reaches_from(a.pos) {
        return Some(a.pos);
    }
    let (length, shoulder) = (arm.length(), arm.shoulder());
    let back = (a.pos - target).normalize_or(Vec2::X);
    STANCES.iter().find_map(|f| {
        // The shoulder is `shoulder.z` in front of the feet.
        let want = target + back * (length * f + shoulder.z).max(0.0);
        let route = stage.floor.route(a.pos, want).ok()?;
        let end = route.waypoints.last().copied().unwrap_or(a.pos);
        reaches_from(end).then_some(end)
    })
}
