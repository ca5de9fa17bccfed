//! Any bytes, as a .gltf or .glb file with no folder beside it, load to
//! a model or to an error naming the file — never a panic or a hang.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    match zoetrope::model::Model::from_bytes(data, "fuzz.gltf", None) {
        Ok(model) => {
            let _ = model.bounds();
        }
        Err(e) => assert!(e.to_string().starts_with("fuzz.gltf"), "{e}"),
    }
});
