//! The recording parser must never panic, and whatever it accepts must write back and re-parse
//! to the same recording.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    if let Ok(recording) = chahan::recording::parse(&text) {
        let again = chahan::recording::parse(&recording.to_jsonl());
        assert_eq!(
            again.as_ref(),
            Ok(&recording),
            "accepted recording does not round-trip"
        );
    }
});
