//! glTF animations: key frames of nodes' translation, rotation and scale,
//! sampled at a time in seconds and set on an instance's segments.

use glam::{Affine3A, Quat, Vec3, Vec4};
use gltf::accessor::{DataType, Dimensions};

// Outputs are floats or, for rotations (and with `KHR_mesh_quantization`
// any property), integers: the types a vertex attribute may have.
use super::geometry::{self, SCALAR as SCALAR_OUT, VEC3 as VEC3_OUT, VEC4 as VEC4_OUT};
use super::{MAX_ANIMATION_KEYS, Model, ModelError, Pose};
use crate::segment::{DisplayFile, SegmentError};

/// How a [`Keys`] track goes from one key to the next (glTF's sampler
/// interpolation).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interpolation {
    /// Straight (rotations by the shorter arc).
    Linear,
    /// Holds each key until the next.
    Step,
    /// A cubic Hermite spline through the keys, with the tangents the
    /// file gives (three values a key: in-tangent, value, out-tangent).
    CubicSpline,
}

/// One property's key frames: times in seconds, strictly increasing, and
/// the values at them (for [`Interpolation::CubicSpline`], three a key).
#[derive(Clone, Debug, PartialEq)]
pub struct Keys<T> {
    /// When, in seconds.
    pub times: Vec<f32>,
    /// What: one a time, or an in-tangent, value and out-tangent a time.
    pub values: Vec<T>,
    /// How the in-betweens are made.
    pub interpolation: Interpolation,
}

/// What a channel moves.
#[derive(Clone, Debug, PartialEq)]
pub enum Property {
    /// The node's translation.
    Translation(Keys<Vec3>),
    /// The node's rotation.
    Rotation(Keys<Quat>),
    /// The node's scale.
    Scale(Keys<Vec3>),
    /// The morph-target weights of the node's mesh.
    Weights(MorphKeys),
}

/// One node's property over time.
#[derive(Clone, Debug, PartialEq)]
pub struct Channel {
    /// The node's index in [`Model::nodes`].
    pub node: usize,
    /// What moves, and its keys.
    pub property: Property,
}

/// A named set of channels played together (a walk, a door opening).
#[derive(Clone, Debug, PartialEq)]
pub struct Animation {
    /// Its name, or `animation{index}`.
    pub name: String,
    /// The channels, in file order.
    pub channels: Vec<Channel>,
    /// Named moments of the clip (a foot down), which an
    /// [`Animator`](super::Animator) reports as [`ClipEvent`](super::ClipEvent)s
    /// on the tick that reaches them; none from the file, the game marks
    /// them ([`Animation::mark`]).
    pub marks: Vec<Mark>,
}

/// A named moment of an [`Animation`].
#[derive(Clone, Debug, PartialEq)]
pub struct Mark {
    /// When, in seconds from the clip's start.
    pub time: f32,
    /// What happens then (`"left foot"`).
    pub name: String,
}

/// Values that key frames in-between: translations and scales
/// ([`Vec3`]) and rotations ([`Quat`]).
pub trait Keyed: Copy {
    /// The value `t` of the way from `a` to `b`.
    fn linear(a: Self, b: Self, t: f32) -> Self;
    /// A tangent times a number (the key interval).
    fn times(self, by: f32) -> Self;
    /// The cubic Hermite blend at `s` of `v0` (leaving along `out0`) and
    /// `v1` (arriving along `in1`), the tangents already scaled by the
    /// key interval.
    fn cubic(v0: Self, out0: Self, in1: Self, v1: Self, s: f32) -> Self;
}

impl Keyed for Vec3 {
    fn linear(a: Self, b: Self, t: f32) -> Self {
        a.lerp(b, t)
    }
    fn times(self, by: f32) -> Self {
        self * by
    }
    fn cubic(v0: Self, out0: Self, in1: Self, v1: Self, s: f32) -> Self {
        let [a, b, c, d] = hermite(s);
        v0 * a + out0 * b + v1 * c + in1 * d
    }
}

