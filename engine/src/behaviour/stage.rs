//! Actors, items and the goals that move them.

use glam::Vec2;

use super::crowd::Crowd;
use super::floor::{BoxId, Floor};
use crate::anim::{CelEvent, CostumePlayer, Direction};
use crate::segment::DisplayFile;

/// Actor index in a stage.
pub type ActorId = usize;

/// What an actor is asked to do. Goals compose: a [`Goal::Sequence`] runs
/// its goals one after another, a [`Goal::Together`] runs them at once
/// (say something while walking).
#[derive(Clone, Debug, PartialEq)]
pub enum Goal {
    /// Walk to a point (clamped onto the floor).
    WalkTo(Vec2),
    /// Run to a point: faster, with the `run` clip if the costume has one.
    RunTo(Vec2),
    /// Turn to face a direction.
    Face(Direction),
    /// Walk to the item, face it, play `pickup`, take it on the `grab` cel.
    PickUp(String),
    /// Use a carried item on another item (walks to the target first).
    Use {
        /// The carried item.
        item: String,
        /// What it is used on.
        target: String,
    },
    /// Walk to another actor and hand over a carried item.
    Give {
        /// The carried item.
        item: String,
        /// Who gets it.
        to: String,
    },
    /// Show a line of speech for some ticks.
    Say {
        /// What is said.
        text: String,
        /// For how long.
        ticks: u32,
    },
    /// One after another; fails at the first failure.
    Sequence(Vec<Goal>),
    /// All at once; done when all are, failed when one fails.
    Together(Vec<Goal>),
}

/// How a goal is doing.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Status {
    /// Still at it.
    Running,
    /// Done.
    Succeeded,
    /// Given up, and why.
    Failed(String),
}

/// What happened on a tick, for sound, interface and game logic.
#[derive(Clone, Debug, PartialEq)]
pub enum Event {
    /// A limb's clip entered a cel with an event (`footstep`, `grab`).
    Cel {
        /// Who.
        actor: ActorId,
        /// The clip event.
        event: CelEvent,
    },
    /// A walk reached its target.
    Arrived {
        /// Who.
        actor: ActorId,
        /// Where.
        at: Vec2,
    },
    /// An item went into an actor's inventory.
    PickedUp {
        /// Who.
        actor: ActorId,
        /// The item.
        item: String,
    },
    /// An item was used on a target.
    Used {
        /// Who.
        actor: ActorId,
        /// The item.
        item: String,
        /// The target.
        target: String,
    },
    /// An item changed hands.
    Gave {
        /// The giver.
        actor: ActorId,
        /// The item.
        item: String,
        /// The receiver.
        to: ActorId,
    },
    /// An actor started saying something.
    Said {
        /// Who.
        actor: ActorId,
        /// What.
        text: String,
    },
    /// The actor's current command finished.
    Done {
        /// Who.
        actor: ActorId,
        /// How it ended.
        status: Status,
    },
}

/// A thing that can be picked up or used.
#[derive(Clone, Debug, PartialEq)]
pub struct Item {
    /// Its name (goals refer to it).
    pub name: String,
    /// Where it lies.
    pub pos: Vec2,
    /// Where an actor stands to take or use it.
    pub approach: Vec2,
    /// The segment that draws it, about the item's own origin:
    /// [`Stage::sync`] places it at [`pos`](Self::pos) and hides it while
    /// it is carried.
    pub segment: Option<String>,
    /// Who carries it.
    pub holder: Option<ActorId>,
    /// Can it be picked up (a gate cannot)?
    pub portable: bool,
}

impl Item {
    /// A portable item lying at `pos`, approached from `approach`.
    pub fn new(name: &str, pos: Vec2, approach: Vec2) -> Self {
        Item {
            name: name.to_owned(),
            pos,
            approach,
            segment: None,
            holder: None,
            portable: true,
        }
    }

    /// The item, drawn by segment `name` (hidden while it is carried:
    /// see [`Stage::sync`]).
    pub fn drawn_by(mut self, segment: &str) -> Self {
        self.segment = Some(segment.to_owned());
        self
    }
}

