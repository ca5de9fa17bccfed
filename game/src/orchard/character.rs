//! A skinned person on the stage: its model, its clips on the tick, and
//! the pose a frame draws. The stage says where the actor is and what it
//! does; this turns that into clips — idle, walk and run blended by the
//! speed it moves at, played at the rate its root motion says keeps the
//! feet planted; reach, pick-up and talk over them; a blink now and then
//! — and then bends the pose: the arm reaching under its limits (IK), the
//! head turned to look at someone.

use std::sync::Arc;

use zoetrope::behaviour::{Actor, ActorId, Arm, Stage};
use zoetrope::glam::{Affine3A, Vec3};
use zoetrope::model::{Animator, Blend, BlendSpace, Limits, Model, ModelMeshes, Play, Pose};
use zoetrope::{DisplayFile, Renderer, SegmentId};

/// Fixed steps a second.
const HZ: u32 = 60;
/// Ticks a clip fades in or out over.
const FADE: u32 = 8;
/// Ticks between blinks (each person starts at its own offset).
const BLINK_EVERY: u64 = 200;

/// Which one-off clip plays over the walk, if any.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Action {
    None,
    Reach,
    Talk,
}

/// Clip indices into the model's animations, found by name at load.
#[derive(Clone, Copy, Debug)]
struct Clips {
    idle: usize,
    walk: usize,
    run: usize,
    reach: usize,
    talk: usize,
    blink: usize,
}

/// A person: model, handles, animator and this tick's pose.
pub struct Character {
    /// The segment the model is placed under (the actor's name).
    pub name: String,
    pub model: Arc<Model>,
    pub meshes: ModelMeshes,
    pub limits: Limits,
    animator: Animator,
    clips: Clips,
    action: Action,
    /// The speed the base layer plays at.
    rate: f32,
    /// The pose the last tick left, after IK: what is drawn and picked.
    pub pose: Pose,
    /// Where the actor stood the tick before, for its speed.
    was: Option<zoetrope::glam::Vec2>,
    blink_offset: u64,
    head: usize,
    /// The instance's node segments, by node index: found by name once
    /// (and again after the scene is rebuilt), then posed by handle.
    ids: Vec<Option<SegmentId>>,
}

/// Why a character could not be made: the file and what it lacks.
pub fn missing(model: &Model, what: &str) -> String {
    format!("{}: no {what}", model.path)
}

impl Character {
    /// The person in `model`, its clips looked up by name.
    pub fn new(name: &str, mut model: Model, blink_offset: u64) -> Result<Character, String> {
        let clip = |n: &str| {
            model
                .animations
                .iter()
                .position(|a| a.name == n)
                .ok_or_else(|| missing(&model, &format!("clip named {n}")))
        };
        let clips = Clips {
            idle: clip("idle")?,
            walk: clip("walk")?,
            run: clip("run")?,
            reach: clip("reach")?,
            talk: clip("talk")?,
            blink: clip("blink")?,
        };
        let node = |n: &str| {
            model
                .nodes
                .iter()
                .position(|x| x.name == n)
                .ok_or_else(|| missing(&model, &format!("node named {n}")))
        };
        let (root, head) = (node("root")?, node("head")?);
        // The footsteps: each foot down, a quarter and three quarters
        // through a stride.
        for which in [clips.walk, clips.run] {
            let len = model.animations[which].duration();
            model.animations[which].mark(len * 0.25, "footstep");
            model.animations[which].mark(len * 0.75, "footstep");
        }
        let model = Arc::new(model);
        let mut animator = Animator::new(&model, HZ);
        animator.set_root_motion(&model, Some(root));
        let gait = BlendSpace::new(&[
            (0.0, clips.idle),
            (walk_speed(&model, clips.walk), clips.walk),
            (walk_speed(&model, clips.run), clips.run),
        ]);
        animator.play(0, gait, 0).map_err(|e| e.to_string())?;
        animator.add_layer(Blend::Override, None); // 1: reach, talk
        animator.add_layer(Blend::Override, None); // 2: the blink
        Ok(Character {
            name: name.to_owned(),
            limits: Limits::new(&model),
            pose: Pose::rest(&model),
            model,
            meshes: ModelMeshes::default(),
            animator,
            clips,
            action: Action::None,
            rate: 1.0,
            was: None,
            blink_offset,
            head,
            ids: Vec::new(),
        })
    }

    /// The legs the person stands on, hip to ankle, under its limits:
    /// the knees bend forward (+Z, the way the model faces).
    pub fn legs(&self) -> Result<Vec<Arm>, String> {
        ["l", "r"]
            .iter()
            .map(|side| {
                let joints = ["thigh", "shin", "foot"]
                    .iter()
                    .map(|j| self.node(&format!("{j}_{side}")))
                    .collect::<Result<Vec<_>, _>>()?;
                let leg = Arm::new(self.model.clone(), joints, self.limits.clone());
                let pole = leg.shoulder() + Vec3::new(0.0, -0.4, 1.0);
                Ok(leg.with_pole(pole))
            })
            .collect()
    }

