"""``swarmex.gym.VectorExplorationEnv``: many environments of :class:`swarmex.gym.ExplorationEnv`'s kind
stepped in one call in Rust, each on a thread of a pool, each writing its observation straight into
its part of one preallocated array per field. Gymnasium's vector API with its next-step autoreset: the
step after an episode ends restarts that environment (its action unused) and returns its first
observation, reward 0 and no end."""

from __future__ import annotations

from pathlib import Path
from typing import Any, Dict, Optional, Sequence

import gymnasium as gym
import numpy as np
from gymnasium.vector import AutoresetMode
from gymnasium.vector.utils import batch_space

from . import _named, _pairs, _swarmex, _where
from ._team import _whole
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


class VectorExplorationEnv(gym.vector.VectorEnv):
    """``num_envs`` exploration environments (keyword options are configuration keys, as for
    :class:`swarmex.gym.ExplorationEnv`), stepped together on ``threads`` threads (0: one per core).

    ``map`` is one map, or a family of generated maps that gives each episode a map of its own: a
    recipe whose parameters may be ranges (``"maze?seed=0..9999&corridor=1..3"``) or whose seeds are a
    frozen split (``"maze?split=train"``, ``val``, ``test``: :data:`SPLITS`), or a folder of map files of
    one size. The episode's seed draws the member; ``infos["map"]`` names each environment's.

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
        threads: int = 0,
        copy: bool = False,
        **options: Any,
    ) -> None:
        _whole("num_envs", num_envs, 1)
        _whole("robots", robots, 1)
        _whole("max_steps", max_steps, 1)
        _whole("threads", threads, 0)
        if view is not None:
            _whole("view", view, 0)
        folder = None
        if isinstance(map, (str, Path)) and Path(map).is_dir():
            folder, map = str(map), None
        env, map = _named(None, map, ranges=True)
        opts = dict(options)
        opts.update(robots=robots, seed=0)
        self._native = _swarmex.VectorSims(
            _pairs(opts), _seeds(0, num_envs), view=view, max_steps=max_steps, threads=threads,
            folder=folder, **_where(env, map),
        )
        self.num_envs, self._robots, self._view, self._copy = num_envs, robots, view, copy
        self._known_reward, self._energy_cost = float(known_reward), float(energy_cost)
        h, w = self._native.shape
        if robots == 1:
            self.single_action_space = gym.spaces.Discrete(9)
        else:
            self.single_action_space = gym.spaces.MultiDiscrete([9] * robots)
        grid = (h, w) if view is None else (robots, 2 * view + 1, 2 * view + 1)
        self.single_observation_space = gym.spaces.Dict(
            {
                "map": gym.spaces.Box(0, 2, shape=grid, dtype=np.uint8),
                "positions": gym.spaces.Box(0, max(w, h) - 1, shape=(robots, 2), dtype=np.int64),
            }
        )
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.action_space = batch_space(self.single_action_space, num_envs)
        self._map = np.zeros((num_envs, *grid), dtype=np.uint8)
        self._positions = np.zeros((num_envs, robots, 2), dtype=np.int64)
        self._gained = np.zeros(num_envs, dtype=np.int64)
        self._paid = np.zeros(num_envs, dtype=np.float64)
        self._terminated = np.zeros(num_envs, dtype=np.bool_)
        self._truncated = np.zeros(num_envs, dtype=np.bool_)
        self._first = np.array(_seeds(0, num_envs), dtype=np.uint64)
        self._episodes = np.zeros(num_envs, dtype=np.uint64)
        self._restart = np.zeros(num_envs, dtype=np.bool_)

    def _seed_now(self) -> np.ndarray:
        return self._first + self._episodes * np.uint64(self.num_envs)

    def _observation(self) -> Dict[str, np.ndarray]:
        obs = {"map": self._map, "positions": self._positions}
        return {k: v.copy() for k, v in obs.items()} if self._copy else obs

    def _infos(self) -> Dict[str, np.ndarray]:
        return {
            "known_fraction": np.array(self._native.known_fractions(), dtype=np.float64),
            "map": np.array(self._native.maps(), dtype=object),
        }

    def reset(self, *, seed: Any = None, options: Optional[Dict[str, Any]] = None):
        if seed is not None:
            self._first = np.array(_seeds(seed, self.num_envs), dtype=np.uint64)
        super().reset(seed=None if seed is None else int(self._first[0]))
        self._episodes[:] = 0
        self._restart[:] = False
        every = list(range(self.num_envs))
        self._native.reset(every, [int(s) for s in self._seed_now()], self._map, self._positions)
        return self._observation(), self._infos()

    def step(self, actions: Any):
        a = np.asarray(actions)
        if not np.issubdtype(a.dtype, np.integer):
            raise TypeError(f"actions of dtype {a.dtype}: expected integers (0 stays, 1 to 8 the moves)")
        expected = (self.num_envs,) if self._robots == 1 else (self.num_envs, self._robots)
        if a.shape != expected:
            raise SwarmexValueError(f"actions of shape {a.shape}: expected {expected}")
        moves = np.ascontiguousarray(a.reshape(self.num_envs, self._robots), dtype=np.int64)
        restart = self._restart.copy()
        self._episodes[restart] += np.uint64(1)
        self._native.step(
            moves, restart.tolist(), [int(s) for s in self._seed_now()], self._map, self._positions,
            self._gained, self._paid, self._terminated, self._truncated,
        )
        rewards = self._known_reward * self._gained - self._energy_cost * self._paid
        # The environments just restarted report no reward and no end.
        rewards[restart] = 0.0
        self._terminated[restart] = False
        self._truncated[restart] = False
        self._restart = self._terminated | self._truncated
        return (
            self._observation(), rewards, self._terminated.copy(), self._truncated.copy(),
            self._infos(),
        )
