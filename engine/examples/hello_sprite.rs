//! A sprite in a window. `--headless` renders one frame to hello_sprite.png.
use zoetrope::Input;
use zoetrope::app::{AppConfig, Game, run_headless, run_window};
use zoetrope::glam::{UVec2, Vec2};
use zoetrope::{Camera2d, DisplayFile, Primitive, RenderError, Renderer, Sprite, Tick};

struct Hello {
    file: DisplayFile,
    camera: Camera2d,
}

impl Game for Hello {
    fn init(&mut self, renderer: &mut Renderer) -> Result<(), RenderError> {
        let pixels: Vec<u8> = (0..16 * 16)
            .flat_map(|i| [i as u8, 255 - i as u8, 200, 255])
            .collect();
        let image = renderer.add_image(&pixels, UVec2::new(16, 16))?;
        self.file.create("hello").ok();
        self.file
            .append(Primitive::Sprite(Sprite::new(
                image,
                Vec2::new(144.0, 74.0),
                Vec2::splat(32.0),
            )))
            .ok();
        self.file.close().ok();
        Ok(())
    }
    fn update(&mut self, _tick: Tick, _input: &Input) {}
    fn scene(&self) -> (&DisplayFile, &Camera2d) {
        (&self.file, &self.camera)
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // The engine's messages (F10's vsync, the window it opened): RUST_LOG=info.
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).init();
    let config = AppConfig {
        title: "Hello, sprite".into(),
        size: UVec2::new(640, 360),
        ..Default::default()
    };
    let mut game = Hello {
        file: DisplayFile::new(),
        camera: Camera2d::new(320.0, 180.0),
    };
    if std::env::args().any(|a| a == "--headless") {
        run_headless(&config, &mut game, 1, std::time::Duration::from_millis(16))?
            .save("hello_sprite.png")?;
        return Ok(());
    }
    run_window(config, game)?;
    Ok(())
}
