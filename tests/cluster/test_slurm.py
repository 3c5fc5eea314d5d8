"""A sweep on a real Slurm cluster: a one-node cluster on this machine (munged, slurmctld and slurmd from
Debian's slurm-wlm and munge, a generated slurm.conf, 2 CPUs, 127.0.0.1 only), the repository's job
script submitted as written, merged, and compared byte for byte with an unsharded sweep; then one array
task cancelled mid-run and submitted again (it resumes its shard), and `swarmex slurm --wait`.

Skipped, with the reason, where the daemons are not installed. The daemons are stopped by their PIDs at
the end.
"""

import getpass
import os
import shutil
import signal
import socket
import subprocess
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SWARMEX = os.environ.get("SWARMEX_BIN", str(ROOT / "target" / "debug" / "swarmex"))
SCRIPT = ROOT / "scripts" / "slurm" / "sweep.sbatch"
DAEMONS = ["munged", "slurmctld", "slurmd", "sbatch", "squeue", "scancel", "sinfo"]

# 2 maps x 2 strategies x 2 team sizes x 60 trials: 480 runs, a few seconds a shard.
EXPERIMENT = """name = "cluster"
description = "A sweep sized for the cluster tests"
maps = ["random", "maze"]
robots = [2, 6]
trials = 60
seed = 3
strategies = ["tang-jarvis", "minpos"]
"""

OUTPUTS = ["runs.csv", "coverage.csv", "summary.csv", "summary.md", "compare.md"]


def which(name):
    return shutil.which(name) or shutil.which(name, path="/usr/sbin:/sbin")


missing = [d for d in DAEMONS if which(d) is None]
pytestmark = pytest.mark.skipif(
    bool(missing),
    reason=f"Slurm is not installed here (no {', '.join(missing)}): apt-get install slurm-wlm munge",
)


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_for(what, check, timeout=60.0, every=0.2):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        got = check()
        if got:
            return got
        time.sleep(every)
    raise AssertionError(f"timed out waiting for {what}")


class Cluster:
    """A one-node Slurm cluster in `root`, its daemons' PIDs kept to stop them."""

    def __init__(self, root: Path):
        self.root = root
        self.pids = {}
        self.env = dict(os.environ, SLURM_CONF=str(root / "slurm.conf"))

    def start(self):
        r = self.root
        for d in ["munge", "state", "spool", "log"]:
            (r / d).mkdir(mode=0o700)
        key = r / "munge" / "munge.key"
        key.write_bytes(os.urandom(1024))
        key.chmod(0o600)
        socket_path = r / "munge" / "munge.socket"
        subprocess.run(
            [
                which("munged"), "--force",
                f"--socket={socket_path}", f"--key-file={key}",
                f"--log-file={r / 'log' / 'munged.log'}",
                f"--pid-file={r / 'munge' / 'munged.pid'}",
                f"--seed-file={r / 'munge' / 'munged.seed'}",
            ],
            check=True,
        )
        self.pids["munged"] = self.read_pid(r / "munge" / "munged.pid")
        host = socket.gethostname().split(".")[0]
        ctld, slurmd = free_port(), free_port()
        (r / "slurm.conf").write_text(
            f"""ClusterName=swarmex-test
SlurmctldHost={host}(127.0.0.1)
SlurmctldPort={ctld}
SlurmdPort={slurmd}
SlurmUser={getpass.getuser()}
SlurmdUser={getpass.getuser()}
AuthType=auth/munge
AuthInfo=socket={socket_path}
CredType=cred/munge
StateSaveLocation={r / 'state'}
SlurmdSpoolDir={r / 'spool'}
SlurmctldPidFile={r / 'slurmctld.pid'}
SlurmdPidFile={r / 'slurmd.pid'}
SlurmctldLogFile={r / 'log' / 'slurmctld.log'}
SlurmdLogFile={r / 'log' / 'slurmd.log'}
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
InactiveLimit=0
MinJobAge=300
KillWait=5
Waittime=0
NodeName={host} NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP
"""
        )
        conf = str(r / "slurm.conf")
        subprocess.run([which("slurmctld"), "-c", "-f", conf], check=True, env=self.env)
        self.pids["slurmctld"] = wait_for(
            "slurmctld's pid file", lambda: self.read_pid(r / "slurmctld.pid", quiet=True)
        )
        subprocess.run([which("slurmd"), "-f", conf], check=True, env=self.env)
        self.pids["slurmd"] = wait_for(
            "slurmd's pid file", lambda: self.read_pid(r / "slurmd.pid", quiet=True)
        )
        wait_for("the node to be idle", lambda: self.run(["sinfo", "-h", "-o", "%t"]).strip() == "idle")

    @staticmethod
    def read_pid(path, quiet=False):
        try:
            return int(Path(path).read_text().strip())
        except (OSError, ValueError):
            if quiet:
                return None
            raise

    def run(self, args, **kw):
        return subprocess.run(
            [which(args[0]), *args[1:]], check=True, capture_output=True, text=True, env=self.env, **kw
        ).stdout

    def stop(self):
        for name in ["slurmd", "slurmctld", "munged"]:
            pid = self.pids.get(name)
            if pid is None:
                continue
            try:
                os.kill(pid, signal.SIGTERM)
            except ProcessLookupError:
                continue
            end = time.monotonic() + 20
            while time.monotonic() < end:
                try:
                    os.kill(pid, 0)
                except ProcessLookupError:
                    break
                time.sleep(0.1)
            else:
                os.kill(pid, signal.SIGKILL)

    def logs(self):
        return "\n".join(
            f"--- {p.name}\n{p.read_text(errors='replace')[-3000:]}" for p in sorted(self.root.glob("**/*.log"))
        )


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    c = Cluster(tmp_path_factory.mktemp("slurm"))
    try:
        c.start()
        yield c
    finally:
        c.stop()


