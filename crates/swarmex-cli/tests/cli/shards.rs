//! Shards of a sweep end to end: each folder holds its own shard alone, `status` tells how far each
//! is from the folders, `merge` refuses folders that do not cover the run set, and `slurm` writes the
//! job script (a cluster runs it in `tests/cluster/test_slurm.py`).

use crate::common::{ok, read, rejects, stderr, stdout, write};
use std::process::Command;

const SMALL: &str =
    "name = 'small'\nmaps = ['empty', 'random']\nrobots = [1, 3]\ntrials = 3\nseed = 5\n\
                     [config]\nsensor_range = [4, 6]\n";

#[test]
fn a_shards_folder_holds_that_shard_alone_and_says_how_far_it_is() {
    let tmp = tempfile::tempdir().unwrap();
    let exp = write(tmp.path(), "exp.toml", SMALL);
    let dir = |n: &str| tmp.path().join(n).to_string_lossy().into_owned();
    ok(&["sweep", &exp, "--out", &dir("s1"), "--shard", "1/3"]);
    assert_eq!(
        read(&tmp.path().join("s1/shard.toml")),
        "shard = \"1/3\"\ntrials = 3\n"
    );
    // Another shard, another trial count or the whole run set into it: refused, nothing changed.
    let before = read(&tmp.path().join("s1/runs.csv"));
    rejects(
        &["sweep", &exp, "--out", &dir("s1"), "--shard", "2/3"],
        "holds shard 1/3 of 3 trials of its experiment, not shard 2/3 of 3 trials",
    );
    rejects(
        &[
            "sweep",
            &exp,
            "--out",
            &dir("s1"),
            "--shard",
            "1/3",
            "--trials",
            "4",
        ],
        "not shard 1/3 of 4 trials",
    );
    rejects(
        &["sweep", &exp, "--out", &dir("s1")],
        "not the whole run set",
    );
    assert_eq!(read(&tmp.path().join("s1/runs.csv")), before);
    // A whole sweep's folder takes no shard.
    ok(&["sweep", &exp, "--out", &dir("whole")]);
    rejects(
        &["sweep", &exp, "--out", &dir("whole"), "--shard", "1/3"],
        "holds the whole run set of its experiment, not shard 1/3",
    );
    rejects(
        &["sweep", &exp, "--shard", "4/3"],
        "expected K/N with 1 <= K <= N",
    );
    // Shard 2 cut short: status counts its rows from the folder alone.
    ok(&["sweep", &exp, "--out", &dir("s2"), "--shard", "2/3"]);
    let runs = tmp.path().join("s2/runs.csv");
    let text = read(&runs);
    let kept: Vec<&str> = text.lines().take(4).collect();
    std::fs::write(&runs, kept.join("\n") + "\n").unwrap();
    let table = ok(&["status", &dir("s1"), &dir("s2")]);
    assert!(table.contains("| 1/3 | 8 | 8 | 100% |"), "{table}");
    assert!(table.contains("| 2/3 | 3 | 8 | 38% |"), "{table}");
    assert!(
        table
            .contains("small: 11 of 24 runs (46%) in 2 of 3 shards; no folder given for shard 3/3"),
        "{table}"
    );
    // merge: the missing shard and the short one named, nothing written; --partial merges.
    let merged = tmp.path().join("merged");
    rejects(
        &["merge", &dir("s1"), &dir("s2"), "--out", &dir("merged")],
        "the folders hold 11 of the experiment's 24 runs (shard 2/3 in",
    );
    rejects(
        &["merge", &dir("s1"), &dir("s2"), "--out", &dir("merged")],
        "has 3 of 8; no folder holds shard 3/3)",
    );
    assert!(!merged.exists());
    ok(&[
        "merge",
        &dir("s1"),
        &dir("s2"),
        "--out",
        &dir("merged"),
        "--partial",
    ]);
    assert_eq!(read(&merged.join("runs.csv")).lines().count(), 12);
    // The shard resumes; the three merge into the whole, into shard 1's folder too.
    ok(&["sweep", &exp, "--out", &dir("s2"), "--shard", "2/3"]);
    ok(&["sweep", &exp, "--out", &dir("s3"), "--shard", "3/3"]);
    ok(&["merge", &dir("s1"), &dir("s2"), &dir("s3")]);
    assert_eq!(
        read(&tmp.path().join("s1/runs.csv")),
        read(&tmp.path().join("whole/runs.csv"))
    );
    assert!(!tmp.path().join("s1/shard.toml").exists(), "the whole now");
    // Shards of different trial counts do not make one run set.
    ok(&[
        "sweep",
        &exp,
        "--out",
        &dir("t1"),
        "--shard",
        "1/2",
        "--trials",
        "2",
    ]);
    ok(&[
        "sweep",
        &exp,
        "--out",
        &dir("t2"),
        "--shard",
        "2/2",
        "--trials",
        "4",
    ]);
    rejects(
        &["merge", &dir("t1"), &dir("t2")],
        "shards of run sets of different trials",
    );
}

