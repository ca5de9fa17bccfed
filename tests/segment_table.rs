//! The segment table against the textbook's tables (seed 000) and the GKS
//! rules for misuse.

use zoetrope::FIRST_LOCATION;
use zoetrope::glam::{Affine3A, Vec2, Vec3};
use zoetrope::{Color, DisplayFile, Primitive, RowState, SegmentError};

/// A unit square polygon at (x, y): one display-file command.
fn square(x: f32, y: f32) -> Primitive {
    Primitive::polygon(
        vec![
            Vec2::new(x, y),
            Vec2::new(x + 1.0, y),
            Vec2::new(x + 1.0, y + 1.0),
            Vec2::new(x, y + 1.0),
        ],
        Color::WHITE,
    )
}

fn build(file: &mut DisplayFile, name: &str, size: usize) {
    file.create(name).unwrap();
    for i in 0..size {
        file.append(square(i as f32, 0.0)).unwrap();
    }
    file.close().unwrap();
}

/// (name, start, size, visible, state) for every row.
fn table(file: &DisplayFile) -> Vec<(String, usize, usize, bool, RowState)> {
    file.rows()
        .map(|r| {
            (
                r.name.to_owned(),
                r.start,
                r.size,
                r.attributes.visible,
                r.state,
            )
        })
        .collect()
}

fn row(
    name: &str,
    start: usize,
    size: usize,
    visible: bool,
    state: RowState,
) -> (String, usize, usize, bool, RowState) {
    (name.to_owned(), start, size, visible, state)
}

use RowState::{Closed, Deleted, Open};

/// Table 10.3.1: deleting segment 2 of 1:1/5, 2:6/3, 3:9/5, 4:14/6.
#[test]
fn table_10_3_1_delete() {
    let mut f = DisplayFile::new();
    for (name, size) in [("1", 5), ("2", 3), ("3", 5), ("4", 6)] {
        build(&mut f, name, size);
    }
    assert_eq!(
        table(&f),
        vec![
            row("1", 1, 5, true, Closed),
            row("2", 6, 3, true, Closed),
            row("3", 9, 5, true, Closed),
            row("4", 14, 6, true, Closed),
        ]
    );
    assert_eq!(f.free_index(), 20);

    f.delete("2").unwrap();
    assert_eq!(
        table(&f),
        vec![
            row("1", 1, 5, true, Closed),
            row("2", 6, 0, false, Deleted),
            row("3", 6, 5, true, Closed),
            row("4", 11, 6, true, Closed),
        ]
    );
    assert_eq!(
        f.free_index(),
        17,
        "free index moves back by the deleted size"
    );
    assert_eq!(f.row("4").unwrap().start, 11);
    assert_eq!(f.primitives("3").unwrap().len(), 5);

    // Delete all: every size 0, free index back to the first location.
    f.delete_all().unwrap();
    assert!(f.rows().all(|r| r.size == 0 && r.start == FIRST_LOCATION));
    assert_eq!(f.free_index(), FIRST_LOCATION);
    assert!(f.is_empty());
}

