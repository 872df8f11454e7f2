"""The paper's Fig. 4 (theta against tau at h = 200 m), redrawn from Python with your own formula.

Runs scenarios/paper-h200.toml's reference, rk4 and the paper's series (as printed and
corrected), adds a first-harmonic linear response computed here in numpy from the groups
`solidpend.explain` gives (the formula of scenarios/your-model.toml, docs/your-model.md),
compares it against the reference with `solidpend.compare`, prints a table of theta errors and
verdicts, and draws the figure. It raises (exits non-zero) if a solver fails or the comparison
lacks the imported solver, so CI runs it as a test. From the repository's root:

    pip install ./python matplotlib
    python examples/python/paper_fig4.py --out reports/python [--overwrite]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import solidpend  # noqa: E402

SCENARIO = str(Path(__file__).resolve().parents[2] / "scenarios" / "paper-h200.toml")
SOLVERS = ["reference", "rk4", "series-printed", "series-corrected"]
IMPORTED = "imported-first-harmonic"
Arrays = dict[str, np.ndarray]


def first_harmonic(info: dict, t: np.ndarray) -> Arrays:
    """theta = Ts sin(tau), phi = Ps sin(tau), tau = w t: the linear forced response, from the
    groups of `solidpend.explain` (`info`), as scenarios/your-model.toml types it in."""
    grp, w = info["groups"], info["scenario"]["params"]["omega"]
    d1 = grp["resonance"][0]  # (omega_n^2 - 1)(Omega^2 - 1) - mu
    ts = grp["eps"] * grp["delta"] * (grp["big_omega2"] - 1 + grp["mu"]) / d1
    ps = grp["mu"] * grp["delta"] * grp["omega_n2"] / d1
    tau = w * t
    print(f"first harmonic: Ts = {ts:.7e} rad, Ps = {ps:.7e} rad (D1 = {d1:.4g})")
    return {
        "t": t,
        "theta": ts * np.sin(tau),
        "phi": ps * np.sin(tau),
        "theta_dot": ts * w * np.cos(tau),
        "phi_dot": ps * w * np.cos(tau),
    }


def print_table(runs: list[solidpend.Run]) -> None:
    """Max-abs and relative theta error and verdict of every non-reference solver, once each."""
    print(f"{'solver':<26} {'theta max-abs [rad]':>20} {'relative':>10}  verdict")
    seen: set[str] = set()
    for run in runs:
        err = run.errors
        verdicts = {s["id"]: s["verdict"]["class"] for s in run.summary["solvers"] if s["verdict"]}
        for i, (solver, quantity) in enumerate(zip(err["solver"], err["quantity"])):
            if quantity != "theta" or solver in seen:
                continue
            seen.add(solver)
            print(f"{solver:<26} {err['max_abs'][i]:>20.3e} {err['relative'][i]:>10.3g}  "
                  f"{verdicts[solver]}")


def draw(curves: dict[str, Arrays], w: float, path: Path) -> None:
    """Top: the whole run; bottom left: the last two periods; bottom right: |error| (log)."""
    styles: dict[str, tuple[str, dict]] = {  # legend label, matplotlib style
        "reference": ("reference (numerical, exact equations)",
                      dict(color="black", lw=2.6)),
        "rk4": ("rk4, dt = 1 ms (the paper's numerical method)",
                dict(color="tab:orange", ls="--", lw=1.6)),
        "series-printed": ("series as printed (the paper's analytic, eqs. 22-23)",
                           dict(color="tab:red", lw=1.3)),
        "series-corrected": ("series corrected (small-mu expansion)",
                             dict(color="tab:green", ls="-.", lw=1.4)),
        IMPORTED: ("first harmonic Ts sin(tau) (own numpy formula)",
                   dict(color="tab:blue", ls=":", lw=2.2)),
    }
    fig = plt.figure(figsize=(10, 6.6), layout="constrained")
    grid = fig.add_gridspec(2, 2, height_ratios=[1.1, 1])
    full = fig.add_subplot(grid[0, :])
    zoom, err = fig.add_subplot(grid[1, 0]), fig.add_subplot(grid[1, 1])
    ref = curves["reference"]["theta"]
    tau_end = w * curves["reference"]["t"][-1]
    zoom_from = tau_end - 4 * np.pi  # the last two forcing periods
    for sid, tr in curves.items():
        label, style = styles[sid]
        tau, theta = w * tr["t"], tr["theta"]
        if sid != "reference":
            label += f"; max |error| {np.max(np.abs(theta - ref)):.2e} rad"
            err.semilogy(tau, np.maximum(np.abs(theta - ref), 1e-18), **style)
        full.plot(tau, theta, label=label, **style)
        keep = tau >= zoom_from
        zoom.plot(tau[keep], theta[keep], **style)
    fig.suptitle("The analytical and numerical solutions theta against tau: the paper's rod, "
                 "h = 200 m (eps = h/l = 200)")
    fig.legend(loc="outside lower center", ncol=2, fontsize=8)
    full.set(xlabel="tau = w t [rad]", ylabel="theta [rad]", xlim=(0, tau_end))
    full.axvspan(zoom_from, tau_end, color="0.9", zorder=0)
    # The printed series is 5.5 times the response: the zoom keeps the physics' scale.
    amp = 1.35 * np.max(np.abs(ref))
    zoom.set(xlabel="tau = w t [rad]", ylabel="theta [rad]", xlim=(zoom_from, tau_end),
             ylim=(-amp, amp), title="last two forcing periods (shaded above)")
    zoom.text(0.5, 0.96, "series as printed: off this scale (see above)", transform=zoom.transAxes,
              ha="center", va="top", fontsize=8, color="tab:red",
              bbox=dict(facecolor="white", edgecolor="none", alpha=0.9))
    err.set(xlabel="tau = w t [rad]", ylabel="|theta - theta_reference| [rad]",
            xlim=(0, tau_end), ylim=(1e-18, 1), title="error against the reference")
    for ax in (full, zoom, err):
        ax.grid(alpha=0.3)
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("reports/python"), help="output folder")
    parser.add_argument("--overwrite", action="store_true", help="replace an existing figure")
    args = parser.parse_args()
    path = args.out / "paper-fig4-h200.png"
    # Nothing a user has is written over unasked: checked before any work.
    if path.exists() and not args.overwrite:
        raise SystemExit(f"{path} exists: give --overwrite to replace it, or another --out")
    args.out.mkdir(parents=True, exist_ok=True)

    info = solidpend.explain(SCENARIO)
    r = solidpend.run(SCENARIO, solvers=SOLVERS)
    mine = first_harmonic(info, np.array(r.trajectory("reference")["t"]))
    c = solidpend.compare(SCENARIO, {"first-harmonic": mine}, solvers=["rk4"])
    failed = r.failed + c.failed
    if failed:
        raise SystemExit(f"solvers failed: {[f['sentence'] for f in failed]}")
    missing = [s for s in SOLVERS if s not in r.solvers]
    missing += [IMPORTED] if IMPORTED not in c.solvers else []
    if missing:
        raise SystemExit(f"solvers missing from the runs: {missing}")

    print_table([r, c])
    curves = {sid: r.trajectory(sid) for sid in SOLVERS} | {IMPORTED: c.trajectory(IMPORTED)}
    draw(curves, info["scenario"]["params"]["omega"], path)
    print(f"figure written to {path}")


if __name__ == "__main__":
    main()
