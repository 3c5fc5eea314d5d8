//! Helpers shared by the end-to-end tests: run the binary, check its answers.

use std::path::Path;
use std::process::{Command, Output};

/// Runs `swarmex` with `args`.
pub fn swarmex(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_swarmex"))
        .args(args)
        .output()
        .expect("the binary runs")
}

/// Returns what the run printed on standard output.
pub fn stdout(out: &Output) -> String {
    String::from_utf8(out.stdout.clone()).unwrap()
}

/// Returns what the run printed on standard error.
pub fn stderr(out: &Output) -> String {
    String::from_utf8(out.stderr.clone()).unwrap()
}

/// Runs, expects success, and returns standard output.
pub fn ok(args: &[&str]) -> String {
    let out = swarmex(args);
    assert!(out.status.success(), "{args:?}: {}", stderr(&out));
    stdout(&out)
}

/// Runs and expects exit code 2, an error naming `needle`, no panic, and nothing on standard output.
pub fn rejects(args: &[&str], needle: &str) {
    let out = swarmex(args);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert!(
        err.contains(needle),
        "{args:?}: expected {needle:?} in {err}"
    );
    assert!(
        !err.contains("panicked") && !err.contains("RUST_BACKTRACE"),
        "{err}"
    );
    assert!(
        stdout(&out).is_empty(),
        "nothing on stdout: {}",
        stdout(&out)
    );
}

/// Writes `text` to `dir/name` and returns the path as a string.
pub fn write(dir: &Path, name: &str, text: &str) -> String {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path.to_string_lossy().into_owned()
}

/// Reads a file that must exist.
pub fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}
