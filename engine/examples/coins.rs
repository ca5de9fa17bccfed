//! Click the coin. Play it, `--record it.replay`, or `--headless --replay it.replay`.
use zoetrope::prelude::{Attributes as At, Color as C, Primitive as P, Vec2 as V, *};

const FLOOR: &str = "box a 1 0 130 160 130 160 170 0 170\nbox b 1 160 140 320 140 320 170 160 170";
struct Coins(DisplayFile, Camera2d, Stage, Track<C>);

impl Game for Coins {
    fn update(&mut self, tick: Tick, input: &Input) {
        let Coins(file, camera, stage, sun) = self;
        if input.clicked_on(file, camera) == Some("coin") {
            stage.command(ActorId::new(0), Goal::PickUp("coin".into()));
        }
        stage.tick(&mut Vec::new());
        stage.sync(file);
        let coins = format!("coins: {}", stage.actors[0].inventory.len());
        let hud = P::text(coins, V::ONE, 8.0, C::WHITE);
        file.put_with("hud", At::screen_layer(), [hud]);
        let _ = file.set_tint("sun", sun.sample(tick.index as f64).unwrap_or(C::WHITE));
    }
    fn scene(&self) -> (&DisplayFile, &Camera2d) {
        (&self.0, &self.1)
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut stage = Stage::new(FLOOR.parse()?);
    stage.add_actor(Actor::new("hero", V::new(30.0, 160.0)).drawn_by("hero"));
    let coin = zoetrope::behaviour::Item::new("coin", V::new(290.0, 150.0), V::new(280.0, 155.0));
    stage.add_item(coin.drawn_by("coin"));
    let mut file = DisplayFile::new();
    file.put("ground", stage.floor.draw(C::rgb(80, 150, 70)));
    file.put("coin", [P::circle(V::ZERO, 5.0, C::rgb(240, 200, 40))]);
    file.put("sun", [P::circle(V::new(280.0, 36.0), 18.0, C::WHITE)]);
    file.put("hero", [P::circle(V::ZERO, 8.0, C::rgb(200, 60, 60))]);
    let sun = Track::cycle(&[C::rgb(250, 220, 80), C::rgb(250, 90, 30)], 60);
    let game = Coins(file, Camera2d::new(320.0, 180.0), stage, sun);
    let game = RunOptions::parse().run(AppConfig::default(), game)?;
    println!("coins: {}", game.2.actors[0].inventory.len());
    Ok(())
}
