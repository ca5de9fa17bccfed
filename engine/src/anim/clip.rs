//! Sprite cels played as clips: a sequence of cels, each shown for a
//! number of ticks, played once, looped or ping-ponged, with named events
//! on chosen cels ("footstep", "grab") for game code and sound.

use std::sync::Arc;

/// How a clip goes on after its last cel.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum PlayMode {
    /// Stops on the last cel.
    Once,
    /// Starts again from the first cel.
    #[default]
    Loop,
    /// Plays back to the first cel, then forward again (ends not repeated).
    PingPong,
}

/// One frame of a clip.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ClipFrame {
    /// The cel of the sprite sheet shown.
    pub cel: u32,
    /// Ticks it is shown for (at least 1).
    pub ticks: u32,
    /// An event fired when this frame is entered.
    pub event: Option<String>,
}

/// A named sequence of cels.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Clip {
    /// Its name, e.g. `walk_east`.
    pub name: String,
    /// The frames, in order (at least one).
    pub frames: Vec<ClipFrame>,
    /// What happens after the last frame.
    pub mode: PlayMode,
}

impl Clip {
    /// A clip of `cels` each shown `ticks` ticks, without events.
    pub fn uniform(name: &str, cels: &[u32], ticks: u32, mode: PlayMode) -> Clip {
        Clip {
            name: name.to_owned(),
            frames: cels
                .iter()
                .map(|&cel| ClipFrame {
                    cel,
                    ticks: ticks.max(1),
                    event: None,
                })
                .collect(),
            mode,
        }
    }

    /// Ticks one pass through the frames takes.
    pub fn duration(&self) -> u32 {
        self.frames.iter().map(|f| f.ticks).sum()
    }
}

/// An event a clip fired: the clip's name, the event's and the cel's.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CelEvent {
    /// The clip playing.
    pub clip: String,
    /// The event named on the frame.
    pub event: String,
    /// The cel entered.
    pub cel: u32,
}

/// Plays a clip tick by tick. Shows the first frame from the start; the
/// first [`advance`](Self::advance) fires the first frame's event, and
/// each later advance that enters a frame fires that frame's.
///
/// ```
/// use std::sync::Arc;
/// use zoetrope::anim::{Clip, ClipPlayer, PlayMode};
///
/// // Cels 0, 1, 2, four ticks each, round and round.
/// let flap = Arc::new(Clip::uniform("flap", &[0, 1, 2], 4, PlayMode::Loop));
/// let mut player = ClipPlayer::new(flap);
/// let cels: Vec<u32> = (0..14).map(|_| { player.advance(); player.cel() }).collect();
/// assert_eq!(cels, [0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2, 0, 0]);
/// ```
#[derive(Clone, Debug)]
pub struct ClipPlayer {
    clip: Arc<Clip>,
    frame: usize,
    elapsed: u32,
    backwards: bool,
    started: bool,
    finished: bool,
}

impl ClipPlayer {
    /// Starts `clip` on its first frame.
    pub fn new(clip: Arc<Clip>) -> Self {
        ClipPlayer {
            clip,
            frame: 0,
            elapsed: 0,
            backwards: false,
            started: false,
            finished: false,
        }
    }

    /// The clip playing.
    pub fn clip(&self) -> &Arc<Clip> {
        &self.clip
    }

    /// The cel to draw now.
    pub fn cel(&self) -> u32 {
        self.clip.frames.get(self.frame).map_or(0, |f| f.cel)
    }

    /// Index of the frame shown.
    pub fn frame(&self) -> usize {
        self.frame
    }

    /// True once a [`PlayMode::Once`] clip has shown its last frame for
    /// its whole duration.
    pub fn finished(&self) -> bool {
        self.finished
    }

    /// Moves one tick on; returns the event of a frame entered, if any.
    pub fn advance(&mut self) -> Option<CelEvent> {
        let n = self.clip.frames.len();
        if n == 0 || self.finished {
            return None;
        }
        if !self.started {
            self.started = true;
            self.elapsed = 1;
            return self.enter_event();
        }
        if self.elapsed < self.clip.frames[self.frame].ticks {
            self.elapsed += 1;
            return None;
        }
        let next = match self.clip.mode {
            PlayMode::Once if self.frame + 1 == n => {
                self.finished = true;
                return None;
            }
            PlayMode::Once => self.frame + 1,
            PlayMode::Loop => (self.frame + 1) % n,
            PlayMode::PingPong if n == 1 => 0,
            PlayMode::PingPong => {
                if self.backwards && self.frame == 0 {
                    self.backwards = false;
                } else if !self.backwards && self.frame + 1 == n {
                    self.backwards = true;
                }
                if self.backwards {
                    self.frame - 1
                } else {
                    self.frame + 1
                }
            }
        };
        self.frame = next;
        self.elapsed = 1;
        self.enter_event()
    }

    fn enter_event(&self) -> Option<CelEvent> {
        let f = &self.clip.frames[self.frame];
        f.event.as_ref().map(|e| CelEvent {
            clip: self.clip.name.clone(),
            event: e.clone(),
            cel: f.cel,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn walk(mode: PlayMode) -> ClipPlayer {
        let mut clip = Clip::uniform("walk", &[10, 11, 12], 2, mode);
        clip.frames[0].event = Some("footstep".into());
        clip.frames[2].event = Some("footstep".into());
        ClipPlayer::new(Arc::new(clip))
    }

    /// The cel shown after each tick, and when the events fire.
    fn run(mut p: ClipPlayer, ticks: usize) -> (Vec<u32>, Vec<usize>) {
        let mut cels = Vec::new();
        let mut events = Vec::new();
        for t in 0..ticks {
            if p.advance().is_some() {
                events.push(t);
            }
            cels.push(p.cel());
        }
        (cels, events)
    }

    /// A loop repeats every 6 ticks; footsteps on its first and last cel.
    #[test]
    fn loop_cels_and_events() {
        let (cels, events) = run(walk(PlayMode::Loop), 13);
        assert_eq!(cels, [10, 10, 11, 11, 12, 12, 10, 10, 11, 11, 12, 12, 10]);
        assert_eq!(events, [0, 4, 6, 10, 12]);
    }

    /// Once stops on the last cel and reports finishing.
    #[test]
    fn once_stops() {
        let mut p = walk(PlayMode::Once);
        let (cels, events) = run(p.clone(), 9);
        assert_eq!(cels, [10, 10, 11, 11, 12, 12, 12, 12, 12]);
        assert_eq!(events, [0, 4]);
        for _ in 0..6 {
            p.advance();
        }
        assert!(!p.finished());
        p.advance();
        assert!(p.finished());
    }

    /// Ping-pong turns at both ends without repeating them.
    #[test]
    fn ping_pong() {
        let (cels, _) = run(walk(PlayMode::PingPong), 12);
        assert_eq!(cels, [10, 10, 11, 11, 12, 12, 11, 11, 10, 10, 11, 11]);
    }
}
