"""A PettingZoo parallel environment: one agent per robot (``robot_0``, ``robot_1``, ...), all moving
at once through swarmex's motion rules (SPEC 2 and 6), as :class:`swarmex.gym.ExplorationEnv` does for
the team as one agent.

Each agent's action is ``Discrete(9)`` (0 stays, 1 to 8 the neighbours N, W, E, S, NW, NE, SW, SE); its
observation the shared map (or a window of it around the robot, with ``view = r``) and every robot's
cell; its reward the team's newly known cells times ``known_reward``, shared equally, minus its own
energy times ``energy_cost``. Every agent ends when the run does (SPEC 8) or at ``max_steps``.
"""

from __future__ import annotations

import functools
from typing import Any, Dict, Optional

import gymnasium as gym
import numpy as np
from pettingzoo import ParallelEnv

from . import OBSTACLE, Simulation


class ParallelExplorationEnv(ParallelEnv):
    """The team, one agent per robot. Keyword options are configuration keys."""

    metadata = {"render_modes": [], "name": "swarmex_exploration_v0"}

    def __init__(
        self,
        map: Any = "random",
        robots: int = 4,
        view: Optional[int] = None,
        known_reward: float = 1.0,
        energy_cost: float = 1.0,
        max_steps: int = 2000,
        **options: Any,
    ) -> None:
        self._map, self._robots, self._view = map, robots, view
        self._known_reward, self._energy_cost = known_reward, energy_cost
        self._max_steps, self._options = max_steps, options
        self.possible_agents = [f"robot_{i}" for i in range(robots)]
        self.agents = []
        probe = Simulation(map, robots=robots, seed=0, _actions=True, **options)
        self._h, self._w = probe.truth.shape
        self._sim: Optional[Simulation] = None

    @functools.lru_cache(maxsize=None)
    def observation_space(self, agent: str) -> gym.Space:
        shape = (self._h, self._w) if self._view is None else (2 * self._view + 1,) * 2
        return gym.spaces.Dict(
            {
                "map": gym.spaces.Box(0, 2, shape=shape, dtype=np.uint8),
                "position": gym.spaces.Box(0, max(self._w, self._h) - 1, shape=(2,), dtype=np.int64),
                "positions": gym.spaces.Box(
                    0, max(self._w, self._h) - 1, shape=(self._robots, 2), dtype=np.int64
                ),
            }
        )

    @functools.lru_cache(maxsize=None)
    def action_space(self, agent: str) -> gym.Space:
        return gym.spaces.Discrete(9)

    def _observe(self) -> Dict[str, Dict[str, np.ndarray]]:
        known, positions = self._sim.knowledge, self._sim.positions
        out = {}
        for i, agent in enumerate(self.agents):
            if self._view is None:
                grid = known
            else:
                r = self._view
                x, y = positions[i]
                grid = np.pad(known, r, constant_values=OBSTACLE)[y : y + 2 * r + 1, x : x + 2 * r + 1]
            out[agent] = {"map": grid.astype(np.uint8), "position": positions[i], "positions": positions}
        return out

    def reset(self, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None):
        run_seed = int(np.random.default_rng(seed).integers(0, 2**31)) if seed is None else seed
        self._sim = Simulation(
            self._map, robots=self._robots, seed=run_seed, _actions=True, **self._options
        )
        self.agents = list(self.possible_agents)
        self._known = self._sim._sim.known_cells
        self._energy = self._sim.energy
        infos = {a: {} for a in self.agents}
        return self._observe(), infos

    def step(self, actions: Dict[str, int]):
        moves = [int(actions.get(a, 0)) for a in self.possible_agents]
        ended = self._sim._sim.step_actions(moves)
        known, energy = self._sim._sim.known_cells, self._sim.energy
        shared = self._known_reward * (known - self._known) / self._robots
        paid = energy - self._energy
        self._known, self._energy = known, energy
        rewards = {a: float(shared - self._energy_cost * paid[i]) for i, a in enumerate(self.agents)}
        truncated = not ended and self._sim.steps >= self._max_steps
        observations = self._observe()
        terminations = {a: bool(ended) for a in self.agents}
        truncations = {a: bool(truncated) for a in self.agents}
        infos = {a: {} for a in self.agents}
        if ended or truncated:
            self.agents = []
        return observations, rewards, terminations, truncations, infos