/// Someone who walks the floor and does things.
#[derive(Clone, Debug)]
pub struct Actor {
    /// Its name.
    pub name: String,
    /// Where its feet are.
    pub pos: Vec2,
    /// Which way it faces.
    pub facing: Direction,
    /// Walking speed at scale 1, world units per tick.
    pub walk_speed: f32,
    /// Running speed at scale 1, world units per tick.
    pub run_speed: f32,
    /// Its costume, if drawn with one. Without one the actor acts the
    /// moment it arrives (picks up, uses, gives); with one, those wait for
    /// the costume's `grab` cel, so the hand reaches before the item goes.
    pub costume: Option<CostumePlayer>,
    /// How far, in world units, others keep from its feet: walkers slide
    /// round it rather than through it.
    pub radius: f32,
    /// Items carried, in the order taken.
    pub inventory: Vec<String>,
    /// What it is saying and for how many more ticks.
    pub speech: Option<(String, u32)>,
    /// How its current command is doing (`Succeeded` when idle).
    pub status: Status,
    /// The segment that draws it, about its feet: [`Stage::sync`] moves
    /// it to where the actor stands.
    pub segment: Option<String>,
    box_hint: Option<BoxId>,
    task: Option<Task>,
}

impl Actor {
    /// An idle actor at `pos` walking 1.5 and running 3 units a tick.
    pub fn new(name: &str, pos: Vec2) -> Self {
        Actor {
            name: name.to_owned(),
            pos,
            facing: Direction::South,
            walk_speed: 1.5,
            run_speed: 3.0,
            costume: None,
            radius: 6.0,
            inventory: Vec::new(),
            speech: None,
            status: Status::Succeeded,
            segment: None,
            box_hint: None,
            task: None,
        }
    }

    /// The actor, drawn by segment `name` (see [`Actor::segment`]).
    pub fn drawn_by(mut self, segment: &str) -> Self {
        self.segment = Some(segment.to_owned());
        self
    }

    /// True while a command runs.
    pub fn busy(&self) -> bool {
        self.task.is_some()
    }

    fn animate(&mut self, animation: &str) {
        let facing = self.facing;
        if let Some(c) = &mut self.costume
            && !c.play(animation, facing)
            && animation == "run"
        {
            c.play("walk", facing);
        }
    }
}

/// The floor, the actors and the items.
///
/// Goals are given with [`command`](Self::command) and carried out one
/// fixed step at a time by [`tick`](Self::tick), which reports what
/// happened as [`Event`]s. An actor without a costume acts at once when it
/// arrives; with one, a pick-up waits for the costume's `grab` cel.
///
/// ```
/// use zoetrope::behaviour::{Actor, Event, Goal, Item, Stage, Status};
/// use zoetrope::glam::Vec2;
///
/// let mut stage = Stage::new("box lawn 1  0 0  200 0  200 100  0 100".parse()?);
/// let hero = stage.add_actor(Actor::new("hero", Vec2::new(10.0, 50.0)));
/// stage.add_item(Item::new("coin", Vec2::new(150.0, 50.0), Vec2::new(140.0, 50.0)));
/// stage.command(hero, Goal::PickUp("coin".into()));
/// let mut events = Vec::new();
/// while stage.actors[hero].busy() {
///     stage.tick(&mut events); // 1.5 units a tick: 87 ticks to walk 130
/// }
/// assert_eq!(stage.actors[hero].inventory, ["coin"]);
/// assert_eq!(stage.actors[hero].status, Status::Succeeded);
/// assert!(events.iter().any(|e| matches!(e, Event::PickedUp { .. })));
/// # Ok::<(), zoetrope::anim::SourceError>(())
/// ```
#[derive(Clone, Debug)]
pub struct Stage {
    /// Where actors can walk.
    pub floor: Floor,
    /// Everyone.
    pub actors: Vec<Actor>,
    /// Everything.
    pub items: Vec<Item>,
    crowd: Crowd,
}

impl Stage {
    /// A stage on `floor`, empty.
    pub fn new(floor: Floor) -> Self {
        Stage {
            floor,
            actors: Vec::new(),
            items: Vec::new(),
            crowd: Crowd::default(),
        }
    }

    /// Adds an actor; returns its id.
    pub fn add_actor(&mut self, actor: Actor) -> ActorId {
        self.actors.push(actor);
        self.actors.len() - 1
    }

