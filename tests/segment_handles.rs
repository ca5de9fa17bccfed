//! Segment handles: the same segment through rename and replace, refused
//! after delete (never another segment), and every per-frame operation
//! by handle doing what it does by name.

use zoetrope::glam::{Affine3A, Vec2, Vec3};
use zoetrope::{Color, DisplayFile, Primitive, SegmentError};

fn square(x: f32) -> Primitive {
    Primitive::polygon(
        vec![
            Vec2::new(x, 0.0),
            Vec2::new(x + 4.0, 0.0),
            Vec2::new(x + 4.0, 4.0),
            Vec2::new(x, 4.0),
        ],
        Color::WHITE,
    )
}

#[test]
fn a_handle_survives_rename_and_replace() {
    let mut file = DisplayFile::new();
    let id = file.create("a").unwrap();
    file.append(square(0.0)).unwrap();
    file.close().unwrap();
    assert_eq!(file.id("a"), Some(id));

    file.rename(id, "b").unwrap();
    assert_eq!(file.name(id), Some("b"));
    assert_eq!(file.id("b"), Some(id));
    assert_eq!(file.id("a"), None);

    // Double-buffered replace: the new version takes the old one's handle.
    file.begin_replace(id).unwrap();
    file.append(square(10.0)).unwrap();
    assert_eq!(file.pick(Vec2::new(11.0, 1.0)), None);
    file.close().unwrap();
    assert_eq!(file.pick(Vec2::new(11.0, 1.0)), Some("b"));
    assert_eq!(file.id("b"), Some(id));

    assert_eq!(file.replace_with(id, [square(20.0)]), Ok(id));
    assert_eq!(file.pick(Vec2::new(21.0, 1.0)), Some("b"));
    assert_eq!(file.put("b", [square(30.0)]), Some(id));
    assert_eq!(file.primitives(id).unwrap().len(), 1);
    assert_eq!(file.len(), 1);
}

#[test]
fn a_stale_handle_is_refused_and_never_names_another_segment() {
    let mut file = DisplayFile::new();
    let old = file.create("a").unwrap();
    file.close().unwrap();
    file.delete(old).unwrap();
    // The slot is free: the next segment takes it, with a new generation.
    let new = file.create("a").unwrap();
    file.append(square(0.0)).unwrap();
    file.close().unwrap();
    assert_ne!(old, new);

    let stale = Err(SegmentError::Stale(old));
    assert_eq!(file.set_transform(old, Affine3A::IDENTITY), stale);
    assert_eq!(file.set_visibility(old, false), stale);
    assert_eq!(file.set_tint(old, Color::BLACK), stale);
    assert_eq!(file.set_highlighting(old, true), stale);
    assert_eq!(file.set_priority(old, 3), stale);
    assert_eq!(file.delete(old), stale);
    assert_eq!(file.begin_replace(old), stale);
    assert_eq!(file.rename(old, "c"), stale);
    assert_eq!(
        file.replace_with(old, [square(5.0)]),
        Err(SegmentError::Stale(old))
    );
    assert_eq!(file.set_parent(new, Some(old)), stale);
    assert_eq!(file.name(old), None);
    assert!(file.row(old).is_none());
    assert!(!file.contains(old));
    assert!(file.contains(new));

    // Nothing happened to the segment now in the slot.
    let row = file.row(new).unwrap();
    assert!(row.attributes.visible);
    assert_eq!(row.attributes.tint, Color::WHITE);
    assert_eq!(row.attributes.priority, 0);
    assert_eq!(file.pick(Vec2::new(1.0, 1.0)), Some("a"));
    let message = SegmentError::Stale(old).to_string();
    assert!(message.contains("was deleted"), "{message}");
}

