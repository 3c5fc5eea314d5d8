//! Sweeps and merges killed with SIGKILL at chosen moments, then resumed: the results folder ends byte for
//! byte as an uninterrupted sweep leaves it, with no row lost or twice. A folder that cannot take more (a
//! file size limit, as a full disk) or cannot be written at all gets a clear error and keeps what it had.
//! The moments come from the binary's crash points (`swarmex_lab::crash`, on in the tests' build only).

use crate::common::{stderr, swarmex, write};
use std::collections::{BTreeMap, HashSet};
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};

const EXPERIMENT: &str = r#"name = "crash"
description = "a small sweep to kill"
maps = ["maze", "random"]
robots = [1, 3]
trials = 4
seed = 7
strategies = ["tang-jarvis", "minpos"]
"#;

/// What a finished folder holds, file by file (the charts aside).
const KEPT: [&str; 4] = ["runs.csv", "coverage.csv", "summary.csv", "experiment.toml"];

fn experiment(dir: &Path) -> String {
    write(dir, "crash.toml", EXPERIMENT)
}

fn sweep_args<'a>(file: &'a str, out: &'a str) -> Vec<&'a str> {
    vec!["sweep", file, "--out", out, "--threads", "2"]
}

/// The binary with `args`, crash point settings `failpoints` (empty: none), and its stderr as lines.
fn spawn(args: &[&str], failpoints: &str) -> (Child, mpsc::Receiver<String>) {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_swarmex"));
    cmd.args(args).stdout(Stdio::null()).stderr(Stdio::piped());
    if !failpoints.is_empty() {
        cmd.env("FAILPOINTS", failpoints);
    }
    let mut child = cmd.spawn().expect("the binary runs");
    let (tx, rx) = mpsc::channel();
    let err = child.stderr.take().unwrap();
    std::thread::spawn(move || {
        for line in BufReader::new(err).lines().map_while(Result::ok) {
            let _ = tx.send(line);
        }
    });
    (child, rx)
}

/// Waits until the child says it stopped at crash point `name`, then kills it.
fn kill_at_point(mut child: Child, lines: mpsc::Receiver<String>, name: &str) {
    let deadline = Instant::now() + Duration::from_secs(120);
    loop {
        let left = deadline.saturating_duration_since(Instant::now());
        match lines.recv_timeout(left) {
            Ok(line) if line == format!("swarmex: stopped at crash point {name}") => break,
            Ok(_) => continue,
            Err(_) => panic!("never reached crash point {name}: {:?}", child.try_wait()),
        }
    }
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
}

fn rows(dir: &Path) -> usize {
    std::fs::read_to_string(dir.join("runs.csv"))
        .map(|t| t.matches('\n').count().saturating_sub(1))
        .unwrap_or(0)
}

/// Kills the child with SIGKILL once runs.csv holds `k` rows (or more: it runs on meanwhile).
fn kill_after_rows(mut child: Child, dir: &Path, k: usize) {
    let deadline = Instant::now() + Duration::from_secs(120);
    while rows(dir) < k {
        assert!(Instant::now() < deadline, "{k} rows never came");
        assert!(
            child.try_wait().unwrap().is_none(),
            "the sweep ended before {k} rows"
        );
        std::thread::sleep(Duration::from_millis(1));
    }
    child.kill().unwrap();
    child.wait().unwrap();
}

fn files(dir: &Path) -> BTreeMap<&'static str, Vec<u8>> {
    KEPT.iter()
        .map(|&name| (name, std::fs::read(dir.join(name)).unwrap_or_default()))
        .collect()
}

/// Every row a killed folder holds is whole, once, and the finished sweep's row for its run.
fn rows_are_finished_rows(dir: &Path, finished: &str) {
    let text = std::fs::read_to_string(dir.join("runs.csv")).unwrap();
    let whole = &text[..text.rfind('\n').map_or(0, |i| i + 1)];
    let finished: HashSet<&str> = finished.lines().collect();
    let mut seen = HashSet::new();
    for line in whole.lines().skip(1) {
        assert!(
            finished.contains(line),
            "a row no finished sweep has: {line}"
        );
        assert!(seen.insert(line), "a row twice: {line}");
    }
}

/// Resumes (runs the same command to its end) and checks the folder equals `reference`, with no
/// temporary file left.
fn resume_and_compare(args: &[&str], dir: &Path, reference: &BTreeMap<&'static str, Vec<u8>>) {
    let out = swarmex(args);
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(
        &files(dir),
        reference,
        "{} differs after resuming",
        dir.display()
    );
    let litter: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.file_name().unwrap().to_string_lossy().contains(".tmp"))
        .collect();
    assert!(litter.is_empty(), "temporary files left: {litter:?}");
}