    /// Adds an item; returns its index in [`items`](Self::items).
    pub fn add_item(&mut self, item: Item) -> usize {
        self.items.push(item);
        self.items.len() - 1
    }

    /// The actor named `name`.
    pub fn actor(&self, name: &str) -> Option<ActorId> {
        self.actors.iter().position(|a| a.name == name)
    }

    /// The item named `name`.
    pub fn item(&self, name: &str) -> Option<&Item> {
        self.items.iter().find(|i| i.name == name)
    }

    /// Gives `actor` a new command, interrupting the one it had: a second
    /// click re-targets a walk cleanly. Unknown actors are ignored.
    pub fn command(&mut self, actor: ActorId, goal: Goal) {
        if let Some(a) = self.actors.get_mut(actor) {
            a.task = Some(Task::new(goal));
            a.status = Status::Running;
        }
    }

    /// One fixed step for every actor; what happened goes into `events`.
    pub fn tick(&mut self, events: &mut Vec<Event>) {
        self.crowd.rebuild(&self.actors);
        for id in 0..self.actors.len() {
            let cels = match &mut self.actors[id].costume {
                Some(c) => c.advance(),
                None => Vec::new(),
            };
            let grabbed = cels.iter().any(|c| c.event == "grab");
            events.extend(
                cels.into_iter()
                    .map(|event| Event::Cel { actor: id, event }),
            );
            if let Some((_, left)) = &mut self.actors[id].speech {
                *left = left.saturating_sub(1);
                if *left == 0 {
                    self.actors[id].speech = None;
                }
            }
            let Some(mut task) = self.actors[id].task.take() else {
                continue;
            };
            let status = task.tick(self, id, grabbed, events);
            if status == Status::Running {
                self.actors[id].task = Some(task);
            } else {
                let a = &mut self.actors[id];
                a.animate("idle");
                a.status = status.clone();
                events.push(Event::Done { actor: id, status });
            }
        }
    }

    /// Writes what the display needs to know: items' segments are placed
    /// where they lie, and hidden while carried; actors' segments are
    /// moved to where they stand. Segments that do not exist are skipped.
    pub fn sync(&self, file: &mut DisplayFile) {
        let place = |file: &mut DisplayFile, seg: &str, at: Vec2| {
            let _ = file.set_transform(seg, glam::Affine3A::from_translation(at.extend(0.0)));
        };
        for item in &self.items {
            if let Some(seg) = &item.segment {
                let _ = file.set_visibility(seg, item.holder.is_none());
                place(file, seg, item.pos);
            }
        }
        for actor in &self.actors {
            if let Some(seg) = &actor.segment {
                place(file, seg, actor.pos);
            }
        }
    }

    fn item_index(&self, name: &str) -> Option<usize> {
        self.items.iter().position(|i| i.name == name)
    }
}

/// A goal being carried out.
#[derive(Clone, Debug)]
enum Task {
    Start(Goal),
    Done,
    Walk(Walk),
    Act(Act),
    Say(u32),
    Sequence { rest: Vec<Goal>, current: Box<Task> },
    Together(Vec<Task>),
}

#[derive(Clone, Debug)]
struct Walk {
    target: Vec2,
    run: bool,
    waypoints: Vec<Vec2>,
    next: usize,
    revision: u64,
    /// Why the walk ends short of its target, when it does.
    short: Option<String>,
    /// Stepped round someone last tick: find the way again from here.
    slid: bool,
    /// Ticks in a row it has barely moved.
    stuck: u32,
}

/// Ticks a walker may stand blocked by others before it gives up.
const STUCK_TICKS: u32 = 60;

/// The part of pick up / use / give after the walk.
#[derive(Clone, Debug)]
enum ActKind {
    PickUp(usize),
    Use { item: String, target: String },
    Give { item: String, to: ActorId },
}

#[derive(Clone, Debug)]
struct Act {
    kind: ActKind,
    walk: Option<Walk>,
    face: Vec2,
    /// Set once the act has begun (the clip started, or none to play).
    playing: bool,
    /// A costume clip for the act is playing.
    clip: bool,
    done: bool,
}

impl Task {
    fn new(goal: Goal) -> Task {
        Task::Start(goal)
    }