@pytest.fixture(scope="module")
def work(tmp_path_factory):
    """The experiment file and an unsharded sweep of it, the reference every merge must equal."""
    d = tmp_path_factory.mktemp("work")
    exp = d / "cluster.toml"
    exp.write_text(EXPERIMENT)
    subprocess.run([SWARMEX, "sweep", str(exp), "--out", str(d / "whole")], check=True, capture_output=True)
    return d, exp


def array_env(cluster, exp, out, shards):
    return dict(
        cluster.env, EXPERIMENT=str(exp), OUT=str(out), SHARDS=str(shards), SWARMEX=SWARMEX
    )


def submit(cluster, work_dir, env, array, wait):
    args = [
        which("sbatch"), "--parsable", f"--array={array}", "--cpus-per-task=1",
        f"--chdir={work_dir}", f"--output={work_dir}/slurm-%A_%a.out",
    ]
    if wait:
        args.append("--wait")
    ran = subprocess.run([*args, str(SCRIPT)], capture_output=True, text=True, env=env)
    assert ran.returncode == 0 or not wait, f"{ran.stderr}\n{cluster.logs()}"
    return ran.stdout.strip().split(";")[0]


def assert_same(merged: Path, whole: Path):
    for name in OUTPUTS:
        assert (merged / name).read_bytes() == (whole / name).read_bytes(), name


def shard_rows(folder: Path):
    runs = folder / "runs.csv"
    return max(0, len(runs.read_text().splitlines()) - 1) if runs.exists() else 0


def test_the_job_array_as_written_merges_to_the_unsharded_sweep(cluster, work):
    d, exp = work
    out = d / "array"
    started = time.monotonic()
    submit(cluster, d, array_env(cluster, exp, out, 4), "1-4", wait=True)
    print(f"job array of 4 tasks: {time.monotonic() - started:.1f} s")
    folders = [str(d / f"array-shard-{k}") for k in range(1, 5)]
    status = subprocess.run([SWARMEX, "status", *folders], check=True, capture_output=True, text=True).stdout
    assert "cluster: 480 of 480 runs (100%) in 4 of 4 shards" in status, status
    subprocess.run([SWARMEX, "merge", *folders, "--out", str(out)], check=True, capture_output=True)
    assert_same(out, d / "whole")


def test_a_cancelled_task_resumes_its_shard_when_submitted_again(cluster, work):
    d, exp = work
    out = d / "cancel"
    env = array_env(cluster, exp, out, 4)
    job = submit(cluster, d, env, "1-4", wait=False)
    shard2 = d / "cancel-shard-2"
    wait_for("shard 2's first rows", lambda: shard_rows(shard2) >= 3, every=0.02)
    cluster.run(["scancel", f"{job}_2"])
    wait_for("the array to end", lambda: cluster.run(["squeue", "-h", "-j", job]).strip() == "", timeout=120)
    done = shard_rows(shard2)
    assert 3 <= done < 120, f"shard 2 was cancelled mid-run ({done} of 120 rows)"
    status = subprocess.run([SWARMEX, "status", str(shard2)], check=True, capture_output=True, text=True).stdout
    assert f"| 2/4 | {done} | 120 |" in status, status
    folders = [str(d / f"cancel-shard-{k}") for k in range(1, 5)]
    refused = subprocess.run([SWARMEX, "merge", *folders, "--out", str(out)], capture_output=True, text=True)
    assert refused.returncode == 2 and "shard 2/4 in" in refused.stderr, refused.stderr
    # Task 2 again: it resumes where it stopped.
    again = submit(cluster, d, env, "2", wait=True)
    log = (d / f"slurm-{again}_2.out").read_text()
    assert f"120 runs in shard 2/4, {done} already in" in log, log
    assert shard_rows(shard2) == 120
    subprocess.run([SWARMEX, "merge", *folders, "--out", str(out)], check=True, capture_output=True)
    assert_same(out, d / "whole")


def test_swarmex_slurm_submits_waits_and_merges(cluster, work):
    d, exp = work
    out = d / "command"
    ran = subprocess.run(
        [SWARMEX, "slurm", str(exp), "--tasks", "3", "--time", "10:00", "--partition", "test",
         "--out", str(out), "--wait"],
        capture_output=True, text=True, env=cluster.env, cwd=d,
    )
    assert ran.returncode == 0, f"{ran.stdout}\n{ran.stderr}\n{cluster.logs()}"
    assert "merged 480 runs from 3 folders" in ran.stdout
    assert_same(out, d / "whole")
