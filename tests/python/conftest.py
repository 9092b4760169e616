"""Shared fixtures: where the CLI and the repository are (set by ctest; defaults for a manual
`PYTHONPATH=build/python /usr/bin/python3 -m pytest tests/python` from the repository root)."""
import os
import subprocess

import pytest

ROOT = os.environ.get("ROTORFTC_SOURCE_DIR",
                      os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
CLI = os.environ.get("ROTORFTC_CLI", os.path.join(ROOT, "build", "src", "app", "rotorftc"))


def scenario_path(rel):
    return os.path.join(ROOT, "scenarios", rel)


@pytest.fixture
def cli():
    def run(*args, check=True):
        p = subprocess.run([CLI, *args], capture_output=True, text=True)
        if check and p.returncode != 0:
            raise AssertionError(f"rotorftc {' '.join(args)} failed: {p.stderr}")
        return p
    return run
