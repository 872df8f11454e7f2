"""Benchmark: what getting a 10^6-sample trajectory into numpy costs in memory (issue 22's
target: at most one copy), measured as peak resident memory (VmHWM, reset between phases
through /proc/self/clear_refs).

The scenario is moderate run for 50,000 s at 0.05 s: 10^6 + 1 samples, the reference and rk4.
Phases, each in this one process:
1. `solidpend.run(...)`: the solvers fill their columns (t, four states, tension, energy
   residual: 7 x 8 B a sample, reserved once at the grid's length) and the reference's states;
2. `run.trajectory("rk4")`: the dict of numpy arrays over those columns;
3. `numpy.array(tr[k])` for every column: one real copy, for scale.
The target holds when phase 2 adds nothing near one copy of the trajectory (56 MB) to the
peak, and phase 3, for comparison, adds about one copy. From the repository's root:

    python python/bench/bench_memory.py
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

import solidpend

ROOT = Path(__file__).resolve().parents[2]
SAMPLES = 1_000_001


def vm(key: str) -> int:
    """A /proc/self/status entry, bytes."""
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith(key + ":"):
            return int(line.split()[1]) * 1024
    raise KeyError(key)


def reset_peak() -> None:
    Path("/proc/self/clear_refs").write_text("5")


def main() -> int:
    text = (ROOT / "scenarios" / "moderate.toml").read_text().split("[check]")[0]
    text = text.replace("duration = 60.0", "duration = 50000.0")
    mb = 1e6
    base = vm("VmRSS")
    reset_peak()
    run = solidpend.run(solidpend.Scenario.from_toml(text), solvers=["rk4"])
    phase1 = vm("VmHWM")
    held = vm("VmRSS")
    reset_peak()
    tr = run.trajectory("rk4")
    phase2 = vm("VmHWM") - held
    n = len(tr["t"])
    assert n == SAMPLES, n
    one_copy = sum(a.nbytes for a in tr.values())
    views = all(not a.flags.owndata for a in tr.values())
    after = vm("VmRSS")
    reset_peak()
    copies = {k: np.array(a) for k, a in tr.items()}
    phase3 = vm("VmHWM") - after
    print(f"{n} samples; one copy of rk4's trajectory ({len(tr)} columns): {one_copy / mb:.1f} MB")
    print(f"  interpreter with numpy and solidpend: {base / mb:.1f} MB resident")
    print(f"  run (reference + rk4, kept in memory): peak {phase1 / mb:.1f} MB, {(held - base) / mb:.1f} MB held after")
    print(f"  run.trajectory('rk4'): peak +{phase2 / mb:.2f} MB ({phase2 / one_copy:.3f} copies); arrays are views: {views}")
    print(f"  numpy.array(...) of every column, for scale: peak +{phase3 / mb:.1f} MB ({phase3 / one_copy:.2f} copies)")
    ok = views and phase2 <= one_copy
    print("at most one copy:", "yes" if ok else "NO")
    del copies
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