/// Below this dot product of two unit quaternions (keys more than 0.098
/// rad of turn apart) a rotation in-between is a slerp; above it, a
/// normalised lerp, whose quaternion stays within 2e-6 of the slerp's
/// there (about 4e-6 rad; the test below measures it) at a fraction of
/// the cost: clips keyed at a frame rate mostly turn less than that from
/// key to key.
const NLERP_ABOVE: f32 = 0.9988;

impl Keyed for Quat {
    fn linear(a: Self, b: Self, t: f32) -> Self {
        let d = a.dot(b);
        if d.abs() < NLERP_ABOVE {
            return a.slerp(b, t);
        }
        // The shorter way round, as slerp goes.
        let b = if d < 0.0 { -b } else { b };
        let v = Vec4::from(a).lerp(Vec4::from(b), t);
        Quat::from_vec4(v.normalize_or(Vec4::from(a)))
    }
    // A rotation's tangent is a plain 4-vector, not a rotation.
    fn times(self, by: f32) -> Self {
        Quat::from_vec4(Vec4::from(self) * by)
    }
    fn cubic(v0: Self, out0: Self, in1: Self, v1: Self, s: f32) -> Self {
        let [a, b, c, d] = hermite(s);
        let v =
            Vec4::from(v0) * a + Vec4::from(out0) * b + Vec4::from(v1) * c + Vec4::from(in1) * d;
        // The spline leaves the unit sphere between keys: back onto it.
        Quat::from_vec4(v.normalize_or(Vec4::W))
    }
}

/// The cubic Hermite basis at `s` in 0..1: weights of the first value,
/// its out-tangent, the second value and its in-tangent.
fn hermite(s: f32) -> [f32; 4] {
    let (s2, s3) = (s * s, s * s * s);
    [
        2.0 * s3 - 3.0 * s2 + 1.0,
        s3 - 2.0 * s2 + s,
        -2.0 * s3 + 3.0 * s2,
        s3 - s2,
    ]
}

impl Keyed for f32 {
    fn linear(a: Self, b: Self, t: f32) -> Self {
        a + (b - a) * t
    }
    fn times(self, by: f32) -> Self {
        self * by
    }
    fn cubic(v0: Self, out0: Self, in1: Self, v1: Self, s: f32) -> Self {
        let [a, b, c, d] = hermite(s);
        v0 * a + out0 * b + v1 * c + in1 * d
    }
}

/// Where a time falls among a track's keys.
#[derive(Clone, Copy, Debug)]
pub(super) enum Span {
    /// On key `k`, or before the first, or past the last: its value.
    Key(usize),
    /// Between keys `k` and `k + 1`, `s` of the way, `dt` seconds apart.
    Between { k: usize, s: f32, dt: f32 },
}

/// Where `time` falls among `times`; `None` when there are none.
#[inline]
pub(super) fn span(times: &[f32], time: f32) -> Option<Span> {
    let (first, last) = (*times.first()?, times.len() - 1);
    // Before the first key, or not a number: the first key.
    if time.partial_cmp(&first) != Some(std::cmp::Ordering::Greater) {
        return Some(Span::Key(0));
    }
    if time >= times[last] {
        return Some(Span::Key(last));
    }
    // The key at or before `time`; the next is after it. Most clips are
    // keyed at a fixed rate, where the key is where the time's fraction
    // of the whole puts it: tried first, then searched for.
    let guess = ((time - first) / (times[last] - first) * last as f32) as usize;
    let k = match times.get(guess..guess + 2) {
        Some(&[t0, t1]) if t0 <= time && time < t1 => guess,
        _ => times.partition_point(|&t| t <= time).checked_sub(1)?,
    };
    let (t0, t1) = (times[k], *times.get(k + 1)?);
    Some(Span::Between {
        k,
        s: (time - t0) / (t1 - t0),
        dt: t1 - t0,
    })
}

