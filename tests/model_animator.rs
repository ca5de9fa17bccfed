//! Clips on the fixed tick: a model's clips played, looped, ping-ponged,
//! cross-faded, blended along a parameter, masked to a subtree, added on
//! top, marked with events and walked by their root, each checked at
//! chosen ticks against values worked out by hand; morph weights read
//! and sampled; and a long run that repeats bit for bit.

#[path = "support/gltf.rs"]
mod gltf_writer;

use gltf_writer::{Keyed, Writer, clip};
use serde_json::{Value, json};
use zoetrope::glam::{Affine3A, Quat, Vec3};
use zoetrope::model::{
    Animator, Blend, BlendSpace, Mask, Model, ModelError, Play, Property, RootMotion,
};

const HZ: u32 = 60;

fn close(a: Vec3, b: Vec3, eps: f32) -> bool {
    (a - b).abs().max_element() <= eps
}

/// A node's translation going straight from `from` to `to` over `secs`.
fn slide<'a>(node: usize, times: &'a [f32], values: &'a [f32]) -> Keyed<'a> {
    Keyed {
        node,
        path: "translation",
        times,
        values,
        kind: "VEC3",
        interpolation: "LINEAR",
    }
}

/// Adds a clip named `name` sliding `node` along x from `from` to `to`
/// over `secs` seconds.
fn slide_x(w: &mut Writer, name: &str, node: usize, secs: f32, from: f32, to: f32) {
    let values = [from, 0.0, 0.0, to, 0.0, 0.0];
    clip(w, name, &[slide(node, &[0.0, secs], &values)]);
}

fn load(w: &Writer, name: &str) -> Model {
    Model::from_bytes(&w.glb(), name, None).unwrap()
}

/// A body with an arm (holding a hand) and a leg; returns the writer and
/// the nodes' indices (body, arm, hand, leg).
fn figure() -> (Writer, [usize; 4]) {
    let mut w = Writer::new();
    let hand = w.node(json!({"name": "hand", "translation": [0.0, -1.0, 0.0]}));
    let arm = w.node(json!({"name": "arm", "translation": [1.0, 2.0, 0.0], "children": [hand]}));
    let leg = w.node(json!({"name": "leg", "translation": [0.0, -1.0, 0.0]}));
    let body = w.node(json!({"name": "body", "children": [arm, leg]}));
    w.root(body);
    (w, [body, arm, hand, leg])
}

/// Ticks `n` times, returning node `node`'s translation after each.
fn run(animator: &mut Animator, model: &Model, node: usize, n: usize) -> Vec<Vec3> {
    (0..n)
        .map(|_| {
            animator.tick(model);
            animator.pose().translations[node]
        })
        .collect()
}

/// Tick k after a clip starts shows it (k - 1) / 60 s in: looped, once,
/// ping-ponged, faster, backwards and sought, a straight slide of x from
/// 0 to 6 over one second gives x = 6 t at the time each tick shows.
#[test]
fn a_clip_plays_on_the_tick() {
    let (mut w, [body, ..]) = figure();
    slide_x(&mut w, "slide", body, 1.0, 0.0, 6.0);
    let model = load(&w, "slide.glb");
    let x_at = |play: Play, ticks: &[usize]| -> Vec<f32> {
        let mut a = Animator::new(&model, HZ);
        a.play(0, play, 0).unwrap();
        let xs = run(&mut a, &model, body, *ticks.iter().max().unwrap());
        ticks.iter().map(|&k| xs[k - 1].x).collect()
    };
    let near = |got: Vec<f32>, want: &[f32]| {
        assert!(
            got.iter().zip(want).all(|(g, w)| (g - w).abs() < 1e-5),
            "{got:?} for {want:?}"
        );
    };
    // Ticks 1, 31, 61 (1 s: the loop's start again), 76 (1.25 s).
    near(x_at(Play::clip(0), &[1, 31, 61, 76]), &[0.0, 3.0, 0.0, 1.5]);
    near(x_at(Play::clip(0).once(), &[31, 61, 76]), &[3.0, 6.0, 6.0]);
    near(
        x_at(Play::clip(0).ping_pong(), &[31, 76, 121, 136]),
        &[3.0, 4.5, 0.0, 1.5],
    );
    near(
        x_at(Play::clip(0).speed(2.0), &[16, 31, 46]),
        &[3.0, 0.0, 3.0],
    );
    near(
        x_at(Play::clip(0).speed(-1.0).from(1.0).once(), &[1, 31, 61, 90]),
        &[6.0, 3.0, 0.0, 0.0],
    );
    near(x_at(Play::clip(0).from(0.5), &[1, 16]), &[3.0, 4.5]);

    // Once: finished on the tick that shows its end, not before.
    let mut a = Animator::new(&model, HZ);
    a.play(0, Play::clip(0).once(), 0).unwrap();
    run(&mut a, &model, body, 60);
    assert!(!a.finished(0));
    a.tick(&model);
    assert!(a.finished(0));
    assert_eq!(a.time(0), Some(1.0));

    // Seek, and a speed changed mid-play keeps the place it reached.
    let mut a = Animator::new(&model, HZ);
    a.play(0, Play::clip(0), 0).unwrap();
    run(&mut a, &model, body, 10);
    a.seek(0, 0.25).unwrap();
    a.tick(&model);
    assert!((a.pose().translations[body].x - 1.5).abs() < 1e-5);
    a.set_speed(0, 0.5).unwrap();
    let xs = run(&mut a, &model, body, 12);
    // From 0.25 on at half speed: 12 ticks later 0.25 + 6/60.
    let want = 6.0 * (0.25 + 6.0 / 60.0);
    assert!((xs[11].x - want).abs() < 1e-4, "{} for {want}", xs[11].x);

    // Asking for what is not there is an error, not a panic.
    assert!(a.play(0, Play::clip(5), 0).is_err());
    assert!(a.play(3, Play::clip(0), 0).is_err());
    assert!(a.play_named(&model, 0, "swim", 0).is_err());
    a.play_named(&model, 0, "slide", 0).unwrap();
}

