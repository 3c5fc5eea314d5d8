"""Bad input raises the command line's message as a Python exception, never a crash."""

import numpy as np
import pytest

import swarmex


def cli_message(cli, *args):
    code, out, err = cli(*args)
    assert code == 2 and not out
    return err.strip().removeprefix("swarmex: error: ")


def test_bad_values_raise_value_errors_with_the_command_lines_text(cli):
    for key, value in [("sensor_range", "-1"), ("criterion", "fast"), ("motion", "6"), ("comm_hops", "2")]:
        with pytest.raises(ValueError) as e:
            swarmex.run(env="random", **{key: value})
        assert isinstance(e.value, swarmex.SwarmexError)
        message = cli_message(cli, "run", "--set", f"{key}={value}")
        assert message.endswith(str(e.value)), (message, str(e.value))


def test_unknown_keys_and_wrong_types_raise(cli):
    with pytest.raises(swarmex.SwarmexValueError, match="unknown key \"sensor_rnage\""):
        swarmex.run(sensor_rnage=5)
    with pytest.raises(ValueError, match="robots"):
        swarmex.run(robots="many")
    with pytest.raises(ValueError, match="expected a number, a boolean"):
        swarmex.run(sensor_range=object())


def test_missing_and_bad_maps_raise(tmp_path):
    with pytest.raises(FileNotFoundError) as e:
        swarmex.load_map(tmp_path / "none.map")
    assert isinstance(e.value, swarmex.SwarmexError) and "none.map" in str(e.value)
    with pytest.raises(FileNotFoundError):
        swarmex.run(map=str(tmp_path / "none.map"))
    bad = tmp_path / "bad.map"
    bad.write_text("type octile\nheight 2\nwidth 3\nmap\n...\n")
    with pytest.raises(ValueError, match="bad.map"):
        swarmex.load_map(bad)
    with pytest.raises(ValueError, match=r"cell \(1, 0\) is 7"):
        swarmex.Map.from_array(np.array([[1, 7], [1, 1]]))
    with pytest.raises(ValueError, match="expected H x W"):
        swarmex.Map.from_array(np.zeros(5))
    with pytest.raises(ValueError, match="env"):
        swarmex.run(env="nowhere")
    with pytest.raises(FileNotFoundError, match="none.map"):
        swarmex.Simulation(str(tmp_path / "none.map"))
    with pytest.raises(ValueError, match="maze"):
        swarmex.Simulation("mazes")


def test_the_version_is_the_packages(cli):
    code, out, _ = cli("--version")
    assert code == 0 and out.split() == ["swarmex", swarmex.__version__]


def test_the_environments_without_their_libraries_say_what_to_install(tmp_path):
    import subprocess
    import sys

    # A gymnasium that cannot be imported, ahead of the real one on the path.
    (tmp_path / "gymnasium").mkdir()
    (tmp_path / "gymnasium" / "__init__.py").write_text("raise ImportError('no gymnasium here')\n")
    for module, needs in [("swarmex.gym", "pip install gymnasium"), ("swarmex.pettingzoo", "pip install pettingzoo")]:
        run = subprocess.run(
            [sys.executable, "-c", f"import {module}"],
            env={"PYTHONPATH": str(tmp_path)},
            capture_output=True,
            text=True,
        )
        assert run.returncode != 0 and needs in run.stderr, run.stderr
