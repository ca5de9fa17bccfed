//! Any bytes, as an .anim file, parse to a set or to diagnostics.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let dir = std::path::Path::new("");
    if let Err(e) = zoetrope::anim::AnimSet::parse("fuzz.anim", &text, dir) {
        let _ = e.to_string();
    }
});
