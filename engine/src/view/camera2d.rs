//! The 2D camera and the virtual resolution (described on [`Camera2d`]).

use glam::{Affine2, Mat4, UVec2, Vec2, Vec3};

/// A 2D camera over a virtual screen.
///
/// The 2D camera and the virtual resolution.
///
/// A game draws in world units against a *virtual* screen of fixed size
/// (say 640x360). The camera maps world to virtual pixels — pan to a
/// centre, zoom, tilt (roll about the view axis) — and the virtual screen
/// is scaled to fit the real target with its aspect ratio kept, the rest
/// letterboxed. World coordinates have y down, like the screen.
///
/// ```
/// use zoetrope::glam::{UVec2, Vec2};
/// use zoetrope::Camera2d;
///
/// let mut camera = Camera2d::new(320.0, 180.0);
/// let window = UVec2::new(1280, 720); // 4x, no letterbox
/// assert_eq!(camera.screen_to_world(Vec2::new(640.0, 360.0), window), Vec2::new(160.0, 90.0));
/// camera.zoom = 2.0; // twice as close, about the same centre
/// assert_eq!(camera.world_to_screen(Vec2::new(170.0, 90.0), window), Vec2::new(720.0, 360.0));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera2d {
    /// World point at the centre of the view.
    pub center: Vec2,
    /// Virtual pixels per world unit.
    pub zoom: f32,
    /// Roll about the view axis in radians; positive turns the world
    /// clockwise on screen.
    pub tilt: f32,
    /// Size of the virtual screen in virtual pixels.
    pub virtual_size: Vec2,
    /// Scale the virtual screen by whole numbers only (when the target is
    /// at least as large), so pixel art keeps exact texels.
    pub integer_scale: bool,
}

impl Camera2d {
    /// A camera showing world `(0, 0)..virtual_size` one-to-one. A
    /// `const`, so a game's HUD camera can be one.
    pub const fn new(virtual_width: f32, virtual_height: f32) -> Self {
        Camera2d {
            center: Vec2::new(virtual_width * 0.5, virtual_height * 0.5),
            zoom: 1.0,
            tilt: 0.0,
            virtual_size: Vec2::new(virtual_width, virtual_height),
            integer_scale: false,
        }
    }

    /// The camera `t` of the way from `self` to `to` (0: `self`, 1: `to`):
    /// centre and zoom straight, tilt the short way round, virtual size
    /// and scaling `to`'s. A game moving its camera once a tick draws
    /// `was.lerp(&camera, renderer.alpha)` so it pans and zooms smoothly
    /// between ticks, as interpolated segments move.
    ///
    /// ```
    /// use zoetrope::glam::Vec2;
    /// use zoetrope::Camera2d;
    ///
    /// let was = Camera2d::new(320.0, 180.0);
    /// let mut now = was;
    /// now.center += Vec2::new(10.0, 0.0);
    /// now.zoom = 2.0;
    /// let drawn = was.lerp(&now, 0.25);
    /// assert_eq!((drawn.center.x, drawn.zoom), (162.5, 1.25));
    /// ```
    pub fn lerp(&self, to: &Camera2d, t: f32) -> Camera2d {
        let turn = (to.tilt - self.tilt + std::f32::consts::PI).rem_euclid(std::f32::consts::TAU)
            - std::f32::consts::PI;
        Camera2d {
            center: self.center.lerp(to.center, t),
            zoom: self.zoom + (to.zoom - self.zoom) * t,
            tilt: self.tilt + turn * t,
            ..*to
        }
    }

    /// World to virtual pixels.
    pub fn view(&self) -> Affine2 {
        Affine2::from_translation(self.virtual_size * 0.5)
            * Affine2::from_angle(self.tilt)
            * Affine2::from_scale(Vec2::splat(self.zoom))
            * Affine2::from_translation(-self.center)
    }

    /// The rectangle of a `target`-sized surface the virtual screen fills.
    pub fn viewport(&self, target: UVec2) -> Viewport {
        let t = target.as_vec2();
        let mut scale = (t / self.virtual_size.max(Vec2::ONE)).min_element();
        if self.integer_scale && scale >= 1.0 {
            scale = scale.floor();
        }
        let size = (self.virtual_size * scale).round().min(t);
        let origin = ((t - size) * 0.5).floor();
        Viewport {
            origin,
            size,
            scale,
        }
    }

