//! Running a linear-list script against a display file and a camera.
//!
//! Evaluation is a pure function of the frame: the pose of every object at
//! frame `f` comes from the statements alone, so seeking, replays and
//! reloading a changed script mid-run all show the same picture.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::time::SystemTime;

use glam::{Affine3A, Quat, Vec2, Vec3};

use super::morph::{Morph, Rule};
use super::palette::Cycle;
use super::script::{Action, Script, Statement};
use crate::primitive::{Color, Primitive};
use crate::segment::DisplayFile;
use crate::source::SourceError;
use crate::view::Camera2d;

/// Something a script asks of the rest of the game at a frame.
#[derive(Clone, Debug, PartialEq)]
pub enum ScriptEvent {
    /// Start a cel clip on an object.
    Play {
        /// The object.
        object: String,
        /// The clip.
        clip: String,
    },
    /// Play a sound.
    Sound {
        /// Its name.
        name: String,
    },
}

/// An object's pose at a frame, relative to where it was bound.
#[derive(Clone, Debug, PartialEq)]
pub struct Pose {
    /// Applied before the object's own transformation.
    pub transform: Affine3A,
    /// Alpha, 0 to 1.
    pub alpha: f32,
    /// Set by SHOW / HIDE; `None` leaves visibility alone.
    pub visible: Option<bool>,
    /// An active morph: the target object and how far along.
    pub morph: Option<(String, f32)>,
}

/// The camera's change at a frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraPose {
    /// Added to the centre.
    pub pan: Vec2,
    /// Multiplies the zoom.
    pub zoom: f32,
    /// Added to the tilt, in radians.
    pub tilt: f32,
}

/// Fraction done of `st` at `frame`, or `None` before it starts.
fn progress(st: &Statement, frame: u32) -> Option<f32> {
    if frame < st.start {
        return None;
    }
    Some(st.spacing.progress(frame - st.start, st.end - st.start))
}

impl Script {
    /// The statements changing `object`, in the order they compose: by start
    /// frame, then file order.
    fn on_object<'a>(&'a self, object: &'a str) -> impl Iterator<Item = &'a Statement> + 'a {
        let mut v: Vec<(usize, &Statement)> = self
            .statements
            .iter()
            .enumerate()
            .filter(|(_, s)| s.action.object() == Some(object))
            .collect();
        v.sort_by_key(|(i, s)| (s.start, *i));
        v.into_iter().map(|(_, s)| s)
    }

    /// The objects the script names, in first-use order.
    pub fn objects(&self) -> Vec<&str> {
        let mut seen = Vec::new();
        for s in &self.statements {
            let names = [
                s.action.object(),
                match &s.action {
                    Action::Morph { to, .. } => Some(to.as_str()),
                    _ => None,
                },
            ];
            for n in names.into_iter().flatten() {
                if !seen.contains(&n) {
                    seen.push(n);
                }
            }
        }
        seen
    }

    /// `object`'s pose at `frame`; rotations and scales turn about `pivot`
    /// (the object's centre where it was bound), carried by earlier moves.
    pub fn pose(&self, object: &str, frame: u32, pivot: Vec2) -> Pose {
        let mut pose = Pose {
            transform: Affine3A::IDENTITY,
            alpha: 1.0,
            visible: None,
            morph: None,
        };
        for st in self.on_object(object) {
            let Some(p) = progress(st, frame) else {
                continue;
            };
            let about = |t: &Affine3A, m: Affine3A| {
                let c = t.transform_point3(pivot.extend(0.0));
                Affine3A::from_translation(c) * m * Affine3A::from_translation(-c) * *t
            };
            match &st.action {
                Action::Move { by, .. } => {
                    pose.transform =
                        Affine3A::from_translation((*by * p).extend(0.0)) * pose.transform;
                }
                Action::Rotate { axis, degrees, .. } => {
                    let axis = match axis {
                        1 => Vec3::X,
                        2 => Vec3::Y,
                        _ => Vec3::Z,
                    };
                    let r = Affine3A::from_quat(Quat::from_axis_angle(
                        axis,
                        (degrees * p).to_radians(),
                    ));
                    pose.transform = about(&pose.transform, r);
                }
                Action::Scale { by, .. } => {
                    let s = Vec2::ONE + (*by - Vec2::ONE) * p;
                    pose.transform = about(&pose.transform, Affine3A::from_scale(s.extend(1.0)));
                }
                Action::Fade { to, .. } => pose.alpha += (to - pose.alpha) * p,
                Action::Show { .. } => pose.visible = Some(true),
                Action::Hide { .. } => pose.visible = Some(false),
                Action::Morph { to, .. } => pose.morph = Some((to.clone(), p)),
                _ => {}
            }
        }
        pose
    }

    /// The camera's change at `frame`.
    pub fn camera(&self, frame: u32) -> CameraPose {
        let mut pose = CameraPose {
            pan: Vec2::ZERO,
            zoom: 1.0,
            tilt: 0.0,
        };
        for st in &self.statements {
            let Some(p) = progress(st, frame) else {
                continue;
            };
            match &st.action {
                Action::Pan { by } => pose.pan += *by * p,
                Action::Zoom { by } => pose.zoom *= 1.0 + (by - 1.0) * p,
                Action::Tilt { degrees } => pose.tilt += (degrees * p).to_radians(),
                _ => {}
            }
        }
        pose
    }

    /// The palette cycles running at `frame`, with their palettes' names.
    pub fn cycles(&self, frame: u32) -> Vec<(&str, Cycle)> {
        self.statements
            .iter()
            .filter(|s| (s.start..=s.end).contains(&frame))
            .filter_map(|s| match &s.action {
                Action::Cycle {
                    palette,
                    low,
                    high,
                    rate,
                    mode,
                } => {
                    let mut c = Cycle::new(*low, *high, *rate);
                    c.mode = *mode;
                    Some((palette.as_str(), c))
                }
                _ => None,
            })
            .collect()
    }

    /// Events whose statements start at `frame`, in file order.
    pub fn events(&self, frame: u32) -> Vec<ScriptEvent> {
        self.statements
            .iter()
            .filter(|s| s.start == frame)
            .filter_map(|s| match &s.action {
                Action::Play { object, clip } => Some(ScriptEvent::Play {
                    object: object.clone(),
                    clip: clip.clone(),
                }),
                Action::Sound { name } => Some(ScriptEvent::Sound { name: name.clone() }),
                _ => None,
            })
            .collect()
    }
}

