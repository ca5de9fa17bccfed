//! Golden-image comparison shared by the rendering tests.
//!
//! References are PNGs in `tests/golden/`. A test renders offscreen and
//! compares: a pixel differs when any channel is off by more than
//! `TOLERANCE`, and is unexplained when no pixel of the reference's 3x3
//! neighbourhood matches it either (not an edge one pixel over). The test
//! fails when more than `MAX_DIFFERING` pixels differ or more than
//! `MAX_UNEXPLAINED` are unexplained — counts, not fractions, so a missing
//! 4x4 sprite fails a 1280x720 frame as it fails a small one. On failure it writes `NAME-actual.png` and
//! `NAME-difference.png` beside the reference (git-ignored) and names
//! them. References are written only on request: `ZOETROPE_BLESS=1 cargo
//! test`.

#![allow(dead_code)]

pub mod lights;

use std::path::PathBuf;
use std::process::{Child, Command, Stdio};

use image::{Rgba, RgbaImage};
use zoetrope::glam::UVec2;
use zoetrope::{Camera2d, Color, DisplayFile, Gpu, Offscreen, Primitive, Renderer};

/// Virtual screen size of test scenes.
pub const W: u32 = 96;
/// Virtual screen height of test scenes.
pub const H: u32 = 64;

/// Largest per-channel difference that still counts as equal: software
/// and hardware rasterizers may round differently.
pub const TOLERANCE: u8 = 3;
/// Pixels allowed to differ by more than `TOLERANCE`, in any image: edge
/// pixels another rasterizer (or llvmpipe on a BGRA window surface)
/// breaks a tie for the other way, a few along a long edge. A fraction
/// would grow with the image (0.5% of 1280x720 is 4,608 pixels, more
/// than a whole actor); a count does not.
pub const MAX_DIFFERING: usize = 32;
/// Differing pixels allowed that no edge shift explains: a 4x4 sprite
/// missing leaves four.
pub const MAX_UNEXPLAINED: usize = 2;

fn golden_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/golden")
}

/// How `actual` differs from a reference of the same size.
#[derive(Debug)]
pub struct Difference {
    /// Pixels off by more than `TOLERANCE`.
    pub differing: usize,
    /// Differing pixels that match no pixel of the reference's 3x3
    /// neighbourhood either.
    pub unexplained: usize,
    /// `actual` dimmed, differing pixels yellow, unexplained ones magenta.
    pub image: RgbaImage,
}

fn same(a: &Rgba<u8>, b: &Rgba<u8>) -> bool {
    (0..4).all(|c| a[c].abs_diff(b[c]) <= TOLERANCE)
}

/// How `actual` differs from `reference` (of the same size).
pub fn difference(reference: &RgbaImage, actual: &RgbaImage) -> Difference {
    let (w, h) = actual.dimensions();
    let mut diff = RgbaImage::new(w, h);
    let (mut differing, mut unexplained) = (0, 0);
    for (x, y, a) in actual.enumerate_pixels() {
        if !same(a, reference.get_pixel(x, y)) {
            differing += 1;
            let explained = (y.saturating_sub(1)..(y + 2).min(h)).any(|ny| {
                (x.saturating_sub(1)..(x + 2).min(w)).any(|nx| same(a, reference.get_pixel(nx, ny)))
            });
            let mark = if explained {
                [255, 220, 0, 255]
            } else {
                unexplained += 1;
                [255, 0, 255, 255]
            };
            diff.put_pixel(x, y, Rgba(mark));
        } else {
            let g = (a[0] as u16 + a[1] as u16 + a[2] as u16) / 12;
            diff.put_pixel(x, y, Rgba([g as u8, g as u8, g as u8, 255]));
        }
    }
    Difference {
        differing,
        unexplained,
        image: diff,
    }
}

/// The reference `tests/golden/{name}.png`.
pub fn reference(name: &str) -> Result<RgbaImage, String> {
    let path = golden_dir().join(format!("{name}.png"));
    image::open(&path)
        .map(|img| img.to_rgba8())
        .map_err(|e| format!("no reference {} ({e})", path.display()))
}

/// Whether `actual` matches the reference `tests/golden/{name}.png`; why
/// not, and the difference image, when it does not.
pub fn compare(name: &str, actual: &RgbaImage) -> Result<(), (String, Option<RgbaImage>)> {
    let reference = reference(name).map_err(|e| (e, None))?;
    if reference.dimensions() != actual.dimensions() {
        return Err((
            format!(
                "{name}: size {:?} differs from the reference's {:?}",
                actual.dimensions(),
                reference.dimensions()
            ),
            None,
        ));
    }
    let d = difference(&reference, actual);
    if d.differing > MAX_DIFFERING || d.unexplained > MAX_UNEXPLAINED {
        return Err((
            format!(
                "{name}: {} pixels differ from the reference by more than {TOLERANCE} \
                 (at most {MAX_DIFFERING} may), {} of them not at an edge (at most \
                 {MAX_UNEXPLAINED} may)",
                d.differing, d.unexplained
            ),
            Some(d.image),
        ));
    }
    Ok(())
}

/// Compares `actual` with the reference `tests/golden/{name}.png` and
/// fails the test, writing the actual and difference images, when they
/// differ.
pub fn check(name: &str, actual: &RgbaImage) {
    let dir = golden_dir();
    if std::env::var_os("ZOETROPE_BLESS").is_some() {
        let path = dir.join(format!("{name}.png"));
        actual.save(&path).expect("write reference");
        eprintln!("wrote reference {}", path.display());
        return;
    }
    let Err((why, diff)) = compare(name, actual) else {
        return;
    };
    let actual_path = dir.join(format!("{name}-actual.png"));
    actual.save(&actual_path).ok();
    let mut seen = format!("the actual image is {}", actual_path.display());
    if let Some(diff) = diff {
        let diff_path = dir.join(format!("{name}-difference.png"));
        diff.save(&diff_path).ok();
        seen += &format!(", the difference {}", diff_path.display());
    }
    panic!("{why}; {seen}; run with ZOETROPE_BLESS=1 to accept it");
}

