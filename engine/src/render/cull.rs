//! Occlusion culling of an encoded frame: sprites that nearer opaque
//! sprites hide entirely are dropped before the rasterizer pays for them
//! (see `Renderer::occlusion_culling` for when it is worth it).

use glam::{Affine2, UVec2, Vec2};

use super::encode::{Frame, axis_aligned, span};
use super::interior;
use super::occlusion::PixelRect;
use crate::view::Viewport;

impl Frame {
    /// Drops the sprites that nearer opaque sprites hide entirely, for a
    /// `target`-sized surface where `to_pixels` maps world to pixels and
    /// only `viewport` is drawn; the picture does not change. Sprites are
    /// visited nearest first; an axis-aligned one marks the pixels its
    /// opaque interior covers (all of them for an opaque image), and a
    /// sprite all of whose pixels are marked is dropped.
    /// Batches left empty go, and neighbours that meet merge. Returns the
    /// number dropped.
    pub fn cull_hidden(&mut self, to_pixels: &Affine2, target: UVec2, viewport: Viewport) -> u32 {
        let mut mask = std::mem::take(&mut self.occlusion);
        let mut keep = std::mem::take(&mut self.keep);
        mask.reset(target);
        let clip = PixelRect::touched(
            viewport.origin,
            viewport.origin + viewport.size,
            mask.bounds(),
        );
        keep.clear();
        keep.resize(self.sprites.len(), true);
        // Occluders stay, hidden or not: the shadow mask draws them (a
        // shadow falls from behind a wall too), from ranges remapped
        // below.
        let mut casting = std::mem::take(&mut self.casting);
        casting.clear();
        casting.resize(self.sprites.len(), false);
        for b in self.shadow_batches.iter().filter(|b| b.kind.is_sprites()) {
            if let Some(c) = casting.get_mut(b.range.start as usize..b.range.end as usize) {
                c.fill(true);
            }
        }
        let m = to_pixels.matrix2;
        let mut culled = 0;
        // The screen layer is drawn through another matrix and over
        // everything: its sprites are neither hidden nor hiding here.
        for b in self
            .batches
            .iter()
            .rev()
            .filter(|b| b.kind.is_sprites() && !b.screen)
        {
            for i in b.range.clone().rev() {
                let s = &self.sprites[i as usize];
                let o = to_pixels.transform_point2(Vec2::from(s.origin));
                let (ex, ey) = (m * Vec2::from(s.axis_x), m * Vec2::from(s.axis_y));
                let (lo, hi) = span(o, ex, ey, [0.0, 0.0, 1.0, 1.0]);
                if !casting[i as usize] && mask.covered(PixelRect::touched(lo, hi, clip)) {
                    keep[i as usize] = false;
                    culled += 1;
                } else if !interior::is_empty(s.interior) && axis_aligned(ex, ey) {
                    let (lo, hi) = span(o, ex, ey, s.interior.map(|f| f as f32 / 255.0));
                    mask.cover(PixelRect::inside(lo, hi, clip));
                }
            }
        }
        if culled > 0 {
            let old = std::mem::replace(&mut self.batches, std::mem::take(&mut self.spare_batches));
            let mut moved_to = std::mem::take(&mut self.moved_to);
            moved_to.clear();
            moved_to.resize(self.sprites.len(), u32::MAX);
            let mut write = 0;
            for b in &old {
                if !b.kind.is_sprites() {
                    self.extend_batch(b.kind, b.screen, b.range.clone());
                    continue;
                }
                let start = write;
                for i in b.range.clone() {
                    if keep[i as usize] {
                        moved_to[i as usize] = write;
                        self.sprites[write as usize] = self.sprites[i as usize];
                        write += 1;
                    }
                }
                self.extend_batch(b.kind, b.screen, start..write);
            }
            self.sprites.truncate(write as usize);
            // Nothing of a shadow batch was dropped and the order kept,
            // so each moves whole.
            for b in self
                .shadow_batches
                .iter_mut()
                .filter(|b| b.kind.is_sprites())
            {
                let start = moved_to
                    .get(b.range.start as usize)
                    .copied()
                    .unwrap_or(u32::MAX);
                b.range = if start == u32::MAX {
                    0..0
                } else {
                    start..start + b.range.len() as u32
                };
            }
            self.shadow_batches.retain(|b| !b.range.is_empty());
            self.moved_to = moved_to;
            self.spare_batches = old;
            self.spare_batches.clear();
            // The instances moved: all of them go up, and the next frame
            // starts from scratch.
            self.retained.source = None;
            self.changed_sprites = (write > 0).then_some(0..write);
        }
        self.occlusion = mask;
        self.keep = keep;
        self.casting = casting;
        self.stats.culled = culled;
        self.count();
        culled
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::primitive::ImageId;
    use crate::primitive::{Color, Primitive, Sprite};
    use crate::render::batch::{Batch, BatchKind, SpriteInstance};
    use crate::render::images::AtlasKind;
    use crate::render::images::{Coverage, Images};
    use crate::segment::DisplayFile;
    use crate::view::Camera2d;

    const SIZE: UVec2 = UVec2::new(200, 100);

    /// An opaque and a translucent 8x8 image.
    fn images() -> (Images, ImageId, ImageId) {
        let (images, opaque, glass, _) = images_and_disc();
        (images, opaque, glass)
    }

    /// Those and a translucent "disc" opaque in its middle: texels 2..6
    /// across, 1..7 down.
    fn images_and_disc() -> (Images, ImageId, ImageId, ImageId) {
        let mut images = Images::default();
        let mut add = |coverage, interior| {
            images
                .reserve(
                    AtlasKind::Rgba,
                    UVec2::splat(8),
                    UVec2::splat(8),
                    coverage,
                    interior,
                    0,
                )
                .unwrap()
                .0
        };
        let opaque = add(Coverage::Opaque, interior::WHOLE);
        let glass = add(Coverage::Translucent, [0; 4]);
        let disc = add(Coverage::Translucent, [64, 32, 191, 223]);
        (images, opaque, glass, disc)
    }

    /// Sprites (image, x, y, w, h) back to front, one segment; encoded and
    /// culled under `camera` on a `SIZE` target.
    fn cull(
        images: &Images,
        camera: &Camera2d,
        sprites: &[(ImageId, f32, f32, f32, f32)],
    ) -> Frame {
        let mut file = DisplayFile::new();
        file.create("s").unwrap();
        file.extend(sprites.iter().map(|&(image, x, y, w, h)| {
            Primitive::Sprite(Sprite::new(image, Vec2::new(x, y), Vec2::new(w, h)))
        }))
        .unwrap();
        file.close().unwrap();
        let mut frame = Frame::default();
        frame.encode(&file, images);
        frame.cull_hidden(&camera.pixels_from_world(SIZE), SIZE, camera.viewport(SIZE));
        frame
    }

    fn camera() -> Camera2d {
        Camera2d::new(SIZE.x as f32, SIZE.y as f32)
    }

    /// A hidden translucent sprite goes, and the opaque batches either
    /// side of it meet and merge into one draw.
    #[test]
    fn hidden_sprites_go_and_batches_merge() {
        let (images, opaque, glass) = images();
        let f = cull(
            &images,
            &camera(),
            &[
                (opaque, 0.0, 0.0, 10.0, 10.0),
                (glass, 50.0, 50.0, 10.0, 10.0),
                (opaque, 100.0, 0.0, 10.0, 10.0),
                (opaque, 45.0, 45.0, 20.0, 20.0),
            ],
        );
        assert_eq!(f.stats.culled, 1);
        assert_eq!(f.sprites.len(), 3);
        assert_eq!(
            f.batches,
            [Batch {
                kind: BatchKind::SpritesOpaque,
                range: 0..3,
                screen: false,
            }]
        );
        assert_eq!((f.stats.draw_calls, f.stats.instances), (1, 3));
        assert_eq!(f.sprites[1].origin, [100.0, 0.0], "order kept");
    }

    /// Two opaque halves hide what is behind both; neither alone does.
    #[test]
    fn a_union_of_occluders_hides() {
        let (images, opaque, _) = images();
        let back = (opaque, 2.0, 2.0, 16.0, 16.0);
        let left = (opaque, 0.0, 0.0, 10.0, 20.0);
        let right = (opaque, 10.0, 0.0, 10.0, 20.0);
        assert_eq!(
            cull(&images, &camera(), &[back, left, right]).stats.culled,
            1
        );
        assert_eq!(cull(&images, &camera(), &[back, left]).stats.culled, 0);
    }

    /// A sprite showing one column of pixels, or behind glass, stays.
    #[test]
    fn partly_visible_and_behind_glass_stay() {
        let (images, opaque, glass) = images();
        let back = (opaque, 0.0, 0.0, 20.0, 20.0);
        let c = camera();
        assert_eq!(
            cull(&images, &c, &[back, (opaque, 1.0, 0.0, 20.0, 20.0)])
                .stats
                .culled,
            0
        );
        assert_eq!(
            cull(&images, &c, &[back, (glass, 0.0, 0.0, 20.0, 20.0)])
                .stats
                .culled,
            0
        );
        assert_eq!(
            cull(&images, &c, &[back, (opaque, -1.0, -1.0, 22.0, 22.0)])
                .stats
                .culled,
            1
        );
    }

    /// Off the pixel grid the test is exact: an occluder ending at 10.3
    /// covers pixel 9 (centre 9.5) but not pixel 10 (centre 10.5), so a
    /// sprite ending at 10.6 still shows there; one ending at 10.4 does not
    /// reach pixel 10's centre and is hidden.
    #[test]
    fn fractional_edges_are_exact() {
        let (images, opaque, _) = images();
        let c = camera();
        let front = (opaque, 0.0, 0.0, 10.3, 10.0);
        assert_eq!(
            cull(&images, &c, &[(opaque, 0.0, 0.0, 10.6, 10.0), front])
                .stats
                .culled,
            0
        );
        let mut zoomed = c;
        zoomed.zoom = 2.0;
        zoomed.center = Vec2::new(50.0, 25.0);
        // Zoomed ×2 from the origin: 5.15 world units are 10.3 pixels.
        let front = (opaque, 0.0, 0.0, 5.15, 5.0);
        let back = (opaque, 0.0, 0.0, 5.3, 5.0);
        assert_eq!(cull(&images, &zoomed, &[back, front]).stats.culled, 0);
        let back = (opaque, 0.0, 0.0, 5.0, 5.0);
        assert_eq!(cull(&images, &zoomed, &[back, front]).stats.culled, 1);
    }

    /// Under a tilted camera nothing occludes, but what lies wholly off
    /// the target is still dropped.
    #[test]
    fn tilt_occludes_nothing_and_offscreen_goes() {
        let (images, opaque, _) = images();
        let mut c = camera();
        c.tilt = 0.3;
        let s = (opaque, 40.0, 40.0, 20.0, 20.0);
        assert_eq!(cull(&images, &c, &[s, s]).stats.culled, 0);
        let far = (opaque, 1000.0, 1000.0, 5.0, 5.0);
        assert_eq!(cull(&images, &c, &[far, s]).stats.culled, 1);
    }

    /// A translucent sprite's opaque interior hides what lies wholly
    /// inside it, to the pixel; faded by its tint it hides nothing.
    #[test]
    fn soft_sprites_hide_behind_their_interiors() {
        let (images, _, glass, disc) = images_and_disc();
        // An 80x80 disc: its interior spans x 20.08..59.92, y 10.04..69.96,
        // so pixels 20..=59 and 10..=69 have their centres inside it.
        let front = (disc, 0.0, 0.0, 80.0, 80.0);
        let inside = (glass, 20.0, 10.0, 40.0, 60.0);
        assert_eq!(cull(&images, &camera(), &[inside, front]).stats.culled, 1);
        for poking_out in [
            (glass, 19.0, 10.0, 41.0, 60.0),
            (glass, 20.0, 9.0, 40.0, 61.0),
            (glass, 20.0, 10.0, 41.0, 60.0),
            (glass, 20.0, 10.0, 40.0, 61.0),
        ] {
            let f = cull(&images, &camera(), &[poking_out, front]);
            assert_eq!(f.stats.culled, 0, "{poking_out:?}");
        }
        let mut file = DisplayFile::new();
        file.create("s").unwrap();
        let (x, y, w, h) = (inside.1, inside.2, inside.3, inside.4);
        file.append(Primitive::Sprite(Sprite::new(
            glass,
            Vec2::new(x, y),
            Vec2::new(w, h),
        )))
        .unwrap();
        let mut faded = Sprite::new(disc, Vec2::ZERO, Vec2::splat(80.0));
        faded.tint = Color::rgba(255, 255, 255, 254);
        file.append(Primitive::Sprite(faded)).unwrap();
        file.close().unwrap();
        let mut frame = Frame::default();
        frame.encode(&file, &images);
        assert!(!frame.has_occluders());
        let c = camera();
        assert_eq!(
            frame.cull_hidden(&c.pixels_from_world(SIZE), SIZE, c.viewport(SIZE)),
            0
        );
    }

    /// What a pixel shows, by brute force: from the top, every sprite
    /// whose quad holds the pixel's centre, down to the first whose opaque
    /// interior holds it (nothing under that shows).
    fn stack(f: &Frame, to_pixels: &Affine2, c: Vec2) -> Vec<SpriteInstance> {
        let mut out = Vec::new();
        for b in f.batches.iter().rev() {
            for i in b.range.clone().rev() {
                let s = f.sprites[i as usize];
                let o = to_pixels.transform_point2(Vec2::from(s.origin));
                let m = glam::Mat2::from_cols(
                    to_pixels.matrix2 * Vec2::from(s.axis_x),
                    to_pixels.matrix2 * Vec2::from(s.axis_y),
                );
                if m.determinant().abs() < 1e-6 {
                    continue;
                }
                let uv = m.inverse() * (c - o);
                if (0.0..1.0).contains(&uv.x) && (0.0..1.0).contains(&uv.y) {
                    out.push(s);
                    let [x0, y0, x1, y1] = s.interior.map(|f| f as f32 / 255.0);
                    if (x0..x1).contains(&uv.x) && (y0..y1).contains(&uv.y) {
                        return out;
                    }
                }
            }
        }
        out
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]
        /// Culling drops only what no pixel shows: for random crowds of
        /// opaque, translucent and soft-edged sprites — flipped, some turned, under
        /// zoomed, panned, sometimes tilted cameras, into a target that
        /// letterboxes — every pixel of the viewport shows the same stack
        /// of sprites with culling as without.
        #[test]
        fn culling_keeps_every_visible_sprite(
            sprites in proptest::collection::vec(
                (0..3usize, -20.0f32..90.0, -20.0f32..70.0, -30.0f32..30.0, -30.0f32..30.0, 0..8u8),
                1..40,
            ),
            zoom in 0.5f32..3.0,
            pan in (-20.0f32..20.0, -20.0f32..20.0),
            tilt in proptest::prop_oneof![proptest::strategy::Just(0.0f32), -0.5f32..0.5],
        ) {
            let (images, opaque, glass, disc) = images_and_disc();
            let mut file = DisplayFile::new();
            file.create("crowd").unwrap();
            for &(kind, x, y, w, h, turn) in &sprites {
                let image = [opaque, glass, disc][kind];
                // Grid-snapped places (tenths of a unit) put edges on pixel
                // centres often; a few sprites turn.
                let snap = |v: f32| (v * 10.0).round() / 10.0;
                file.append(Primitive::Sprite(Sprite::ex(image, crate::primitive::SpriteParams {
                    pos: Vec2::new(snap(x), snap(y)),
                    size: Vec2::new(snap(w), snap(h)),
                    flip_x: turn & 1 != 0,
                    flip_y: turn & 2 != 0,
                    rotation: if turn == 7 { 0.3 } else { 0.0 },
                    ..Default::default()
                }))).unwrap();
            }
            file.close().unwrap();
            let mut camera = Camera2d::new(64.0, 48.0);
            camera.zoom = zoom;
            camera.center += Vec2::new(pan.0, pan.1);
            camera.tilt = tilt;
            let target = UVec2::new(80, 48);
            let to_pixels = camera.pixels_from_world(target);
            let vp = camera.viewport(target);
            let mut all = Frame::default();
            all.encode(&file, &images);
            let mut culled = all.clone();
            culled.cull_hidden(&to_pixels, target, vp);
            proptest::prop_assert_eq!(culled.sprites.len() + culled.stats.culled as usize, all.sprites.len());
            let (lo, hi) = (vp.origin.as_uvec2(), (vp.origin + vp.size).as_uvec2());
            for py in lo.y..hi.y {
                for px in lo.x..hi.x {
                    let c = Vec2::new(px as f32 + 0.5, py as f32 + 0.5);
                    proptest::prop_assert_eq!(
                        stack(&culled, &to_pixels, c),
                        stack(&all, &to_pixels, c),
                        "pixel ({}, {})", px, py
                    );
                }
            }
        }
    }
}
