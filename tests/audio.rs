//! Audio on kira's mock backend: which sounds a scripted scene starts,
//! music volume and mute, file errors, and silence without a device.

use std::sync::Arc;

use kira::AudioManagerSettings;
use kira::backend::mock::{MockBackend, MockBackendSettings};
use zoetrope::anim::{Clip, ClipPlayer, PlayMode, Script, ScriptEvent, ScriptPlayer};
use zoetrope::audio::{Audio, wav_bytes};
use zoetrope::{Camera2d, DisplayFile};

fn mock() -> Audio<MockBackend> {
    Audio::with_backend(AudioManagerSettings {
        backend_settings: MockBackendSettings {
            sample_rate: 48_000,
        },
        ..Default::default()
    })
}

/// A 0.1 s sine beep as WAV bytes.
fn beep(hz: f32) -> Vec<u8> {
    let samples: Vec<f32> = (0..4800)
        .map(|i| (i as f32 / 48_000.0 * hz * std::f32::consts::TAU).sin() * 0.5)
        .collect();
    wav_bytes(&samples, 48_000)
}

/// A walk clip's footsteps and a script's SOUND statements, over 60 ticks,
/// start exactly these sounds in this order.
#[test]
fn scripted_scene_starts_sounds() {
    let mut audio = mock();
    assert!(audio.is_audible());
    let dir = std::env::temp_dir().join(format!("zoetrope-audio-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let step = dir.join("step.wav");
    std::fs::write(&step, beep(200.0)).unwrap();
    audio.load("step", &step).unwrap();
    audio
        .load_bytes("chirp", "chirp.wav", beep(2000.0))
        .unwrap();
    audio.on("footstep", "step");

    let mut walk = Clip::uniform("walk", &[0, 1, 2, 3], 8, PlayMode::Loop);
    walk.frames[0].event = Some("footstep".into());
    walk.frames[2].event = Some("footstep".into());
    let mut clip = ClipPlayer::new(Arc::new(walk));
    let script = Script::parse(
        "scene.script",
        "0, 0 SOUND \"chirp\"\n20, 20 SOUND \"chirp\"\n",
    )
    .unwrap();
    let mut player = ScriptPlayer::new(script);
    let (mut file, mut camera) = (DisplayFile::new(), Camera2d::new(320.0, 180.0));
    let mut heard = Vec::new();
    for tick in 0..60u32 {
        for e in player.apply(tick, &mut file, &mut camera) {
            if let ScriptEvent::Sound { name } = e {
                audio.play(&name);
                heard.push(format!("{tick} {name}"));
            }
        }
        if let Some(e) = clip.advance()
            && audio.react(&e.event)
        {
            heard.push(format!("{tick} {}", e.event));
        }
        let backend = audio.backend_mut().unwrap();
        backend.on_start_processing();
        backend.process();
    }
    // Footsteps on cels 0 and 2: ticks 0, 16, 32, 48.
    assert_eq!(
        heard,
        [
            "0 chirp",
            "0 footstep",
            "16 footstep",
            "20 chirp",
            "32 footstep",
            "48 footstep"
        ]
    );
    assert_eq!(
        audio.started(),
        ["chirp", "step", "step", "chirp", "step", "step"]
    );
    assert!(!audio.react("nothing bound"));
    assert!(!audio.play("never loaded"));
    std::fs::remove_dir_all(&dir).ok();
}

/// Music loops at a volume; mute flips; the music can be replaced.
#[test]
fn music_volume_and_mute() {
    let mut audio = mock();
    audio.load_bytes("theme", "theme.wav", beep(440.0)).unwrap();
    audio.load_bytes("night", "night.wav", beep(220.0)).unwrap();
    audio.set_music_volume(0.5);
    assert!(audio.play_music("theme"));
    assert!(audio.play_music("night"));
    assert_eq!(audio.music_volume(), 0.5);
    audio.set_music_volume(3.0);
    assert_eq!(audio.music_volume(), 1.0);
    assert!(audio.toggle_mute());
    assert!(audio.muted());
    assert!(!audio.toggle_mute());
    assert_eq!(audio.started(), ["theme", "night"]);
}

/// Missing and corrupt files are errors naming the file.
#[test]
fn file_errors_name_the_file() {
    let mut audio = mock();
    let dir = std::env::temp_dir().join(format!("zoetrope-audio-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let missing = dir.join("missing.ogg");
    let err = audio.load("x", &missing).unwrap_err().to_string();
    assert!(
        err.starts_with(&format!("{}: ", missing.display())),
        "{err}"
    );
    let corrupt = dir.join("corrupt.wav");
    std::fs::write(&corrupt, b"RIFF\x10\0\0\0WAVEnonsense").unwrap();
    let err = audio.load("x", &corrupt).unwrap_err().to_string();
    assert!(
        err.starts_with(&format!("{}: ", corrupt.display())),
        "{err}"
    );
    assert!(!audio.has("x"));
    std::fs::remove_dir_all(&dir).ok();
}

/// Ogg Vorbis loads: Meadow's music, made by the project's own encoder in
/// `meadow-assets`, decodes to its full 4 s and plays as music; an Ogg
/// whose setup header is lost is an error naming the file.
#[test]
fn ogg_vorbis_loads_and_a_broken_one_names_its_file() {
    let mut audio = mock();
    let music = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/meadow/music.ogg");
    audio.load("music", &music).unwrap();
    assert_eq!(
        audio.duration("music"),
        Some(std::time::Duration::from_secs(4))
    );
    assert!(audio.play_music("music"));
    assert_eq!(audio.duration("never loaded"), None);

    let bytes = std::fs::read(&music).unwrap();
    // The identification header is alone on the first page (58 bytes);
    // what follows is replaced by noise.
    assert_eq!(&bytes[58..62], b"OggS");
    let mut broken = bytes[..58].to_vec();
    broken.extend((0..4000u32).map(|i| (i.wrapping_mul(2_654_435_761) >> 24) as u8));
    let dir = std::env::temp_dir().join(format!("zoetrope-audio-ogg-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("broken.ogg");
    std::fs::write(&path, broken).unwrap();
    let err = audio.load("broken", &path).unwrap_err().to_string();
    assert!(err.starts_with(&format!("{}: ", path.display())), "{err}");
    assert!(!audio.has("broken"));
    std::fs::remove_dir_all(&dir).ok();
}

/// Whatever the machine has — a sound card or none, as in CI — `Audio::new`
/// returns, and playing works the same (silent audio still records).
#[test]
fn no_device_is_not_an_error() {
    let mut audio = Audio::new();
    audio.load_bytes("beep", "beep.wav", beep(880.0)).unwrap();
    assert!(audio.play("beep"));
    assert_eq!(audio.started(), ["beep"]);
    let mut silent = Audio::<MockBackend>::silent();
    assert!(!silent.is_audible());
    silent.load_bytes("beep", "beep.wav", beep(880.0)).unwrap();
    assert!(silent.play("beep"));
    assert!(silent.play_music("beep"));
    silent.set_muted(true);
}

/// A long game plays many sounds; the history of them stays bounded and
/// keeps the latest.
#[test]
fn started_sounds_are_a_bounded_history() {
    let mut audio = mock();
    audio.load_bytes("low", "low.wav", beep(200.0)).unwrap();
    audio.load_bytes("high", "high.wav", beep(2000.0)).unwrap();
    for _ in 0..10_000 {
        audio.play("low");
    }
    audio.play("high");
    assert_eq!(audio.started().last().map(String::as_str), Some("high"));
    let n = audio.started().len();
    assert!(
        (zoetrope::audio::STARTED_KEPT..=2 * zoetrope::audio::STARTED_KEPT).contains(&n),
        "{n}"
    );
}

/// Spatial sound on the mock backend: a listener at the camera, emitters
/// placed and moved, sounds played from them (through kira's spatial
/// tracks) and, from an emitter never placed, as plain sounds.
#[test]
fn sounds_play_from_their_emitters() {
    use zoetrope::glam::{Quat, Vec3};
    let mut audio = mock();
    audio.load_bytes("step", "step.wav", beep(300.0)).unwrap();
    // An emitter placed before the listener exists gets its track once
    // it is placed again.
    audio.set_emitter("hero", Vec3::new(3.0, 0.0, 0.0));
    audio.set_listener(Vec3::new(0.0, 4.0, 8.0), Quat::from_rotation_y(0.3));
    assert_eq!(
        audio.listener(),
        Some((Vec3::new(0.0, 4.0, 8.0), Quat::from_rotation_y(0.3)))
    );
    for tick in 0..30 {
        let x = 3.0 - tick as f32 * 0.1;
        audio.set_emitter("hero", Vec3::new(x, 0.0, 0.0));
        if tick % 10 == 0 {
            assert!(audio.play_at("step", "hero"));
        }
        let backend = audio.backend_mut().unwrap();
        backend.on_start_processing();
        backend.process();
    }
    assert!((audio.emitter("hero").unwrap() - Vec3::new(0.1, 0.0, 0.0)).length() < 1e-5);
    assert!(audio.play_at("step", "nobody"));
    assert!(!audio.play_at("never loaded", "hero"));
    assert_eq!(audio.emitter("nobody"), None);
    assert_eq!(audio.started(), ["step", "step", "step", "step"]);
}
