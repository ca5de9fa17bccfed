//! Hostile files: headers that claim sizes no game needs, numbers that
//! overflow the type they are stored in, byte-order marks and old line
//! endings. Each is an error naming the file (or read as meant), never an
//! abort, a panic or a hang.

use std::path::{Path, PathBuf};

use zoetrope::anim::{IndexedImage, MAX_INDEXED_SIDE};

fn scratch(name: &str, bytes: &[u8]) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("zoetrope-hostile-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, bytes).unwrap();
    path
}

/// CRC-32 as PNG chunks use it (ISO-HDLC polynomial, reflected).
fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = !0u32;
    for &b in bytes {
        crc ^= u32::from(b);
        for _ in 0..8 {
            crc = if crc & 1 != 0 {
                (crc >> 1) ^ 0xEDB8_8320
            } else {
                crc >> 1
            };
        }
    }
    !crc
}

fn chunk(out: &mut Vec<u8>, kind: &[u8; 4], data: &[u8]) {
    out.extend_from_slice(&(data.len() as u32).to_be_bytes());
    let start = out.len();
    out.extend_from_slice(kind);
    out.extend_from_slice(data);
    let crc = crc32(&out[start..]);
    out.extend_from_slice(&crc.to_be_bytes());
}

/// An 8-bit indexed PNG whose header says `w`x`h`, with a two-colour
/// palette and a few bytes of (short) image data: well under 100 bytes.
fn indexed_png(w: u32, h: u32) -> Vec<u8> {
    let mut png = vec![0x89, b'P', b'N', b'G', 0x0d, 0x0a, 0x1a, 0x0a];
    let mut ihdr = Vec::new();
    ihdr.extend_from_slice(&w.to_be_bytes());
    ihdr.extend_from_slice(&h.to_be_bytes());
    ihdr.extend_from_slice(&[8, 3, 0, 0, 0]);
    chunk(&mut png, b"IHDR", &ihdr);
    chunk(&mut png, b"PLTE", &[0, 0, 0, 255, 255, 255]);
    // zlib stream of a stored empty block: valid, far too short.
    chunk(
        &mut png,
        b"IDAT",
        &[0x78, 0x01, 0x01, 0x00, 0x00, 0xff, 0xff, 0, 0, 0, 1],
    );
    chunk(&mut png, b"IEND", &[]);
    png
}

/// An 80-byte PNG claiming 200000x200000 (40 GB of indices) is refused
/// from its header — it used to abort the process allocating them.
#[test]
fn indexed_png_with_a_huge_header_is_an_error() {
    let bytes = indexed_png(200_000, 200_000);
    assert!(bytes.len() < 100, "{} bytes", bytes.len());
    let path = scratch("huge.png", &bytes);
    let e = IndexedImage::load(&path).unwrap_err().to_string();
    assert!(e.starts_with(&path.display().to_string()), "{e}");
    assert!(
        e.contains("200000x200000") && e.contains("8192x8192"),
        "{e}"
    );
    let e = IndexedImage::from_png_bytes(&indexed_png(MAX_INDEXED_SIDE + 1, 1))
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("<memory>: ") && e.contains("8193x1"), "{e}");
    // At the limit the header is fine; the missing data is the error.
    let e = IndexedImage::from_png_bytes(&indexed_png(MAX_INDEXED_SIDE, 2))
        .unwrap_err()
        .to_string();
    assert!(!e.contains("at most"), "{e}");
}

/// A number that fits an f64 but not the f32 it is kept in would be
/// infinity, and every pose NaN: it is an error at its column.
#[test]
fn numbers_overflowing_f32_are_errors() {
    use zoetrope::anim::Script;
    let huge = format!("1{}", "0".repeat(39));
    for text in [
        format!("0, 10 ROTATE \"x\", 3 BY {huge}"),
        format!("TABLE A = 1, {huge}"),
        format!("0, 10 MOVE \"x\" BY {huge}, 0"),
    ] {
        let e = Script::parse("big.script", &text).unwrap_err();
        let d = &e.diagnostics()[0];
        assert!(d.message.contains("too large"), "{text}: {e}");
        assert_eq!(d.column, text.find(&huge).unwrap() + 1, "{e}");
    }
    // The largest f32 itself is fine.
    let max = format!("{:.0}", f32::MAX);
    assert!(Script::parse("max.script", &format!("0, 10 ROTATE \"x\", 3 BY {max}")).is_ok());
}

