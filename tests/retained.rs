//! The retained display list: a renderer that keeps last frame's encoding
//! and uploads only what changed draws exactly what a fresh one draws.
//! Random edits between frames — moves, tints, highlights, replacements of
//! the same and of other sizes, hiding, reordering, creating, deleting —
//! and after each, the retained frame's instances, vertices, batches,
//! counts and pixels equal a fresh encoding's. Plus what it saves: an
//! unchanged frame uploads no instance, a moved segment only its own.

mod support;

use std::cell::RefCell;

use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use support::{H, W};
use zoetrope::glam::{Affine3A, UVec2, Vec2, Vec3};
use zoetrope::{
    Camera2d, Color, DisplayFile, Gpu, ImageId, MeshId, Offscreen, Primitive, Renderer, Sprite,
};
use zoetrope::{Light, LightKind};

const NAMES: [&str; 5] = ["a", "b", "c", "d", "e"];

#[derive(Clone, Debug)]
enum Edit {
    Move(usize, i8, i8),
    Tint(usize, u8),
    Highlight(usize, bool),
    Replace(usize, u8, u8),
    Visible(usize, bool),
    Priority(usize, i8),
    Delete(usize),
    Create(usize, u8),
    /// A tick starts; frames are drawn this far (of 255) past it.
    Tick(u8),
}

fn edit() -> impl Strategy<Value = Edit> {
    let n = 0..NAMES.len();
    prop_oneof![
        4 => (n.clone(), -20i8..20, -20i8..20).prop_map(|(i, x, y)| Edit::Move(i, x, y)),
        1 => (n.clone(), any::<u8>()).prop_map(|(i, a)| Edit::Tint(i, a)),
        1 => (n.clone(), any::<bool>()).prop_map(|(i, h)| Edit::Highlight(i, h)),
        3 => (n.clone(), 0u8..4, 0u8..3).prop_map(|(i, s, p)| Edit::Replace(i, s, p)),
        1 => (n.clone(), any::<bool>()).prop_map(|(i, v)| Edit::Visible(i, v)),
        1 => (n.clone(), -3i8..3).prop_map(|(i, p)| Edit::Priority(i, p)),
        1 => n.clone().prop_map(Edit::Delete),
        1 => (n, 0u8..4).prop_map(|(i, s)| Edit::Create(i, s)),
        2 => any::<u8>().prop_map(Edit::Tick),
    ]
}

/// `sprites` sprites and `polygons` triangles, placed by `seed`.
fn content(image: ImageId, sprites: u8, polygons: u8, seed: usize) -> Vec<Primitive> {
    let at = |k: usize| {
        Vec2::new(
            ((seed * 13 + k * 17) % 80) as f32,
            ((seed * 7 + k * 11) % 50) as f32,
        )
    };
    let mut prims: Vec<Primitive> = (0..sprites as usize)
        .map(|k| Primitive::Sprite(Sprite::new(image, at(k), Vec2::splat(12.0))))
        .collect();
    prims.extend((0..polygons as usize).map(|k| {
        let p = at(k + 5);
        Primitive::polygon(
            vec![p, p + Vec2::new(14.0, 2.0), p + Vec2::new(4.0, 12.0)],
            Color::rgba(200, 80 + k as u8 * 40, 60, if k == 1 { 160 } else { 255 }),
        )
    }));
    // Meshes and lights too: the 3D pass's lists are retained as well
    // (no 3D camera here, so they are gathered, not drawn).
    if sprites.is_multiple_of(2) {
        prims.push(Primitive::Mesh {
            mesh: MeshId(seed as u32 % 3),
            transform: Affine3A::from_translation(Vec3::new(seed as f32, 1.0, 0.0)),
            tint: Color::rgba(255, 200, 255, 255),
        });
    }
    if polygons > 1 {
        prims.push(Primitive::Light(Light::new(LightKind::Point, seed as f32)));
    }
    prims
}

