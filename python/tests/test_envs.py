"""The learning environments pass their libraries' checkers and move by swarmex's rules."""

import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from pettingzoo.test import parallel_api_test

import swarmex
from swarmex.gym import ExplorationEnv
from swarmex.pettingzoo import ParallelExplorationEnv


def test_gymnasium_checker_passes_for_one_robot_and_a_team():
    check_env(ExplorationEnv("empty", robots=1), skip_render_check=True)
    check_env(ExplorationEnv("maze", robots=3, view=4), skip_render_check=True)
    channels = ["frontier", "self_map", "others_map"]
    check_env(ExplorationEnv("maze", robots=2, channels=channels), skip_render_check=True)
    check_env(ExplorationEnv("maze", robots=2, view=3, channels=channels), skip_render_check=True)


def test_pettingzoo_parallel_api_test_passes():
    parallel_api_test(ParallelExplorationEnv("empty", robots=3), num_cycles=300)
    channels = ["frontier", "self_map", "others_map"]
    parallel_api_test(ParallelExplorationEnv("maze", robots=2, channels=channels), num_cycles=100)
    parallel_api_test(ParallelExplorationEnv("maze", robots=2, view=3, channels=channels), num_cycles=100)


def test_moves_into_walls_are_stays_and_rewards_count_new_cells():
    env = ExplorationEnv("maze", robots=1, energy_cost=0.0)
    obs, _ = env.reset(seed=5)
    known = int((obs["map"] != swarmex.UNKNOWN).sum())
    x, y = obs["positions"][0]
    for action in range(1, 9):
        before = obs["positions"][0].copy()
        obs, reward, terminated, truncated, _ = env.step(action)
        now = int((obs["map"] != swarmex.UNKNOWN).sum())
        assert reward == now - known
        known = now
        dx, dy = obs["positions"][0] - before
        assert max(abs(dx), abs(dy)) <= 1
        assert env._sim.truth[obs["positions"][0][1], obs["positions"][0][0]] == swarmex.FREE


def test_an_episode_ends_as_spec_8_says():
    env = ExplorationEnv("empty", robots=2, max_steps=100000)
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    for _ in range(100000):
        _, _, terminated, truncated, info = env.step(rng.integers(0, 9, size=2))
        if terminated or truncated:
            break
    assert terminated and info["known_fraction"] == 1.0


def test_the_examples_run(root, tmp_path):
    import subprocess
    import sys

    out = subprocess.run(
        [sys.executable, str(root / "python/examples/random_gym.py"), "--steps", "200"],
        capture_output=True, text=True, check=True,
    ).stdout
    assert "200 steps" in out or "of the maze known" in out
    chart = tmp_path / "e.png"
    out = subprocess.run(
        [sys.executable, str(root / "python/examples/team_size_sweep.py"), "--trials", "1",
         "--robots", "3", "--out", str(chart)],
        capture_output=True, text=True, check=True,
    ).stdout
    assert "3 robots: time efficiency" in out and chart.stat().st_size > 1000


def test_bad_sizes_are_refused_with_their_names():
    from swarmex.gym import ExplorationEnv
    from swarmex.pettingzoo import ParallelExplorationEnv

    for env in (ExplorationEnv, ParallelExplorationEnv):
        for kwargs, needle in [
            ({"max_steps": 0}, "max_steps = 0"),
            ({"max_steps": -3}, "max_steps = -3"),
            ({"view": -1}, "view = -1"),
            ({"robots": 0}, "robots = 0"),
        ]:
            with pytest.raises(swarmex.SwarmexValueError, match=needle):
                env(**kwargs)
