//! Click the ground: the crate goes there, the camera follows. Play it, `--record it.replay`.
use zoetrope::prelude::{Attributes as At, Color as C, Primitive as P, *};

const HUD: Camera2d = Camera2d::new(320.0, 180.0);
struct Walk3d(DisplayFile, GroundMover, Follow, u32); // the scene, the crate's walk, camera, clicks

impl Game for Walk3d {
    fn init(&mut self, r: &mut Renderer) -> Result<(), RenderError> {
        let file = &mut self.0;
        r.clear_color = C::rgb(130, 180, 230);
        let lawn = Model::of_part("lawn", MeshPart::plane(24.0, 24.0), C::rgb(96, 150, 70));
        r.place_model(&lawn, file, "lawn")?;
        file.put("sun", [P::Light(Light::sun(Vec3::new(0.3, -1.0, 0.8)))]);
        r.place_model_file(asset!("models/crate.glb"), file, "crate")
    }
    fn update(&mut self, _: Tick, input: &Input) {
        if let Some(p) = input.clicked_ground(&self.2.camera(1.0), 0.0) {
            self.1.go_to(p);
            self.3 += 1;
        }
        self.2.track(&self.1.step(1.0 / 60.0), 1.0 / 60.0);
        let _ = self.0.set_transform("crate", self.1.transform());
        let hud = P::text(format!("clicks: {}", self.3), Vec2::ONE, 8.0, C::WHITE);
        self.0.put_with("hud", At::screen_layer(), [hud]);
    }
    fn scene(&self) -> (&DisplayFile, &Camera2d) {
        (&self.0, &HUD)
    }
    fn camera_3d(&self, alpha: f32) -> Option<Camera3d> {
        Some(self.2.camera(alpha))
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let walker = GroundMover::new(Vec3::Y * 0.5, 3.0);
    let game = Walk3d(DisplayFile::new(), walker, Follow::default(), 0);
    let game = RunOptions::parse().run(AppConfig::default(), game)?;
    println!("clicks: {}, crate at {:.2}", game.3, game.1.position);
    Ok(())
}