fn apply(file: &mut DisplayFile, image: ImageId, e: &Edit) {
    let _ = match *e {
        Edit::Move(i, x, y) => file.set_transform(
            NAMES[i],
            Affine3A::from_translation(Vec3::new(x as f32, y as f32, 0.0)),
        ),
        Edit::Tint(i, a) => file.set_tint(NAMES[i], Color::rgba(255, 255, 255, a)),
        Edit::Highlight(i, h) => file.set_highlighting(NAMES[i], h),
        Edit::Replace(i, s, p) => file
            .replace_with(NAMES[i], content(image, s, p, i + s as usize))
            .map(drop),
        Edit::Visible(i, v) => file.set_visibility(NAMES[i], v),
        Edit::Priority(i, p) => file.set_priority(NAMES[i], p as i32),
        Edit::Delete(i) => file.delete(NAMES[i]),
        Edit::Create(i, s) => file
            .replace_with(NAMES[i], content(image, s, 1, i))
            .map(drop),
        Edit::Tick(_) => {
            file.begin_tick();
            Ok(())
        }
    };
}

struct Rig {
    gpu: Gpu,
    kept: Renderer,
    image: ImageId,
    camera: Camera2d,
    target: Offscreen,
    alpha: f32,
}

fn renderer(gpu: &Gpu, alpha: f32) -> (Renderer, ImageId) {
    let mut r = Renderer::new(gpu, zoetrope::render::OFFSCREEN_FORMAT);
    r.alpha = alpha;
    // Culling rewrites the instance list; the retained path is what is
    // under test here (the culled path has its own tests).
    r.occlusion_culling = false;
    let card: Vec<u8> = (0..16)
        .flat_map(|i| {
            [
                40 + i as u8 * 12,
                200 - i as u8 * 9,
                90,
                if i == 5 { 0 } else { 255 },
            ]
        })
        .collect();
    let image = r.add_image(&card, UVec2::splat(4)).unwrap();
    (r, image)
}

impl Rig {
    fn new() -> Rig {
        let gpu = Gpu::headless().expect("a graphics adapter (install mesa-vulkan-drivers)");
        let (kept, image) = renderer(&gpu, 1.0);
        let target = Offscreen::new(&gpu, UVec2::new(W, H));
        Rig {
            kept,
            image,
            camera: Camera2d::new(W as f32, H as f32),
            target,
            gpu,
            alpha: 1.0,
        }
    }

    fn draw(&mut self, renderer_is_fresh: bool, file: &DisplayFile) -> image::RgbaImage {
        let size = UVec2::new(W, H);
        if renderer_is_fresh {
            let (mut fresh, _) = renderer(&self.gpu, self.alpha);
            fresh.render(file, &self.camera, self.target.view(), size);
        } else {
            self.kept
                .render(file, &self.camera, self.target.view(), size);
        }
        self.target.read(&self.gpu).unwrap()
    }
}

