"""benches/baseline/scipy_reference.py: scipy's solve_ivp(method="DOP853") on the exact
equations of paper-h200, from the same periodic-orbit state and on the same sample grid as
solidpend's reference, at rtol 1e-12 and 1e-6; prints the best wall time of 7 runs (as
solidpend's side takes), the right-hand-side evaluations and the max angle error against
solidpend's reference at rtol 1e-14 (tight.csv).

Usage: python scipy_reference.py BASELINE.json TIGHT.csv
"""
import json
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

report = json.load(open(sys.argv[1]))
tight = np.loadtxt(sys.argv[2], delimiter=",", skiprows=1)
p = report["params"]
g, l, h, m, J, a, b, w = (p[k] for k in ("g", "l", "h", "m", "J", "a", "b", "w"))
n = report["time"]["n_intervals"]
t_eval = np.arange(n + 1) * report["time"]["sample"]
y0 = report["reference_initial"]


def rhs(t, y):
    st, ct, sp, cp = np.sin(y[0]), np.cos(y[0]), np.sin(y[1]), np.cos(y[1])
    s, c = np.sin(y[0] - y[1]), np.cos(y[0] - y[1])
    swt, cwt, w2, lh = np.sin(w * t), np.cos(w * t), w * w, l * h
    f1 = -s * y[3] ** 2 * lh + (ct * a * swt - st * b * cwt) * l * w2 - st * g * l
    f2 = s * y[2] ** 2 * lh + (cp * a * swt - sp * b * cwt) * h * w2 - sp * g * h
    m11, m22, m12 = l * l, h * h + J / m, c * lh
    det = m11 * m22 - m12 * m12
    return [y[2], y[3], (f1 * m22 - m12 * f2) / det, (f2 * m11 - m12 * f1) / det]


out = []
for rtol, atol in [(1e-12, 1e-14), (1e-6, 1e-8)]:
    best, sol = float("inf"), None
    for _ in range(7):
        start = time.perf_counter()
        sol = solve_ivp(rhs, (0.0, t_eval[-1]), y0, method="DOP853", t_eval=t_eval,
                        rtol=rtol, atol=atol)
        best = min(best, time.perf_counter() - start)
    err = np.max(np.maximum(np.abs(sol.y[0] - tight[:, 1]), np.abs(sol.y[1] - tight[:, 2])))
    out.append({"rtol": rtol, "atol": atol, "wall_s": best, "rhs_evals": int(sol.nfev),
                "max_angle_error": float(err)})
print(json.dumps(out))
