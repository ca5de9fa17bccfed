//! Raster operations on pixel buffers, after the seed's raster animation:
//! block transfers with the classic combining modes, and rotation and
//! scaling of a block with anti-aliasing by **exact area coverage** —
//! each destination pixel gets the source colours weighted by the area of
//! each source pixel that overlaps it (the pixel squares clipped as
//! polygons, not sampled).
//!
//! GPU-free, on [`image::RgbaImage`]s: bake sprites with them, or redraw
//! a block every tick and hand it to
//! [`Renderer::set_image`](crate::Renderer::set_image) so a segment shows
//! a raster-animated sprite.
//!
//! ```
//! use zoetrope::glam::IVec2;
//! use zoetrope::image::{Rgba, RgbaImage};
//! use zoetrope::raster::{self, RasterOp, Rect};
//!
//! let block = RgbaImage::from_pixel(8, 4, Rgba([200, 40, 40, 255]));
//! // Turned a quarter: 4 x 8, every pixel whole (no blur).
//! let turned = raster::rotate(&block, Rect::of(&block), std::f32::consts::FRAC_PI_2);
//! assert_eq!(turned.image.dimensions(), (4, 8));
//! assert_eq!(turned.image.get_pixel(0, 0), &Rgba([200, 40, 40, 255]));
//!
//! // Stamped into a bigger picture, half of it off the left edge.
//! let mut picture = RgbaImage::new(16, 16);
//! let written = raster::blit(&mut picture, IVec2::new(-2, 3), &turned.image, Rect::of(&turned.image), RasterOp::Copy);
//! assert_eq!(written, Rect::new(0, 3, 2, 8));
//! ```

mod area;
mod blit;
mod rotate;
mod scale;

pub use area::AreaImage;
pub use blit::{RasterOp, blit};
pub use rotate::{Rotated, rotate, rotate_area, rotate_in};
pub use scale::{scale, scale_area};

use glam::{IVec2, UVec2};
use image::RgbaImage;

/// A rectangle of pixels: its top-left corner and its size.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Rect {
    /// The top-left pixel (may lie outside an image: operations clip).
    pub origin: IVec2,
    /// Width and height in pixels.
    pub size: UVec2,
}

impl Rect {
    /// The rectangle of `w` x `h` pixels from (`x`, `y`).
    pub const fn new(x: i32, y: i32, w: u32, h: u32) -> Rect {
        Rect {
            origin: IVec2::new(x, y),
            size: UVec2::new(w, h),
        }
    }

    /// The whole of `img`.
    pub fn of(img: &RgbaImage) -> Rect {
        Rect::new(0, 0, img.width(), img.height())
    }

    /// True when it holds no pixel.
    pub fn is_empty(&self) -> bool {
        self.size.x == 0 || self.size.y == 0
    }

    /// The part of it that lies inside `0..w` x `0..h`, with how far its
    /// origin moved to get there.
    fn clip_to(&self, w: u32, h: u32) -> (Rect, IVec2) {
        let lo = |o: i32| i64::from(o).max(0);
        let hi = |o: i32, s: u32, limit: u32| (i64::from(o) + i64::from(s)).min(i64::from(limit));
        let (x0, y0) = (lo(self.origin.x), lo(self.origin.y));
        let (x1, y1) = (
            hi(self.origin.x, self.size.x, w),
            hi(self.origin.y, self.size.y, h),
        );
        // Inside 0..=u32::MAX, and x0, y0 within i32 as origins were.
        let clipped = Rect::new(
            x0 as i32,
            y0 as i32,
            (x1 - x0).max(0) as u32,
            (y1 - y0).max(0) as u32,
        );
        (clipped, clipped.origin - self.origin)
    }
}
