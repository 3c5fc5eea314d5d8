"""swarmex from Python: multi-robot exploration of grid maps, the Rust simulator's engine.

Cell codes, in every array: ``UNKNOWN = 0``, ``FREE = 1``, ``OBSTACLE = 2``. Cells are ``(x, y)``
(column, row); arrays are ``H x W`` (``array[y, x]``).

- :func:`run` runs one exploration and returns the report ``swarmex run --json`` prints.
- :func:`load_map` reads a map file; :meth:`Map.from_array` makes a map of your own grid.
- :class:`Simulation` steps a run and shows its state (maps, robots, the planner's Self-Map and
  Others-Map).
- :func:`sweep` runs an experiment file into its results folder, resumable, and returns its rows.
- :mod:`swarmex.gym` and :mod:`swarmex.pettingzoo` are environments for learning.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Dict, List, Optional, Tuple, Union

import numpy as np

from . import _swarmex
from .errors import SwarmexError, SwarmexFileNotFoundError, SwarmexValueError

__version__ = _swarmex.__version__

__all__ = [
    "__version__",
    "UNKNOWN",
    "FREE",
    "OBSTACLE",
    "Map",
    "Simulation",
    "SwarmexError",
    "SwarmexFileNotFoundError",
    "SwarmexValueError",
    "load_map",
    "run",
    "sweep",
]

UNKNOWN = 0
FREE = 1
OBSTACLE = 2


def _text(key: str, value: Any) -> str:
    """A value as ``--set KEY=VALUE`` takes it (TOML, bare words as strings)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        if isinstance(value, float) and math.isinf(value):
            return '"inf"'
        return repr(value)
    if isinstance(value, str):
        return value
    if isinstance(value, (list, tuple)):
        return json.dumps([list(v) if isinstance(v, tuple) else v for v in value])
    raise SwarmexValueError(
        f"{key} = {value!r}: expected a number, a boolean, a string or a list, not {type(value).__name__}"
    )


def _pairs(options: Dict[str, Any]) -> List[Tuple[str, str]]:
    for key in options:
        if not isinstance(key, str):
            raise SwarmexValueError(f"option {key!r}: expected a key name")
    return [(k, _text(k, v)) for k, v in options.items()]


@dataclass(frozen=True)
class Map:
    """A map: its cells as an ``H x W`` uint8 array of codes (read-only), and its resolution
    (metres per cell) and origin (``[x, y, yaw]`` of the lower-left cell) where its file gives them."""

    cells: np.ndarray
    resolution: Optional[float] = None
    origin: Optional[Tuple[float, float, float]] = None

    @staticmethod
    def from_array(array: Any, resolution: Optional[float] = None) -> "Map":
        """A map of your own grid: an ``H x W`` array of 0 (unknown: outside the world), 1 (free) and
        2 (obstacle), or of booleans (True for an obstacle)."""
        a = np.asarray(array)
        if a.ndim != 2 or a.shape[0] == 0 or a.shape[1] == 0:
            raise SwarmexValueError(f"map array of shape {a.shape}: expected H x W cells")
        if a.dtype == np.bool_:
            a = np.where(a, OBSTACLE, FREE)
        if not np.issubdtype(a.dtype, np.integer):
            raise SwarmexValueError(f"map array of {a.dtype}: expected integers 0, 1, 2 or booleans")
        bad = ~np.isin(a, (UNKNOWN, FREE, OBSTACLE))
        if bad.any():
            y, x = np.argwhere(bad)[0]
            raise SwarmexValueError(
                f"map array cell ({x}, {y}) is {a[y, x]}: expected 0 (unknown), 1 (free) or 2 (obstacle)"
            )
        cells = np.ascontiguousarray(a, dtype=np.uint8)
        cells.setflags(write=False)
        return Map(cells, resolution)

    @property
    def width(self) -> int:
        return int(self.cells.shape[1])

    @property
    def height(self) -> int:
        return int(self.cells.shape[0])


def load_map(
    path: Union[str, Path], downsample: int = 1, cell_size: Optional[float] = None, **options: Any
) -> Map:
    """Reads a map file in any format swarmex reads (MovingAI ``.map``, ROS ``.yaml``, ``.pgm``,
    ``.png``, ASCII ``.txt``), resampled: every ``downsample x downsample`` block one cell, or cells
    of ``cell_size`` metres on a map with a resolution. ``options`` are the reading keys
    (``occupied_thresh``, ``free_thresh``, ``negate``, ``water``, ``max_cells``)."""
    opts = dict(options)
    opts["downsample"] = downsample
    if cell_size is not None:
        opts["cell_size"] = cell_size
    cells, resolution, origin = _swarmex.load_map_cells(str(path), _pairs(opts))
    cells.setflags(write=False)
    return Map(cells, resolution, None if origin is None else tuple(origin))


