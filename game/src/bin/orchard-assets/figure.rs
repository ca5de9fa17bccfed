//! Orchard's people: a 22-joint skeleton (in metres, facing +Z, +Y up),
//! a body of boxes each wholly one joint's, a blink morph target, joint
//! limits in the nodes' extras, and the clips the game plays: idle,
//! walk, run, reach, pickup, talk and blink.

use std::f32::consts::{PI, TAU};

use super::glb::{Glb, Keys, Shape, cos, sin, turn};
use zoetrope::glam::{Quat, Vec3, Vec4};

/// Metres the walk clip's root travels a second (its root motion): the
/// game plays it at the actor's speed over this, so the feet stay put.
pub const WALK_SPEED: f32 = 1.4;
/// Metres the run clip's root travels a second.
pub const RUN_SPEED: f32 = 4.0;

/// Joints: name, parent, place in the parent's space.
const JOINTS: [(&str, Option<usize>, [f32; 3]); 22] = [
    ("root", None, [0.0, 0.0, 0.0]),
    ("hips", Some(0), [0.0, 0.95, 0.0]),
    ("spine", Some(1), [0.0, 0.12, 0.0]),
    ("chest", Some(2), [0.0, 0.2, 0.0]),
    ("neck", Some(3), [0.0, 0.23, 0.0]),
    ("head", Some(4), [0.0, 0.08, 0.0]),
    ("shoulder_l", Some(3), [0.1, 0.2, 0.0]),
    ("upper_arm_l", Some(6), [0.1, 0.0, 0.0]),
    ("forearm_l", Some(7), [0.0, -0.28, 0.0]),
    ("hand_l", Some(8), [0.0, -0.25, 0.0]),
    ("shoulder_r", Some(3), [-0.1, 0.2, 0.0]),
    ("upper_arm_r", Some(10), [-0.1, 0.0, 0.0]),
    ("forearm_r", Some(11), [0.0, -0.28, 0.0]),
    ("hand_r", Some(12), [0.0, -0.25, 0.0]),
    ("thigh_l", Some(1), [0.1, -0.03, 0.0]),
    ("shin_l", Some(14), [0.0, -0.42, 0.0]),
    ("foot_l", Some(15), [0.0, -0.42, 0.0]),
    ("toe_l", Some(16), [0.0, -0.04, 0.12]),
    ("thigh_r", Some(1), [-0.1, -0.03, 0.0]),
    ("shin_r", Some(18), [0.0, -0.42, 0.0]),
    ("foot_r", Some(19), [0.0, -0.42, 0.0]),
    ("toe_r", Some(20), [0.0, -0.04, 0.12]),
];

const HIPS: usize = 1;
const SPINE: usize = 2;
const CHEST: usize = 3;
const HEAD: usize = 5;
const UPPER_ARM: [usize; 2] = [7, 11];
const FOREARM: [usize; 2] = [8, 12];
const THIGH: [usize; 2] = [14, 18];
const SHIN: [usize; 2] = [15, 19];
const FOOT: [usize; 2] = [16, 20];

/// How each joint may turn (`zoetrope::model::Limits` reads these from
/// the node extras): elbows and knees are hinges, shoulders and the head
/// balls.
fn limit(name: &str) -> Option<&'static str> {
    Some(match name {
        "forearm_l" | "forearm_r" => r#"{"limit": "hinge axis 1 0 0 range -2.4 0"}"#,
        "shin_l" | "shin_r" => r#"{"limit": "hinge axis 1 0 0 range 0 2.4"}"#,
        "upper_arm_l" | "upper_arm_r" => r#"{"limit": "ball axis 0 -1 0 cone 2.9 twist -1.5 1.5"}"#,
        "head" => r#"{"limit": "ball axis 0 1 0 cone 0.5 twist -1.2 1.2"}"#,
        "neck" => r#"{"limit": "ball axis 0 1 0 cone 0.3 twist -0.3 0.3"}"#,
        _ => return None,
    })
}

