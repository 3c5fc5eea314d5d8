"""`swarmex.sweep` writes what `swarmex sweep` writes, and resumes."""

import pytest

import swarmex

EXPERIMENT = {
    "name": "small",
    "maps": ["maze", "random"],
    "robots": [1, 3],
    "trials": 2,
    "seed": 5,
    "strategies": ["tang-jarvis", "minpos"],
    "config": {"sensor_range": [4, 6]},
}

TOML = """name = "small"
maps = ["maze", "random"]
robots = [1, 3]
trials = 2
seed = 5
strategies = ["tang-jarvis", "minpos"]

[config]
sensor_range = [4, 6]
"""


def test_a_sweep_from_a_dict_equals_the_command_lines_and_resumes(tmp_path, cli):
    ours, theirs = tmp_path / "py", tmp_path / "cli"
    rows = swarmex.sweep(EXPERIMENT, threads=2, out=ours)
    records = rows.to_dict("records") if hasattr(rows, "to_dict") else rows
    assert len(records) == 2 * 2 * 2 * 2 * 2
    file = tmp_path / "small.toml"
    file.write_text(TOML)
    code, _, err = cli("sweep", str(file), "--out", str(theirs), "--threads", "1")
    assert code == 0, err
    assert (ours / "runs.csv").read_text() == (theirs / "runs.csv").read_text()
    for name in ["summary.csv", "summary.md", "coverage.csv"]:
        assert (ours / name).read_text() == (theirs / name).read_text(), name
    first = records[0]
    assert isinstance(first["steps"], int) and isinstance(first["complete"], bool)
    # A second call finds every run in the folder and returns the same rows.
    again = swarmex.sweep(file, out=ours)
    again = again.to_dict("records") if hasattr(again, "to_dict") else again
    assert again == records


def test_bad_experiments_raise(tmp_path):
    with pytest.raises(FileNotFoundError):
        swarmex.sweep(tmp_path / "none.toml")
    with pytest.raises(ValueError, match="trials"):
        swarmex.sweep({**EXPERIMENT, "trials": "many"}, out=tmp_path / "x")
    with pytest.raises(ValueError, match="strategies"):
        swarmex.sweep({**EXPERIMENT, "strategies": ["nobody"]}, out=tmp_path / "y")


def test_ctrl_c_stops_a_sweep_soon_and_keeps_its_rows(tmp_path):
    import signal
    import subprocess
    import sys
    import time

    out = tmp_path / "interrupted"
    script = (
        "import swarmex\n"
        "swarmex.sweep({'name': 'long', 'maps': ['random'], 'robots': list(range(1, 11)),"
        f" 'trials': 200}}, threads=2, out={str(out)!r})\n"
    )
    child = subprocess.Popen([sys.executable, "-c", script], stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 60
    while not (out / "runs.csv").exists() or len((out / "runs.csv").read_text().splitlines()) < 20:
        assert time.time() < deadline and child.poll() is None, "the sweep never got going"
        time.sleep(0.05)
    child.send_signal(signal.SIGINT)
    sent = time.time()
    _, err = child.communicate(timeout=30)
    assert time.time() - sent < 3, "it did not stop within a few seconds"
    assert child.returncode != 0 and "KeyboardInterrupt" in err, err
    rows = (out / "runs.csv").read_text().splitlines()
    assert 20 <= len(rows) - 1 < 2000, len(rows)
    # The rows kept are whole rows: the folder resumes from them.
    assert all(len(r.split(",")) == len(rows[0].split(",")) for r in rows)
