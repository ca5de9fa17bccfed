//! Tile maps: chunks as segments (an edit rebuilds one), picking a tile
//! by point through the map's transform, errors before allocation, and
//! a map drawn from an indexed sheet whose palette cycles.

mod support;

use support::{H, Scene, W};

use zoetrope::glam::{Affine3A, UVec2, Vec2, Vec3};
use zoetrope::tiles::{MAX_TILES, TileError, TileMap};
use zoetrope::{Color, DisplayFile, ImageId, SegmentError};

fn revisions(file: &DisplayFile, map: &TileMap) -> Vec<u64> {
    map.chunks()
        .iter()
        .map(|&id| {
            file.visible()
                .find(|v| v.id == id)
                .map_or(0, |v| v.revision)
        })
        .collect()
}

#[test]
fn an_edit_rebuilds_one_chunk() {
    let mut file = DisplayFile::new();
    let mut map = TileMap::with_chunk(
        &mut file,
        "map",
        ImageId(0),
        UVec2::new(100, 70),
        Vec2::splat(8.0),
        16,
    )
    .unwrap();
    // 7 x 5 chunks, the last column and row part-filled.
    assert_eq!(map.chunks().len(), 35);
    assert_eq!(file.name(map.chunks()[8]), Some("map/1,1"));
    map.fill(|c| Some(c.x % 3));
    map.sync(&mut file).unwrap();
    assert_eq!(file.primitives(map.chunks()[0]).unwrap().len(), 256);
    assert_eq!(file.primitives(map.chunks()[6]).unwrap().len(), 4 * 16);
    assert_eq!(file.primitives(map.chunks()[34]).unwrap().len(), 4 * 6);
    assert_eq!(file.command_count(), 7000);
    let before = revisions(&file, &map);

    map.set(UVec2::new(40, 20), Some(2)).unwrap();
    map.set(UVec2::new(41, 21), None).unwrap();
    map.sync(&mut file).unwrap();
    let after = revisions(&file, &map);
    let changed: Vec<usize> = (0..35).filter(|&i| before[i] != after[i]).collect();
    assert_eq!(
        changed,
        [7 + 2],
        "cells (40, 20) and (41, 21) are in chunk (2, 1)"
    );
    assert_eq!(file.command_count(), 6999);
    assert_eq!(map.get(UVec2::new(41, 21)), None);
    assert_eq!(map.get(UVec2::new(40, 20)), Some(2));
    // A sync with no edit touches nothing.
    map.sync(&mut file).unwrap();
    assert_eq!(revisions(&file, &map), after);
    // Setting a cell to what it holds is no edit.
    map.set(UVec2::new(0, 0), Some(0)).unwrap();
    map.sync(&mut file).unwrap();
    assert_eq!(revisions(&file, &map), after);
}

#[test]
fn a_tile_is_picked_by_point_through_the_map_transform() {
    let mut file = DisplayFile::new();
    let mut map = TileMap::new(
        &mut file,
        "map",
        ImageId(0),
        UVec2::new(64, 64),
        Vec2::splat(10.0),
    )
    .unwrap();
    map.fill(|_| Some(0));
    map.set(UVec2::new(5, 7), None).unwrap();
    map.sync(&mut file).unwrap();
    let at = |x: f32, y: f32| Vec2::new(x, y);
    assert_eq!(map.cell_at(&file, at(55.0, 75.0)), Some(UVec2::new(5, 7)));
    assert_eq!(map.cell_at(&file, at(639.9, 0.0)), Some(UVec2::new(63, 0)));
    assert_eq!(map.cell_at(&file, at(640.1, 0.0)), None);
    assert_eq!(map.cell_at(&file, at(-0.1, 5.0)), None);
    // The display file picks the chunk; an empty cell is a hole in it.
    assert_eq!(file.pick(at(45.0, 75.0)), Some("map/0,0"));
    assert_eq!(file.pick(at(55.0, 75.0)), None);
    assert_eq!(file.pick(at(335.0, 5.0)), Some("map/1,0"));

    // Move and scale the whole map through its group.
    let t = Affine3A::from_translation(Vec3::new(100.0, 50.0, 0.0))
        * Affine3A::from_scale(Vec3::splat(2.0));
    file.set_transform(map.group(), t).unwrap();
    assert_eq!(
        map.cell_at(&file, at(100.0 + 2.0 * 55.0, 50.0 + 2.0 * 75.0)),
        Some(UVec2::new(5, 7))
    );
    assert_eq!(map.cell_at(&file, at(99.0, 60.0)), None);
    assert_eq!(
        file.pick(at(100.0 + 2.0 * 45.0, 50.0 + 2.0 * 75.0)),
        Some("map/0,0")
    );
    file.delete(map.group()).unwrap();
    assert_eq!(map.cell_at(&file, at(0.0, 0.0)), None);
}