#[test]
fn retained_frames_equal_fresh_ones() {
    let rig = RefCell::new(Rig::new());
    let mut runner = TestRunner::new(Config {
        cases: 48,
        ..Config::default()
    });
    runner
        .run(&prop::collection::vec(edit(), 1..24), |edits| {
            let mut rig = rig.borrow_mut();
            let image = rig.image;
            let mut file = DisplayFile::new();
            for (i, name) in NAMES.iter().enumerate() {
                file.replace_with(name, content(image, 2, 1, i)).unwrap();
            }
            // Two of them drawn between ticks: their drawn transform changes
            // with alpha while their revision does not.
            file.set_interpolated("a", true).unwrap();
            file.set_interpolated("c", true).unwrap();
            rig.alpha = 1.0;
            for (step, e) in edits.iter().enumerate() {
                apply(&mut file, image, e);
                if let Edit::Tick(a) = *e {
                    rig.alpha = f32::from(a) / 255.0;
                }
                rig.kept.alpha = rig.alpha;
                let kept = rig.draw(false, &file);
                let fresh_frame = {
                    let (mut fresh, _) = renderer(&rig.gpu, rig.alpha);
                    let f = fresh.encode(&file);
                    (
                        f.sprites().to_vec(),
                        f.shapes().to_vec(),
                        f.batches().to_vec(),
                        f.stats(),
                        f.meshes().to_vec(),
                        f.lights().to_vec(),
                    )
                };
                let k = rig.kept.encode(&file);
                prop_assert_eq!(k.meshes(), &fresh_frame.4, "step {}: {:?}", step, e);
                prop_assert_eq!(k.lights(), &fresh_frame.5, "step {}", step);
                prop_assert_eq!(k.sprites(), &fresh_frame.0, "step {}: {:?}", step, e);
                prop_assert_eq!(k.shapes(), &fresh_frame.1, "step {}", step);
                prop_assert_eq!(k.batches(), &fresh_frame.2, "step {}", step);
                prop_assert_eq!(k.stats(), fresh_frame.3, "step {}", step);
                let fresh = rig.draw(true, &file);
                prop_assert!(kept == fresh, "step {}: pixels differ after {:?}", step, e);
            }
            Ok(())
        })
        .unwrap();
}

/// What goes up: everything on the first frame, nothing when nothing
/// changed, one moved segment's instances when it moved.
#[test]
fn uploads_follow_changes() {
    let mut rig = Rig::new();
    let image = rig.image;
    let mut file = DisplayFile::new();
    for (i, name) in NAMES.iter().enumerate() {
        file.replace_with(name, content(image, 10, 0, i)).unwrap();
    }
    let size = UVec2::new(W, H);
    let frame = |rig: &mut Rig, file: &DisplayFile| {
        rig.kept
            .render(file, &rig.camera, rig.target.view(), size)
            .bytes_uploaded
    };
    let instance = std::mem::size_of::<zoetrope::render::bench::SpriteInstance>() as u64;
    let view = 128; // the camera's and the screen layer's matrices, every frame
    assert_eq!(frame(&mut rig, &file), 50 * instance + view);
    assert_eq!(frame(&mut rig, &file), view, "nothing changed");
    file.set_transform("c", Affine3A::from_translation(Vec3::X))
        .unwrap();
    assert_eq!(frame(&mut rig, &file), 10 * instance + view, "c moved");
    // "b" grows: it and everything drawn after it go up.
    file.replace_with("b", content(image, 11, 0, 1)).unwrap();
    assert_eq!(frame(&mut rig, &file), 41 * instance + view, "b grew");
    assert_eq!(frame(&mut rig, &file), view);
}

/// Children of a parent changed last all carry its revision: one hidden,
/// the next takes its place in the order with the same revision and
/// transform, and must still be drawn as itself, not as the one before.
#[test]
fn a_sibling_in_a_hidden_siblings_place_is_drawn_as_itself() {
    let mut rig = Rig::new();
    let image = rig.image;
    let mut file = DisplayFile::new();
    file.put("parent", []);
    file.put("a", content(image, 3, 0, 1));
    file.put("b", content(image, 3, 0, 4));
    file.set_parent("a", Some("parent")).unwrap();
    file.set_parent("b", Some("parent")).unwrap();
    rig.draw(false, &file);
    file.set_transform(
        "parent",
        Affine3A::from_translation(Vec3::new(5.0, 3.0, 0.0)),
    )
    .unwrap();
    rig.draw(false, &file);
    file.set_visibility("a", false).unwrap();
    let kept = rig.draw(false, &file);
    let (mut fresh, _) = renderer(&rig.gpu, 1.0);
    assert_eq!(
        rig.kept.encode(&file).sprites(),
        fresh.encode(&file).sprites()
    );
    assert!(kept == rig.draw(true, &file), "pixels differ");
}
