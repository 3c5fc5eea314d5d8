"""Draws the learning curve of python/examples/ppo_explore.py and writes its evaluation's table.

    python docs/results/ppo/summarise.py OUT

OUT is the folder `ppo_explore.py train` and `evaluate` wrote (curve.csv, evaluation.csv). Writes
docs/images/ppo-curve.png and docs/results/ppo/table.md, and copies the two CSV files beside this
script.
"""

import csv
import json
import shutil
import statistics
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[2]


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def rolling(values, k=10):
    """The mean of each value and the k - 1 before it (fewer at the start)."""
    return [sum(values[max(0, i - k + 1) : i + 1]) / (i + 1 - max(0, i - k + 1)) for i in range(len(values))]


def curve(out):
    data = rows(out / "curve.csv")
    args = json.loads((out / "args.json").read_text())
    steps = [int(r["robot_steps"]) / 1e6 for r in data]
    known = [100 * float(r["mean_known"]) for r in data]
    returns = [float(r["mean_return"]) for r in data]
    fig, known_ax = plt.subplots(figsize=(7, 3.6), dpi=110)
    known_ax.plot(steps, known, color="tab:blue", alpha=0.25, linewidth=0.8)
    known_ax.plot(steps, rolling(known), color="tab:blue", linewidth=2)
    known_ax.set_xlabel("robot-steps trained (millions)")
    known_ax.set_ylabel("known at the episode's end (%)", color="tab:blue")
    known_ax.set_ylim(0, 100)
    ret_ax = known_ax.twinx()
    ret_ax.plot(steps, returns, color="tab:orange", alpha=0.25, linewidth=0.8)
    ret_ax.plot(steps, rolling(returns), color="tab:orange", linewidth=2)
    ret_ax.set_ylabel("team's return", color="tab:orange")
    minutes = float(data[-1]["minutes"])
    size = args["size"]
    known_ax.set_title(
        f"IPPO on maze?split=train, {size} x {size}, {args['robots']} robots "
        f"({minutes:.0f} min on 2 cores; lines: means of 10 updates)", fontsize=9
    )
    fig.tight_layout()
    fig.savefig(ROOT / "docs" / "images" / "ppo-curve.png")


def table(out):
    data = rows(out / "evaluation.csv")
    n = len(data)
    names = {"policy": "IPPO (moves drawn from the policy)", "nearest-frontier": "nearest-frontier",
             "tang-jarvis": "tang-jarvis"}
    done_key = {"policy": "policy_steps"}
    every = [r for r in data if all(r[done_key.get(k, k)] for k in names)]
    lines = [
        f"| strategy | maps explored (of {n}) | mean steps to explore, the {len(every)} maps all three "
        f"explored | mean steps to 90% known (maps where it never was) |",
        "|---|---:|---:|---:|",
    ]
    for key, label in names.items():
        done = [r for r in data if r[done_key.get(key, key)]]
        both = [int(r[done_key.get(key, key)]) for r in every]
        t90 = [int(r[f"{key}_t90"]) for r in data if r[f"{key}_t90"]]
        common = f"{statistics.mean(both):.0f}" if both else "-"
        short = f" ({n - len(t90)} never)" if len(t90) < n else ""
        lines.append(f"| {label} | {len(done)} | {common} | {statistics.mean(t90):.0f}{short} |")
    unfinished = [float(r["policy_known"]) for r in data if not r["policy_steps"]]
    if unfinished:
        lines.append("")
        lines.append(f"Where the policy did not finish within the limit, it knew {100 * statistics.mean(unfinished):.0f}% "
                     f"of the map on average (lowest {100 * min(unfinished):.0f}%).")
    (HERE / "table.md").write_text("\n".join(lines) + "\n")


def main():
    out = Path(sys.argv[1])
    curve(out)
    table(out)
    for name in ("curve.csv", "evaluation.csv"):
        shutil.copy(out / name, HERE / name)


if __name__ == "__main__":
    main()
