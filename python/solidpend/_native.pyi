"""Type stubs of ``solidpend._native``, the Rust extension (python/src/). Units: s, m, kg, rad,
rad/s, N, J. Every function refuses bad input with ``InputError`` before any work.

The ``TypedDict`` classes here (``Trajectory``, ``ErrorTable``, ``Failure``,
``ImportedArrays``) describe the dicts the functions take and return; they exist for type
checkers only, so import them under ``if typing.TYPE_CHECKING:``."""

import os
from typing import Any, Optional, TypedDict, Union

import numpy as np
import numpy.typing as npt

__version__: str
#: ``solidpend <version> (commit <hash>)``: the build, as run.json and sweep.json record it.
library_version: str

#: A scenario: a path (``os.PathLike``, or a ``str`` naming an existing file or holding no
#: newline and no ``=``), TOML text (any other ``str``), a dict of the TOML's tables, or
#: ``None`` for the embedded default (paper-h200).
Scenario = Union[str, "os.PathLike[str]", dict[str, Any], None]
#: Solver ids: a list or tuple of str (one str is refused).
Solvers = Union[list[str], tuple[str, ...], None]
Path = Union[str, "os.PathLike[str]"]

FloatArray = npt.NDArray[np.float64]

class InputError(ValueError):
    """Input refused before any work, with the message the CLI prints (file, key, value, rule)."""

class OutputError(OSError):
    """An output that could not be written; the previous report folder is left as it was."""

class SolverError(RuntimeError):
    """The reference failed, so nothing could be compared; other failures are in ``Run.failed``."""

class Failure(TypedDict):
    solver: str
    #: The sample time at which it failed, s.
    t_s: float
    message: str
    #: One sentence, as the report states it.
    sentence: str

class Trajectory(TypedDict, total=False):
    """One output's samples on the scenario's grid; read-only views, no copy."""

    t: FloatArray  # s
    theta: FloatArray  # rad
    phi: FloatArray  # rad
    theta_dot: FloatArray  # rad/s
    phi_dot: FloatArray  # rad/s
    tension: FloatArray  # N (the engine's joint force; the exact model's for the ODE solvers)
    energy_residual: FloatArray  # J, E(t) - E(0) - W(t)
    drift: FloatArray  # m, the engine's string-length error
    slack: npt.NDArray[np.bool_]  # whether the engine's rope carried no force

class ErrorTable(TypedDict):
    """One row per compared solver and quantity (theta, phi, theta_dot, phi_dot)."""

    solver: list[str]
    quantity: list[str]
    max_abs: FloatArray  # rad or rad/s
    rms: FloatArray  # rad or rad/s
    relative: FloatArray  # max-abs over the reference's amplitude of the quantity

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
        """The solvers that failed (the run still returns; ``run`` in the CLI exits 1)."""
    @property
    def warnings(self) -> list[str]:
        """The model's and the trajectories' warnings, as the CLI prints them."""
    @property
    def errors(self) -> ErrorTable:
        """Every compared solver's error against the reference (summary.json's values)."""
    @property
    def trajectories(self) -> list[str]:
        """The names ``trajectory`` takes: the solvers, then ``<id>.extrapolated``."""
    def trajectory(self, id: str) -> Trajectory:
        """Output ``id``'s samples: 1-D float64 arrays (``slack`` bool), read-only, no copy."""
    def write(self, out: Optional[Path] = None) -> str:
        """Writes the CLI's report folder ``<out>/<name>`` (``out`` None: ``reports``); returns
        its path. Refuses (``InputError``, nothing written) a folder solidpend did not make, a
        link, or one holding the scenario file."""

class ImportedArrays(TypedDict, total=False):
    """A trajectory of your own: ``t`` (s) or ``tau`` (= w t, rad), ``theta``, ``phi`` (rad or
    deg), optionally both ``theta_dot``, ``phi_dot`` (per s, or per unit tau); ``angles``:
    ``"rad"`` (default) or ``"deg"``."""

    t: npt.ArrayLike
    tau: npt.ArrayLike
    theta: npt.ArrayLike
    phi: npt.ArrayLike
    theta_dot: npt.ArrayLike
    phi_dot: npt.ArrayLike
    angles: str

def explain(scenario: Scenario = None) -> dict[str, Any]:
    """The scenario as validated, its groups, modes and warnings (``explain --format json``)."""

def run(
    scenario: Scenario = None,
    solvers: Solvers = None,
    convergence: Optional[int] = None,
    jobs: Optional[int] = None,
) -> Run:
    """Runs the scenario's solvers (``solidpend run``): ``solvers`` selects ids (``reference``
    always runs), ``convergence`` N in 3..6 adds dt-halving studies (1 turns the scenario's
    off), ``jobs`` is the worker threads (default: the cores). Releases the GIL; Ctrl-C raises
    ``KeyboardInterrupt`` within a sample."""

def compare(
    scenario: Scenario,
    trajectories: dict[str, ImportedArrays],
    solvers: Solvers = None,
    convergence: Optional[int] = None,
    jobs: Optional[int] = None,
) -> Run:
    """Each trajectory run as the solver ``imported-<name>``, exactly as
    ``[solvers.imported.<name>]`` compares a CSV file, beside the reference and the scenario's
    solvers (or ``solvers``)."""

def sweep(sweep: Path, jobs: Optional[int] = None) -> dict[str, np.ndarray]:
    """Every point of a sweep file, as points.csv's columns: ``point`` int64, ``solver``,
    ``status``, ``message`` str arrays, every other column float64 (NaN where not measured)."""

def claims(file: Path, jobs: Optional[int] = None) -> dict[str, Any]:
    """A claims file's claims judged in each of its worlds: claims.json's content."""