/// Table 10.3.2 (its OCR corrected so the starts add up): segment 2 of
/// 1:1/4, 2:5/10, 3:15/5, 4:20/5 is replaced through temporary segment 5.
#[test]
fn table_10_3_2_replace_by_double_buffering() {
    let mut f = DisplayFile::new();
    for (name, size) in [("1", 4), ("2", 10), ("3", 5), ("4", 5)] {
        build(&mut f, name, size);
    }
    assert_eq!(f.free_index(), 25);

    // Build the replacement invisibly under the temporary name 5.
    f.begin_replace_as("2", "5").unwrap();
    for i in 0..7 {
        f.append(square(100.0 + i as f32, 0.0)).unwrap();
    }
    assert_eq!(
        table(&f),
        vec![
            row("1", 1, 4, true, Closed),
            row("2", 5, 10, true, Closed),
            row("3", 15, 5, true, Closed),
            row("4", 20, 5, true, Closed),
            row("5", 25, 7, false, Open),
        ]
    );
    // While it is built, the picture still shows the old segment 2.
    // (Only segment 2 reaches x = 9; the replacement lies at x >= 100.)
    assert_eq!(f.pick(Vec2::new(9.5, 0.5)), Some("2"));
    assert_eq!(f.pick(Vec2::new(100.5, 0.5)), None);
    assert!(f.visible().all(|s| s.name != "5"));
    let before: Vec<_> = f
        .visible()
        .map(|s| (s.name.to_owned(), s.primitives.len()))
        .collect();
    assert_eq!(before[1], ("2".to_owned(), 10));

    // Closing swaps it in: 2 keeps its name, attributes and place.
    f.close().unwrap();
    assert_eq!(
        table(&f),
        vec![
            row("1", 1, 4, true, Closed),
            row("2", 5, 7, true, Closed),
            row("3", 12, 5, true, Closed),
            row("4", 17, 5, true, Closed),
        ]
    );
    assert_eq!(f.free_index(), 22);
    assert_eq!(f.primitives("2").unwrap()[0], square(100.0, 0.0));
    assert_eq!(f.row("5"), None);
    assert_eq!(f.pick(Vec2::new(9.5, 0.5)), None);
    assert_eq!(f.pick(Vec2::new(100.5, 0.5)), Some("2"));
    assert_eq!(f.delete("5"), Err(SegmentError::Unknown("5".into())));
}

/// Replacement keeps the original's attributes, not the temporary's.
#[test]
fn replacement_takes_the_originals_attributes() {
    let mut f = DisplayFile::new();
    build(&mut f, "bird", 1);
    f.set_priority("bird", 7).unwrap();
    f.set_highlighting("bird", true).unwrap();
    f.begin_replace("bird").unwrap();
    assert_eq!(f.open_segment(), Some("bird~"));
    f.append(square(5.0, 5.0)).unwrap();
    f.close().unwrap();
    let r = f.row("bird").unwrap();
    assert_eq!(
        (
            r.attributes.priority,
            r.attributes.highlighted,
            r.attributes.visible
        ),
        (7, true, true)
    );
    assert_eq!(f.pick(Vec2::new(5.5, 5.5)), Some("bird"));
    assert_eq!(f.pick(Vec2::new(0.5, 0.5)), None);
}

/// Each misuse is a typed error and changes nothing.
#[test]
fn misuse_is_an_error() {
    let mut f = DisplayFile::new();
    assert_eq!(f.append(square(0.0, 0.0)), Err(SegmentError::NoneOpen));
    assert_eq!(f.close(), Err(SegmentError::NoneOpen));
    assert_eq!(f.delete("x"), Err(SegmentError::Unknown("x".into())));
    assert_eq!(f.create(""), Err(SegmentError::EmptyName));
    f.create("a").unwrap();
    f.append(square(0.0, 0.0)).unwrap();
    assert_eq!(
        f.create("b"),
        Err(SegmentError::AlreadyOpen {
            open: "a".into(),
            requested: "b".into()
        })
    );
    assert_eq!(f.delete("a"), Err(SegmentError::DeleteOpen("a".into())));
    assert_eq!(f.delete_all(), Err(SegmentError::DeleteOpen("a".into())));
    assert_eq!(
        f.insert("a", Affine3A::IDENTITY),
        Err(SegmentError::InsertIntoItself("a".into()))
    );
    f.close().unwrap();
    assert_eq!(f.create("a"), Err(SegmentError::NameInUse("a".into())));
    build(&mut f, "b", 0);
    assert_eq!(f.rename("b", "a"), Err(SegmentError::NameInUse("a".into())));
    f.begin_replace("a").unwrap();
    f.close().unwrap_or_else(|e| panic!("{e}"));
    f.begin_replace("b").unwrap();
    assert_eq!(f.delete("b"), Err(SegmentError::BeingReplaced("b".into())));
    f.close().unwrap();
    assert_eq!(
        table(&f),
        vec![row("a", 1, 0, true, Closed), row("b", 1, 0, true, Closed)]
    );
    assert_eq!(
        SegmentError::AlreadyOpen {
            open: "a".into(),
            requested: "b".into()
        }
        .to_string(),
        "segment \"a\" is still open: close it before opening \"b\""
    );
}

