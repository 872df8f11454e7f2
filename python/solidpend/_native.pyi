"""Type stubs of ``solidpend._native``, the Rust extension (python/src/). Units: s, m, kg, rad,
rad/s, N, J. Every function refuses bad input with ``InputError`` before any work.

The ``TypedDict`` classes (``Trajectory``, ``ImportedArrays``, ``ErrorTable``, ``Failure``)
describe the dicts the functions take and return; they are defined in ``solidpend._types``,
at run time too, and exported by ``solidpend``."""

import os
from typing import Any, Optional, SupportsIndex, Union

import numpy as np

from ._types import ErrorTable, Failure, ImportedArrays, Trajectory

__version__: str
#: ``solidpend <version> (commit <hash>)``: the build, as run.json and sweep.json record it.
library_version: str

#: A scenario's source: a path (every ``str``, and any ``os.PathLike``), a dict of the TOML's
#: tables, a ``Scenario`` (TOML text: ``Scenario.from_toml(text)``), or ``None`` for the
#: embedded default (paper-h200).
ScenarioLike = Union[str, "os.PathLike[str]", dict[str, Any], "Scenario", None]
#: Solver ids: a list or tuple of str (one str is refused).
Solvers = Union[list[str], tuple[str, ...], None]
Path = Union[str, "os.PathLike[str]"]
#: An int argument: anything ``operator.index`` takes (an int, a numpy integer), not a bool.
Index = SupportsIndex

class InputError(ValueError):
    """Input refused before any work, with the message the CLI prints (file, key, value, rule)."""

class OutputError(OSError):
    """An output that could not be written; the previous report folder is left as it was."""

class SolverError(RuntimeError):
    """The reference failed, so nothing could be compared; other failures are in ``Run.failed``."""

class Scenario:
    """A scenario read and validated once (its imported files read then), to pass to
    ``explain``, ``run`` or ``compare``. ``Scenario(source)`` takes any ``ScenarioLike``."""

    def __init__(self, source: ScenarioLike = None) -> None: ...
    @staticmethod
    def from_toml(text: str) -> Scenario:
        """The scenario in TOML text (named ``<string>`` in messages; without a ``name`` key it
        is named ``scenario``): the one door for text, since every ``str`` is a path."""
    @property
    def name(self) -> str:
        """The scenario's name; ``Run.write`` makes ``<out>/<name>``."""
    @property
    def source(self) -> str:
        """Where it came from: the path as given, ``<string>``, ``<dict>`` or the default's label."""

class Run:
    """A finished run of one scenario, held in memory (nothing is written until ``write``)."""

    @property
    def name(self) -> str:
        """The scenario's name; ``write`` makes ``<out>/<name>``."""
    @property
    def summary(self) -> dict[str, Any]:
        """summary.json's content (a new dict at each call)."""
    @property
    def solvers(self) -> list[str]:
        """The ids of the solvers that ran, ``reference`` first, in the report's order."""
    @property
    def failed(self) -> list[Failure]:
        """The solvers that failed (the run still returns; ``run`` in the CLI exits 1);
        ``trajectory(solver)`` gives each one's samples before its failure."""
    @property
    def warnings(self) -> list[str]:
        """The model's and the trajectories' warnings, as the CLI prints them."""
    @property
    def errors(self) -> ErrorTable:
        """Every compared solver's error against the reference (summary.json's values)."""
    @property
    def trajectories(self) -> list[str]:
        """The complete outputs, the report's CSV files: the solvers that ran, then
        ``<id>.extrapolated``."""
    def trajectory(self, id: str) -> Trajectory:
        """Output ``id``'s samples: 1-D float64 arrays (``slack`` bool), read-only, no copy. A
        failed solver's id gives its samples before the failure, with a ``RuntimeWarning``."""
    def write(self, out: Optional[Path] = None) -> str:
        """Writes the CLI's report folder ``<out>/<name>`` (``out`` None: ``reports``); returns
        its path. Refuses (``InputError``, nothing written) a folder solidpend did not make, a
        link, or one holding the scenario file."""

def explain(scenario: ScenarioLike = None) -> dict[str, Any]:
    """The scenario as validated, its groups, modes and warnings (``explain --format json``)."""

def run(
    scenario: ScenarioLike = None,
    solvers: Solvers = None,
    convergence: Optional[Index] = None,
    jobs: Optional[Index] = None,
) -> Run:
    """Runs the scenario's solvers (``solidpend run``): ``solvers`` selects ids (``reference``
    always runs), ``convergence`` N in 3..6 adds dt-halving studies (1 turns the scenario's
    off), ``jobs`` is the worker threads (default: the cores). Releases the GIL; Ctrl-C raises
    ``KeyboardInterrupt`` within a sample."""

def compare(
    scenario: ScenarioLike,
    trajectories: dict[str, Union[ImportedArrays, Trajectory]],
    solvers: Solvers = None,
    convergence: Optional[Index] = None,
    jobs: Optional[Index] = None,
) -> Run:
    """Each trajectory run as the solver ``imported-<name>``, exactly as
    ``[solvers.imported.<name>]`` compares a CSV file, beside the reference and the scenario's
    solvers (or ``solvers``)."""

def sweep(sweep: Path, jobs: Optional[Index] = None) -> dict[str, np.ndarray]:
    """Every point of a sweep file, as points.csv's columns: ``point`` int64, ``solver``,
    ``status``, ``message`` str arrays, every other column float64 (NaN where not measured)."""

def claims(file: Path, jobs: Optional[Index] = None) -> dict[str, Any]:
    """A claims file's claims judged in each of its worlds: claims.json's content."""
