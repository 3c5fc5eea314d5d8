"""Environment steps a second of `swarmex.gym.VectorExplorationEnv` against the single environment
stepped from Python: 50 x 50 maze, 4 robots, a window of 11 x 11 (`view = 5`) or the whole map, random
moves drawn beforehand, episodes of at most 200 steps (autoreset inside the timing); and the window with
every channel (frontier, Self-Map, Others-Map).

    python python/benchmarks/vector_env.py [--steps 2000]

Each figure is the best of three; robot-steps are environment steps times 4.
"""

import argparse
import os
import time

import numpy as np

from swarmex.gym import ExplorationEnv, VectorExplorationEnv

ROBOTS = 4


def best(fn, repeats=3):
    return min(fn() for _ in range(repeats))


def vector(n, view, steps, channels=()):
    env = VectorExplorationEnv(n, map="maze", robots=ROBOTS, view=view, max_steps=200, channels=channels)
    env.reset(seed=0)
    moves = np.random.default_rng(0).integers(0, 9, size=(steps, n, ROBOTS))

    def run():
        t = time.perf_counter()
        for a in moves:
            env.step(a)
        return time.perf_counter() - t

    return n * steps / best(run)


def single(view, steps, channels=()):
    env = ExplorationEnv(map="maze", robots=ROBOTS, view=view, max_steps=200, channels=channels)
    env.reset(seed=0)
    moves = np.random.default_rng(0).integers(0, 9, size=(steps, ROBOTS))

    def run():
        t = time.perf_counter()
        for a in moves:
            _, _, te, tr, _ = env.step(a)
            if te or tr:
                env.reset(seed=0)
        return time.perf_counter() - t

    return steps / best(run)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=int, default=2000)
    args = ap.parse_args()
    print(f"{os.cpu_count()} cores; maze 50 x 50, {ROBOTS} robots, {args.steps} steps an environment\n")
    print("| observation | environments | env steps/s | robot-steps/s | against one from Python |")
    print("|---|---:|---:|---:|---:|")
    every = ("frontier", "self_map", "others_map")
    rows = [(5, (), "window 11 x 11"), (None, (), "whole map"), (5, every, "window 11 x 11, all channels")]
    for view, channels, label in rows:
        one = single(view, max(200, args.steps // 4), channels)
        print(f"| {label} | 1, `ExplorationEnv` from Python | {one:,.0f} | {ROBOTS * one:,.0f} | 1.0 |")
        for n in [1, 8, 64, 256]:
            steps = max(50, args.steps // max(1, n // 8))
            rate = vector(n, view, steps, channels)
            print(f"| {label} | {n} | {rate:,.0f} | {ROBOTS * rate:,.0f} | {rate / one:.1f} |")


if __name__ == "__main__":
    main()
