"""Many exploration environments stepped in one call in Rust, each on a thread of a pool, each writing
its observation straight into its part of one preallocated array per field:
``swarmex.gym.VectorExplorationEnv`` (Gymnasium's vector API, the team as one agent) and
``swarmex.pettingzoo.VectorParallelExplorationEnv`` (one agent per robot, each agent's fields batched).
Both autoreset as Gymnasium's next-step mode does: the step after an episode ends restarts that
environment (its actions unused) and returns its first observation, reward 0 and no end."""

from __future__ import annotations

from pathlib import Path
from typing import Any, Dict, Optional, Sequence, Tuple

import gymnasium as gym
import numpy as np
from gymnasium.vector import AutoresetMode
from gymnasium.vector.utils import batch_space

from . import _named, _pairs, _swarmex, _where
from ._team import _whole, agent_spaces, channels_of, per_robot, team_spaces
from .errors import SwarmexValueError


#: The frozen seed ranges of a family's maps (``maze?split=test``): name -> range of map seeds.
SPLITS = {name: range(lo, hi + 1) for name, lo, hi in _swarmex.MAP_SPLITS}


def _seeds(seed: Any, n: int) -> Sequence[int]:
    """The environments' first seeds: ``seed``, ``seed + 1``, ... (an int), or one each (a list)."""
    if isinstance(seed, (list, tuple, np.ndarray)):
        if len(seed) != n:
            raise SwarmexValueError(f"seed: {len(seed)} seeds for {n} environments, expected one each")
        out = [int(s) for s in seed]
    else:
        out = [int(seed) + i for i in range(n)]
    if any(s < 0 for s in out):
        raise SwarmexValueError(f"seed {seed!r}: expected whole numbers >= 0")
    return out


