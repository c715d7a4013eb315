"""Shared fixtures: the repository, its examples, and the `edl` command-line binary.

The binary is $EDL_BIN when set, else <repository>/target/release/edl (built by
`cargo build --release -p edl-cli`, which .ci/run does before pytest); without it the tests
that compare with the command line fail rather than skip under CI (CI=1 or true)."""

import os
import pathlib
import subprocess

import pytest

REPO = pathlib.Path(__file__).resolve().parents[3]
EXAMPLES = REPO / "examples"


def _binary():
    env = os.environ.get("EDL_BIN")
    if env:
        return pathlib.Path(env)
    return REPO / "target" / "release" / "edl"


@pytest.fixture(scope="session")
def edl_bin():
    path = _binary()
    if not path.is_file():
        if os.environ.get("CI", "") not in ("", "0", "false"):
            pytest.fail(f"the edl binary {path} is missing (cargo build --release -p edl-cli)")
        pytest.skip(f"the edl binary {path} is missing (cargo build --release -p edl-cli)")
    return path


@pytest.fixture(scope="session")
def cli(edl_bin):
    """Runs `edl ARGS...`; returns the CompletedProcess (text mode)."""

    def run(*args, check=True):
        done = subprocess.run(
            [str(edl_bin), *map(str, args)], capture_output=True, text=True, cwd=REPO
        )
        if check and done.returncode != 0:
            raise AssertionError(f"edl {' '.join(map(str, args))}: {done.returncode}\n{done.stderr}")
        return done

    return run