def _named(env: Optional[str], map: Any, ranges: bool = False):
    """Reads ``map`` as a shipped map's or a recipe's name when it is a string that is no file and does
    not look like a path (with ``ranges``, a recipe's query may hold ``LO..HI``, whose dots are no
    path's); returns ``(env, map)``."""
    if not isinstance(map, str) or env is not None or Path(map).exists():
        return env, map
    looks_like_path = any(c in map for c in "/.\\")
    if not looks_like_path or (ranges and "?" in map):
        return map, None
    return env, map


def _where(env: Optional[str], map: Union[None, str, Path, Map]):
    """The map arguments of the native calls: ``env`` name, map file path, or cells."""
    if isinstance(map, Map):
        if env is not None:
            raise SwarmexValueError("give env or map, not both")
        return {"cells": map.cells}
    if map is not None:
        return {"env": env, "map": str(map)}
    return {"env": env}


def run(
    env: Optional[str] = None,
    map: Union[None, str, Path, Map] = None,
    robots: int = 4,
    seed: int = 0,
    strategy: str = "tang-jarvis",
    **options: Any,
) -> Dict[str, Any]:
    """Runs one exploration to the end and returns its report: the same object, key for key, that
    ``swarmex run --json`` prints for the same options. ``env`` is a shipped map or a recipe
    (default ``random``); ``map`` a map file or a :class:`Map`; ``options`` any configuration key
    (``sensor_range=7``, ``criterion="time"``, ``comm_range=10``, ...)."""
    opts = dict(options)
    opts.update(robots=robots, seed=seed, strategy=strategy)
    text = _swarmex.run_json(_pairs(opts), **_where(env, map))
    return json.loads(text)


class Simulation:
    """A running exploration, stepped from Python.

    Arrays (``knowledge``, ``truth``, ``self_map`` ...) are new copies made when you read the property:
    nothing is copied per step unless you ask for it.
    """

    def __init__(
        self,
        map: Union[None, str, Path, Map] = None,
        robots: int = 4,
        seed: int = 0,
        strategy: str = "tang-jarvis",
        env: Optional[str] = None,
        _actions: bool = False,
        **options: Any,
    ) -> None:
        """``map`` a shipped map or recipe name (or ``env=``), a map file, or a :class:`Map`;
        ``options`` any configuration key."""
        env, map = _named(env, map)
        opts = dict(options)
        opts.update(robots=robots, seed=seed, strategy=strategy)
        self._sim = _swarmex.Sim(_pairs(opts), actions=_actions, **_where(env, map))
        self._explained: Dict[int, Any] = {}
        self._explained_at = -1

    def _explain(self, i: int):
        """Robot ``i``'s Self-Map, Others-Map and candidates, computed once a step."""
        if self._explained_at != self.steps:
            self._explained, self._explained_at = {}, self.steps
        if i not in self._explained:
            self._explained[i] = self._sim.explain(i)
        return self._explained[i]

    def step(self) -> bool:
        """Runs one step (SPEC 7: plan, resolve, move, charge, sense, check); returns :attr:`done`."""
        return self._sim.step()

    def run(self) -> Dict[str, Any]:
        """Steps to the end and returns :meth:`report`."""
        while not self._sim.step():
            pass
        return self.report()

    @property
    def done(self) -> bool:
        """Whether the run has ended (SPEC 8)."""
        return self._sim.done

    @property
    def steps(self) -> int:
        """Steps taken so far."""
        return self._sim.steps

    @property
    def knowledge(self) -> np.ndarray:
        """The shared map, ``H x W`` codes 0 / 1 / 2 (a copy)."""
        return self._sim.knowledge()

    @property
    def truth(self) -> np.ndarray:
        """The ground truth, ``H x W`` codes 1 / 2 (a copy)."""
        return self._sim.truth()

    @property
    def positions(self) -> np.ndarray:
        """Each robot's cell, an ``n x 2`` int64 array of ``(x, y)`` (a copy)."""
        return np.array(self._sim.positions(), dtype=np.int64).reshape(-1, 2)

    @property
    def targets(self) -> List[Optional[Tuple[int, int]]]:
        """Each robot's target ``(x, y)``, or None when it stays."""
        return self._sim.targets()

    @property
    def energy(self) -> np.ndarray:
        """Each robot's energy so far (a copy)."""
        return np.array(self._sim.energy(), dtype=np.float64)

    def report(self) -> Dict[str, Any]:
        """The report so far (the fields of ``run --json`` but the map's size and ``coverage``)."""
        return json.loads(self._sim.report_json())

    def plan(self) -> List[Dict[str, Any]]:
        """Each robot's course: ``target`` ``(x, y)`` or None, and ``path``, the cells still ahead of it
        (from its next step to its target; with ``replan_every`` above 1, what it has walked since it
        planned is gone)."""
        return [
            {"target": t, "path": p} for t, p in zip(self._sim.targets(), self._sim.paths())
        ]

    def self_map(self, i: int) -> np.ndarray:
        """Robot ``i``'s Self-Map (SPEC 5): path distance in cells from it, every other robot's cell
        closed; unreachable as ``inf``. The same map as ``swarmex figures`` draws (a copy)."""
        return self._explain(i)[0].copy()

    def others_map(self, i: int) -> np.ndarray:
        """Robot ``i``'s Others-Map: distance from the nearest other robot (a copy)."""
        return self._explain(i)[1].copy()

    def gap(self, i: int) -> np.ndarray:
        """``O - S`` at robot ``i``'s candidate cells (unknown cells no other robot is nearer to), NaN
        elsewhere; ``inf`` where no other robot reaches (a copy)."""
        s, o, candidates = self._explain(i)
        out = np.full(s.shape, np.nan)
        for x, y in candidates:
            out[y, x] = np.inf if math.isinf(o[y, x]) else o[y, x] - s[y, x]
        return out


