"""What a new user met in a notebook (issue #29, "The Python package"), each pinned: every `str`
is a path and TOML text has its own door, `Scenario.from_toml`; the int arguments take what
`operator.index` takes (numpy's ints); a `Run`'s own trajectory passes back to `compare`, its
diagnostics ignored as the CSV door ignores those columns; the typed dicts import from
`solidpend`; a failed solver's samples before the failure are kept; and no message echoes a
whole scenario given as bytes or as a long value."""

from __future__ import annotations

import json
import operator
import tomllib
import typing
from pathlib import Path

import numpy as np
import pytest

import solidpend
from conftest import MODERATE, run_cli, same_bits

#: The longest refusal of a value a message may quote: `scenario::EXCERPT_CHARS` (80) of it,
#: escaped, plus the words around it (the longest, the bytes' refusal, is about 200).
MESSAGE_CHARS = 400


def errors(summary: dict) -> dict:
    return {x["id"]: x.get("error_vs_reference") for x in summary["solvers"]}


# A str is a path; TOML text goes through Scenario.from_toml.


def test_a_missing_path_with_an_equals_sign_is_a_missing_file() -> None:
    with pytest.raises(solidpend.InputError) as caught:
        solidpend.explain("run=1/moderat.toml")
    message = str(caught.value)
    assert message.startswith("run=1/moderat.toml: cannot read it: No such file or directory"), message
    assert "solidpend.Scenario.from_toml(text)" in message


def test_toml_text_as_a_str_is_refused_as_a_path_without_echoing_it() -> None:
    text = MODERATE.read_text()
    for call in (solidpend.explain, solidpend.run, lambda s: solidpend.compare(s, {})):
        with pytest.raises(solidpend.InputError) as caught:
            call(text)
        message = str(caught.value)
        assert "solidpend.Scenario.from_toml(text)" in message, message
        # The text's first 80 characters, its newlines escaped, then `...`.
        assert message.startswith(text[:40].replace("\n", "\\n")), message
        assert "\n" not in message and len(message) < MESSAGE_CHARS, message


def test_from_toml_is_the_door_for_text_in_every_function(moderate: solidpend.Run) -> None:
    text = MODERATE.read_text()
    sc = solidpend.Scenario.from_toml(text.replace("[string]", 'name = "moderate"\n\n[string]', 1))
    assert isinstance(sc, solidpend.Scenario)
    assert (sc.name, sc.source) == ("moderate", "<string>")
    assert solidpend.explain(sc) == solidpend.explain(MODERATE)
    r = solidpend.run(sc, solvers=["rk4"])
    assert r.name == "moderate" and errors(r.summary)["rk4"] == errors(moderate.summary)["rk4"]
    tr = moderate.trajectory("rk4")
    c = solidpend.compare(sc, {"mine": {k: tr[k] for k in ("t", "theta", "phi")}}, solvers=["rk4"])
    assert c.solvers == ["reference", "rk4", "imported-mine"]
    # Without a name it is `scenario`, as before; its messages name it `<string>`.
    assert solidpend.Scenario.from_toml(text).name == "scenario"
    with pytest.raises(solidpend.InputError, match=r"^<string>: line 7, column \d+: "):
        solidpend.Scenario.from_toml(text.replace("length = 1.0", "length = = 1.0"))
    # A Scenario made from a path, a dict or None is the same scenario as the source itself.
    assert solidpend.Scenario(MODERATE).name == "moderate"
    assert solidpend.Scenario(str(MODERATE)).source == str(MODERATE)
    assert solidpend.Scenario().name == "paper-h200"
    as_dict = {**tomllib.loads(text), "name": "d"}
    assert solidpend.explain(solidpend.Scenario(as_dict))["scenario"]["name"] == "d"
    assert solidpend.Scenario(sc).name == "moderate"


