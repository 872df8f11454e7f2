"""The Python binding against the command line it mirrors: the same arrays bit for bit, the
same summary.json, the same report folder, the same messages for bad input; `compare` against
a solver's own result; Ctrl-C; the GIL; the example script. The CLI is the independent truth
here: it streams its CSVs from the solvers through its own writer, while the binding collects
columns in memory and hands them to numpy."""

from __future__ import annotations

import csv
import json
import os
import signal
import subprocess
import sys
import threading
import time
import tomllib
from pathlib import Path

import numpy as np
import pytest

import solidpend
from conftest import MODERATE, ROOT, run_cli, same_bits

def read_csv(path: Path) -> dict[str, np.ndarray]:
    """A solidpend CSV's columns, each field parsed by Python's float (exact: the files are
    written in the shortest round-trip form)."""
    with path.open(newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    return {name: np.array([float(r[i]) for r in body]) for i, name in enumerate(header)}


def test_arrays_equal_the_cli_csvs_bit_for_bit(moderate: solidpend.Run, moderate_cli: Path) -> None:
    csvs = sorted(p.stem for p in moderate_cli.glob("*.csv"))
    assert sorted(moderate.trajectories) == csvs
    assert len(csvs) == 9  # the reference and the eight solvers moderate configures
    for name in csvs:
        from_cli = read_csv(moderate_cli / f"{name}.csv")
        mine = moderate.trajectory(name)
        assert sorted(mine) == sorted(from_cli), name
        for column, values in from_cli.items():
            got = mine[column]
            if column == "slack":
                assert got.dtype == np.bool_
                assert np.array_equal(got, values.astype(bool)), (name, column)
            else:
                assert got.dtype == np.float64 and got.ndim == 1
                assert same_bits(got, values), (name, column)


def test_trajectories_are_read_only_views_without_a_copy(moderate: solidpend.Run) -> None:
    tr = moderate.trajectory("rk4")
    again = moderate.trajectory("rk4")
    for column, a in tr.items():
        # numpy does not own the buffer: it is the Rust vector the solver's samples went into.
        assert not a.flags.owndata and a.base is not None, column
        assert not a.flags.writeable, column
        assert a is again[column], column  # the same array each call, never a new copy
    with pytest.raises(ValueError):
        tr["theta"][0] = 1.0


def test_summary_equals_summary_json(moderate: solidpend.Run, moderate_cli: Path) -> None:
    on_disk = json.loads((moderate_cli / "summary.json").read_text())
    assert moderate.summary == on_disk
    assert moderate.summary is not moderate.summary  # a fresh dict: changing it changes nothing


def test_errors_are_the_summarys(moderate: solidpend.Run) -> None:
    e = moderate.errors
    rows = list(zip(e["solver"], e["quantity"], e["max_abs"], e["rms"], e["relative"]))
    solvers = [s for s in moderate.summary["solvers"] if s.get("error_vs_reference")]
    assert len(rows) == 4 * len(solvers) == 4 * 8
    by_id = {s["id"]: s["error_vs_reference"] for s in solvers}
    for solver, q, max_abs, rms, rel in rows:
        m = by_id[solver][q]
        assert (max_abs, rms, rel) == (m["max_abs"], m["rms"], m["relative"])


def test_write_makes_the_cli_folder(moderate: solidpend.Run, moderate_cli: Path, tmp_path: Path) -> None:
    folder = Path(moderate.write(tmp_path))
    assert folder == tmp_path / "moderate"
    names = sorted(p.name for p in moderate_cli.iterdir())
    assert sorted(p.name for p in folder.iterdir()) == names
    for name in names:
        if name == "run.json":  # the command line and wall times: how it was run, not what
            continue
        assert (folder / name).read_bytes() == (moderate_cli / name).read_bytes(), name
    # Written again: replaced in place, as the CLI replaces its own folder.
    assert moderate.write(tmp_path) == str(folder)


def test_write_never_replaces_a_users_folder(moderate: solidpend.Run, tmp_path: Path) -> None:
    mine = tmp_path / "moderate"
    mine.mkdir()
    (mine / "notes.txt").write_text("mine")
    with pytest.raises(solidpend.InputError, match="moderate"):
        moderate.write(tmp_path)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["moderate"]
    assert [p.name for p in mine.iterdir()] == ["notes.txt"]
    assert (mine / "notes.txt").read_text() == "mine"


def test_compare_with_rk4s_own_arrays_gives_rk4s_errors_exactly(moderate: solidpend.Run) -> None:
    tr = moderate.trajectory("rk4")
    mine = {k: tr[k] for k in ("t", "theta", "phi", "theta_dot", "phi_dot")}
    c = solidpend.compare(MODERATE, {"mine": mine}, solvers=["rk4"])
    assert c.solvers == ["reference", "rk4", "imported-mine"]
    s = {x["id"]: x for x in c.summary["solvers"]}
    assert s["imported-mine"]["error_vs_reference"] == s["rk4"]["error_vs_reference"]
    assert s["rk4"]["error_vs_reference"] == {
        x["id"]: x for x in moderate.summary["solvers"]
    }["rk4"]["error_vs_reference"]
    # On the grid already: used as they are, the interpolation estimate 0.
    config = s["imported-mine"]["config"]
    assert config["interpolation"] == "exact" and config["estimate"] == [0.0] * 4
    assert config["file"] == "<arrays>" and config["rows"] == len(tr["t"])
    assert same_bits(c.trajectory("imported-mine")["theta"], tr["theta"])


def test_compare_without_rates_resamples_like_an_imported_file(
    moderate: solidpend.Run, cli: Path, tmp_path: Path
) -> None:
    """Arrays and a CSV file of the same numbers give the same errors: one import path."""
    tr = moderate.trajectory("rk4")
    t, theta, phi = tr["t"][::3], tr["theta"][::3], tr["phi"][::3]  # off the grid: a spline
    c = solidpend.compare(MODERATE, {"coarse": {"t": t, "theta": theta, "phi": phi}}, solvers=["rk4"])
    path = tmp_path / "coarse.csv"
    with path.open("w") as f:
        f.write("t,theta,phi\n")
        for row in zip(t, theta, phi):
            f.write(",".join(repr(float(v)) for v in row) + "\n")
    text = MODERATE.read_text().replace("[check]", f'[solvers.imported.coarse]\ncsv = "{path}"\n\n[check]')
    scenario = tmp_path / "moderate.toml"
    scenario.write_text(text)
    done = run_cli(cli, "run", str(scenario), "--solvers", "rk4,imported-coarse", "--out", str(tmp_path / "out"))
    assert done.returncode == 0, done.stderr
    from_file = json.loads((tmp_path / "out" / "moderate" / "summary.json").read_text())
    errors = lambda summary: {x["id"]: x.get("error_vs_reference") for x in summary["solvers"]}
    assert errors(c.summary)["imported-coarse"] == errors(from_file)["imported-coarse"]
    assert errors(c.summary)["imported-coarse"]["theta"]["max_abs"] > 0


def cli_message(cli: Path, *args: str) -> str:
    """The CLI's refusal of `args`: exit code 2, its message after `error: `."""
    done = run_cli(cli, *args)
    assert done.returncode == 2, (args, done.stderr)
    last = done.stderr.strip().splitlines()[-1]
    assert last.startswith("error: "), last
    return last.removeprefix("error: ")


def test_bad_input_raises_input_error_with_the_clis_message(cli: Path, tmp_path: Path) -> None:
    text = MODERATE.read_text()
    syntax = tmp_path / "syntax.toml"
    syntax.write_text(text.replace("length = 1.0", "length = = 1.0"))
    unknown = tmp_path / "unknown.toml"
    unknown.write_text(text.replace("length = 1.0", "length = 1.0\nlenght = 2.0"))
    rule = tmp_path / "rule.toml"
    rule.write_text(text.replace("length = 1.0", "length = -1.0"))
    missing = tmp_path / "missing.toml"
    out = ["--out", str(tmp_path / "out")]
    cases = [
        ("a missing file", lambda: solidpend.run(missing), ["run", str(missing), *out]),
        ("TOML syntax", lambda: solidpend.run(syntax), ["run", str(syntax), *out]),
        ("an unknown key", lambda: solidpend.run(unknown), ["run", str(unknown), *out]),
        ("a value breaking a rule", lambda: solidpend.explain(rule), ["explain", str(rule)]),
        (
            "a solver the scenario does not configure",
            lambda: solidpend.run(MODERATE, solvers=["series-printed"]),
            ["run", str(MODERATE), "--solvers", "series-printed", *out],
        ),
        (
            "a convergence study out of range",
            lambda: solidpend.run(MODERATE, convergence=9),
            ["run", str(MODERATE), "--convergence", "9", *out],
        ),
        ("a missing sweep file", lambda: solidpend.sweep(missing), ["sweep", str(missing), *out]),
        ("a claims file that is not one", lambda: solidpend.claims(rule), ["claims", str(rule), *out]),
    ]
    before = sorted(os.listdir(ROOT))
    for what, call, args in cases:
        with pytest.raises(solidpend.InputError) as caught:
            call()
        assert isinstance(caught.value, ValueError)
        # An argument is named as the caller gave it: `convergence`, `solvers`, where the
        # CLI's are the flags `--convergence`, `--solvers`; the rest of the message is the same.
        expected = (
            cli_message(cli, *args)
            .replace("--convergence =", "convergence =")
            .replace("--solvers:", "solvers:")
        )
        assert str(caught.value) == expected, what
    assert not (tmp_path / "out").exists()  # nothing written, by either
    assert sorted(os.listdir(ROOT)) == before


def test_bad_arrays_and_arguments_name_the_key_and_value(moderate: solidpend.Run) -> None:
    tr = moderate.trajectory("rk4")
    t = np.array(tr["t"])
    backwards = t.copy()
    backwards[17] = backwards[16]
    nan = np.array(tr["theta"])
    nan[5] = np.nan
    cases = [
        ({"x": {"t": backwards, "theta": tr["theta"], "phi": tr["phi"]}}, r"^\S+moderate\.toml: trajectories\[\"x\"\] = <arrays>: `t\[17\]` = 0\.8 does not follow `t\[16\]` = 0\.8: times must increase strictly$"),
        ({"x": {"t": t, "theta": nan, "phi": tr["phi"]}}, r"`theta\[5\]` = NaN is not a finite number"),
        ({"x": {"t": t, "theta": tr["theta"][:-1], "phi": tr["phi"]}}, r"`theta` has 1200 values but `t` has 1201"),
        ({"x": {"t": t[:600], "theta": tr["theta"][:600], "phi": tr["phi"][:600]}}, r"the arrays end at t = 29\.95\d* s, before the run's end"),
        ({"x": {"t": t, "theta": tr["theta"], "phi": tr["phi"], "theta_dot": tr["theta_dot"]}}, r"one rate without the other"),
        ({"x": {"t": t, "theta": tr["theta"], "phi": tr["phi"], "speed": t}}, r"trajectories\[\"x\"\] = 'speed': is not a key of a trajectory; the keys are t, tau, theta"),
        ({"x": {"t": t, "theta": [str(v) for v in tr["theta"]], "phi": tr["phi"]}}, r"trajectories\[\"x\"\]\.theta = \['.*must be an array of real numbers, not of <U"),
        ({"x": {"t": t, "theta": tr["theta"] > 0, "phi": tr["phi"]}}, r"\.theta = .*not of bool"),
        ({"x": {"t": t, "theta": tr["theta"] + 0j, "phi": tr["phi"]}}, r"\.theta = .*not of complex128"),
        ({"x": {"t": t, "theta": tr["theta"], "phi": None}}, r"\.phi = None: must be an array of real numbers, not of object"),
        ({"x": {"t": t, "theta": np.stack([tr["theta"], tr["theta"]]), "phi": tr["phi"]}}, r"\.theta = .*must be one-dimensional"),
        ({"Mine": {"t": t, "theta": tr["theta"], "phi": tr["phi"]}, "mine": {"t": t, "theta": tr["theta"], "phi": tr["phi"]}}, r"trajectories\[\"mine\"\] = \"mine\": the solver `imported-Mine` is already imported: names that differ only in case"),
        ({"bad name": {"t": t, "theta": tr["theta"], "phi": tr["phi"]}}, r"a name must be 1 to"),
    ]
    for trajectories, message in cases:
        with pytest.raises(solidpend.InputError, match=message):
            solidpend.compare(MODERATE, trajectories)
    arguments = [
        (dict(jobs=0), r"^jobs 0: at least one worker is needed$"),
        (dict(jobs=-1), r"^jobs -1: at least one worker is needed$"),
        (dict(jobs=2**64), r"^jobs 18446744073709551616: at most \d+ workers"),
        (dict(jobs=True), r"^jobs = True: must be a whole number \(of worker threads\) or None$"),
        (dict(jobs=1.5), r"^jobs = 1\.5: must be a whole number"),
        (dict(convergence=True), r"^convergence = True: must be a whole number"),
        (dict(convergence=-1), r"moderate\.toml: convergence = -1: must be a whole number from 3 to 6"),
        (dict(convergence=2**70), r"moderate\.toml: convergence = 9223372036854775807: must be a whole number from 3 to 6"),
        (dict(solvers="rk4"), r"^solvers = 'rk4': a list of solver ids, such as \['rk4'\], not one str$"),
        (dict(solvers=[1]), r"^solvers: 1 is not a solver id \(a str\)$"),
    ]
    for kwargs, message in arguments:
        with pytest.raises(solidpend.InputError, match=message):
            solidpend.run(MODERATE, **kwargs)
    with pytest.raises(solidpend.InputError, match=r"unknown solver `nope`; known solvers are reference, rk4"):
        solidpend.run(MODERATE, solvers=["nope"])
    with pytest.raises(solidpend.InputError, match=r"trajectory\(\"nope\"\): no such output"):
        moderate.trajectory("nope")
    with pytest.raises(solidpend.InputError, match=r"<dict>: string\.length = None: a TOML value must be"):
        solidpend.explain({"string": {"length": None}})
    with pytest.raises(solidpend.InputError, match=r"<dict>: string\[1\] = 2\.0: a key must be a str"):
        solidpend.explain({"string": {1: 2.0}})


def test_a_scenario_as_text_or_dict_runs_as_its_file(moderate: solidpend.Run) -> None:
    as_dict = tomllib.loads(MODERATE.read_text())
    as_dict["name"] = "moderate"
    text = MODERATE.read_text().replace("[string]", 'name = "moderate"\n\n[string]', 1)
    for given in (as_dict, solidpend.Scenario.from_toml(text)):
        r = solidpend.run(given, solvers=["rk4"])
        assert r.name == "moderate"
        assert r.errors["max_abs"].tolist() == moderate.errors["max_abs"][:4].tolist()
    assert solidpend.explain(as_dict)["groups"] == solidpend.explain(MODERATE)["groups"]


def test_explain_equals_the_clis_json(cli: Path) -> None:
    done = run_cli(cli, "explain", str(MODERATE), "--format", "json")
    assert done.returncode == 0
    assert solidpend.explain(MODERATE) == json.loads(done.stdout)
    default = solidpend.explain()
    assert default["scenario"]["name"] == "paper-h200"


def test_a_failed_solver_is_reported_and_the_run_returns(cli: Path, tmp_path: Path) -> None:
    # sqrt(0.5 - t) stops being finite after t = 0.5 s.
    pole = MODERATE.read_text().replace(
        "[check]", '[solvers.formula.pole]\ntheta = "sqrt(0.5 - t)"\nphi = "0"\n\n[check]'
    )
    path = tmp_path / "moderate.toml"
    path.write_text(pole)
    r = solidpend.run(path, solvers=["rk4", "formula-pole"])
    assert [f["solver"] for f in r.failed] == ["formula-pole"]
    assert r.solvers == ["reference", "rk4"]
    done = run_cli(cli, "run", str(path), "--solvers", "rk4,formula-pole", "--out", str(tmp_path / "out"))
    assert done.returncode == 1
    on_disk = json.loads((tmp_path / "out" / "moderate" / "summary.json").read_text())
    assert r.summary["failed"] == on_disk["failed"] and on_disk["failed"]
    assert r.failed[0]["sentence"] in done.stdout + done.stderr


def long_scenario() -> solidpend.Scenario:
    """moderate, run for 10^5 s with the reference and rk4 only: minutes of work."""
    return solidpend.Scenario.from_toml(
        MODERATE.read_text()
        .split("[check]")[0]
        .replace("duration = 60.0", "duration = 100000.0")
        .replace('name = "moderate"', "")
    )


def test_ctrl_c_interrupts_a_long_run_within_a_second() -> None:
    main = threading.main_thread().ident
    assert main is not None
    sent: list[float] = []

    def interrupt() -> None:
        sent.append(time.monotonic())
        signal.pthread_kill(main, signal.SIGINT)

    for call in (
        lambda: solidpend.run(long_scenario(), solvers=["rk4"]),
        lambda: solidpend.sweep(ROOT / "sweeps" / "series-validity.toml", jobs=1),
        lambda: solidpend.compare(
            long_scenario(),
            {"flat": {"t": np.linspace(0.0, 1e5, 5), "theta": np.zeros(5), "phi": np.zeros(5)}},
            solvers=["rk4"],
        ),
    ):
        sent.clear()
        timer = threading.Timer(1.0, interrupt)
        # Before the timer starts: its 1 s wait may begin before `start()` returns.
        start = time.monotonic()
        timer.start()
        with pytest.raises(KeyboardInterrupt):
            call()
        caught = time.monotonic()
        timer.join()
        assert sent, "the work ended before the signal: make it longer"
        assert caught - sent[0] < 1.0, f"interrupted {caught - sent[0]:.3f} s after Ctrl-C"
        assert sent[0] - start >= 1.0
    # The next call runs: the interruption was cleared.
    assert solidpend.run(MODERATE, solvers=["rk4"]).solvers == ["reference", "rk4"]


def test_the_gil_is_released_while_solvers_run() -> None:
    ticks = 0
    stop = threading.Event()

    def count() -> None:
        nonlocal ticks
        while not stop.is_set():
            ticks += 1
            time.sleep(0.001)

    counter = threading.Thread(target=count)
    counter.start()
    start = time.monotonic()
    solidpend.run(MODERATE)
    took = time.monotonic() - start
    stop.set()
    counter.join()
    # Released, the counter ticks about once a millisecond (measured on moderate: 632 ticks in
    # 0.724 s and 610 in 0.692 s, 0.87 and 0.88 of one a millisecond); held for the run, it
    # would not tick at all until the run returned. 0.2 of one a millisecond leaves a loaded
    # 2-core machine 4x room and still fails a held GIL.
    assert took > 0.2 and ticks > 0.2 * took / 0.001, (ticks, took)


def test_sweep_equals_the_clis_points_csv(cli: Path, tmp_path: Path) -> None:
    sweep = ROOT / "sweeps" / "first-harmonic.toml"
    done = run_cli(cli, "sweep", str(sweep), "--out", str(tmp_path))
    assert done.returncode == 0, done.stderr
    with (tmp_path / "first-harmonic" / "points.csv").open(newline="") as f:
        rows = list(csv.DictReader(f))
    got = solidpend.sweep(sweep, jobs=2)
    assert list(got) == list(rows[0])
    assert all(len(v) == len(rows) == 90 for v in got.values())
    assert got["point"].dtype == np.int64 and got["solver"].dtype.kind == "U"
    for name, column in got.items():
        expected = [r[name] for r in rows]
        if column.dtype.kind == "U":
            assert column.tolist() == expected, name
        elif name == "point":
            assert column.tolist() == [int(v) for v in expected]
        else:
            want = np.array([float(v) if v else np.nan for v in expected])
            assert same_bits(column, want), name


def test_claims_equal_the_clis_claims_json(cli: Path, tmp_path: Path) -> None:
    file = ROOT / "claims" / "your-model.toml"
    done = run_cli(cli, "claims", str(file), "--out", str(tmp_path))
    assert done.returncode == 0, done.stderr
    ledger = json.loads((tmp_path / "claims-your-model" / "claims.json").read_text())
    assert solidpend.claims(file) == ledger


def test_the_example_script_runs(tmp_path: Path) -> None:
    done = subprocess.run(
        [sys.executable, "examples/python/paper_fig4.py", "--out", str(tmp_path)],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert done.returncode == 0, done.stdout + done.stderr
    figure = tmp_path / "paper-fig4-h200.png"
    assert figure.stat().st_size > 10_000
    assert figure.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_a_dict_that_contains_itself_is_refused_not_followed() -> None:
    d: dict = {}
    d["string"] = d
    with pytest.raises(solidpend.InputError, match=r"nested more than 64 tables or arrays deep"):
        solidpend.run(d)
    x: list = []
    x.append(x)
    with pytest.raises(solidpend.InputError, match=r"<dict>: description(\[0\])+ = \.\.\.: nested more than 64"):
        solidpend.explain({"description": x})
    deep: dict = {}
    for _ in range(20_000):
        deep = {"a": deep}
    with pytest.raises(solidpend.InputError, match=r"nested more than 64"):
        solidpend.explain(deep)


def test_errors_can_be_pickled_across_processes() -> None:
    import pickle

    with pytest.raises(solidpend.InputError) as caught:
        solidpend.run("missing.toml")
    e = caught.value
    back = pickle.loads(pickle.dumps(e))
    assert type(back) is solidpend.InputError and str(back) == str(e)
    assert type(e).__module__ == "solidpend"


def test_the_reference_failing_raises_solver_error(cli: Path, tmp_path: Path) -> None:
    # A rate of 1e9 rad/s: DOP853 runs away in its first interval; the CLI exits 1.
    text = MODERATE.read_text().split("[check]")[0].replace("\nphi = 0.05\n", "\nphi = 0.05\ntheta_dot = 1e9\n")
    path = tmp_path / "runaway.toml"
    path.write_text(text)
    with pytest.raises(solidpend.SolverError) as caught:
        solidpend.run(path, solvers=["rk4"])
    done = run_cli(cli, "run", str(path), "--solvers", "rk4", "--out", str(tmp_path / "out"))
    assert done.returncode == 1
    assert done.stderr.strip().splitlines()[-1] == f"error: {caught.value}"
    assert "solver `reference` failed at t = " in str(caught.value)


def test_write_refuses_the_folder_holding_the_scenario_after_a_chdir(
    cli: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    out = tmp_path / "a"
    assert run_cli(cli, "run", str(MODERATE), "--out", str(out)).returncode == 0
    mine = out / "moderate" / "moderate.toml"
    mine.write_text(MODERATE.read_text())
    before = sorted(p.name for p in (out / "moderate").iterdir())
    monkeypatch.chdir(out / "moderate")
    r = solidpend.run("moderate.toml", solvers=["rk4"])
    monkeypatch.chdir(tmp_path)  # the relative path names nothing here now
    with pytest.raises(solidpend.InputError, match=r"moderate\.toml"):
        r.write("a")
    assert mine.read_text() == MODERATE.read_text()
    assert sorted(p.name for p in (out / "moderate").iterdir()) == before


def test_a_path_with_an_equals_sign_is_read_as_a_file(tmp_path: Path) -> None:
    folder = tmp_path / "a=b"
    folder.mkdir()
    (folder / "s.toml").write_text(MODERATE.read_text())
    assert solidpend.explain(str(folder / "s.toml"))["scenario"]["name"] == "s"
