"""solidpend from Python: cross-validate the large-parameter solid pendulum model.

The functions mirror the command line's nouns, over the same Rust library:

- ``explain(scenario)``: the derived groups, modes and warnings, without running anything;
- ``run(scenario, solvers=None, convergence=None, jobs=None)``: run the solvers, a ``Run``;
- ``compare(scenario, trajectories)``: your own arrays beside the reference and every
  configured solver, as an imported trajectory is compared;
- ``sweep(file, jobs=None)``: a sweep's points.csv columns as numpy arrays;
- ``claims(file, jobs=None)``: a claims ledger's claims.json as a dict.

A scenario is a path (``os.PathLike``, or a ``str`` naming an existing file or holding no
newline and no ``=``), TOML text (any other ``str``), a dict of the TOML's tables, or ``None``
for the embedded default (the paper's rod at h = 200 m). Units are SI throughout: s, m, kg, rad, rad/s. Bad input raises
``InputError`` (a ``ValueError``) with the message the CLI prints; the reference failing
raises ``SolverError``; any other solver failing is reported in ``Run.failed``; an output
that cannot be written raises ``OutputError`` (an ``OSError``). Long work
releases the GIL and stops on Ctrl-C (``KeyboardInterrupt``) within a sample.
"""

from ._native import (
    InputError,
    OutputError,
    Run,
    SolverError,
    __version__,
    claims,
    compare,
    explain,
    library_version,
    run,
    sweep,
)

__all__ = [
    "InputError",
    "OutputError",
    "Run",
    "SolverError",
    "__version__",
    "claims",
    "compare",
    "explain",
    "library_version",
    "run",
    "sweep",
]
