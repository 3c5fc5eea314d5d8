"""`swarmex.gym.VectorExplorationEnv`: each of its environments is the single environment with the same
seed and moves, whatever the thread count; Gymnasium's next-step autoreset; bad actions refused."""

import numpy as np
import pytest

gym = pytest.importorskip("gymnasium")
from swarmex.gym import ExplorationEnv, VectorExplorationEnv  # noqa: E402


def moves(rng, n, robots):
    return rng.integers(0, 9, size=(n, robots) if robots > 1 else (n,))


@pytest.mark.parametrize("view", [None, 3])
def test_each_environment_is_the_single_one_with_its_seed(view):
    n, robots = 3, 2
    vec = VectorExplorationEnv(n, map="maze", robots=robots, view=view, copy=True, sensor_range=3)
    singles = [ExplorationEnv(map="maze", robots=robots, view=view, sensor_range=3) for _ in range(n)]
    obs, _ = vec.reset(seed=10)
    assert vec.observation_space.contains(obs)
    for i, env in enumerate(singles):
        o, _ = env.reset(seed=10 + i)
        assert np.array_equal(o["map"], obs["map"][i]) and np.array_equal(o["positions"], obs["positions"][i])
    rng = np.random.default_rng(0)
    for _ in range(60):
        a = moves(rng, n, robots)
        obs, rewards, terminated, truncated, info = vec.step(a)
        for i, env in enumerate(singles):
            o, r, te, tr, inf = env.step(a[i])
            assert np.array_equal(o["map"], obs["map"][i])
            assert np.array_equal(o["positions"], obs["positions"][i])
            assert r == pytest.approx(rewards[i]) and te == terminated[i] and tr == truncated[i]
            assert inf["known_fraction"] == pytest.approx(info["known_fraction"][i])


def trajectory(threads, steps=150):
    vec = VectorExplorationEnv(8, map="random", robots=3, view=2, max_steps=25, threads=threads, copy=True,
                               channels=["frontier", "self_map", "others_map"])
    obs, _ = vec.reset(seed=4)
    rng = np.random.default_rng(1)
    seen = [obs["positions"]]
    for _ in range(steps):
        obs, r, te, tr, _ = vec.step(moves(rng, 8, 3))
        seen += [obs["positions"], obs["map"], obs["frontier"], obs["self_map"], obs["others_map"], r, te, tr]
    return seen


def test_trajectories_do_not_depend_on_the_thread_count():
    one, two = trajectory(1), trajectory(2)
    assert len(one) == len(two)
    for a, b in zip(one, two):
        assert np.array_equal(a, b)


def test_an_ended_episode_restarts_at_the_next_step():
    n = 2
    vec = VectorExplorationEnv(n, map="empty", robots=1, max_steps=5, copy=True)
    vec.reset(seed=7)
    for k in range(5):
        obs, r, te, tr, _ = vec.step(np.full(n, 3))
    assert tr.all() and not te.any(), "truncated at max_steps"
    obs, r, te, tr, _ = vec.step(np.full(n, 3))
    assert (r == 0).all() and not te.any() and not tr.any()
    # The second episode of environment i starts from seed 7 + i + n.
    for i in range(n):
        fresh = ExplorationEnv(map="empty", robots=1)
        o, _ = fresh.reset(seed=7 + i + n)
        assert np.array_equal(o["positions"], obs["positions"][i])
        assert np.array_equal(o["map"], obs["map"][i])


def test_bad_sizes_and_actions_raise():
    for bad in [0, -1, 1.5]:
        with pytest.raises(ValueError, match="num_envs"):
            VectorExplorationEnv(bad)
    vec = VectorExplorationEnv(2, robots=2)
    vec.reset(seed=0)
    with pytest.raises(ValueError, match=r"actions of shape \(2,\): expected \(2, 2\)"):
        vec.step(np.zeros(2, dtype=np.int64))
    with pytest.raises(TypeError, match="expected integers"):
        vec.step(np.zeros((2, 2), dtype=np.float32))
    with pytest.raises(ValueError, match="move 9: expected 0"):
        vec.step(np.full((2, 2), 9))
    with pytest.raises(ValueError, match="seed: 3 seeds for 2 environments"):
        vec.reset(seed=[1, 2, 3])


