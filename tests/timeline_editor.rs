//! The timeline overlay as a user drives it: scrubbing shows exactly the
//! frame playing reaches, keys step and play, and dragging a bar's end
//! rewrites only that statement's numbers in the file.

use std::path::{Path, PathBuf};
use std::time::{Duration, SystemTime};

use zoetrope::anim::{Script, ScriptPlayer};
use zoetrope::editor::{TimelineEditor, TimelineError};
use zoetrope::glam::{Vec2, vec2};
use zoetrope::{Camera2d, Color, DisplayFile, Primitive};
use zoetrope::{Control, Input, InputEvent, KeyCode, MouseButton};

/// A script using every kind of statement that poses segments.
const SCRIPT: &str = r#"# every posing action, overlapping
TABLE BUMP = 1, 4, 1
0, 240 EASEOUT ZOOM BY 0.8        # the camera
10, 90 PAN BY 30, -10
0, 600 EASE MOVE "sun" BY 0, -70  # the sun rises
40, 200 BUMP ROTATE "tree", 3 BY 20
150, 300 SCALE "tree" BY 1.5
90, 90 SOUND "chirp"
100, 100 HIDE "cloud"
250, 250 SHOW "cloud"
120, 400 FADE "cloud" TO 0.25
300, 500 MORPH "cloud" TO "puff"
"#;

/// Where the view sits in the screen layer, and how wide it is.
const ORIGIN: Vec2 = Vec2::new(20.0, 200.0);
const WIDTH: f32 = 600.0;