impl<T: Keyed> Keys<T> {
    /// The value at `time` seconds: the first key's before it, the last
    /// key's after it. `None` when there are no keys, or too few values
    /// for them (keys read from a file always have enough).
    pub fn sample(&self, time: f32) -> Option<T> {
        let span = span(&self.times, time)?;
        // Straight between two keys, the commonest case, without the
        // general path's strides.
        if let (Interpolation::Linear, Span::Between { k, s, .. }) = (self.interpolation, span)
            && let Some(&[a, b]) = self.values.get(k..k + 2)
        {
            return Some(T::linear(a, b, s));
        }
        self.sample_at(span, 1, 0)
    }

    /// Element `j` of the `width` values a key holds (a morph channel's
    /// weights lie side by side), at `span`.
    #[inline]
    pub(super) fn sample_at(&self, span: Span, width: usize, j: usize) -> Option<T> {
        let cubic = self.interpolation == Interpolation::CubicSpline;
        let per_key = if cubic { 3 } else { 1 };
        // Part 0, 1, 2 of key k: a spline's in-tangent, value, out-tangent.
        let at = |k: usize, part: usize| {
            let i = (k.checked_mul(per_key)?.checked_add(part)?).checked_mul(width)?;
            self.values.get(i.checked_add(j)?).copied()
        };
        let value = |k: usize| at(k, usize::from(cubic));
        match span {
            Span::Key(k) => value(k),
            Span::Between { k, s, dt } => Some(match self.interpolation {
                Interpolation::Step => value(k)?,
                Interpolation::Linear => T::linear(value(k)?, value(k + 1)?, s),
                Interpolation::CubicSpline => {
                    let out0 = at(k, 2)?.times(dt);
                    let in1 = at(k + 1, 0)?.times(dt);
                    T::cubic(value(k)?, out0, in1, value(k + 1)?, s)
                }
            }),
        }
    }
}

/// A morph channel's keys: each key holds one weight a morph target of
/// the node's mesh, side by side (for a spline, the targets' in-tangents,
/// then their values, then their out-tangents).
#[derive(Clone, Debug, PartialEq)]
pub struct MorphKeys {
    /// How many weights a key holds: the mesh's morph targets.
    pub targets: usize,
    /// The keys, `targets` values a key (three times that for a spline).
    pub keys: Keys<f32>,
}

impl MorphKeys {
    /// Writes the weights at `time` seconds into `out` (one a target; a
    /// shorter `out` takes the first, a longer keeps the rest).
    pub fn sample_into(&self, time: f32, out: &mut [f32]) {
        let Some(span) = span(&self.keys.times, time) else {
            return;
        };
        for (j, w) in out.iter_mut().enumerate().take(self.targets) {
            if let Some(v) = self.keys.sample_at(span, self.targets, j) {
                *w = v;
            }
        }
    }
}

impl Property {
    /// Its keys' times.
    fn times(&self) -> &[f32] {
        match self {
            Property::Translation(k) | Property::Scale(k) => &k.times,
            Property::Rotation(k) => &k.times,
            Property::Weights(w) => &w.keys.times,
        }
    }
}

impl Animation {
    /// Its length in seconds: the last key of any channel.
    pub fn duration(&self) -> f32 {
        self.channels
            .iter()
            .filter_map(|c| c.property.times().last().copied())
            .fold(0.0, f32::max)
    }

    /// Marks the moment `time` seconds in as `name` (a footstep), for
    /// the animators that play this clip to report.
    pub fn mark(&mut self, time: f32, name: &str) {
        self.marks.push(Mark {
            time,
            name: name.to_owned(),
        });
    }

    /// Sets every property its channels move, at `time` seconds, in
    /// `pose`; what they do not move stays as it is. Channels naming a
    /// node `pose` does not have are passed over.
    pub fn sample(&self, time: f32, pose: &mut Pose) {
        for c in &self.channels {
            c.sample(time, pose);
        }
    }

    /// The local transform at `time` seconds of every node it moves, by
    /// node index: the animated properties at `time`, the rest as the
    /// node stands in the file.
    pub fn pose(&self, model: &Model, time: f32) -> Vec<(usize, Affine3A)> {
        let mut pose = Pose::rest(model);
        self.sample(time, &mut pose);
        (0..model.nodes.len())
            .filter(|&i| pose.is_moved(i))
            .map(|i| (i, pose.local(model, i)))
            .collect()
    }

