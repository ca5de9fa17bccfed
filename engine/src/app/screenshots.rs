//! Screenshots a run takes at chosen ticks (`--screenshot TICK:PATH`),
//! in a window or headless.

#[allow(clippy::wildcard_imports)]
use super::*;

/// A frame to save: `--screenshot TICK:PATH`, or `--screenshot PATH` for
/// the last frame of a headless run.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Screenshot {
    /// The tick whose frame is saved: the first frame drawn after tick
    /// `tick`'s update. `None`: the last frame of a headless run (with
    /// `--frames N`, the frame of tick N−1).
    pub tick: Option<u64>,
    /// Where the PNG goes.
    pub path: PathBuf,
}

impl std::str::FromStr for Screenshot {
    type Err = String;

    /// `TICK:PATH`, or a `PATH` (one not starting with digits and a colon).
    fn from_str(s: &str) -> Result<Screenshot, String> {
        match s.split_once(':') {
            Some((tick, path)) if !tick.is_empty() && tick.bytes().all(|b| b.is_ascii_digit()) => {
                let tick = tick
                    .parse()
                    .map_err(|_| format!("`{tick}` is not a tick"))?;
                if path.is_empty() {
                    return Err("no path after the tick (TICK:PATH)".into());
                }
                Ok(Screenshot {
                    tick: Some(tick),
                    path: path.into(),
                })
            }
            _ if s.is_empty() => Err("no path (TICK:PATH or PATH)".into()),
            _ => Ok(Screenshot {
                tick: None,
                path: s.into(),
            }),
        }
    }
}

/// The screenshots still to take, by tick.
#[derive(Debug, Default)]
pub(super) struct Shots {
    pending: Vec<(u64, PathBuf)>,
}

impl Shots {
    /// The ticked screenshots of `config`, each path's folder checked now,
    /// so a mistyped one is an error before the game starts, not after
    /// it has played to the tick.
    pub(super) fn new(config: &AppConfig) -> Result<Shots, AppError> {
        for (_, path) in &config.screenshots {
            check_folder(path)?;
        }
        Ok(Shots {
            pending: config.screenshots.clone(),
        })
    }

    /// True when a screenshot is due now that `tick` has been updated.
    fn due(&self, tick: u64) -> bool {
        self.pending.iter().any(|&(t, _)| t <= tick)
    }

    /// True when the frame drawn after `tick`'s update is to be read
    /// back: the game asks for it, or a screenshot is due.
    pub(super) fn frame_wanted(&self, game: &impl Game, tick: u64) -> bool {
        game.wants_capture() || self.due(tick)
    }

    /// Hands the frame read back to what wanted it: the screenshots due
    /// at `tick`, saved, then the game.
    pub(super) fn deliver(
        &mut self,
        game: &mut impl Game,
        tick: u64,
        image: image::RgbaImage,
    ) -> Result<(), AppError> {
        if self.due(tick) {
            self.save(tick, &image)?;
        }
        if game.wants_capture() {
            game.captured(image);
        }
        Ok(())
    }

    /// Saves `image` as every screenshot due at `tick`.
    fn save(&mut self, tick: u64, image: &image::RgbaImage) -> Result<(), AppError> {
        let (due, later) = std::mem::take(&mut self.pending)
            .into_iter()
            .partition(|&(t, _)| t <= tick);
        self.pending = later;
        for (_, path) in due {
            write_png(&path, image)?;
            log::info!(
                "zoetrope: saved the frame of tick {tick} to {}",
                path.display()
            );
        }
        Ok(())
    }
}

/// An error naming `path` unless its folder exists.
pub(super) fn check_folder(path: &std::path::Path) -> Result<(), AppError> {
    let folder = path.parent().filter(|p| !p.as_os_str().is_empty());
    match folder {
        Some(f) if !f.is_dir() => Err(AppError::Write {
            path: path.display().to_string(),
            source: std::io::Error::new(std::io::ErrorKind::NotFound, "no such folder"),
        }),
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn screenshots_parse_with_and_without_a_tick() {
        let s = |v: &str| v.parse::<Screenshot>();
        assert_eq!(
            s("150:/tmp/x.png"),
            Ok(Screenshot {
                tick: Some(150),
                path: "/tmp/x.png".into()
            })
        );
        assert_eq!(s("last.png").unwrap().tick, None);
        assert_eq!(s("a:b.png").unwrap().path, PathBuf::from("a:b.png"));
        assert!(s("150:").is_err());
        assert!(s("").is_err());
        assert!(s("99999999999999999999999:x.png").is_err());
    }
}
