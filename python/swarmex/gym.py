"""A Gymnasium environment for learning exploration: the team moves by actions, through the same
motion rules (SPEC 2 and 6: one cell a step, obstacles, conflicts, congestion) as the strategies' plans.

- Action: with one robot ``Discrete(9)``; with a team, ``MultiDiscrete([9] * robots)``. 0 stays; 1 to 8
  move to the neighbour ``(dx, dy)`` = N (0, -1), W (-1, 0), E (1, 0), S (0, 1), NW, NE, SW, SE.
  An illegal move (an obstacle, a cut corner, a cell another robot takes) is a stay, as in SPEC 6.
- Observation: a dict of ``map``, the shared map (``H x W`` codes 0 unknown, 1 free, 2 obstacle) or,
  with ``view = r``, a ``(2r + 1) x (2r + 1)`` window of it around each robot (cells off the map read as
  obstacles), and ``positions`` (``robots x 2``, ``(x, y)``).
- Reward: ``known_reward`` per newly known cell minus ``energy_cost`` per unit of energy the team paid.
- Episode end: SPEC 8 (everything reachable known, or stalled), truncated at ``max_steps``.
"""

from __future__ import annotations

from typing import Any, Dict, Optional

import gymnasium as gym
import numpy as np

from . import OBSTACLE, Simulation


class ExplorationEnv(gym.Env):
    """One robot, or the team as one agent. Keyword options are configuration keys (``sensor_range``,
    ``congestion``, ...); ``map`` and ``robots`` as for :class:`swarmex.Simulation`."""

    metadata = {"render_modes": []}

    def __init__(
        self,
        map: Any = "random",
        robots: int = 1,
        view: Optional[int] = None,
        known_reward: float = 1.0,
        energy_cost: float = 1.0,
        max_steps: int = 2000,
        **options: Any,
    ) -> None:
        super().__init__()
        self._map, self._robots, self._view = map, robots, view
        self._known_reward, self._energy_cost = known_reward, energy_cost
        self._max_steps, self._options = max_steps, options
        probe = Simulation(map, robots=robots, seed=0, _actions=True, **options)
        self._h, self._w = probe.truth.shape
        if robots == 1:
            self.action_space = gym.spaces.Discrete(9)
        else:
            self.action_space = gym.spaces.MultiDiscrete([9] * robots)
        shape = (self._h, self._w) if view is None else (robots, 2 * view + 1, 2 * view + 1)
        self.observation_space = gym.spaces.Dict(
            {
                "map": gym.spaces.Box(0, 2, shape=shape, dtype=np.uint8),
                "positions": gym.spaces.Box(
                    0, max(self._w, self._h) - 1, shape=(robots, 2), dtype=np.int64
                ),
            }
        )
        self._sim: Optional[Simulation] = None

    def _observe(self) -> Dict[str, np.ndarray]:
        known = self._sim.knowledge
        positions = self._sim.positions
        if self._view is None:
            grid = known
        else:
            r = self._view
            padded = np.pad(known, r, constant_values=OBSTACLE)
            grid = np.stack([padded[y : y + 2 * r + 1, x : x + 2 * r + 1] for x, y in positions])
        return {"map": grid.astype(np.uint8), "positions": positions}

    def reset(self, *, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None):
        super().reset(seed=seed)
        run_seed = int(self.np_random.integers(0, 2**31)) if seed is None else seed
        self._sim = Simulation(
            self._map, robots=self._robots, seed=run_seed, _actions=True, **self._options
        )
        self._known = self._sim._sim.known_cells
        self._energy = float(self._sim.energy.sum())
        return self._observe(), {"known_fraction": self._sim._sim.known_fraction}

    def step(self, action):
        moves = [int(action)] if self._robots == 1 else [int(a) for a in np.asarray(action)]
        terminated = self._sim._sim.step_actions(moves)
        known, energy = self._sim._sim.known_cells, float(self._sim.energy.sum())
        reward = self._known_reward * (known - self._known) - self._energy_cost * (energy - self._energy)
        self._known, self._energy = known, energy
        truncated = not terminated and self._sim.steps >= self._max_steps
        info = {"known_fraction": self._sim._sim.known_fraction}
        return self._observe(), float(reward), bool(terminated), bool(truncated), info
