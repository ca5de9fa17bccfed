//! Every file of `tests/hostile/` (and, for each loader, a directory and a
//! missing path) is fed to its loader in a child process, so that an
//! abort or a hang fails this test instead of taking the suite down: each
//! must come back within 2 s with an error that names the file (the few
//! in `VALID`, with its value).
//!
//! The files: for each text format (script, .anim, floor, commands) an
//! empty file, random bytes, a valid file cut in half, a byte-order mark
//! or CR-only lines before garbage, invalid UTF-8, a 50,000-character line,
//! 20,000 lines of garbage, and numbers that overflow, are NaN or are out
//! of range; for images, indexed PNGs and sounds empty, random, truncated,
//! wrong-magic, huge-header and bad-checksum files, and sound headers with
//! 65535 channels, rate 0 or 4 GHz, 12-bit samples, a data chunk claiming
//! 4 GB, Ogg streams that are not Vorbis, 85 KB of Vorbis that decode to
//! 21 minutes (past the longest sound); ILBM files with short or
//! overlong CRNG chunks; glTF files empty, random, truncated, with a
//! buffer shorter than its accessor, an index out of range, a data URI
//! that is not base64, NaN positions, a node cycle, a 50,000x50,000 image
//! header, a missing .bin or image, a count of 2^40, a reference to
//! nothing, JSON nested 100,000 deep, GLB lengths past the file.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const VAR: &str = "ZOETROPE_HOSTILE_FILE";

/// Hostile-looking files that are valid and must load: empty documents,
/// and a limb offset far off screen.
const VALID: [&str; 5] = [
    "anim-empty.anim",
    "anim-huge-offset.anim",
    "commands-empty.commands",
    "floor-empty.floor",
    "script-empty.script",
];

/// Loads one file as its kind says; the result goes to stdout.
fn load(kind: &str, path: &Path) -> Result<(), String> {
    use zoetrope::anim::{AnimSet, Cycle, IndexedImage, Script};
    use zoetrope::behaviour::{Commands, Floor};
    let s = |e: &dyn std::fmt::Display| e.to_string();
    match kind {
        "script" => Script::load(path).map(|_| ()).map_err(|e| s(&e)),
        "anim" => AnimSet::load(path).map(|_| ()).map_err(|e| s(&e)),
        "floor" => Floor::load(path).map(|_| ()).map_err(|e| s(&e)),
        "commands" => Commands::load(path).map(|_| ()).map_err(|e| s(&e)),
        "indexed" => IndexedImage::load(path).map(|_| ()).map_err(|e| s(&e)),
        "sound" => {
            let mut audio: zoetrope::audio::Audio = zoetrope::audio::Audio::silent();
            audio.load("x", path).map_err(|e| s(&e))
        }
        "image" => {
            let gpu = zoetrope::Gpu::headless().map_err(|e| s(&e))?;
            let mut r = zoetrope::Renderer::new(&gpu, zoetrope::render::OFFSCREEN_FORMAT);
            r.load_image(path, None).map(|_| ()).map_err(|e| s(&e))
        }
        // The CRNG reader takes bytes: the caller names the file.
        // Loaded and uploaded: an upload must refuse what loading let by.
        "model" => {
            let model = zoetrope::model::Model::load(path).map_err(|e| s(&e))?;
            let gpu = zoetrope::Gpu::headless().map_err(|e| s(&e))?;
            let mut r = zoetrope::Renderer::new(&gpu, zoetrope::render::OFFSCREEN_FORMAT);
            r.add_model(&model).map(|_| ()).map_err(|e| s(&e))
        }
        "ilbm" => {
            let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
            Cycle::from_ilbm(&bytes)
                .map(|_| ())
                .map_err(|e| format!("{}: {e}", path.display()))
        }
        other => Err(format!("no loader for {other}")),
    }
}

/// Run by the test below in a child process, once a file; does nothing
/// when run on its own.
#[test]
#[ignore = "a helper the corpus test runs in child processes"]
fn load_one() {
    let Ok(job) = std::env::var(VAR) else {
        return;
    };
    let (kind, path) = job.split_once('\t').unwrap();
    match load(kind, Path::new(path)) {
        Ok(()) => println!("RESULT ok"),
        // The first line says enough, and a 20,000-line message would
        // only fill the pipe.
        Err(e) => println!("RESULT error: {}", e.lines().next().unwrap_or("")),
    }
}

fn corpus() -> Vec<(String, PathBuf)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/hostile");
    let mut files: Vec<(String, PathBuf)> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .map(|p| {
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            (name.split('-').next().unwrap().to_owned(), p)
        })
        .collect();
    files.sort();
    let scratch = std::env::temp_dir().join(format!("zoetrope-corpus-{}", std::process::id()));
    for kind in [
        "script", "anim", "floor", "commands", "indexed", "image", "sound", "ilbm", "model",
    ] {
        let as_dir = scratch.join(format!("{kind}-a-directory"));
        std::fs::create_dir_all(&as_dir).unwrap();
        files.push((kind.to_owned(), as_dir));
        files.push((kind.to_owned(), scratch.join(format!("{kind}-missing"))));
    }
    files
}

/// Runs `load_one` on `path` in a child; its result line, or why none.
fn in_child(kind: &str, path: &Path) -> Result<String, String> {
    let mut child = Command::new(std::env::current_exe().unwrap())
        .args([
            "--exact",
            "load_one",
            "--ignored",
            "--nocapture",
            "--test-threads=1",
        ])
        .env(VAR, format!("{kind}\t{}", path.display()))
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let start = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if start.elapsed() > Duration::from_secs(2) {
            let _ = child.kill();
            let _ = child.wait();
            return Err("did not finish within 2 s".into());
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    let mut out = String::new();
    std::io::Read::read_to_string(&mut child.stdout.take().unwrap(), &mut out).unwrap();
    // libtest prints its own "test load_one ... " before the line.
    let result = out
        .lines()
        .find_map(|l| l.split_once("RESULT ").map(|(_, r)| r));
    match (status.success(), result) {
        (true, Some(r)) => Ok(r.to_owned()),
        _ => Err(format!("the loader crashed ({status})")),
    }
}

#[test]
fn every_hostile_file_is_refused_in_time() {
    let files = corpus();
    assert!(files.len() >= 60, "{} files", files.len());
    let mut failures = Vec::new();
    for (kind, path) in &files {
        let valid = VALID.iter().any(|v| path.ends_with(v));
        match in_child(kind, path) {
            Ok(r) if valid && r == "ok" => {}
            Ok(r) if !valid && r.starts_with(&format!("error: {}", path.display())) => {}
            Ok(r) => failures.push(format!("{}: {r}", path.display())),
            Err(why) => failures.push(format!("{}: {why}", path.display())),
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} files were not refused with an error naming them:\n{}",
        failures.len(),
        files.len(),
        failures.join("\n")
    );
}
