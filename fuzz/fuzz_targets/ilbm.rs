//! Any bytes give an ILBM file's colour cycles or an error.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let _ = zoetrope::anim::Cycle::from_ilbm(data);
});
