//! The timeline view's layout of a known script, in pixels.

use zoetrope::anim::Script;
use zoetrope::anim::timeline::Timeline;
use zoetrope::anim::timeline::{GAP, LABEL_WIDTH, LANE_HEIGHT, RULER_HEIGHT, TICK_WIDTH};
use zoetrope::glam::Vec2;

const SCRIPT: &str = r#"# three statements on one object, two at once, and an event
0, 100 MOVE "a" BY 10, 0
50, 150 EASE ROTATE "a", 3 BY 90
120, 130 MOVE "a" BY 0, 5
200, 200 SOUND "x"
"#;

#[test]
fn bars_rows_and_lanes_of_a_known_script() {
    let script = Script::parse("known.script", SCRIPT).unwrap();
    // 400 pixels for 200 frames: 2 a frame.
    let view = Timeline::layout(&script, LABEL_WIDTH + GAP + 400.0);
    let first_row = GAP + RULER_HEIGHT + GAP;
    let names: Vec<(&str, f32, u32)> = view
        .rows
        .iter()
        .map(|r| (r.name.as_str(), r.top, r.lanes))
        .collect();
    // "a" needs two lanes (frames 50..100 hold two statements).
    assert_eq!(
        names,
        [
            ("a", first_row, 2),
            ("sound", first_row + 2.0 * LANE_HEIGHT + GAP, 1)
        ]
    );
    let bars: Vec<(usize, u32, Vec2, Vec2, &str, bool)> = view
        .bars
        .iter()
        .map(|b| (b.row, b.lane, b.pos, b.size, b.label.as_str(), b.tick))
        .collect();
    let h = LANE_HEIGHT - 2.0;
    let y = |row_top: f32, lane: f32| row_top + lane * LANE_HEIGHT + 1.0;
    assert_eq!(
        bars,
        [
            (
                0,
                0,
                Vec2::new(96.0, y(first_row, 0.0)),
                Vec2::new(200.0, h),
                "MOVE 10, 0",
                false
            ),
            (
                0,
                1,
                Vec2::new(196.0, y(first_row, 1.0)),
                Vec2::new(200.0, h),
                "ROTATE 90",
                false
            ),
            // Starts after the first ended: back in lane 0.
            (
                0,
                0,
                Vec2::new(336.0, y(first_row, 0.0)),
                Vec2::new(20.0, h),
                "MOVE 0, 5",
                false
            ),
            (
                1,
                0,
                Vec2::new(496.0, y(names[1].1, 0.0)),
                Vec2::new(TICK_WIDTH, h),
                "SOUND x",
                true
            ),
        ]
    );
    assert_eq!(view.size.y, names[1].1 + LANE_HEIGHT + GAP + GAP);
    // Scrubbing reads frames back from x, clamped to the script.
    assert_eq!(view.frame_at(view.frame_x(137)), 137);
    assert_eq!(view.frame_at(-50.0), 0);
    assert_eq!(view.frame_at(10_000.0), 200);
}