/// A byte-order mark and old Mac line endings read as they were meant.
#[test]
fn bom_and_cr_only_lines() {
    use zoetrope::anim::Script;
    let plain = Script::parse(
        "a.script",
        "0, 10 ROTATE \"x\", 3 BY 90\n20, 30 ROTATE \"y\", 3 BY 45\n",
    )
    .unwrap();
    for text in [
        "\u{feff}0, 10 ROTATE \"x\", 3 BY 90\n20, 30 ROTATE \"y\", 3 BY 45\n",
        "0, 10 ROTATE \"x\", 3 BY 90\r20, 30 ROTATE \"y\", 3 BY 45\r",
        "\u{feff}0, 10 ROTATE \"x\", 3 BY 90\r\n20, 30 ROTATE \"y\", 3 BY 45\r\n",
    ] {
        let s = Script::parse("b.script", text).unwrap();
        assert_eq!(s.statements, plain.statements, "{text:?}");
    }
    // An error on the second CR-only line says line 2, column 1.
    let e = Script::parse("c.script", "0, 10 ROTATE \"x\", 3 BY 90\r$").unwrap_err();
    assert_eq!(
        (e.diagnostics()[0].line, e.diagnostics()[0].column),
        (2, 1),
        "{e}"
    );
    // Something left at the end reads as a sentence.
    let e = Script::parse("d.script", "0, 10 ROTATE \"x\", 3 BY 90 5").unwrap_err();
    assert!(e.to_string().contains("the number 5 is left over"), "{e}");
}

/// Sound files are checked before decoding: 65535 channels (an overflow
/// panic in the decoder, in debug builds), a sample rate of 0 (a panic in
/// `duration`), an empty file, a directory and a missing path are errors
/// naming the file; Meadow's WAV and Ogg sounds still load.
#[test]
fn hostile_sounds_are_errors_naming_the_file() {
    use zoetrope::audio::Audio;
    let mut audio: Audio = Audio::silent();
    let hostile = |name: &str| {
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("tests/hostile")
            .join(name)
    };
    let dir = scratch("dir-marker", b"")
        .parent()
        .unwrap()
        .join("a-directory.wav");
    std::fs::create_dir_all(&dir).unwrap();
    let cases = [
        (hostile("sound-65535-channels.wav"), "65535 channels"),
        (hostile("sound-rate-0.wav"), "sample rate of 0"),
        (hostile("sound-empty.wav"), "empty"),
        (hostile("sound-wrong-magic.ogg"), "not a WAV"),
        // 85 KB of Vorbis that would decode to 21 minutes: past the cap.
        (
            hostile("sound-silence-21-minutes.ogg"),
            "more than 9600000 frames (20 minutes at 8000 Hz)",
        ),
        (dir, ""),
        (PathBuf::from("/nonexistent/zoetrope.wav"), ""),
    ];
    for (path, why) in cases {
        let e = audio.load("x", &path).unwrap_err().to_string();
        assert!(e.starts_with(&path.display().to_string()), "{e}");
        assert!(e.contains(why), "{why}: {e}");
        assert!(!audio.has("x"));
    }
    // Meadow's own sounds pass the check and decode.
    let assets = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/meadow");
    for name in ["step.wav", "music.ogg"] {
        audio.load(name, assets.join(name)).unwrap();
        assert!(audio.duration(name).unwrap() > std::time::Duration::ZERO);
    }
}

/// An image too large for the atlas names its file.
#[test]
fn an_image_too_large_for_the_atlas_names_its_file() {
    let gpu = zoetrope::Gpu::headless().expect("a graphics adapter");
    let mut renderer = zoetrope::Renderer::new(&gpu, zoetrope::render::OFFSCREEN_FORMAT);
    let wide = image::RgbaImage::new(zoetrope::render::bench::ATLAS_SIZE + 1, 1);
    let path = scratch("wide.png", b"");
    wide.save(&path).unwrap();
    let e = renderer.load_image(&path, None).unwrap_err().to_string();
    assert!(e.starts_with(&path.display().to_string()), "{e}");
    assert!(e.contains("no room for a 2049x1 image"), "{e}");
}

