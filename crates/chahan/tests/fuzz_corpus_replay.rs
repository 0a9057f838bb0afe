//! Replays the fuzzing seed corpus as an ordinary test, so that the parser's contract on these
//! inputs is checked on stable Rust without cargo-fuzz: `valid-*` files parse, `bad-*` files are
//! rejected, and nothing panics (including any files libFuzzer added locally).

use std::fs;
use std::panic;
use std::path::Path;

use chahan::recording::parse;

#[test]
fn fuzz_corpus_replays_without_panics_and_with_expected_verdicts() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/corpus/recording_parse");
    let mut entries: Vec<_> = fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("reading {}: {e}", dir.display()))
        .map(|entry| entry.expect("directory entry").path())
        .filter(|path| path.is_file())
        .collect();
    entries.sort();

    let (mut valid, mut bad) = (0, 0);
    for path in &entries {
        let name = path
            .file_name()
            .unwrap_or_default()
            .to_string_lossy()
            .into_owned();
        let bytes = fs::read(path).unwrap_or_else(|e| panic!("reading {name}: {e}"));
        let text = String::from_utf8_lossy(&bytes);
        let result = panic::catch_unwind(|| parse(&text))
            .unwrap_or_else(|_| panic!("{name}: parse panicked"));
        if name.starts_with("valid-") {
            valid += 1;
            if let Err(e) = result {
                panic!("{name} should parse but: {e}");
            }
        } else if name.starts_with("bad-") {
            bad += 1;
            assert!(result.is_err(), "{name} should be rejected but parsed");
        }
    }
    assert!(
        valid >= 3 && bad >= 10,
        "seed corpus incomplete: {valid} valid, {bad} bad in {}",
        dir.display()
    );
}
