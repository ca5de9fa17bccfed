//! Articulated bodies (the seed's parameterized systems): each joint's
//! degrees of freedom and their limits, relative to how it stands at
//! rest, and a pose's joints held inside them.

use glam::{Quat, Vec3};

use super::{Model, Pose};

/// How a joint may turn from its rest rotation, in its parent's space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Limit {
    /// Not at all.
    Fixed,
    /// About one axis only (an elbow, a knee), by `min` to `max` radians.
    Hinge {
        /// The axis, in the joint's own space at rest (made unit).
        axis: Vec3,
        /// The least turn, radians.
        min: f32,
        /// The most turn, radians.
        max: f32,
    },
    /// Any way within a cone about the bone (a shoulder, a hip), and
    /// twisted about it within a range.
    Ball {
        /// The bone's way (towards its child), in the joint's own space at
        /// rest (made unit).
        axis: Vec3,
        /// How far the bone may swing from `axis`, radians.
        cone: f32,
        /// The least twist about the bone, radians.
        twist_min: f32,
        /// The most twist about the bone, radians.
        twist_max: f32,
    },
}

/// The turn of `q` about unit `axis` (its twist), in -π..π.
fn twist_angle(q: Quat, axis: Vec3) -> f32 {
    let along = Vec3::new(q.x, q.y, q.z).dot(axis);
    let a = 2.0 * along.atan2(q.w);
    // atan2 of the half angle gives -2π..2π: back to -π..π.
    let pi = std::f32::consts::PI;
    if a > pi {
        a - 2.0 * pi
    } else if a < -pi {
        a + 2.0 * pi
    } else {
        a
    }
}

/// `x` held to `min..=max`, where the range is in order (a reversed or
/// NaN range holds it at `min`... or leaves it, for NaN).
fn hold(x: f32, min: f32, max: f32) -> f32 {
    if min <= max { x.clamp(min, max) } else { min }
}

impl Limit {
    /// `rotation` (a joint's, in its parent's space) moved to the nearest
    /// turn from `rest` this limit allows: a hinge keeps only its axis's
    /// part of the turn, in range; a ball its swing within the cone and
    /// its twist in range.
    pub fn clamp(&self, rest: Quat, rotation: Quat) -> Quat {
        let turn = rest.inverse() * rotation;
        let allowed = match *self {
            Limit::Fixed => Quat::IDENTITY,
            Limit::Hinge { axis, min, max } => {
                let Some(axis) = axis.try_normalize() else {
                    return rest;
                };
                Quat::from_axis_angle(axis, hold(twist_angle(turn, axis), min, max))
            }
            Limit::Ball {
                axis,
                cone,
                twist_min,
                twist_max,
            } => {
                let Some(axis) = axis.try_normalize() else {
                    return rest;
                };
                // turn = swing * twist, the twist about the bone.
                let angle = twist_angle(turn, axis);
                let twist = Quat::from_axis_angle(axis, angle);
                let swing = turn * twist.inverse();
                let (swing_axis, swing_angle) = swing.to_axis_angle();
                let swing_angle = if swing_angle > std::f32::consts::PI {
                    swing_angle - std::f32::consts::TAU
                } else {
                    swing_angle
                };
                let cone = cone.max(0.0);
                let swing = if swing_angle.abs() > cone && swing_axis.is_finite() {
                    Quat::from_axis_angle(swing_axis, cone * swing_angle.signum())
                } else {
                    swing
                };
                swing * Quat::from_axis_angle(axis, hold(angle, twist_min, twist_max))
            }
        };
        (rest * allowed).normalize()
    }

    /// Whether `rotation` is inside this limit (within `slack` radians).
    pub fn allows(&self, rest: Quat, rotation: Quat, slack: f32) -> bool {
        let held = self.clamp(rest, rotation);
        // The angle from the vector part of the difference: the arc
        // cosine of a dot product near 1 is off by some 1e-4 in f32.
        let d = held.inverse() * rotation;
        2.0 * Vec3::new(d.x, d.y, d.z).length().min(1.0).asin() <= slack
    }
}

