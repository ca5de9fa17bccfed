//! Clips played on the fixed tick: one [`Animator`] an instance, with
//! layers of clips that cross-fade, blend by weight or by a parameter
//! (a blend space), add onto what is below, or cover only a joint
//! subtree; the moments the game marked reported as events; and the
//! root's walk taken out of the clip and handed to the game.
//!
//! Time is the tick count, never the wall clock: tick `k` after a clip
//! starts shows it `k - 1` ticks in (times speed), so a run repeats
//! exactly and a clip's pose at a tick is known in advance.

use glam::{Affine3A, Quat, Vec3, Vec4};

use super::{Model, Pose};

/// What a clip does at its end.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Repeat {
    /// Holds its last pose ([`Animator::finished`] then says so).
    Once,
    /// Starts again.
    #[default]
    Loop,
    /// Plays backwards to the start, then forwards again.
    PingPong,
}

/// One clip to play: which, how fast, from where, and what at its end.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Play {
    /// The clip: an index into [`Model::animations`].
    pub clip: usize,
    /// Clip seconds a second of ticks (1: as authored; negative plays
    /// backwards).
    pub speed: f32,
    /// What happens at its end.
    pub repeat: Repeat,
    /// Where it starts, in clip seconds.
    pub start: f32,
}

impl Play {
    /// Clip `clip` looping at its own speed from its start.
    pub fn clip(clip: usize) -> Play {
        Play {
            clip,
            speed: 1.0,
            repeat: Repeat::Loop,
            start: 0.0,
        }
    }

    /// Played once, holding its last pose.
    pub fn once(self) -> Play {
        Play {
            repeat: Repeat::Once,
            ..self
        }
    }

    /// Played forwards and back.
    pub fn ping_pong(self) -> Play {
        Play {
            repeat: Repeat::PingPong,
            ..self
        }
    }

    /// Played at `speed` times its own.
    pub fn speed(self, speed: f32) -> Play {
        Play { speed, ..self }
    }

    /// Started `seconds` in.
    pub fn from(self, seconds: f32) -> Play {
        Play {
            start: seconds,
            ..self
        }
    }
}

/// Clips placed along one parameter (speed: idle at 0, walk at 1.4, run
/// at 4), the two either side of the parameter blended by how near it
/// is to each. The clips keep step: all run through the same fraction of
/// their length each tick, at a rate blended from theirs, so a walk's
/// and a run's feet land together.
#[derive(Clone, Debug, PartialEq)]
pub struct BlendSpace {
    /// Each clip's place on the parameter, in increasing order.
    points: Vec<(f32, usize)>,
    /// Where on it the blend is.
    pub parameter: f32,
    /// How fast, as for [`Play::speed`].
    pub speed: f32,
    /// What happens at the clips' end.
    pub repeat: Repeat,
}

impl BlendSpace {
    /// Clips at their places (`(place, clip)`; places that are not
    /// numbers are left out), looping, the parameter at the first place.
    pub fn new(points: &[(f32, usize)]) -> BlendSpace {
        let mut points: Vec<(f32, usize)> =
            points.iter().copied().filter(|p| p.0.is_finite()).collect();
        points.sort_by(|a, b| a.0.total_cmp(&b.0));
        BlendSpace {
            parameter: points.first().map_or(0.0, |p| p.0),
            points,
            speed: 1.0,
            repeat: Repeat::Loop,
        }
    }

    /// The same, its parameter at `parameter`.
    pub fn at(self, parameter: f32) -> BlendSpace {
        BlendSpace { parameter, ..self }
    }

    /// The clips and places, in increasing order of place.
    pub fn points(&self) -> &[(f32, usize)] {
        &self.points
    }

    /// The two clips the parameter lies between and their weights
    /// (summing to 1; a clip past either end alone at 1).
    pub fn weights(&self) -> [(usize, f32); 2] {
        let (Some(first), Some(last)) = (self.points.first(), self.points.last()) else {
            return [(0, 0.0); 2];
        };
        let x = self.parameter;
        if x.partial_cmp(&first.0) != Some(std::cmp::Ordering::Greater) {
            return [(first.1, 1.0), (first.1, 0.0)];
        }
        if x >= last.0 {
            return [(last.1, 1.0), (last.1, 0.0)];
        }
        let i = self.points.partition_point(|p| p.0 <= x).saturating_sub(1);
        let (a, b) = (
            self.points[i],
            self.points[(i + 1).min(self.points.len() - 1)],
        );
        let s = if b.0 > a.0 {
            (x - a.0) / (b.0 - a.0)
        } else {
            0.0
        };
        [(a.1, 1.0 - s), (b.1, s)]
    }
}

/// What a layer plays.
#[derive(Clone, Debug, PartialEq)]
pub enum Motion {
    /// One clip.
    Clip(Play),
    /// Clips blended along a parameter.
    Blend(BlendSpace),
    /// Nothing: what is below shows (fading to it stops a layer).
    Rest,
}

impl From<Play> for Motion {
    fn from(p: Play) -> Motion {
        Motion::Clip(p)
    }
}

impl From<BlendSpace> for Motion {
    fn from(b: BlendSpace) -> Motion {
        Motion::Blend(b)
    }
}

/// How a layer meets the pose below it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Blend {
    /// Its pose takes the place of the one below, by the layer's weight.
    #[default]
    Override,
    /// Its clips' change from their first pose is added to the one below
    /// (a nod on top of a walk).
    Additive,
}