/// A zero-size segment moves nothing when deleted, but it is deleted: its
/// name is free for a new segment, as the docs say of any delete.
#[test]
fn deleting_an_empty_segment_frees_its_name() {
    let mut f = DisplayFile::new();
    build(&mut f, "empty", 0);
    build(&mut f, "full", 2);
    f.delete("empty").unwrap();
    assert_eq!(f.row("empty"), None);
    assert_eq!(f.row("full").unwrap().start, 1, "nothing moved");
    build(&mut f, "empty", 1);
    assert_eq!(
        f.row("empty").unwrap().start,
        3,
        "the new one goes at the end"
    );
}

/// GKS: a deleted name can be used again; the new segment goes at the end.
#[test]
fn names_are_reused_after_deletion() {
    let mut f = DisplayFile::new();
    build(&mut f, "bird", 3);
    build(&mut f, "tree", 2);
    f.delete("bird").unwrap();
    build(&mut f, "bird", 1);
    assert_eq!(
        table(&f),
        vec![
            row("bird", 1, 0, false, Deleted),
            row("tree", 1, 2, true, Closed),
            row("bird", 3, 1, true, Closed),
        ]
    );
}

/// Rename keeps the segment's place and attributes.
#[test]
fn rename() {
    let mut f = DisplayFile::new();
    build(&mut f, "a", 2);
    build(&mut f, "b", 1);
    f.set_visibility("a", false).unwrap();
    f.rename("a", "hills").unwrap();
    assert_eq!(
        table(&f),
        vec![
            row("hills", 1, 2, false, Closed),
            row("b", 3, 1, true, Closed)
        ]
    );
    assert_eq!(
        f.set_visibility("a", true),
        Err(SegmentError::Unknown("a".into()))
    );
    f.rename("hills", "hills").unwrap();
}

/// Insert copies another segment's primitives through its transformation
/// and the insert transformation.
#[test]
fn insert_segment_transforms_copies() {
    let mut f = DisplayFile::new();
    build(&mut f, "tile", 1);
    f.set_transform("tile", Affine3A::from_translation(Vec3::new(1.0, 0.0, 0.0)))
        .unwrap();
    f.create("row").unwrap();
    for i in 0..3 {
        f.insert(
            "tile",
            Affine3A::from_translation(Vec3::new(10.0 * i as f32, 0.0, 0.0)),
        )
        .unwrap();
    }
    f.close().unwrap();
    let copies = f.primitives("row").unwrap();
    assert_eq!(copies.len(), 3);
    assert_eq!(copies[2], square(21.0, 0.0));
    assert_eq!(f.row("row").unwrap().start, 2);
}

/// Drawing order: priority first, ties in creation order; hidden segments
/// (and children of hidden parents) are skipped.
#[test]
fn visible_segments_in_priority_order() {
    let mut f = DisplayFile::new();
    for name in ["sky", "hills", "sun", "tree", "bird"] {
        build(&mut f, name, 1);
    }
    f.set_priority("sky", -1).unwrap();
    f.set_priority("bird", 5).unwrap();
    f.set_priority("hills", 1).unwrap();
    f.set_visibility("tree", false).unwrap();
    f.set_parent("sun", Some("tree")).unwrap();
    let order: Vec<&str> = f.visible().map(|s| s.name).collect();
    assert_eq!(order, vec!["sky", "hills", "bird"]);
    f.set_visibility("tree", true).unwrap();
    let order: Vec<&str> = f.visible().map(|s| s.name).collect();
    assert_eq!(order, vec!["sky", "sun", "tree", "hills", "bird"]);
}