    /// Poses the instance of `model` named `prefix` (made by
    /// [`ModelMeshes::instantiate`](super::ModelMeshes::instantiate) with
    /// the same `root`) at `time` seconds: each moved node's segment gets
    /// its transform then. Nodes outside the scene have no segment and
    /// are passed over. For a loop, pass `time % duration()`; an
    /// [`Animator`](super::Animator) plays, loops, blends and
    /// cross-fades clips on the tick.
    ///
    /// ```
    /// use zoetrope::DisplayFile;
    /// use zoetrope::glam::{Affine3A, Vec3};
    /// use zoetrope::model::{Model, ModelMeshes};
    ///
    /// // A triangle that turns once about +Z in a second.
    /// let model = Model::load("tests/models/AnimatedTriangle.gltf")?;
    /// let mut file = DisplayFile::new();
    /// let root = Affine3A::IDENTITY;
    /// // (A game takes the meshes from `Renderer::add_model`.)
    /// ModelMeshes::default().instantiate(&model, &mut file, "tri", root)?;
    /// let spin = &model.animations[0];
    /// // A quarter of a second in: a quarter turn.
    /// spin.apply(&model, &mut file, "tri", root, 0.25 % spin.duration())?;
    /// let t = file.row("tri/node0").unwrap().attributes.transform;
    /// assert!((t.transform_vector3(Vec3::X) - Vec3::Y).length() < 1e-4);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn apply(
        &self,
        model: &Model,
        file: &mut DisplayFile,
        prefix: &str,
        root: Affine3A,
        time: f32,
    ) -> Result<(), SegmentError> {
        let mut pose = Pose::rest(model);
        self.sample(time, &mut pose);
        pose.apply_nodes(model, file, prefix, root, true)
    }
}

impl Channel {
    /// Sets the property it moves at `time` seconds in `pose`.
    pub(super) fn sample(&self, time: f32, pose: &mut Pose) {
        let n = self.node;
        match &self.property {
            Property::Translation(k) => {
                if let Some(v) = k.sample(time) {
                    pose.set_translation(n, v);
                }
            }
            Property::Rotation(k) => {
                if let Some(v) = k.sample(time) {
                    pose.set_rotation(n, v);
                }
            }
            Property::Scale(k) => {
                if let Some(v) = k.sample(time) {
                    pose.set_scale(n, v);
                }
            }
            Property::Weights(w) => {
                if let Some(out) = pose.weights_mut(n) {
                    w.sample_into(time, out);
                }
            }
        }
    }
}

const TIMES: &[(DataType, Dimensions)] = &[(DataType::F32, Dimensions::Scalar)];

