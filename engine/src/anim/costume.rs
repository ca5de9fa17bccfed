//! Costumes: an actor drawn as several limbs (legs, body, head...), each
//! playing its own clip, with one set of clips per facing direction. As in
//! SCUMM, west is east mirrored unless the costume has its own west set.

use std::collections::HashMap;
use std::sync::Arc;

use glam::Vec2;

use super::clip::{CelEvent, Clip, ClipPlayer};
use crate::primitive::{Color, ImageId, Primitive, Sprite, SpriteParams};

/// Which way an actor faces.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum Direction {
    /// Away from the viewer (up the screen).
    North,
    /// Towards the viewer (down the screen).
    #[default]
    South,
    /// Right.
    East,
    /// Left.
    West,
}

impl Direction {
    /// The direction of motion `v` in screen space (y down): the larger
    /// component wins, horizontal on a tie. `None` for a zero vector.
    pub fn of(v: Vec2) -> Option<Direction> {
        if v == Vec2::ZERO || !v.is_finite() {
            return None;
        }
        Some(if v.x.abs() >= v.y.abs() {
            if v.x > 0.0 {
                Direction::East
            } else {
                Direction::West
            }
        } else if v.y > 0.0 {
            Direction::South
        } else {
            Direction::North
        })
    }

    /// Parses `north`, `south`, `east`, `west` (any case, or `n`/`s`/`e`/`w`).
    pub fn parse(word: &str) -> Option<Direction> {
        match word.to_ascii_lowercase().as_str() {
            "north" | "n" => Some(Direction::North),
            "south" | "s" => Some(Direction::South),
            "east" | "e" => Some(Direction::East),
            "west" | "w" => Some(Direction::West),
            _ => None,
        }
    }
}

/// One limb of a costume: where its cel is drawn from the actor's anchor
/// (the feet), in sheet pixels.
#[derive(Clone, Debug, PartialEq)]
pub struct Limb {
    /// Its name, e.g. `head`.
    pub name: String,
    /// Top-left of the limb's cel relative to the anchor.
    pub offset: Vec2,
}

/// A costume: limbs in drawing order and, per animation and direction, the
/// clip each limb plays (`None`: the limb is not drawn).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Costume {
    /// Its name.
    pub name: String,
    /// Limbs, drawn first to last.
    pub limbs: Vec<Limb>,
    /// `(animation, direction)` → one clip slot per limb.
    pub animations: HashMap<(String, Direction), Vec<Option<Arc<Clip>>>>,
}

impl Costume {
    /// The limb clips for `animation` facing `direction`, and whether they
    /// are drawn mirrored (west from east).
    pub fn clips(
        &self,
        animation: &str,
        direction: Direction,
    ) -> Option<(&[Option<Arc<Clip>>], bool)> {
        let key = |d| (animation.to_owned(), d);
        if let Some(c) = self.animations.get(&key(direction)) {
            return Some((c, false));
        }
        if direction == Direction::West {
            return self
                .animations
                .get(&key(Direction::East))
                .map(|c| (&c[..], true));
        }
        None
    }
}

/// Plays a costume: one clip player per limb.
#[derive(Clone, Debug)]
pub struct CostumePlayer {
    costume: Arc<Costume>,
    animation: String,
    direction: Direction,
    mirrored: bool,
    limbs: Vec<Option<ClipPlayer>>,
}

impl CostumePlayer {
    /// A player showing nothing until [`play`](Self::play) is called.
    pub fn new(costume: Arc<Costume>) -> Self {
        CostumePlayer {
            costume,
            animation: String::new(),
            direction: Direction::South,
            mirrored: false,
            limbs: Vec::new(),
        }
    }

    /// Plays `animation` facing `direction`. Asking for what is already
    /// playing changes nothing (a walk does not restart every tick).
    /// False, and nothing changes, when the costume has no such animation.
    pub fn play(&mut self, animation: &str, direction: Direction) -> bool {
        if animation == self.animation && direction == self.direction {
            return true;
        }
        let Some((clips, mirrored)) = self.costume.clips(animation, direction) else {
            return false;
        };
        self.limbs = clips
            .iter()
            .map(|c| c.clone().map(ClipPlayer::new))
            .collect();
        self.animation = animation.to_owned();
        self.direction = direction;
        self.mirrored = mirrored;
        true
    }

    /// The animation playing (empty before the first `play`).
    pub fn animation(&self) -> &str {
        &self.animation
    }

    /// The direction faced.
    pub fn direction(&self) -> Direction {
        self.direction
    }

    /// True when every limb's clip has finished (clips played once).
    pub fn finished(&self) -> bool {
        self.limbs.iter().flatten().all(ClipPlayer::finished)
    }

