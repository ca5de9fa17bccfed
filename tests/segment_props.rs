//! Property tests: random sequences of segment operations keep the table's
//! invariants, failed operations change nothing, and what the spatial
//! index answers (pick, pick_screen, query_rect) agrees with a
//! brute-force search after every operation.

use std::collections::HashMap;

use proptest::prelude::*;
use zoetrope::FIRST_LOCATION;
use zoetrope::glam::{Affine3A, Vec2, Vec3};
use zoetrope::{Color, DisplayFile, Primitive, Rect, RowState};

const NAMES: [&str; 6] = ["a", "b", "c", "d", "e", "f"];

#[derive(Clone, Debug)]
enum Op {
    Create(usize),
    Append(i8, i8, u8, u8),
    Close,
    Delete(usize),
    DeleteAll,
    Rename(usize, usize),
    Replace(usize),
    /// A rect of this size in place of the segment's primitives, in one
    /// call.
    ReplaceWith(usize, u8),
    Visibility(usize, bool),
    Priority(usize, i8),
    Detectable(usize, bool),
    Move(usize, i8, i8),
    Parent(usize, Option<usize>),
    Insert(usize, i8),
    Screen(usize, bool),
    /// Quarter turns and a scale, about the origin.
    Turn(usize, u8, u8),
}

fn op() -> impl Strategy<Value = Op> {
    let n = 0..NAMES.len();
    prop_oneof![
        3 => n.clone().prop_map(Op::Create),
        6 => (0i8..16, 0i8..16, 1u8..6, 1u8..6).prop_map(|(x, y, w, h)| Op::Append(x, y, w, h)),
        4 => Just(Op::Close),
        2 => n.clone().prop_map(Op::Delete),
        1 => Just(Op::DeleteAll),
        1 => (n.clone(), n.clone()).prop_map(|(a, b)| Op::Rename(a, b)),
        2 => n.clone().prop_map(Op::Replace),
        2 => (n.clone(), 1u8..9).prop_map(|(a, w)| Op::ReplaceWith(a, w)),
        2 => (n.clone(), any::<bool>()).prop_map(|(a, v)| Op::Visibility(a, v)),
        2 => (n.clone(), -2i8..3).prop_map(|(a, p)| Op::Priority(a, p)),
        1 => (n.clone(), any::<bool>()).prop_map(|(a, v)| Op::Detectable(a, v)),
        2 => (n.clone(), -4i8..5, -4i8..5).prop_map(|(a, x, y)| Op::Move(a, x, y)),
        1 => (n.clone(), proptest::option::of(n.clone())).prop_map(|(a, p)| Op::Parent(a, p)),
        1 => (n.clone(), -3i8..4).prop_map(|(a, dx)| Op::Insert(a, dx)),
        1 => (n.clone(), any::<bool>()).prop_map(|(a, v)| Op::Screen(a, v)),
        2 => (n, 0u8..4, 1u8..3).prop_map(|(a, q, s)| Op::Turn(a, q, s)),
    ]
}

fn rect(x: i8, y: i8, w: u8, h: u8) -> Primitive {
    let (x, y, w, h) = (x as f32, y as f32, w as f32, h as f32);
    Primitive::rect(Vec2::new(x, y), Vec2::new(w, h), Color::WHITE)
}

fn translate(x: f32, y: f32) -> Affine3A {
    Affine3A::from_translation(Vec3::new(x, y, 0.0))
}