#[test]
fn bad_maps_are_refused_before_allocating() {
    let mut file = DisplayFile::new();
    let sheet = ImageId(0);
    let err = |r: Result<TileMap, TileError>| r.unwrap_err().to_string();
    let huge = TileMap::new(
        &mut file,
        "huge",
        sheet,
        UVec2::new(1 << 20, 1 << 20),
        Vec2::ONE,
    );
    assert!(err(huge).contains(&format!("a map holds 1 to {MAX_TILES}")));
    let empty = TileMap::new(&mut file, "empty", sheet, UVec2::new(0, 5), Vec2::ONE);
    assert!(err(empty).contains("0 x 5 cells"));
    let flat = TileMap::new(
        &mut file,
        "flat",
        sheet,
        UVec2::new(5, 5),
        Vec2::new(1.0, 0.0),
    );
    assert!(err(flat).contains("not positive and finite"));
    let nan = TileMap::new(
        &mut file,
        "nan",
        sheet,
        UVec2::new(5, 5),
        Vec2::new(f32::NAN, 1.0),
    );
    assert!(err(nan).contains("not positive and finite"));
    let none = TileMap::with_chunk(&mut file, "none", sheet, UVec2::new(5, 5), Vec2::ONE, 0);
    assert!(err(none).contains("chunks of 0 tiles"));
    assert!(file.is_empty(), "nothing was added");

    // A chunk name already in use: the map is not made, and nothing of it stays.
    file.put("m/1,0", []);
    let clash = TileMap::with_chunk(&mut file, "m", sheet, UVec2::new(8, 8), Vec2::ONE, 4);
    assert_eq!(
        clash.unwrap_err(),
        TileError::Segment(SegmentError::NameInUse("m/1,0".into()))
    );
    assert_eq!(file.len(), 1);

    let mut map = TileMap::new(&mut file, "ok", sheet, UVec2::new(4, 3), Vec2::ONE).unwrap();
    let outside = map.set(UVec2::new(4, 0), Some(1)).unwrap_err();
    assert_eq!(
        outside.to_string(),
        "tile map \"ok\": cell (4, 0) is outside its 4 x 3 cells"
    );
    assert_eq!(map.get(UVec2::new(9, 9)), None);
}

/// An indexed sheet of four 8x8 cels: grass, sand, and two of water
/// whose blues are palette entries 16..20, which cycle.
fn sheet() -> (Vec<u8>, [Color; 256]) {
    let mut palette = [Color::BLACK; 256];
    palette[1] = Color::rgb(60, 150, 60);
    palette[2] = Color::rgb(40, 110, 40);
    palette[3] = Color::rgb(210, 190, 120);
    for i in 0..4u8 {
        palette[16 + usize::from(i)] = Color::rgb(30 + 30 * i, 80 + 30 * i, 200);
    }
    let mut indices = vec![0u8; 32 * 8];
    for y in 0..8usize {
        for x in 0..32usize {
            let (cel, u) = (x / 8, x % 8);
            indices[y * 32 + x] = match cel {
                0 => 1 + ((u + y) % 3 == 0) as u8,
                1 => 3,
                _ => 16 + ((u + 2 * y + 4 * (cel - 2)) % 4) as u8,
            };
        }
    }
    (indices, palette)
}

#[test]
fn a_map_draws_and_its_water_cycles() {
    let mut s = Scene::new(Color::rgb(0, 0, 0));
    let (indices, palette) = sheet();
    let id = s.renderer.add_palette(&palette).unwrap();
    let image = s
        .renderer
        .add_indexed(&indices, UVec2::new(32, 8), UVec2::splat(8), id)
        .unwrap();
    // 200 x 200 tiles; the camera shows 12 x 8 of them, from (50, 60).
    let mut map = TileMap::with_chunk(
        &mut s.file,
        "map",
        image,
        UVec2::new(200, 200),
        Vec2::splat(8.0),
        8,
    )
    .unwrap();
    map.fill(|c| {
        let d = (c.as_vec2() - Vec2::new(55.0, 63.0)).length();
        Some(if d < 2.5 {
            2 + (c.x % 2)
        } else if d < 3.5 {
            1
        } else {
            0
        })
    });
    map.sync(&mut s.file).unwrap();
    s.camera.center = Vec2::new(50.0 * 8.0 + W as f32 / 2.0, 60.0 * 8.0 + H as f32 / 2.0);
    let first = s.render(UVec2::new(W, H));
    support::check("tiles_pond", &first);
    let stats = s.renderer.render(
        &s.file,
        &s.camera,
        zoetrope::Offscreen::new(&s.gpu, UVec2::new(W, H)).view(),
        UVec2::new(W, H),
    );
    assert!(
        stats.segments <= 9,
        "{} chunk segments drawn of 625",
        stats.segments
    );

    // Cycle the water one step: its pixels change, the grass does not.
    let mut cycled = palette;
    cycled[16..20].rotate_right(1);
    s.renderer.set_palette(id, &cycled);
    let second = s.render(UVec2::new(W, H));
    let (water, grass) = ((5 * 8 + 2, 3 * 8 + 2), (1, 1));
    assert_ne!(
        first.get_pixel(water.0, water.1),
        second.get_pixel(water.0, water.1)
    );
    assert_eq!(
        first.get_pixel(grass.0, grass.1),
        second.get_pixel(grass.0, grass.1)
    );
    assert_eq!(first.get_pixel(grass.0, grass.1).0, palette[1].to_array());
}
