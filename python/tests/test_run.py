"""`swarmex.run` against the command line's `run --json`, and maps in and out."""

import json

import numpy as np
import pytest

import swarmex

CASES = [
    ({"env": "maze", "robots": 3}, ["--env", "maze", "--robots", "3"]),
    ({"env": "random", "strategy": "minpos", "seed": 4}, ["--env", "random", "--strategy", "minpos", "--seed", "4"]),
    (
        {"env": "chamber", "robots": 6, "criterion": "time", "sensor_range": 4},
        ["--env", "chamber", "--robots", "6", "--set", "criterion=time", "--set", "sensor_range=4"],
    ),
    (
        {"env": "empty", "strategy": "hungarian", "comm_range": 8, "failures": "1@30"},
        ["--env", "empty", "--strategy", "hungarian", "--set", "comm_range=8", "--set", "failures=1@30"],
    ),
    (
        {"map": "maps/real/room-32-32-4.map", "robots": 2, "motion": "4", "stop_coverage": 0.9},
        ["--map", "maps/real/room-32-32-4.map", "--robots", "2", "--set", "motion=4", "--set", "stop_coverage=0.9"],
    ),
    (
        {"map": "maps/real/tb3_sandbox.yaml", "strategy": "nearest-frontier", "sensor_range": "1m"},
        ["--map", "maps/real/tb3_sandbox.yaml", "--strategy", "nearest-frontier", "--set", "sensor_range=1m"],
    ),
]


@pytest.mark.parametrize("kwargs,args", CASES)
def test_run_equals_the_command_lines_json(kwargs, args, cli, root, monkeypatch):
    monkeypatch.chdir(root)
    code, out, err = cli("run", *args, "--json", "--allow-stall")
    assert code == 0, err
    assert swarmex.run(**kwargs) == json.loads(out)


def test_a_map_of_ones_own_runs_like_the_same_map_file(tmp_path, cli):
    rows = ["#########", "#.......#", "#.##.##.#", "#.......#", "#########"]
    path = tmp_path / "box.txt"
    path.write_text("\n".join(rows) + "\n")
    grid = np.array([[2 if c == "#" else 1 for c in r] for r in rows], dtype=np.uint8)
    mine = swarmex.Map.from_array(grid)
    assert mine.cells.flags.writeable is False
    from_file = swarmex.run(map=str(path), robots=2)
    from_array = swarmex.run(map=mine, robots=2)
    for key in ("steps", "energy", "robots", "percent_steps", "coverage"):
        assert from_array[key] == from_file[key]
    loaded = swarmex.load_map(path)
    assert np.array_equal(loaded.cells, grid) and loaded.resolution is None


def test_load_map_reads_resolution_and_origin_and_downsamples(root):
    yaml = root / "maps" / "real" / "tb3_sandbox.yaml"
    m = swarmex.load_map(yaml)
    assert m.resolution == pytest.approx(0.05) and len(m.origin) == 3
    half = swarmex.load_map(yaml, downsample=2)
    assert half.height == (m.height + 1) // 2 and half.width == (m.width + 1) // 2
    assert set(np.unique(m.cells)) <= {swarmex.UNKNOWN, swarmex.FREE, swarmex.OBSTACLE}
