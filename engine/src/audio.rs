//! Sound through kira: effects triggered by game events, a music loop with
//! volume and mute, and no panic without a sound card.
//!
//! With no audio device (servers, CI, these machines) [`Audio::new`] logs
//! one warning and returns a silent `Audio` that still records what it was
//! asked to play, so game logic and tests behave the same. Tests use kira's
//! mock backend through [`Audio::with_backend`].

use std::collections::HashMap;
use std::path::Path;

use glam::{Quat, Vec3};
use kira::backend::{Backend, DefaultBackend};
use kira::listener::ListenerHandle;
use kira::sound::static_sound::{StaticSoundData, StaticSoundHandle};
use kira::track::{SpatialTrackBuilder, SpatialTrackDistances, SpatialTrackHandle};
use kira::{AudioManager, AudioManagerSettings, Decibels, Tween};
use thiserror::Error;

mod decode;
pub mod header;

pub use decode::{MAX_SOUND_FRAMES, MAX_SOUND_SECONDS};

/// Why a sound could not be loaded.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum AudioError {
    /// The file is missing, unreadable or not a sound kira decodes.
    #[error("{path}: {message}")]
    File {
        /// The file.
        path: String,
        /// What went wrong.
        message: String,
    },
    /// The file's header does not pass [`header::check`].
    #[error("{path}: {source}")]
    Header {
        /// The file.
        path: String,
        /// What is wrong with it.
        source: header::HeaderError,
    },
}

/// Adds `name` to a history of sounds started, dropping the older half
/// when it is full.
fn note_started(started: &mut Vec<String>, name: &str) {
    if started.len() == 2 * STARTED_KEPT {
        started.drain(..STARTED_KEPT);
    }
    started.push(name.to_owned());
}

/// How many of the latest sounds started [`Audio::started`] keeps at least.
pub const STARTED_KEPT: usize = 256;

/// Sounds, music and the mapping from game events to sounds.
///
/// ```
/// use zoetrope::audio::{Audio, wav_bytes};
///
/// // Silent audio plays nothing but keeps what it was asked (tests, servers).
/// let mut audio: Audio = Audio::silent();
/// let beep: Vec<f32> = (0..4410).map(|i| (i as f32 * 0.06).sin() * 0.5).collect();
/// audio.load_bytes("beep", "beep.wav", wav_bytes(&beep, 44_100))?;
/// audio.on("footstep", "beep"); // a costume's cel event plays it
/// assert!(audio.react("footstep"));
/// assert_eq!(audio.started(), ["beep"]);
/// assert_eq!(audio.duration("beep").unwrap().as_millis(), 100);
/// # Ok::<(), zoetrope::audio::AudioError>(())
/// ```
pub struct Audio<B: Backend = DefaultBackend> {
    manager: Option<AudioManager<B>>,
    sounds: HashMap<String, StaticSoundData>,
    reactions: HashMap<String, String>,
    music: Option<(String, StaticSoundHandle)>,
    music_volume: f32,
    muted: bool,
    started: Vec<String>,
    /// Where the ears are, and kira's listener there once one is made.
    listener: Option<(Vec3, Quat)>,
    kira_listener: Option<ListenerHandle>,
    /// Named places sounds come from, and kira's spatial track at each.
    emitters: HashMap<String, (Vec3, Option<SpatialTrackHandle>)>,
}

/// How far, in world units, an emitter is heard at full volume, and
/// where it falls silent (spatial sound, [`Audio::play_at`]): a person's
/// footsteps across a small garden.
pub const HEARD_WITHIN: (f32, f32) = (2.0, 40.0);

impl Audio<DefaultBackend> {
    /// Audio on the default output device, or silent (one warning logged)
    /// when there is none.
    pub fn new() -> Self {
        // Said once a process: a game that starts over (a window that
        // could not open, then headless) has nothing new to say.
        static WARNED: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);
        let silent = |why: &dyn std::fmt::Display| {
            if !WARNED.swap(true, std::sync::atomic::Ordering::Relaxed) {
                log::warn!("zoetrope: no audio device ({why}); the game goes on silent");
            }
            Audio::from_manager(None)
        };
        if let Some(why) = nothing_to_play_on() {
            return silent(&why);
        }
        match AudioManager::<DefaultBackend>::new(AudioManagerSettings::default()) {
            Ok(m) => Audio::from_manager(Some(m)),
            Err(e) => silent(&e),
        }
    }
}