/// How much of a layer each node takes: a joint subtree (the arm that
/// waves while the legs walk) or everything else.
#[derive(Clone, Debug, PartialEq)]
pub struct Mask {
    /// Per node, 0 (untouched) to 1.
    weights: Vec<f32>,
}

impl Mask {
    /// Node `node` and everything under it (nothing for a node `model`
    /// lacks).
    pub fn subtree(model: &Model, node: usize) -> Mask {
        let mut weights = vec![0.0; model.nodes.len()];
        let mut stack = vec![node];
        while let Some(i) = stack.pop() {
            let (Some(w), Some(n)) = (weights.get_mut(i), model.nodes.get(i)) else {
                continue;
            };
            // A tree from a file has no cycle; a model made in code might.
            if *w == 1.0 {
                continue;
            }
            *w = 1.0;
            stack.extend(&n.children);
        }
        Mask { weights }
    }

    /// Everything this mask leaves out, and nothing it covers.
    pub fn inverted(self) -> Mask {
        Mask {
            weights: self.weights.into_iter().map(|w| 1.0 - w).collect(),
        }
    }

    /// How much of the layer node `node` takes.
    pub fn weight(&self, node: usize) -> f32 {
        self.weights.get(node).copied().unwrap_or(0.0)
    }
}

/// A marked moment a clip reached on the last tick.
#[derive(Clone, Debug, PartialEq)]
pub struct ClipEvent {
    /// The layer playing it.
    pub layer: usize,
    /// The clip (an index into [`Model::animations`]).
    pub clip: usize,
    /// The mark's name.
    pub name: String,
    /// The mark's time in the clip, in seconds.
    pub time: f32,
}

/// How far the root walked and turned on the last tick, in the actor's
/// own frame as it stood at the tick's start: the game moves the actor
/// by it (`actor = actor * motion.transform()`), and the root stays
/// where the clip started, so the feet do not slide.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RootMotion {
    /// Over the ground (`y` is zero: a clip's bob stays in the pose).
    pub translation: Vec3,
    /// About +Y, in radians.
    pub yaw: f32,
}

impl RootMotion {
    /// As a transform: the turn about the translated point.
    pub fn transform(&self) -> Affine3A {
        Affine3A::from_rotation_translation(Quat::from_rotation_y(self.yaw), self.translation)
    }

    /// This step, then `next` (taken in the frame this one ends in).
    fn then(self, next: RootMotion) -> RootMotion {
        RootMotion {
            translation: self.translation + Quat::from_rotation_y(self.yaw) * next.translation,
            yaw: self.yaw + next.yaw,
        }
    }
}

/// Why an [`Animator`] could not do what was asked.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum AnimatorError {
    /// No layer of that index.
    #[error("no layer {0} (the animator has {1})")]
    NoLayer(usize, usize),
    /// No clip of that index or name in the model.
    #[error("no clip {0} in {1}")]
    NoClip(String, String),
}

/// A motion playing on a layer, and how far faded in.
#[derive(Clone, Debug)]
struct Run {
    motion: Motion,
    /// Its raw time is `origin + ticks * rate`: seconds for a clip,
    /// cycles for a blend space, unbounded (the repeat folds it).
    origin: f64,
    ticks: u64,
    rate: f64,
    /// The raw time the last tick showed (`None` before the first), and
    /// the one before it: the marks and root walk between them are the
    /// last tick's.
    shown: Option<f64>,
    before: Option<f64>,
    /// Ticks to fade in over, and ticks faded so far.
    fade: u32,
    faded: u32,
}

/// One clip a run shows: which, its share of the run, and its raw time
/// in seconds.
#[derive(Clone, Copy, Debug)]
struct Part {
    clip: usize,
    share: f32,
    raw: f64,
    len: f64,
    repeat: Repeat,
}

impl Run {
    fn new(motion: Motion, fade: u32, lens: &[f64], hz: f64) -> Run {
        let origin = match &motion {
            Motion::Clip(p) => f64::from(p.start),
            _ => 0.0,
        };
        let mut run = Run {
            motion,
            origin,
            ticks: 0,
            rate: 0.0,
            shown: None,
            before: None,
            fade,
            faded: 0,
        };
        run.rate = run.rate_for(lens, hz);
        run
    }

    /// The raw time the next tick shows.
    fn next(&self) -> f64 {
        self.origin + self.ticks as f64 * self.rate
    }

    /// Raw time a tick: clip seconds for a clip; for a blend space the
    /// cycles its clips' rates blend to.
    fn rate_for(&self, lens: &[f64], hz: f64) -> f64 {
        let rate = match &self.motion {
            Motion::Clip(p) => f64::from(p.speed),
            Motion::Blend(b) => {
                let cycles: f64 = b
                    .weights()
                    .iter()
                    .filter_map(|&(c, w)| {
                        let len = *lens.get(c)?;
                        (len > 0.0).then(|| f64::from(w) / len)
                    })
                    .sum();
                f64::from(b.speed) * cycles
            }
            Motion::Rest => 0.0,
        } / hz;
        if rate.is_finite() { rate } else { 0.0 }
    }