#[test]
fn operations_by_handle_equal_operations_by_name() {
    let build = || {
        let mut file = DisplayFile::new();
        for (i, name) in ["p", "q", "r"].into_iter().enumerate() {
            file.put(name, [square(i as f32 * 5.0)]);
        }
        file
    };
    let (mut by_name, mut by_id) = (build(), build());
    let t = Affine3A::from_translation(Vec3::new(2.0, 3.0, 0.0));
    by_name.set_transform("q", t).unwrap();
    by_name.set_tint("p", Color::rgb(10, 20, 30)).unwrap();
    by_name.set_highlighting("r", true).unwrap();
    by_name.set_priority("p", 5).unwrap();
    by_name.set_visibility("r", false).unwrap();
    by_name.set_parent("r", Some("q")).unwrap();
    let [p, q, r] = ["p", "q", "r"].map(|n| by_id.id(n).unwrap());
    by_id.set_transform(q, t).unwrap();
    by_id.set_tint(p, Color::rgb(10, 20, 30)).unwrap();
    by_id.set_highlighting(r, true).unwrap();
    by_id.set_priority(p, 5).unwrap();
    by_id.set_visibility(r, false).unwrap();
    by_id.set_parent(r, Some(q)).unwrap();
    let rows = |f: &DisplayFile| {
        f.rows()
            .map(|r| format!("{} {:?} {:?}", r.name, r.attributes, r.parent))
            .collect::<Vec<_>>()
    };
    assert_eq!(rows(&by_name), rows(&by_id));
    assert_eq!(by_id.row(r).unwrap().parent, Some("q"));
    by_id.detach(r).unwrap();
    assert_eq!(by_id.row(r).unwrap().parent, None);
    // A view's id is the handle.
    let ids: Vec<_> = by_id.visible().map(|v| v.id).collect();
    assert_eq!(ids, [q, p]);
}

#[test]
fn a_clone_keeps_the_handles() {
    let mut file = DisplayFile::new();
    let id = file.create("a").unwrap();
    file.close().unwrap();
    let mut copy = file.clone();
    copy.set_visibility(id, false).unwrap();
    assert!(!copy.row(id).unwrap().attributes.visible);
    assert!(file.row(id).unwrap().attributes.visible);
}

/// A model's node handles pose it as its names do, and go stale with it.
#[test]
fn a_model_is_posed_by_its_node_handles() {
    use zoetrope::model::{Model, ModelMeshes, Pose};
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/models/SimpleSkin.gltf");
    let model = Model::load(path).unwrap();
    let meshes = ModelMeshes::default();
    let (mut by_name, mut by_id) = (DisplayFile::new(), DisplayFile::new());
    meshes.place(&model, &mut by_name, "skin").unwrap();
    meshes.place(&model, &mut by_id, "skin").unwrap();
    let ids = ModelMeshes::node_ids(&model, &by_id, "skin");
    assert_eq!(ids.len(), model.nodes.len());
    for (node, id) in model.nodes.iter().zip(&ids) {
        assert_eq!(
            by_id.name(id.unwrap()),
            Some(format!("skin/{}", node.name).as_str())
        );
    }
    let mut pose = Pose::rest(&model);
    model.animations[0].sample(0.75, &mut pose);
    let root = Affine3A::from_translation(Vec3::new(1.0, 2.0, 0.0));
    pose.apply(&model, &mut by_name, "skin", root).unwrap();
    pose.apply_ids(&model, &mut by_id, &ids, root).unwrap();
    let rows = |f: &DisplayFile| {
        f.rows()
            .map(|r| format!("{} {:?}", r.name, r.attributes.transform))
            .collect::<Vec<_>>()
    };
    assert_eq!(rows(&by_name), rows(&by_id));
    assert_ne!(
        rows(&by_id),
        {
            let mut rest = DisplayFile::new();
            meshes.place(&model, &mut rest, "skin").unwrap();
            rows(&rest)
        },
        "the pose moved something"
    );

    let gone = ids[ids.len() - 1].unwrap();
    by_id.delete(gone).unwrap();
    assert_eq!(
        pose.apply_ids(&model, &mut by_id, &ids, root),
        Err(SegmentError::Stale(gone))
    );
}
