"""solidpend from Python: cross-validate the large-parameter solid pendulum model.

The functions mirror the command line's nouns, over the same Rust library:

- ``explain(scenario)``: the derived groups, modes and warnings, without running anything;
- ``run(scenario, solvers=None, convergence=None, jobs=None)``: run the solvers, a ``Run``;
- ``compare(scenario, trajectories)``: your own arrays beside the reference and every
  configured solver, as an imported trajectory is compared (a ``Run.trajectory`` passes
  back as it is);
- ``sweep(file, jobs=None)``: a sweep's points.csv columns as numpy arrays;
- ``claims(file, jobs=None)``: a claims ledger's claims.json as a dict.

A scenario is a path (every ``str``, and any ``os.PathLike``), a dict of the TOML's tables,
a ``Scenario`` (TOML text: ``Scenario.from_toml(text)``), or ``None`` for the embedded default
(the paper's rod at h = 200 m). ``jobs`` and ``convergence`` take any int ``operator.index``
takes (numpy's too), not a bool. Units are SI throughout: s, m, kg, rad, rad/s. Bad input
raises ``InputError`` (a ``ValueError``) with the message the CLI prints; the reference
failing raises ``SolverError``; any other solver failing is reported in ``Run.failed`` (its
samples before the failure in ``Run.trajectory``, with a ``RuntimeWarning``); an output that
cannot be written raises ``OutputError`` (an ``OSError``). Long work releases the GIL and
stops on Ctrl-C (``KeyboardInterrupt``) within a sample. ``Trajectory``, ``ImportedArrays``,
``ErrorTable`` and ``Failure`` are the ``TypedDict`` shapes of the dicts in and out.
"""

from ._native import (
    InputError,
    OutputError,
    Run,
    Scenario,
    SolverError,
    __version__,
    claims,
    compare,
    explain,
    library_version,
    run,
    sweep,
)
from ._types import ErrorTable, Failure, ImportedArrays, Trajectory

__all__ = [
    "ErrorTable",
    "Failure",
    "ImportedArrays",
    "InputError",
    "OutputError",
    "Run",
    "Scenario",
    "SolverError",
    "Trajectory",
    "__version__",
    "claims",
    "compare",
    "explain",
    "library_version",
    "run",
    "sweep",
]