def _typed(value: str) -> Any:
    """A field of runs.csv as a Python value: int, float, bool, None (empty) or text."""
    if value == "":
        return None
    if value in ("true", "false"):
        return value == "true"
    for kind in (int, float):
        try:
            return kind(value)
        except ValueError:
            pass
    return value


def sweep(
    experiment: Union[str, Path, Dict[str, Any]],
    threads: Optional[int] = None,
    out: Union[None, str, Path] = None,
    maps_from: Union[None, str, Path] = None,
    executor: Any = None,
    chunk_size: Optional[int] = None,
    progress: Optional[bool] = None,
):
    """Runs an experiment, as ``swarmex sweep`` does: a file, or its contents as a dict (the keys of an
    experiment file: ``name``, ``maps``, ``robots``, ``trials``, ``strategies``, a ``config`` dict).
    Results go to ``out`` (default ``results/<name>``): ``runs.csv``, ``coverage.csv``, ``summary.csv``
    and ``summary.md``, as the command line writes them (it adds charts); runs already
    there are kept, so an interrupted sweep resumes. Map files are read relative to ``maps_from``, else
    the experiment file's folder (the current one for a dict). ``threads`` defaults to one per core;
    results do not depend on it.

    Returns the rows of ``runs.csv``: a pandas DataFrame when pandas is installed, else a list of dicts.
    """
    import csv

    if isinstance(experiment, dict):
        text, is_json, named, base = json.dumps(experiment), True, "(dict)", "."
    else:
        path = Path(experiment)
        if not path.is_file():
            raise SwarmexFileNotFoundError(f"experiment file {path}: no such file")
        text, is_json, named, base = path.read_text(), False, str(path), str(path.parent)
    if maps_from is not None:
        if not Path(maps_from).is_dir():
            raise SwarmexFileNotFoundError(f"maps_from {maps_from}: not a folder")
        base = str(maps_from)
    if executor is not None:
        from ._executor import sweep_on

        base = str(Path(base).resolve())
        folder = sweep_on(
            executor, text, is_json, named, base, None if out is None else str(out),
            chunk_size, progress,
        )
    else:
        folder = _swarmex.sweep_rows(
            text, is_json, named, base, None if out is None else str(out), threads
        )
    with open(Path(folder) / "runs.csv", newline="") as f:
        rows = [{k: _typed(v) for k, v in row.items()} for row in csv.DictReader(f)]
    try:
        import pandas
    except ImportError:
        return rows
    return pandas.DataFrame(rows)
