//! A graphical view of a linear-list script (seed 000's "graphical
//! animation languages"): every object a row, every statement a bar from
//! its start to its end frame, labelled with its action, its spacing
//! drawn as a small curve inside; one-frame actions and events (sounds,
//! clips, SHOW/HIDE) as ticks; statements that overlap on one object
//! stacked in lanes; the current frame as a cursor. Drawn as primitives,
//! so it is a segment like anything else.

use glam::Vec2;

use super::script::{Action, Script, Statement};
use crate::primitive::{Color, Primitive};

/// Pixels of the label column at the left.
pub const LABEL_WIDTH: f32 = 96.0;
/// Height of one lane (one bar).
pub const LANE_HEIGHT: f32 = 16.0;
/// Space between rows, and round the whole view.
pub const GAP: f32 = 4.0;
/// Height of the frame ruler at the top.
pub const RULER_HEIGHT: f32 = 14.0;

/// One object's row.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// The object's name, or `camera`, `sound`, `palette NAME`.
    pub name: String,
    /// Top edge, in pixels from the view's top.
    pub top: f32,
    /// Lanes the row needs: the most statements alive on one frame.
    pub lanes: u32,
}

/// One statement's bar.
#[derive(Clone, Debug, PartialEq)]
pub struct Bar {
    /// The statement's index in the script.
    pub statement: usize,
    /// Its row.
    pub row: usize,
    /// Its lane in the row, 0 the top one.
    pub lane: u32,
    /// Top-left corner, in pixels.
    pub pos: Vec2,
    /// Width and height (a tick is [`TICK_WIDTH`] wide).
    pub size: Vec2,
    /// What it says: the action and its amount.
    pub label: String,
    /// A one-frame action or an event: drawn as a tick.
    pub tick: bool,
}

/// Width of an event's tick.
pub const TICK_WIDTH: f32 = 3.0;

/// Where everything of a script's timeline lies.
#[derive(Clone, Debug, PartialEq)]
pub struct Timeline {
    /// The whole view's size in pixels.
    pub size: Vec2,
    /// Rows, in order of each object's first statement.
    pub rows: Vec<Row>,
    /// Bars, in the script's order.
    pub bars: Vec<Bar>,
    /// The last frame shown (the script's end, at least 1).
    pub last_frame: u32,
}

impl Timeline {
    /// Lays out `script` in a view `width` pixels wide, showing frames
    /// up to the script's end.
    pub fn layout(script: &Script, width: f32) -> Timeline {
        Self::layout_until(script, width, script.end())
    }

    /// [`layout`](Self::layout), showing frames up to `last` at least
    /// (so a view keeps its scale while a bar is dragged shorter).
    pub fn layout_until(script: &Script, width: f32, last: u32) -> Timeline {
        let last_frame = script.end().max(last).max(1);
        let mut rows: Vec<Row> = Vec::new();
        // Per row, per lane: the last frame taken.
        let mut lane_ends: Vec<Vec<u32>> = Vec::new();
        let mut placed = Vec::new();
        let mut order: Vec<usize> = (0..script.statements.len()).collect();
        // Lanes fill by start frame (file order for ties), so a row reads
        // left to right.
        order.sort_by_key(|&i| script.statements[i].start);
        for i in order {
            let st = &script.statements[i];
            let name = row_name(&st.action);
            let row = match rows.iter().position(|r| r.name == name) {
                Some(r) => r,
                None => {
                    rows.push(Row {
                        name,
                        top: 0.0,
                        lanes: 1,
                    });
                    lane_ends.push(Vec::new());
                    rows.len() - 1
                }
            };
            let ends = &mut lane_ends[row];
            // The first lane free before this start; statements sharing a
            // frame overlap.
            let lane = match ends.iter().position(|&end| end < st.start) {
                Some(l) => l,
                None => {
                    ends.push(0);
                    ends.len() - 1
                }
            };
            ends[lane] = st.end;
            rows[row].lanes = rows[row].lanes.max(lane as u32 + 1);
            placed.push((i, row, lane as u32));
        }
        // Rows in order of their first statement's start, then stacked.
        let mut top = GAP + RULER_HEIGHT + GAP;
        for r in &mut rows {
            r.top = top;
            top += r.lanes as f32 * LANE_HEIGHT + GAP;
        }
        let scale = scale(width, last_frame);
        let x = |frame: u32| LABEL_WIDTH + frame as f32 * scale;
        let mut bars: Vec<Bar> = placed
            .into_iter()
            .map(|(i, row, lane)| {
                let st = &script.statements[i];
                let tick = st.end == st.start || is_event(&st.action);
                let pos = Vec2::new(x(st.start), rows[row].top + lane as f32 * LANE_HEIGHT + 1.0);
                let w = if tick {
                    TICK_WIDTH
                } else {
                    (x(st.end) - x(st.start)).max(TICK_WIDTH)
                };
                Bar {
                    statement: i,
                    row,
                    lane,
                    pos,
                    size: Vec2::new(w, LANE_HEIGHT - 2.0),
                    label: label(st),
                    tick,
                }
            })
            .collect();
        bars.sort_by_key(|b| b.statement);
        Timeline {
            size: Vec2::new(width, top + GAP),
            rows,
            bars,
            last_frame,
        }
    }

    /// The x of a frame's left edge.
    pub fn frame_x(&self, frame: u32) -> f32 {
        LABEL_WIDTH + frame.min(self.last_frame) as f32 * scale(self.size.x, self.last_frame)
    }

    /// The frame under x (for scrubbing), clamped to the script.
    pub fn frame_at(&self, x: f32) -> u32 {
        let scale = scale(self.size.x, self.last_frame);
        (((x - LABEL_WIDTH) / scale).round().max(0.0) as u32).min(self.last_frame)
    }