/// STEP, LINEAR and CUBICSPLINE channels through the animator, at ticks
/// whose times are worked out by hand.
#[test]
fn each_interpolation_at_chosen_ticks() {
    let (mut w, [body, arm, _, leg]) = figure();
    let quarter = std::f32::consts::FRAC_1_SQRT_2;
    // Per key: in-tangent, value, out-tangent; x leaves 1 at slope 2
    // and arrives at 2 flat.
    #[rustfmt::skip]
    let spline = [
        0.0, 0.0, 0.0,  1.0, 1.0, 1.0,  2.0, 0.0, 0.0,
        0.0, 0.0, 0.0,  2.0, 1.0, 1.0,  0.0, 0.0, 0.0,
    ];
    clip(
        &mut w,
        "three",
        &[
            Keyed {
                interpolation: "STEP",
                ..slide(
                    body,
                    &[0.0, 1.0, 2.0],
                    &[1.0, 0.0, 0.0, 3.0, 0.0, 0.0, 5.0, 0.0, 0.0],
                )
            },
            Keyed {
                node: arm,
                path: "rotation",
                times: &[0.0, 2.0],
                values: &[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, quarter, quarter],
                kind: "VEC4",
                interpolation: "LINEAR",
            },
            Keyed {
                node: leg,
                path: "scale",
                times: &[0.0, 2.0],
                values: &spline,
                kind: "VEC3",
                interpolation: "CUBICSPLINE",
            },
        ],
    );
    let model = load(&w, "three.glb");
    let mut a = Animator::new(&model, HZ);
    a.play(0, Play::clip(0).once(), 0).unwrap();
    let mut poses = Vec::new();
    for _ in 0..121 {
        a.tick(&model);
        poses.push(a.pose().clone());
    }
    // Tick 60 shows 59/60 s: the step still holds its first key; tick
    // 61 shows 1 s: the second.
    assert_eq!(poses[59].translations[body].x, 1.0);
    assert_eq!(poses[60].translations[body].x, 3.0);
    assert_eq!(poses[120].translations[body].x, 5.0);
    // Tick 31 shows 0.5 s, a quarter of the turn's two seconds: 22.5°.
    let want = Quat::from_rotation_z(std::f32::consts::PI / 8.0);
    assert!(poses[30].rotations[arm].angle_between(want) < 1e-4);
    // The spline at 0.5 s (s = 0.25): 1·h00 + (2·2)·h10 + 2·h01.
    let x = 0.84375 + 4.0 * 0.140625 + 2.0 * 0.15625;
    assert!((poses[30].scales[leg].x - x).abs() < 1e-5);
    // At 1 s (s = 0.5): 0.5 + 4·0.125 + 2·0.5 = 2.
    assert!((poses[60].scales[leg].x - 2.0).abs() < 1e-5);
}

/// Two clips holding the body at x = 2 and x = 10; the second faded in
/// over four ticks: tick k of the fade weighs it k/4, the body at
/// 2 + 8k/4, and once whole the first is dropped.
#[test]
fn a_cross_fade_weighs_every_tick() {
    let (mut w, [body, ..]) = figure();
    slide_x(&mut w, "low", body, 1.0, 2.0, 2.0);
    slide_x(&mut w, "high", body, 1.0, 10.0, 10.0);
    let model = load(&w, "fade.glb");
    let mut a = Animator::new(&model, HZ);
    a.play(0, Play::clip(0), 0).unwrap();
    run(&mut a, &model, body, 3);
    assert_eq!(a.pose().translations[body].x, 2.0);
    a.play(0, Play::clip(1), 4).unwrap();
    for k in 1..=4 {
        a.tick(&model);
        let f = k as f32 / 4.0;
        if k < 4 {
            assert_eq!(a.run_weights(0), [1.0 - f, f], "tick {k}");
        } else {
            assert_eq!(a.run_weights(0), [1.0], "tick {k}: the first dropped");
        }
        let x = a.pose().translations[body].x;
        assert!((x - (2.0 + 8.0 * f)).abs() < 1e-5, "tick {k}: {x}");
    }
    // Faded out to rest (x = 0 in the file) over two ticks.
    a.stop(0, 2).unwrap();
    a.tick(&model);
    assert!((a.pose().translations[body].x - 5.0).abs() < 1e-5);
    a.tick(&model);
    assert_eq!(a.pose().translations[body].x, 0.0);
    // A fade from nothing starts from the rest pose.
    let mut a = Animator::new(&model, HZ);
    a.play(0, Play::clip(1), 5).unwrap();
    a.tick(&model);
    assert!((a.pose().translations[body].x - 2.0).abs() < 1e-5);
}

