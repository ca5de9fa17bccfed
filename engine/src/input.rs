//! Input state sampled once per fixed tick (described on [`Input`]).

use glam::{UVec2, Vec2};
pub use winit::event::MouseButton;
pub use winit::keyboard::KeyCode;

use crate::mesh::MeshStore;
use crate::segment::DisplayFile;
use crate::view::{Camera2d, Camera3d};

/// A button or key a game asks about.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Control {
    /// A mouse button.
    Mouse(MouseButton),
    /// A key, by its place on the keyboard (so WASD stays WASD on any
    /// layout).
    Key(KeyCode),
}

impl From<MouseButton> for Control {
    fn from(b: MouseButton) -> Control {
        Control::Mouse(b)
    }
}

impl From<KeyCode> for Control {
    fn from(k: KeyCode) -> Control {
        Control::Key(k)
    }
}

impl Control {
    /// The name input files use: `MouseLeft`, `MouseRight`, `MouseMiddle`,
    /// or the key's winit name (`KeyM`, `F3`, `Space`, `ArrowLeft`...).
    /// `None` for controls input files cannot name (extra mouse buttons,
    /// rare keys): those are not recorded.
    pub fn name(self) -> Option<String> {
        match self {
            Control::Mouse(MouseButton::Left) => Some("MouseLeft".into()),
            Control::Mouse(MouseButton::Right) => Some("MouseRight".into()),
            Control::Mouse(MouseButton::Middle) => Some("MouseMiddle".into()),
            Control::Mouse(_) => None,
            Control::Key(k) => KEYS.contains(&k).then(|| format!("{k:?}")),
        }
    }

    /// The control `name` (as [`name`](Self::name) writes it, in any case).
    pub fn parse(name: &str) -> Option<Control> {
        let mouse = [
            ("MouseLeft", MouseButton::Left),
            ("MouseRight", MouseButton::Right),
            ("MouseMiddle", MouseButton::Middle),
        ];
        if let Some((_, b)) = mouse.iter().find(|(n, _)| n.eq_ignore_ascii_case(name)) {
            return Some(Control::Mouse(*b));
        }
        KEYS.iter()
            .find(|k| format!("{k:?}").eq_ignore_ascii_case(name))
            .map(|k| Control::Key(*k))
    }
}

/// The keys input files name: what games bind. Others still reach
/// [`Game::window_event`](crate::app::Game::window_event) but are neither
/// sampled nor recorded.
const KEYS: &[KeyCode] = {
    use KeyCode::*;
    &[
        KeyA,
        KeyB,
        KeyC,
        KeyD,
        KeyE,
        KeyF,
        KeyG,
        KeyH,
        KeyI,
        KeyJ,
        KeyK,
        KeyL,
        KeyM,
        KeyN,
        KeyO,
        KeyP,
        KeyQ,
        KeyR,
        KeyS,
        KeyT,
        KeyU,
        KeyV,
        KeyW,
        KeyX,
        KeyY,
        KeyZ,
        Digit0,
        Digit1,
        Digit2,
        Digit3,
        Digit4,
        Digit5,
        Digit6,
        Digit7,
        Digit8,
        Digit9,
        F1,
        F2,
        F3,
        F4,
        F5,
        F6,
        F7,
        F8,
        F9,
        F10,
        F11,
        F12,
        ArrowUp,
        ArrowDown,
        ArrowLeft,
        ArrowRight,
        Space,
        Enter,
        Escape,
        Tab,
        Backspace,
        Delete,
        Insert,
        Home,
        End,
        PageUp,
        PageDown,
        ShiftLeft,
        ShiftRight,
        ControlLeft,
        ControlRight,
        AltLeft,
        AltRight,
        Minus,
        Equal,
        Comma,
        Period,
        Slash,
        Semicolon,
        Quote,
        BracketLeft,
        BracketRight,
        Backslash,
        Backquote,
        Numpad0,
        Numpad1,
        Numpad2,
        Numpad3,
        Numpad4,
        Numpad5,
        Numpad6,
        Numpad7,
        Numpad8,
        Numpad9,
        NumpadAdd,
        NumpadSubtract,
        NumpadEnter,
    ]
};

/// One change of input, as the window reported it and as input files
/// record it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum InputEvent {
    /// The window's size in physical pixels and its scale factor.
    Window {
        /// Inner size, physical pixels.
        size: UVec2,
        /// Physical pixels per logical pixel.
        scale: f32,
    },
    /// The cursor moved to this physical pixel of the window.
    Cursor(Vec2),
    /// A button or key went down.
    Press(Control),
    /// A button or key came up.
    Release(Control),
    /// The wheel turned, in lines (a pixel-precise touchpad's pixels are
    /// divided by 20 to match).
    Wheel(Vec2),
}