/// What an object was before the script touched it.
#[derive(Clone, Debug)]
struct Bound {
    segment: String,
    transform: Affine3A,
    tint: Color,
    visible: bool,
    pivot: Vec2,
    /// The object's polygon and colour, for morphs.
    shape: Option<(Vec<Vec2>, Color)>,
    morph_shown: Option<(String, u32)>,
    /// The segment's primitives before its first morph, to put back.
    unmorphed: Option<Vec<Primitive>>,
}

/// Plays a script on a display file and a camera.
///
/// Objects are bound to the segments of the same name unless
/// [`bind`](Self::bind) says otherwise. What a segment was when first
/// touched is remembered, and each frame's pose is applied on top of it.
#[derive(Clone, Debug)]
pub struct ScriptPlayer {
    script: Script,
    names: HashMap<String, String>,
    bound: HashMap<String, Bound>,
    camera: Option<Camera2d>,
    frame: u32,
    warned: Vec<String>,
    /// The script's objects, listed once per script rather than per frame.
    objects: Vec<String>,
}

impl ScriptPlayer {
    /// A player at frame 0.
    pub fn new(script: Script) -> Self {
        ScriptPlayer {
            objects: owned_objects(&script),
            script,
            names: HashMap::new(),
            bound: HashMap::new(),
            camera: None,
            frame: 0,
            warned: Vec::new(),
        }
    }

    /// Draws `object` with segment `segment`.
    pub fn bind(&mut self, object: &str, segment: &str) {
        self.names.insert(object.to_owned(), segment.to_owned());
        self.bound.remove(object);
    }

    /// The script.
    pub fn script(&self) -> &Script {
        &self.script
    }

    /// Swaps in a changed script, keeping the frame and what the objects
    /// were before the old script moved them.
    pub fn replace_script(&mut self, script: Script) {
        self.objects = owned_objects(&script);
        self.script = script;
    }

    /// The frame shown last.
    pub fn frame(&self) -> u32 {
        self.frame
    }

    /// True once the frame is past every statement.
    pub fn finished(&self) -> bool {
        self.frame >= self.script.end()
    }

    /// Shows `frame`: sets the segments' transforms, tints, visibility and
    /// morphed polygons and the camera; returns the events starting there.
    pub fn apply(
        &mut self,
        frame: u32,
        file: &mut DisplayFile,
        camera: &mut Camera2d,
    ) -> Vec<ScriptEvent> {
        self.frame = frame;
        let objects = std::mem::take(&mut self.objects);
        for object in &objects {
            if self.bind_now(object, file).is_none() {
                continue;
            }
            let b = &self.bound[object];
            let pose = self.script.pose(object, frame, b.pivot);
            let (segment, transform, mut tint, visible) =
                (b.segment.clone(), b.transform, b.tint, b.visible);
            tint.a = (f32::from(tint.a) * pose.alpha.clamp(0.0, 1.0)).round() as u8;
            // The segment exists: bind_now checked.
            let _ = file.set_transform(&segment, pose.transform * transform);
            let _ = file.set_tint(&segment, tint);
            let _ = file.set_visibility(&segment, pose.visible.unwrap_or(visible));
            match pose.morph {
                Some((target, p)) => self.morph(object, &target, p, file),
                // Before a morph's start (a scrub back): the shape as bound.
                None => self.unmorph(object, file),
            }
        }
        self.objects = objects;
        let base = *self.camera.get_or_insert(*camera);
        let c = self.script.camera(frame);
        camera.center = base.center + c.pan;
        camera.zoom = base.zoom * c.zoom;
        camera.tilt = base.tilt + c.tilt;
        self.script.events(frame)
    }

