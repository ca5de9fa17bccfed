//! The screen layer, once a frame: what the hero carries, the name of
//! what is under the cursor, speech over the speakers' heads (their 3D
//! heads projected to the screen, kept on it), a line saying what a key
//! did, and the end screen.

use zoetrope::glam::{Vec2, Vec3};
use zoetrope::{Attributes, Color, Primitive};

use super::game::{ENDING_TICKS, Orchard, SCREEN, Story};

/// Layer units a character of the engine's font.
const CHAR: f32 = 8.0;

impl Orchard {
    pub(super) fn draw_hud(&mut self, alpha: f32) {
        let hero = &self.stage.actors[super::game::HERO];
        let carrying = if hero.inventory.is_empty() {
            "Carrying nothing".to_owned()
        } else {
            format!("Carrying: {}", hero.inventory.join(", "))
        };
        let mut hud = Primitive::caption(
            &carrying,
            8.0 + carrying.len() as f32 * CHAR / 2.0,
            8.0,
            CHAR,
            Color::WHITE,
            SCREEN.x,
        )
        .to_vec();
        if let Some(name) = self.hovered {
            let w = name.len() as f32 * CHAR;
            hud.extend(Primitive::caption(
                name,
                SCREEN.x - 8.0 - w / 2.0,
                8.0,
                CHAR,
                Color::rgb(255, 230, 150),
                SCREEN.x,
            ));
        }
        if let Some((line, until)) = &self.toast
            && self.tick < *until
        {
            hud.extend(Primitive::caption(
                line,
                SCREEN.x / 2.0,
                SCREEN.y - 20.0,
                CHAR,
                Color::WHITE,
                SCREEN.x,
            ));
        }
        // Speech over each speaker's head, drawn through the camera this
        // frame draws with.
        let camera = self.orbit.camera(alpha);
        let to_layer = SCREEN / self.window.max(zoetrope::glam::UVec2::ONE).as_vec2();
        let heads = [
            (&self.stage.actors[super::game::HERO], self.hero.head(hero)),
            (
                &self.stage.actors[super::game::FARMER],
                self.farmer.head(&self.stage.actors[super::game::FARMER]),
            ),
        ];
        for (actor, head) in heads {
            let Some((text, _)) = &actor.speech else {
                continue;
            };
            let above = head + Vec3::Y * 0.55;
            let Some(px) = camera.project(above, self.window) else {
                continue;
            };
            let at = (px * to_layer).clamp(Vec2::splat(12.0), SCREEN - Vec2::new(12.0, 40.0));
            let color = if actor.name == "hero" {
                Color::rgb(255, 255, 210)
            } else {
                Color::rgb(210, 255, 210)
            };
            hud.extend(Primitive::caption(text, at.x, at.y, CHAR, color, SCREEN.x));
        }
        self.file.put_with("hud", Attributes::screen_layer(), hud);
        self.draw_ending();
    }

    /// The dusk over the world as the story ends, then the end screen.
    fn draw_ending(&mut self) {
        let Some(elapsed) = self.ending_elapsed() else {
            if self.file.row("ending").is_some() {
                self.file.put_with("ending", Attributes::screen_layer(), []);
            }
            return;
        };
        let t = (elapsed as f32 / ENDING_TICKS as f32).min(1.0);
        let mut words = vec![Primitive::rect(
            Vec2::ZERO,
            SCREEN,
            Color::rgba(10, 10, 30, (t * 200.0) as u8),
        )];
        if self.story == Story::Ended {
            for (line, y, size) in [
                ("THE END", 140.0, 24.0),
                ("Home before dark, with the farmer's thanks.", 184.0, 8.0),
                ("Click to play again", 206.0, 8.0),
            ] {
                let w = line.chars().count() as f32 * size;
                words.push(Primitive::text(
                    line,
                    Vec2::new((SCREEN.x - w) / 2.0, y),
                    size,
                    Color::WHITE,
                ));
            }
        }
        self.file
            .put_with("ending", Attributes::screen_layer(), words);
    }
}