/// A child's transform composes after its parent's; deleting the parent
/// leaves the child at the root; cycles are refused.
#[test]
fn parent_transforms_compose() {
    let mut f = DisplayFile::new();
    build(&mut f, "body", 1);
    build(&mut f, "arm", 1);
    build(&mut f, "hand", 1);
    f.set_parent("arm", Some("body")).unwrap();
    f.set_parent("hand", Some("arm")).unwrap();
    f.set_transform(
        "body",
        Affine3A::from_translation(Vec3::new(10.0, 0.0, 0.0)),
    )
    .unwrap();
    f.set_transform("arm", Affine3A::from_scale(Vec3::splat(2.0)))
        .unwrap();
    let hand = f.visible().find(|s| s.name == "hand").unwrap();
    assert_eq!(
        hand.transform.transform_point3(Vec3::new(1.0, 1.0, 0.0)),
        Vec3::new(12.0, 2.0, 0.0)
    );
    assert_eq!(
        f.pick(Vec2::new(11.0, 1.0)),
        Some("hand"),
        "hand (2x, +10) covers 10..12"
    );
    assert_eq!(
        f.set_parent("body", Some("hand")),
        Err(SegmentError::ParentCycle {
            child: "body".into(),
            parent: "hand".into()
        })
    );
    assert_eq!(f.row("hand").unwrap().parent, Some("arm"));
    f.delete("arm").unwrap();
    assert_eq!(f.row("hand").unwrap().parent, None);
    let hand = f.visible().find(|s| s.name == "hand").unwrap();
    assert_eq!(hand.transform, Affine3A::IDENTITY);
}

/// Pick takes the topmost visible, detectable segment.
#[test]
fn pick_topmost_detectable() {
    let mut f = DisplayFile::new();
    build(&mut f, "low", 1);
    build(&mut f, "high", 1);
    let p = Vec2::new(0.5, 0.5);
    assert_eq!(
        f.pick(p),
        Some("high"),
        "later creation is on top at equal priority"
    );
    f.set_priority("low", 1).unwrap();
    assert_eq!(f.pick(p), Some("low"));
    f.set_detectability("low", false).unwrap();
    assert_eq!(f.pick(p), Some("high"));
    f.set_visibility("high", false).unwrap();
    assert_eq!(f.pick(p), None);
    assert_eq!(f.pick(Vec2::new(5.0, 5.0)), None);
}

/// Deleted rows are purged once they outnumber live rows, keeping starts right.
#[test]
fn deleted_rows_are_purged() {
    let mut f = DisplayFile::new();
    build(&mut f, "keep", 2);
    for i in 0..200 {
        let name = format!("p{i}");
        build(&mut f, &name, 1);
        f.delete(&name).unwrap();
    }
    build(&mut f, "last", 3);
    assert!(f.rows().count() < 70, "{} rows", f.rows().count());
    assert_eq!(f.row("last").unwrap().start, 3);
    assert_eq!(f.free_index(), 6);
}

/// `replace_with` creates a segment the first time and double-buffers it
/// afterwards: same row, same attributes, new primitives, no temporary left.
#[test]
fn replace_with_creates_then_replaces() {
    let mut file = DisplayFile::new();
    file.replace_with(
        "sprites",
        [Primitive::polygon(
            vec![Vec2::ZERO, Vec2::X, Vec2::Y],
            Color::WHITE,
        )],
    )
    .unwrap();
    file.set_priority("sprites", 7).unwrap();
    let square = Primitive::rect(Vec2::ZERO, Vec2::ONE, Color::BLACK);
    file.replace_with("sprites", [square.clone(), square.clone()])
        .unwrap();
    assert_eq!(file.len(), 1);
    assert_eq!(
        file.primitives("sprites").unwrap(),
        [square.clone(), square]
    );
    let row = file.row("sprites").unwrap();
    assert_eq!((row.start, row.size, row.attributes.priority), (1, 2, 7));
    assert!(file.row("sprites~").is_none());
    file.create("open").unwrap();
    assert!(
        file.replace_with("sprites", []).is_err(),
        "a segment is open"
    );
}
