//! Property test: a polygon draws exactly where it picks. Random polygons
//! — concave, self-intersecting, with holes — are filled by lyon under
//! the even-odd rule and picked by ray crossing; at every pixel centre
//! not within a hair of an edge, "drawn" and "picked" agree.

mod support;

use std::cell::RefCell;

use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use support::{H, Scene, W};
use zoetrope::glam::{UVec2, Vec2};
use zoetrope::{Color, Primitive};

const SKY: Color = Color::rgb(40, 60, 110);
const INK: Color = Color::rgb(250, 200, 30);

/// Pixel centres closer than this to an edge are left out: there the
/// rasterizer's tie rule and the pick's may disagree by rounding.
const EDGE_MARGIN: f32 = 0.05;

fn ring() -> impl Strategy<Value = Vec<Vec2>> {
    prop::collection::vec((0.0f32..W as f32, 0.0f32..H as f32), 3..10)
        .prop_map(|v| v.into_iter().map(|(x, y)| Vec2::new(x, y)).collect())
}

fn distance_to_segment(p: Vec2, a: Vec2, b: Vec2) -> f32 {
    let ab = b - a;
    let t = ((p - a).dot(ab) / ab.length_squared().max(f32::MIN_POSITIVE)).clamp(0.0, 1.0);
    p.distance(a + ab * t)
}

#[test]
fn random_polygons_draw_where_they_pick() {
    let scene = RefCell::new(Scene::new(SKY));
    let mut runner = TestRunner::new(Config {
        cases: 96,
        ..Config::default()
    });
    let polygon = (ring(), prop::collection::vec(ring(), 0..3));
    runner
        .run(&polygon, |(outline, holes)| {
            let mut s = scene.borrow_mut();
            s.file.delete_all().unwrap();
            let rings: Vec<Vec<Vec2>> = std::iter::once(outline.clone())
                .chain(holes.iter().cloned())
                .collect();
            s.segment(
                "shape",
                vec![Primitive::polygon_with_holes(outline, holes, INK)],
            );
            let img = s.render(UVec2::new(W, H));
            for y in 0..H {
                for x in 0..W {
                    let p = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
                    let near_edge = rings.iter().any(|r| {
                        (0..r.len()).any(|i| {
                            distance_to_segment(p, r[i], r[(i + 1) % r.len()]) < EDGE_MARGIN
                        })
                    });
                    if near_edge {
                        continue;
                    }
                    let drawn = img.get_pixel(x, y).0 == INK.to_array();
                    let picked = s.file.pick(p).is_some();
                    prop_assert_eq!(drawn, picked, "pixel ({}, {})", x, y);
                }
            }
            Ok(())
        })
        .unwrap();
}
