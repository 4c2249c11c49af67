"""Shared fixtures: the repository, the command-line binary the Python results are checked
against, and a small study problem that runs in seconds."""

import json
import os
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
PAPER = REPO / "problems" / "paper.toml"

#: The bundled problem's paper study (two speeds, designs built exactly) on a 3 x 2 grid of
#: 0.05 s drops, with a short optimisation: small enough that every test comparing with the
#: command line runs in a second or two.
SMALL = f"""extends = {json.dumps(str(REPO / "problems" / "paper-sweep.toml"))}
[simulation]
duration_s = 0.05
[sweep]
[[sweep.axis]]
key = "buffer.stiffness_n_per_m"
min = 1.0e5
max = 1.0e7
points = 3
scale = "log"
[[sweep.axis]]
key = "buffer.damping_n_s_per_m"
min = 1000.0
max = 5000.0
points = 2
[optimise]
max_evals = 12
[uncertainty]
samples = 16
sensitivity_samples = 8
"""


@pytest.fixture(scope="session")
def cli() -> Path:
    """The `rotordrop` command line: $ROTORDROP_CLI when set (CI passes the binary its Rust
    tests ran), else the release binary, built by cargo if it is not up to date."""
    given = os.environ.get("ROTORDROP_CLI")
    if given:
        return Path(given).resolve()
    subprocess.run(["cargo", "build", "--release", "--quiet", "--bin", "rotordrop"],
                   cwd=REPO, check=True)
    return REPO / "target" / "release" / "rotordrop"


@pytest.fixture
def run_cli(cli):
    """Runs the command line in the repository; gives the finished process (text output)."""

    def run(*args: str) -> subprocess.CompletedProcess:
        return subprocess.run([str(cli), *map(str, args)], cwd=REPO, capture_output=True,
                              text=True, check=False)

    return run


@pytest.fixture
def small(tmp_path) -> Path:
    """A small study problem file (see SMALL)."""
    path = tmp_path / "small.toml"
    path.write_text(SMALL, encoding="utf-8")
    return path


def without_wall_time(value):
    """`value` with every `wall_time_s` left out: the one number that differs between runs."""
    if isinstance(value, dict):
        return {k: without_wall_time(v) for k, v in value.items() if k != "wall_time_s"}
    if isinstance(value, list):
        return [without_wall_time(v) for v in value]
    return value
