"""How much a step costs from Python beyond the same step in Rust.

    python python/benchmarks/step.py

For each workload, the same seeded run is stepped to the end twice: once by calling
`Simulation.step()` from Python each step, once inside Rust in one call (`run_native`). The difference
per step is the price of the Python boundary; the README quotes it. Each figure is the fastest of
`REPEATS` runs.
"""

import time

import swarmex

WORKLOADS = [("maze", 4), ("random", 4), ("empty", 16), ("chamber", 8)]
REPEATS = 7


def fastest(fn):
    best = float("inf")
    for _ in range(REPEATS):
        t0 = time.perf_counter()
        steps = fn()
        best = min(best, time.perf_counter() - t0)
    return best, steps


def main():
    print("| map | robots | steps | Python loop, us/step | in Rust, us/step | difference, us/step |")
    print("|---|---:|---:|---:|---:|---:|")
    for env, robots in WORKLOADS:

        def from_python():
            sim = swarmex.Simulation(env, robots=robots, seed=1)
            while not sim.step():
                pass
            return sim.steps

        def in_rust():
            sim = swarmex.Simulation(env, robots=robots, seed=1)
            return sim._sim.run_native()

        (tp, steps), (tr, steps_r) = fastest(from_python), fastest(in_rust)
        assert steps == steps_r
        py, rs = 1e6 * tp / steps, 1e6 * tr / steps
        print(f"| {env} | {robots} | {steps} | {py:.2f} | {rs:.2f} | {py - rs:+.2f} |")


if __name__ == "__main__":
    main()