    /// One tick on for every limb; the events fired, limb by limb.
    pub fn advance(&mut self) -> Vec<CelEvent> {
        self.limbs
            .iter_mut()
            .flatten()
            .filter_map(ClipPlayer::advance)
            .collect()
    }

    /// The limbs as sprites of `image` (a sheet of `cel_size` cels), the
    /// anchor at `anchor`, scaled by `scale` (depth scaling), tinted.
    pub fn sprites(
        &self,
        image: ImageId,
        cel_size: Vec2,
        anchor: Vec2,
        scale: f32,
        tint: Color,
    ) -> Vec<Primitive> {
        let mut out = Vec::with_capacity(self.limbs.len());
        for (limb, player) in self.costume.limbs.iter().zip(&self.limbs) {
            let Some(player) = player else { continue };
            let mut offset = limb.offset;
            if self.mirrored {
                // Mirror the limb's box about the anchor's vertical line.
                offset.x = -offset.x - cel_size.x;
            }
            out.push(Primitive::Sprite(Sprite::ex(
                image,
                SpriteParams {
                    pos: anchor + offset * scale,
                    size: cel_size * scale,
                    cel: player.cel(),
                    flip_x: self.mirrored,
                    tint,
                    ..Default::default()
                },
            )));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::anim::clip::PlayMode;

    fn costume() -> Arc<Costume> {
        let clip =
            |name, cels: &[u32]| Some(Arc::new(Clip::uniform(name, cels, 3, PlayMode::Loop)));
        let mut c = Costume {
            name: "hero".into(),
            limbs: vec![
                Limb {
                    name: "legs".into(),
                    offset: Vec2::new(-8.0, -8.0),
                },
                Limb {
                    name: "head".into(),
                    offset: Vec2::new(-8.0, -16.0),
                },
            ],
            animations: HashMap::new(),
        };
        c.animations.insert(
            ("walk".into(), Direction::East),
            vec![clip("legs_e", &[0, 1]), clip("head_e", &[4])],
        );
        c.animations.insert(
            ("walk".into(), Direction::North),
            vec![clip("legs_n", &[2, 3]), None],
        );
        Arc::new(c)
    }

    /// West borrows east, mirrored; north has its own set with no head.
    #[test]
    fn directions_and_mirroring() {
        let mut p = CostumePlayer::new(costume());
        assert!(p.play("walk", Direction::West));
        p.advance();
        let sprites = p.sprites(
            ImageId(1),
            Vec2::splat(16.0),
            Vec2::new(100.0, 50.0),
            1.0,
            Color::WHITE,
        );
        assert_eq!(sprites.len(), 2);
        let Primitive::Sprite(legs) = &sprites[0] else {
            panic!()
        };
        // Mirrored: the legs' box spans x 92..108 still, drawn flipped.
        let c = legs.corners();
        let (min_x, max_x) = c
            .iter()
            .fold((f32::MAX, f32::MIN), |(a, b), p| (a.min(p.x), b.max(p.x)));
        assert_eq!((min_x, max_x), (92.0, 108.0));
        assert_eq!(legs.cel, 0);
        assert!(p.play("walk", Direction::North));
        assert_eq!(
            p.sprites(ImageId(1), Vec2::splat(16.0), Vec2::ZERO, 1.0, Color::WHITE)
                .len(),
            1
        );
        assert!(!p.play("run", Direction::North));
        assert_eq!(p.animation(), "walk");
        assert_eq!(p.direction(), Direction::North);
    }

    /// Playing what plays already does not restart it.
    #[test]
    fn replay_keeps_the_cel() {
        let mut p = CostumePlayer::new(costume());
        p.play("walk", Direction::East);
        for _ in 0..4 {
            p.advance();
        }
        p.play("walk", Direction::East);
        let Primitive::Sprite(legs) =
            &p.sprites(ImageId(1), Vec2::splat(16.0), Vec2::ZERO, 1.0, Color::WHITE)[0]
        else {
            panic!()
        };
        assert_eq!(legs.cel, 1);
    }

    /// Motion picks the facing: the larger component wins.
    #[test]
    fn direction_of_motion() {
        assert_eq!(Direction::of(Vec2::new(3.0, -2.0)), Some(Direction::East));
        assert_eq!(Direction::of(Vec2::new(-1.0, 0.5)), Some(Direction::West));
        assert_eq!(Direction::of(Vec2::new(0.5, -3.0)), Some(Direction::North));
        assert_eq!(Direction::of(Vec2::new(0.0, 2.0)), Some(Direction::South));
        assert_eq!(Direction::of(Vec2::ZERO), None);
    }
}
