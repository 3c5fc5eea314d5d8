"""The observation channels (frontier, Self-Map, Others-Map) of the vector environments against the
single environments' (NumPy windows of `Simulation.self_map`, itself checked against a plain
Dijkstra in test_simulation.py), and `swarmex.pettingzoo.VectorParallelExplorationEnv` against
`ParallelExplorationEnv`, agent by agent, step by step, through autoresets."""

import numpy as np
import pytest

gym = pytest.importorskip("gymnasium")
pytest.importorskip("pettingzoo")
from swarmex.gym import ExplorationEnv, VectorExplorationEnv  # noqa: E402
from swarmex.pettingzoo import ParallelExplorationEnv, VectorParallelExplorationEnv  # noqa: E402
from swarmex._team import frontier  # noqa: E402

CHANNELS = ["frontier", "self_map", "others_map"]


def test_the_frontier_is_free_cells_beside_unknown_ones():
    known = np.array([[0, 1, 1], [2, 1, 1], [1, 1, 0]], dtype=np.uint8)
    assert frontier(known).tolist() == [[0, 1, 0], [0, 0, 1], [0, 1, 0]]


class Singles:
    """One single environment per vector environment, stepped and restarted as the vector one is:
    episode k of environment i from seed ``first + i + k * n``."""

    def __init__(self, make, n, first, ended=lambda te, tr: te or tr):
        self.envs, self.first, self.n, self.ends = [make() for _ in range(n)], first, n, ended
        self.episode, self.ended = [0] * n, [False] * n

    def reset(self):
        return [env.reset(seed=self.first + i)[0] for i, env in enumerate(self.envs)]

    def step(self, actions):
        """Each environment's (observation, reward, terminated, truncated); a restart gives reward 0."""
        out = []
        for i, env in enumerate(self.envs):
            if self.ended[i]:
                self.episode[i] += 1
                o, _ = env.reset(seed=self.first + i + self.episode[i] * self.n)
                self.ended[i] = False
                out.append((o, 0.0, False, False))
            else:
                o, r, te, tr, _ = env.step(actions(i))
                self.ended[i] = self.ends(te, tr)
                out.append((o, r, te, tr))
        return out


@pytest.mark.parametrize("view,robots", [(None, 2), (4, 3), (2, 1)])
def test_channels_equal_the_single_environments(view, robots):
    n = 3
    options = dict(map="maze", robots=robots, view=view, channels=CHANNELS, sensor_range=3, max_steps=30)
    vec = VectorExplorationEnv(n, copy=True, **options)
    singles = Singles(lambda: ExplorationEnv(**options), n, 3)
    obs, _ = vec.reset(seed=3)
    assert vec.observation_space.contains(obs)
    expected = [(o, 0.0, False, False) for o in singles.reset()]
    rewards = te = tr = np.zeros(n)
    rng = np.random.default_rng(5)
    seen_frontier = seen_reached = seen_others = False
    for step in range(70):
        for i, (o, r, t1, t2) in enumerate(expected):
            assert set(o) == set(obs) == {"map", "positions", *CHANNELS}
            for k in o:
                assert o[k].dtype == obs[k].dtype, k
                assert np.array_equal(o[k], obs[k][i]), (step, i, k)
            assert singles.envs[i].observation_space.contains(o)
            assert r == pytest.approx(rewards[i]) and t1 == te[i] and t2 == tr[i]
        seen_frontier |= bool(obs["frontier"].any())
        seen_reached |= bool((obs["self_map"] > 0).any())
        seen_others |= bool((obs["others_map"] >= 0).any())
        a = rng.integers(0, 9, size=(n, robots) if robots > 1 else (n,))
        obs, rewards, te, tr, _ = vec.step(a)
        expected = singles.step(lambda i: a[i])
    assert sum(singles.episode) >= n, "every environment restarted at least once"
    assert seen_frontier and seen_reached
    # A lone robot has no Others-Map: -1 everywhere.
    assert seen_others == (robots > 1)


@pytest.mark.parametrize("view", [None, 3])
def test_the_vector_parallel_environment_is_the_parallel_one_agent_by_agent(view):
    n, robots = 3, 3
    options = dict(map="maze", robots=robots, view=view, channels=CHANNELS, sensor_range=3, max_steps=25,
                   energy_cost=0.5)
    vec = VectorParallelExplorationEnv(n, copy=True, **options)
    singles = Singles(lambda: ParallelExplorationEnv(**options), n, 11,
                      lambda te, tr: any(te.values()) or any(tr.values()))
    obs, infos = vec.reset(seed=11)
    agents = vec.possible_agents
    assert agents == singles.envs[0].possible_agents
    expected = [(o, {a: 0.0 for a in agents}, {}, {}) for o in singles.reset()]
    rng = np.random.default_rng(2)
    rewards = ends = cuts = None
    for step in range(60):
        for a in agents:
            assert vec.observation_space(a).contains(obs[a])
            for i, (o, r, te, tr) in enumerate(expected):
                assert singles.envs[i].observation_space(a).contains(o[a])
                assert set(o[a]) == set(obs[a])
                for k in o[a]:
                    assert np.array_equal(o[a][k], obs[a][k][i]), (step, a, i, k)
                if rewards is not None:
                    assert r[a] == pytest.approx(rewards[a][i])
                    assert te.get(a, False) == ends[a][i] and tr.get(a, False) == cuts[a][i]
        actions = {a: rng.integers(0, 9, size=n) for a in agents}
        obs, rewards, ends, cuts, infos = vec.step(actions)
        assert set(infos[agents[0]]) == {"known_fraction", "map"}
        expected = singles.step(lambda i: {a: int(actions[a][i]) for a in agents})
        expected = [
            (o, r if isinstance(r, dict) else {a: 0.0 for a in agents},
             te if isinstance(te, dict) else {}, tr if isinstance(tr, dict) else {})
            for o, r, te, tr in expected
        ]
    assert sum(singles.episode) >= n


def test_bad_channels_and_agent_actions_raise():
    for bad, needle in [("frontier", "expected a list"), (["frontier", "frontier"], "twice"),
                        (["voronoi"], "channel 'voronoi': expected one of frontier, self_map, others_map")]:
        for make in (lambda: VectorExplorationEnv(2, channels=bad), lambda: ExplorationEnv(channels=bad),
                     lambda: VectorParallelExplorationEnv(2, channels=bad)):
            with pytest.raises(ValueError, match=needle):
                make()
    vec = VectorParallelExplorationEnv(2, robots=2)
    vec.reset(seed=0)
    with pytest.raises(ValueError, match="expected one array of 2 moves for each of robot_0, robot_1"):
        vec.step({"robot_0": np.zeros(2, dtype=np.int64)})
    with pytest.raises(ValueError, match=r"actions of robot_1: shape \(3,\), expected \(2,\)"):
        vec.step({"robot_0": np.zeros(2, dtype=np.int64), "robot_1": np.zeros(3, dtype=np.int64)})
    with pytest.raises(TypeError, match="expected integers"):
        vec.step({"robot_0": np.zeros(2), "robot_1": np.zeros(2)})
    with pytest.raises(ValueError, match="move 9"):
        vec.step({"robot_0": np.full(2, 9), "robot_1": np.zeros(2, dtype=np.int64)})
