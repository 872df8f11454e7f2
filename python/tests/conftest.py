"""Shared fixtures of the Python binding's tests: the repository's root and the CLI binary the
binding is compared against (the release build the README's main command makes; built here if
it is missing), and a helper running it."""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def cli() -> Path:
    """The `solidpend` binary of this checkout, release build."""
    exe = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target")) / "release" / "solidpend"
    if not exe.exists():
        subprocess.run(["cargo", "build", "--release", "--locked"], cwd=ROOT, check=True)
    return exe


def run_cli(cli: Path, *args: str, cwd: Path = ROOT) -> subprocess.CompletedProcess[str]:
    """Runs the CLI, capturing its output (never raising on a non-zero exit)."""
    return subprocess.run([str(cli), *args], cwd=cwd, capture_output=True, text=True)