def test_a_scenario_made_from_a_file_protects_it_after_a_chdir(
    cli: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    out = tmp_path / "a"
    assert run_cli(cli, "run", str(MODERATE), "--out", str(out)).returncode == 0
    mine = out / "moderate" / "moderate.toml"
    mine.write_text(MODERATE.read_text())
    monkeypatch.chdir(out / "moderate")
    sc = solidpend.Scenario("moderate.toml")
    monkeypatch.chdir(tmp_path)  # run after the chdir: the file is the one made absolute
    r = solidpend.run(sc, solvers=["rk4"])
    with pytest.raises(solidpend.InputError, match=r"moderate\.toml"):
        r.write("a")
    assert mine.read_text() == MODERATE.read_text()


# Int arguments: what operator.index accepts.


def test_jobs_and_convergence_take_numpy_ints(moderate: solidpend.Run, tmp_path: Path) -> None:
    for n in (np.int64(2), np.int32(1), np.uint8(1), np.array(2)):
        assert operator.index(n) >= 1
        r = solidpend.run(MODERATE, solvers=["rk4"], jobs=n, convergence=np.int16(1))
        assert errors(r.summary)["rk4"] == errors(moderate.summary)["rk4"]
    # Checked as a plain int is: refused with the library's message, naming the number.
    with pytest.raises(solidpend.InputError, match=r"^jobs 0: at least one worker is needed$"):
        solidpend.sweep(tmp_path / "missing.toml", jobs=np.int64(0))
    with pytest.raises(solidpend.InputError, match=r"moderate\.toml: convergence = 9: must be"):
        solidpend.run(MODERATE, convergence=np.int64(9))
    # A bool is not a count, numpy's either.
    for b in (True, np.bool_(True)):
        with pytest.raises(solidpend.InputError, match=r"^jobs = (np\.)?True_?: must be a whole number"):
            solidpend.run(MODERATE, jobs=b)


# A Run's own trajectory passes back to compare.


def test_a_runs_trajectory_passes_back_to_compare_as_its_csv_does(
    moderate: solidpend.Run, moderate_cli: Path, cli: Path, tmp_path: Path
) -> None:
    rope = moderate.trajectory("rapier-rope")
    assert {"tension", "energy_residual", "drift", "slack"} <= set(rope)
    c = solidpend.compare(MODERATE, {"rope": rope, "rk4": moderate.trajectory("rk4")}, solvers=["rk4"])
    mine = errors(c.summary)
    assert mine["imported-rope"] == errors(moderate.summary)["rapier-rope"]
    assert mine["imported-rk4"] == errors(moderate.summary)["rk4"]
    # The CSV door: the CLI's own rapier-rope.csv, with the same diagnostic columns, imported.
    text = MODERATE.read_text().replace(
        "[check]", f'[solvers.imported.rope]\ncsv = "{moderate_cli / "rapier-rope.csv"}"\n\n[check]'
    )
    scenario = tmp_path / "moderate.toml"
    scenario.write_text(text)
    out = tmp_path / "out"
    done = run_cli(cli, "run", str(scenario), "--solvers", "rk4,imported-rope", "--out", str(out))
    assert done.returncode == 0, done.stderr
    from_file = json.loads((out / "moderate" / "summary.json").read_text())
    assert errors(from_file)["imported-rope"] == mine["imported-rope"]
    # Only the diagnostics are ignored: a key that is neither is refused, as before.
    with pytest.raises(solidpend.InputError, match=r"'speed': is not a key of a trajectory"):
        solidpend.compare(MODERATE, {"x": {**rope, "speed": rope["t"]}})


# The typed dicts at run time.


def test_the_typed_dicts_import_from_solidpend() -> None:
    from solidpend import ErrorTable, Failure, ImportedArrays, Scenario, Trajectory

    assert Scenario is solidpend.Scenario
    for cls in (Trajectory, ImportedArrays, ErrorTable, Failure):
        assert typing.is_typeddict(cls), cls
        assert cls.__name__ in solidpend.__all__
    assert Trajectory.__required_keys__ == {"t", "theta", "phi", "theta_dot", "phi_dot"}
    assert Trajectory.__optional_keys__ == {"tension", "energy_residual", "drift", "slack"}
    assert ImportedArrays.__required_keys__ == {"theta", "phi"}
    assert {"t", "tau", "theta_dot", "phi_dot", "angles"} <= ImportedArrays.__optional_keys__
    assert set(Failure.__required_keys__) == {"solver", "t_s", "message", "sentence"}


# A failed solver's samples before the failure.


def test_a_failed_solvers_samples_before_the_failure(
    cli: Path, moderate: solidpend.Run, tmp_path: Path
) -> None:
    # theta = sqrt(1 - t): its rate -1/(2 sqrt(1 - t)) is -inf at t = 1 s, a grid time.
    pole = MODERATE.read_text().replace(
        "[check]", '[solvers.formula.pole]\ntheta = "sqrt(1 - t)"\nphi = "0"\n\n[check]'
    )
    path = tmp_path / "moderate.toml"
    path.write_text(pole)
    r = solidpend.run(path, solvers=["rk4", "formula-pole"])
    assert [(f["solver"], f["t_s"]) for f in r.failed] == [("formula-pole", 1.0)]
    with pytest.warns(RuntimeWarning, match=r"^formula-pole failed at t = 1 s: theta_dot = -inf is not finite; "):
        tr = r.trajectory("formula-pole")
    grid = moderate.trajectory("reference")["t"]
    before = grid[grid < 1.0]
    assert len(before) == 20 and same_bits(tr["t"], before)
    # 1 - t and sqrt are correctly rounded in IEEE arithmetic, so numpy's value is the same bits.
    assert same_bits(tr["theta"], np.sqrt(1.0 - before))
    assert same_bits(tr["phi"], np.zeros(20))
    assert all(not a.flags.writeable for a in tr.values())
    # The complete outputs are the report's CSV files: the CLI writes none for a failed solver,
    # and neither does write.
    assert r.trajectories == ["reference", "rk4"]
    done = run_cli(cli, "run", str(path), "--solvers", "rk4,formula-pole", "--out", str(tmp_path / "cli"))
    assert done.returncode == 1
    cli_files = sorted(p.name for p in (tmp_path / "cli" / "moderate").iterdir())
    assert "formula-pole.csv" not in cli_files
    written = Path(r.write(tmp_path / "py"))
    assert sorted(p.name for p in written.iterdir()) == cli_files


# No message echoes a whole input.


def test_a_bytes_scenario_is_refused_with_a_clipped_excerpt() -> None:
    data = MODERATE.read_bytes()
    for call in (
        lambda: solidpend.run(data),
        lambda: solidpend.explain(bytearray(data)),
        lambda: solidpend.Scenario.from_toml(data),  # type: ignore[arg-type]
    ):
        with pytest.raises(solidpend.InputError) as caught:
            call()
        message = str(caught.value)
        assert "# A moderate, non-resonant case" in message, message
        assert "\n" not in message and len(message) < MESSAGE_CHARS, message
        assert "decode()" in message, message
    long = "x" * 100_000
    for kwargs in (dict(solvers=long), dict(jobs=long), dict(convergence=[long])):
        with pytest.raises(solidpend.InputError) as caught:
            solidpend.run(MODERATE, **kwargs)
        assert len(str(caught.value)) < MESSAGE_CHARS, (kwargs.keys(), len(str(caught.value)))
