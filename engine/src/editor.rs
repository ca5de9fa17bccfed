//! In-game overlays for the people making a game, above the simulation
//! and beside the app: the [`TimelineEditor`], the timeline of a
//! linear-list script as an overlay a game opens with a key: scrub, step,
//! play from here, and drag a bar's ends to retime its statement, written
//! back to the script's file. (The frame-time graph is
//! [`profile::Profiler`](crate::profile::Profiler)'s.)

use std::path::{Path, PathBuf};

use glam::{Affine3A, Vec2, Vec3};
use thiserror::Error;

use crate::anim::timeline::{TICK_WIDTH, Timeline};
use crate::anim::{RetimeError, Script, ScriptWatcher, retime};
use crate::input::{Input, KeyCode, MouseButton};
use crate::segment::{DisplayFile, SegmentError};
use crate::source::SourceError;

/// How near a bar's end the pointer must be to grab it, in pixels.
pub const GRAB_DISTANCE: f32 = 3.0;

/// Why the editor could not do what it was asked.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum TimelineError {
    /// The file changed into something that does not parse (the editor
    /// keeps the script it had).
    #[error(transparent)]
    Reload(#[from] SourceError),
    /// An edit could not be written back.
    #[error("{path}: cannot write the edited script: {source}")]
    Write {
        /// The script's file.
        path: String,
        /// Why.
        source: std::io::Error,
    },
    /// The edited statement's line is no longer a statement (the file
    /// changed under the edit).
    #[error("{path}: {source}")]
    Retime {
        /// The script's file.
        path: String,
        /// Why.
        source: RetimeError,
    },
}

/// What the pointer holds.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Grab {
    /// The cursor: scrubbing.
    Cursor,
    /// A statement's start frame.
    Start(usize),
    /// A statement's end frame.
    End(usize),
    /// A one-frame statement or event, moved whole.
    Whole(usize),
}

/// A script's timeline as an editor inside a running game.
///
/// Closed, it does nothing but watch the file. Opened (with
/// [`toggle`](Self::toggle), on a key the game picks), its cursor holds
/// the frame the game should show the script at ([`frame`](Self::frame)),
/// paused; in [`update`](Self::update), once a tick:
///
/// - dragging anywhere on the view but a bar's end scrubs: the cursor
///   follows the pointer, frame-exact;
/// - `ArrowLeft` / `ArrowRight` (or `,` / `.`) step one frame, `Home`
///   goes to frame 0, `Space` plays from the cursor (one frame a tick,
///   stopping at the end) or pauses;
/// - dragging a bar's start or end (within [`GRAB_DISTANCE`]) retimes its
///   statement, live; a one-frame statement or event moves whole. On
///   release the two numbers are rewritten in the file ([`retime`]), its
///   comments and layout kept, and the watcher reloads it as it reloads
///   any edit. A bar's end cannot be dragged past the view's last frame.
///
/// The game draws it with [`draw`](Self::draw), applies
/// [`script`](Self::script) to its player whenever `update` says it
/// changed, and ignores clicks that [`covers`](Self::covers) says landed
/// on the view.
#[derive(Debug)]
pub struct TimelineEditor {
    path: PathBuf,
    text: String,
    script: Script,
    watcher: ScriptWatcher,
    origin: Vec2,
    width: f32,
    view: Timeline,
    open: bool,
    frame: u32,
    playing: bool,
    grab: Option<Grab>,
    /// The grabbed statement's frames when grabbed.
    grabbed_frames: (u32, u32),
    /// The pointer's frame less the grabbed frame when grabbed, so a bar
    /// end does not jump to the pointer.
    grab_offset: i64,
    /// Bumped whenever the view's picture changes other than by the cursor.
    edits: u64,
    /// The (frame, edits) last drawn.
    drawn: Option<(u32, u64)>,
}

impl TimelineEditor {
    /// Loads the script at `path` for a view `width` pixels wide whose
    /// top-left corner is at `origin` in the screen layer.
    pub fn load(
        path: impl AsRef<Path>,
        origin: Vec2,
        width: f32,
    ) -> Result<TimelineEditor, SourceError> {
        let path = path.as_ref().to_owned();
        let (watcher, script, text) = ScriptWatcher::load_text(&path)?;
        Ok(TimelineEditor {
            view: Timeline::layout(&script, width),
            path,
            text,
            script,
            watcher,
            origin,
            width,
            open: false,
            frame: 0,
            playing: false,
            grab: None,
            grabbed_frames: (0, 0),
            grab_offset: 0,
            edits: 0,
            drawn: None,
        })
    }

