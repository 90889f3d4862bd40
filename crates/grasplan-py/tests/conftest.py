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
    """The `grasplan` binary of this checkout: the one `cargo test --workspace` built (in
    `scripts/test.sh`, just before), or built now with `cargo build -p grasplan-cli`. (Not
    rebuilt when present: a build of the CLI alone resolves other features than the
    workspace's tests and would compile the library and its dependencies once more.)"""
    exe = _target_dir() / "debug" / "grasplan"
    if not exe.is_file():
        cargo = shutil.which("cargo")
        if cargo is None:
            pytest.skip("no grasplan binary and no cargo to build it")
        subprocess.run(
            [cargo, "build", "-p", "grasplan-cli", "--locked"], cwd=REPO, check=True
        )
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
