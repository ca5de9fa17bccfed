//! Views onto the world: the 2D camera over a virtual screen, the 3D
//! camera and its lens, and the viewport maths between world, screen and
//! target pixels. Plain glam maths, with no GPU in it: the simulation,
//! input and picking use these as the renderer does.

mod camera2d;
mod camera3d;
mod frustum;

pub use camera2d::{Camera2d, Viewport};
pub use camera3d::Camera3d;
pub use frustum::Frustum;

/// A camera's lens.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Projection {
    /// Perspective: vertical field of view in radians, near and far
    /// planes (`far` infinite when `None`), and the aspect the file asks
    /// for (`None`: the target's).
    Perspective {
        /// Vertical field of view, radians.
        yfov: f32,
        /// Width over height the file asks for.
        aspect: Option<f32>,
        /// Near plane distance.
        near: f32,
        /// Far plane distance; `None` is infinite.
        far: Option<f32>,
    },
    /// Orthographic: half the view's width and height, near and far.
    Orthographic {
        /// Half the view's width.
        xmag: f32,
        /// Half the view's height.
        ymag: f32,
        /// Near plane distance.
        near: f32,
        /// Far plane distance.
        far: f32,
    },
}