    /// Starts counting ticks anew at a new rate (a speed or a parameter
    /// changed), so what was played stays.
    fn rebase(&mut self, lens: &[f64], hz: f64) {
        // The next tick moves on from what the last one showed at the
        // new rate.
        if let Some(shown) = self.shown {
            self.origin = shown;
            self.ticks = 1;
        }
        self.rate = self.rate_for(lens, hz);
    }

    /// How far faded in, 0 to 1.
    fn fraction(&self) -> f32 {
        if self.fade == 0 {
            1.0
        } else {
            self.faded as f32 / self.fade as f32
        }
    }

    /// The clips shown at raw time `raw` (at most two).
    fn parts(&self, raw: f64, lens: &[f64]) -> [Option<Part>; 2] {
        let len = |c: usize| lens.get(c).copied();
        match &self.motion {
            Motion::Clip(p) => [
                len(p.clip).map(|len| Part {
                    clip: p.clip,
                    share: 1.0,
                    raw,
                    len,
                    repeat: p.repeat,
                }),
                None,
            ],
            Motion::Blend(b) => b.weights().map(|(clip, share)| {
                let len = len(clip)?;
                (share > 0.0).then_some(Part {
                    clip,
                    share,
                    // Cycles to seconds: a blend space's cycle is each
                    // clip's whole length.
                    raw: raw * len,
                    len,
                    repeat: b.repeat,
                })
            }),
            Motion::Rest => [None, None],
        }
    }

    /// Whether a run played once has reached its end (its start, played
    /// backwards) on the last tick.
    fn is_finished(&self, lens: &[f64]) -> bool {
        let (Some(raw), end) = (
            self.shown,
            match &self.motion {
                Motion::Clip(p) if p.repeat == Repeat::Once => lens.get(p.clip).copied(),
                Motion::Blend(b) if b.repeat == Repeat::Once => Some(1.0),
                _ => None,
            },
        ) else {
            return false;
        };
        end.is_some_and(|end| {
            if self.rate < 0.0 {
                raw <= 0.0
            } else {
                raw >= end
            }
        })
    }
}

/// Raw time folded into one clip length by `repeat`.
fn fold(raw: f64, len: f64, repeat: Repeat) -> f64 {
    if len.is_nan() || len <= 0.0 || !raw.is_finite() {
        return 0.0;
    }
    match repeat {
        Repeat::Once => raw.clamp(0.0, len),
        Repeat::Loop => raw.rem_euclid(len),
        Repeat::PingPong => {
            let m = raw.rem_euclid(2.0 * len);
            if m > len { 2.0 * len - m } else { m }
        }
    }
}

/// A wrap of an angle into -π..π.
fn wrap(a: f32) -> f32 {
    let tau = std::f32::consts::TAU;
    let w = (a + std::f32::consts::PI).rem_euclid(tau) - std::f32::consts::PI;
    if w.is_finite() { w } else { 0.0 }
}

/// A rotation's turn about +Y (its twist about the up axis).
fn yaw_of(r: Quat) -> f32 {
    let y = 2.0 * r.y.atan2(r.w);
    wrap(y)
}

/// The most times one mark fires on one tick (a clip far shorter than a
/// tick at a high speed would otherwise fire it without end).
const MAX_FIRES: i64 = 64;

/// How many times a mark at `e` seconds is passed going from raw time
/// `prev` to `now` (first tick: `prev` is `None`, and a mark exactly
/// where it starts fires), in a clip `len` long repeated by `repeat`.
fn passes(e: f64, prev: Option<f64>, now: f64, len: f64, repeat: Repeat) -> i64 {
    if !(0.0..=len).contains(&e) || len.is_nan() || len <= 0.0 {
        return i64::from(prev.is_none() && e == 0.0 && fold(now, len, repeat) == 0.0);
    }
    let Some(prev) = prev else {
        return i64::from(fold(now, len, repeat) == e);
    };
    let (lo, hi) = (prev.min(now), prev.max(now));
    // Times of the mark, `first + k * period`, within lo < t <= hi.
    let within = |first: f64, period: f64| {
        let n = ((hi - first) / period).floor() - ((lo - first) / period).floor();
        if n.is_finite() {
            (n as i64).clamp(0, MAX_FIRES)
        } else {
            0
        }
    };
    match repeat {
        Repeat::Once => i64::from(lo.clamp(0.0, len) < e && e <= hi.clamp(0.0, len)),
        Repeat::Loop => within(e, len),
        Repeat::PingPong => {
            let back = if e > 0.0 && e < len {
                within(2.0 * len - e, 2.0 * len)
            } else {
                0
            };
            (within(e, 2.0 * len) + back).min(MAX_FIRES)
        }
    }
}

/// A layer: the runs fading over each other, and how it meets the pose
/// below.
#[derive(Clone, Debug)]
struct Layer {
    blend: Blend,
    mask: Option<Mask>,
    weight: f32,
    runs: Vec<Run>,
    /// Each run's weight on the last tick.
    weights: Vec<f32>,
}

/// What of a node a clip moves: bits of its translation, rotation,
/// scale and morph weights.
const MOVES_T: u8 = 1;
const MOVES_R: u8 = 2;
const MOVES_S: u8 = 4;
const MOVES_W: u8 = 8;

/// One node's override blend so far: weighted sums of what the clips
/// move, and per property (translation, rotation, scale, weights) the
/// weight summed.
#[derive(Clone, Copy, Debug, Default)]
struct Sum {
    t: Vec3,
    r: Vec4,
    s: Vec3,
    w: [f32; 4],
}

