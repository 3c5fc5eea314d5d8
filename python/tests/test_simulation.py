"""`swarmex.Simulation`: stepping equals running, and the planner's maps equal a reference."""

import heapq
import math

import numpy as np
import pytest

import swarmex


def test_stepping_to_the_end_equals_run():
    report = swarmex.run(env="random", robots=5, seed=3)
    sim = swarmex.Simulation("random", robots=5, seed=3)
    steps = 0
    while not sim.step():
        steps += 1
    got = sim.report()
    for key in got:
        assert got[key] == report[key], key
    assert sim.done and sim.steps == report["steps"]
    assert sim.energy.sum() == pytest.approx(report["energy"])


def test_state_arrays_have_their_shapes_and_codes():
    sim = swarmex.Simulation("maze", robots=3)
    known, truth = sim.knowledge, sim.truth
    assert known.shape == truth.shape == (50, 50) and known.dtype == np.uint8
    for _ in range(20):
        sim.step()
    known = sim.knowledge
    seen = known != swarmex.UNKNOWN
    assert np.array_equal(known[seen], truth[seen]), "what is known is the truth"
    assert sim.positions.shape == (3, 2)
    for x, y in sim.positions:
        assert truth[y, x] == swarmex.FREE
    plans = sim.plan()
    assert len(plans) == 3 and all(set(p) == {"target", "path"} for p in plans)


def test_a_robots_path_is_what_is_still_ahead_of_it():
    # Between plans (replan_every = 5) a robot walks its path: the path given starts next to it.
    sim = swarmex.Simulation("maze", robots=3, replan_every=5)
    for step in range(12):
        for (x, y), plan in zip(sim.positions, sim.plan()):
            if plan["path"]:
                nx, ny = plan["path"][0]
                assert max(abs(nx - x), abs(ny - y)) == 1, (step, (x, y), plan["path"][:3])
                assert plan["path"][-1] == plan["target"]
        sim.step()


def dijkstra(known, source, closed):
    """Octile path distances from `source` over cells not known to be obstacles, never through a
    cell of `closed` nor past an obstacle's corner: SPEC 4 written out again."""
    h, w = known.shape
    dist = np.full((h, w), np.inf)
    sx, sy = source
    dist[sy, sx] = 0.0
    heap = [(0.0, sx, sy)]
    passable = lambda x, y: 0 <= x < w and 0 <= y < h and known[y, x] != swarmex.OBSTACLE
    while heap:
        d, x, y = heapq.heappop(heap)
        if d > dist[y, x]:
            continue
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                if dx == dy == 0:
                    continue
                nx, ny = x + dx, y + dy
                if not passable(nx, ny) or (nx, ny) in closed:
                    continue
                if dx and dy and not (passable(x + dx, y) and passable(x, y + dy)):
                    continue
                nd = d + (math.sqrt(2) if dx and dy else 1.0)
                if nd < dist[ny, nx] - 1e-9:
                    dist[ny, nx] = nd
                    heapq.heappush(heap, (nd, nx, ny))
    return dist


def test_self_and_others_maps_equal_a_reference_and_the_gap_is_o_minus_s():
    sim = swarmex.Simulation("random", robots=4, seed=1)
    for _ in range(15):
        sim.step()
    known, positions = sim.knowledge, [tuple(p) for p in sim.positions]
    for i, me in enumerate(positions):
        others = [p for j, p in enumerate(positions) if j != i]
        s = sim.self_map(i)
        assert np.allclose(s, dijkstra(known, me, set(others)), atol=1e-6)
        o = np.min([dijkstra(known, p, {me} | (set(others) - {p})) for p in others], axis=0)
        assert np.allclose(sim.others_map(i), o, atol=1e-6)
        gap = sim.gap(i)
        cand = ~np.isnan(gap)
        assert np.all(known[cand] == swarmex.UNKNOWN)
        finite = cand & np.isfinite(gap)
        with np.errstate(invalid="ignore"):
            want = o - s
        assert np.allclose(gap[finite], want[finite], atol=1e-6)
