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
    pub(super) record: Option<Recorder>,
    /// The last tick sampled.
    pub(super) tick: u64,
}

/// The input recording, written as the run goes: the header when the run
/// starts, each tick's events as the tick samples them, the `end` line
/// when it stops. A run killed at any moment (a crash, SIGKILL, a power
/// cut after the OS wrote it) leaves a recording that replays up to its
/// last event.
pub(super) struct Recorder {
    path: PathBuf,
    file: std::io::BufWriter<std::fs::File>,
    /// The first error writing, reported when the run ends (the game goes
    /// on meanwhile: losing the recording is no reason to stop playing).
    failed: Option<std::io::Error>,
}

impl Recorder {
    /// Creates (or truncates) `path` and writes the header.
    fn create(path: &std::path::Path) -> Result<Recorder, AppError> {
        let fail = |source| AppError::Record {
            path: path.display().to_string(),
            source,
        };
        let file = std::fs::File::create(path).map_err(fail)?;
        let mut r = Recorder {
            path: path.to_owned(),
            file: std::io::BufWriter::new(file),
            failed: None,
        };
        r.write(&format!(
            "# Input recorded by zoetrope {}: replay with AppConfig::replay.\n",
            env!("CARGO_PKG_VERSION")
        ));
        r.failed.take().map_or(Ok(r), |e| Err(fail(e)))
    }

    /// Writes `text` and hands it to the OS at once: a line a tick at
    /// most, only on ticks with input, so the cost is a write call when
    /// the player does something.
    fn write(&mut self, text: &str) {
        use std::io::Write;
        if self.failed.is_none()
            && let Err(e) = self
                .file
                .write_all(text.as_bytes())
                .and_then(|()| self.file.flush())
        {
            self.failed = Some(e);
        }
    }
}

/// Live events kept for the next tick at most: a frame that takes long
/// while the mouse moves does not queue without bound.
pub(super) const MAX_PENDING: usize = 4096;

impl InputFeed {
    /// The feed for `config`, starting with the target's size; its
    /// recording, if one is asked for, is created now, so a path that
    /// cannot be written is an error before the game starts.
    pub(super) fn new(config: &AppConfig, size: UVec2, scale: f32) -> Result<InputFeed, AppError> {
        let mut feed = InputFeed {
            input: Input::default(),
            pending: Vec::new(),
            replay: config.replay.clone(),
            record: config.record.as_deref().map(Recorder::create).transpose()?,
            tick: 0,
        };
        feed.push(InputEvent::Window { size, scale });
        Ok(feed)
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
        if let Some(rec) = &mut self.record
            && !self.input.events().is_empty()
        {
            let events: Vec<(u64, InputEvent)> =
                self.input.events().iter().map(|e| (tick, *e)).collect();
            rec.write(&crate::behaviour::input_lines(&events));
        }
        &self.input
    }

    /// Where the recording goes, if one was asked for.
    pub(super) fn record_path(&self) -> Option<PathBuf> {
        self.record.as_ref().map(|r| r.path.clone())
    }

    /// Ends the recording, if one was asked for, with the tick the run
    /// stopped at (a replay runs as long as the recorded run did), and
    /// reports the first error writing it.
    pub(super) fn finish(&mut self) -> Result<(), AppError> {
        let Some(rec) = &mut self.record else {
            return Ok(());
        };
        rec.write(&format!("{} end\n", self.tick));
        match rec.failed.take() {
            None => Ok(()),
            Some(source) => Err(AppError::Record {
                path: rec.path.display().to_string(),
                source,
            }),
        }
    }
}
