//! Where everything stands in the orchard, and putting it into the
//! display file: the lawn, the sun, the tree with its apple, the house,
//! the gate in its fence, and the two people. Floor point (x, y) at
//! height h is world (x, h, y), in metres (see `orchard.floor`).

use std::path::Path;

use zoetrope::behaviour::{Floor, ground_root};
use zoetrope::glam::{Affine3A, Quat, Vec2, Vec3};
use zoetrope::model::{Animator, MeshPart, Model, Play};
use zoetrope::{Color, DisplayFile, Light, Primitive, RenderError, Renderer};

use super::character::Character;

/// Where the tree stands.
pub const TREE: Vec2 = Vec2::new(-3.0, -1.5);
/// Where the apple hangs on it, in the tree's space (the asset
/// generator's `APPLE_ON_TREE`).
pub const APPLE_ON_TREE: Vec3 = Vec3::new(1.3, 1.85, 0.0);
/// Where the house stands (its door faces +z).
pub const HOUSE: Vec2 = Vec2::new(3.6, -5.5);
/// The gate's hinge; it closes along +z, 2 m, in the fence at x = 6.
pub const GATE: Vec2 = Vec2::new(6.0, 0.0);
/// Where the farmer stands to open the gate.
pub const BY_THE_GATE: Vec2 = Vec2::new(5.0, -1.4);
/// Past this x, through the gate and on the road, the hero is on the
/// way home.
pub const HOME_X: f32 = 6.5;
/// Where the hero goes through the gate to.
pub const HOMEWARD: Vec2 = Vec2::new(10.0, 1.0);
/// The height of the hill's ridge (`orchard.floor`'s `hill_` boxes).
pub const RIDGE: f32 = 0.4;
/// The hero's start.
pub const HERO_START: Vec2 = Vec2::new(-4.5, 3.0);
/// The farmer's start, before his door.
pub const FARMER_START: Vec2 = Vec2::new(3.6, -3.4);

/// The world point the apple hangs at.
pub fn apple_on_tree() -> Vec3 {
    tree_root().transform_point3(APPLE_ON_TREE)
}

fn tree_root() -> Affine3A {
    ground_root(TREE, std::f32::consts::FRAC_PI_2)
}

/// The sun's direction at `t`, 0 (the afternoon) to 1 (set low for
/// the ending).
pub fn sun(t: f32) -> Light {
    let high = Vec3::new(0.35, -1.0, -0.7);
    let low = Vec3::new(0.75, -0.55, -0.35);
    let mut sun = Light::sun(high.lerp(low, t.clamp(0.0, 1.0)));
    sun.color = Vec3::new(1.0, 0.96, 0.86).lerp(Vec3::new(1.0, 0.6, 0.35), t.clamp(0.0, 1.0));
    sun
}

/// The models a game needs besides the people: loaded, with the gate's
/// animator.
pub struct Props {
    pub gate: Model,
    pub gate_animator: Animator,
    /// The gate's `open` clip (a gate file without one stays shut).
    pub gate_open: Option<usize>,
}

/// Loads the people's and the props' models from `dir`.
pub fn load_person(dir: &Path, name: &str, blink: u64) -> Result<Character, String> {
    let model = Model::load(dir.join(format!("{name}.glb"))).map_err(|e| e.to_string())?;
    Character::new(name, model, blink)
}

/// Puts the world into `file`: the lawn, the hill (the floor's boxes
/// that carry heights, drawn from the floor itself so the ground shown is
/// the ground walked on) and the sun, then each model read from `dir` and
/// uploaded through `renderer`. The people's models are the characters'.
pub fn build(
    dir: &Path,
    renderer: &mut Renderer,
    file: &mut DisplayFile,
    floor: &Floor,
    people: &mut [&mut Character],
) -> Result<Props, RenderError> {
    let lawn = Model::of_part(
        "lawn",
        MeshPart::plane(400.0, 400.0),
        Color::rgb(96, 150, 70),
    );
    renderer.place_model(&lawn, file, "lawn")?;
    let hill = Model::of_part(
        "hill",
        floor.mesh(|b| !b.heights.is_empty()),
        Color::rgb(96, 150, 70),
    );
    renderer.place_model(&hill, file, "hill")?;
    // The road home, past the gate.
    let road = Model::of_part("road", MeshPart::plane(9.0, 3.0), Color::rgb(170, 150, 110));
    renderer.place_model(&road, file, "road")?;
    file.set_transform(
        "road",
        Affine3A::from_translation(Vec3::new(11.0, 0.01, 1.0)),
    )?;
    file.put("sun", [Primitive::Light(sun(0.0))]);
    for person in people.iter_mut() {
        person.meshes = renderer.add_model(&person.model)?;
        person.meshes.place(&person.model, file, &person.name)?;
    }
    for (name, at, heading) in [
        ("tree", TREE, std::f32::consts::FRAC_PI_2),
        ("house", HOUSE, std::f32::consts::FRAC_PI_2),
    ] {
        let (model, meshes) = renderer.load_model(dir.join(format!("{name}.glb")))?;
        meshes.place(&model, file, name)?;
        file.set_transform(name, ground_root(at, heading))?;
    }
    let (apple, meshes) = renderer.load_model(dir.join("apple.glb"))?;
    meshes.place(&apple, file, "apple")?;
    let (gate, gate_meshes) = renderer.load_model(dir.join("gate.glb"))?;
    gate_meshes.place(&gate, file, "gate")?;
    // The gate's own +x closes along the world's +z.
    file.set_transform(
        "gate",
        Affine3A::from_rotation_translation(
            Quat::from_rotation_y(-std::f32::consts::FRAC_PI_2),
            Vec3::new(GATE.x, 0.0, GATE.y),
        ),
    )?;
    let gate_open = gate.animations.iter().position(|a| a.name == "open");
    if gate_open.is_none() {
        log::warn!("{}: no clip named open; the gate will not swing", gate.path);
    }
    let gate_animator = Animator::new(&gate, 60);
    Ok(Props {
        gate,
        gate_animator,
        gate_open,
    })
}

/// Hangs the apple back on the tree.
pub fn hang_apple(file: &mut DisplayFile) {
    let _ = file.detach("apple");
    let _ = file.set_transform("apple", Affine3A::from_translation(apple_on_tree()));
    let _ = file.set_visibility("apple", true);
}

/// Puts the apple in `holder`'s right hand.
pub fn apple_in_hand(file: &mut DisplayFile, holder: &str) {
    let hand = format!("{holder}/hand_r");
    let _ = file.set_parent("apple", Some(&hand));
    let _ = file.set_transform(
        "apple",
        Affine3A::from_translation(Vec3::new(0.0, -0.13, 0.03)),
    );
}

impl Props {
    /// Starts the gate swinging open.
    pub fn open_gate(&mut self) {
        if let Some(open) = self.gate_open {
            let _ = self.gate_animator.play(0, Play::clip(open).once(), 0);
        }
    }

    /// Closes the gate at once (a new game).
    pub fn close_gate(&mut self, file: &mut DisplayFile) {
        self.gate_animator = Animator::new(&self.gate, 60);
        self.tick(file);
    }

    /// One tick of the gate's swing.
    pub fn tick(&mut self, file: &mut DisplayFile) {
        self.gate_animator.tick(&self.gate);
        let _ = self
            .gate_animator
            .pose()
            .apply(&self.gate, file, "gate", Affine3A::IDENTITY);
    }
}