/// Idle at 0, walk at 1.5, run at 4 along a speed: between two places
/// the two clips blend by nearness, and they keep step, their common
/// cycle running at the rate their lengths blend to.
#[test]
fn a_blend_space_blends_by_its_parameter_in_step() {
    let (mut w, [body, ..]) = figure();
    // Idle holds x = 0 (a second long); walk x from 0 to 4 over a
    // second; run x from 0 to 8 over half a second.
    slide_x(&mut w, "idle", body, 1.0, 0.0, 0.0);
    slide_x(&mut w, "walk", body, 1.0, 0.0, 4.0);
    slide_x(&mut w, "run", body, 0.5, 0.0, 8.0);
    let model = load(&w, "blend.glb");
    let space = BlendSpace::new(&[(1.5, 1), (0.0, 0), (4.0, 2)]);
    assert_eq!(space.points(), [(0.0, 0), (1.5, 1), (4.0, 2)]);
    assert_eq!(space.clone().at(0.75).weights(), [(0, 0.5), (1, 0.5)]);
    assert_eq!(space.clone().at(-3.0).weights()[0], (0, 1.0));
    assert_eq!(space.clone().at(9.0).weights()[0], (2, 1.0));

    // Halfway from idle to walk: both a second long, one cycle a
    // second. Tick 31 is half a cycle in: walk at x = 2, idle at 0.
    let mut a = Animator::new(&model, HZ);
    a.play(0, space.clone().at(0.75), 0).unwrap();
    let xs = run(&mut a, &model, body, 31);
    assert!((xs[30].x - 1.0).abs() < 1e-5, "{}", xs[30].x);

    // Halfway from walk to run: a cycle takes 1 / (0.5/1 + 0.5/0.5)
    // = 2/3 s. Tick 21 shows 20/60 s: half a cycle, walk at 2 and run
    // at 4, blended to 3.
    let mut a = Animator::new(&model, HZ);
    a.play(0, space.at(2.75), 0).unwrap();
    let xs = run(&mut a, &model, body, 21);
    assert!((xs[20].x - 3.0).abs() < 1e-5, "{}", xs[20].x);
    // Moved to pure walk mid-cycle: the cycle goes on from where it was.
    a.set_parameter(0, 1.5).unwrap();
    let xs = run(&mut a, &model, body, 15);
    // Half a cycle plus 15 ticks of a 1 s cycle: 0.5 + 15/60 = 0.75.
    assert!((xs[14].x - 3.0).abs() < 1e-5, "{}", xs[14].x);
}

