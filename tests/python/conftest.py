"""Shared fixtures of the Python tests (run by scripts/test.sh against the release build)."""

import os
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def rlnav_cli() -> pathlib.Path:
    """The `rlnav` command line of the same build ($RLNAV_CLI, else build/release/tools/rlnav)."""
    path = pathlib.Path(os.environ.get("RLNAV_CLI", ROOT / "build" / "release" / "tools" / "rlnav"))
    if not path.is_file():
        pytest.fail(f"the rlnav command line is needed for the C++/Python equality tests: {path}")
    return path