fn scratch(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("zoetrope-editor-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("scene.script");
    std::fs::write(&path, text).unwrap();
    path
}

fn scene() -> (DisplayFile, Camera2d) {
    let mut file = DisplayFile::new();
    let square = |c: Vec2, r: f32| {
        vec![
            c + vec2(-r, -r),
            c + vec2(r, -r),
            c + vec2(r, r),
            c + vec2(-r, r),
        ]
    };
    file.put(
        "sun",
        [Primitive::circle(
            vec2(500.0, 80.0),
            20.0,
            Color::rgb(250, 220, 80),
        )],
    );
    file.put(
        "tree",
        [Primitive::rect(
            vec2(100.0, 150.0),
            vec2(30.0, 90.0),
            Color::rgb(40, 120, 40),
        )],
    );
    file.put(
        "cloud",
        [Primitive::polygon(
            square(vec2(300.0, 60.0), 20.0),
            Color::WHITE,
        )],
    );
    let puff: Vec<Vec2> = (0..6)
        .map(|k| {
            let a = k as f32 * std::f32::consts::TAU / 6.0;
            vec2(320.0, 70.0) + 30.0 * Vec2::from_angle(a)
        })
        .collect();
    file.put(
        "puff",
        [Primitive::polygon(puff, Color::rgb(200, 200, 255))],
    );
    (file, Camera2d::new(640.0, 360.0))
}

/// Everything a frame's picture depends on: every segment's attributes
/// and primitives, and the camera.
fn snapshot(file: &DisplayFile, camera: &Camera2d) -> String {
    let mut out = format!("{:?} {:?} {:?}\n", camera.center, camera.zoom, camera.tilt);
    for row in file.rows() {
        out += &format!(
            "{} {:?} {:?}\n  {:?}\n",
            row.name,
            row.attributes,
            row.parent,
            file.primitives(row.name)
        );
    }
    out
}

/// The input of one tick: `events` applied to what the last tick left.
fn tick(input: &mut Input, events: &[InputEvent]) {
    input.begin_tick();
    for e in events {
        input.apply(*e);
    }
}

fn press(c: impl Into<Control>) -> InputEvent {
    InputEvent::Press(c.into())
}

fn release(c: impl Into<Control>) -> InputEvent {
    InputEvent::Release(c.into())
}

/// The screen-layer point over frame `frame` on the view's ruler.
fn over_frame(editor: &TimelineEditor, frame: u32) -> Vec2 {
    ORIGIN + vec2(editor.view().frame_x(frame), 6.0)
}

#[test]
fn scrubbing_to_a_frame_shows_what_playing_to_it_shows() {
    let path = scratch("scrub", SCRIPT);
    let script = Script::load(&path).unwrap();
    for n in [0, 95, 173, 250, 333, 420, 600] {
        // Played frame by frame from the start.
        let (mut played, mut played_camera) = scene();
        let mut player = ScriptPlayer::new(script.clone());
        for f in 0..=n {
            player.apply(f, &mut played, &mut played_camera);
        }
        // Scrubbed: opened at some later frame, dragged about, let go on n.
        let (mut scrubbed, mut scrubbed_camera) = scene();
        let mut editor = TimelineEditor::load(&path, ORIGIN, WIDTH).unwrap();
        let mut player = ScriptPlayer::new(script.clone());
        let mut input = Input::default();
        editor.toggle(480);
        player.apply(editor.frame(), &mut scrubbed, &mut scrubbed_camera);
        let path_of_drag = [(311, true), (12, true), (599, true), (n, true), (n, false)];
        for (k, &(frame, down)) in path_of_drag.iter().enumerate() {
            let button = match (k, down) {
                (0, _) => vec![press(MouseButton::Left)],
                (_, false) => vec![release(MouseButton::Left)],
                _ => vec![],
            };
            tick(&mut input, &button);
            assert!(!editor.update(&input, over_frame(&editor, frame)).unwrap());
            assert_eq!(editor.frame(), frame, "the cursor follows the pointer");
            player.apply(editor.frame(), &mut scrubbed, &mut scrubbed_camera);
        }
        assert_eq!(
            snapshot(&scrubbed, &scrubbed_camera),
            snapshot(&played, &played_camera),
            "frame {n}"
        );
    }
}

/// A tick in which `k` is pressed and released.
fn key(editor: &mut TimelineEditor, input: &mut Input, k: KeyCode) {
    tick(input, &[press(k), release(k)]);
    editor.update(input, Vec2::ZERO).unwrap();
}

/// A tick with no input.
fn key_up(editor: &mut TimelineEditor, input: &mut Input) {
    tick(input, &[]);
    editor.update(input, Vec2::ZERO).unwrap();
}

#[test]
fn keys_step_and_play_from_the_cursor() {
    let path = scratch("keys", SCRIPT);
    let mut editor = TimelineEditor::load(&path, ORIGIN, WIDTH).unwrap();
    let mut input = Input::default();
    // Closed, keys are the game's.
    tick(&mut input, &[press(KeyCode::ArrowRight)]);
    editor.update(&input, Vec2::ZERO).unwrap();
    assert_eq!(editor.frame(), 0);
    editor.toggle(100);
    assert!(editor.is_open() && !editor.is_playing());
    key(&mut editor, &mut input, KeyCode::ArrowRight);
    key(&mut editor, &mut input, KeyCode::Period);
    assert_eq!(editor.frame(), 102);
    key(&mut editor, &mut input, KeyCode::ArrowLeft);
    assert_eq!(editor.frame(), 101);
    // Space plays from here: the tick it is pressed shows the next frame.
    key(&mut editor, &mut input, KeyCode::Space);
    assert!(editor.is_playing());
    assert_eq!(editor.frame(), 102);
    for _ in 0..10 {
        key_up(&mut editor, &mut input);
    }
    assert_eq!(editor.frame(), 112);
    key(&mut editor, &mut input, KeyCode::Space);
    assert!(!editor.is_playing());
    assert_eq!(editor.frame(), 112);
    key(&mut editor, &mut input, KeyCode::Home);
    assert_eq!(editor.frame(), 0);
    // Playing stops at the last frame; Space there starts again at 0.
    editor.seek(598);
    key(&mut editor, &mut input, KeyCode::Space);
    for _ in 0..5 {
        key_up(&mut editor, &mut input);
    }
    assert_eq!(editor.frame(), 600);
    assert!(!editor.is_playing());
    key(&mut editor, &mut input, KeyCode::Space);
    assert_eq!(editor.frame(), 1);
    // Opening again starts paused where the game is.
    editor.toggle(0);
    editor.toggle(50);
    assert_eq!((editor.frame(), editor.is_playing()), (50, false));
}

/// Drags the pointer from `from` to `to` (screen layer) over three ticks;
/// whether the script changed on each.
fn drag(editor: &mut TimelineEditor, input: &mut Input, from: Vec2, to: Vec2) -> Vec<bool> {
    let mut changed = Vec::new();
    tick(input, &[press(MouseButton::Left)]);
    changed.push(editor.update(input, from).unwrap());
    tick(input, &[]);
    changed.push(editor.update(input, from.lerp(to, 0.5)).unwrap());
    tick(input, &[]);
    changed.push(editor.update(input, to).unwrap());
    tick(input, &[release(MouseButton::Left)]);
    changed.push(editor.update(input, to).unwrap());
    changed
}

fn bar_of(editor: &TimelineEditor, statement: usize) -> (Vec2, Vec2) {
    let b = editor
        .view()
        .bars
        .iter()
        .find(|b| b.statement == statement)
        .unwrap();
    (ORIGIN + b.pos, ORIGIN + b.pos + b.size)
}

#[test]
fn dragging_a_bar_rewrites_only_its_numbers() {
    let intro = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/meadow/intro.script");
    let original = std::fs::read_to_string(&intro).unwrap();
    let path = scratch("drag", &original);
    let mut editor = TimelineEditor::load(&path, ORIGIN, WIDTH).unwrap();
    let before = editor.script().clone();
    let mut input = Input::default();
    editor.toggle(0);

    // The sun's MOVE (statement 2, line 5) ends at 600: drag its end to 450.
    let (min, max) = bar_of(&editor, 2);
    let grab = vec2(max.x - 1.0, (min.y + max.y) / 2.0);
    // The end moves as far as the pointer does, wherever it was grabbed.
    let to = grab + vec2(editor.view().frame_x(450) - editor.view().frame_x(600), 0.0);
    let changed = drag(&mut editor, &mut input, grab, to);
    assert_eq!(changed, [false, true, true, false], "live while dragged");
    assert_eq!(
        (
            editor.script().statements[2].start,
            editor.script().statements[2].end
        ),
        (0, 450)
    );
    // The tree's first ROTATE (statement 5, line 8) starts at 200: to 95.
    let (min, max) = bar_of(&editor, 5);
    let grab = vec2(min.x + 1.0, (min.y + max.y) / 2.0);
    let to = grab + vec2(editor.view().frame_x(95) - editor.view().frame_x(200), 0.0);
    drag(&mut editor, &mut input, grab, to);
    // The SOUND tick at 90 (statement 3, line 6) moves whole to 120.
    let (min, max) = bar_of(&editor, 3);
    let grab = vec2(min.x + 1.0, (min.y + max.y) / 2.0);
    let to = grab + vec2(editor.view().frame_x(120) - editor.view().frame_x(90), 0.0);
    drag(&mut editor, &mut input, grab, to);
    // The cursor did not move: those were the bars', not the cursor's.
    assert_eq!(editor.frame(), 0);

    let written = std::fs::read_to_string(&path).unwrap();
    let old: Vec<&str> = original.split('\n').collect();
    let new: Vec<&str> = written.split('\n').collect();
    assert_eq!(old.len(), new.len());
    let changed_lines: Vec<(usize, &str, &str)> = old
        .iter()
        .zip(&new)
        .enumerate()
        .filter(|(_, (a, b))| a != b)
        .map(|(i, (a, b))| (i + 1, *a, *b))
        .collect();
    assert_eq!(
        changed_lines,
        [
            (
                5,
                r#"0, 600 EASE MOVE "sun" BY 0, -70  # the sun rises"#,
                r#"0, 450 EASE MOVE "sun" BY 0, -70  # the sun rises"#
            ),
            (6, r#"90, 90 SOUND "chirp""#, r#"120, 120 SOUND "chirp""#),
            (
                8,
                r#"200, 230 EASE ROTATE "tree", 3 BY 2    # a breeze"#,
                // One digit fewer: the comment keeps its column.
                r#"95, 230 EASE ROTATE "tree", 3 BY 2     # a breeze"#
            ),
        ]
    );
    // The file says what the editor shows; nothing else moved.
    let reread = Script::load(&path).unwrap();
    assert_eq!(&reread, editor.script());
    let frames = |s: &Script| -> Vec<(u32, u32)> {
        s.statements.iter().map(|st| (st.start, st.end)).collect()
    };
    let mut expected = frames(&before);
    expected[2] = (0, 450);
    expected[3] = (120, 120);
    expected[5] = (95, 230);
    assert_eq!(frames(&reread), expected);
    for (a, b) in before.statements.iter().zip(&reread.statements) {
        assert_eq!(
            (&a.action, &a.spacing, a.line),
            (&b.action, &b.spacing, b.line)
        );
    }
}

/// Sets a file's text and a modification time the watcher cannot miss.
fn touch(path: &Path, text: &str, secs: u64) {
    std::fs::write(path, text).unwrap();
    let f = std::fs::File::options().write(true).open(path).unwrap();
    f.set_modified(SystemTime::UNIX_EPOCH + Duration::from_secs(secs))
        .unwrap();
}

#[test]
fn edits_made_elsewhere_reload_and_broken_ones_are_errors() {
    let path = scratch("reload", SCRIPT);
    let mut editor = TimelineEditor::load(&path, ORIGIN, WIDTH).unwrap();
    let input = Input::default();
    assert!(!editor.update(&input, Vec2::ZERO).unwrap());
    // Closed or open, the file is watched.
    touch(&path, "0, 50 MOVE \"sun\" BY 5, 0\n", 1_000_000);
    assert!(editor.update(&input, Vec2::ZERO).unwrap());
    assert_eq!(editor.script().statements.len(), 1);
    assert_eq!(editor.view().last_frame, 50);
    touch(&path, "0, 50 MOVE \"sun\" BY\n", 2_000_000);
    let err = editor.update(&input, Vec2::ZERO).unwrap_err();
    assert!(matches!(err, TimelineError::Reload(_)));
    assert!(err.to_string().contains("scene.script:1:"), "{err}");
    // The last good script stays.
    assert_eq!(editor.script().statements[0].end, 50);
}

#[test]
fn the_overlay_is_a_screen_segment_shown_while_open() {
    let path = scratch("draw", SCRIPT);
    let mut editor = TimelineEditor::load(&path, ORIGIN, WIDTH).unwrap();
    let mut file = DisplayFile::new();
    editor.draw(&mut file, "timeline").unwrap();
    assert!(file.row("timeline").is_none(), "nothing made while closed");
    editor.toggle(300);
    editor.draw(&mut file, "timeline").unwrap();
    let row = file.row("timeline").unwrap();
    assert!(row.attributes.visible && row.attributes.screen);
    assert_eq!(row.attributes.transform.translation.truncate(), ORIGIN);
    // Picked in the screen layer where the view is; the game asks first.
    let inside = ORIGIN + vec2(200.0, 30.0);
    assert_eq!(file.pick_screen(inside), Some("timeline"));
    assert!(editor.covers(inside));
    assert!(!editor.covers(ORIGIN - vec2(1.0, 1.0)));
    // Drawn again only when something changed.
    let revision = file.revision();
    editor.draw(&mut file, "timeline").unwrap();
    assert_eq!(file.revision(), revision);
    editor.seek(301);
    editor.draw(&mut file, "timeline").unwrap();
    assert_ne!(file.revision(), revision);
    editor.toggle(0);
    editor.draw(&mut file, "timeline").unwrap();
    assert!(!file.row("timeline").unwrap().attributes.visible);
    assert!(!editor.covers(inside));
}

proptest::proptest! {
    /// Any statement of the test script retimed to any frames parses back
    /// as the same script with only those frames changed, and every other
    /// line of the file is untouched.
    #[test]
    fn retiming_changes_only_that_statement(which in 0usize..10, a in 0u32..5000, b in 0u32..5000) {
        let (start, end) = (a.min(b), a.max(b));
        let script = Script::parse("s", SCRIPT).unwrap();
        let st = &script.statements[which];
        let text = zoetrope::anim::retime(SCRIPT, st.line, start, end).unwrap();
        let mut expected = script.clone();
        (expected.statements[which].start, expected.statements[which].end) = (start, end);
        proptest::prop_assert_eq!(Script::parse("s", &text).unwrap(), expected);
        for (i, (old, new)) in SCRIPT.lines().zip(text.lines()).enumerate() {
            if i + 1 != st.line {
                proptest::prop_assert_eq!(old, new);
            } else {
                // Past the numbers, the line reads the same but for the
                // spaces a comment gave or took.
                let tail = |l: &str| l.split_once(char::is_alphabetic).map(|(_, t)| t.split_whitespace().collect::<Vec<_>>().join(" "));
                proptest::prop_assert_eq!(tail(old), tail(new));
            }
        }
    }
}