/// An sRGB colour as the linear RGBA glTF's COLOR_0 holds.
pub fn rgb(r: u8, g: u8, b: u8) -> Vec4 {
    let lin = |c: u8| {
        let c = c as f32 / 255.0;
        if c <= 0.04045 {
            c / 12.92
        } else {
            ((f64::from(c) + 0.055) / 1.055).powf(2.4) as f32
        }
    };
    Vec4::new(lin(r), lin(g), lin(b), 1.0)
}

/// What tells the two people apart.
pub struct Look {
    pub shirt: Vec4,
    pub trousers: Vec4,
    pub hair: Vec4,
    pub hat: Option<Vec4>,
}

/// Every joint's rest place in the model's space.
fn rest_places() -> Vec<Vec3> {
    let mut world: Vec<Vec3> = Vec::new();
    for (_, parent, at) in JOINTS {
        let base = parent.map_or(Vec3::ZERO, |p| world[p]);
        world.push(base + Vec3::from(at));
    }
    world
}

/// The body, in the rest pose: boxes about the joints, the eyes' tops
/// closing in the one morph target (the blink).
fn body(look: &Look) -> Shape {
    let skin = rgb(232, 190, 150);
    let shoes = rgb(60, 40, 30);
    let world = rest_places();
    let mut shape = Shape::default();
    let part = |shape: &mut Shape, joint: usize, at: [f32; 3], half: [f32; 3], color: Vec4| {
        shape.cuboid(
            world[joint] + Vec3::from(at),
            Vec3::from(half),
            color,
            joint as u16,
        );
    };
    part(
        &mut shape,
        HIPS,
        [0.0, 0.03, 0.0],
        [0.16, 0.1, 0.1],
        look.trousers,
    );
    part(
        &mut shape,
        SPINE,
        [0.0, 0.1, 0.0],
        [0.15, 0.1, 0.09],
        look.shirt,
    );
    part(
        &mut shape,
        CHEST,
        [0.0, 0.12, 0.0],
        [0.18, 0.14, 0.1],
        look.shirt,
    );
    part(&mut shape, 4, [0.0, 0.04, 0.0], [0.05, 0.05, 0.05], skin);
    part(&mut shape, HEAD, [0.0, 0.12, 0.0], [0.11, 0.13, 0.11], skin);
    part(
        &mut shape,
        HEAD,
        [0.0, 0.245, -0.01],
        [0.115, 0.03, 0.115],
        look.hair,
    );
    part(
        &mut shape,
        HEAD,
        [0.0, 0.09, 0.12],
        [0.015, 0.025, 0.02],
        skin,
    );
    if let Some(hat) = look.hat {
        part(&mut shape, HEAD, [0.0, 0.27, 0.0], [0.21, 0.012, 0.21], hat);
        part(&mut shape, HEAD, [0.0, 0.33, 0.0], [0.12, 0.06, 0.12], hat);
    }
    for side in 0..2 {
        part(
            &mut shape,
            UPPER_ARM[side],
            [0.0, -0.14, 0.0],
            [0.05, 0.14, 0.05],
            look.shirt,
        );
        part(
            &mut shape,
            FOREARM[side],
            [0.0, -0.12, 0.0],
            [0.045, 0.12, 0.045],
            skin,
        );
        part(
            &mut shape,
            FOREARM[side] + 1,
            [0.0, -0.05, 0.0],
            [0.04, 0.05, 0.03],
            skin,
        );
        part(
            &mut shape,
            THIGH[side],
            [0.0, -0.21, 0.0],
            [0.075, 0.21, 0.075],
            look.trousers,
        );
        part(
            &mut shape,
            SHIN[side],
            [0.0, -0.21, 0.0],
            [0.065, 0.21, 0.065],
            look.trousers,
        );
        part(
            &mut shape,
            FOOT[side],
            [0.0, -0.04, 0.05],
            [0.065, 0.04, 0.11],
            shoes,
        );
    }
    let body_end = shape.positions.len();
    let eyes = [-0.045f32, 0.045].map(|x| {
        let center = world[HEAD] + Vec3::new(x, 0.15, 0.112);
        let first = shape.cuboid(
            center,
            Vec3::new(0.022, 0.018, 0.006),
            rgb(30, 30, 40),
            HEAD as u16,
        );
        (first, center.y)
    });
    // The blink: each eye's upper corners come down to just above its
    // lower ones (a closed lid is a line, not nothing).
    let mut blink = vec![Vec3::ZERO; shape.positions.len()];
    for (first, middle) in eyes {
        for (d, p) in blink[first..first + 24]
            .iter_mut()
            .zip(&shape.positions[first..])
        {
            if p.y > middle {
                *d = Vec3::new(0.0, -0.03, 0.0);
            }
        }
    }
    debug_assert!(blink[..body_end].iter().all(|d| *d == Vec3::ZERO));
    shape.targets.push(blink);
    shape
}

