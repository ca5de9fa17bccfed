//! Any bytes, as a floor file, parse to a floor or to diagnostics; a
//! floor that parses routes between two of its points without panicking.
#![no_main]

use libfuzzer_sys::fuzz_target;
use zoetrope::glam::Vec2;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    match zoetrope::behaviour::Floor::parse("fuzz.floor", &text) {
        Ok(mut floor) => {
            let _ = floor.route(Vec2::ZERO, Vec2::new(300.0, 200.0));
            let first = floor.boxes().first().map(|b| b.name.clone());
            if let Some(id) = first.and_then(|name| floor.find(&name)) {
                floor.set_locked(id, true);
                let _ = floor.route(Vec2::new(10.0, 10.0), Vec2::new(-50.0, 400.0));
            }
        }
        Err(e) => {
            let _ = e.to_string();
        }
    }
});