    /// The view as primitives, with the cursor at `frame`: a backing,
    /// the frame ruler, row labels, bars with their labels and spacing
    /// curves, event ticks, the cursor.
    pub fn primitives(&self, script: &Script, frame: u32) -> Vec<Primitive> {
        let mut out = vec![Primitive::rect(Vec2::ZERO, self.size, BACKING)];
        // Ruler: a mark every `step` frames, labelled.
        let step = ruler_step(self.last_frame, self.size.x - LABEL_WIDTH);
        let mut f = 0;
        while f <= self.last_frame {
            let x = self.frame_x(f);
            out.push(Primitive::rect(
                Vec2::new(x, GAP + RULER_HEIGHT - 4.0),
                Vec2::new(1.0, 4.0),
                RULE,
            ));
            out.push(Primitive::text(
                f.to_string(),
                Vec2::new(x + 2.0, GAP),
                8.0,
                RULE,
            ));
            f += step;
        }
        for (i, r) in self.rows.iter().enumerate() {
            let h = r.lanes as f32 * LANE_HEIGHT;
            if i % 2 == 1 {
                out.push(Primitive::rect(
                    Vec2::new(0.0, r.top - GAP / 2.0),
                    Vec2::new(self.size.x, h + GAP),
                    STRIPE,
                ));
            }
            out.push(Primitive::text(
                r.name.clone(),
                Vec2::new(GAP, r.top + (h - 8.0) / 2.0),
                8.0,
                TEXT,
            ));
        }
        for b in &self.bars {
            let st = &script.statements[b.statement];
            if b.tick {
                out.push(Primitive::rect(b.pos, b.size, EVENT));
                out.push(Primitive::text(
                    b.label.clone(),
                    b.pos + Vec2::new(TICK_WIDTH + 2.0, 3.0),
                    8.0,
                    EVENT,
                ));
                continue;
            }
            out.push(Primitive::rect(b.pos, b.size, BAR));
            // The spacing: fraction done against frames, bottom to top.
            let n = st.end - st.start;
            let samples = 16.min(n);
            let curve: Vec<Vec2> = (0..=samples)
                .map(|k| {
                    let done = st.spacing.progress(k * n / samples, n);
                    Vec2::new(
                        b.pos.x + b.size.x * k as f32 / samples as f32,
                        b.pos.y + b.size.y - 1.0 - (b.size.y - 2.0) * done,
                    )
                })
                .collect();
            out.push(Primitive::polyline(curve, 1.0, CURVE));
            out.push(Primitive::text(
                b.label.clone(),
                b.pos + Vec2::new(3.0, 3.0),
                8.0,
                TEXT,
            ));
        }
        let x = self.frame_x(frame);
        out.push(Primitive::rect(
            Vec2::new(x - 0.5, GAP),
            Vec2::new(1.0, self.size.y - 2.0 * GAP),
            CURSOR,
        ));
        out
    }
}

const BACKING: Color = Color::rgb(24, 26, 34);
const STRIPE: Color = Color::rgb(32, 35, 46);
const RULE: Color = Color::rgb(120, 126, 140);
const TEXT: Color = Color::rgb(230, 232, 238);
const BAR: Color = Color::rgb(62, 96, 150);
const CURVE: Color = Color::rgb(150, 200, 255);
const EVENT: Color = Color::rgb(240, 190, 70);
const CURSOR: Color = Color::rgb(240, 70, 70);

/// Pixels a frame, in a view `width` wide showing frames 0..=`last`.
fn scale(width: f32, last: u32) -> f32 {
    (width - LABEL_WIDTH - GAP).max(1.0) / last.max(1) as f32
}

/// Frames between ruler marks: a round number, marks at least 40 px apart.
fn ruler_step(last: u32, width: f32) -> u32 {
    let per_px = last as f32 / width.max(1.0);
    [1, 2, 5, 10, 20, 50, 100, 200, 500, 1000, 2000, 5000, 10_000]
        .into_iter()
        .find(|&s| s as f32 / per_px >= 40.0)
        .unwrap_or(last.max(1))
}

fn row_name(a: &Action) -> String {
    match a {
        Action::Zoom { .. } | Action::Pan { .. } | Action::Tilt { .. } => "camera".into(),
        Action::Sound { .. } => "sound".into(),
        Action::Cycle { palette, .. } => format!("palette {palette}"),
        other => other.object().unwrap_or("").to_owned(),
    }
}

/// Actions that happen at their start frame whatever their end.
fn is_event(a: &Action) -> bool {
    matches!(
        a,
        Action::Sound { .. } | Action::Play { .. } | Action::Show { .. } | Action::Hide { .. }
    )
}

fn label(st: &Statement) -> String {
    match &st.action {
        Action::Rotate { degrees, .. } => format!("ROTATE {degrees}"),
        Action::Move { by, .. } => format!("MOVE {}, {}", by.x, by.y),
        Action::Scale { by, .. } if by.x == by.y => format!("SCALE {}", by.x),
        Action::Scale { by, .. } => format!("SCALE {}, {}", by.x, by.y),
        Action::Fade { to, .. } => format!("FADE TO {to}"),
        Action::Show { .. } => "SHOW".into(),
        Action::Hide { .. } => "HIDE".into(),
        Action::Play { clip, .. } => format!("PLAY {clip}"),
        Action::Cycle { low, high, .. } => format!("CYCLE {low}-{high}"),
        Action::Morph { to, .. } => format!("MORPH TO {to}"),
        Action::Zoom { by } => format!("ZOOM {by}"),
        Action::Pan { by } => format!("PAN {}, {}", by.x, by.y),
        Action::Tilt { degrees } => format!("TILT {degrees}"),
        Action::Sound { name } => format!("SOUND {name}"),
    }
}