    /// Runs one tick of the task for actor `id`.
    fn tick(
        &mut self,
        stage: &mut Stage,
        id: ActorId,
        grabbed: bool,
        events: &mut Vec<Event>,
    ) -> Status {
        if let Task::Start(goal) = self {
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
            Task::Start(_) | Task::Done => Status::Succeeded,
            Task::Walk(w) => w.tick(stage, id, events),
            Task::Act(a) => a.tick(stage, id, grabbed, events),
            Task::Say(left) => {
                *left = left.saturating_sub(1);
                if *left == 0 {
                    Status::Succeeded
                } else {
                    Status::Running
                }
            }
            Task::Sequence { rest, current } => loop {
                match current.tick(stage, id, grabbed, events) {
                    Status::Succeeded if !rest.is_empty() => {
                        **current = Task::new(rest.remove(0));
                        // Instant goals (face) chain on the same tick; others
                        // start on the next.
                        if !matches!(**current, Task::Start(Goal::Face(_))) {
                            return Status::Running;
                        }
                    }
                    other => return other,
                }
            },
            Task::Together(tasks) => {
                let mut all = true;
                for t in tasks.iter_mut() {
                    match t.tick(stage, id, grabbed, events) {
                        Status::Running => all = false,
                        Status::Succeeded => *t = Task::Done,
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
) -> Result<Task, String> {
    let held = |stage: &Stage, item: &str| stage.actors[id].inventory.iter().any(|i| i == item);
    Ok(match goal {
        Goal::WalkTo(p) => Task::Walk(Walk::new(stage, id, p, false)?),
        Goal::RunTo(p) => Task::Walk(Walk::new(stage, id, p, true)?),
        Goal::Face(d) => {
            let a = &mut stage.actors[id];
            a.facing = d;
            a.animate("idle");
            Task::Done
        }
        Goal::PickUp(name) => {
            let i = stage
                .item_index(&name)
                .ok_or(format!("there is no {name} here"))?;
            let item = &stage.items[i];
            if !item.portable {
                return Err(format!("the {name} cannot be picked up"));
            }
            if item.holder.is_some() {
                return Err(format!("the {name} is already taken"));
            }
            let (approach, face) = (item.approach, item.pos);
            Task::Act(Act::new(stage, id, ActKind::PickUp(i), approach, face)?)
        }
        Goal::Use { item, target } => {
            if !held(stage, &item) {
                return Err(format!("{} has no {item}", stage.actors[id].name));
            }
            let t = stage
                .item(&target)
                .ok_or(format!("there is no {target} here"))?;
            let (approach, face) = (t.approach, t.pos);
            Task::Act(Act::new(
                stage,
                id,
                ActKind::Use { item, target },
                approach,
                face,
            )?)
        }
        Goal::Give { item, to } => {
            if !held(stage, &item) {
                return Err(format!("{} has no {item}", stage.actors[id].name));
            }
            let other = stage.actor(&to).ok_or(format!("there is no {to} here"))?;
            let (me, them) = (stage.actors[id].pos, stage.actors[other].pos);
            // Stand a step short of them, on our side.
            let approach = them + (me - them).normalize_or(Vec2::X) * 20.0;
            Task::Act(Act::new(
                stage,
                id,
                ActKind::Give { item, to: other },
                approach,
                them,
            )?)
        }
        Goal::Say { text, ticks } => {
            stage.actors[id].speech = Some((text.clone(), ticks.max(1)));
            events.push(Event::Said { actor: id, text });
            Task::Say(ticks.max(1))
        }
        Goal::Sequence(mut goals) => {
            if goals.is_empty() {
                return Ok(Task::Done);
            }
            let first = goals.remove(0);
            Task::Sequence {
                rest: goals,
                current: Box::new(Task::new(first)),
            }
        }
        Goal::Together(goals) => Task::Together(goals.into_iter().map(Task::new).collect()),
    })
}

/// What stands in a walker's way this tick.
enum Way {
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
    fn make_way(&self, id: ActorId, from: Vec2, step: Vec2, target: Option<Vec2>) -> Way {
        let me = &self.actors[id];
        if self.crowd.max_radius <= 0.0 {
            return Way::Clear;
        }
        let mut step = step;
        let mut changed = false;
        for other in self.crowd.near(from) {
            let Some(o) = self.actors.get(other) else {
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
            if target.is_some_and(|t| t.distance(o.pos) < room + 1.0) {
                return Way::Reached;
            }
            let length = step.length();
            let along = step - away * step.dot(away);
            let slide = if along.length() > 1e-4 * length {
                along.normalize() * length
            } else {
                away.perp() * length // head-on: step to the left
            };
            if (from + slide).distance(o.pos) < from.distance(o.pos) - 1e-3 {
                return Way::Blocked;
            }
            step = slide;
            changed = true;
        }
        if changed {
            Way::Around(step)
        } else {
            Way::Clear
        }
    }

    /// The actor nearest `id` within a step or so of touching, if any.
    fn blocker(&self, id: ActorId) -> Option<ActorId> {
        let reach = self.actors[id].run_speed.max(self.actors[id].walk_speed) + 1.0;
        let me = &self.actors[id];
        self.crowd
            .near(me.pos)
            .filter(|&o| o != id && o < self.actors.len())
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
    fn new(stage: &Stage, id: ActorId, target: Vec2, run: bool) -> Result<Walk, String> {
        let from = stage.actors[id].pos;
        let route = stage.floor.route(from, target).map_err(|e| e.to_string())?;
        Ok(Walk {
            target,
            run,
            waypoints: route.waypoints,
            next: 0,
            revision: stage.floor.revision(),
            short: route.short.map(|e| e.to_string()),
            slid: false,
            stuck: 0,
        })
    }

    fn tick(&mut self, stage: &mut Stage, id: ActorId, events: &mut Vec<Event>) -> Status {
        if stage.floor.revision() != self.revision {
            // A door opened or closed: find the way again from here.
            if let Err(reason) = self.reroute(stage, id) {
                return Status::Failed(format!("the way is blocked: {reason}"));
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
            Way::Clear if self.slid => {
                // Past whoever it stepped round, off its line: the way on
                // from here, found once the way is clear.
                self.slid = false;
                if let Err(reason) = self.reroute(stage, id) {
                    return Status::Failed(format!("the way is blocked: {reason}"));
                }
                // And on along it this tick (slid is false now: once).
                return self.tick(stage, id, events);
            }
            Way::Clear => self.next = next,
            Way::Around(step) if stage.floor.box_at(from + step, hint).is_some() => {
                at = from + step;
                self.slid = true;
            }
            Way::Around(_) | Way::Blocked => at = from,
            Way::Reached => {
                events.push(Event::Arrived {
                    actor: id,
                    at: from,
                });
                return self.outcome();
            }
        }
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
        a.pos = at;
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
            return Status::Failed(format!("blocked by {by}"));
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
    fn reroute(&mut self, stage: &Stage, id: ActorId) -> Result<(), String> {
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
            Some(why) => Status::Failed(format!("stopped short: {why}")),
        }
    }
}

impl Act {
    fn new(
        stage: &Stage,
        id: ActorId,
        kind: ActKind,
        approach: Vec2,
        face: Vec2,
    ) -> Result<Act, String> {
        Ok(Act {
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
            if let Some(d) = Direction::of(self.face - a.pos) {
                a.facing = d;
            }
            let clip = match self.kind {
                ActKind::PickUp(_) => "pickup",
                ActKind::Use { .. } => "use",
                ActKind::Give { .. } => "give",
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
            ActKind::PickUp(i) => {
                let item = &mut stage.items[*i];
                if item.holder.is_some() {
                    return Status::Failed(format!("the {} is already taken", item.name));
                }
                item.holder = Some(id);
                stage.actors[id].inventory.push(item.name.clone());
                events.push(Event::PickedUp {
                    actor: id,
                    item: item.name.clone(),
                });
            }
            ActKind::Use { item, target } => events.push(Event::Used {
                actor: id,
                item: item.clone(),
                target: target.clone(),
            }),
            ActKind::Give { item, to } => {
                let inv = &mut stage.actors[id].inventory;
                let Some(at) = inv.iter().position(|i| i == item) else {
                    return Status::Failed(format!(
                        "{} no longer has the {item}",
                        stage.actors[id].name
                    ));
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
