"""A PettingZoo parallel environment: one agent per robot (``robot_0``, ``robot_1``, ...), all moving
at once through swarmex's motion rules (SPEC 2 and 6), as :class:`swarmex.gym.ExplorationEnv` does for
the team as one agent.

Each agent's action is ``Discrete(9)`` (0 stays, 1 to 8 the neighbours N, W, E, S, NW, NE, SW, SE); its
observation the shared map (or a window of it around the robot, with ``view = r``), its own cell and
every robot's cell; its reward the team's newly known cells times ``known_reward``, shared equally, minus
its own energy times ``energy_cost``. Every agent ends when the run does (SPEC 8) or at ``max_steps``.
With ``channels``, an agent also observes the ``frontier`` (shaped as its ``map``) and its own
``self_map`` and ``others_map`` (as :class:`swarmex.gym.ExplorationEnv` gives them, one robot's layer).

:class:`VectorParallelExplorationEnv` steps many such environments at once in Rust, each agent's fields
batched over the environments.
"""

from __future__ import annotations

import functools
from typing import Any, Dict, Optional, Sequence

import numpy as np

try:
    import gymnasium as gym
    from pettingzoo import ParallelEnv
except ImportError as e:  # pragma: no cover - what a user without the extra sees
    raise ImportError(
        "swarmex.pettingzoo needs pettingzoo and gymnasium: pip install pettingzoo gymnasium "
        "(or swarmex's extra: pip install './python[pettingzoo]')"
    ) from e

from ._team import TeamRun, channel_layers, channel_spaces, channels_of, window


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
        channels: Sequence[str] = (),
        **options: Any,
    ) -> None:
        self._channels = channels_of(channels)
        self._team = TeamRun(map, robots, max_steps, options, view)
        self._robots, self._view = robots, view
        self._known_reward, self._energy_cost = known_reward, energy_cost
        self.possible_agents = [f"robot_{i}" for i in range(robots)]
        self.agents = []

    @functools.lru_cache(maxsize=None)
    def observation_space(self, agent: str) -> gym.Space:
        h, w = self._team.height, self._team.width
        shape = (h, w) if self._view is None else (2 * self._view + 1,) * 2
        top = max(w, h) - 1
        return gym.spaces.Dict(
            {
                "map": gym.spaces.Box(0, 2, shape=shape, dtype=np.uint8),
                "position": gym.spaces.Box(0, top, shape=(2,), dtype=np.int64),
                "positions": gym.spaces.Box(0, top, shape=(self._robots, 2), dtype=np.int64),
                **_one_robot(channel_spaces(gym, shape, 1, h, w, self._view, self._channels)),
            }
        )

    @functools.lru_cache(maxsize=None)
    def action_space(self, agent: str) -> gym.Space:
        return gym.spaces.Discrete(9)

    def _observe(self) -> Dict[str, Dict[str, np.ndarray]]:
        sim = self._team.sim
        known, positions = sim.knowledge, sim.positions
        layers = channel_layers(sim, self._view, self._channels)
        out = {}
        for i, agent in enumerate(self.agents):
            x, y = positions[i]
            grid = known if self._view is None else window(known, self._view, x, y)
            mine = {
                k: v if k == "frontier" and self._view is None else v[i] for k, v in layers.items()
            }
            out[agent] = {
                "map": grid.astype(np.uint8), "position": positions[i], "positions": positions, **mine,
            }
        return out

    def reset(self, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None):
        self._team.reset(int(np.random.default_rng(seed).integers(0, 2**31)) if seed is None else seed)
        self.agents = list(self.possible_agents)
        return self._observe(), {a: {} for a in self.agents}

    def step(self, actions: Dict[str, int]):
        moves = [int(actions.get(a, 0)) for a in self.possible_agents]
        ended, truncated, gained, paid = self._team.step(moves)
        shared = self._known_reward * gained / self._robots
        rewards = {a: float(shared - self._energy_cost * paid[i]) for i, a in enumerate(self.agents)}
        observations = self._observe()
        terminations = {a: bool(ended) for a in self.agents}
        truncations = {a: bool(truncated) for a in self.agents}
        infos = {a: {} for a in self.agents}
        if ended or truncated:
            self.agents = []
        return observations, rewards, terminations, truncations, infos


def _one_robot(spaces: Dict[str, gym.Space]) -> Dict[str, gym.Space]:
    """An agent's channel spaces: its own layer of the per-robot ones."""
    return {
        k: s if k == "frontier" else gym.spaces.Box(s.low[0], s.high[0], dtype=s.dtype)
        for k, s in spaces.items()
    }


from ._vector import VectorParallelExplorationEnv  # noqa: E402  (many environments stepped in Rust)

__all__ = ["ParallelExplorationEnv", "VectorParallelExplorationEnv"]