fn apply(f: &mut DisplayFile, op: &Op) -> bool {
    let r = match *op {
        Op::Create(a) => f.create(NAMES[a]).map(drop),
        Op::Append(x, y, w, h) => f.append(rect(x, y, w, h)),
        Op::Close => f.close(),
        Op::Delete(a) => f.delete(NAMES[a]),
        Op::DeleteAll => f.delete_all(),
        Op::Rename(a, b) => f.rename(NAMES[a], NAMES[b]),
        Op::Replace(a) => f.begin_replace(NAMES[a]),
        Op::ReplaceWith(a, w) => f.replace_with(NAMES[a], [rect(1, 2, w, 3)]).map(drop),
        Op::Visibility(a, v) => f.set_visibility(NAMES[a], v),
        Op::Priority(a, p) => f.set_priority(NAMES[a], p.into()),
        Op::Detectable(a, v) => f.set_detectability(NAMES[a], v),
        Op::Move(a, x, y) => f.set_transform(NAMES[a], translate(x.into(), y.into())),
        Op::Parent(a, p) => f.set_parent(NAMES[a], p.map(|p| NAMES[p])),
        Op::Insert(a, dx) => f.insert(NAMES[a], translate(dx.into(), 0.0)),
        Op::Screen(a, v) => f.set_screen(NAMES[a], v),
        Op::Turn(a, q, s) => f.set_transform(
            NAMES[a],
            Affine3A::from_translation(Vec3::new(6.0, 6.0, 0.0))
                * Affine3A::from_scale(Vec3::splat(s.into()))
                * Affine3A::from_rotation_z(f32::from(q) * std::f32::consts::FRAC_PI_2),
        ),
    };
    r.is_ok()
}

type Snapshot = Vec<String>;

fn snapshot(f: &DisplayFile) -> Snapshot {
    f.rows().map(|r| format!("{r:?}")).collect()
}

/// What pick must return, found without the display file's own ordering
/// or bounds: sort every live row by (priority, table position), walk the
/// parent chain by name for visibility and transform, test every primitive.
fn brute_force_pick(f: &DisplayFile, p: Vec2) -> Option<String> {
    brute_force_pick_in(f, false, p)
}

/// The visible segments of one layer in drawing order, each with its
/// composed transform, found without the display file's own ordering:
/// rows sorted by (priority, table position), the parent chain walked by
/// name for visibility and transform.
fn brute_force_visible(f: &DisplayFile, layer: bool) -> Vec<(String, Affine3A)> {
    let rows: Vec<_> = f.rows().filter(|r| r.state != RowState::Deleted).collect();
    let by_name: HashMap<&str, _> = rows.iter().map(|r| (r.name, *r)).collect();
    let mut order: Vec<(bool, i32, usize, &str)> = rows
        .iter()
        .enumerate()
        .map(|(i, r)| (r.attributes.screen, r.attributes.priority, i, r.name))
        .collect();
    order.sort();
    order
        .into_iter()
        .filter_map(|(screen, _, _, name)| {
            let mut transform = by_name[name].attributes.transform;
            let mut cursor = Some(by_name[name]);
            while let Some(r) = cursor {
                if !r.attributes.visible {
                    return None;
                }
                cursor = r.parent.map(|n| by_name[n]);
                if let Some(parent) = cursor {
                    transform = parent.attributes.transform * transform;
                }
            }
            (screen == layer).then(|| (name.to_owned(), transform))
        })
        .collect()
}

/// query_rect by brute force: every visible world segment whose
/// primitives' bounds together, transformed, meet `r`.
fn brute_force_query(f: &DisplayFile, r: Rect) -> Vec<String> {
    brute_force_visible(f, false)
        .into_iter()
        .filter(|(name, t)| {
            let t = zoetrope::glam::Affine2::from_mat2_translation(
                zoetrope::glam::Mat2::from_cols(
                    t.matrix3.x_axis.truncate(),
                    t.matrix3.y_axis.truncate(),
                ),
                t.translation.truncate(),
            );
            let bounds = f
                .primitives(name.as_str())
                .unwrap()
                .iter()
                .filter_map(|p| p.bounds())
                .reduce(Rect::union);
            bounds.is_some_and(|b| {
                let b = b.transformed(&t);
                b.min.cmple(r.max).all() && b.max.cmpge(r.min).all()
            })
        })
        .map(|(name, _)| name)
        .collect()
}

fn brute_force_pick_in(f: &DisplayFile, screen: bool, p: Vec2) -> Option<String> {
    brute_force_visible(f, screen)
        .into_iter()
        .rev()
        .find(|(name, transform)| {
            let local = transform
                .inverse()
                .transform_point3(p.extend(0.0))
                .truncate();
            f.row(name.as_str()).unwrap().attributes.detectable
                && f.primitives(name.as_str())
                    .unwrap()
                    .iter()
                    .any(|prim| prim.contains(local))
        })
        .map(|(name, _)| name)
}