    /// Moves the view's top-left corner to `origin` (screen layer).
    pub fn set_origin(&mut self, origin: Vec2) {
        self.origin = origin;
        self.drawn = None;
    }

    /// The script as the editor has it (edits and reloads included).
    pub fn script(&self) -> &Script {
        &self.script
    }

    /// The view's layout (for its size, and where frames are).
    pub fn view(&self) -> &Timeline {
        &self.view
    }

    /// Whether the view is open.
    pub fn is_open(&self) -> bool {
        self.open
    }

    /// Whether it is playing from the cursor.
    pub fn is_playing(&self) -> bool {
        self.playing
    }

    /// The frame under the cursor: the frame to show the script at while
    /// the view is open.
    pub fn frame(&self) -> u32 {
        self.frame
    }

    /// Puts the cursor on `frame` (clamped to the view) and pauses.
    pub fn seek(&mut self, frame: u32) {
        self.frame = frame.min(self.view.last_frame);
        self.playing = false;
    }

    /// Opens the view with its cursor at `now` (the frame the game was
    /// showing), paused; or closes it.
    pub fn toggle(&mut self, now: u32) {
        self.open = !self.open;
        self.grab = None;
        if self.open {
            self.seek(now);
        }
        self.edits += 1;
    }

    /// Whether `pointer` (screen-layer units) is on the open view, so a
    /// click there is the editor's, not the game's.
    pub fn covers(&self, pointer: Vec2) -> bool {
        let p = pointer - self.origin;
        self.open && p.cmpge(Vec2::ZERO).all() && p.cmplt(self.view.size).all()
    }

    /// One tick: reloads the file if it changed (open or not), then, open,
    /// the keys and the pointer (`pointer` in screen-layer units, as
    /// [`Input::cursor_layer`] gives it). `Ok(true)` when the script
    /// changed (an edit or a reload): show [`script`](Self::script) from
    /// now on.
    pub fn update(&mut self, input: &Input, pointer: Vec2) -> Result<bool, TimelineError> {
        let mut changed = false;
        if let Some(loaded) = self.watcher.poll_text() {
            let (script, text) = loaded?;
            changed = script != self.script;
            self.script = script;
            self.text = text;
            // A drag in progress was of the old text.
            if !matches!(self.grab, Some(Grab::Cursor) | None) {
                self.grab = None;
            }
            self.relayout();
        }
        if !self.open {
            return Ok(changed);
        }
        self.keys(input);
        let p = pointer - self.origin;
        if input.pressed(MouseButton::Left) && self.covers(pointer) {
            let grab = self.grab_at(p);
            self.grab = Some(grab);
            self.playing = false;
            if let Grab::Start(i) | Grab::End(i) | Grab::Whole(i) = grab {
                let st = &self.script.statements[i];
                self.grabbed_frames = (st.start, st.end);
                let held = if matches!(grab, Grab::End(_)) {
                    st.end
                } else {
                    st.start
                };
                self.grab_offset = i64::from(self.view.frame_at(p.x)) - i64::from(held);
            }
        }
        if let Some(grab) = self.grab {
            changed |= self.drag(grab, p.x);
            if !input.down(MouseButton::Left) {
                self.grab = None;
                self.drop_grab(grab)?;
                self.relayout();
            }
        }
        if self.playing {
            if self.frame >= self.view.last_frame {
                self.playing = false;
            } else {
                self.frame += 1;
            }
        }
        Ok(changed)
    }

    /// Draws the view into segment `name` (screen layer, on top of
    /// everything else) when open, or hides it; rebuilds it only when the
    /// cursor or the script changed.
    pub fn draw(&mut self, file: &mut DisplayFile, name: &str) -> Result<(), SegmentError> {
        if !self.open {
            self.drawn = None;
            if file.row(name).is_some_and(|r| r.attributes.visible) {
                file.set_visibility(name, false)?;
            }
            return Ok(());
        }
        if self.drawn != Some((self.frame, self.edits)) || file.row(name).is_none() {
            file.replace_with(name, self.view.primitives(&self.script, self.frame))?;
            file.set_transform(
                name,
                Affine3A::from_translation(Vec3::new(self.origin.x, self.origin.y, 0.0)),
            )?;
            file.set_screen(name, true)?;
            // Above the frame-time overlay's i32::MAX? Equal priorities
            // draw in creation order; one below keeps F3's graph readable.
            file.set_priority(name, i32::MAX - 1)?;
            self.drawn = Some((self.frame, self.edits));
        }
        if file.row(name).is_some_and(|r| !r.attributes.visible) {
            file.set_visibility(name, true)?;
        }
        Ok(())
    }