class _Batch:
    """What both vector environments are: ``num_envs`` action-stepped runs in Rust, their buffers, the
    seed of each one's episode, and the next-step autoreset."""

    def __init__(self, num_envs, map, robots, view, channels, max_steps, threads, options) -> None:
        _whole("num_envs", num_envs, 1)
        _whole("robots", robots, 1)
        _whole("max_steps", max_steps, 1)
        _whole("threads", threads, 0)
        if view is not None:
            _whole("view", view, 0)
        self.channels = channels_of(channels)
        folder = None
        if isinstance(map, (str, Path)) and Path(map).is_dir():
            folder, map = str(map), None
        env, map = _named(None, map, ranges=True)
        opts = dict(options)
        opts.update(robots=robots, seed=0)
        self.native = _swarmex.VectorSims(
            _pairs(opts), _seeds(0, num_envs), view=view, channels=list(self.channels),
            max_steps=max_steps, threads=threads, folder=folder, **_where(env, map),
        )
        self.num_envs, self.robots, self.view = num_envs, robots, view
        self.height, self.width = self.native.shape
        self.buffers = self.native.buffers()
        self.fields = ["map", "positions", *self.channels]
        self.first = np.array(_seeds(0, num_envs), dtype=np.uint64)
        self.episodes = np.zeros(num_envs, dtype=np.uint64)
        self.restart = np.zeros(num_envs, dtype=np.bool_)
        self._names: Optional[np.ndarray] = None
        self.gained = self.buffers["gained"]
        self.paid = self.buffers["paid"]

    def spaces(self) -> Dict[str, Any]:
        """One environment's observation spaces, field by field."""
        return team_spaces(gym, self.height, self.width, self.robots, self.view, self.channels)

    def seeds_now(self) -> np.ndarray:
        return self.first + self.episodes * np.uint64(self.num_envs)

    def reset(self, seed: Any) -> None:
        if seed is not None:
            self.first = np.array(_seeds(seed, self.num_envs), dtype=np.uint64)
        self.episodes[:] = 0
        self.restart[:] = False
        self._names = None
        self.native.reset(self.seeds_now())

    def step(self, moves: np.ndarray) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Steps every environment by ``moves`` (environments x robots), restarting those that ended at
        the last step; returns which restarted now, and the end flags (copies)."""
        restart = self.restart.copy()
        if restart.any():
            self.episodes[restart] += np.uint64(1)
            self._names = None
        self.native.step(moves, restart, self.seeds_now())
        terminated = self.buffers["terminated"].copy()
        truncated = self.buffers["truncated"].copy()
        self.restart = terminated | truncated
        return restart, terminated, truncated

    def moves(self, actions: Any, expected: Tuple[int, ...]) -> np.ndarray:
        """``actions`` checked to be integers of shape ``expected``, as environments x robots."""
        a = np.asarray(actions)
        if not np.issubdtype(a.dtype, np.integer):
            raise TypeError(f"actions of dtype {a.dtype}: expected integers (0 stays, 1 to 8 the moves)")
        if a.shape != expected:
            raise SwarmexValueError(f"actions of shape {a.shape}: expected {expected}")
        return np.ascontiguousarray(a.reshape(self.num_envs, self.robots), dtype=np.int64)

    def infos(self) -> Dict[str, np.ndarray]:
        if self._names is None:  # the maps change only when an environment restarts
            self._names = np.array(self.native.maps(), dtype=object)
        return {
            "known_fraction": np.array(self.native.known_fractions(), dtype=np.float64),
            "map": self._names.copy(),
        }


class VectorExplorationEnv(gym.vector.VectorEnv):
    """``num_envs`` exploration environments (keyword options are configuration keys, as for
    :class:`swarmex.gym.ExplorationEnv`), stepped together on ``threads`` threads (0: one per core).

    ``map`` is one map, or a family of generated maps that gives each episode a map of its own: a
    recipe whose parameters may be ranges (``"maze?seed=0..9999&corridor=1..3"``) or whose seeds are a
    frozen split (``"maze?split=train"``, ``val``, ``test``: :data:`SPLITS`), or a folder of map files of
    one size. The episode's seed draws the member; ``infos["map"]`` names each environment's.

    ``channels`` adds ``frontier``, ``self_map`` and ``others_map`` to the observation, as
    :class:`swarmex.gym.ExplorationEnv` gives them.

    Observations are views of arrays this environment owns and overwrites at the next step
    (``copy=True`` returns copies, made once for the whole batch). Episode ``k`` of environment ``i``
    starts from seed ``first_i + k * num_envs``, so the same seeds give the same trajectories on any
    number of threads.
    """

    metadata = {"autoreset_mode": AutoresetMode.NEXT_STEP, "render_modes": []}

    def __init__(
        self,
        num_envs: int,
        map: Any = "random",
        robots: int = 1,
        view: Optional[int] = None,
        known_reward: float = 1.0,
        energy_cost: float = 1.0,
        max_steps: int = 2000,
        channels: Sequence[str] = (),
        threads: int = 0,
        copy: bool = False,
        **options: Any,
    ) -> None:
        self._batch = _Batch(num_envs, map, robots, view, channels, max_steps, threads, options)
        self.num_envs, self._robots, self._copy = num_envs, robots, copy
        self._known_reward, self._energy_cost = float(known_reward), float(energy_cost)
        if robots == 1:
            self.single_action_space = gym.spaces.Discrete(9)
        else:
            self.single_action_space = gym.spaces.MultiDiscrete([9] * robots)
        self.single_observation_space = gym.spaces.Dict(self._batch.spaces())
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.action_space = batch_space(self.single_action_space, num_envs)

    def _observation(self) -> Dict[str, np.ndarray]:
        b = self._batch
        return {k: b.buffers[k].copy() if self._copy else b.buffers[k] for k in b.fields}

    def reset(self, *, seed: Any = None, options: Optional[Dict[str, Any]] = None):
        self._batch.reset(seed)
        super().reset(seed=None if seed is None else int(self._batch.first[0]))
        return self._observation(), self._batch.infos()

    def step(self, actions: Any):
        b = self._batch
        expected = (self.num_envs,) if self._robots == 1 else (self.num_envs, self._robots)
        restart, terminated, truncated = b.step(b.moves(actions, expected))
        rewards = self._known_reward * b.gained - self._energy_cost * b.paid.sum(axis=1)
        # The environments just restarted report no reward and no end.
        rewards[restart] = 0.0
        return self._observation(), rewards, terminated, truncated, b.infos()


class VectorParallelExplorationEnv:
    """``num_envs`` environments of :class:`swarmex.pettingzoo.ParallelExplorationEnv`'s kind (one agent
    per robot, ``robot_0``, ``robot_1``, ...) stepped together in Rust, with the options of
    :class:`VectorExplorationEnv`. PettingZoo's parallel API with every value batched over the
    environments: ``step`` takes each agent's actions as an array of ``num_envs`` moves and returns,
    for each agent, its observation fields with a leading axis of environments (views of the shared
    buffers, unless ``copy=True``) and arrays of rewards and end flags. Every agent of an environment
    ends together, and the environment restarts at the next step as :class:`VectorExplorationEnv`'s do;
    agents never leave ``agents``."""

    metadata = {"autoreset_mode": AutoresetMode.NEXT_STEP, "render_modes": [],
                "name": "swarmex_exploration_vector_v0"}

    def __init__(
        self,
        num_envs: int,
        map: Any = "random",
        robots: int = 4,
        view: Optional[int] = None,
        known_reward: float = 1.0,
        energy_cost: float = 1.0,
        max_steps: int = 2000,
        channels: Sequence[str] = (),
        threads: int = 0,
        copy: bool = False,
        **options: Any,
    ) -> None:
        self._batch = _Batch(num_envs, map, robots, view, channels, max_steps, threads, options)
        self.num_envs, self._robots, self._view, self._copy = num_envs, robots, view, copy
        self._known_reward, self._energy_cost = float(known_reward), float(energy_cost)
        self.possible_agents = [f"robot_{i}" for i in range(robots)]
        self.agents = list(self.possible_agents)
        self._single = gym.spaces.Dict(agent_spaces(self._batch.spaces(), view))
        self._batched = batch_space(self._single, num_envs)

    def observation_space(self, agent: str) -> gym.Space:
        """One agent's observation space, batched over the environments."""
        return self._batched

    def action_space(self, agent: str) -> gym.Space:
        """One agent's actions: one move of ``Discrete(9)`` per environment."""
        return gym.spaces.MultiDiscrete([9] * self.num_envs)

    def single_observation_space(self, agent: str) -> gym.Space:
        """One agent's observation space in one environment."""
        return self._single

    def _observations(self) -> Dict[str, Dict[str, np.ndarray]]:
        b = self._batch.buffers
        out = {}
        for i, agent in enumerate(self.possible_agents):
            fields = {"position": b["positions"][:, i], "positions": b["positions"]}
            for k in ["map", *self._batch.channels]:
                fields[k] = b[k][:, i] if per_robot(k, self._view) else b[k]
            out[agent] = {k: v.copy() for k, v in fields.items()} if self._copy else fields
        return out

    def _infos(self) -> Dict[str, Dict[str, np.ndarray]]:
        infos = self._batch.infos()
        return {a: infos for a in self.possible_agents}

    def reset(self, seed: Any = None, options: Optional[Dict[str, Any]] = None):
        self._batch.reset(seed)
        return self._observations(), self._infos()

    def step(self, actions: Dict[str, Any]):
        b = self._batch
        missing = [a for a in self.possible_agents if a not in actions]
        unknown = [a for a in actions if a not in self.possible_agents]
        if missing or unknown:
            raise SwarmexValueError(
                f"actions for {sorted(actions)}: expected one array of {self.num_envs} moves for each of "
                f"{', '.join(self.possible_agents)}"
            )
        columns = [np.asarray(actions[a]) for a in self.possible_agents]
        for a, c in zip(self.possible_agents, columns):
            if c.shape != (self.num_envs,):
                raise SwarmexValueError(f"actions of {a}: shape {c.shape}, expected ({self.num_envs},)")
        moves = b.moves(np.stack(columns, axis=1), (self.num_envs, self._robots))
        restart, terminated, truncated = b.step(moves)
        shared = self._known_reward * b.gained / self._robots
        rewards = {}
        for i, a in enumerate(self.possible_agents):
            r = shared - self._energy_cost * b.paid[:, i]
            r[restart] = 0.0
            rewards[a] = r
        ends = {a: terminated for a in self.possible_agents}
        cuts = {a: truncated for a in self.possible_agents}
        return self._observations(), rewards, ends, cuts, self._infos()

    def close(self) -> None:
        pass
