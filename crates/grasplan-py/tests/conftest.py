"""Fixtures of the Python suite: the repository's files and the CLI built by cargo."""

import json
import os
import shutil
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[3]
EXAMPLES = REPO / "examples"


def _target_dir() -> Path:
    return Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))


@pytest.fixture(scope="session")
def cli() -> Path:
    """The `grasplan` binary of this checkout, built by `cargo build -p grasplan-cli` (the
    workspace's tests build the same one)."""
    exe = _target_dir() / "debug" / "grasplan"
    cargo = shutil.which("cargo")
    if cargo is not None:
        # Brings a binary of older sources up to date (a no-op after the workspace's tests).
        subprocess.run(
            [cargo, "build", "-q", "-p", "grasplan-cli", "--locked"], cwd=REPO, check=True
        )
    elif not exe.is_file():
        pytest.skip("no grasplan binary and no cargo to build it")
    return exe


def run_cli(cli: Path, *args: str) -> dict:
    """Runs the CLI with `args` and `--json`, returning the parsed report."""
    out = subprocess.run(
        [str(cli), *args, "--json"], cwd=REPO, check=True, capture_output=True, text=True
    )
    return json.loads(out.stdout)


def without_timing(report: dict) -> dict:
    """The report without what differs between runs: the phase times (and a mesh's
    decomposition time and cache flag)."""
    report = dict(report)
    report.pop("timing")
    report["meshes"] = [
        {k: v for k, v in m.items() if k not in ("decomposition_s", "cached")}
        for m in report.get("meshes", [])
    ]
    return report
