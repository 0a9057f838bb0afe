//! The C ABI checked by a C compiler: `include/chahan.h` compiled with `-std=c99 -Wall
//! -Wextra -Werror -pedantic`, and `tests/c/abi_test.c` (create, bad input refused, step,
//! volumes, buffers, replay) built and run twice — linked against `libchahan.a` and against
//! `libchahan.so` — so the header and both native libraries are exercised from C, not only
//! through WebAssembly.

use std::path::{Path, PathBuf};
use std::process::Command;

const C_FLAGS: &[&str] = &["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic"];

fn crate_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// target/<profile>/ with `libchahan.a` and `libchahan.so` freshly built in it. Cargo does
/// not build a cdylib or staticlib for an integration test (only an rlib is linked, and this
/// crate has none: its name would collide with the model crate's), so the test asks cargo for
/// them, in the profile and target folder it runs from; that build is up to date with the
/// sources and so takes a moment.
fn profile_dir() -> PathBuf {
    let exe = std::env::current_exe().expect("test executable path");
    let dir = exe
        .parent()
        .and_then(Path::parent)
        .expect("target/<profile>/deps/")
        .to_path_buf();
    let profile = match dir.file_name().and_then(|n| n.to_str()) {
        Some("debug") => "dev".to_string(),
        Some(p) => p.to_string(),
        None => panic!("no profile folder above {}", exe.display()),
    };
    let target = dir.parent().expect("target folder");
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_string());
    run(
        Command::new(cargo)
            .args(["build", "-p", "chahan-capi", "--lib", "--profile", &profile])
            .arg("--target-dir")
            .arg(target)
            .current_dir(crate_dir()),
        "building libchahan.a and libchahan.so",
    );
    for f in ["libchahan.a", "libchahan.so"] {
        assert!(
            dir.join(f).exists(),
            "cargo did not build {}",
            dir.join(f).display()
        );
    }
    dir
}

fn cc() -> String {
    std::env::var("CC").unwrap_or_else(|_| "cc".to_string())
}

fn run(cmd: &mut Command, what: &str) -> String {
    let out = cmd
        .output()
        .unwrap_or_else(|e| panic!("{what}: could not run {cmd:?}: {e}"));
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.status.success(), "{what} failed ({cmd:?}):\n{text}");
    text
}

fn out_dir() -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join("chahan-c-abi");
    std::fs::create_dir_all(&d).expect("temporary folder");
    d
}

#[test]
fn the_header_compiles_cleanly_as_c99() {
    let obj = out_dir().join("header.o");
    let src = out_dir().join("header.c");
    std::fs::write(&src, "#include \"chahan.h\"\n").unwrap();
    run(
        Command::new(cc())
            .args(C_FLAGS)
            .arg("-I")
            .arg(crate_dir().join("include"))
            .arg("-c")
            .arg(&src)
            .arg("-o")
            .arg(&obj),
        "compiling chahan.h",
    );
}

fn build_and_run(linkage: &str) -> String {
    let lib = profile_dir();
    let exe = out_dir().join(format!("abi_test_{linkage}"));
    let mut cmd = Command::new(cc());
    cmd.args(C_FLAGS)
        .arg("-I")
        .arg(crate_dir().join("include"))
        .arg(crate_dir().join("tests/c/abi_test.c"))
        .arg("-o")
        .arg(&exe);
    if linkage == "static" {
        // Rust's standard library in the archive needs these from the system.
        cmd.arg(lib.join("libchahan.a"))
            .args(["-lm", "-lpthread", "-ldl"]);
    } else {
        cmd.arg("-L")
            .arg(&lib)
            .arg("-lchahan")
            .arg(format!("-Wl,-rpath,{}", lib.display()))
            .arg("-lm");
    }
    run(
        &mut cmd,
        &format!("building abi_test against the {linkage} library"),
    );
    let text = run(&mut Command::new(&exe), &format!("abi_test ({linkage})"));
    assert!(
        text.contains(" passed, 0 failed"),
        "abi_test ({linkage}) did not finish:\n{text}"
    );
    text
}

#[test]
fn a_c_program_linked_against_the_static_library_creates_steps_and_reads_buffers() {
    let text = build_and_run("static");
    assert!(
        text.contains("ok step") && text.contains("ok replay"),
        "{text}"
    );
}

#[test]
fn a_c_program_linked_against_the_shared_library_creates_steps_and_reads_buffers() {
    let text = build_and_run("shared");
    assert!(
        text.contains("ok step") && text.contains("ok replay"),
        "{text}"
    );
}

/// The `chahan_*` functions `include/chahan.h` declares (a name followed by `(`).
fn header_functions() -> std::collections::BTreeSet<String> {
    let header = std::fs::read_to_string(crate_dir().join("include/chahan.h")).unwrap();
    let mut names = std::collections::BTreeSet::new();
    for (i, _) in header.match_indices("chahan_") {
        let rest = &header[i..];
        let end = rest
            .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
            .unwrap_or(rest.len());
        if rest[end..].trim_start().starts_with('(') {
            names.insert(rest[..end].to_string());
        }
    }
    names
}

#[test]
fn the_header_declares_exactly_the_functions_the_shared_library_exports() {
    let lib = profile_dir().join("libchahan.so");
    let symbols = run(
        Command::new("nm").args(["-D", "--defined-only"]).arg(&lib),
        "listing libchahan.so's symbols",
    );
    let exported: std::collections::BTreeSet<String> = symbols
        .lines()
        .filter_map(|l| l.split_whitespace().last())
        .filter(|n| n.starts_with("chahan_"))
        .map(str::to_string)
        .collect();
    let declared = header_functions();
    let undeclared: Vec<_> = exported.difference(&declared).collect();
    let missing: Vec<_> = declared.difference(&exported).collect();
    assert!(
        undeclared.is_empty() && missing.is_empty(),
        "chahan.h and libchahan.so disagree: exported but not declared {undeclared:?}; declared but not exported {missing:?}"
    );
    assert!(
        declared.len() > 60,
        "only {} functions found",
        declared.len()
    );
}
