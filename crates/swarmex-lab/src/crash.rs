//! Crash points, for the tests that kill a sweep or a merge at a chosen moment. In a build with the
//! `failpoints` feature (the tests' build of the binary, never a release), `FAILPOINTS=NAME=return` in
//! the environment makes the process stop for good at point NAME, saying so on stderr, so that a test can
//! kill it there with SIGKILL (`fail`'s syntax: `3*off->return` stops at the fourth time). In every
//! other build a point is nothing.
//!
//! The points: `runs-row-torn` (half of a runs.csv row written and flushed), `sorted-rewrite` (between
//! the sorted rewrites of coverage.csv and runs.csv when a sweep or merge ends), `summary-rewrite`
//! (between the summary files).

/// Starts reading `FAILPOINTS`; keep the guard for the life of the process. Does nothing without the
/// feature.
pub fn setup() -> impl Sized {
    #[cfg(feature = "failpoints")]
    {
        fail::FailScenario::setup()
    }
}

/// Returns true when crash point `name` is set to stop here (always false without the feature).
#[inline]
pub fn armed(name: &str) -> bool {
    #[cfg(feature = "failpoints")]
    fail::fail_point!(name, |_| true);
    let _ = name;
    false
}

/// Stops the process for good at crash point `name` when it is armed.
#[inline]
pub fn point(name: &str) {
    if armed(name) {
        halt(name)
    }
}

/// Says on stderr that the process stopped at `name`, and waits to be killed.
pub fn halt(name: &str) -> ! {
    eprintln!("swarmex: stopped at crash point {name}");
    loop {
        std::thread::sleep(std::time::Duration::from_secs(3600));
    }
}