/// Which channels of each clip move the root (translation, rotation).
#[derive(Clone, Debug)]
struct Root {
    node: usize,
    channels: Vec<(Option<usize>, Option<usize>)>,
}

/// Plays a model's clips on one instance, tick by tick: layers of clips
/// that cross-fade ([`play`](Self::play) with a fade), blend along a
/// parameter ([`BlendSpace`]), add onto the layer below
/// ([`Blend::Additive`]) or cover a joint subtree ([`Mask`]). Each
/// [`tick`](Self::tick) leaves the [`pose`](Self::pose), the
/// [`events`](Self::events) of marks reached, and the
/// [`root_motion`](Self::root_motion) of the tick.
///
/// ```
/// use zoetrope::model::{Animator, Model, Play};
///
/// let model = Model::load("tests/models/AnimatedTriangle.gltf")?;
/// let mut animator = Animator::new(&model, 60);
/// animator.play(0, Play::clip(0), 0)?;
/// for _ in 0..16 {
///     animator.tick(&model);
/// }
/// // The 16th tick shows the clip 15/60 s in: a quarter turn.
/// let turn = animator.pose().rotations[0];
/// assert!(turn.angle_between(zoetrope::glam::Quat::from_rotation_z(1.5708)) < 1e-3);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Debug)]
pub struct Animator {
    hz: f64,
    /// Per clip, its length in seconds.
    lens: Vec<f64>,
    /// Per clip, the nodes its channels move, each once, with what of
    /// them (`MOVES_*` bits).
    touched: Vec<Vec<(usize, u8)>>,
    layers: Vec<Layer>,
    rest: Pose,
    pose: Pose,
    /// A clip sampled alone, and (additive layers) its first pose.
    scratch: Pose,
    reference: Pose,
    sums: Vec<Sum>,
    weight_sums: Vec<f32>,
    /// The nodes a layer's clips move this tick, each once (`stamp`
    /// marks those already listed).
    union: Vec<usize>,
    stamp: Vec<u32>,
    stamp_now: u32,
    events: Vec<ClipEvent>,
    root: Option<Root>,
    root_motion: RootMotion,
}

impl Animator {
    /// An animator for instances of `model`, ticking `hz` times a second,
    /// with one layer (0, the base: [`Blend::Override`], weight 1) and
    /// nothing playing: the pose is the file's.
    pub fn new(model: &Model, hz: u32) -> Animator {
        let n = model.nodes.len();
        let touched = model
            .animations
            .iter()
            .map(|a| {
                let mut nodes: Vec<(usize, u8)> = a
                    .channels
                    .iter()
                    .filter(|c| c.node < n)
                    .map(|c| {
                        let bit = match c.property {
                            super::Property::Translation(_) => MOVES_T,
                            super::Property::Rotation(_) => MOVES_R,
                            super::Property::Scale(_) => MOVES_S,
                            super::Property::Weights(_) => MOVES_W,
                        };
                        (c.node, bit)
                    })
                    .collect();
                nodes.sort_unstable();
                // One entry a node, its bits together.
                let mut merged: Vec<(usize, u8)> = Vec::with_capacity(nodes.len());
                for (node, bit) in nodes {
                    match merged.last_mut() {
                        Some(last) if last.0 == node => last.1 |= bit,
                        _ => merged.push((node, bit)),
                    }
                }
                merged
            })
            .collect();
        let rest = Pose::rest(model);
        Animator {
            hz: f64::from(hz.max(1)),
            lens: model
                .animations
                .iter()
                .map(|a| f64::from(a.duration()))
                .collect(),
            touched,
            layers: vec![Layer {
                blend: Blend::Override,
                mask: None,
                weight: 1.0,
                runs: Vec::new(),
                weights: Vec::new(),
            }],
            pose: rest.clone(),
            scratch: rest.clone(),
            reference: rest.clone(),
            sums: vec![Sum::default(); n],
            weight_sums: vec![0.0; rest.weights.len()],
            rest,
            union: Vec::new(),
            stamp: vec![0; n],
            stamp_now: 0,
            events: Vec::new(),
            root: None,
            root_motion: RootMotion::default(),
        }
    }

    /// Adds a layer over the others, playing nothing yet, at weight 1;
    /// returns its index. `mask` limits it to some nodes (`None`: all).
    pub fn add_layer(&mut self, blend: Blend, mask: Option<Mask>) -> usize {
        self.layers.push(Layer {
            blend,
            mask,
            weight: 1.0,
            runs: Vec::new(),
            weights: Vec::new(),
        });
        self.layers.len() - 1
    }

    /// How many layers it has.
    pub fn layers(&self) -> usize {
        self.layers.len()
    }

    fn layer_mut(&mut self, layer: usize) -> Result<&mut Layer, AnimatorError> {
        let n = self.layers.len();
        self.layers
            .get_mut(layer)
            .ok_or(AnimatorError::NoLayer(layer, n))
    }

    /// Sets how much of a layer shows, 0 to 1 (a `Track` can drive it
    /// tick by tick).
    pub fn set_weight(&mut self, layer: usize, weight: f32) -> Result<(), AnimatorError> {
        let w = if weight.is_nan() {
            0.0
        } else {
            weight.clamp(0.0, 1.0)
        };
        self.layer_mut(layer)?.weight = w;
        Ok(())
    }