/// One clip's joints at a phase from 0 to 1: turns, and the hips' and
/// root's places where they move.
#[derive(Default)]
struct Frame {
    turns: Vec<(usize, Quat)>,
    hips: Option<Vec3>,
    root: Option<Vec3>,
}

fn rx(a: f32) -> Quat {
    turn(Vec3::X, a)
}

fn ry(a: f32) -> Quat {
    turn(Vec3::Y, a)
}

fn rz(a: f32) -> Quat {
    turn(Vec3::Z, a)
}

/// Walking (`run` false) or running, at phase `f` of a stride cycle that
/// covers `stride` metres: left leg forwards at a quarter, right at three
/// quarters (the footsteps).
fn gait(f: f32, run: bool, stride: f32) -> Frame {
    let (s, c) = (sin(TAU * f), cos(TAU * f));
    let (leg, knee, arm, elbow, lean, bob, height) = if run {
        (0.8, 1.2, 0.6, -1.3, 0.18, 0.04, 0.9)
    } else {
        (0.45, 0.55, 0.35, -0.25, 0.02, 0.015, 0.94)
    };
    Frame {
        turns: vec![
            (THIGH[0], rx(-leg * s)),
            (THIGH[1], rx(leg * s)),
            (SHIN[0], rx(0.1 + knee * c.max(0.0))),
            (SHIN[1], rx(0.1 + knee * (-c).max(0.0))),
            (UPPER_ARM[0], rx(arm * s) * rz(0.05)),
            (UPPER_ARM[1], rx(-arm * s) * rz(-0.05)),
            (FOREARM[0], rx(elbow)),
            (FOREARM[1], rx(elbow)),
            (CHEST, rx(lean) * ry(0.08 * s)),
        ],
        hips: Some(Vec3::new(0.0, height + bob * cos(2.0 * TAU * f), 0.0)),
        root: Some(Vec3::new(0.0, 0.0, stride * f)),
    }
}

fn idle(f: f32) -> Frame {
    let s = sin(TAU * f);
    Frame {
        turns: vec![
            (CHEST, rx(0.03 * s)),
            (HEAD, ry(0.12 * sin(TAU * f)) * rx(-0.03 * s)),
            (UPPER_ARM[0], rz(0.07 + 0.02 * s)),
            (UPPER_ARM[1], rz(-0.07 - 0.02 * s)),
            (FOREARM[0], rx(-0.12)),
            (FOREARM[1], rx(-0.12)),
        ],
        ..Frame::default()
    }
}

/// Rising on the toes, leaning back, the free arm out: the right arm is
/// the game's to raise (by IK).
fn reach(f: f32) -> Frame {
    let p = sin(f * PI * 0.5);
    Frame {
        turns: vec![
            (CHEST, rx(-0.12 * p)),
            (HEAD, rx(-0.3 * p)),
            (UPPER_ARM[0], rz(0.35 * p)),
            (FOREARM[0], rx(-0.3 * p)),
            (FOOT[0], rx(0.25 * p)),
            (FOOT[1], rx(0.25 * p)),
        ],
        hips: Some(Vec3::new(0.0, 0.95 + 0.04 * p, 0.0)),
        ..Frame::default()
    }
}

