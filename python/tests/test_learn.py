"""The learning baseline (python/examples/ppo_explore.py), test-sized: under a minute of IPPO on small
mazes raises its episodes' return and the share of the map they know, and its evaluation runs the
strategies from the policy's own starts. Needs PyTorch (swarmex's `learn` extra)."""

import csv
import importlib.util

import pytest

pytest.importorskip("torch")
pytest.importorskip("pettingzoo")


def example(root):
    spec = importlib.util.spec_from_file_location("ppo_explore", root / "python" / "examples" / "ppo_explore.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


SMALL = ["--size", "13", "--robots", "2", "--view", "12", "--near", "3", "--num-envs", "8", "--num-steps", "64",
         "--max-steps", "120", "--threads", "2", "--seed", "3"]


def test_a_short_training_raises_the_known_share_and_evaluates(root, tmp_path):
    ppo = example(root)
    out = tmp_path / "ppo"
    # A budget of steps, not of time, so that the run is the same on a slow day.
    ppo.main(["train", "--out", str(out), "--total-steps", "250000", "--minutes", "10", *SMALL])
    with open(out / "curve.csv") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) >= 200, f"{len(rows)} updates with ended episodes"
    assert int(rows[-1]["robot_steps"]) > 240_000

    def ends(field):
        values = [float(r[field]) for r in rows]
        return sum(values[:5]) / 5, sum(values[-5:]) / 5

    first, last = ends("mean_return")
    assert last > 1.3 * first, f"mean return {first:.2f} in the first updates, {last:.2f} in the last"
    first, last = ends("mean_known")
    assert last > first + 0.1, f"known share {first:.2f} in the first updates, {last:.2f} in the last"
    ppo.main(["evaluate", "--out", str(out), "--episodes", "3", "--eval-steps", "150", "--threads", "1"])
    with open(out / "evaluation.csv") as f:
        evaluation = list(csv.DictReader(f))
    assert [r["map"] for r in evaluation] == [f"maze?seed={101_000 + k}&width=13&height=13" for k in range(3)]
    for r in evaluation:
        assert 0 < float(r["policy_known"]) <= 1
        assert int(r["nearest-frontier"]) > 0 and int(r["tang-jarvis"]) > 0