    /// The world rectangle the virtual screen shows (tilted, the
    /// rectangle around it).
    ///
    /// ```
    /// use zoetrope::Camera2d;
    /// use zoetrope::glam::Vec2;
    ///
    /// let mut camera = Camera2d::new(320.0, 180.0);
    /// camera.zoom = 2.0;
    /// let r = camera.world_in_view();
    /// assert_eq!((r.min, r.max), (Vec2::new(80.0, 45.0), Vec2::new(240.0, 135.0)));
    /// ```
    pub fn world_in_view(&self) -> crate::primitive::Rect {
        let to_world = self.view().inverse();
        let s = self.virtual_size;
        let corners = [Vec2::ZERO, Vec2::new(s.x, 0.0), s, Vec2::new(0.0, s.y)];
        crate::primitive::Rect::enclosing(corners.map(|c| to_world.transform_point2(c)))
            .expect("four corners")
    }

    /// World to clip space for a `target`-sized surface, with the viewport
    /// set to [`viewport`](Self::viewport).
    pub fn clip_from_world(&self) -> Mat4 {
        let v = self.view();
        let view = Mat4::from_cols(
            v.matrix2.x_axis.extend(0.0).extend(0.0),
            v.matrix2.y_axis.extend(0.0).extend(0.0),
            Vec3::Z.extend(0.0),
            v.translation.extend(0.0).extend(1.0),
        );
        // Virtual pixels (y down) to normalised device coordinates (y up).
        let ndc = Mat4::from_translation(Vec3::new(-1.0, 1.0, 0.0))
            * Mat4::from_scale(Vec3::new(
                2.0 / self.virtual_size.x,
                -2.0 / self.virtual_size.y,
                1.0,
            ));
        ndc * view
    }

    /// World to physical pixels of a `target`-sized surface, from its
    /// top-left corner: what the GPU's viewport transform does.
    pub fn pixels_from_world(&self, target: UVec2) -> Affine2 {
        let vp = self.viewport(target);
        Affine2::from_translation(vp.origin)
            * Affine2::from_scale(vp.size / self.virtual_size)
            * self.view()
    }

    /// Where the [screen layer](crate::Attributes::screen) lands on a
    /// `target`-sized surface: a box of the virtual screen's size, scaled
    /// by the largest whole number that fits the viewport (or by the
    /// viewport's own scale when the target is smaller than the virtual
    /// screen), centred in the viewport on whole pixels. At a whole-number
    /// window scale it is the viewport itself.
    pub fn screen_layer(&self, target: UVec2) -> Viewport {
        let vp = self.viewport(target);
        let scale = if vp.scale >= 1.0 {
            vp.scale.floor()
        } else {
            vp.scale
        };
        let size = (self.virtual_size * scale).min(vp.size);
        let origin = vp.origin + ((vp.size - size) * 0.5).floor();
        Viewport {
            origin,
            size,
            scale,
        }
    }

    /// Screen-layer units to clip space, with the viewport set to
    /// [`viewport`](Self::viewport) (what the renderer draws the layer with).
    pub fn clip_from_layer(&self, target: UVec2) -> Mat4 {
        let vp = self.viewport(target);
        let layer = self.screen_layer(target);
        let size = vp.size.max(Vec2::ONE);
        let at = layer.origin - vp.origin;
        Mat4::from_translation(Vec3::new(-1.0, 1.0, 0.0))
            * Mat4::from_scale(Vec3::new(2.0 / size.x, -2.0 / size.y, 1.0))
            * Mat4::from_translation(at.extend(0.0))
            * Mat4::from_scale(Vec3::new(layer.scale, layer.scale, 1.0))
    }

    /// The screen-layer point under screen pixel `p` of a `target`-sized
    /// surface (for [`DisplayFile::pick_screen`](crate::DisplayFile::pick_screen)).
    pub fn screen_to_layer(&self, p: Vec2, target: UVec2) -> Vec2 {
        let layer = self.screen_layer(target);
        (p - layer.origin) / layer.scale.max(f32::MIN_POSITIVE)
    }

    /// Where world point `p` appears in the screen layer of a
    /// `target`-sized surface: to hang a label or a speech line on
    /// something in the world.
    pub fn world_to_layer(&self, p: Vec2, target: UVec2) -> Vec2 {
        self.screen_to_layer(self.world_to_screen(p, target), target)
    }

    /// Where world point `p` appears on a `target`-sized surface, in
    /// physical pixels from its top-left corner.
    pub fn world_to_screen(&self, p: Vec2, target: UVec2) -> Vec2 {
        self.pixels_from_world(target).transform_point2(p)
    }

    /// The world point under screen pixel `p` of a `target`-sized surface:
    /// what picking needs.
    pub fn screen_to_world(&self, p: Vec2, target: UVec2) -> Vec2 {
        self.pixels_from_world(target).inverse().transform_point2(p)
    }
}