    fn keys(&mut self, input: &Input) {
        let last = self.view.last_frame;
        if input.pressed(KeyCode::ArrowRight) || input.pressed(KeyCode::Period) {
            self.seek(self.frame.saturating_add(1));
        }
        if input.pressed(KeyCode::ArrowLeft) || input.pressed(KeyCode::Comma) {
            self.seek(self.frame.saturating_sub(1));
        }
        if input.pressed(KeyCode::Home) {
            self.seek(0);
        }
        if input.pressed(KeyCode::Space) {
            // Playing from the end starts again at 0.
            if !self.playing && self.frame >= last {
                self.frame = 0;
            }
            self.playing = !self.playing;
        }
    }

    /// What a press at `p` (view pixels) takes hold of: the nearest bar
    /// end within reach, a tick under it, else the cursor.
    fn grab_at(&self, p: Vec2) -> Grab {
        let mut best: Option<(f32, Grab)> = None;
        for b in &self.view.bars {
            if p.y < b.pos.y || p.y >= b.pos.y + b.size.y {
                continue;
            }
            let (left, right) = (b.pos.x, b.pos.x + b.size.x);
            let candidates = if b.tick {
                let under = p.x >= left - GRAB_DISTANCE && p.x <= left + TICK_WIDTH + GRAB_DISTANCE;
                let d = if under { 0.0 } else { f32::INFINITY };
                [(d, Grab::Whole(b.statement)), (f32::INFINITY, Grab::Cursor)]
            } else {
                [
                    ((p.x - left).abs(), Grab::Start(b.statement)),
                    ((p.x - right).abs(), Grab::End(b.statement)),
                ]
            };
            for (d, g) in candidates {
                if d <= GRAB_DISTANCE && best.is_none_or(|(bd, _)| d < bd) {
                    best = Some((d, g));
                }
            }
        }
        best.map_or(Grab::Cursor, |(_, g)| g)
    }

    /// Follows the pointer at view x `x`; true when the script changed.
    fn drag(&mut self, grab: Grab, x: f32) -> bool {
        let under = self.view.frame_at(x);
        // The frame the grabbed end is dragged to.
        let f =
            (i64::from(under) - self.grab_offset).clamp(0, i64::from(self.view.last_frame)) as u32;
        let (i, start, end) = match grab {
            Grab::Cursor => {
                self.frame = under;
                return false;
            }
            Grab::Start(i) => (i, f.min(self.script.statements[i].end), None),
            Grab::End(i) => (i, self.script.statements[i].start, Some(f)),
            Grab::Whole(i) => {
                let st = &self.script.statements[i];
                let len = (st.end - st.start).min(self.view.last_frame);
                let start = f.min(self.view.last_frame - len);
                (i, start, Some(start + len))
            }
        };
        let st = &mut self.script.statements[i];
        let end = end.map_or(st.end, |e| e.max(start));
        if (st.start, st.end) == (start, end) {
            return false;
        }
        (st.start, st.end) = (start, end);
        // The same scale while dragging: the bar follows the pointer.
        self.view = Timeline::layout_until(&self.script, self.width, self.view.last_frame);
        self.edits += 1;
        true
    }

    /// Ends a drag: writes a retimed statement back to the file.
    fn drop_grab(&mut self, grab: Grab) -> Result<(), TimelineError> {
        let (Grab::Start(i) | Grab::End(i) | Grab::Whole(i)) = grab else {
            return Ok(());
        };
        let st = &self.script.statements[i];
        if (st.start, st.end) == self.grabbed_frames {
            return Ok(());
        }
        let path = self.path.display().to_string();
        let text = retime(&self.text, st.line, st.start, st.end).map_err(|source| {
            TimelineError::Retime {
                path: path.clone(),
                source,
            }
        })?;
        crate::file::write_whole(&self.path, text.as_bytes())
            .map_err(|source| TimelineError::Write { path, source })?;
        self.text = text;
        Ok(())
    }

    fn relayout(&mut self) {
        self.view = Timeline::layout(&self.script, self.width);
        self.frame = self.frame.min(self.view.last_frame);
        self.edits += 1;
    }
}
