"""Records Explore-Bench's own planner runs step by step, as its grid simulator makes them.

Usage: python record.py EXPLORE_BENCH MAP ROBOTS SEED OUT.jsonl [PLANNER [STARTS [STEPS]]]

EXPLORE_BENCH is a checkout of efc-robot/Explore-Bench (at ce3b98a); MAP one of its grid maps
(onpolicy/onpolicy/envs/GridEnv/datasets/MAP.pgm); PLANNER `cost` (the default: `step_for_cost`) or
`mmpf` (`step_for_mmpf`); STARTS, if given, each robot's start as JSON `[[row, col], ...]` in place of the
random ones; STEPS the most steps (3000). Needs numpy and pillow. Its simulator
(grid_simulator/GridEnv.py and Astar.py) runs unchanged: `reset_for_traditional` with Python's and numpy's
seeds set to SEED, then the planner's step every step until more than 98% of the map's non-205 cells are
known, or STEPS steps. Its window and gym are not needed for that and are replaced by empty stand-ins;
given starts are fed to `reset_for_traditional`'s draws.

Line 1: `starts`, `total` (its `total_cell_size`), `known0`; then one line a step: `step`, `cov`, `known`,
`goal` (each robot's goal this step), `pos` (each robot's cell after it), `msgs` (what it printed).
Cells are its `[row, col]`.
"""
import contextlib
import io
import json
import os
import random
import sys
import types

import numpy as np


def simulator(checkout):
    gym = types.ModuleType("gym")
    gym.Env = object
    stand_in = lambda *a, **k: None
    gym.spaces = types.SimpleNamespace(Box=stand_in, Discrete=stand_in, Dict=stand_in, Tuple=stand_in)
    sys.modules["gym"] = gym
    window = types.ModuleType("window")
    window.Window = object
    sys.modules["window"] = window
    sys.path.insert(0, os.path.join(checkout, "grid_simulator"))
    from GridEnv import GridEnv

    return GridEnv


def record(checkout, name, robots, seed, out, planner="cost", starts=None, steps=3000):
    GridEnv = simulator(checkout)
    random.seed(seed)
    np.random.seed(seed)
    maps = os.path.join(checkout, "onpolicy/onpolicy/envs/GridEnv/datasets")
    env = GridEnv(0.1, 3.5, robots, 3000, os.path.join(maps, f"{name}.pgm"))
    env.plot_map_with_path = lambda: None
    draw = random.randint
    if starts:
        # reset_for_traditional draws a row, a column and a heading for each robot.
        given = [v for row, col in starts for v in (row, col, 0)]
        random.randint = lambda a, b: given.pop(0) if given else draw(a, b)
    env.reset_for_traditional()
    random.randint = draw
    goals = []
    goal_of = getattr(env, f"get_goal_for_{planner}")
    step = getattr(env, f"step_for_{planner}")

    def noted():
        g = goal_of()
        goals.append(g.tolist())
        return g

    setattr(env, f"get_goal_for_{planner}", noted)
    total = int(env.total_cell_size)
    known = int(np.sum(env.complete_map != 205))
    with open(out, "w") as f:
        starts = [list(map(int, p)) for p in env.agent_pos]
        f.write(json.dumps({"starts": starts, "total": total, "known0": known}) + "\n")
        for k in range(1, steps + 1):
            printed = io.StringIO()
            with contextlib.redirect_stdout(printed):
                step()
            known = int(np.sum(env.complete_map != 205))
            line = {
                "step": k,
                "cov": round(known / total, 5),
                "known": known,
                "goal": goals[-1],
                "pos": [list(map(int, p)) for p in env.agent_pos],
                "msgs": [m for m in printed.getvalue().splitlines() if m],
            }
            f.write(json.dumps(line) + "\n")
            f.flush()
            if known / total > 0.98:
                break


if __name__ == "__main__":
    checkout, name, robots, seed, out = sys.argv[1:6]
    planner = sys.argv[6] if len(sys.argv) > 6 else "cost"
    starts = json.loads(sys.argv[7]) if len(sys.argv) > 7 else None
    steps = int(sys.argv[8]) if len(sys.argv) > 8 else 3000
    record(checkout, name, int(robots), int(seed), out, planner, starts, steps)