/// Every animation of `doc`, its accessors checked and its keys counted
/// against [`MAX_ANIMATION_KEYS`] before they are read. A channel moving
/// the morph weights of a node whose mesh has no morph targets moves
/// nothing, and is left out with a warning.
pub(super) fn read(
    doc: &gltf::Document,
    buffers: &[Vec<u8>],
    quantized: bool,
    path: &str,
) -> Result<Vec<Animation>, ModelError> {
    check_targets(doc.as_json()).map_err(|w| ModelError::data(path, w))?;
    let mut keys_left = MAX_ANIMATION_KEYS;
    let mut out = Vec::new();
    for a in doc.animations() {
        let mut channels = Vec::new();
        for (j, c) in a.channels().enumerate() {
            let what = |w: String| {
                ModelError::data(path, format!("animation {} channel {j}: {w}", a.index()))
            };
            let target = c.target();
            let sampler = c.sampler();
            let (input, output) = (sampler.input(), sampler.output());
            let property = target.property();
            let node = target.node().index();
            // How many values a key holds: one, or a weight a morph target.
            let width = match property {
                gltf::animation::Property::MorphTargetWeights => {
                    let targets = morph_targets(&target.node());
                    if targets == 0 {
                        log::warn!(
                            "{path}: animation {} channel {j} moves the morph weights of node \
                             {node}, which has no morph targets: left out",
                            a.index()
                        );
                        continue;
                    }
                    targets
                }
                _ => 1,
            };
            let want = match property {
                gltf::animation::Property::Rotation => VEC4_OUT,
                gltf::animation::Property::MorphTargetWeights => SCALAR_OUT,
                _ => VEC3_OUT,
            };
            geometry::check(&input, TIMES, buffers).map_err(what)?;
            geometry::check(&output, want, buffers).map_err(what)?;
            let count = (input.count() as u64).saturating_add(output.count() as u64);
            if count > keys_left {
                return Err(what(format!(
                    "the model's animations read more than {MAX_ANIMATION_KEYS} keys"
                )));
            }
            keys_left -= count;
            let interpolation = match sampler.interpolation() {
                gltf::animation::Interpolation::Linear => Interpolation::Linear,
                gltf::animation::Interpolation::Step => Interpolation::Step,
                gltf::animation::Interpolation::CubicSpline => Interpolation::CubicSpline,
            };
            let per_key = if interpolation == Interpolation::CubicSpline {
                3
            } else {
                1
            };
            // Checked before the times are read: the counts are the
            // accessors', and a lie is found without reading either.
            let want_values = (input.count() as u64)
                .saturating_mul(per_key)
                .saturating_mul(width as u64);
            if output.count() as u64 != want_values {
                return Err(what(format!(
                    "{} values for {} keys ({} a key)",
                    output.count(),
                    input.count(),
                    per_key * width as u64
                )));
            }
            let times = geometry::scalars(&input, buffers)
                .ok_or_else(|| what("its times cannot be read".to_owned()))?;
            if let Some(k) = (1..times.len())
                .find(|&k| times[k].partial_cmp(&times[k - 1]) != Some(std::cmp::Ordering::Greater))
            {
                return Err(what(format!(
                    "key {k}'s time {} does not come after key {}'s {}",
                    times[k],
                    k - 1,
                    times[k - 1]
                )));
            }
            if !times[0].is_finite() || !times[times.len() - 1].is_finite() {
                return Err(what("a key's time is not a finite number".to_owned()));
            }
            let property = match property {
                gltf::animation::Property::Rotation => {
                    // Rotations are normalised integers in the core spec.
                    let values: Vec<Vec4> = geometry::floats(&output, buffers, false)
                        .ok_or_else(|| what("its rotations cannot be read".to_owned()))?;
                    if values.iter().any(|v| !v.is_finite()) {
                        return Err(what("a rotation is not finite".to_owned()));
                    }
                    // Values are rotations; a spline's tangents are not.
                    let unit = |(i, v): (usize, &Vec4)| {
                        let value = per_key == 1 || i % 3 == 1;
                        Quat::from_vec4(if value { v.normalize_or(Vec4::W) } else { *v })
                    };
                    Property::Rotation(Keys {
                        times,
                        values: values.iter().enumerate().map(unit).collect(),
                        interpolation,
                    })
                }
                gltf::animation::Property::MorphTargetWeights => {
                    // Weights are normalised integers in the core spec.
                    let values = geometry::unit_scalars(&output, buffers)
                        .ok_or_else(|| what("its weights cannot be read".to_owned()))?;
                    if values.iter().any(|v| !v.is_finite()) {
                        return Err(what("a weight is not finite".to_owned()));
                    }
                    Property::Weights(MorphKeys {
                        targets: width,
                        keys: Keys {
                            times,
                            values,
                            interpolation,
                        },
                    })
                }
                p => {
                    let values: Vec<Vec3> = geometry::floats(&output, buffers, quantized)
                        .ok_or_else(|| what("its values cannot be read".to_owned()))?;
                    if values.iter().any(|v| !v.is_finite()) {
                        return Err(what("a value is not finite".to_owned()));
                    }
                    let keys = Keys {
                        times,
                        values,
                        interpolation,
                    };
                    if p == gltf::animation::Property::Translation {
                        Property::Translation(keys)
                    } else {
                        Property::Scale(keys)
                    }
                }
            };
            channels.push(Channel { node, property });
        }
        out.push(Animation {
            name: a
                .name()
                .map_or_else(|| format!("animation{}", a.index()), str::to_owned),
            channels,
            marks: Vec::new(),
        });
    }
    Ok(out)
}

