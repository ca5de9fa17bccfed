//! The world: the scene's segments, the actors once a tick and the bird
//! once a frame.

use zoetrope::anim::ClipPlayer;
use zoetrope::glam::{Affine3A, Vec2, Vec3};
use zoetrope::{Attributes, Color, DisplayFile, Primitive, Sprite};
use zoetrope::{Light, LightKind};

use super::{FARMER, HERO, Meadow, MeadowError, err};

/// Where the sun is drawn before the script moves it, and its size.
pub(super) const SUN_CENTRE: Vec2 = Vec2::new(520.0, 150.0);
const SUN_RADIUS: f32 = 26.0;

impl Meadow {
    pub(super) fn build_scene(&mut self) -> Result<(), MeadowError> {
        let f = &mut self.file;
        let seg = |f: &mut DisplayFile,
                   name: &str,
                   prio: i32,
                   prims: Vec<Primitive>|
         -> Result<(), MeadowError> {
            f.replace_with(name, prims).map_err(err)?;
            f.set_priority(name, prio).map_err(err)
        };
        let a = &self.art;
        seg(
            f,
            "sky",
            0,
            vec![Primitive::Sprite(Sprite::new(
                a.sky,
                Vec2::ZERO,
                Vec2::new(640.0, 240.0),
            ))],
        )?;
        // A 20-sided sun: round enough, and the seed's own.
        let sun =
            Primitive::regular_polygon(SUN_CENTRE, SUN_RADIUS, 20, 0.0, Color::rgb(250, 214, 80));
        seg(f, "sun", 1, vec![sun])?;
        seg(
            f,
            "hills",
            2,
            vec![Primitive::polygon(
                vec![
                    Vec2::new(-20.0, 230.0),
                    Vec2::new(90.0, 150.0),
                    Vec2::new(230.0, 205.0),
                    Vec2::new(380.0, 135.0),
                    Vec2::new(520.0, 190.0),
                    Vec2::new(660.0, 160.0),
                    Vec2::new(660.0, 240.0),
                    Vec2::new(-20.0, 240.0),
                ],
                Color::rgb(80, 140, 70),
            )],
        )?;
        seg(
            f,
            "meadow",
            3,
            vec![Primitive::rect(
                Vec2::new(0.0, 220.0),
                Vec2::new(640.0, 140.0),
                Color::rgb(110, 180, 80),
            )],
        )?;
        seg(
            f,
            "river",
            4,
            vec![Primitive::Sprite(Sprite::new(
                a.river,
                Vec2::new(0.0, 320.0),
                Vec2::new(640.0, 40.0),
            ))],
        )?;
        seg(
            f,
            "tree",
            5,
            vec![
                Primitive::rect(
                    Vec2::new(146.0, 180.0),
                    Vec2::new(12.0, 60.0),
                    Color::rgb(110, 70, 30),
                ),
                Primitive::polygon(
                    vec![
                        Vec2::new(112.0, 190.0),
                        Vec2::new(192.0, 190.0),
                        Vec2::new(152.0, 110.0),
                    ],
                    Color::rgb(40, 120, 50),
                ),
            ],
        )?;
        let post = |x: f32| {
            Primitive::rect(
                Vec2::new(x, 236.0),
                Vec2::new(5.0, 76.0),
                Color::rgb(120, 90, 60),
            )
        };
        seg(
            f,
            "fence",
            5,
            vec![
                post(540.0),
                post(578.0),
                Primitive::rect(
                    Vec2::new(540.0, 236.0),
                    Vec2::new(43.0, 4.0),
                    Color::rgb(120, 90, 60),
                ),
            ],
        )?;
        let plank = |y: f32| {
            Primitive::rect(
                Vec2::new(545.0, y),
                Vec2::new(33.0, 5.0),
                Color::rgb(160, 120, 70),
            )
        };
        seg(
            f,
            "gate",
            6,
            vec![plank(252.0), plank(268.0), plank(284.0), plank(300.0)],
        )?;
        seg(
            f,
            "apple",
            7,
            // About the item's place: the stage puts it where it lies.
            vec![Primitive::Sprite(Sprite::new(
                a.apple,
                Vec2::splat(-4.0),
                Vec2::splat(8.0),
            ))],
        )?;
        // Rebuilt every tick (actors) or frame (the rest); empty until then.
        for name in ["hero", "farmer", "bird", "ending"] {
            f.replace_with(name, []).map_err(err)?;
        }
        // Moved once a tick, drawn smoothly between ticks.
        for name in ["hero", "farmer", "hills"] {
            f.set_interpolated(name, true).map_err(err)?;
        }
        for (name, p) in [("ending", 1002), ("bird", 2)] {
            f.set_priority(name, p).map_err(err)?;
        }
        // The HUD: in the screen layer, crisp and in place whatever the
        // camera does.
        for (name, p) in [
            ("inventory", 0),
            ("speech", 1),
            ("ending text", 2),
            ("toast", 3),
        ] {
            f.put_with(
                name,
                Attributes {
                    priority: p,
                    ..Attributes::screen_layer()
                },
                [],
            );
        }
        // The sun's light, at its centre and moving with it; its size
        // softens the shadows of the tree, the gate and the two actors.
        let mut sunlight = Light::new(LightKind::Point, 1.0);
        sunlight.color = Vec3::new(1.0, 0.97, 0.9);
        sunlight.radius = SUN_RADIUS;
        f.put("sunlight", [Primitive::Light(sunlight)]);
        f.set_transform(
            "sunlight",
            Affine3A::from_translation(SUN_CENTRE.extend(0.0)),
        )
        .map_err(err)?;
        f.set_parent("sunlight", Some("sun")).map_err(err)?;
        for name in ["tree", "gate", "hero", "farmer"] {
            f.set_casts_shadow(name, true).map_err(err)?;
        }
        f.set_detectability("sky", false).map_err(err)?;
        f.set_detectability("meadow", false).map_err(err)?;
        f.set_detectability("river", false).map_err(err)?;
        f.set_detectability("hills", false).map_err(err)?;
        f.set_detectability("hero", false).map_err(err)?;
        Ok(())
    }

