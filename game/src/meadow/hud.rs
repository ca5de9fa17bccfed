//! The HUD, once a frame, in the screen layer: the inventory bar, speech
//! over the speakers' heads on a dark backing, a line saying what a key
//! did, and the words of the ending.

use zoetrope::glam::Vec2;
use zoetrope::{Color, Primitive, Sprite};

use super::{ENDING_TICKS, HERO, Meadow, SCREEN, Story};

/// Layer units per character of the engine's 8-unit font.
const CHAR: f32 = 8.0;
const BACKING: Color = Color::rgba(20, 20, 30, 190);

/// `text` centred on `x` at height `y` with a dark box behind it, kept
/// inside the screen.
fn line_with_backing(text: &str, x: f32, y: f32, color: Color) -> [Primitive; 2] {
    Primitive::caption(text, x, y, CHAR, color, SCREEN.x)
}

impl Meadow {
    /// Rebuilds the HUD's segments, `alpha` of the way from the last tick
    /// to the next (speech follows the speakers between ticks).
    pub(super) fn draw_hud(&mut self, alpha: f32) {
        let hero = &self.stage.actors[HERO];
        let mut bar = vec![
            Primitive::rect(Vec2::ZERO, Vec2::new(SCREEN.x, 18.0), BACKING),
            Primitive::text("Inventory:", Vec2::new(6.0, 5.0), CHAR, Color::WHITE),
        ];
        for (i, item) in hero.inventory.iter().enumerate() {
            let (image, size) = match item.as_str() {
                "apple" => (self.art.apple, Vec2::splat(10.0)),
                "key" => (self.art.key, Vec2::new(15.0, 10.0)),
                _ => continue,
            };
            let at = Vec2::new(96.0 + i as f32 * 18.0, 4.0);
            bar.push(Primitive::Sprite(Sprite::new(image, at, size)));
        }
        self.file.put("inventory", bar);

        let mut speech = Vec::new();
        for (i, a) in self.stage.actors.iter().enumerate() {
            if let Some((text, _)) = &a.speech {
                let feet = self.was_at.get(i).map_or(a.pos, |w| w.lerp(a.pos, alpha));
                let head = feet - Vec2::new(0.0, 60.0);
                let at = self.drawn_camera.world_to_layer(head, self.window);
                speech.extend(line_with_backing(
                    text,
                    at.x,
                    at.y,
                    Color::rgb(255, 255, 210),
                ));
            }
        }
        self.file.put("speech", speech);

        let toast = match &self.toast {
            Some((text, until)) if self.tick < *until => {
                line_with_backing(text, SCREEN.x / 2.0, SCREEN.y - 24.0, Color::WHITE).to_vec()
            }
            _ => Vec::new(),
        };
        self.file.put("toast", toast);

        let shown = self.ending_elapsed().unwrap_or(0);
        let mut words = Vec::new();
        if shown > ENDING_TICKS / 2 {
            words.push(Primitive::text(
                "THE END",
                Vec2::new(SCREEN.x / 2.0 - 56.0, 160.0),
                16.0,
                Color::WHITE,
            ));
        }
        if self.story == Story::Ended {
            words.extend(line_with_backing(
                "Click or press a key to play again",
                SCREEN.x / 2.0,
                200.0,
                Color::rgb(255, 255, 210),
            ));
        }
        self.file.put("ending text", words);
    }
}