#[test]
fn slurm_writes_the_job_script_and_refuses_what_slurm_would() {
    let tmp = tempfile::tempdir().unwrap();
    let exp = write(tmp.path(), "exp.toml", SMALL);
    let out = tmp.path().join("res").to_string_lossy().into_owned();
    let said = ok(&[
        "slurm",
        &exp,
        "--tasks",
        "4",
        "--cpus-per-task",
        "2",
        "--time",
        "1:30:00",
        "--partition",
        "short",
        "--account",
        "lab-1",
        "--trials",
        "2",
        "--set",
        "max_steps=900",
        "--out",
        &out,
        "--no-submit",
    ]);
    assert!(said.contains("(4 tasks of 2 CPUs, 16 runs)"), "{said}");
    let script = read(&tmp.path().join("res.sbatch"));
    for line in [
        "#SBATCH --array=1-4\n",
        "#SBATCH --cpus-per-task=2\n",
        "#SBATCH --time=1:30:00\n",
        "#SBATCH --partition=short\n",
        "#SBATCH --account=lab-1\n",
        "SHARDS=4\n",
        " sweep \"$EXPERIMENT\" '--trials' '2' '--set' 'max_steps=900' \\\n",
        "    --shard \"${SLURM_ARRAY_TASK_ID}/${SHARDS}\" \\\n",
        "    --out \"${OUT}-shard-${SLURM_ARRAY_TASK_ID}\"\n",
    ] {
        assert!(script.contains(line), "{line:?} in\n{script}");
    }
    assert!(script.starts_with("#!/bin/bash\n"));
    for (args, needle) in [
        (vec!["--tasks", "0"], "--tasks"),
        (vec!["--tasks", "25"], "the experiment has 24 runs"),
        (
            vec!["--tasks", "2", "--time", "soon"],
            "expected a Slurm time limit",
        ),
        (
            vec!["--tasks", "2", "--partition", "a b"],
            "expected a name of letters",
        ),
        (
            vec!["--tasks", "2", "--set", "sensor_range=-1"],
            "--set sensor_range=-1",
        ),
    ] {
        let mut all = vec!["slurm", exp.as_str(), "--no-submit"];
        all.extend(args);
        rejects(&all, needle);
    }
    // Without Slurm on the PATH: the script is written, the submission refused with the reason.
    let run = Command::new(env!("CARGO_BIN_EXE_swarmex"))
        .args(["slurm", &exp, "--tasks", "2", "--out", &out])
        .env("PATH", tmp.path())
        .output()
        .unwrap();
    assert_eq!(run.status.code(), Some(2), "{}", stderr(&run));
    assert!(stderr(&run).contains("sbatch: "), "{}", stderr(&run));
    assert!(stderr(&run).contains("--no-submit writes the script only"));
    assert!(stdout(&run).contains("wrote "));
}
