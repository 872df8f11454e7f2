"""Shared fixtures of the Python binding's tests: the repository's root and the CLI binary the
binding is compared against (the release build the README's main command makes; built here if
it is missing), a helper running it, `moderate` run once by each (the binding's `Run` and the
CLI's report folder), and a bit-for-bit comparison of arrays."""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import solidpend

ROOT = Path(__file__).resolve().parents[2]
MODERATE = ROOT / "scenarios" / "moderate.toml"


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


@pytest.fixture(scope="session")
def moderate_cli(cli: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The CLI's report folder of `moderate`."""
    out = tmp_path_factory.mktemp("cli")
    done = run_cli(cli, "run", str(MODERATE), "--out", str(out))
    assert done.returncode == 0, done.stderr
    return out / "moderate"


@pytest.fixture(scope="session")
def moderate() -> solidpend.Run:
    """The binding's run of `moderate`, every solver it configures."""
    return solidpend.run(MODERATE)


def same_bits(a: np.ndarray, b: np.ndarray) -> bool:
    """Equal bit for bit (so -0.0 differs from 0.0, and a NaN equals only the same NaN)."""
    a = np.ascontiguousarray(a, dtype=np.float64)
    b = np.ascontiguousarray(b, dtype=np.float64)
    return a.shape == b.shape and np.array_equal(a.view(np.uint64), b.view(np.uint64))