    /// The actors, once a tick: their cels about their own origin, and
    /// the segment moved to where they stand (interpolated segments, so
    /// frames between ticks show them on their way).
    pub(super) fn draw_actors(&mut self) {
        let f = &mut self.file;
        for (id, name, image) in [
            (HERO, "hero", self.art.hero),
            (FARMER, "farmer", self.art.farmer),
        ] {
            let a = &self.stage.actors[id];
            let scale = self.stage.floor.scale_at(a.pos, None) * 1.6;
            let sprites = a.costume.as_ref().map_or(Vec::new(), |c| {
                c.sprites(
                    image,
                    Vec2::new(16.0, 24.0),
                    Vec2::ZERO,
                    scale,
                    Color::WHITE,
                )
            });
            f.put(name, sprites);
            let _ = f.set_transform(name, Affine3A::from_translation(a.pos.extend(0.0)));
            // Nearer actors (lower on screen) draw over farther ones.
            let _ = f.set_priority(name, 100 + a.pos.y as i32);
        }
    }

    /// The bird, once a frame, `alpha` of the way from the last tick to
    /// the next.
    pub(super) fn draw_bird(&mut self, alpha: f32) {
        let f = &mut self.file;
        let flown = (self.tick as f32 - 1.0 + alpha).max(0.0);
        let u = (flown * 1.2 / self.bird_path.length()).fract();
        let at = self.bird_path.at(u);
        let mut bird = Sprite::new(
            self.art.bird,
            at - Vec2::new(8.0, 4.0),
            Vec2::new(16.0, 8.0),
        );
        bird.cel = self.bird_clip.as_ref().map_or(0, ClipPlayer::cel);
        if self.bird_path.direction(u).x < 0.0 {
            bird = Sprite::ex(
                self.art.bird,
                zoetrope::SpriteParams {
                    pos: at - Vec2::new(8.0, 4.0),
                    size: Vec2::new(16.0, 8.0),
                    cel: bird.cel,
                    flip_x: true,
                    ..Default::default()
                },
            );
        }
        f.put("bird", [Primitive::Sprite(bird)]);
    }
}
