//! Any bytes are checked as a sound header and, when they pass, decoded:
//! an error or a sound with a duration, never a panic in the decoder.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let mut audio: zoetrope::audio::Audio = zoetrope::audio::Audio::silent();
    if audio.load_bytes("x", "fuzz.wav", data.to_vec()).is_ok() {
        let _ = audio.duration("x");
    }
});