fn check_invariants(f: &DisplayFile) {
    let rows: Vec<_> = f.rows().collect();
    let mut expected_start = FIRST_LOCATION;
    for r in &rows {
        assert_eq!(
            r.start, expected_start,
            "starts are the running sum of earlier sizes"
        );
        if r.state == RowState::Deleted {
            assert_eq!(r.size, 0, "a deleted row has no commands");
        } else {
            assert_eq!(r.size, f.primitives(r.name).unwrap().len());
        }
        expected_start += r.size;
        if r.state != RowState::Deleted {
            assert_eq!(f.row(r.name).unwrap(), *r, "row() agrees with rows()");
        }
    }
    assert_eq!(
        expected_start,
        f.free_index(),
        "sizes sum to the free index"
    );
    assert_eq!(f.command_count() + FIRST_LOCATION, f.free_index());
    let open: Vec<_> = rows.iter().filter(|r| r.state == RowState::Open).collect();
    assert!(open.len() <= 1, "at most one segment open");
    if let Some(o) = open.first() {
        assert_eq!(
            rows.last().unwrap().name,
            o.name,
            "the open segment is the last row"
        );
    }
    // Drawing order is (priority, table position).
    let position: HashMap<&str, usize> = rows
        .iter()
        .enumerate()
        .filter(|(_, r)| r.state != RowState::Deleted)
        .map(|(i, r)| (r.name, i))
        .collect();
    let keys: Vec<(bool, i32, usize)> = f
        .visible()
        .map(|s| (s.screen, s.priority, position[s.name]))
        .collect();
    assert!(
        keys.windows(2).all(|w| w[0] < w[1]),
        "visible() in drawing order: {keys:?}"
    );
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    /// Invariants hold after every operation of a random sequence.
    #[test]
    fn operations_keep_invariants(ops in proptest::collection::vec(op(), 1..80)) {
        let mut f = DisplayFile::new();
        for op in &ops {
            let before = snapshot(&f);
            if !apply(&mut f, op) {
                prop_assert_eq!(&before, &snapshot(&f), "failed {:?} changed the table", op);
            }
            check_invariants(&f);
        }
    }

    /// pick() agrees with brute force at random points.
    #[test]
    fn pick_matches_brute_force(
        ops in proptest::collection::vec(op(), 1..60),
        points in proptest::collection::vec((-6i8..24, -6i8..24), 20),
    ) {
        let mut f = DisplayFile::new();
        for op in &ops {
            apply(&mut f, op);
        }
        for (x, y) in points {
            // Half-unit offsets keep points off the integer edges.
            let p = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
            prop_assert_eq!(f.pick(p).map(str::to_owned), brute_force_pick(&f, p), "at {:?}", p);
        }
    }

    /// The index answers as brute force does after every operation of a
    /// random sequence (moves, turns, scales, re-parenting, replacing,
    /// hiding, layers, deleting), at random points and rectangles.
    #[test]
    fn index_matches_brute_force_throughout(
        ops in proptest::collection::vec(op(), 1..60),
        points in proptest::collection::vec((-8i8..30, -8i8..30), 6),
        rects in proptest::collection::vec((-8i8..30, -8i8..30, 0u8..12, 0u8..12), 3),
    ) {
        let mut f = DisplayFile::new();
        for op in &ops {
            apply(&mut f, op);
            for &(x, y) in &points {
                let p = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
                prop_assert_eq!(f.pick(p).map(str::to_owned), brute_force_pick(&f, p), "pick at {:?} after {:?}", p, op);
                prop_assert_eq!(
                    f.pick_screen(p).map(str::to_owned),
                    brute_force_pick_in(&f, true, p),
                    "pick_screen at {:?} after {:?}", p, op
                );
            }
            for &(x, y, w, h) in &rects {
                let min = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
                let r = Rect { min, max: min + Vec2::new(w.into(), h.into()) };
                let found: Vec<String> = f.query_rect(r).iter().map(|&id| f.name(id).unwrap().to_owned()).collect();
                prop_assert_eq!(found, brute_force_query(&f, r), "query_rect {:?} after {:?}", r, op);
            }
        }
    }
}
