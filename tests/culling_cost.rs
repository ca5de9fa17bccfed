//! Occlusion culling never costs where it cannot pay: a frame with no
//! opaque sprite skips it, and after frames that drop nothing it rests,
//! trying one frame in sixteen; the picture is the same either way.

mod support;

use support::{H, Scene, W};
use zoetrope::glam::{UVec2, Vec2};
use zoetrope::{Color, Offscreen, Primitive, Sprite};

fn stats(s: &mut Scene) -> zoetrope::FrameStats {
    let size = UVec2::new(W, H);
    let target = Offscreen::new(&s.gpu, size);
    s.renderer.render(&s.file, &s.camera, target.view(), size)
}

#[test]
fn culling_runs_only_where_it_can_pay() {
    let mut s = Scene::new(Color::BLACK);
    s.renderer.occlusion_culling = true;
    let glass = s
        .renderer
        .add_image(&[255, 255, 255, 128].repeat(4), UVec2::splat(2))
        .unwrap();
    let wall = s
        .renderer
        .add_image(&[90, 90, 90, 255].repeat(4), UVec2::splat(2))
        .unwrap();
    let sprite =
        |image, x: f32| Primitive::Sprite(Sprite::new(image, Vec2::new(x, 8.0), Vec2::splat(16.0)));

    // Translucent only: nothing can hide anything, so no walk.
    s.segment("glass", vec![sprite(glass, 4.0), sprite(glass, 8.0)]);
    let st = stats(&mut s);
    assert_eq!((st.culled, st.culling_ran), (0, false));
    assert_eq!(st.cull_time, std::time::Duration::ZERO);

    // A soft-edged sprite hides what lies under its opaque middle: a
    // 4x4 image opaque but for a translucent rim, drawn 32 wide, hides a
    // 16-wide pane of glass inside its middle 16 but not one a pixel off.
    let mut soft = [255u8, 255, 255, 100].repeat(16);
    for t in [5, 6, 9, 10] {
        soft[t * 4 + 3] = 255;
    }
    let soft = s.renderer.add_image(&soft, UVec2::splat(4)).unwrap();
    let over = Primitive::Sprite(Sprite::new(soft, Vec2::new(4.0, 0.0), Vec2::splat(32.0)));
    for (x, culled) in [(12.0, 1), (11.0, 0), (13.0, 0)] {
        s.file.delete("glass").unwrap();
        let _ = s.file.delete("soft");
        s.segment("glass", vec![sprite(glass, x)]);
        s.segment("soft", vec![over.clone()]);
        assert_eq!(stats(&mut s).culled, culled, "glass at {x}");
    }
    s.file.delete("soft").unwrap();
    s.file.delete("glass").unwrap();
    s.segment("glass", vec![sprite(glass, 4.0), sprite(glass, 8.0)]);

    // An opaque sprite over the glass: it is looked for, and found.
    s.segment("wall", vec![sprite(wall, 4.0)]);
    let st = stats(&mut s);
    assert_eq!((st.culled, st.culling_ran), (1, true));

    // Opaque sprites hiding nothing: eight fruitless frames, then culling
    // rests but for one frame in sixteen. The renderer has drawn five
    // frames so far, so these are its frames 6 to 45: culling runs on 6
    // to 13, then rests until frames 16 and 32.
    s.file.delete("glass").unwrap();
    let ran: Vec<usize> = (6..46).filter(|_| stats(&mut s).culling_ran).collect();
    assert_eq!(ran, [6, 7, 8, 9, 10, 11, 12, 13, 16, 32]);
}