/// Input as the simulation sees it: sampled once per fixed tick, so a
/// game that reads only this stays deterministic, and so that a recorded
/// stream of [`InputEvent`]s replays it exactly (see
/// [`AppConfig::record`](crate::app::AppConfig::record)).
///
/// Events arriving between two ticks are applied at the start of the
/// next; "pressed" and "released" then hold for that one tick. A press
/// and release within one tick count as both.
///
/// ```
/// use zoetrope::glam::{UVec2, Vec2};
/// use zoetrope::{Input, InputEvent, KeyCode, MouseButton};
/// use zoetrope::Camera2d;
///
/// let mut input = Input::default();
/// input.begin_tick();
/// input.apply(InputEvent::Window { size: UVec2::new(1280, 720), scale: 2.0 });
/// input.apply(InputEvent::Cursor(Vec2::new(640.0, 360.0)));
/// input.apply(InputEvent::Press(MouseButton::Left.into()));
/// assert!(input.pressed(MouseButton::Left) && input.down(MouseButton::Left));
/// // The world point under the cursor of a 640x360 virtual screen.
/// let camera = Camera2d::new(640.0, 360.0);
/// assert_eq!(input.cursor_world(&camera), Vec2::new(320.0, 180.0));
///
/// input.begin_tick(); // the next tick: still down, no longer pressed
/// assert!(input.down(MouseButton::Left) && !input.pressed(MouseButton::Left));
/// assert!(!input.down(KeyCode::Space));
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Input {
    cursor: Vec2,
    window: UVec2,
    scale: f32,
    down: Vec<Control>,
    pressed: Vec<Control>,
    released: Vec<Control>,
    wheel: Vec2,
    events: Vec<InputEvent>,
    /// The meshes 3D picks test against: the renderer's, handed over by
    /// the app before each frame's ticks.
    meshes: MeshStore,
}

impl Default for Input {
    fn default() -> Self {
        Input {
            cursor: Vec2::ZERO,
            window: UVec2::ONE,
            scale: 1.0,
            down: Vec::new(),
            pressed: Vec::new(),
            released: Vec::new(),
            wheel: Vec2::ZERO,
            events: Vec::new(),
            meshes: MeshStore::default(),
        }
    }
}

/// Controls held down at once, at most: a stuck stream (presses never
/// released, from a hostile file) cannot grow the state.
const MAX_DOWN: usize = 64;

impl Input {
    /// Starts a tick: forgets what was pressed, released and scrolled in
    /// the last one. The app calls it before applying the tick's events.
    pub fn begin_tick(&mut self) {
        self.pressed.clear();
        self.released.clear();
        self.wheel = Vec2::ZERO;
        self.events.clear();
    }

    /// Applies one event to the state.
    pub fn apply(&mut self, event: InputEvent) {
        match event {
            InputEvent::Window { size, scale } => {
                self.window = size.max(UVec2::ONE);
                self.scale = if scale.is_finite() && scale > 0.0 {
                    scale
                } else {
                    1.0
                };
            }
            InputEvent::Cursor(p) if p.is_finite() => self.cursor = p,
            InputEvent::Cursor(_) => {}
            InputEvent::Press(c) => {
                if !self.down.contains(&c) && self.down.len() < MAX_DOWN {
                    self.down.push(c);
                }
                if !self.pressed.contains(&c) && self.pressed.len() < MAX_DOWN {
                    self.pressed.push(c);
                }
            }
            InputEvent::Release(c) => {
                self.down.retain(|d| *d != c);
                if !self.released.contains(&c) && self.released.len() < MAX_DOWN {
                    self.released.push(c);
                }
            }
            InputEvent::Wheel(d) if d.is_finite() => self.wheel += d,
            InputEvent::Wheel(_) => {}
        }
        if self.events.len() < MAX_EVENTS_PER_TICK {
            self.events.push(event);
        }
    }

    /// The cursor in physical pixels from the window's top-left corner.
    pub fn cursor(&self) -> Vec2 {
        self.cursor
    }

    /// The world point under the cursor, through `camera`.
    pub fn cursor_world(&self, camera: &Camera2d) -> Vec2 {
        camera.screen_to_world(self.cursor, self.window)
    }

    /// The [screen-layer](crate::Attributes::screen) point under the
    /// cursor, for [`DisplayFile::pick_screen`](crate::DisplayFile::pick_screen).
    pub fn cursor_layer(&self, camera: &Camera2d) -> Vec2 {
        camera.screen_to_layer(self.cursor, self.window)
    }

