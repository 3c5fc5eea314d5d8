"""What the two learning environments share: a simulation stepped by moves, what each step gained
and cost, and windows of the shared map around robots."""

from __future__ import annotations

from typing import Any, List, Optional, Tuple

import numpy as np

from . import OBSTACLE, Simulation
from .errors import SwarmexValueError


def _whole(name: str, value: Any, least: int) -> None:
    """Refuses a value that is not a whole number of at least ``least``, naming it."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < least:
        raise SwarmexValueError(f"{name} = {value!r}: expected a whole number, at least {least}")


class TeamRun:
    """A team's run stepped by moves (0 stays, 1 to 8 the neighbours), with the map's size known before
    the first reset."""

    def __init__(self, map: Any, robots: int, max_steps: int, options: dict, view: Optional[int] = None) -> None:
        _whole("max_steps", max_steps, 1)
        _whole("robots", robots, 1)
        if view is not None:
            _whole("view", view, 0)
        self.map, self.robots, self.max_steps, self.options = map, robots, max_steps, options
        probe = Simulation(map, robots=robots, seed=0, _actions=True, **options)
        self.height, self.width = probe.truth.shape
        self.sim: Optional[Simulation] = None

    def reset(self, seed: int) -> None:
        self.sim = Simulation(self.map, robots=self.robots, seed=seed, _actions=True, **self.options)
        self._known = self.sim._sim.known_cells
        self._energy = self.sim.energy

    def step(self, moves: List[int]) -> Tuple[bool, bool, int, np.ndarray]:
        """One step: (ended by SPEC 8, truncated at max_steps, cells newly known, energy each robot paid)."""
        ended = self.sim._sim.step_actions(moves)
        known, energy = self.sim._sim.known_cells, self.sim.energy
        gained, paid = known - self._known, energy - self._energy
        self._known, self._energy = known, energy
        truncated = not ended and self.sim.steps >= self.max_steps
        return ended, truncated, gained, paid

    @property
    def known_fraction(self) -> float:
        return self.sim._sim.known_fraction


def window(known: np.ndarray, r: int, x: int, y: int) -> np.ndarray:
    """The ``(2r + 1) x (2r + 1)`` cells of ``known`` around ``(x, y)``, cells off the map obstacles."""
    padded = np.pad(known, r, constant_values=OBSTACLE)
    return padded[y : y + 2 * r + 1, x : x + 2 * r + 1]