/// How many morph targets the mesh `node` shows has: its first
/// primitive's (glTF asks every primitive of a mesh for the same number),
/// none without a mesh.
pub(super) fn morph_targets(node: &gltf::Node<'_>) -> usize {
    node.mesh()
        .and_then(|m| m.primitives().next())
        .map_or(0, |p| p.morph_targets().len())
}

/// What the `gltf` crate unwraps when it walks an animation and its
/// validation lets through (it checks the samplers' indices and names,
/// not the channels' targets): each channel's node, and its property's
/// name.
fn check_targets(root: &gltf::json::Root) -> Result<(), String> {
    use gltf::json::validation::Checked;
    for (i, a) in root.animations.iter().enumerate() {
        for (j, c) in a.channels.iter().enumerate() {
            let node = c.target.node.value();
            if node >= root.nodes.len() {
                return Err(format!(
                    "animation {i} channel {j}: node {node} of {}",
                    root.nodes.len()
                ));
            }
            if matches!(c.target.path, Checked::Invalid) {
                return Err(format!(
                    "animation {i} channel {j}: a path that is not a glTF property"
                ));
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Where keys are near enough for a normalised lerp, its quaternion
    /// stays within 2e-6 of the slerp's at every fraction of the way; and
    /// a wide step still slerps exactly.
    #[test]
    fn near_keys_in_between_as_slerp_does() {
        let mut worst = 0.0f32;
        for k in 0..200 {
            let axis = Vec3::new((k as f32).sin(), 1.0, (k as f32 * 0.7).cos()).normalize();
            let a = Quat::from_axis_angle(axis.cross(Vec3::X).normalize(), k as f32 * 0.03);
            // Just inside the bound: a turn of 0.0979 rad.
            let b = a * Quat::from_axis_angle(axis, 0.0979);
            assert!(a.dot(b) >= NLERP_ABOVE);
            for i in 0..=20 {
                let t = i as f32 / 20.0;
                let (got, want) = (Quat::linear(a, b, t), a.slerp(b, t));
                let off = (Vec4::from(got) - Vec4::from(want)).abs().max_element();
                worst = worst.max(off);
            }
        }
        assert!(worst < 2e-6, "{worst}");
        let (a, b) = (Quat::IDENTITY, Quat::from_rotation_z(1.0));
        assert_eq!(Quat::linear(a, b, 0.3), a.slerp(b, 0.3));
    }

    /// Keys built by hand may be empty, short of values or out of order:
    /// sampling them gives `None` or some key's value, never a panic.
    #[test]
    fn inconsistent_keys_sample_without_panicking() {
        let keys = |times: Vec<f32>, values: Vec<Vec3>, interpolation| Keys {
            times,
            values,
            interpolation,
        };
        let empty = keys(vec![], vec![], Interpolation::Linear);
        assert_eq!(empty.sample(0.5), None);
        let short = keys(vec![0.0, 1.0], vec![Vec3::X], Interpolation::Linear);
        assert_eq!(short.sample(0.0), Some(Vec3::X));
        assert_eq!(short.sample(0.5), None);
        let spline = keys(vec![0.0, 1.0], vec![Vec3::X; 4], Interpolation::CubicSpline);
        assert_eq!(spline.sample(0.5), None);
        let unsorted = vec![0.0, 5.0, 1.0, 2.0, 9.0];
        let messy = keys(unsorted, vec![Vec3::Y; 5], Interpolation::Step);
        for t in [-1.0, 0.5, 1.5, 3.0, 8.0, 10.0, f32::NAN] {
            assert!(messy.sample(t).is_none_or(|v| v == Vec3::Y), "{t}");
        }
    }
}
