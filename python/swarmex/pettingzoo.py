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

from ._team import TeamRun, agent_spaces, channel_layers, channels_of, per_robot, team_spaces, window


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
        t = self._team
        team = team_spaces(gym, t.height, t.width, self._robots, self._view, self._channels)
        return gym.spaces.Dict(agent_spaces(team, self._view))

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
            mine = {k: v[i] if per_robot(k, self._view) else v for k, v in layers.items()}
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


from ._vector import VectorParallelExplorationEnv  # noqa: E402  (many environments stepped in Rust)

__all__ = ["ParallelExplorationEnv", "VectorParallelExplorationEnv"]