/// The limits of a model's joints, by node; a node with none turns
/// freely.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Limits {
    by_node: Vec<Option<Limit>>,
    /// Each node's rest rotation, what its limit is relative to.
    rest: Vec<Quat>,
}

impl Limits {
    /// The limits `model`'s file declares in its nodes' extras
    /// ([`Model::limits`]; none for most files), for its nodes.
    pub fn new(model: &Model) -> Limits {
        let rest = Pose::rest(model);
        let mut limits = Limits {
            by_node: vec![None; model.nodes.len()],
            rest: rest.rotations,
        };
        for &(node, limit) in &model.limits {
            limits.set(node, limit);
        }
        limits
    }

    /// Limits node `node` (nothing for a node the model lacks).
    pub fn set(&mut self, node: usize, limit: Limit) {
        if let Some(l) = self.by_node.get_mut(node) {
            *l = Some(limit);
        }
    }

    /// Node `node`'s limit.
    pub fn get(&self, node: usize) -> Option<Limit> {
        self.by_node.get(node).copied().flatten()
    }

    /// Node `node`'s rest rotation, what its limit is relative to.
    pub(super) fn rest(&self, node: usize) -> Quat {
        self.rest.get(node).copied().unwrap_or(Quat::IDENTITY)
    }

    /// Node `node`'s rotation in `pose` held inside its limit.
    pub fn hold(&self, pose: &mut Pose, node: usize) {
        if let (Some(limit), Some(&rest), Some(&r)) = (
            self.get(node),
            self.rest.get(node),
            pose.rotations.get(node),
        ) {
            let held = limit.clamp(rest, r);
            if held != r {
                pose.set_rotation(node, held);
            }
        }
    }

    /// Every limited joint of `pose` held inside its limit.
    pub fn hold_all(&self, pose: &mut Pose) {
        for node in 0..self.by_node.len() {
            self.hold(pose, node);
        }
    }

    /// The joints `pose` holds outside their limits (beyond `slack`
    /// radians), by node: what a clip that breaks them shows.
    pub fn broken(&self, pose: &Pose, slack: f32) -> Vec<usize> {
        (0..self.by_node.len())
            .filter(
                |&n| match (self.get(n), self.rest.get(n), pose.rotations.get(n)) {
                    (Some(l), Some(&rest), Some(&r)) => !l.allows(rest, r, slack),
                    _ => false,
                },
            )
            .collect()
    }
}

impl Limits {
    /// Reads a limits file for `model` (the format is on
    /// [`parse`](Self::parse)).
    pub fn load(
        model: &Model,
        path: impl AsRef<std::path::Path>,
    ) -> Result<Limits, crate::source::SourceError> {
        let (name, text) = crate::source::read(path.as_ref())?;
        Limits::parse(model, &name, &text)
    }

    /// Parses the text of a limits file named `file` for `model`: one
    /// joint a line, named as the file names its node (a word, or a
    /// quoted string for a name with other characters), angles in
    /// radians, axes in the joint's own space at rest; `#` comments,
    /// errors by line and column (a joint the model lacks, a reversed
    /// range, a joint named twice). What it says of a joint replaces what
    /// the file's extras said ([`Model::limits`]).
    ///
    /// ```text
    /// # kind  joint     what
    /// hinge   knee_l    axis 1 0 0   range -2.4 0
    /// ball    hip_l     axis 0 -1 0  cone 1.2   twist -0.3 0.3
    /// fixed   "jaw.001"
    /// ```
    pub fn parse(
        model: &Model,
        file: &str,
        text: &str,
    ) -> Result<Limits, crate::source::SourceError> {
        use crate::source::{Cursor, Diagnostics, Tok, lex};
        let mut errors = Diagnostics::default();
        let mut limits = Limits::new(model);
        let mut named = vec![false; model.nodes.len()];
        for (i, line) in crate::source::lines(text) {
            let tokens = lex(i + 1, line, &mut errors);
            let Some(kind) = tokens.first() else {
                continue;
            };
            let mut c = Cursor::new(&tokens, i + 1, line);
            c.next();
            let Some(joint) = c.next() else {
                c.expected("the joint's name", &mut errors);
                continue;
            };
            let name = match &joint.tok {
                Tok::Word(w) | Tok::Str(w) => w.as_str(),
                _ => {
                    errors.at(
                        joint,
                        format!("expected the joint's name, found {}", joint.describe()),
                    );
                    continue;
                }
            };
            let Some(node) = model.nodes.iter().position(|n| n.name == name) else {
                errors.at(joint, format!("{} has no node named {name:?}", model.path));
                continue;
            };
            if std::mem::replace(&mut named[node], true) {
                errors.at(joint, format!("{name:?} is limited twice"));
                continue;
            }
            if let Some(limit) = read_limit(kind, &mut c, &mut errors) {
                limits.set(node, limit);
            }
        }
        errors.finish(file, text, limits)
    }
}