    /// Node `name` of the model.
    pub fn node(&self, name: &str) -> Result<usize, String> {
        self.model
            .nodes
            .iter()
            .position(|n| n.name == name)
            .ok_or_else(|| missing(&self.model, &format!("node named {name}")))
    }

    /// One tick of actor `id` of `stage`: clips for what it does, the
    /// pose after them, its feet set on the ground, the arm's reach and
    /// the head's look at `look_at` (a world point); returns the clip
    /// marks passed (footsteps).
    pub fn tick(
        &mut self,
        stage: &Stage,
        id: ActorId,
        tick: u64,
        look_at: Option<Vec3>,
    ) -> Vec<String> {
        let actor = &stage.actors[id];
        let step = self.was.map_or(0.0, |w| w.distance(actor.pos));
        self.was = Some(actor.pos);
        let speed = step * HZ as f32;
        let _ = self.animator.set_parameter(0, speed);
        // Feet planted: the clips play as fast as the actor moves over
        // how far their root would have gone (it was taken out of them).
        let walked = self.animator.root_motion().translation.length() * HZ as f32;
        if walked > 0.05 && speed > 0.05 {
            self.rate = (self.rate * speed / walked).clamp(0.5, 2.0);
            let _ = self.animator.set_speed(0, self.rate);
        }
        let action = if actor.reaching.is_some() {
            Action::Reach
        } else if actor.speech.is_some() && speed < 0.05 {
            Action::Talk
        } else {
            Action::None
        };
        if action != self.action {
            let _ = match action {
                Action::Reach => self
                    .animator
                    .play(1, Play::clip(self.clips.reach).once(), FADE),
                Action::Talk => self.animator.play(1, Play::clip(self.clips.talk), FADE),
                Action::None => self.animator.stop(1, FADE),
            };
            self.action = action;
        }
        if (tick + self.blink_offset).is_multiple_of(BLINK_EVERY) {
            let _ = self
                .animator
                .play(2, Play::clip(self.clips.blink).once(), 0);
        }
        self.animator.tick(&self.model);
        self.pose.clone_from(self.animator.pose());
        // The clips walk on level ground: on the hill each foot is set
        // down where the ground is under it (the hips first, so the reach
        // after starts from where the shoulder then is).
        stage.plant_feet(id, &mut self.pose);
        actor.pose_reach(&mut self.pose);
        if let Some(target) = look_at {
            zoetrope::model::look_at(
                &self.model,
                &mut self.pose,
                &self.limits,
                self.head,
                Vec3::Z,
                target,
                actor.root(),
            );
        }
        self.animator
            .events()
            .iter()
            .map(|e| e.name.clone())
            .collect()
    }

    /// Where the head is, in the world, for `actor` standing as it does.
    pub fn head(&self, actor: &Actor) -> Vec3 {
        let mut world = Vec::new();
        self.pose.world_into(&self.model, actor.root(), &mut world);
        world
            .get(self.head)
            .map_or(actor.root().translation.into(), |w| w.translation.into())
    }

    /// Sets the instance's joint segments to the pose, by handle.
    pub fn apply(&mut self, file: &mut DisplayFile) {
        let placed = !self.ids.is_empty() && self.ids.iter().flatten().all(|&id| file.contains(id));
        if !placed {
            self.ids = ModelMeshes::node_ids(&self.model, file, &self.name);
        }
        let _ = self
            .pose
            .apply_ids(&self.model, file, &self.ids, Affine3A::IDENTITY);
    }

    /// Bends the meshes to the pose, for the frame about to draw.
    pub fn draw(&self, renderer: &mut Renderer, file: &DisplayFile) {
        if let Err(e) = renderer.pose_model(&self.model, &self.meshes, file, &self.name, &self.pose)
        {
            log::warn!("{e}");
        }
    }
}

/// Metres a second clip `clip`'s root covers at its own speed: its root
/// translation channel's first to last key over its length (a clip
/// without one stands still).
fn walk_speed(model: &Model, clip: usize) -> f32 {
    let Some(animation) = model.animations.get(clip) else {
        return 0.0;
    };
    let len = animation.duration();
    let root = model.nodes.iter().position(|n| n.name == "root");
    let mut pose = Pose::rest(model);
    animation.sample(0.0, &mut pose);
    let start = root.map(|r| pose.local(model, r).translation);
    animation.sample(len, &mut pose);
    let end = root.map(|r| pose.local(model, r).translation);
    match (start, end) {
        (Some(a), Some(b)) if len > 0.0 => Vec3::from(b - a).length() / len,
        _ => 0.0,
    }
}
