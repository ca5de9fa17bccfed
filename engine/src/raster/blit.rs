//! Block transfer: a rectangle of one image onto another, clipped to
//! both, combined by a raster-op.

use glam::IVec2;
use image::{Rgba, RgbaImage};

use super::Rect;

/// How a block transfer combines a source pixel with the one under it.
/// The bitwise modes work on all four bytes, alpha included, as the
/// raster-ops of bitmap displays did.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum RasterOp {
    /// The source replaces the destination.
    Copy,
    /// Bitwise AND: clears the destination's bits the source lacks (a
    /// mask's black punches a hole).
    And,
    /// Bitwise OR: sets the source's bits.
    Or,
    /// Bitwise exclusive OR: the same transfer twice restores the
    /// destination (the classic rubber band and cursor).
    Xor,
    /// Copies every source pixel except those equal to the key: the
    /// sprite's "transparent colour".
    Keyed(Rgba<u8>),
}

/// Transfers the pixels of `from` (a rectangle of `src`) to `dst`, the
/// rectangle's top-left landing on `to`, combined by `op`. What falls
/// outside either image is clipped away. Returns the rectangle of `dst`
/// written (empty when nothing overlaps).
pub fn blit(dst: &mut RgbaImage, to: IVec2, src: &RgbaImage, from: Rect, op: RasterOp) -> Rect {
    let (from, moved) = from.clip_to(src.width(), src.height());
    let wanted = Rect {
        origin: to.saturating_add(moved),
        size: from.size,
    };
    let (target, moved) = wanted.clip_to(dst.width(), dst.height());
    if target.is_empty() {
        return Rect {
            origin: target.origin,
            size: glam::UVec2::ZERO,
        };
    }
    let sx = (from.origin.x + moved.x) as usize;
    let sy = (from.origin.y + moved.y) as usize;
    let (dx, dy) = (target.origin.x as usize, target.origin.y as usize);
    let (w, h) = (target.size.x as usize, target.size.y as usize);
    let (src_w, dst_w) = (src.width() as usize, dst.width() as usize);
    let (src_px, dst_px) = (src.as_raw(), &mut **dst);
    for row in 0..h {
        let s = ((sy + row) * src_w + sx) * 4;
        let d = ((dy + row) * dst_w + dx) * 4;
        let (s, d) = (&src_px[s..s + w * 4], &mut dst_px[d..d + w * 4]);
        match op {
            RasterOp::Copy => d.copy_from_slice(s),
            RasterOp::And => d.iter_mut().zip(s).for_each(|(d, s)| *d &= s),
            RasterOp::Or => d.iter_mut().zip(s).for_each(|(d, s)| *d |= s),
            RasterOp::Xor => d.iter_mut().zip(s).for_each(|(d, s)| *d ^= s),
            RasterOp::Keyed(key) => {
                for (d, s) in d.chunks_exact_mut(4).zip(s.chunks_exact(4)) {
                    if s != key.0 {
                        d.copy_from_slice(s);
                    }
                }
            }
        }
    }
    target
}