/// A wave over the arm alone leaves the body and leg bit for bit as the
/// base clip leaves them, and moves the arm and hand as the wave says.
#[test]
fn a_mask_leaves_the_other_joints_untouched() {
    let (mut w, [body, arm, hand, leg]) = figure();
    let q = [0.0, 0.0, 0.38268343, 0.9238795];
    clip(
        &mut w,
        "walk",
        &[
            slide(body, &[0.0, 1.0], &[0.0, 0.0, 0.0, 0.0, 0.0, 2.0]),
            slide(leg, &[0.0, 1.0], &[0.0, -1.0, 0.0, 0.0, -1.0, 1.0]),
            slide(arm, &[0.0, 1.0], &[1.0, 2.0, 0.0, 1.0, 2.0, -1.0]),
        ],
    );
    clip(
        &mut w,
        "wave",
        &[
            Keyed {
                node: arm,
                path: "rotation",
                times: &[0.0, 1.0],
                values: &[q, q].concat(),
                kind: "VEC4",
                interpolation: "LINEAR",
            },
            slide(hand, &[0.0, 1.0], &[0.0, -1.0, 0.0, 0.0, -3.0, 0.0]),
        ],
    );
    let model = load(&w, "wave.glb");
    let mut base = Animator::new(&model, HZ);
    base.play(0, Play::clip(0), 0).unwrap();
    let mut waving = Animator::new(&model, HZ);
    waving.play(0, Play::clip(0), 0).unwrap();
    let layer = waving.add_layer(Blend::Override, Some(Mask::subtree(&model, arm)));
    waving.play(layer, Play::clip(1), 0).unwrap();
    for tick in 1..=90 {
        base.tick(&model);
        waving.tick(&model);
        let (b, p) = (base.pose(), waving.pose());
        for n in [body, leg] {
            assert_eq!(
                (b.translations[n], b.rotations[n], b.scales[n]),
                (p.translations[n], p.rotations[n], p.scales[n]),
                "tick {tick} node {n}"
            );
        }
        // The arm: the wave's turn; its place the walk's (the wave does
        // not move it, so the layer leaves it).
        let turn = p.rotations[arm];
        assert!(
            turn.abs_diff_eq(Quat::from_array(q), 1e-6),
            "tick {tick}: {turn}"
        );
        assert_eq!(p.translations[arm], b.translations[arm]);
        let t = (tick - 1) as f32 / 60.0 % 1.0;
        let y = -1.0 - 2.0 * t;
        assert!((p.translations[hand].y - y).abs() < 1e-5, "tick {tick}");
    }
    // Everything but the arm: the same wave changes nothing.
    let mut a = Animator::new(&model, HZ);
    a.play(0, Play::clip(0), 0).unwrap();
    let l = a.add_layer(Blend::Override, Some(Mask::subtree(&model, arm).inverted()));
    a.play(l, Play::clip(1), 0).unwrap();
    base = Animator::new(&model, HZ);
    base.play(0, Play::clip(0), 0).unwrap();
    a.tick(&model);
    base.tick(&model);
    assert_eq!(a.pose().rotations, base.pose().rotations);
    // Half a layer's weight: half the hand's move.
    a.set_weight(l, 0.0).unwrap();
    let l2 = a.add_layer(Blend::Override, None);
    a.play(l2, Play::clip(1).from(0.5), 0).unwrap();
    a.set_weight(l2, 0.5).unwrap();
    a.tick(&model);
    // The base shows 1/60 s (hand at rest, -1); the wave 0.5 s (-2).
    assert!((a.pose().translations[hand].y + 1.5).abs() < 1e-5);
}

/// An additive nod: its change from its own first pose, by the layer's
/// weight, turned onto whatever the base holds.
#[test]
fn an_additive_layer_adds_its_change() {
    let (mut w, [body, arm, ..]) = figure();
    let third = std::f32::consts::FRAC_PI_3;
    let half = Quat::from_rotation_x(third);
    clip(
        &mut w,
        "base",
        &[Keyed {
            node: arm,
            path: "rotation",
            times: &[0.0, 1.0],
            values: &[
                Quat::from_rotation_z(0.5).to_array(),
                Quat::from_rotation_z(0.5).to_array(),
            ]
            .concat(),
            kind: "VEC4",
            interpolation: "LINEAR",
        }],
    );
    clip(
        &mut w,
        "nod",
        &[
            Keyed {
                node: arm,
                path: "rotation",
                times: &[0.0, 1.0],
                values: &[Quat::IDENTITY.to_array(), (half * half).to_array()].concat(),
                kind: "VEC4",
                interpolation: "LINEAR",
            },
            slide(body, &[0.0, 1.0], &[0.0, 0.0, 0.0, 0.0, 3.0, 0.0]),
        ],
    );
    let model = load(&w, "nod.glb");
    let mut a = Animator::new(&model, HZ);
    a.play(0, Play::clip(0), 0).unwrap();
    let nod = a.add_layer(Blend::Additive, None);
    a.play(nod, Play::clip(1).from(0.5), 0).unwrap();
    a.set_weight(nod, 0.5).unwrap();
    a.tick(&model);
    // The nod 0.5 s in: 60° about x, half of it added: 30° after the
    // base's turn; the body half of 1.5 up.
    let want = Quat::from_rotation_z(0.5) * Quat::from_rotation_x(third / 2.0);
    let got = a.pose().rotations[arm];
    assert!(got.angle_between(want) < 1e-4, "{got} for {want}");
    assert!(close(
        a.pose().translations[body],
        Vec3::new(0.0, 0.75, 0.0),
        1e-5
    ));
}