/// Why there is surely no sound output, where that can be told without
/// asking ALSA: asked on a machine with neither, its library prints a
/// dozen lines of configuration errors to stderr before failing. Linux
/// only, and only when there is no sound card, no PulseAudio or PipeWire
/// socket and no ALSA configuration of the user's own (which may route
/// sound anywhere).
fn nothing_to_play_on() -> Option<&'static str> {
    if !cfg!(target_os = "linux") {
        return None;
    }
    let cards = std::fs::read_dir("/dev/snd").is_ok_and(|d| {
        d.flatten()
            .any(|e| e.file_name().to_string_lossy().starts_with("pcm"))
    });
    let runtime = std::env::var_os("XDG_RUNTIME_DIR").map(std::path::PathBuf::from);
    let server = std::env::var_os("PULSE_SERVER").is_some()
        || runtime
            .is_some_and(|r| r.join("pulse/native").exists() || r.join("pipewire-0").exists());
    let home = std::env::var_os("HOME").map(std::path::PathBuf::from);
    let configured = std::path::Path::new("/etc/asound.conf").exists()
        || home.is_some_and(|h| h.join(".asoundrc").exists());
    (!cards && !server && !configured).then_some("no sound card and no sound server")
}

impl Default for Audio<DefaultBackend> {
    fn default() -> Self {
        Audio::new()
    }
}

impl<B: Backend> Audio<B> {
    /// Audio on a chosen backend (kira's mock backend in tests); silent if
    /// the backend cannot start.
    pub fn with_backend(settings: AudioManagerSettings<B>) -> Self
    where
        B::Error: std::fmt::Debug,
    {
        match AudioManager::<B>::new(settings) {
            Ok(m) => Audio::from_manager(Some(m)),
            Err(e) => {
                log::warn!("zoetrope: audio backend failed ({e:?}); the game goes on silent");
                Audio::from_manager(None)
            }
        }
    }

    /// Audio that plays nothing but records what it is asked to.
    pub fn silent() -> Self {
        Audio::from_manager(None)
    }

    fn from_manager(manager: Option<AudioManager<B>>) -> Self {
        Audio {
            manager,
            sounds: HashMap::new(),
            reactions: HashMap::new(),
            music: None,
            music_volume: 1.0,
            muted: false,
            started: Vec::new(),
            listener: None,
            kira_listener: None,
            emitters: HashMap::new(),
        }
    }

    /// True when sound reaches a device (or a mock backend).
    pub fn is_audible(&self) -> bool {
        self.manager.is_some()
    }

    /// Loads a WAV or OGG file as sound `name`. Its header is checked
    /// first ([`header`]): at most [`header::MAX_SOUND_BYTES`], 1 to 8
    /// channels (played as mono or stereo), 8 to 384 kHz; it may decode
    /// to at most [`MAX_SOUND_SECONDS`] (and [`MAX_SOUND_FRAMES`]).
    pub fn load(&mut self, name: &str, path: impl AsRef<Path>) -> Result<(), AudioError> {
        let path = path.as_ref();
        let label = path.display().to_string();
        let fail = |message: String| AudioError::File {
            path: label.clone(),
            message,
        };
        let bytes = crate::file::read_bounded(path, header::MAX_SOUND_BYTES)
            .map_err(|e| fail(e.to_string()))?;
        self.load_bytes(name, &label, bytes)
    }

    /// Decodes a WAV or OGG file held in memory as sound `name`; `label`
    /// names it in errors. The header is checked as by [`load`](Self::load).
    pub fn load_bytes(
        &mut self,
        name: &str,
        label: &str,
        bytes: Vec<u8>,
    ) -> Result<(), AudioError> {
        let fail = |message: String| AudioError::File {
            path: label.to_owned(),
            message,
        };
        header::check(&bytes).map_err(|source| AudioError::Header {
            path: label.to_owned(),
            source,
        })?;
        let data = decode::decode(bytes).map_err(fail)?;
        self.sounds.insert(name.to_owned(), data);
        Ok(())
    }

    /// True when sound `name` is loaded.
    pub fn has(&self, name: &str) -> bool {
        self.sounds.contains_key(name)
    }

