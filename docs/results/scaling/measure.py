"""How a sweep spreads over Slurm tasks and Dask workers on one machine: the paper study (8,000 runs)
locally on 1 and 2 threads, as a Slurm job array of 1, 2 and 8 tasks (one CPU each) on a one-node
cluster started here (as tests/cluster/test_slurm.py starts it), and on a Dask LocalCluster of 1 and 2
workers. Prints a markdown table: wall times, and the overheads per run and per task.

    python docs/results/scaling/measure.py [--swarmex target/release/swarmex] [--trials 200]

Needs slurm-wlm and munge (for the Slurm rows), and the swarmex package with dask[distributed].
"""

import argparse
import logging
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[3]
sys.path.insert(0, str(ROOT / "tests" / "cluster"))


def timed(fn):
    t = time.monotonic()
    fn()
    return time.monotonic() - t


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--swarmex", default=str(ROOT / "target" / "release" / "swarmex"))
    ap.add_argument("--trials", type=int, default=200)
    ap.add_argument("--only", choices=["local", "slurm", "dask"], action="append",
                    help="measure only these engines (the local one-thread sweep always runs)")
    args = ap.parse_args()
    exp = ROOT / "experiments" / "paper.toml"
    work = Path(tempfile.mkdtemp(prefix="swarmex-scaling-"))
    runs = 4 * 10 * args.trials
    rows = []

    def local(threads):
        out = work / f"local-{threads}"
        subprocess.run(
            [args.swarmex, "sweep", str(exp), "--trials", str(args.trials), "--threads", str(threads),
             "--out", str(out)],
            check=True, capture_output=True,
        )

    one = timed(lambda: local(1))
    rows.append(("local sweep, 1 thread", one, ""))
    if not args.only or "local" in args.only:
        rows.append(("local sweep, 2 threads", timed(lambda: local(2)), ""))
    per_run = one / runs

    import test_slurm  # the one-node cluster of the tests

    wanted = lambda engine: not args.only or engine in args.only  # noqa: E731

    (work / "slurm").mkdir()
    cluster = test_slurm.Cluster(work / "slurm")
    try:
        if wanted("slurm"):
            cluster.start()
        for tasks in [1, 2, 8] if wanted("slurm") else []:
            out = work / f"slurm-{tasks}"
            t = time.monotonic()
            said = subprocess.run(
                [args.swarmex, "slurm", str(exp), "--trials", str(args.trials), "--tasks", str(tasks),
                 "--out", str(out)],
                check=True, capture_output=True, text=True, env=cluster.env, cwd=work,
            ).stdout
            job = re.search(r"submitted job (\d+)", said).group(1)
            test_slurm.wait_for(
                "the array", lambda: cluster.run(["squeue", "-h", "-j", job]).strip() == "",
                timeout=3600, every=0.1,
            )
            wall = time.monotonic() - t
            shards = [str(work / f"slurm-{tasks}-shard-{k}") for k in range(1, tasks + 1)]
            merge = timed(
                lambda: subprocess.run(
                    [args.swarmex, "merge", *shards, "--out", str(out)], check=True, capture_output=True
                )
            )
            # Each task's own sweep time, from its log.
            inside = []
            for log in sorted(work.glob(f"slurm-{tasks}-*_*.out")):
                m = re.search(r"ran \d+ runs in ([0-9.]+) s", log.read_text())
                inside.append(float(m.group(1)))
            busy = sum(inside)
            note = (
                f"tasks' sweeps {min(inside):.1f}-{max(inside):.1f} s; outside them "
                f"{1e3 * (wall * min(tasks, 2) - busy) / tasks:.0f} ms a task; then merge {merge:.1f} s"
            )
            rows.append((f"Slurm job array, {tasks} task(s) of 1 CPU", wall, note))
    finally:
        cluster.stop()

    import dask.distributed as dd

    import swarmex

    for workers, chunk in [(1, None), (2, None), (1, 1)] if wanted("dask") else []:
        cl = dd.LocalCluster(
            n_workers=workers, threads_per_worker=1, processes=True, host="127.0.0.1",
            dashboard_address=None, silence_logs=logging.ERROR,
        )
        client = dd.Client(cl)
        trials = args.trials if chunk is None else max(1, args.trials // 10)
        n = 4 * 10 * trials
        out = work / f"dask-{workers}-{chunk}"
        experiment = exp if chunk is None else _paper(trials)
        wall = timed(
            lambda: swarmex.sweep(
                experiment, executor=client.get_executor(), out=out, progress=False,
                chunk_size=chunk,
            )
        )
        client.close()
        cl.close()
        over = 1e3 * (wall * workers - n * per_run) / n
        label = f"Dask, {workers} worker(s), " + ("default chunks" if chunk is None else "1 run a chunk")
        rows.append((label, wall, f"{n} runs; overhead {over:.2f} ms a run"))

    print(f"{runs} runs (the paper study at {args.trials} trials), {1e3 * per_run:.2f} ms a run on one thread\n")
    print("| engine | wall | ratio to 1 thread | notes |")
    print("|---|---:|---:|---|")
    for label, wall, note in rows:
        print(f"| {label} | {wall:.1f} s | {wall / one:.2f} | {note} |")


def _paper(trials):
    return {
        "name": "paper-small",
        "maps": ["maze", "random", "empty", "chamber"],
        "robots": list(range(1, 11)),
        "trials": trials,
        "seed": 0,
    }


if __name__ == "__main__":
    main()