fn reference(tmp: &Path, file: &str) -> BTreeMap<&'static str, Vec<u8>> {
    let dir = tmp.join("reference");
    let out = swarmex(&sweep_args(file, dir.to_str().unwrap()));
    assert!(out.status.success(), "{}", stderr(&out));
    files(&dir)
}

#[test]
fn a_sweep_killed_at_any_moment_resumes_to_the_same_folder() {
    let tmp = tempfile::tempdir().unwrap();
    let file = experiment(tmp.path());
    let reference = reference(tmp.path(), &file);
    let finished = String::from_utf8(reference["runs.csv"].clone()).unwrap();
    assert_eq!(finished.lines().count(), 1 + 32);

    // During runs: killed once 1, 9 and 20 rows are in, each time resumed from what the last left.
    let dir = tmp.path().join("killed-in-runs");
    let args = sweep_args(&file, dir.to_str().unwrap());
    for k in [1, 9, 20] {
        let (child, _) = spawn(&args, "");
        kill_after_rows(child, &dir, k);
        rows_are_finished_rows(&dir, &finished);
    }
    // What a kill between a temporary file's write and its rename leaves: removed on resuming.
    write(&dir, ".summary.csv.tmp4242", "half a summary");
    resume_and_compare(&args, &dir, &reference);

    // During a row write: half of the sixth row on disk.
    let dir = tmp.path().join("killed-in-a-row");
    let args = sweep_args(&file, dir.to_str().unwrap());
    let (child, lines) = spawn(&args, "runs-row-torn=5*off->return");
    kill_at_point(child, lines, "runs-row-torn");
    let text = std::fs::read_to_string(dir.join("runs.csv")).unwrap();
    assert!(!text.ends_with('\n'), "the last row is cut short: {text:?}");
    assert_eq!(text.matches('\n').count(), 1 + 5);
    rows_are_finished_rows(&dir, &finished);
    resume_and_compare(&args, &dir, &reference);

    // During the sorted rewrite that ends a sweep, and during the summaries' rewrite.
    for point in ["sorted-rewrite", "summary-rewrite"] {
        let dir = tmp.path().join(format!("killed-in-{point}"));
        let args = sweep_args(&file, dir.to_str().unwrap());
        let (child, lines) = spawn(&args, &format!("{point}=return"));
        kill_at_point(child, lines, point);
        assert_eq!(rows(&dir), 32);
        rows_are_finished_rows(&dir, &finished);
        resume_and_compare(&args, &dir, &reference);
    }
}

#[test]
fn a_merge_killed_midway_merges_again_to_the_same_folder() {
    let tmp = tempfile::tempdir().unwrap();
    let file = experiment(tmp.path());
    let reference = reference(tmp.path(), &file);
    let shards: Vec<String> = (1..=2)
        .map(|k| {
            let dir = tmp.path().join(format!("shard-{k}"));
            let shard = format!("{k}/2");
            let mut args = sweep_args(&file, dir.to_str().unwrap());
            args.extend(["--shard", &shard]);
            let out = swarmex(&args);
            assert!(out.status.success(), "{}", stderr(&out));
            dir.to_str().unwrap().to_string()
        })
        .collect();
    for point in ["sorted-rewrite", "summary-rewrite"] {
        let merged = tmp.path().join(format!("merged-{point}"));
        let args = vec![
            "merge",
            &shards[0],
            &shards[1],
            "--out",
            merged.to_str().unwrap(),
        ];
        let (child, lines) = spawn(&args, &format!("{point}=return"));
        kill_at_point(child, lines, point);
        resume_and_compare(&args, &merged, &reference);
    }
}

/// The sweep with the size of any file it writes limited to `limit` bytes: writes beyond fail as on a
/// full disk (EFBIG; SIGXFSZ ignored).
fn sweep_with_file_limit(args: &[&str], limit: u64) -> std::process::Output {
    use std::os::unix::process::CommandExt;
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_swarmex"));
    cmd.args(args);
    // SAFETY: only async-signal-safe calls between fork and exec.
    unsafe {
        cmd.pre_exec(move || {
            libc::signal(libc::SIGXFSZ, libc::SIG_IGN);
            let rl = libc::rlimit {
                rlim_cur: limit,
                rlim_max: limit,
            };
            if libc::setrlimit(libc::RLIMIT_FSIZE, &rl) != 0 {
                return Err(std::io::Error::last_os_error());
            }
            Ok(())
        });
    }
    cmd.output().unwrap()
}