    /// Starts `motion` on `layer`, fading it in over `fade` ticks over
    /// what the layer played (0: at once). The next tick shows its start.
    pub fn play(
        &mut self,
        layer: usize,
        motion: impl Into<Motion>,
        fade: u32,
    ) -> Result<(), AnimatorError> {
        let motion = motion.into();
        let clips = self.lens.len();
        let missing = match &motion {
            Motion::Clip(p) => (p.clip >= clips).then_some(p.clip),
            Motion::Blend(b) => b.points().iter().map(|p| p.1).find(|&c| c >= clips),
            Motion::Rest => None,
        };
        if let Some(c) = missing {
            return Err(AnimatorError::NoClip(
                c.to_string(),
                format!("a model of {clips} clips"),
            ));
        }
        let run = Run::new(motion, fade, &self.lens, self.hz);
        self.layer_mut(layer)?.runs.push(run);
        Ok(())
    }

    /// Starts the clip named `name` of `model` on `layer`, looping, as
    /// [`play`](Self::play) does (a script's `PLAY` statement names one).
    pub fn play_named(
        &mut self,
        model: &Model,
        layer: usize,
        name: &str,
        fade: u32,
    ) -> Result<(), AnimatorError> {
        let clip = model
            .animations
            .iter()
            .position(|a| a.name == name)
            .ok_or_else(|| AnimatorError::NoClip(format!("{name:?}"), model.path.clone()))?;
        self.play(layer, Play::clip(clip), fade)
    }

    /// Fades `layer` out over `fade` ticks, to the pose below it.
    pub fn stop(&mut self, layer: usize, fade: u32) -> Result<(), AnimatorError> {
        self.play(layer, Motion::Rest, fade)
    }

    /// Sets the parameter of the blend space playing last on `layer`
    /// (nothing if it plays none); its clips keep their place in step.
    pub fn set_parameter(&mut self, layer: usize, parameter: f32) -> Result<(), AnimatorError> {
        let (lens, hz) = (std::mem::take(&mut self.lens), self.hz);
        let result = self.layer_mut(layer).map(|l| {
            if let Some(run) = l.runs.last_mut()
                && let Motion::Blend(b) = &mut run.motion
                && b.parameter != parameter
            {
                b.parameter = parameter;
                run.rebase(&lens, hz);
            }
        });
        self.lens = lens;
        result
    }

    /// Sets the speed of what plays last on `layer`, from the next tick.
    pub fn set_speed(&mut self, layer: usize, speed: f32) -> Result<(), AnimatorError> {
        let (lens, hz) = (std::mem::take(&mut self.lens), self.hz);
        let result = self.layer_mut(layer).map(|l| {
            if let Some(run) = l.runs.last_mut() {
                match &mut run.motion {
                    Motion::Clip(p) => p.speed = speed,
                    Motion::Blend(b) => b.speed = speed,
                    Motion::Rest => {}
                }
                run.rebase(&lens, hz);
            }
        });
        self.lens = lens;
        result
    }

    /// Moves what plays last on `layer` to `time`: clip seconds for a
    /// clip, the fraction of a cycle for a blend space. The next tick
    /// shows it there, and passes no mark on the way.
    pub fn seek(&mut self, layer: usize, time: f32) -> Result<(), AnimatorError> {
        if let Some(run) = self.layer_mut(layer)?.runs.last_mut() {
            run.origin = if time.is_finite() {
                f64::from(time)
            } else {
                0.0
            };
            run.ticks = 0;
            run.shown = None;
            run.before = None;
        }
        Ok(())
    }

    /// Takes node `root`'s walk over the ground and its turn about +Y
    /// out of the base layer's clips: the pose keeps the root where each
    /// clip starts, and [`root_motion`](Self::root_motion) says how far
    /// it went each tick. `None` leaves clips as authored.
    pub fn set_root_motion(&mut self, model: &Model, root: Option<usize>) {
        self.root = root.filter(|&r| r < model.nodes.len()).map(|node| Root {
            node,
            channels: model
                .animations
                .iter()
                .map(|a| {
                    let find = |want: fn(&super::Property) -> bool| {
                        a.channels
                            .iter()
                            .position(|c| c.node == node && want(&c.property))
                    };
                    (
                        find(|p| matches!(p, super::Property::Translation(_))),
                        find(|p| matches!(p, super::Property::Rotation(_))),
                    )
                })
                .collect(),
        });
    }

    /// The pose the last tick left.
    pub fn pose(&self) -> &Pose {
        &self.pose
    }

    /// The marks the last tick reached, in layer order.
    pub fn events(&self) -> &[ClipEvent] {
        &self.events
    }

    /// How far the root walked and turned on the last tick (zero without
    /// [`set_root_motion`](Self::set_root_motion)).
    pub fn root_motion(&self) -> RootMotion {
        self.root_motion
    }

    /// Whether what plays last on `layer`, played once, has reached its
    /// end.
    pub fn finished(&self, layer: usize) -> bool {
        self.layers
            .get(layer)
            .and_then(|l| l.runs.last())
            .is_some_and(|r| r.is_finished(&self.lens))
    }

