"""Benchmark: `solidpend.run` from Python against the CLI on the same scenario, in one
benchmark run, interleaved, minimum of N rounds each (default: paper-h200, 5 rounds).

Three timings a round, wall clock:
- `cli`: `solidpend run SCENARIO --out DIR` as a subprocess (process start included: what a
  user shelling out pays);
- `python`: `solidpend.run(SCENARIO)`, everything in memory (the interpreter already running,
  as in a notebook);
- `python+write`: `solidpend.run(SCENARIO).write(DIR)`: the CLI's whole job, from Python.

The target (issue 22): python within 5% of cli. `--check` exits 1 when it is missed. From the
repository's root, after `pip install ./python` and `cargo build --release`:

    python python/bench/bench_run.py [--rounds 5] [--scenario scenarios/paper-h200.toml] [--check]
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import solidpend

ROOT = Path(__file__).resolve().parents[2]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--scenario", default=str(ROOT / "scenarios" / "paper-h200.toml"))
    ap.add_argument("--cli", default=str(ROOT / "target" / "release" / "solidpend"))
    ap.add_argument("--check", action="store_true", help="exit 1 if python > 1.05 x cli")
    args = ap.parse_args()
    times: dict[str, list[float]] = {"cli": [], "python": [], "python+write": []}
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp)
        # One untimed round of each warms the file cache and the allocator alike.
        subprocess.run([args.cli, "run", args.scenario, "--out", str(out / "cli")], check=True, capture_output=True)
        solidpend.run(args.scenario).write(out / "py")
        for _ in range(args.rounds):
            start = time.perf_counter()
            subprocess.run([args.cli, "run", args.scenario, "--out", str(out / "cli")], check=True, capture_output=True)
            times["cli"].append(time.perf_counter() - start)
            start = time.perf_counter()
            run = solidpend.run(args.scenario)
            times["python"].append(time.perf_counter() - start)
            del run
            start = time.perf_counter()
            solidpend.run(args.scenario).write(out / "py")
            times["python+write"].append(time.perf_counter() - start)
    cli = min(times["cli"])
    print(f"{Path(args.scenario).name}, {args.rounds} rounds, wall s (min / median / max), ratio of min to cli's")
    for name, ts in times.items():
        ts = sorted(ts)
        print(f"  {name:<13} {ts[0]:.3f} / {ts[len(ts) // 2]:.3f} / {ts[-1]:.3f}   {ts[0] / cli:.3f}")
    ratio = min(times["python"]) / cli
    ok = ratio <= 1.05
    print(f"python / cli = {ratio:.3f}: {'within' if ok else 'NOT within'} the 5% target")
    return 0 if ok or not args.check else 1


if __name__ == "__main__":
    sys.exit(main())
