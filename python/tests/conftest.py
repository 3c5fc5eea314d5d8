"""Shared helpers: the `swarmex` binary, to compare the package with the command line."""

import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _binary():
    given = os.environ.get("SWARMEX_BIN")
    candidates = [Path(given)] if given else []
    candidates += [ROOT / "target" / "release" / "swarmex", ROOT / "target" / "debug" / "swarmex"]
    for c in candidates:
        if c.is_file():
            return c
    pytest.fail("no swarmex binary: build it (cargo build -p swarmex) or set SWARMEX_BIN")


@pytest.fixture(scope="session")
def cli():
    """Runs the command line, returning (exit code, stdout, stderr)."""
    binary = _binary()

    def call(*args):
        out = subprocess.run([str(binary), *args], capture_output=True, text=True, cwd=ROOT)
        return out.returncode, out.stdout, out.stderr

    return call


@pytest.fixture(scope="session")
def root():
    return ROOT
