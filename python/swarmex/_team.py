"""What the learning environments share: a simulation stepped by moves, what each step gained and
cost, windows of the shared map around robots, and the optional observation channels (the frontier,
each robot's Self-Map and Others-Map) with their spaces."""

from __future__ import annotations

from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np

from . import FREE, OBSTACLE, UNKNOWN, Simulation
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


def window(known: np.ndarray, r: int, x: int, y: int, off_map: Any = OBSTACLE) -> np.ndarray:
    """The ``(2r + 1) x (2r + 1)`` cells of ``known`` around ``(x, y)``, cells off the map ``off_map``
    (for the map, obstacles)."""
    padded = np.pad(known, r, constant_values=off_map)
    return padded[y : y + 2 * r + 1, x : x + 2 * r + 1]


#: The optional observation channels, as ``channels=`` names them.
CHANNELS = ("frontier", "self_map", "others_map")

#: What a Self-Map or Others-Map channel shows where no path reaches, and off the map.
UNREACHED = -1.0


def channels_of(channels: Any) -> Tuple[str, ...]:
    """The channel names of ``channels`` (a list of :data:`CHANNELS`' names), checked."""
    if isinstance(channels, str) or not isinstance(channels, (list, tuple)):
        raise SwarmexValueError(
            f"channels = {channels!r}: expected a list of names, some of {', '.join(CHANNELS)}"
        )
    for c in channels:
        if c not in CHANNELS:
            raise SwarmexValueError(f"channel {c!r}: expected one of {', '.join(CHANNELS)}")
    if len(set(channels)) != len(channels):
        raise SwarmexValueError(f"channels = {channels!r}: a channel named twice")
    return tuple(channels)


def frontier(known: np.ndarray) -> np.ndarray:
    """1 where a cell is known free with an unknown 4-neighbour, else 0."""
    unknown = np.pad(known == UNKNOWN, 1, constant_values=False)
    beside = unknown[:-2, 1:-1] | unknown[2:, 1:-1] | unknown[1:-1, :-2] | unknown[1:-1, 2:]
    return ((known == FREE) & beside).astype(np.uint8)


def _distances(d: np.ndarray) -> np.ndarray:
    return np.where(np.isinf(d), UNREACHED, d).astype(np.float32)


def channel_layers(sim: Simulation, view: Optional[int], channels: Sequence[str]) -> Dict[str, np.ndarray]:
    """The channels of ``sim``'s team: ``frontier`` shaped as the map observation (``H x W``, or a
    window per robot), ``self_map`` and ``others_map`` one layer per robot (``robots x H x W``, or its
    window), distances in cells and :data:`UNREACHED` where no path reaches."""
    out: Dict[str, np.ndarray] = {}
    positions = sim.positions
    if "frontier" in channels:
        f = frontier(sim.knowledge)
        out["frontier"] = f if view is None else np.stack([window(f, view, x, y, 0) for x, y in positions])
    for name, layer in (("self_map", sim.self_map), ("others_map", sim.others_map)):
        if name in channels:
            maps = [_distances(layer(i)) for i in range(len(positions))]
            if view is not None:
                maps = [window(m, view, x, y, UNREACHED) for m, (x, y) in zip(maps, positions)]
            out[name] = np.stack(maps)
    return out


def team_spaces(gym: Any, height: int, width: int, robots: int, view: Optional[int],
                channels: Sequence[str]) -> Dict[str, Any]:
    """The spaces of the team's observation fields: ``map`` (``H x W``, or a window per robot),
    ``positions``, and the channels asked for (``frontier`` shaped as ``map``; ``self_map`` and
    ``others_map`` a layer per robot)."""
    per_robot = (robots, height, width) if view is None else (robots, 2 * view + 1, 2 * view + 1)
    grid = (height, width) if view is None else per_robot
    out: Dict[str, Any] = {
        "map": gym.spaces.Box(0, 2, shape=grid, dtype=np.uint8),
        "positions": gym.spaces.Box(0, max(width, height) - 1, shape=(robots, 2), dtype=np.int64),
    }
    if "frontier" in channels:
        out["frontier"] = gym.spaces.Box(0, 1, shape=grid, dtype=np.uint8)
    for name in ("self_map", "others_map"):
        if name in channels:
            # A path visits a cell at most once, each step at most sqrt(2) long.
            longest = 1.5 * height * width
            out[name] = gym.spaces.Box(UNREACHED, longest, shape=per_robot, dtype=np.float32)
    return out


def per_robot(field: str, view: Optional[int]) -> bool:
    """Whether a team's observation field has one layer per robot (an agent sees its own), or is one
    the robots share: ``positions``, and ``map`` and ``frontier`` when they are the whole map."""
    return field != "positions" and not (view is None and field in ("map", "frontier"))


def agent_spaces(team: Dict[str, Any], view: Optional[int]) -> Dict[str, Any]:
    """One agent's spaces from the team's (:func:`team_spaces`): its own layer of the per-robot fields,
    and its own ``position``."""
    out = {
        k: type(s)(s.low[0], s.high[0], dtype=s.dtype) if per_robot(k, view) else s
        for k, s in team.items()
    }
    top = team["positions"].high.flat[0]
    out["position"] = type(team["positions"])(0, top, shape=(2,), dtype=np.int64)
    return out