/// The part of a target that shows the virtual screen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Viewport {
    /// Top-left corner, in physical pixels.
    pub origin: Vec2,
    /// Size, in physical pixels.
    pub size: Vec2,
    /// Physical pixels per virtual pixel.
    pub scale: f32,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: Vec2, b: Vec2) -> bool {
        a.distance(b) < 1e-3
    }

    /// A 16:9 virtual screen in a 4:3 window is letterboxed top and bottom.
    #[test]
    fn letterbox() {
        let cam = Camera2d::new(320.0, 180.0);
        let vp = cam.viewport(UVec2::new(640, 480));
        assert_eq!(vp.origin, Vec2::new(0.0, 60.0));
        assert_eq!(vp.size, Vec2::new(640.0, 360.0));
        let tall = cam.viewport(UVec2::new(400, 1000));
        assert_eq!(tall.size, Vec2::new(400.0, 225.0));
    }

    /// Integer scaling keeps texels whole and centres the rest.
    #[test]
    fn integer_scale() {
        let mut cam = Camera2d::new(320.0, 180.0);
        cam.integer_scale = true;
        let vp = cam.viewport(UVec2::new(1000, 600));
        assert_eq!(
            (vp.scale, vp.size, vp.origin),
            (3.0, Vec2::new(960.0, 540.0), Vec2::new(20.0, 30.0))
        );
    }

    /// world_to_screen and screen_to_world invert each other under pan,
    /// zoom and tilt, with letterboxing.
    #[test]
    fn conversions_round_trip() {
        let mut cam = Camera2d::new(320.0, 180.0);
        cam.center = Vec2::new(100.0, 50.0);
        cam.zoom = 2.0;
        cam.tilt = 0.3;
        let target = UVec2::new(640, 480);
        // The centre is the middle of the viewport.
        assert!(close(
            cam.world_to_screen(cam.center, target),
            Vec2::new(320.0, 240.0)
        ));
        for p in [
            Vec2::new(0.0, 0.0),
            Vec2::new(123.0, -45.0),
            Vec2::new(99.0, 51.0),
        ] {
            let s = cam.world_to_screen(p, target);
            assert!(close(cam.screen_to_world(s, target), p), "{p}");
        }
        // Zoom 2 without tilt: one world unit right is 2 virtual, 4 physical pixels.
        cam.tilt = 0.0;
        let a = cam.world_to_screen(cam.center, target);
        let b = cam.world_to_screen(cam.center + Vec2::X, target);
        assert!(close(b - a, Vec2::new(4.0, 0.0)));
    }

    /// The layer is the viewport at whole scales, a whole-number scale
    /// centred on whole pixels otherwise; its conversions agree with the
    /// matrix the renderer draws it with.
    #[test]
    fn screen_layer_scales_by_whole_numbers() {
        let cam = Camera2d::new(320.0, 180.0);
        let whole = cam.screen_layer(UVec2::new(640, 360));
        assert_eq!(whole, cam.viewport(UVec2::new(640, 360)));
        let target = UVec2::new(800, 450); // 2.5x
        let l = cam.screen_layer(target);
        assert_eq!(
            (l.scale, l.size, l.origin),
            (2.0, Vec2::new(640.0, 360.0), Vec2::new(80.0, 45.0))
        );
        assert!(close(
            cam.screen_to_layer(Vec2::new(82.0, 47.0), target),
            Vec2::ONE
        ));
        // The drawing matrix puts layer (1, 1) at that pixel: NDC of pixel
        // (82, 47) in an 800x450 viewport at the origin.
        let ndc = cam
            .clip_from_layer(target)
            .project_point3(Vec3::new(1.0, 1.0, 0.0));
        assert!(close(
            ndc.truncate(),
            Vec2::new(82.0 / 400.0 - 1.0, 1.0 - 47.0 / 225.0)
        ));
        // Smaller than the virtual screen: the viewport's own scale.
        let small = cam.screen_layer(UVec2::new(160, 90));
        assert_eq!((small.scale, small.origin), (0.5, Vec2::ZERO));
        // A zoomed, panned camera does not move the layer; world points
        // land where the camera puts them.
        let mut zoomed = cam;
        zoomed.zoom = 3.0;
        zoomed.center = Vec2::new(10.0, 10.0);
        assert_eq!(zoomed.screen_layer(target), l);
        assert!(close(
            zoomed.world_to_layer(Vec2::new(10.0, 10.0), target),
            Vec2::new(160.0, 90.0) // (400, 225) on screen, less (80, 45), halved
        ));
    }

    /// clip_from_world sends the virtual corners to the NDC corners.
    #[test]
    fn clip_space() {
        let cam = Camera2d::new(320.0, 180.0);
        let m = cam.clip_from_world();
        let tl = m.project_point3(Vec3::new(0.0, 0.0, 0.0));
        let br = m.project_point3(Vec3::new(320.0, 180.0, 0.0));
        assert!(close(tl.truncate(), Vec2::new(-1.0, 1.0)));
        assert!(close(br.truncate(), Vec2::new(1.0, -1.0)));
    }
}
