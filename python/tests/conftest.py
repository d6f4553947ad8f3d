# SPDX-License-Identifier: BSD-3-Clause
"""Shared fixtures: the command line of the same build (DS_CLI, set by ctest) and a temp dir."""
import os
import pathlib
import subprocess

import pytest


def _cli():
    cli = os.environ.get("DS_CLI")
    if not cli:
        here = pathlib.Path(__file__).resolve().parents[2]
        cli = str(here / "build" / "delayswarm")
    return cli


@pytest.fixture(scope="session")
def cli():
    path = _cli()
    if not os.access(path, os.X_OK):
        pytest.skip(f"the command line {path} is not built")

    def run(*args):
        return subprocess.run([path, *map(str, args)], check=True, capture_output=True, text=True)

    return run


def read_final(path):
    """The --final CSV (x, y, vx, vy per agent, %.17g: exact) as lists of floats."""
    rows = []
    for line in pathlib.Path(path).read_text().splitlines():
        rows.append([float(v) for v in line.split(",")])
    return rows
