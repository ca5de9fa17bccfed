//! The input side of a run: live events waiting for the next tick, or a
//! replay; the state the game sees; what is recorded.

#[allow(clippy::wildcard_imports)]
use super::*;

/// The input side of a run: live events waiting for the next tick, or a
/// replay; the state the game sees; what is recorded.
pub(super) struct InputFeed {
    pub(super) input: Input,
    pub(super) pending: Vec<InputEvent>,
    pub(super) replay: Option<Commands>,
    pub(super) record: Option<(PathBuf, Commands)>,
    /// The last tick sampled.
    pub(super) tick: u64,
}

/// Live events kept for the next tick at most: a frame that takes long
/// while the mouse moves does not queue without bound.
pub(super) const MAX_PENDING: usize = 4096;

impl InputFeed {
    /// The feed for `config`, starting with the target's size.
    pub(super) fn new(config: &AppConfig, size: UVec2, scale: f32) -> InputFeed {
        let mut feed = InputFeed {
            input: Input::default(),
            pending: Vec::new(),
            replay: config.replay.clone(),
            record: config.record.clone().map(|p| (p, Commands::default())),
            tick: 0,
        };
        feed.push(InputEvent::Window { size, scale });
        feed
    }

    /// A live event, for the next tick (ignored while replaying).
    pub(super) fn push(&mut self, event: InputEvent) {
        if self.pending.len() < MAX_PENDING {
            self.pending.push(event);
        }
    }

    /// The input for `tick`: the live events since the last tick, then
    /// the replay's for this tick.
    pub(super) fn sample(&mut self, tick: u64) -> &Input {
        self.tick = tick;
        self.input.begin_tick();
        for e in self.pending.drain(..) {
            self.input.apply(e);
        }
        if let Some(r) = &self.replay {
            for e in r.input_at(tick) {
                self.input.apply(e);
            }
        }
        if let Some((_, rec)) = &mut self.record {
            rec.input
                .extend(self.input.events().iter().map(|e| (tick, *e)));
        }
        &self.input
    }

    /// Writes the recording, if one was asked for.
    pub(super) fn finish(&mut self) -> Result<(), AppError> {
        let Some((path, rec)) = &mut self.record else {
            return Ok(());
        };
        // A replay runs as long as the recorded run did.
        rec.stop = Some(self.tick);
        let text = format!(
            "# Input recorded by zoetrope {}: replay with AppConfig::replay.\n{}",
            env!("CARGO_PKG_VERSION"),
            rec.input_text()
        );
        std::fs::write(&*path, text).map_err(|source| AppError::Record {
            path: path.display().to_string(),
            source,
        })
    }
}
