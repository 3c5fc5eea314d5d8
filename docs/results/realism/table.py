"""The realism experiment's tables from its runs.csv: for each setting (a team) and map, each
strategy's mean exploration time T over its runs (incomplete runs counted at the steps they stopped
at, and counted), the winner and its lead over the next; then each strategy's time relative to its
own time with the paper's sensor, averaged over the maps.

    python3 docs/results/realism/table.py RESULTS/runs.csv > docs/results/realism/table.md
"""

import csv
import sys
from collections import defaultdict

rows = list(csv.DictReader(open(sys.argv[1])))
settings, maps, strategies = [], [], []
for r in rows:
    for value, seen in ((r["team"], settings), (r["environment"], maps), (r["strategy"], strategies)):
        if value not in seen:
            seen.append(value)
runs = defaultdict(list)
for r in rows:
    runs[(r["team"], r["environment"], r["strategy"])].append(r)


def mean_steps(key):
    rs = runs[key]
    return sum(int(r["steps"]) for r in rs) / len(rs), sum(r["complete"] != "true" for r in rs), len(rs)


def short(m):
    name = m.rsplit("/", 1)[-1].rsplit(".", 1)[0]
    return {"maze?seed=2003&corridor=5": "maze, corridors 5 wide", "warehouse-10-20-10-2-1": "warehouse"}.get(name, name)


print("## Which strategy explores fastest, by setting and map\n")
print("Mean steps T over the runs (an incomplete run counts at the step it stopped); the winner, its lead")
print("over the runner-up, and how many of its runs did not finish. `*`: some strategy left runs unfinished.\n")
print("| setting | " + " | ".join(short(m) for m in maps) + " |")
print("|---|" + "---|" * len(maps))
wins = defaultdict(lambda: defaultdict(int))
for s in settings:
    cells = []
    for m in maps:
        ranked = sorted((mean_steps((s, m, st))[0], st) for st in strategies)
        (t1, w), (t2, _) = ranked[0], ranked[1]
        unfinished = sum(mean_steps((s, m, st))[1] for st in strategies)
        own = mean_steps((s, m, w))[1]
        cells.append(f"{w} {t1:.0f} (-{100 * (t2 - t1) / t2:.0f}%){' ' + str(own) + ' unfinished' if own else ''}{' *' if unfinished else ''}")
        wins[s][w] += 1
    print(f"| {s} | " + " | ".join(cells) + " |")

print("\n## Each strategy's time against its own with the paper's sensor\n")
print("Mean over the maps of T(setting) / T(all around), per strategy; in brackets the runs (of all maps)")
print("that did not finish.\n")
print("| setting | " + " | ".join(strategies) + " |")
print("|---|" + "---:|" * len(strategies))
base = settings[0]
for s in settings:
    cells = []
    for st in strategies:
        ratios = [mean_steps((s, m, st))[0] / mean_steps((base, m, st))[0] for m in maps]
        unfinished = sum(mean_steps((s, m, st))[1] for m in maps)
        cells.append(f"{sum(ratios) / len(ratios):.2f}" + (f" ({unfinished})" if unfinished else ""))
    print(f"| {s} | " + " | ".join(cells) + " |")

print("\n## The mixed team against the uniform one of equal cost\n")
print("Mean steps and mean energy per map, scout 1 + carrier 3 against four robots at move_cost 1.25.\n")
mixed = next(s for s in settings if s.startswith("scout"))
uniform = next(s for s in settings if s.startswith("uniform"))
print("| map | strategy | steps, mixed | steps, uniform | energy, mixed | energy, uniform |")
print("|---|---|---:|---:|---:|---:|")
for m in maps:
    for st in strategies:
        e = lambda s: sum(float(r["energy"]) for r in runs[(s, m, st)]) / len(runs[(s, m, st)])
        print(f"| {short(m)} | {st} | {mean_steps((mixed, m, st))[0]:.0f} | {mean_steps((uniform, m, st))[0]:.0f}"
              f" | {e(mixed):.0f} | {e(uniform):.0f} |")