/// A renderer, a display file and a camera over a small offscreen target.
pub struct Scene {
    pub gpu: Gpu,
    pub renderer: Renderer,
    pub file: DisplayFile,
    pub camera: Camera2d,
}

impl Scene {
    /// A `W`x`H` virtual screen cleared to `clear`.
    pub fn new(clear: Color) -> Scene {
        let gpu = Gpu::headless().expect("a graphics adapter (install mesa-vulkan-drivers)");
        let mut renderer = Renderer::new(&gpu, zoetrope::render::OFFSCREEN_FORMAT);
        renderer.clear_color = clear;
        Scene {
            gpu,
            renderer,
            file: DisplayFile::new(),
            camera: Camera2d::new(W as f32, H as f32),
        }
    }

    /// Creates segment `name` holding `prims`.
    pub fn segment(&mut self, name: &str, prims: Vec<Primitive>) {
        self.file.create(name).unwrap();
        self.file.extend(prims).unwrap();
        self.file.close().unwrap();
    }

    /// Renders the file into a fresh `size` target and reads it back.
    pub fn render(&mut self, size: UVec2) -> RgbaImage {
        let target = Offscreen::new(&self.gpu, size);
        self.renderer
            .render(&self.file, &self.camera, target.view(), size);
        target.read(&self.gpu).unwrap()
    }
}

/// The example `name`, which `cargo test` builds beside the test
/// binaries.
pub fn example(name: &str) -> PathBuf {
    let deps = std::env::current_exe().unwrap();
    let dir = deps.parent().unwrap().parent().unwrap();
    let exe = dir
        .join("examples")
        .join(format!("{name}{}", std::env::consts::EXE_SUFFIX));
    assert!(
        exe.exists(),
        "{} is not built; run `cargo test`",
        exe.display()
    );
    exe
}

/// A child process killed (and reaped) when the test ends, passed or not.
pub struct Killed(pub Child);

impl Drop for Killed {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// Whether a window test can run: true when every one of `tools` is on
/// the PATH. Where one is missing the test cannot run: under CI
/// (`CI=true`, as CI and `.ci/test.sh` on CI run it) that is a failure,
/// saying what to install, so a machine without them never passes a
/// window test it did not run; elsewhere the test says it is skipped.
pub fn window_tools(tools: &[&str]) -> bool {
    let missing: Vec<&str> = tools.iter().copied().filter(|t| !have(t)).collect();
    if missing.is_empty() {
        return true;
    }
    let message = format!(
        "{} missing: install them with .ci/setup.sh (Debian packages xvfb, xauth, xdotool, imagemagick)",
        missing.join(", ")
    );
    assert!(
        std::env::var("CI").map_or(true, |v| v != "true"),
        "a window test cannot run under CI: {message}"
    );
    eprintln!("skipped: {message}");
    false
}

/// True when `tool` is on the PATH.
pub fn have(tool: &str) -> bool {
    Command::new("sh")
        .args(["-c", &format!("command -v {tool}")])
        .stdout(Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

/// A virtual X display of `screen` (e.g. `"1280x720x24"`) for a window
/// test, numbered from `first` by this process's id so test binaries
/// running side by side do not collide, given half a second to come up.
/// Returns its `DISPLAY` name and the server, stopped when dropped.
pub fn xvfb(first: u32, screen: &str) -> (String, Killed) {
    let display = format!(":{}", first + std::process::id() % 9);
    let server = Killed(
        Command::new("Xvfb")
            .args([display.as_str(), "-screen", "0", screen, "-nolisten", "tcp"])
            .stderr(Stdio::null())
            .spawn()
            .expect("start Xvfb"),
    );
    std::thread::sleep(std::time::Duration::from_millis(500));
    (display, server)
}

/// Runs the program `exe` in `dir` with `args` and the environment
/// variable `log` set (a game's story log, one step a line): its exit
/// code, stdout and stderr (without alsa-lib's own noise when there is
/// no sound card).
pub fn run_logged(
    exe: &str,
    dir: &std::path::Path,
    args: &[&str],
    log: &str,
) -> (i32, String, String) {
    let out = Command::new(exe)
        .current_dir(dir)
        .args(args)
        .env(log, "1")
        .output()
        .unwrap_or_else(|e| panic!("{exe} runs: {e}"));
    let stderr = String::from_utf8_lossy(&out.stderr)
        .lines()
        .filter(|l| !l.starts_with("ALSA lib"))
        .collect::<Vec<_>>()
        .join("\n");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr,
    )
}

/// A fresh folder `{prefix}-{name}-{pid}` under the system's temporary
/// folder.
pub fn scratch_dir(prefix: &str, name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("{prefix}-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The `{game}: frame N rss K KiB` lines a game's `--soak` run prints:
/// (frame, resident KiB) in order.
pub fn soak_lines(game: &str, out: &str) -> Vec<(u64, u64)> {
    let prefix = format!("{game}: frame ");
    out.lines()
        .filter_map(|l| l.strip_prefix(prefix.as_str()))
        .filter_map(|l| {
            let (frame, rest) = l.split_once(" rss ")?;
            Some((
                frame.parse().ok()?,
                rest.strip_suffix(" KiB")?.parse().ok()?,
            ))
        })
        .collect()
}
