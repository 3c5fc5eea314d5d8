//! The limits the README states: a run's peak memory is about 6 MB + 75 bytes a cell + 2 KB a robot
//! (Tang-Jarvis on the shared map), held here within 20% on a 2048 x 2048 map; maps and teams past the
//! limits are refused with exit code 2 before they are allocated.

use crate::common::rejects;
use std::process::Command;

/// Peak resident memory of the binary run with `args`, in bytes (the child's own, by wait4).
#[allow(clippy::zombie_processes)] // waited for by wait4, which std does not know of
fn peak_memory(args: &[&str]) -> u64 {
    let child = Command::new(env!("CARGO_BIN_EXE_swarmex"))
        .args(args)
        .stdout(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let mut status = 0;
    // SAFETY: a plain wait for our own child, with out-parameters we own.
    let usage = unsafe {
        let mut usage: libc::rusage = std::mem::zeroed();
        let pid = libc::wait4(child.id() as libc::pid_t, &mut status, 0, &mut usage);
        assert_eq!(pid, child.id() as libc::pid_t);
        usage
    };
    assert!(
        libc::WIFEXITED(status) && libc::WEXITSTATUS(status) == 0,
        "{args:?} failed"
    );
    usage.ru_maxrss as u64 * 1024 // kilobytes on Linux
}

/// The README's figure.
fn stated(cells: u64, robots: u64) -> u64 {
    6_000_000 + 75 * cells + 2_000 * robots
}

#[test]
fn peak_memory_is_the_stated_figure() {
    let map = "empty?width=2048&height=2048";
    for robots in [8u64, 16384] {
        let team = robots.to_string();
        let got = peak_memory(&[
            "run",
            "--env",
            map,
            "--robots",
            &team,
            "--set",
            "start=uniform",
            "--max-steps",
            "3",
        ]);
        let want = stated(2048 * 2048, robots);
        let ratio = got as f64 / want as f64;
        assert!(
            (0.8..=1.2).contains(&ratio),
            "{robots} robots: peak {} MB, stated {} MB",
            got / 1_000_000,
            want / 1_000_000
        );
    }
}

#[test]
fn maps_and_teams_past_the_limits_are_refused_before_allocating() {
    rejects(
        &["run", "--env", "empty", "--robots", "2000000"],
        "robots = 2000000: expected at most 1048576",
    );
    rejects(
        &["run", "--env", "empty", "--set", "max_cells=100"],
        "50 x 50 = 2500 cells, more than max_cells = 100",
    );
    rejects(
        &[
            "run",
            "--env",
            "empty",
            "--robots",
            "9000",
            "--set",
            "comm_range=5",
        ],
        "at most 8192 when robots keep their own maps",
    );
    // 4000 robots with own maps on 16 Mi cells would take 8 GB of maps: refused before the first.
    rejects(
        &[
            "run",
            "--env",
            "empty?width=4096&height=4096",
            "--robots",
            "4000",
            "--set",
            "comm_range=10",
        ],
        "robots x cells at most 2^35",
    );
    // A file declaring more cells than max_cells (the default: 64 Mi) is refused from its header.
    let dir = tempfile::tempdir().unwrap();
    let huge = dir.path().join("huge.map");
    std::fs::write(&huge, "type octile\nheight 10000\nwidth 10000\nmap\n...\n").unwrap();
    rejects(
        &["run", "--map", huge.to_str().unwrap()],
        "the map is 10000 x 10000 = 100000000 cells, over the limit of 67108864 cells",
    );
}