    /// How long sound `name` plays, once decoded; `None` when not loaded.
    pub fn duration(&self, name: &str) -> Option<std::time::Duration> {
        self.sounds.get(name).map(StaticSoundData::duration)
    }

    /// Plays sound `name` once. Unknown names are logged and skipped.
    /// Returns true when it was started.
    pub fn play(&mut self, name: &str) -> bool {
        let Some(data) = self.sounds.get(name) else {
            log::warn!("zoetrope: no sound named {name}");
            return false;
        };
        note_started(&mut self.started, name);
        match &mut self.manager {
            Some(m) => m.play(data.clone()).is_ok(),
            None => true,
        }
    }

    /// Puts the ears at `position`, turned by `orientation` (a camera's:
    /// looking along its −Z, its +X to the right): what
    /// [`play_at`](Self::play_at)'s sounds are heard from. Set it each
    /// tick the camera moves.
    pub fn set_listener(&mut self, position: Vec3, orientation: Quat) {
        self.listener = Some((position, orientation));
        match (&mut self.kira_listener, &mut self.manager) {
            (Some(l), _) => {
                l.set_position(position, Tween::default());
                l.set_orientation(orientation, Tween::default());
            }
            (None, Some(m)) => match m.add_listener(position, orientation) {
                Ok(l) => self.kira_listener = Some(l),
                Err(e) => log::warn!("zoetrope: no spatial sound ({e})"),
            },
            (None, None) => {}
        }
    }

    /// Where the ears are ([`set_listener`](Self::set_listener)).
    pub fn listener(&self) -> Option<(Vec3, Quat)> {
        self.listener
    }

    /// Places emitter `name` (a person, a gate) at `position`, making it
    /// the first time: sounds [`play_at`](Self::play_at) it come from
    /// there, louder nearer the listener and to the side they are on.
    pub fn set_emitter(&mut self, name: &str, position: Vec3) {
        let listener = self.kira_listener.as_ref().map(ListenerHandle::id);
        let emitter = self
            .emitters
            .entry(name.to_owned())
            .or_insert((position, None));
        emitter.0 = position;
        match (&mut emitter.1, &mut self.manager, listener) {
            (Some(track), _, _) => track.set_position(position, Tween::default()),
            (None, Some(m), Some(listener)) => {
                let builder = SpatialTrackBuilder::new().distances(SpatialTrackDistances {
                    min_distance: HEARD_WITHIN.0,
                    max_distance: HEARD_WITHIN.1,
                });
                match m.add_spatial_sub_track(listener, position, builder) {
                    Ok(track) => emitter.1 = Some(track),
                    Err(e) => log::warn!("zoetrope: no spatial track for {name} ({e})"),
                }
            }
            _ => {}
        }
    }

    /// Where emitter `name` is, if placed.
    pub fn emitter(&self, name: &str) -> Option<Vec3> {
        self.emitters.get(name).map(|e| e.0)
    }

    /// Plays sound `sound` once from emitter `emitter`
    /// ([`set_emitter`](Self::set_emitter)), heard from the listener;
    /// without a listener or that emitter (or silent) it plays as
    /// [`play`](Self::play) does. Returns true when it was started.
    ///
    /// ```
    /// use zoetrope::audio::{Audio, wav_bytes};
    /// use zoetrope::glam::{Quat, Vec3};
    ///
    /// let mut audio: Audio = Audio::silent();
    /// audio.load_bytes("step", "step.wav", wav_bytes(&[0.0; 441], 44_100))?;
    /// audio.set_listener(Vec3::new(0.0, 4.0, 8.0), Quat::IDENTITY);
    /// audio.set_emitter("hero", Vec3::new(1.0, 0.0, 0.0));
    /// assert!(audio.play_at("step", "hero"));
    /// assert_eq!(audio.emitter("hero"), Some(Vec3::X));
    /// assert_eq!(audio.started(), ["step"]);
    /// # Ok::<(), zoetrope::audio::AudioError>(())
    /// ```
    pub fn play_at(&mut self, sound: &str, emitter: &str) -> bool {
        let track = self.emitters.get_mut(emitter).and_then(|e| e.1.as_mut());
        let (Some(track), Some(data)) = (track, self.sounds.get(sound)) else {
            return self.play(sound);
        };
        note_started(&mut self.started, sound);
        track.play(data.clone()).is_ok()
    }

