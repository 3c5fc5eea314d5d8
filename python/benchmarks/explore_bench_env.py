"""Environment steps a second of Explore-Bench's own grid environment for learning (its
`onpolicy/envs/GridEnv/GridEnv.py`, the environment its MAPPO training steps), on swarmex's 50 x 50
maze with 4 robots, for the throughput table beside `vector_env.py`'s.

    python python/benchmarks/explore_bench_env.py EXPLORE_BENCH [--steps 300]

EXPLORE_BENCH is a checkout of efc-robot/Explore-Bench (ce3b98a). Its code runs unchanged; what it needs
only to draw (its window, gym's spaces) is replaced by empty stand-ins, and its `reset`, which reads a
map from a fixed folder, is pointed at the maze written as a PGM (254 free, 0 obstacle, in a margin of
unknown cells). Its action is
each robot's goal cell, walked along its A* path in one step. Two kinds of goal are timed:

- `one cell`: a free neighbour of each robot, drawn at random: one move a robot, as a swarmex step;
- `frontier`: a known free cell beside unknown space, drawn at random among the robot's own map's,
  as its learned policies choose them (one step walks the whole path).

Needs numpy and pillow. Each figure is the best of three runs of `--steps` steps.
"""

import argparse
import contextlib
import io
import importlib
import os
import random
import sys
import tempfile
import time
import types

import numpy as np
from PIL import Image

import swarmex

ROBOTS = 4


def grid_env_class(checkout):
    """Explore-Bench's GridEnv class, imported from the checkout with stand-ins for drawing."""
    folder = os.path.join(checkout, "onpolicy", "onpolicy", "envs", "GridEnv")
    gym = types.ModuleType("gym")
    gym.Env = object
    stand_in = lambda *a, **k: None  # noqa: E731
    gym.spaces = types.SimpleNamespace(Box=stand_in, Discrete=stand_in, Dict=stand_in, Tuple=stand_in)
    sys.modules["gym"] = gym
    package = types.ModuleType("ebgrid")
    package.__path__ = [folder]
    sys.modules["ebgrid"] = package
    window = types.ModuleType("ebgrid.window")
    window.Window = object
    sys.modules["ebgrid.window"] = window
    return importlib.import_module("ebgrid.GridEnv")


def maze_pgm(folder, margin):
    """swarmex's maze (the vector benchmark's map) as a PGM of Explore-Bench's codes, inside a margin
    of unknown cells (205) as wide as the sensor: its scan fails on a window the map's edge cuts, and
    its own maps have such a margin."""
    truth = swarmex.Simulation("maze", robots=ROBOTS, seed=0).truth
    image = np.where(truth == swarmex.FREE, 254, 0).astype(np.uint8)
    image = np.pad(image, margin, constant_values=205)
    path = os.path.join(folder, "maze.pgm")
    Image.fromarray(image).save(path)
    return path


def environment(module, pgm, sensor_cells):
    # Its reset draws a map file from a fixed folder: give it ours.
    module.os = types.SimpleNamespace(
        listdir=lambda _: [os.path.basename(pgm)],
        path=types.SimpleNamespace(join=lambda *_: pgm),
    )
    return module.GridEnv(0.1, sensor_cells * 0.1, ROBOTS, 10_000)


def neighbour_goals(env, rng):
    goals = []
    for x, y in env.agent_pos:
        free = [(x + dx, y + dy) for dx in (-1, 0, 1) for dy in (-1, 0, 1)
                if (dx or dy) and env.gt_map[x + dx, y + dy] == 254]
        goals.append(list(free[rng.integers(len(free))]))
    return goals


def frontier_goals(env, rng):
    goals = []
    for i, (x, y) in enumerate(env.agent_pos):
        own = env.built_map[i]
        free = own == 254
        unknown = np.pad(own == 205, 1)
        beside = unknown[:-2, 1:-1] | unknown[2:, 1:-1] | unknown[1:-1, :-2] | unknown[1:-1, 2:]
        cells = np.argwhere(free & beside & (env.gt_map == 254))
        cells = [c for c in cells.tolist() if c != [x, y]]
        goals.append(cells[rng.integers(len(cells))] if cells else neighbour_goals(env, rng)[i])
    return goals


def rate(env, goals, steps):
    def once():
        random.seed(0)
        rng = np.random.default_rng(0)
        env.reset()
        taken = 0
        t = time.perf_counter()
        while taken < steps:
            # It prints a line when a goal is not free or a robot is at its goal.
            with contextlib.redirect_stdout(io.StringIO()):
                _, _, dones, _ = env.step(goals(env, rng))
            taken += 1
            if dones[0]:
                env.reset()
        return time.perf_counter() - t

    return steps / min(once() for _ in range(3))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("checkout")
    ap.add_argument("--steps", type=int, default=300)
    args = ap.parse_args()
    module = grid_env_class(args.checkout)
    sensor = int(swarmex.run(env="maze", robots=ROBOTS)["config"]["sensor_range"])
    with tempfile.TemporaryDirectory() as folder:
        pgm = maze_pgm(folder, sensor + 1)
        env = environment(module, pgm, sensor)
        print(f"Explore-Bench GridEnv, maze 50 x 50, {ROBOTS} robots, sensor {sensor} cells\n")
        print("| goals | env steps/s | robot-steps/s |")
        print("|---|---:|---:|")
        for name, goals in [("one cell", neighbour_goals), ("frontier", frontier_goals)]:
            r = rate(env, goals, args.steps)
            print(f"| {name} | {r:,.1f} | {ROBOTS * r:,.1f} |")


if __name__ == "__main__":
    main()