/// Marks at 0.25 s and 0.75 s of a one-second clip fire on the ticks
/// that first reach them: 16 and 46, then each second again (looped);
/// forwards and back (ping-pong); once, then never.
#[test]
fn marks_fire_on_the_ticks_that_reach_them() {
    let (mut w, [body, ..]) = figure();
    clip(&mut w, "step", &[slide(body, &[0.0, 1.0], &[0.0; 6])]);
    let mut model = load(&w, "step.glb");
    model.animations[0].mark(0.25, "left");
    model.animations[0].mark(0.75, "right");
    model.animations[0].mark(0.0, "start");
    let fired = |play: Play, ticks: usize| {
        let mut a = Animator::new(&model, HZ);
        a.play(0, play, 0).unwrap();
        let mut out = Vec::new();
        for k in 1..=ticks {
            a.tick(&model);
            out.extend(a.events().iter().map(|e| (k, e.name.clone())));
        }
        out
    };
    let names = |v: &[(usize, &str)]| -> Vec<(usize, String)> {
        v.iter().map(|(k, n)| (*k, n.to_string())).collect()
    };
    assert_eq!(
        fired(Play::clip(0), 130),
        names(&[
            (1, "start"),
            (16, "left"),
            (46, "right"),
            (61, "start"),
            (76, "left"),
            (106, "right"),
            (121, "start"),
        ])
    );
    // Ping-pong: 1 s forwards, then back down from 1 s to 0 at tick 121.
    assert_eq!(
        fired(Play::clip(0).ping_pong(), 122),
        names(&[
            (1, "start"),
            (16, "left"),
            (46, "right"),
            (76, "right"),
            (106, "left"),
            (121, "start"),
        ])
    );
    assert_eq!(
        fired(Play::clip(0).once(), 200),
        names(&[(1, "start"), (16, "left"), (46, "right")])
    );
    // So fast that a tick passes two seconds of the clip: each mark is
    // reported each time it is passed.
    let fast = fired(Play::clip(0).speed(120.0), 2);
    let on_2 = |name: &str| fast.iter().filter(|e| e == &&(2, name.to_owned())).count();
    assert_eq!((on_2("start"), on_2("left"), on_2("right")), (2, 2, 2));
}

/// The root walks forwards a metre a second while the foot, its child,
/// slides back as fast: with root motion the actor carries the walk,
/// the pose keeps the root where the clip starts, and the foot stays
/// where it was put down; across the loop the actor goes on.
#[test]
fn root_motion_carries_the_actor_and_plants_the_feet() {
    let mut w = Writer::new();
    let foot = w.node(json!({"name": "foot"}));
    let hips = w.node(json!({"name": "hips", "children": [foot]}));
    w.root(hips);
    clip(
        &mut w,
        "walk",
        &[
            slide(hips, &[0.0, 1.0], &[1.0, 0.9, 2.0, 1.0, 1.1, 3.0]),
            slide(foot, &[0.0, 1.0], &[0.0, -0.9, 0.5, 0.0, -1.1, -0.5]),
        ],
    );
    let model = load(&w, "walk.glb");
    let mut a = Animator::new(&model, HZ);
    a.set_root_motion(&model, Some(hips));
    a.play(0, Play::clip(0), 0).unwrap();
    let mut actor = Affine3A::IDENTITY;
    let mut feet = Vec::new();
    for tick in 1..=150 {
        a.tick(&model);
        let motion = a.root_motion();
        if tick == 1 {
            assert_eq!(motion, RootMotion::default(), "nothing walked yet");
        }
        actor *= motion.transform();
        let p = a.pose();
        // Pinned where the clip starts over the ground; the bob kept.
        let t = (tick - 1) as f32 / 60.0 % 1.0;
        assert!(close(
            p.translations[hips],
            Vec3::new(1.0, 0.9 + 0.2 * t, 2.0),
            1e-5
        ));
        let world = actor * Affine3A::from_translation(p.translations[hips]);
        feet.push((world * Affine3A::from_translation(p.translations[foot])).translation);
    }
    // Over the first cycle the foot never moves (z = 2 + 0.5).
    for (k, f) in feet[..60].iter().enumerate() {
        assert!(
            close((*f).into(), Vec3::new(1.0, 0.0, 2.5), 1e-5),
            "tick {}: {f}",
            k + 1
        );
    }
    // 149 ticks walked at a metre a second, wraps and all.
    let went = actor.translation;
    assert!(
        close(went.into(), Vec3::new(0.0, 0.0, 149.0 / 60.0), 1e-4),
        "{went}"
    );
}

/// A root that turns a quarter about +Y in a second while walking its
/// own forward, starting away from the origin: the actor turns and goes
/// with it, and actor times the pinned pose puts the root where the clip
/// has it on every tick.
#[test]
fn root_motion_turns_the_actor() {
    let mut w = Writer::new();
    let hips = w.node(json!({"name": "hips"}));
    w.root(hips);
    let keys: Vec<f32> = (0..=4)
        .flat_map(|i| Quat::from_rotation_y(i as f32 * std::f32::consts::FRAC_PI_8).to_array())
        .collect();
    let times = [0.0, 0.25, 0.5, 0.75, 1.0];
    clip(
        &mut w,
        "turn",
        &[
            Keyed {
                node: hips,
                path: "rotation",
                times: &times,
                values: &keys,
                kind: "VEC4",
                interpolation: "LINEAR",
            },
            slide(hips, &[0.0, 1.0], &[2.0, 1.0, 1.0, 3.0, 1.0, 2.0]),
        ],
    );
    let model = load(&w, "turn.glb");
    let mut a = Animator::new(&model, HZ);
    a.set_root_motion(&model, Some(hips));
    a.play(0, Play::clip(0).once(), 0).unwrap();
    let mut actor = Affine3A::IDENTITY;
    let authored = &model.animations[0];
    for tick in 1..=61 {
        a.tick(&model);
        actor *= a.root_motion().transform();
        let p = a.pose();
        let root = actor * p.local(&model, hips);
        let t = (tick - 1) as f32 / 60.0;
        let want = authored.pose(&model, t)[0].1;
        assert!(
            root.abs_diff_eq(want, 1e-4),
            "tick {tick}: {root:?} for {want:?}"
        );
    }
    let yaw = (actor.transform_vector3(Vec3::Z))
        .x
        .atan2(actor.transform_vector3(Vec3::Z).z);
    assert!((yaw - std::f32::consts::FRAC_PI_2).abs() < 1e-4, "{yaw}");
}