#[test]
fn a_folder_that_fills_up_keeps_whole_rows_and_says_why() {
    let tmp = tempfile::tempdir().unwrap();
    let file = experiment(tmp.path());
    let reference = reference(tmp.path(), &file);
    let finished = String::from_utf8(reference["runs.csv"].clone()).unwrap();
    let dir = tmp.path().join("full");
    let args = sweep_args(&file, dir.to_str().unwrap());
    let (child, _) = spawn(&args, "");
    kill_after_rows(child, &dir, 4);
    let size = |name: &str| std::fs::metadata(dir.join(name)).unwrap().len();
    let limit = size("runs.csv").max(size("coverage.csv")) + 400;
    let out = sweep_with_file_limit(&args, limit);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    let err = stderr(&out);
    assert!(
        err.contains("File too large")
            && (err.contains("runs.csv") || err.contains("coverage.csv")),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
    let text = std::fs::read_to_string(dir.join("runs.csv")).unwrap();
    assert!(text.ends_with('\n'), "rows whole: {text:?}");
    rows_are_finished_rows(&dir, &finished);
    resume_and_compare(&args, &dir, &reference);
}

#[test]
fn a_read_only_folder_is_refused_and_left_as_it_was() {
    let tmp = tempfile::tempdir().unwrap();
    let file = experiment(tmp.path());
    let dir = tmp.path().join("locked");
    let args = sweep_args(&file, dir.to_str().unwrap());
    let (child, _) = spawn(&args, "");
    kill_after_rows(child, &dir, 3);
    let before = files(&dir);
    let names: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    // Root ignores permissions: an immutable folder and files for it, read-only modes for others.
    let root = unsafe { libc::geteuid() } == 0;
    let lock = |on: bool| {
        let mut paths: Vec<&Path> = names.iter().map(PathBuf::as_path).collect();
        paths.push(&dir);
        for p in paths {
            let ok = if root {
                Command::new("chattr")
                    .arg(if on { "+i" } else { "-i" })
                    .arg(p)
                    .status()
                    .unwrap()
                    .success()
            } else {
                use std::os::unix::fs::PermissionsExt;
                let mode = if on { 0o555 } else { 0o755 };
                std::fs::set_permissions(p, std::fs::Permissions::from_mode(mode)).is_ok()
            };
            assert!(ok, "cannot lock {}", p.display());
        }
    };
    lock(true);
    let out = swarmex(&args);
    lock(false);
    assert!(!out.status.success());
    let err = stderr(&out);
    assert!(
        err.contains(dir.to_str().unwrap()),
        "the error names the folder: {err}"
    );
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(files(&dir), before, "the folder changed");
}

/// A folder a sweep is running into is locked: a second sweep into it is refused (exit 2) with the
/// folder and the process that holds it, and the lock dies with that process, killed or not.
#[test]
fn a_second_sweep_into_a_held_folder_is_refused_until_the_first_dies() {
    let tmp = tempfile::tempdir().unwrap();
    let file = experiment(tmp.path());
    let out = tmp.path().join("held");
    let out_s = out.to_str().unwrap();
    let (mut first, lines) = spawn(&sweep_args(&file, out_s), "sorted-rewrite=return");
    let deadline = Instant::now() + Duration::from_secs(120);
    loop {
        let left = deadline.saturating_duration_since(Instant::now());
        match lines.recv_timeout(left) {
            Ok(line) if line.contains("stopped at crash point sorted-rewrite") => break,
            Ok(_) => continue,
            Err(_) => panic!("the first sweep never stopped: {:?}", first.try_wait()),
        }
    }
    let second = swarmex(&sweep_args(&file, out_s));
    assert_eq!(second.status.code(), Some(2), "{}", stderr(&second));
    let message = stderr(&second);
    assert!(
        message.contains(out_s) && message.contains("is in use"),
        "{message}"
    );
    assert!(
        message.contains(&format!("process {}", first.id())),
        "{message}"
    );
    first.kill().unwrap();
    first.wait().unwrap();
    let again = swarmex(&sweep_args(&file, out_s));
    assert!(again.status.success(), "{}", stderr(&again));
}

/// Under a file-size limit (`ulimit -f`) a write past it is an error the sweep reports (exit 1), not a
/// signal that kills it mid-write: no temporary file is left, and the folder resumes to the end.
#[cfg(unix)]
#[test]
fn a_file_size_limit_is_an_error_that_leaves_no_temporaries() {
    let tmp = tempfile::tempdir().unwrap();
    let file = experiment(tmp.path());
    let out = tmp.path().join("limited");
    let script = format!(
        "ulimit -f 16; exec '{}' sweep '{file}' --out '{}' --threads 2",
        env!("CARGO_BIN_EXE_swarmex"),
        out.display()
    );
    let limited = Command::new("sh").args(["-c", &script]).output().unwrap();
    assert_eq!(limited.status.code(), Some(1), "{}", stderr(&limited));
    assert!(
        stderr(&limited).contains("File too large"),
        "{}",
        stderr(&limited)
    );
    let left: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".tmp"))
        .collect();
    assert!(left.is_empty(), "temporary files left: {left:?}");
    let again = swarmex(&sweep_args(&file, out.to_str().unwrap()));
    assert!(again.status.success(), "{}", stderr(&again));
}
