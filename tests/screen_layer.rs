//! The screen layer and the shape constructors, rendered: a HUD that
//! stays put and whole-pixel scaled while the camera zooms and tilts, over
//! a world of circles, ellipses, polygons, rounded rectangles and arcs.

mod support;

use std::f32::consts::{FRAC_PI_2, TAU};

use support::{H, Scene, W};
use zoetrope::glam::{UVec2, Vec2};
use zoetrope::{Color, Primitive, Text};

const GRASS: Color = Color::rgb(60, 120, 60);
const BAR: Color = Color::rgb(20, 20, 30);

/// Every shape in the world, and a HUD bar with a word in the layer.
fn scene() -> Scene {
    let mut s = Scene::new(GRASS);
    s.segment(
        "shapes",
        vec![
            Primitive::circle(Vec2::new(14.0, 30.0), 10.0, Color::rgb(250, 214, 80)),
            Primitive::ellipse(
                Vec2::new(40.0, 30.0),
                Vec2::new(12.0, 6.0),
                Color::rgb(200, 60, 60),
            ),
            Primitive::regular_polygon(
                Vec2::new(66.0, 30.0),
                10.0,
                6,
                0.0,
                Color::rgb(60, 80, 220),
            ),
            Primitive::rounded_rect(
                Vec2::new(6.0, 46.0),
                Vec2::new(40.0, 14.0),
                5.0,
                Color::rgb(230, 230, 230),
            ),
            Primitive::arc(
                Vec2::new(76.0, 52.0),
                8.0,
                -FRAC_PI_2,
                0.75 * TAU,
                3.0,
                Color::rgb(240, 140, 20),
            ),
        ],
    );
    s.segment(
        "hud",
        vec![
            Primitive::rect(Vec2::ZERO, Vec2::new(W as f32, 12.0), BAR),
            Primitive::Text(Text::new("HUD", Vec2::new(2.0, 2.0), 8.0, Color::WHITE)),
        ],
    );
    s.file.set_screen("hud", true).unwrap();
    // A low priority does not put the layer under the world.
    s.file.set_priority("hud", -100).unwrap();
    s
}

/// At 2x the layer is the viewport: the bar is the top 24 rows whatever
/// the camera does, and the world under it moves.
#[test]
fn the_layer_ignores_the_camera() {
    let mut s = scene();
    let size = UVec2::new(2 * W, 2 * H);
    let still = s.render(size);
    support::check("shapes", &still);
    s.camera.zoom = 2.5;
    s.camera.tilt = 0.2;
    s.camera.center = Vec2::new(20.0, 40.0);
    let moved = s.render(size);
    support::check("screen_layer_zoomed", &moved);
    let bar = [BAR.r, BAR.g, BAR.b, 255];
    for y in [0, 12, 23] {
        for x in [0, 100, 191] {
            // The text's own pixels are white; avoid them.
            if x < 60 && (4..20).contains(&y) {
                continue;
            }
            assert_eq!(still.get_pixel(x, y).0, bar, "still ({x}, {y})");
            assert_eq!(moved.get_pixel(x, y).0, bar, "zoomed ({x}, {y})");
        }
    }
    assert_ne!(
        still.get_pixel(28, 60).0,
        moved.get_pixel(28, 60).0,
        "the world moved"
    );
    // Picking: the layer by layer points, the world by world points.
    assert_eq!(s.file.pick_screen(Vec2::new(50.0, 5.0)), Some("hud"));
    assert_eq!(s.file.pick(Vec2::new(50.0, 5.0)), None);
    assert_eq!(s.file.pick(Vec2::new(14.0, 30.0)), Some("shapes"));
}

/// At 2.5x the world fills the window but the layer is drawn at 2x, on
/// whole pixels, centred: the text is the same pixels as at 2x, moved.
#[test]
fn the_layer_scales_by_whole_numbers() {
    let mut s = scene();
    let sharp = s.render(UVec2::new(2 * W, 2 * H));
    let size = UVec2::new(W * 5 / 2, H * 5 / 2);
    let wide = s.render(size);
    support::check("screen_layer_2_5x", &wide);
    let layer = s.camera.screen_layer(size);
    assert_eq!(layer.scale, 2.0);
    let (ox, oy) = (layer.origin.x as u32, layer.origin.y as u32);
    assert_eq!((ox, oy), (24, 16));
    // The word: every pixel of the 2x bar's text area, shifted.
    for y in 0..24 {
        for x in 0..60 {
            assert_eq!(
                sharp.get_pixel(x, y).0,
                wide.get_pixel(x + ox, y + oy).0,
                "({x}, {y})"
            );
        }
    }
}