/// A mesh of three morph targets whose weights a channel moves:
/// LINEAR from (0, 0, 0) to (1, 0.5, 0.25) over a second, read and
/// sampled; a spline of weights; and files that lie about them refused.
fn morphing(interpolation: &str, values: &[f32]) -> (Writer, usize) {
    let mut w = Writer::new();
    let pos = w.floats(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0], "VEC3");
    let targets: Vec<Value> = (0..3)
        .map(|k| {
            let mut d = [0.0f32; 9];
            d[k * 3 + 2] = 1.0;
            json!({"POSITION": w.floats(&d, "VEC3")})
        })
        .collect();
    w.doc["meshes"] = json!([{"primitives": [{"attributes": {"POSITION": pos},
        "targets": targets}], "weights": [0.1, 0.2, 0.3]}]);
    let face = w.node(json!({"name": "face", "mesh": 0}));
    w.root(face);
    clip(
        &mut w,
        "smile",
        &[Keyed {
            node: face,
            path: "weights",
            times: &[0.0, 1.0],
            values,
            kind: "SCALAR",
            interpolation,
        }],
    );
    (w, face)
}

#[test]
fn morph_weights_are_read_and_sampled() {
    let (w, face) = morphing("LINEAR", &[0.0, 0.0, 0.0, 1.0, 0.5, 0.25]);
    let model = load(&w, "smile.glb");
    assert_eq!(model.meshes[0].weights, [0.1, 0.2, 0.3]);
    let Property::Weights(keys) = &model.animations[0].channels[0].property else {
        panic!("a weights channel");
    };
    assert_eq!(keys.targets, 3);
    let mut a = Animator::new(&model, HZ);
    assert_eq!(
        a.pose().weights(face),
        [0.1, 0.2, 0.3],
        "at rest: the file's"
    );
    a.play(0, Play::clip(0).once(), 0).unwrap();
    let mut at = Vec::new();
    for _ in 0..61 {
        a.tick(&model);
        at.push(a.pose().weights(face).to_vec());
    }
    assert_eq!(at[0], [0.0, 0.0, 0.0]);
    let half = &at[30];
    for (g, w) in half.iter().zip([0.5, 0.25, 0.125]) {
        assert!((g - w).abs() < 1e-6, "{half:?}");
    }
    assert_eq!(at[60], [1.0, 0.5, 0.25]);
    // Cross-faded from rest over two ticks: halfway between.
    let mut a = Animator::new(&model, HZ);
    a.play(0, Play::clip(0).from(1.0).once(), 2).unwrap();
    a.tick(&model);
    for (g, w) in a.pose().weights(face).iter().zip([0.55, 0.35, 0.275]) {
        assert!((g - w).abs() < 1e-6);
    }

    // A spline: in-tangents, values, out-tangents, three targets each.
    #[rustfmt::skip]
    let spline = [
        0.0, 0.0, 0.0,  0.0, 0.0, 0.0,  2.0, 0.0, 0.0,
        0.0, 0.0, 0.0,  1.0, 1.0, 1.0,  0.0, 0.0, 0.0,
    ];
    let (w, face) = morphing("CUBICSPLINE", &spline);
    let model = load(&w, "spline.glb");
    let mut a = Animator::new(&model, HZ);
    a.play(0, Play::clip(0), 0).unwrap();
    for _ in 0..31 {
        a.tick(&model);
    }
    // s = 0.5: target 0 is 0·h00 + 2·h10 + 1·h01 = 0.25 + 0.5; the
    // others 0.5.
    let got = a.pose().weights(face);
    for (g, w) in got.iter().zip([0.75, 0.5, 0.5]) {
        assert!((g - w).abs() < 1e-6, "{got:?}");
    }
}

fn refused(w: &Writer, name: &str) -> String {
    match Model::from_bytes(&w.glb(), name, None) {
        Err(e @ ModelError::Data { .. }) => e.to_string(),
        other => panic!("not refused: {other:?}"),
    }
}