/// Bending to the ground and up again.
fn pickup(f: f32) -> Frame {
    let p = sin(f * PI);
    Frame {
        turns: vec![
            (SPINE, rx(0.3 * p)),
            (CHEST, rx(0.45 * p)),
            (THIGH[0], rx(-0.7 * p)),
            (THIGH[1], rx(-0.7 * p)),
            (SHIN[0], rx(1.2 * p)),
            (SHIN[1], rx(1.2 * p)),
            (FOOT[0], rx(-0.5 * p)),
            (FOOT[1], rx(-0.5 * p)),
            (UPPER_ARM[1], rx(-0.9 * p)),
            (FOREARM[1], rx(-0.3 * p)),
        ],
        hips: Some(Vec3::new(0.0, 0.95 - 0.28 * p, 0.0)),
        ..Frame::default()
    }
}

/// Nodding and waving a hand while speaking.
fn talk(f: f32) -> Frame {
    let s = sin(TAU * f);
    Frame {
        turns: vec![
            (HEAD, rx(0.08 * sin(2.0 * TAU * f))),
            (CHEST, ry(0.05 * s)),
            (UPPER_ARM[1], rx(-0.5 - 0.2 * s) * rz(-0.2)),
            (FOREARM[1], rx(-1.0 - 0.25 * s)),
            (UPPER_ARM[0], rz(0.08)),
        ],
        ..Frame::default()
    }
}

/// Samples `frame` at `keys + 1` even phases over `seconds` into a clip.
fn clip(
    glb: &mut Glb,
    nodes: &[gltf::json::Index<gltf::json::Node>],
    name: &str,
    seconds: f32,
    keys: usize,
    frame: fn(f32) -> Frame,
) {
    let times: Vec<f32> = (0..=keys)
        .map(|k| seconds * k as f32 / keys as f32)
        .collect();
    let frames: Vec<Frame> = (0..=keys).map(|k| frame(k as f32 / keys as f32)).collect();
    let mut channels = Vec::new();
    for (slot, &(joint, _)) in frames[0].turns.iter().enumerate() {
        let turns = frames.iter().map(|f| f.turns[slot].1).collect();
        channels.push((nodes[joint], Keys::Rotation(turns)));
    }
    if frames[0].hips.is_some() {
        let at = frames.iter().map(|f| f.hips.unwrap_or_default()).collect();
        channels.push((nodes[HIPS], Keys::Translation(at)));
    }
    if frames[0].root.is_some() {
        let at = frames.iter().map(|f| f.root.unwrap_or_default()).collect();
        channels.push((nodes[0], Keys::Translation(at)));
    }
    glb.clip(name, &times, channels);
}

/// A person as `.glb` bytes.
pub fn person(look: &Look) -> Result<Vec<u8>, Box<dyn std::error::Error>> {
    let mut glb = Glb::new();
    let mut nodes = Vec::new();
    for (name, parent, at) in JOINTS {
        let node = glb.node(name, Vec3::from(at), None, limit(name));
        if let Some(p) = parent {
            glb.adopt(nodes[p], node);
        }
        nodes.push(node);
    }
    let mesh = glb.mesh("body", &body(look), true);
    let wearer = glb.node("body", Vec3::ZERO, Some(mesh), None);
    glb.skin(wearer, &nodes, &rest_places());
    clip(&mut glb, &nodes, "idle", 3.0, 12, idle);
    clip(&mut glb, &nodes, "walk", 1.0, 16, |f| {
        gait(f, false, WALK_SPEED)
    });
    clip(&mut glb, &nodes, "run", 0.7, 16, |f| {
        gait(f, true, RUN_SPEED * 0.7)
    });
    clip(&mut glb, &nodes, "reach", 0.4, 8, reach);
    clip(&mut glb, &nodes, "pickup", 1.2, 12, pickup);
    clip(&mut glb, &nodes, "talk", 1.6, 16, talk);
    glb.clip(
        "blink",
        &[0.0, 0.06, 0.12, 0.2],
        vec![(wearer, Keys::Weights(vec![0.0, 1.0, 1.0, 0.0]))],
    );
    glb.finish(&[nodes[0], wearer])
}
