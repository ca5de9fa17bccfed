//! Builds Orchard's models in code and writes them as `.glb` files
//! through `gltf-json`, into `assets/orchard/` (or the folder given):
//! the two people (skinned, 22 joints, with clips, limits and a blink),
//! the apple tree, an apple, the farmer's house, and the gate in its
//! fence (with an `open` clip). The game reads them back through the
//! engine's own loader, so the writer and the reader are tested against
//! each other. The output is committed; a test checks that running this
//! again gives the same bytes.
//!
//! cargo run -p meadow --bin orchard-assets [-- OUT_DIR]

mod figure;
mod glb;

use std::path::{Path, PathBuf};

use figure::{Look, rgb};
use glb::{Glb, Keys, Shape};
use zoetrope::glam::Vec3;

fn main() {
    let out = std::env::args()
        .nth(1)
        .map_or_else(|| PathBuf::from("assets/orchard"), PathBuf::from);
    if let Err(e) = generate(&out) {
        eprintln!("orchard-assets: {e}");
        std::process::exit(1);
    }
    println!("orchard-assets: wrote {}", out.display());
}

fn generate(out: &Path) -> Result<(), Box<dyn std::error::Error>> {
    std::fs::create_dir_all(out)?;
    let hero = Look {
        shirt: rgb(60, 90, 200),
        trousers: rgb(70, 60, 50),
        hair: rgb(120, 70, 30),
        hat: None,
    };
    let farmer = Look {
        shirt: rgb(90, 140, 70),
        trousers: rgb(80, 70, 120),
        hair: rgb(230, 230, 220),
        hat: Some(rgb(220, 190, 110)),
    };
    std::fs::write(out.join("hero.glb"), figure::person(&hero)?)?;
    std::fs::write(out.join("farmer.glb"), figure::person(&farmer)?)?;
    std::fs::write(out.join("tree.glb"), tree()?)?;
    std::fs::write(out.join("apple.glb"), apple()?)?;
    std::fs::write(out.join("house.glb"), house()?)?;
    std::fs::write(out.join("gate.glb"), gate()?)?;
    Ok(())
}

/// One unskinned shape as a model of one node.
fn single(name: &str, shape: &Shape) -> Result<Vec<u8>, Box<dyn std::error::Error>> {
    let mut glb = Glb::new();
    let mesh = glb.mesh(name, shape, false);
    let node = glb.node(name, Vec3::ZERO, Some(mesh), None);
    glb.finish(&[node])
}

/// Where on the tree (in its own space) the apple hangs: under the end
/// of the low branch, within a hand's reach of the ground.
pub const APPLE_ON_TREE: Vec3 = Vec3::new(1.3, 1.85, 0.0);

fn tree() -> Result<Vec<u8>, Box<dyn std::error::Error>> {
    let bark = rgb(110, 75, 45);
    let mut s = Shape::default();
    s.cuboid(
        Vec3::new(0.0, 0.9, 0.0),
        Vec3::new(0.16, 0.9, 0.16),
        bark,
        0,
    );
    // The low branch the apple hangs from, and its stalk.
    s.cuboid(
        Vec3::new(0.68, 2.0, 0.0),
        Vec3::new(0.66, 0.05, 0.05),
        bark,
        0,
    );
    s.cuboid(
        APPLE_ON_TREE + Vec3::new(0.0, 0.1, 0.0),
        Vec3::new(0.01, 0.06, 0.01),
        rgb(80, 60, 30),
        0,
    );
    for (at, r, green) in [
        (Vec3::new(0.0, 2.75, 0.0), 1.1, rgb(60, 130, 50)),
        (Vec3::new(-0.6, 2.45, -0.3), 0.75, rgb(70, 145, 55)),
        (Vec3::new(0.5, 2.5, -0.5), 0.7, rgb(55, 120, 45)),
    ] {
        s.ball(at, Vec3::splat(r), 5, green, 0);
    }
    single("tree", &s)
}