    /// Where in its clip what plays last on `layer` stood on the last
    /// tick, in seconds (a blend space: its first clip's); `None` before
    /// a tick showed it.
    pub fn time(&self, layer: usize) -> Option<f32> {
        let run = self.layers.get(layer)?.runs.last()?;
        let part = run
            .parts(run.shown?, &self.lens)
            .into_iter()
            .flatten()
            .next()?;
        Some(fold(part.raw, part.len, part.repeat) as f32)
    }

    /// Each run's weight on `layer` on the last tick, oldest first (those
    /// faded out are gone).
    pub fn run_weights(&self, layer: usize) -> &[f32] {
        self.layers.get(layer).map_or(&[], |l| &l.weights)
    }

    /// One fixed step: every clip moves a tick on, fades advance, and
    /// the pose, events and root motion are made anew. `model` is the
    /// one the animator was made for.
    pub fn tick(&mut self, model: &Model) {
        self.events.clear();
        self.root_motion = RootMotion::default();
        let mut layers = std::mem::take(&mut self.layers);
        for layer in &mut layers {
            for run in &mut layer.runs {
                let now = run.next();
                run.ticks += 1;
                run.faded = (run.faded + 1).min(run.fade);
                run.before = run.shown.replace(now);
            }
            weigh(layer);
        }
        self.pose.clone_from(&self.rest);
        for (li, layer) in layers.iter().enumerate() {
            self.fire(model, li, layer);
            match layer.blend {
                Blend::Override => self.override_layer(model, layer),
                Blend::Additive => self.add_layer_pose(model, layer),
            }
            if li == 0 {
                self.take_root_motion(model, layer);
            }
        }
        self.layers = layers;
    }
}

/// Each run's weight on `layer`: the newest its fade fraction, each older
/// one what is left of its own; runs under one wholly faded in are gone.
fn weigh(layer: &mut Layer) {
    if let Some(full) = layer.runs.iter().rposition(|r| r.fraction() >= 1.0) {
        layer.runs.drain(..full);
    }
    layer.weights.clear();
    layer.weights.resize(layer.runs.len(), 0.0);
    let mut left = 1.0f32;
    for (w, run) in layer.weights.iter_mut().zip(&layer.runs).rev() {
        let f = run.fraction();
        *w = left * f;
        left *= 1.0 - f;
    }
}

