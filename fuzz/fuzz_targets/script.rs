//! Any bytes, as text, parse to a value or to diagnostics; never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    if let Err(e) = zoetrope::anim::Script::parse("fuzz.script", &text) {
        let _ = e.to_string();
    }
});
