//! The stage: the floor, its actors and items, and the goals that move
//! them, carried out a tick at a time.

use glam::{Affine3A, Vec2, Vec3};

use super::arm::{Arm, ground_root};
use super::crowd::{Crowd, Standing};
use super::floor::Floor;
use super::goal::{Event, Goal, Status};
use super::id::{ActorId, BoxId, ItemId, typed_index};
use crate::anim::{CostumePlayer, Direction};
use crate::model::Pose;
use crate::segment::DisplayFile;

mod active_goal;

use active_goal::ActiveGoal;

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
    /// How high the ground is under its feet: the floor's height at
    /// [`pos`](Self::pos) ([`Floor::height_at`]), kept by the stage as it
    /// adds and moves the actor and at the start of every tick. A 3D
    /// actor's model stands on it ([`Actor::root`]).
    pub height: f32,
    /// Which way it faces.
    pub facing: Direction,
    /// Which way it faces exactly, as an angle in radians from the
    /// floor's +x towards its +y: set by each step it walks, by facing and
    /// by reaching. What a 3D actor's model turns by
    /// ([`Actor::root`]).
    pub heading: f32,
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
    /// The arm a 3D actor reaches with ([`Goal::ReachFor`]).
    pub arm: Option<Arm>,
    /// The legs a 3D actor stands on, each the same chain as an arm (hip,
    /// knee, ankle; its pole in front, where the knee bends):
    /// [`Stage::plant_feet`] puts each foot on the ground under it.
    pub legs: Vec<Arm>,
    /// Where its hand is reaching, and how far it has come: set by
    /// [`Goal::ReachFor`], kept until the next command.
    pub reaching: Option<Reaching>,
    box_hint: Option<BoxId>,
    task: Option<ActiveGoal>,
}

impl Actor {
    /// An idle actor at `pos` walking 1.5 and running 3 units a tick.
    pub fn new(name: &str, pos: Vec2) -> Self {
        Actor {
            name: name.to_owned(),
            pos,
            height: 0.0,
            facing: Direction::South,
            heading: heading_of(Direction::South),
            walk_speed: 1.5,
            run_speed: 3.0,
            costume: None,
            radius: 6.0,
            inventory: Vec::new(),
            speech: None,
            status: Status::Succeeded,
            segment: None,
            arm: None,
            legs: Vec::new(),
            reaching: None,
            box_hint: None,
            task: None,
        }
    }

    /// The actor, reaching with `arm` (see [`Goal::ReachFor`]).
    pub fn with_arm(mut self, arm: Arm) -> Self {
        self.arm = Some(arm);
        self
    }

    /// Where a 3D actor's model stands: its feet at [`pos`](Self::pos) on
    /// the ground (floor point (x, y) at [`height`](Self::height) is world
    /// (x, height, y), +Y up), its +Z turned to
    /// [`heading`](Self::heading).
    pub fn root(&self) -> Affine3A {
        lifted(ground_root(self.pos, self.heading), self.height)
    }

    /// The actor, standing on `legs` (see [`Actor::legs`]).
    pub fn with_legs(mut self, legs: Vec<Arm>) -> Self {
        self.legs = legs;
        self
    }