    /// Remembers what `object`'s segment is, the first time it is seen.
    fn bind_now(&mut self, object: &str, file: &DisplayFile) -> Option<()> {
        if self.bound.contains_key(object) {
            return Some(());
        }
        let segment = self
            .names
            .get(object)
            .cloned()
            .unwrap_or_else(|| object.to_owned());
        let Some(row) = file.row(&segment) else {
            if !self.warned.iter().any(|w| w == object) {
                log::warn!(
                    "script: object \"{object}\" has no segment \"{segment}\"; its statements are skipped"
                );
                self.warned.push(object.to_owned());
            }
            return None;
        };
        let attrs = row.attributes;
        let prims = file.primitives(&segment).unwrap_or(&[]);
        let bounds = prims
            .iter()
            .filter_map(Primitive::bounds)
            .reduce(crate::primitive::Rect::union);
        let local_centre = bounds.map_or(Vec2::ZERO, |r| (r.min + r.max) * 0.5);
        let pivot = attrs
            .transform
            .transform_point3(local_centre.extend(0.0))
            .truncate();
        let shape = prims.iter().find_map(|p| match p {
            Primitive::Polygon { points, color, .. } => Some((points.clone(), *color)),
            _ => None,
        });
        self.bound.insert(
            object.to_owned(),
            Bound {
                segment,
                transform: attrs.transform,
                tint: attrs.tint,
                visible: attrs.visible,
                pivot,
                shape,
                morph_shown: None,
                unmorphed: None,
            },
        );
        Some(())
    }

    /// Replaces `object`'s polygon with the in-between at `p` towards
    /// `target`'s (both as first bound), when it changed.
    fn morph(&mut self, object: &str, target: &str, p: f32, file: &mut DisplayFile) {
        if self.bind_now(target, file).is_none() {
            return;
        }
        let key = (target.to_owned(), (p * 1e6) as u32);
        let (Some(from), Some(to)) = (
            self.bound[object].shape.clone(),
            self.bound[target].shape.clone(),
        ) else {
            return;
        };
        if self.bound[object].morph_shown.as_ref() == Some(&key) {
            return;
        }
        let Some(m) = Morph::new(&from.0, &to.0, Rule::Edges) else {
            return;
        };
        let polygon = Primitive::polygon(m.at(p), from.1.lerp(to.1, p));
        let segment = self.bound[object].segment.clone();
        let before = file.primitives(&segment).map(<[Primitive]>::to_vec);
        if let Err(e) = file.replace_with(&segment, [polygon]) {
            log::warn!("script: cannot morph \"{object}\": {e}");
        }
        if let Some(b) = self.bound.get_mut(object) {
            b.morph_shown = Some(key);
            if b.unmorphed.is_none() {
                b.unmorphed = before;
            }
        }
    }

    /// Puts back what a morph replaced, once the frame is before it.
    fn unmorph(&mut self, object: &str, file: &mut DisplayFile) {
        let Some(b) = self.bound.get_mut(object) else {
            return;
        };
        if b.morph_shown.take().is_none() {
            return;
        }
        if let Some(primitives) = b.unmorphed.clone()
            && let Err(e) = file.replace_with(&b.segment, primitives)
        {
            log::warn!("script: cannot put \"{object}\" back from its morph: {e}");
        }
    }
}

fn owned_objects(script: &Script) -> Vec<String> {
    script.objects().into_iter().map(str::to_owned).collect()
}

/// A script file watched for changes, for editing while the game runs.
#[derive(Debug)]
pub struct ScriptWatcher {
    path: PathBuf,
    modified: Option<SystemTime>,
}

impl ScriptWatcher {
    /// Loads `path` and starts watching it.
    pub fn load(path: impl AsRef<Path>) -> Result<(ScriptWatcher, Script), SourceError> {
        Self::load_text(path.as_ref()).map(|(w, script, _)| (w, script))
    }

    /// The new script if the file changed since the last look; an error if
    /// it changed into something that does not parse (keep the old one).
    pub fn poll(&mut self) -> Option<Result<Script, SourceError>> {
        self.poll_text().map(|r| r.map(|(script, _)| script))
    }

    /// [`load`](Self::load), with the file's text (for editing it).
    pub(crate) fn load_text(path: &Path) -> Result<(ScriptWatcher, Script, String), SourceError> {
        let path = path.to_owned();
        let modified = modified(&path);
        let (script, text) = read_script(&path)?;
        Ok((ScriptWatcher { path, modified }, script, text))
    }

    /// [`poll`](Self::poll), with the file's text.
    pub(crate) fn poll_text(&mut self) -> Option<Result<(Script, String), SourceError>> {
        let now = modified(&self.path);
        if now == self.modified {
            return None;
        }
        self.modified = now;
        Some(read_script(&self.path))
    }
}

fn read_script(path: &Path) -> Result<(Script, String), SourceError> {
    let (name, text) = crate::source::read(path)?;
    Ok((Script::parse(&name, &text)?, text))
}

fn modified(path: &Path) -> Option<SystemTime> {
    std::fs::metadata(path).and_then(|m| m.modified()).ok()
}