fn apple() -> Result<Vec<u8>, Box<dyn std::error::Error>> {
    let mut s = Shape::default();
    s.ball(
        Vec3::ZERO,
        Vec3::new(0.1, 0.09, 0.1),
        5,
        rgb(200, 30, 30),
        0,
    );
    s.cuboid(
        Vec3::new(0.0, 0.1, 0.0),
        Vec3::new(0.008, 0.02, 0.008),
        rgb(80, 60, 30),
        0,
    );
    single("apple", &s)
}

fn house() -> Result<Vec<u8>, Box<dyn std::error::Error>> {
    let mut s = Shape::default();
    s.cuboid(
        Vec3::new(0.0, 1.1, 0.0),
        Vec3::new(1.5, 1.1, 1.3),
        rgb(225, 215, 190),
        0,
    );
    s.roof(
        Vec3::new(0.0, 2.2, 0.0),
        Vec3::new(1.65, 0.0, 1.45),
        1.2,
        rgb(170, 60, 40),
    );
    s.cuboid(
        Vec3::new(0.0, 0.9, 1.31),
        Vec3::new(0.4, 0.9, 0.02),
        rgb(110, 70, 40),
        0,
    );
    for x in [-0.95f32, 0.95] {
        s.cuboid(
            Vec3::new(x, 1.3, 1.31),
            Vec3::new(0.3, 0.3, 0.02),
            rgb(120, 170, 210),
            0,
        );
    }
    single("house", &s)
}

/// The gate, hinged at the origin and closing along +X (2 m), between
/// two posts, in a fence running along X: its `open` clip swings it
/// about the hinge.
fn gate() -> Result<Vec<u8>, Box<dyn std::error::Error>> {
    let wood = rgb(150, 110, 70);
    let mut fence = Shape::default();
    for x in [-0.08f32, 2.08] {
        fence.cuboid(
            Vec3::new(x, 0.65, 0.0),
            Vec3::new(0.08, 0.65, 0.08),
            wood,
            0,
        );
    }
    for (from, to) in [(-8.0f32, -0.1f32), (2.1, 10.0)] {
        let mid = (from + to) * 0.5;
        let half = (to - from) * 0.5;
        for y in [0.45f32, 0.9] {
            fence.cuboid(Vec3::new(mid, y, 0.0), Vec3::new(half, 0.05, 0.03), wood, 0);
        }
        let mut x = from;
        while x <= to {
            fence.cuboid(
                Vec3::new(x, 0.55, 0.0),
                Vec3::new(0.05, 0.55, 0.05),
                wood,
                0,
            );
            x += 2.0;
        }
    }
    let mut panel = Shape::default();
    for y in [0.3f32, 0.95] {
        panel.cuboid(Vec3::new(1.0, y, 0.0), Vec3::new(0.95, 0.05, 0.03), wood, 0);
    }
    for x in [0.1f32, 0.55, 1.0, 1.45, 1.9] {
        panel.cuboid(
            Vec3::new(x, 0.62, 0.0),
            Vec3::new(0.04, 0.42, 0.03),
            wood,
            0,
        );
    }
    let mut glb = Glb::new();
    let fence_mesh = glb.mesh("fence", &fence, false);
    let fence_node = glb.node("fence", Vec3::ZERO, Some(fence_mesh), None);
    let panel_mesh = glb.mesh("panel", &panel, false);
    let panel_node = glb.node("panel", Vec3::ZERO, Some(panel_mesh), None);
    let swing = [0.0f32, 0.2, 0.45, 0.7, 0.9, 1.0];
    glb.clip(
        "open",
        &swing.map(|f| f * 1.2),
        vec![(
            panel_node,
            Keys::Rotation(swing.iter().map(|f| glb::turn(Vec3::Y, 1.7 * f)).collect()),
        )],
    );
    glb.finish(&[fence_node, panel_node])
}