/// Weight channels that lie are refused naming the file and channel:
/// too few values for the targets, weights that are not numbers, and a
/// million morph targets whose weights the buffer does not hold; so is
/// a model whose nodes together would hold too many weights.
#[test]
fn lying_morph_channels_are_refused() {
    let (w, _) = morphing("LINEAR", &[0.0, 0.0, 1.0, 0.5]);
    assert_eq!(
        refused(&w, "short.glb"),
        "short.glb: animation 0 channel 0: 4 values for 2 keys (3 a key)"
    );
    let (w, _) = morphing("LINEAR", &[0.0, 0.0, 0.0, 1.0, f32::NAN, 0.25]);
    assert_eq!(
        refused(&w, "nan.glb"),
        "nan.glb: animation 0 channel 0: a weight is not finite"
    );
    // A million targets, all naming one accessor of zeros, and a
    // weights output that claims two million weights it does not have.
    let (mut w, _) = morphing("LINEAR", &[0.0; 6]);
    let zeros = w.doc["meshes"][0]["primitives"][0]["targets"][0].clone();
    w.doc["meshes"][0]["primitives"][0]["targets"] = json!(vec![zeros; 1_000_000]);
    w.doc["meshes"][0]["weights"] = json!([]);
    let out = w.doc["animations"][0]["samplers"][0]["output"]
        .as_u64()
        .unwrap() as usize;
    w.doc["accessors"][out]["count"] = json!(2_000_000);
    let msg = refused(&w, "million.glb");
    assert!(
        msg.starts_with("million.glb: animation 0 channel 0: accessor"),
        "{msg}"
    );
    // Read, the million targets' weights are a pose's; seventeen nodes
    // showing them pass the bound.
    w.doc["animations"] = json!([]);
    let model = Model::from_bytes(&w.glb(), "million.glb", None).unwrap();
    assert_eq!(model.meshes[0].weights.len(), 1_000_000);
    for i in 0..17 {
        let n = w.node(json!({"name": format!("copy{i}"), "mesh": 0}));
        w.root(n);
    }
    assert_eq!(
        refused(&w, "copies.glb"),
        "copies.glb: its nodes hold more than 16777216 morph weights"
    );
}

/// Everything at once for 10,000 ticks, twice: a blend space whose
/// parameter a sine drives, cross-fades every 700 ticks, a masked wave,
/// an additive nod, root motion and morph weights. The pose, world
/// transforms and root motion hash the same bit for bit each tick.
#[test]
fn a_long_run_repeats_bit_for_bit() {
    let (mut w, [body, arm, hand, leg]) = figure();
    let mesh = w.doc["meshes"].as_array().unwrap().len();
    let pos = w.floats(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0], "VEC3");
    let up = w.floats(&[0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0], "VEC3");
    w.doc["meshes"] = json!([{"primitives": [{"attributes": {"POSITION": pos},
        "targets": [{"POSITION": up}, {"POSITION": up}]}]}]);
    w.doc["nodes"][hand]["mesh"] = json!(mesh);
    let q = |a: f32| Quat::from_rotation_x(a).to_array();
    clip(
        &mut w,
        "idle",
        &[slide(leg, &[0.0, 1.3], &[0.0, -1.0, 0.0, 0.0, -0.9, 0.1])],
    );
    clip(
        &mut w,
        "walk",
        &[
            slide(body, &[0.0, 0.9], &[0.0, 0.0, 0.0, 0.1, 0.0, 1.3]),
            Keyed {
                node: leg,
                path: "rotation",
                times: &[0.0, 0.45, 0.9],
                values: &[q(-0.5), q(0.5), q(-0.5)].concat(),
                kind: "VEC4",
                interpolation: "LINEAR",
            },
        ],
    );
    clip(
        &mut w,
        "wave",
        &[
            Keyed {
                node: arm,
                path: "rotation",
                times: &[0.0, 0.7],
                values: &[q(0.0), q(1.2)].concat(),
                kind: "VEC4",
                interpolation: "LINEAR",
            },
            Keyed {
                node: hand,
                path: "weights",
                times: &[0.0, 0.35, 0.7],
                values: &[0.0, 1.0, 1.0, 0.0, 0.0, 1.0],
                kind: "SCALAR",
                interpolation: "LINEAR",
            },
        ],
    );
    let mut model = load(&w, "all.glb");
    model.animations[1].mark(0.2, "step");
    let hash_run = || {
        use std::hash::{Hash, Hasher};
        let mut a = Animator::new(&model, HZ);
        a.set_root_motion(&model, Some(body));
        let space = BlendSpace::new(&[(0.0, 0), (1.0, 1)]);
        a.play(0, space.clone(), 0).unwrap();
        let wave = a.add_layer(Blend::Override, Some(Mask::subtree(&model, arm)));
        a.play(wave, Play::clip(2).ping_pong(), 0).unwrap();
        let nod = a.add_layer(Blend::Additive, None);
        a.play(nod, Play::clip(0).speed(0.7), 0).unwrap();
        a.set_weight(nod, 0.3).unwrap();
        let mut h = std::collections::hash_map::DefaultHasher::new();
        let mut world = Vec::new();
        let mut steps = 0;
        for tick in 0..10_000u32 {
            if tick % 700 == 350 {
                a.play(0, Play::clip(tick as usize % 2), 20).unwrap();
            } else if tick % 700 == 0 && tick > 0 {
                a.play(0, space.clone(), 30).unwrap();
            }
            a.set_parameter(0, (tick as f32 * 0.01).sin() * 0.5 + 0.5)
                .unwrap();
            a.tick(&model);
            steps += a.events().len();
            let p = a.pose();
            p.world_into(&model, Affine3A::IDENTITY, &mut world);
            for v in p.translations.iter().chain(&p.scales) {
                v.to_array().map(f32::to_bits).hash(&mut h);
            }
            for r in &p.rotations {
                r.to_array().map(f32::to_bits).hash(&mut h);
            }
            for m in &world {
                m.to_cols_array().map(f32::to_bits).hash(&mut h);
            }
            p.all_weights()
                .iter()
                .map(|w| w.to_bits())
                .for_each(|b| b.hash(&mut h));
            let rm = a.root_motion();
            (
                rm.translation.to_array().map(f32::to_bits),
                rm.yaw.to_bits(),
            )
                .hash(&mut h);
        }
        (h.finish(), steps)
    };
    let (first, steps) = hash_run();
    assert!(steps > 50, "{steps} steps");
    assert_eq!(hash_run(), (first, steps));
}

