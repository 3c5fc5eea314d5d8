"""A Gymnasium environment for learning exploration: the team moves by actions, through the same
motion rules (SPEC 2 and 6: one cell a step, obstacles, conflicts, congestion) as the strategies' plans.

- Action: with one robot ``Discrete(9)``; with a team, ``MultiDiscrete([9] * robots)``. 0 stays; 1 to 8
  move to the neighbour ``(dx, dy)`` = N (0, -1), W (-1, 0), E (1, 0), S (0, 1), NW, NE, SW, SE.
  An illegal move (an obstacle, a cut corner, a cell another robot takes) is a stay, as in SPEC 6.
- Observation: a dict of ``map``, the shared map (``H x W`` codes 0 unknown, 1 free, 2 obstacle) or,
  with ``view = r``, a ``(2r + 1) x (2r + 1)`` window of it around each robot (cells off the map read as
  obstacles), and ``positions`` (``robots x 2``, ``(x, y)``). With ``channels``, also ``frontier``
  (1 on known free cells beside unknown ones, shaped as ``map``), and ``self_map`` and ``others_map``:
  each robot's Self-Map and Others-Map (SPEC 5, the maps Tang-Jarvis plans on; ``robots x H x W``, or
  a window of each around its robot), path distances in cells, ``-1`` where no path reaches.
- Reward: ``known_reward`` per newly known cell minus ``energy_cost`` per unit of energy the team paid.
- Episode end: SPEC 8 (everything reachable known, or stalled), truncated at ``max_steps``.
"""

from __future__ import annotations

from typing import Any, Dict, Optional, Sequence

try:
    import gymnasium as gym
except ImportError as e:  # pragma: no cover - what a user without the extra sees
    raise ImportError(
        "swarmex.gym needs gymnasium: pip install gymnasium (or swarmex's extra: pip install './python[gym]')"
    ) from e
import numpy as np

from ._team import TeamRun, channel_layers, channels_of, team_spaces, window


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
        channels: Sequence[str] = (),
        **options: Any,
    ) -> None:
        super().__init__()
        self._channels = channels_of(channels)
        self._team = TeamRun(map, robots, max_steps, options, view)
        self._robots, self._view = robots, view
        self._known_reward, self._energy_cost = known_reward, energy_cost
        if robots == 1:
            self.action_space = gym.spaces.Discrete(9)
        else:
            self.action_space = gym.spaces.MultiDiscrete([9] * robots)
        self.observation_space = gym.spaces.Dict(
            team_spaces(gym, self._team.height, self._team.width, robots, view, self._channels)
        )

    @property
    def _sim(self):
        return self._team.sim

    def _observe(self) -> Dict[str, np.ndarray]:
        known, positions = self._sim.knowledge, self._sim.positions
        if self._view is None:
            grid = known
        else:
            grid = np.stack([window(known, self._view, x, y) for x, y in positions])
        return {
            "map": grid.astype(np.uint8),
            "positions": positions,
            **channel_layers(self._sim, self._view, self._channels),
        }

    def reset(self, *, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None):
        super().reset(seed=seed)
        self._team.reset(int(self.np_random.integers(0, 2**31)) if seed is None else seed)
        return self._observe(), {"known_fraction": self._team.known_fraction}

    def step(self, action):
        moves = [int(action)] if self._robots == 1 else [int(a) for a in np.asarray(action)]
        ended, truncated, gained, paid = self._team.step(moves)
        reward = self._known_reward * gained - self._energy_cost * float(paid.sum())
        info = {"known_fraction": self._team.known_fraction}
        return self._observe(), float(reward), bool(ended), bool(truncated), info


from ._vector import SPLITS, VectorExplorationEnv  # noqa: E402  (many environments stepped in Rust)

__all__ = ["ExplorationEnv", "SPLITS", "VectorExplorationEnv"]