    /// Bends `pose` (the model's pose this tick, after its clips) as far
    /// as the actor's reach has come, each joint of its arm in its
    /// limits. Nothing without an arm or a reach.
    pub fn pose_reach(&self, pose: &mut Pose) {
        if let (Some(arm), Some(r)) = (&self.arm, &self.reaching) {
            arm.reach_part(pose, self.root(), r.point, r.weight);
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

    /// Turns to face floor point `to` (no turn when it stands there).
    fn face_point(&mut self, to: Vec2) {
        let v = to - self.pos;
        if let Some(d) = Direction::of(v) {
            self.facing = d;
            self.heading = v.y.atan2(v.x);
        }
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

/// A foot this near the ground under it (world units) is on it.
const FLAT: f32 = 1e-3;

/// How many ticks a hand takes to rise to what it reaches for.
pub const REACH_TICKS: u32 = 20;

/// Where an actor's hand reaches.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reaching {
    /// The point, in the 3D world.
    pub point: Vec3,
    /// How far the hand has come: 0 where the clips hold it, 1 on the
    /// point.
    pub weight: f32,
}

/// `root` raised by `height`.
pub(super) fn lifted(mut root: Affine3A, height: f32) -> Affine3A {
    root.translation.y += height;
    root
}

/// The heading of a compass direction (floor +x is east, +y south).
pub(super) fn heading_of(d: Direction) -> f32 {
    use std::f32::consts::{FRAC_PI_2, PI};
    match d {
        Direction::East => 0.0,
        Direction::South => FRAC_PI_2,
        Direction::West => PI,
        Direction::North => -FRAC_PI_2,
    }
}

typed_index!(ActorId indexes Actor);
typed_index!(ItemId indexes Item);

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
/// # Ok::<(), zoetrope::source::SourceError>(())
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

    /// Adds an actor, standing on the floor's height where it is;
    /// returns its id.
    pub fn add_actor(&mut self, mut actor: Actor) -> ActorId {
        actor.height = self.floor.height_at(actor.pos, None);
        self.actors.push(actor);
        ActorId::at(self.actors.len() - 1)
    }

    /// Adds an item; returns its id, its index in [`items`](Self::items).
    pub fn add_item(&mut self, item: Item) -> ItemId {
        self.items.push(item);
        ItemId::at(self.items.len() - 1)
    }

    /// The actor named `name`.
    pub fn actor(&self, name: &str) -> Option<ActorId> {
        self.actors
            .iter()
            .position(|a| a.name == name)
            .map(ActorId::at)
    }

    /// The item named `name`.
    pub fn item(&self, name: &str) -> Option<&Item> {
        self.items.iter().find(|i| i.name == name)
    }

    /// Gives `actor` a new command, interrupting the one it had: a second
    /// click re-targets a walk cleanly. Unknown actors are ignored.
    pub fn command(&mut self, actor: ActorId, goal: Goal) {
        if let Some(a) = self.actors.get_mut(actor.index()) {
            a.task = Some(ActiveGoal::new(goal));
            a.status = Status::Running;
            a.reaching = None;
        }
    }

    /// One fixed step for every actor; what happened goes into `events`.
    pub fn tick(&mut self, events: &mut Vec<Event>) {
        // A game may have moved an actor by hand since the last tick.
        for a in &mut self.actors {
            a.box_hint = self.floor.box_at(a.pos, a.box_hint);
            a.height = self.floor.height_at(a.pos, a.box_hint);
        }
        self.crowd.rebuild(self.actors.iter().map(|a| Standing {
            pos: a.pos,
            radius: a.radius,
            step: a.run_speed.max(a.walk_speed),
        }));
        for id in (0..self.actors.len()).map(ActorId::at) {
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

    /// [`sync`](Self::sync) for a 3D stage whose floor is the ground
    /// (floor point (x, y) is world (x, 0, y), +Y up): actors' segments
    /// stand at [`Actor::root`], turned to their heading; items' lie on
    /// the ground where they are (at the floor's height there), hidden
    /// while carried. Segments that do not exist are skipped.
    pub fn sync_ground(&self, file: &mut DisplayFile) {
        for item in &self.items {
            if let Some(seg) = &item.segment {
                let _ = file.set_visibility(seg, item.holder.is_none());
                let root = ground_root(item.pos, std::f32::consts::FRAC_PI_2);
                let _ = file.set_transform(seg, lifted(root, self.floor.height_at(item.pos, None)));
            }
        }
        for actor in &self.actors {
            if let Some(seg) = &actor.segment {
                let _ = file.set_transform(seg, actor.root());
            }
        }
    }

    /// Bends `pose` (actor `id`'s pose this tick, after its clips) so
    /// each of its [`legs`](Actor::legs) puts its foot on the ground under
    /// that foot, not at the height under the actor's feet: on a slope
    /// the hips sink as far as the leg reaching lowest needs to reach (no
    /// further than its foot drops), and each knee bends to set its foot
    /// down, in its limits. The clips were made on level
    /// ground; this is what keeps a foot out of the hill going up and off
    /// it coming down. On level ground, and for an actor without legs,
    /// the pose is untouched.
    pub fn plant_feet(&self, id: ActorId, pose: &mut Pose) {
        let Some(a) = self.actors.get(id.index()) else {
            return;
        };
        let Some(model) = a.legs.first().map(|l| l.model.clone()) else {
            return;
        };
        let root = a.root();
        let mut world = Vec::new();
        pose.world_into(&model, root, &mut world);
        // Where each ankle must go to stand where the ground is under it.
        let targets: Vec<Option<(Vec3, f32)>> = a
            .legs
            .iter()
            .map(|leg| {
                let at = Vec3::from(world.get(*leg.joints.last()?)?.translation);
                let ground = self.floor.height_at(Vec2::new(at.x, at.z), a.box_hint);
                Some((at, ground - a.height))
            })
            .collect();
        if targets
            .iter()
            .flatten()
            .all(|&(_, lift)| lift.abs() <= FLAT)
        {
            return;
        }
        // The hips go down as far as the leg that must reach lowest needs
        // to reach at all (a clip's bent knee takes some of a drop), and
        // never further than that foot drops.
        let sink = a
            .legs
            .iter()
            .zip(&targets)
            .filter_map(|(leg, t)| {
                let (at, lift) = (*t)?;
                let hip = Vec3::from(world.get(*leg.joints.first()?)?.translation);
                let to = at + Vec3::Y * lift - hip;
                let across = to.x * to.x + to.z * to.z;
                let down = (leg.length().powi(2) - across).max(0.0).sqrt();
                Some((-down - to.y).clamp(0.0, (-lift).max(0.0)))
            })
            .fold(0.0f32, f32::max);
        let hips = a.legs[0]
            .joints
            .first()
            .and_then(|&j| model.nodes.get(j)?.parent);
        if let Some(hips) = hips.filter(|_| sink > FLAT) {
            let above = model.nodes[hips]
                .parent
                .and_then(|p| world.get(p).copied())
                .unwrap_or(root);
            let by = above.inverse().transform_vector3(Vec3::NEG_Y * sink);
            let local = pose.local(&model, hips);
            pose.set_translation(hips, Vec3::from(local.translation) + by);
        }
        for (leg, target) in a.legs.iter().zip(&targets) {
            if let Some((at, lift)) = *target {
                leg.reach(pose, root, at + Vec3::Y * lift);
            }
        }
    }

    fn item_index(&self, name: &str) -> Option<ItemId> {
        self.items
            .iter()
            .position(|i| i.name == name)
            .map(ItemId::at)
    }
}
