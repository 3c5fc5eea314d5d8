"""Writes table.md, the README's Explore-Bench tables, from the experiment's summary.csv.

Usage: python table.py summary.csv > table.md

Each cell: the mean steps to 98% known over the runs that reached it within 3000 steps, and in brackets
the runs of 10 that did not; the fastest strategy of a map in bold where all its runs finished. The
first tables are Explore-Bench's own scan (`sensor_shape = "explore-bench"`); the last compares it with
swarmex's square window and line of sight.
"""
import csv
import sys
from collections import Counter, defaultdict

STRATEGIES = ["tang-jarvis", "nearest-frontier", "minpos", "hungarian", "mmpf", "ebench-cost"]
FAITHFUL, SQUARE = "explore-bench", "square"


def main(path):
    rows = list(csv.DictReader(open(path)))
    cell = {(r["environment"], r["strategy"], r["robots"], r["sensor_shape"]): r for r in rows}
    maps = sorted({r["environment"] for r in rows})
    out = []
    for robots in ["2", "4"]:
        out.append(f"#### {robots} robots: mean steps to 98% (runs that did not reach it within 3000 steps)\n")
        out.append("| map | " + " | ".join(STRATEGIES) + " |")
        out.append("|---|" + "---:|" * len(STRATEGIES))
        wins = Counter()
        for m in maps:
            row = [cell[(m, s, robots, FAITHFUL)] for s in STRATEGIES]
            done = [r for r in row if int(r["incomplete"]) == 0 and r["steps_mean"]]
            best = min(done, key=lambda r: float(r["steps_mean"]))["strategy"] if done else None
            if best:
                wins[best] += 1
            texts = []
            for r in row:
                text = f"{float(r['steps_mean']):.0f}" if r["steps_mean"] else "-"
                if int(r["incomplete"]):
                    text += f" ({r['incomplete']})"
                texts.append(f"**{text}**" if r["strategy"] == best else text)
            out.append(f"| {m.removesuffix('.pgm')} | " + " | ".join(texts) + " |")
        out.append("")
        out.append("fastest (all runs complete): " + ", ".join(f"{s} {n}" for s, n in wins.most_common()))
        out.append("")
    out.append("#### Balance: mean spread (standard deviation) of the robots' explored shares, all maps\n")
    out.append("| robots | " + " | ".join(STRATEGIES) + " |")
    out.append("|---|" + "---:|" * len(STRATEGIES))
    for robots in ["2", "4"]:
        means = []
        for s in STRATEGIES:
            values = [float(cell[(m, s, robots, FAITHFUL)]["explored_std"]) for m in maps]
            means.append(f"{sum(values) / len(values):.3f}")
        out.append(f"| {robots} | " + " | ".join(means) + " |")
    out.append("")
    out.append("#### What the sensor decides: runs short of 98% after 3000 steps, of 120, and mean steps over all maps\n")
    out.append("| strategy | robots | explore-bench: short | square: short | explore-bench: steps | square: steps |")
    out.append("|---|---:|---:|---:|---:|---:|")
    for s in STRATEGIES:
        for robots in ["2", "4"]:
            short, steps = {}, {}
            for sensor in [FAITHFUL, SQUARE]:
                rs = [cell[(m, s, robots, sensor)] for m in maps]
                short[sensor] = sum(int(r["incomplete"]) for r in rs)
                means = [float(r["steps_mean"]) for r in rs if r["steps_mean"]]
                steps[sensor] = sum(means) / len(means)
            out.append(
                f"| {s} | {robots} | {short[FAITHFUL]} | {short[SQUARE]} | "
                f"{steps[FAITHFUL]:.0f} | {steps[SQUARE]:.0f} |"
            )
    print("\n".join(out))


if __name__ == "__main__":
    main(sys.argv[1])