/// On segments: every node of the instance takes its pose, and a node a
/// clip lets go of (faded out) goes back to where the file has it.
#[test]
fn a_pose_on_segments_lets_go_of_what_no_clip_moves() {
    use zoetrope::DisplayFile;
    use zoetrope::model::ModelMeshes;
    let (mut w, [body, _, _, leg]) = figure();
    slide_x(&mut w, "sway", body, 1.0, 3.0, 3.0);
    clip(
        &mut w,
        "kick",
        &[slide(leg, &[0.0, 1.0], &[0.0, -1.0, 1.0, 0.0, -1.0, 1.0])],
    );
    let model = load(&w, "letgo.glb");
    let mut file = DisplayFile::new();
    let root = Affine3A::from_translation(Vec3::new(0.0, 0.0, -5.0));
    ModelMeshes::default()
        .instantiate(&model, &mut file, "m", root)
        .unwrap();
    let mut a = Animator::new(&model, HZ);
    a.play(0, Play::clip(0), 0).unwrap();
    a.tick(&model);
    a.pose().apply(&model, &mut file, "m", root).unwrap();
    let at = |file: &DisplayFile, name: &str| -> Vec3 {
        file.row(name)
            .unwrap()
            .attributes
            .transform
            .translation
            .into()
    };
    assert_eq!(at(&file, "m/body"), Vec3::new(3.0, 0.0, -5.0));
    a.play(0, Play::clip(1), 0).unwrap();
    a.tick(&model);
    a.pose().apply(&model, &mut file, "m", root).unwrap();
    assert_eq!(at(&file, "m/body"), Vec3::new(0.0, 0.0, -5.0), "back");
    assert_eq!(at(&file, "m/leg"), Vec3::new(0.0, -1.0, 1.0));
}

/// A script starts a clip: its `PLAY "hero", "kick"` statement's event,
/// handed to the animator by name; and a key-frame `Track` drives a
/// layer's weight tick by tick.
#[test]
fn a_script_plays_a_clip_and_a_track_drives_a_weight() {
    use zoetrope::anim::{Ease, Script, ScriptEvent, Track};
    let (mut w, [body, _, _, leg]) = figure();
    slide_x(&mut w, "sway", body, 1.0, 3.0, 3.0);
    clip(
        &mut w,
        "kick",
        &[slide(leg, &[0.0, 1.0], &[0.0, -1.0, 2.0, 0.0, -1.0, 2.0])],
    );
    let model = load(&w, "script.glb");
    let script = Script::parse("hero.script", "10, 20 PLAY \"hero\", \"kick\"\n").unwrap();
    let mut a = Animator::new(&model, HZ);
    a.play(0, Play::clip(0), 0).unwrap();
    let layer = a.add_layer(Blend::Override, None);
    // The weight of the upper layer: 0 to 1 over ticks 10 to 30.
    let weight = Track::new()
        .key(10, 0.0f32, Ease::Linear)
        .key(30, 1.0, Ease::Linear);
    let mut legs = Vec::new();
    for frame in 0..40u32 {
        for event in script.events(frame) {
            if let ScriptEvent::Play { object, clip } = event {
                assert_eq!(object, "hero");
                a.play_named(&model, layer, &clip, 0).unwrap();
            }
        }
        a.set_weight(layer, weight.sample(f64::from(frame)).unwrap_or(0.0))
            .unwrap();
        a.tick(&model);
        legs.push(a.pose().translations[leg].z);
    }
    // Nothing before tick 10; then the kick at the track's weight: a
    // quarter of the way at frame 15, whole from frame 30.
    assert!(legs[..10].iter().all(|&z| z == 0.0), "{legs:?}");
    assert!((legs[15] - 0.5).abs() < 1e-5, "{}", legs[15]);
    assert!(legs[30..].iter().all(|&z| (z - 2.0).abs() < 1e-5));
}