impl Animator {
    /// The clips showing on `layer` this tick with their weights: each
    /// run's weight times its part's share, where above zero.
    fn shown_parts<'a>(
        &'a self,
        layer: &'a Layer,
    ) -> impl Iterator<Item = (&'a Run, Part, f32)> + 'a {
        layer
            .runs
            .iter()
            .zip(&layer.weights)
            .filter(|(_, w)| **w > 0.0)
            .flat_map(move |(run, &w)| {
                run.shown
                    .map(|raw| run.parts(raw, &self.lens))
                    .into_iter()
                    .flatten()
                    .flatten()
                    .map(move |p| (run, p, w * p.share))
            })
            .filter(|(_, _, w)| *w > 0.0)
    }

    /// The raw seconds `run` showed the tick before, for `part`.
    fn before(run: &Run, part: &Part) -> Option<f64> {
        let b = run.before?;
        Some(match run.motion {
            Motion::Blend(_) => b * part.len,
            _ => b,
        })
    }

    /// Reports the marks the clips showing on `layer` passed this tick.
    fn fire(&mut self, model: &Model, li: usize, layer: &Layer) {
        let mut events = std::mem::take(&mut self.events);
        for (run, part, _) in self.shown_parts(layer) {
            let Some(clip) = model.animations.get(part.clip) else {
                continue;
            };
            let before = Self::before(run, &part);
            for mark in &clip.marks {
                let n = passes(
                    f64::from(mark.time),
                    before,
                    part.raw,
                    part.len,
                    part.repeat,
                );
                for _ in 0..n {
                    events.push(ClipEvent {
                        layer: li,
                        clip: part.clip,
                        name: mark.name.clone(),
                        time: mark.time,
                    });
                }
            }
        }
        self.events = events;
    }

    /// Lists, each once, the nodes the clips showing on `layer` move,
    /// and zeroes their sums.
    fn gather(&mut self, layer: &Layer) {
        self.stamp_now = self.stamp_now.wrapping_add(1);
        if self.stamp_now == 0 {
            self.stamp.fill(0);
            self.stamp_now = 1;
        }
        let mut union = std::mem::take(&mut self.union);
        union.clear();
        let clips: Vec<usize> = self.shown_parts(layer).map(|(_, p, _)| p.clip).collect();
        for clip in clips {
            for &(n, _) in self.touched.get(clip).into_iter().flatten() {
                if self.stamp[n] != self.stamp_now {
                    self.stamp[n] = self.stamp_now;
                    union.push(n);
                }
            }
        }
        for &n in &union {
            self.sums[n] = Sum::default();
            if let Some(r) = self.rest.weight_range(n) {
                self.weight_sums[r].fill(0.0);
            }
        }
        self.union = union;
    }

    /// Samples `part`'s clip at its shown time into the scratch pose
    /// (and, `first`, at its start into the reference pose), each node
    /// it moves first set to rest (so keys that cannot be sampled leave
    /// rest, not another clip's value).
    fn sample(&mut self, model: &Model, part: &Part, first: bool) {
        let (Some(clip), Some(touched)) =
            (model.animations.get(part.clip), self.touched.get(part.clip))
        else {
            return;
        };
        for &(n, _) in touched {
            self.scratch.copy_node(&self.rest, n);
            if first {
                self.reference.copy_node(&self.rest, n);
            }
        }
        if first {
            clip.sample(0.0, &mut self.reference);
        }
        clip.sample(
            fold(part.raw, part.len, part.repeat) as f32,
            &mut self.scratch,
        );
    }

    /// An override layer: the weighted mean of what its clips move,
    /// over what is below where their weights sum under one (a
    /// property no clip moves stays as below), then mixed into the pose
    /// by the layer's weight and mask.
    fn override_layer(&mut self, model: &Model, layer: &Layer) {
        let parts: Vec<(Part, f32)> = self.shown_parts(layer).map(|(_, p, w)| (p, w)).collect();
        // One clip wholly over all of the pose: what it moves is its
        // sample, sampled straight into the pose (most ticks of most
        // characters).
        if let ([(part, w)], None) = (parts.as_slice(), &layer.mask)
            && *w >= 1.0
            && layer.weight >= 1.0
            && let Some(clip) = model.animations.get(part.clip)
        {
            clip.sample(fold(part.raw, part.len, part.repeat) as f32, &mut self.pose);
            return;
        }
        self.gather(layer);
        if self.union.is_empty() {
            return;
        }
        for (part, w) in &parts {
            let w = *w;
            self.sample(model, part, false);
            let touched = std::mem::take(&mut self.touched[part.clip]);
            for &(n, bits) in &touched {
                let sum = &mut self.sums[n];
                if bits & MOVES_T != 0 {
                    sum.t += self.scratch.translations[n] * w;
                    sum.w[0] += w;
                }
                if bits & MOVES_R != 0 {
                    let mut r = Vec4::from(self.scratch.rotations[n]);
                    // The shorter way round from what is below.
                    if r.dot(Vec4::from(self.pose.rotations[n])) < 0.0 {
                        r = -r;
                    }
                    sum.r += r * w;
                    sum.w[1] += w;
                }
                if bits & MOVES_S != 0 {
                    sum.s += self.scratch.scales[n] * w;
                    sum.w[2] += w;
                }
                if bits & MOVES_W != 0
                    && let Some(range) = self.rest.weight_range(n)
                {
                    sum.w[3] += w;
                    for (acc, v) in self.weight_sums[range.clone()]
                        .iter_mut()
                        .zip(&self.scratch.weights[range])
                    {
                        *acc += v * w;
                    }
                }
            }
            self.touched[part.clip] = touched;
        }
        for i in 0..self.union.len() {
            let n = self.union[i];
            let m = layer.weight * layer.mask.as_ref().map_or(1.0, |k| k.weight(n));
            if m <= 0.0 {
                continue;
            }
            let sum = self.sums[n];
            // Weights under one leave the rest to what is below; the
            // layer then takes `m` of the mean.
            let mix = |below: Vec4, sum: Vec4, w: f32| {
                let left = (1.0 - w).max(0.0);
                let mean = (sum + below * left) / (w + left);
                if m >= 1.0 { mean } else { below.lerp(mean, m) }
            };
            let pose = &mut self.pose;
            if sum.w[0] > 0.0 {
                let t = mix(
                    pose.translations[n].extend(0.0),
                    sum.t.extend(0.0),
                    sum.w[0],
                );
                pose.translations[n] = t.truncate();
            }
            if sum.w[1] > 0.0 {
                let below = Vec4::from(pose.rotations[n]);
                let r = mix(below, sum.r, sum.w[1]);
                pose.rotations[n] = Quat::from_vec4(r.normalize_or(Vec4::W));
            }
            if sum.w[2] > 0.0 {
                let s = mix(pose.scales[n].extend(0.0), sum.s.extend(0.0), sum.w[2]);
                pose.scales[n] = s.truncate();
            }
            if sum.w[3] > 0.0
                && let Some(range) = self.rest.weight_range(n)
            {
                let w = sum.w[3];
                let left = (1.0 - w).max(0.0);
                for (out, acc) in pose.weights[range.clone()]
                    .iter_mut()
                    .zip(&self.weight_sums[range])
                {
                    let mean = (acc + *out * left) / (w + left);
                    *out = if m >= 1.0 {
                        mean
                    } else {
                        *out + (mean - *out) * m
                    };
                }
            }
            pose.touch(n);
        }
    }

    /// An additive layer: each clip's change from its own first pose,
    /// by its weight and the layer's, added onto the pose.
    fn add_layer_pose(&mut self, model: &Model, layer: &Layer) {
        self.gather(layer);
        let parts: Vec<(Part, f32)> = self.shown_parts(layer).map(|(_, p, w)| (p, w)).collect();
        for (part, w) in &parts {
            self.sample(model, part, true);
            for &(n, _) in &self.touched[part.clip] {
                let m = *w * layer.weight * layer.mask.as_ref().map_or(1.0, |k| k.weight(n));
                if m <= 0.0 {
                    continue;
                }
                let (now, first) = (&self.scratch, &self.reference);
                let pose = &mut self.pose;
                pose.translations[n] += (now.translations[n] - first.translations[n]) * m;
                let turn = first.rotations[n].inverse() * now.rotations[n];
                pose.rotations[n] = (pose.rotations[n] * Quat::IDENTITY.slerp(turn, m)).normalize();
                let ratio = Vec3::select(
                    first.scales[n].cmpne(Vec3::ZERO),
                    now.scales[n] / first.scales[n],
                    Vec3::ONE,
                );
                pose.scales[n] *= Vec3::ONE.lerp(ratio, m);
                if let Some(range) = self.rest.weight_range(n) {
                    for ((out, v), f) in pose.weights[range.clone()]
                        .iter_mut()
                        .zip(&now.weights[range.clone()])
                        .zip(&first.weights[range])
                    {
                        *out += (v - f) * m;
                    }
                }
                pose.touch(n);
            }
        }
    }

    /// The root's place over the ground and its yaw in clip `clip` at
    /// `time` seconds (the rest pose's where the clip does not move it).
    fn root_at(&self, model: &Model, root: &Root, clip: usize, time: f32) -> (Vec3, f32) {
        let n = root.node;
        let (mut t, mut r) = (self.rest.translations[n], self.rest.rotations[n]);
        if let (Some(a), Some(&(ct, cr))) = (model.animations.get(clip), root.channels.get(clip)) {
            if let Some(super::Property::Translation(k)) =
                ct.and_then(|c| a.channels.get(c)).map(|c| &c.property)
            {
                t = k.sample(time).unwrap_or(t);
            }
            if let Some(super::Property::Rotation(k)) =
                cr.and_then(|c| a.channels.get(c)).map(|c| &c.property)
            {
                r = k.sample(time).unwrap_or(r);
            }
        }
        (t, yaw_of(r))
    }

    /// The root's walk from `u` to `v` seconds within one cycle of clip
    /// `clip`, whose first pose has the root at `start` turned `yaw0`:
    /// in the actor's frame at `u`, whose origin moves as the root does
    /// over the ground while the pose keeps the root at `start`.
    fn step(
        &self,
        model: &Model,
        root: &Root,
        clip: usize,
        u: f64,
        v: f64,
        start: (Vec3, f32),
    ) -> RootMotion {
        let flat = |p: Vec3| Vec3::new(p.x, 0.0, p.z);
        let at = |time: f64| {
            let (p, yaw) = self.root_at(model, root, clip, time as f32);
            let turn = wrap(yaw - start.1);
            // Where the actor stands: the root over the ground, less the
            // start turned as the root has.
            (flat(p) - Quat::from_rotation_y(turn) * flat(start.0), turn)
        };
        let ((au, tu), (av, tv)) = (at(u), at(v));
        RootMotion {
            translation: Quat::from_rotation_y(-tu) * (av - au),
            yaw: wrap(tv - tu),
        }
    }

    /// The root walk of one part from raw `before` to raw `now` seconds,
    /// a looping clip's wraps taken a cycle at a time.
    fn walk(&self, model: &Model, root: &Root, part: &Part, before: f64, now: f64) -> RootMotion {
        let (len, c) = (part.len, part.clip);
        let start = self.root_at(model, root, c, 0.0);
        let (u, v) = (fold(before, len, part.repeat), fold(now, len, part.repeat));
        if part.repeat != Repeat::Loop || len.is_nan() || len <= 0.0 {
            return self.step(model, root, c, u, v, start);
        }
        let (ku, kv) = ((before / len).floor(), (now / len).floor());
        if ku == kv {
            return self.step(model, root, c, u, v, start);
        }
        // Forwards: to the end, whole cycles, from the start; backwards
        // the other way.
        let (end, begin) = if now > before { (len, 0.0) } else { (0.0, len) };
        let cycle = self.step(model, root, c, begin, end, start);
        let mut walk = self.step(model, root, c, u, end, start);
        for _ in 1..((kv - ku).abs() as i64).min(MAX_FIRES) {
            walk = walk.then(cycle);
        }
        walk.then(self.step(model, root, c, begin, v, start))
    }

    /// The base layer's root walk this tick, its clips' walks blended by
    /// their weights; the root pinned in the pose where the clips start.
    fn take_root_motion(&mut self, model: &Model, layer: &Layer) {
        let Some(root) = self.root.take() else {
            return;
        };
        let n = root.node;
        let m = layer.weight * layer.mask.as_ref().map_or(1.0, |k| k.weight(n));
        let mut motion = RootMotion::default();
        let (mut start, mut yaw0, mut total) = (Vec3::ZERO, 0.0, 0.0);
        for (run, part, w) in self.shown_parts(layer) {
            let w = w * m;
            if w <= 0.0 {
                continue;
            }
            if let Some(before) = Self::before(run, &part) {
                let walk = self.walk(model, &root, &part, before, part.raw);
                motion.translation += walk.translation * w;
                motion.yaw += walk.yaw * w;
            }
            let (p, y) = self.root_at(model, &root, part.clip, 0.0);
            start += p * w;
            yaw0 += y * w;
            total += w;
        }
        if total > 0.0 {
            let (start, yaw0) = (start / total, yaw0 / total);
            let r = self.pose.rotations[n];
            let turn = wrap(yaw_of(r) - yaw0);
            let t = self.pose.translations[n];
            self.pose.translations[n] = Vec3::new(start.x, t.y, start.z);
            self.pose.rotations[n] = Quat::from_rotation_y(-turn) * r;
            self.pose.touch(n);
        }
        self.root_motion = motion;
        self.root = Some(root);
    }
}