/// A floor of the documented maximum, a strip of 4,096 boxes, loads and
/// routes end to end; a door locked in the middle cuts the way, unlocked
/// it opens again. (Its next-hop table was cubic: a minute to load, and
/// again at every lock.)
#[test]
fn the_largest_floor_loads_and_locks() {
    use zoetrope::behaviour::{BoxId, Floor};
    use zoetrope::glam::Vec2;
    let n = Floor::MAX_BOXES;
    let text: String = (0..n)
        .map(|i| {
            let (x0, x1) = (i * 40, i * 40 + 40);
            format!("box s{i} 1.0  {x0} 0  {x1} 0  {x1} 40  {x0} 40\n")
        })
        .collect();
    let mut floor = Floor::parse("strip.floor", &text).unwrap();
    let (from, to) = (
        Vec2::new(20.0, 20.0),
        Vec2::new(n as f32 * 40.0 - 20.0, 20.0),
    );
    let route = floor.route(from, to).unwrap();
    assert_eq!(route.boxes.len(), n);
    assert_eq!(*route.waypoints.last().unwrap(), to);
    let middle = BoxId::new(n as u32 / 2);
    floor.set_locked(middle, true);
    // As near as the open half allows: its far edge.
    let short = floor.route(from, to).unwrap();
    assert!(short.short.is_some());
    assert_eq!(short.boxes.len(), n / 2);
    assert_eq!(
        *short.waypoints.last().unwrap(),
        Vec2::new((n / 2) as f32 * 40.0, 20.0)
    );
    floor.set_locked(middle, false);
    assert_eq!(floor.route(from, to).unwrap().boxes.len(), n);
}

/// A file of garbage reports its first errors one by one and counts the
/// rest, instead of an error a line (20,000 of them here).
#[test]
fn errors_are_capped() {
    use zoetrope::anim::Script;
    use zoetrope::source::MAX_DIAGNOSTICS;
    let text = "@\n".repeat(20_000);
    let e = Script::parse("garbage.script", &text).unwrap_err();
    let d = e.diagnostics();
    assert_eq!(d.len(), MAX_DIAGNOSTICS + 1);
    assert_eq!(d[0].line, 1);
    assert_eq!(
        d[MAX_DIAGNOSTICS].message,
        format!("and {} more errors from here on", 20_000 - MAX_DIAGNOSTICS)
    );
    assert_eq!(d[MAX_DIAGNOSTICS].line, MAX_DIAGNOSTICS + 1);
}

/// Text files are read up to a bound: a device that never ends and a file
/// past the bound are errors naming the file, quickly, in every text
/// loader.
#[test]
fn endless_and_oversized_text_files_are_errors() {
    use zoetrope::anim::{AnimSet, Script};
    use zoetrope::behaviour::{Commands, Floor};
    use zoetrope::source::MAX_SOURCE_BYTES;
    let big = scratch("big.script", b"");
    std::fs::File::options()
        .write(true)
        .open(&big)
        .unwrap()
        .set_len(MAX_SOURCE_BYTES + 1) // sparse: no time, no disk
        .unwrap();
    let mut paths = vec![big.clone()];
    if Path::new("/dev/zero").exists() {
        paths.push(PathBuf::from("/dev/zero"));
    }
    for path in &paths {
        let started = std::time::Instant::now();
        let name = path.display().to_string();
        let errors = [
            Script::load(path).map(|_| ()).unwrap_err().to_string(),
            AnimSet::load(path).map(|_| ()).unwrap_err().to_string(),
            Floor::load(path).map(|_| ()).unwrap_err().to_string(),
            Commands::load(path).map(|_| ()).unwrap_err().to_string(),
        ];
        for e in errors {
            assert!(
                e.starts_with(&name) && e.contains("larger than the 16 MiB"),
                "{e}"
            );
        }
        assert!(
            started.elapsed().as_secs() < 2,
            "{name}: {:?}",
            started.elapsed()
        );
    }
    std::fs::remove_file(&big).ok();
}
