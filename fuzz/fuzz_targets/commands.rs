//! Any bytes, as text, parse to a value or to diagnostics; never a panic.
//! What parses writes its input back as text that parses to the same
//! input (what a recording relies on).
#![no_main]

use libfuzzer_sys::fuzz_target;
use zoetrope::behaviour::Commands;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    match Commands::parse("fuzz.commands", &text) {
        Ok(c) => {
            let again = Commands::parse("again.commands", &c.input_text())
                .expect("a recording reads back");
            assert_eq!(again.input, c.input);
        }
        Err(e) => {
            let _ = e.to_string();
        }
    }
});