    /// What a left click this tick landed on: the topmost detectable
    /// segment under the cursor, the [screen layer](crate::Attributes::screen)
    /// first (a HUD button covers the world), then the world through
    /// `camera`. `None` when there was no click or it hit nothing.
    pub fn clicked_on<'f>(&self, file: &'f DisplayFile, camera: &Camera2d) -> Option<&'f str> {
        if !self.pressed(MouseButton::Left) {
            return None;
        }
        file.pick_screen(self.cursor_layer(camera))
            .or_else(|| file.pick(self.cursor_world(camera)))
    }

    /// The ray from `camera` through the cursor: its origin on the near
    /// plane and its unit direction (the 3D pass fills the window).
    pub fn cursor_ray(&self, camera: &Camera3d) -> (glam::Vec3, glam::Vec3) {
        camera.ray(self.cursor, self.window)
    }

    /// Where the cursor's ray through `camera` meets the level plane at
    /// `height` (the ground, for `0.0`); `None` when it points away from
    /// it or runs along it.
    ///
    /// ```
    /// use zoetrope::glam::{UVec2, Vec2, Vec3};
    /// use zoetrope::{Camera3d, Input, InputEvent, MouseButton};
    ///
    /// let mut input = Input::default();
    /// input.apply(InputEvent::Window { size: UVec2::new(200, 100), scale: 1.0 });
    /// input.apply(InputEvent::Cursor(Vec2::new(100.0, 50.0))); // the middle
    /// input.apply(InputEvent::Press(MouseButton::Left.into()));
    /// // Looking down at the origin from above and behind.
    /// let camera = Camera3d::perspective(Vec3::new(0.0, 4.0, 4.0), Vec3::ZERO, 1.0);
    /// let hit = input.clicked_ground(&camera, 0.0).unwrap();
    /// assert!(hit.length() < 1e-4, "{hit}");
    /// ```
    pub fn cursor_on_ground(&self, camera: &Camera3d, height: f32) -> Option<glam::Vec3> {
        let (origin, dir) = self.cursor_ray(camera);
        let t = (height - origin.y) / dir.y;
        (t.is_finite() && t >= 0.0).then(|| {
            let p = origin + dir * t;
            // Exactly on the plane, whatever the rounding.
            glam::Vec3::new(p.x, height, p.z)
        })
    }

    /// Where a left click this tick landed on the level plane at
    /// `height`, through `camera` (see [`cursor_on_ground`](Self::cursor_on_ground)).
    pub fn clicked_ground(&self, camera: &Camera3d, height: f32) -> Option<glam::Vec3> {
        self.pressed(MouseButton::Left)
            .then(|| self.cursor_on_ground(camera, height))
            .flatten()
    }

    /// What a left click this tick landed on in 3D: the nearest
    /// detectable segment whose mesh the cursor's ray through `camera`
    /// hits ([`DisplayFile::pick_ray`], against the meshes the app handed
    /// over: the renderer's, as they stood when the frame began).
    pub fn clicked_on_3d<'f>(&self, file: &'f DisplayFile, camera: &Camera3d) -> Option<&'f str> {
        if !self.pressed(MouseButton::Left) {
            return None;
        }
        let (origin, dir) = self.cursor_ray(camera);
        file.pick_ray(origin, dir, &self.meshes)
            .map(|(name, _)| name)
    }

    /// The meshes 3D picking tests against ([`clicked_on_3d`](Self::clicked_on_3d)).
    pub fn meshes(&self) -> &MeshStore {
        &self.meshes
    }

    /// Gives the meshes 3D picking tests against: the app hands over the
    /// renderer's ([`Renderer::meshes`](crate::Renderer::meshes)) before
    /// each frame's ticks (a snapshot costing one reference count); a
    /// program driving its own loop does the same.
    pub fn set_meshes(&mut self, meshes: MeshStore) {
        self.meshes = meshes;
    }

    /// The window's inner size in physical pixels (the headless frame
    /// size when headless).
    pub fn window_size(&self) -> UVec2 {
        self.window
    }

    /// Physical pixels per logical pixel (1 headless).
    pub fn scale_factor(&self) -> f32 {
        self.scale
    }

    /// Whether `control` is held down.
    pub fn down(&self, control: impl Into<Control>) -> bool {
        self.down.contains(&control.into())
    }

    /// Whether `control` went down this tick.
    pub fn pressed(&self, control: impl Into<Control>) -> bool {
        self.pressed.contains(&control.into())
    }

    /// Whether `control` came up this tick.
    pub fn released(&self, control: impl Into<Control>) -> bool {
        self.released.contains(&control.into())
    }

    /// What went down this tick, in order.
    pub fn pressed_all(&self) -> &[Control] {
        &self.pressed
    }

    /// How far the wheel turned this tick, in lines (y positive: away
    /// from the user).
    pub fn wheel(&self) -> Vec2 {
        self.wheel
    }

    /// The events applied this tick, in order: what a recording holds.
    pub fn events(&self) -> &[InputEvent] {
        &self.events
    }
}