/// One limit from the words after its kind (`kind`, then `c` at what
/// follows the joint: `axis 1 0 0 range -2.4 0`), checked; `None`, with
/// the mistake in `errors`, when it is not one.
fn read_limit(
    kind: &crate::source::Token,
    c: &mut crate::source::Cursor<'_>,
    errors: &mut crate::source::Diagnostics,
) -> Option<Limit> {
    use crate::source::Cursor;
    let mut numbers = |c: &mut Cursor<'_>, word: &str, what: &str, n: usize| {
        c.keyword(word, errors)?;
        let mut out = [0.0f32; 3];
        for slot in out.iter_mut().take(n) {
            *slot = c.number(what, errors)? as f32;
        }
        Some(out)
    };
    let limit = match kind.keyword().as_deref() {
        Some("FIXED") => Some(Limit::Fixed),
        Some("HINGE") => (|| {
            let axis = numbers(c, "AXIS", "the axis's x, y and z", 3)?;
            let [min, max, _] = numbers(c, "RANGE", "the least and most turn", 2)?;
            Some(Limit::Hinge {
                axis: Vec3::from(axis),
                min,
                max,
            })
        })(),
        Some("BALL") => (|| {
            let axis = numbers(c, "AXIS", "the bone's x, y and z", 3)?;
            let [cone, _, _] = numbers(c, "CONE", "the cone's angle", 1)?;
            let [twist_min, twist_max, _] = numbers(c, "TWIST", "the least and most twist", 2)?;
            Some(Limit::Ball {
                axis: Vec3::from(axis),
                cone,
                twist_min,
                twist_max,
            })
        })(),
        _ => {
            errors.at(
                kind,
                format!(
                    "expected `hinge`, `ball` or `fixed`, found {}",
                    kind.describe()
                ),
            );
            return None;
        }
    }?;
    c.end(errors);
    let bad = match limit {
        Limit::Hinge { axis, min, max } => (axis.length_squared() == 0.0)
            .then_some("the axis is no direction")
            .or((min > max).then_some("the range's least turn is past its most")),
        Limit::Ball {
            axis,
            cone,
            twist_min,
            twist_max,
        } => (axis.length_squared() == 0.0)
            .then_some("the axis is no direction")
            .or((cone < 0.0).then_some("the cone's angle is below 0"))
            .or((twist_min > twist_max).then_some("the least twist is past the most")),
        Limit::Fixed => None,
    };
    match bad {
        Some(why) => {
            errors.at(kind, why);
            None
        }
        None => Some(limit),
    }
}

/// The limit a node's glTF `extras` declare (`{"limit": "hinge axis 1 0
/// 0 range -2.4 0"}`: a limits file's line without the joint's name),
/// its mistakes placed in `text` as a limits file's are, under the name
/// `place`.
pub(super) fn parse_extra(place: &str, text: &str) -> Result<Limit, crate::source::SourceError> {
    use crate::source::{Cursor, Diagnostics, lex};
    let mut errors = Diagnostics::default();
    let tokens = lex(1, text, &mut errors);
    let limit = match tokens.first() {
        Some(kind) => {
            let mut c = Cursor::new(&tokens, 1, text);
            c.next();
            read_limit(kind, &mut c, &mut errors)
        }
        None => {
            Cursor::new(&tokens, 1, text).expected("`hinge`, `ball` or `fixed`", &mut errors);
            None
        }
    };
    errors
        .finish(place, text, limit)
        .map(|l| l.unwrap_or(Limit::Fixed))
}