    /// Plays sound `sound` whenever [`react`](Self::react) is told of
    /// `event` (a cel event such as `footstep`, or a game event).
    pub fn on(&mut self, event: &str, sound: &str) {
        self.reactions.insert(event.to_owned(), sound.to_owned());
    }

    /// Plays the sound bound to `event`, if any.
    pub fn react(&mut self, event: &str) -> bool {
        match self.reactions.get(event).cloned() {
            Some(sound) => self.play(&sound),
            None => false,
        }
    }

    /// Starts sound `name` as the music, looping; replaces the music
    /// playing.
    pub fn play_music(&mut self, name: &str) -> bool {
        let Some(data) = self.sounds.get(name) else {
            log::warn!("zoetrope: no music named {name}");
            return false;
        };
        let data = data
            .loop_region(..)
            .volume(amplitude_to_db(self.music_volume));
        note_started(&mut self.started, name);
        if let Some((_, mut old)) = self.music.take() {
            old.stop(Tween::default());
        }
        if let Some(m) = &mut self.manager
            && let Ok(handle) = m.play(data)
        {
            self.music = Some((name.to_owned(), handle));
        }
        true
    }

    /// The music's volume, 0 (silent) to 1 (as recorded).
    pub fn set_music_volume(&mut self, volume: f32) {
        self.music_volume = volume.clamp(0.0, 1.0);
        if let Some((_, h)) = &mut self.music {
            h.set_volume(amplitude_to_db(self.music_volume), Tween::default());
        }
    }

    /// The music's volume.
    pub fn music_volume(&self) -> f32 {
        self.music_volume
    }

    /// Mutes or unmutes everything (the main track).
    pub fn set_muted(&mut self, muted: bool) {
        self.muted = muted;
        if let Some(m) = &mut self.manager {
            let volume = if muted {
                Decibels::SILENCE
            } else {
                Decibels::IDENTITY
            };
            m.main_track().set_volume(volume, Tween::default());
        }
    }

    /// Flips mute; returns the new state.
    pub fn toggle_mute(&mut self) -> bool {
        self.set_muted(!self.muted);
        self.muted
    }

    /// True when muted.
    pub fn muted(&self) -> bool {
        self.muted
    }

    /// Names of the sounds started most recently, oldest first (music
    /// included): at least the last [`STARTED_KEPT`], never more than
    /// twice that, so a long game's history stays small.
    pub fn started(&self) -> &[String] {
        &self.started
    }

    /// The backend, to drive a mock one by hand.
    pub fn backend_mut(&mut self) -> Option<&mut B> {
        self.manager.as_mut().map(AudioManager::backend_mut)
    }
}

/// Linear amplitude (0 to 1) as kira's decibels (silence at 0).
fn amplitude_to_db(a: f32) -> Decibels {
    if a <= 0.001 {
        Decibels::SILENCE
    } else {
        Decibels(20.0 * a.log10())
    }
}

/// A mono 16-bit PCM WAV file of `samples` (−1 to 1) at `sample_rate`:
/// what the asset generator writes and tests load.
pub fn wav_bytes(samples: &[f32], sample_rate: u32) -> Vec<u8> {
    let data_len = (samples.len() * 2) as u32;
    let mut out = Vec::with_capacity(44 + data_len as usize);
    out.extend_from_slice(b"RIFF");
    out.extend_from_slice(&(36 + data_len).to_le_bytes());
    out.extend_from_slice(b"WAVEfmt ");
    out.extend_from_slice(&16u32.to_le_bytes()); // fmt chunk size
    out.extend_from_slice(&1u16.to_le_bytes()); // PCM
    out.extend_from_slice(&1u16.to_le_bytes()); // mono
    out.extend_from_slice(&sample_rate.to_le_bytes());
    out.extend_from_slice(&(sample_rate * 2).to_le_bytes()); // bytes a second
    out.extend_from_slice(&2u16.to_le_bytes()); // block align
    out.extend_from_slice(&16u16.to_le_bytes()); // bits a sample
    out.extend_from_slice(b"data");
    out.extend_from_slice(&data_len.to_le_bytes());
    for s in samples {
        out.extend_from_slice(&((s.clamp(-1.0, 1.0) * 32767.0) as i16).to_le_bytes());
    }
    out
}
