//! Any bytes decode as an indexed PNG or are an error; never an abort
//! (a header's size is bounded before anything is allocated).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(img) = zoetrope::anim::IndexedImage::from_png_bytes(data) {
        assert_eq!(img.indices.len(), (img.size.x * img.size.y) as usize);
    }
});