def test_a_family_draws_a_map_each_episode_and_each_equals_its_single_environment():
    n = 4
    vec = VectorExplorationEnv(n, map="maze?seed=0..9999&corridor=1..3", robots=2, max_steps=8, copy=True)
    obs, info = vec.reset(seed=3)
    names = list(info["map"])
    assert len(set(names)) == n, names
    for name in names:
        seed, corridor = (int(p.split("=")[1]) for p in name.split("?")[1].split("&"))
        assert 0 <= seed <= 9999 and 1 <= corridor <= 3
    for i, name in enumerate(names):
        o, _ = ExplorationEnv(map=name, robots=2).reset(seed=3 + i)
        assert np.array_equal(o["map"], obs["map"][i])
    rng = np.random.default_rng(2)
    for _ in range(9):
        obs, _, _, _, info = vec.step(moves(rng, n, 2))
    assert all(a != b for a, b in zip(info["map"], names)), "the next episode drew another map"
    again = VectorExplorationEnv(n, map="maze?seed=0..9999&corridor=1..3", robots=2, threads=1)
    assert list(again.reset(seed=3)[1]["map"]) == names, "the same seeds draw the same maps"


def test_the_frozen_splits_draw_from_their_seeds():
    from swarmex._vector import SPLITS

    assert [k for k in SPLITS] == ["train", "val", "test"]
    for split, seeds in SPLITS.items():
        vec = VectorExplorationEnv(6, map=f"random?split={split}")
        _, info = vec.reset(seed=0)
        for name in info["map"]:
            assert int(name.split("seed=")[1]) in seeds, (split, name)
    assert not set(SPLITS["train"]) & set(SPLITS["test"])


@pytest.mark.parametrize(
    "source, needle",
    [
        ("maze?seed=10..2", "expected a range LO..HI"),
        ("maze?seed=..", "expected a range LO..HI"),
        ("maze?split=dev", "expected train, val or test"),
        ("maze?split=test&seed=1..4", "give seed or split, not both"),
        ("nosuchmap?seed=1..4", "nosuchmap"),
    ],
)
def test_bad_map_families_raise(source, needle):
    with pytest.raises(ValueError, match=needle):
        VectorExplorationEnv(2, map=source)


def test_a_folder_of_maps_draws_one_each_episode(tmp_path, root):
    text = (root / "maps" / "real" / "maze-32-32-2.map").read_text()
    lines = text.splitlines()
    (tmp_path / "a.map").write_text(text)
    # b: the same maze with its first free cell of the top row walled.
    grid_at = lines.index("map") + 1
    row = lines[grid_at + 1]
    lines[grid_at + 1] = row.replace(".", "@", 1)
    (tmp_path / "b.map").write_text("\n".join(lines) + "\n")
    (tmp_path / "notes.md").write_text("not a map")
    vec = VectorExplorationEnv(6, map=tmp_path, robots=2, copy=True)
    obs, info = vec.reset(seed=0)
    names = set(info["map"])
    assert names == {str(tmp_path / "a.map"), str(tmp_path / "b.map")}, names
    for i, name in enumerate(info["map"]):
        o, _ = ExplorationEnv(map=name, robots=2).reset(seed=i)
        assert np.array_equal(o["map"], obs["map"][i])
    (tmp_path / "c.map").write_text((root / "maps" / "real" / "room-64-64-8.map").read_text())
    with pytest.raises(ValueError, match="its maps must share one size"):
        VectorExplorationEnv(2, map=tmp_path)
    empty = tmp_path / "empty"
    empty.mkdir()
    with pytest.raises(ValueError, match="no map files in it"):
        VectorExplorationEnv(2, map=empty)
