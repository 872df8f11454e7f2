#!/usr/bin/env bash
# The baselines beside the project, in one run on this machine, and the ratios issue 12
# asks for: solidpend's RK4 against a plain C loop of the same equations (rk4.c), the
# right-hand sides per RK4 step, each engine wrapper against a bare scene of the same bodies in
# that engine (rapier in examples/baseline.rs, Box2D and MuJoCo in examples/baseline_*.rs), and the reference against scipy's solve_ivp DOP853
# (scipy_reference.py, installed into a virtual environment here) at rtol 1e-12 and 1e-6,
# with each side's error against solidpend's reference at rtol 1e-14. The reference is timed
# through the function `run` and `sweep` call (its wall_s is what run.json and timing.csv
# report), both ways they call it; each side is the best of 7 runs.
#
#   benches/baseline/run.sh            # prints the table; needs gcc, python3 and PyPI
set -euo pipefail
cd "$(dirname "$0")/../.."
work=${BASELINE_DIR:-target/baseline}
mkdir -p "$work"

gcc -O2 -o "$work/rk4c" benches/baseline/rk4.c -lm
if [[ ! -x "$work/venv/bin/python" ]]; then
  python3 -m venv "$work/venv"
  "$work/venv/bin/pip" install -q numpy==2.2.6 scipy==1.15.3
fi
cargo build --locked --release --example baseline --example baseline_box2d -q
target/release/examples/baseline "$work" >"$work/solidpend.json"
# Each engine's step through solidpend beside a bare scene of the same bodies in that engine;
# MuJoCo's only where its library has been fetched (deploy/mujoco/fetch.sh).
target/release/examples/baseline_box2d >"$work/engine-box2d.json"
if [[ -e target/mujoco/libmujoco.so ]]; then
  cargo build --locked --release --features mujoco --example baseline_mujoco -q
  target/release/examples/baseline_mujoco >"$work/engine-mujoco.json"
else
  rm -f "$work/engine-mujoco.json"
fi

read -r g l h m J a b w < <("$work/venv/bin/python" -c "
import json; p = json.load(open('$work/solidpend.json'))['params']
print(*(repr(p[k]) for k in ('g', 'l', 'h', 'm', 'J', 'a', 'b', 'w')))")
"$work/rk4c" "$g" "$l" "$h" "$m" "$J" "$a" "$b" "$w" 0.01 -0.02 0.003 -0.001 90000 1e-3 5 >"$work/c.json"
"$work/venv/bin/python" benches/baseline/scipy_reference.py "$work/solidpend.json" "$work/tight.csv" >"$work/scipy.json"

"$work/venv/bin/python" - "$work" <<'PY'
import json, sys
d = sys.argv[1]
us, c, sp = (json.load(open(f"{d}/{n}.json")) for n in ("solidpend", "c", "scipy"))
agree = max(abs(x - y) for x, y in zip(us["rk4"]["y_end"], c["y_end"]))
print(f"{'measure':58s} {'value':>10s}  target")
print(f"{'RK4 time per step, solidpend / C loop':58s} {us['rk4']['ns_per_step'] / c['ns_per_step']:10.2f}  <= 1 "
      f"({us['rk4']['ns_per_step']:.1f} ns vs {c['ns_per_step']:.1f} ns; final states agree to {agree:.1e})")
print(f"{'right-hand sides per RK4 step':58s} {us['rk4']['rhs_per_step']:10.2f}  4 (the limit)")
import os
engines = [("rapier", us["engine"], "rope, 4 substeps")]
for name, label in (("box2d", "rope, 4 substeps"), ("mujoco", "RK4")):
    path = f"{d}/engine-{name}.json"
    if os.path.exists(path):
        engines.append((name, json.load(open(path)), label))
    else:
        print(f"{'engine step, solidpend / bare ' + name:58s} {'-':>10s}  (not run: fetch the library with deploy/mujoco/fetch.sh)")
for name, e, label in engines:
    print(f"{'engine step, solidpend / bare ' + name:58s} {e['wrapped_us_per_step'] / e['bare_us_per_step']:10.2f}  ~1 "
          f"({e['wrapped_us_per_step']:.2f} us vs {e['bare_us_per_step']:.2f} us, {label})")
for ours, theirs, target in zip(us["reference"], sp, (80, 30)):
    # The reference timed as the product records it (analysis::ReferenceRun::run's wall_s):
    # as `sweep` runs it, and as `run` runs it (also writing reference.csv).
    for path, label in (("sweep", "as sweep runs it"), ("run", "as run runs it (CSV)")):
        wall = ours[f"{path}_wall_s"]
        ratio = theirs["wall_s"] / wall
        verdict = "met" if ratio >= target else f"missed by {target / ratio:.1f}x"
        name = f"scipy DOP853 / reference, rtol {ours['rtol']:g}, {label}"
        print(f"{name:58s} {ratio:10.1f}  >= {target} ({verdict}); "
              f"{wall * 1e3:.2f} ms, {wall / ours['rhs_evals'] * 1e9:.0f} ns/evaluation")
    print(f"{'  evaluations, max angle error: scipy vs solidpend':58s} {'':10s}  "
          f"{theirs['rhs_evals']} vs {ours['rhs_evals']}, "
          f"{theirs['max_angle_error']:.1e} vs {ours['max_angle_error']:.1e} rad")
PY
