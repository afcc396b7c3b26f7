"""Shared fixtures: where the sources and the `prps` CLI are, and a runner for the CLI.

CTest sets PRPS_CLI and PRPS_SOURCE_DIR (python/CMakeLists.txt); run by hand, the defaults are
the repository of this file and its build/prps.
"""

import json
import os
import pathlib
import subprocess

import pytest

SOURCE_DIR = pathlib.Path(
    os.environ.get("PRPS_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2])
)
CLI = pathlib.Path(os.environ.get("PRPS_CLI", SOURCE_DIR / "build" / "prps"))
SCENARIOS = sorted(p.name for p in (SOURCE_DIR / "scenarios").glob("*.toml"))


@pytest.fixture(autouse=True)
def in_source_dir(monkeypatch):
    # Scenario paths are relative, as a user types them, so the CLI and Python name them alike.
    monkeypatch.chdir(SOURCE_DIR)


def run_cli(*args):
    """Runs `prps ARGS...` and returns the CompletedProcess (text mode)."""
    assert CLI.exists(), f"prps CLI not found at {CLI} (set PRPS_CLI)"
    return subprocess.run([str(CLI), *map(str, args)], capture_output=True, text=True, check=False)


def cli_error(proc):
    """The message of a failed CLI call, without its 'error: ' prefix."""
    lines = proc.stderr.strip().splitlines()
    assert lines and lines[-1].startswith("error: "), proc.stderr
    return lines[-1][len("error: "):]


def load_json(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f)