/// Events one tick keeps for [`Input::events`]; a flood beyond it still
/// changes the state but is not kept.
const MAX_EVENTS_PER_TICK: usize = 256;

impl InputEvent {
    /// The window's inner size and scale factor, as winit gives them.
    pub fn window(size: winit::dpi::PhysicalSize<u32>, scale: f64) -> InputEvent {
        InputEvent::Window {
            size: UVec2::new(size.width, size.height),
            scale: scale as f32,
        }
    }
}

/// The input event a window event makes, if any.
pub fn from_window_event(event: &winit::event::WindowEvent, scale: f32) -> Option<InputEvent> {
    use winit::event::{ElementState, MouseScrollDelta, WindowEvent};
    use winit::keyboard::PhysicalKey;
    let state = |s: &ElementState, c: Control| match s {
        ElementState::Pressed => InputEvent::Press(c),
        ElementState::Released => InputEvent::Release(c),
    };
    match event {
        WindowEvent::Resized(size) => Some(InputEvent::window(*size, f64::from(scale))),
        WindowEvent::CursorMoved { position, .. } => Some(InputEvent::Cursor(Vec2::new(
            position.x as f32,
            position.y as f32,
        ))),
        WindowEvent::MouseInput {
            state: s, button, ..
        } => Some(state(s, Control::Mouse(*button))),
        WindowEvent::KeyboardInput { event, .. } if !event.repeat => match event.physical_key {
            PhysicalKey::Code(code) => Some(state(&event.state, Control::Key(code))),
            PhysicalKey::Unidentified(_) => None,
        },
        WindowEvent::MouseWheel { delta, .. } => Some(InputEvent::Wheel(match delta {
            MouseScrollDelta::LineDelta(x, y) => Vec2::new(*x, *y),
            MouseScrollDelta::PixelDelta(p) => Vec2::new(p.x as f32, p.y as f32) / 20.0,
        })),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for c in KEYS
            .iter()
            .map(|k| Control::Key(*k))
            .chain([MouseButton::Left, MouseButton::Right, MouseButton::Middle].map(Control::Mouse))
        {
            let name = c.name().unwrap();
            assert_eq!(Control::parse(&name), Some(c), "{name}");
            assert_eq!(Control::parse(&name.to_lowercase()), Some(c), "{name}");
        }
        assert_eq!(Control::parse("KeyM"), Some(Control::Key(KeyCode::KeyM)));
        assert_eq!(Control::parse("F3"), Some(Control::Key(KeyCode::F3)));
        assert_eq!(Control::parse("Hyper"), None);
        assert_eq!(Control::Mouse(MouseButton::Back).name(), None);
    }

    /// Pressed and released last one tick; down lasts; a press and a
    /// release in one tick count as both; the wheel adds up per tick.
    #[test]
    fn edges_per_tick() {
        let mut i = Input::default();
        let space = Control::Key(KeyCode::Space);
        i.begin_tick();
        i.apply(InputEvent::Press(space));
        i.apply(InputEvent::Wheel(Vec2::new(0.0, 1.0)));
        i.apply(InputEvent::Wheel(Vec2::new(0.0, 2.0)));
        assert!(i.pressed(KeyCode::Space) && i.down(KeyCode::Space));
        assert_eq!(i.wheel(), Vec2::new(0.0, 3.0));
        assert_eq!(i.events().len(), 3);
        i.begin_tick();
        assert!(!i.pressed(KeyCode::Space) && i.down(KeyCode::Space));
        assert_eq!((i.wheel(), i.events().len()), (Vec2::ZERO, 0));
        i.apply(InputEvent::Release(space));
        i.apply(InputEvent::Press(space));
        i.apply(InputEvent::Release(space));
        assert!(i.released(KeyCode::Space) && i.pressed(KeyCode::Space));
        assert!(!i.down(KeyCode::Space));
        // Nonsense from a file does not poison the state.
        i.apply(InputEvent::Cursor(Vec2::NAN));
        i.apply(InputEvent::Window {
            size: UVec2::ZERO,
            scale: f32::NAN,
        });
        assert_eq!(
            (i.cursor(), i.window_size(), i.scale_factor()),
            (Vec2::ZERO, UVec2::ONE, 1.0)
        );
    }
}
