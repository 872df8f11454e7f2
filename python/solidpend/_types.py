"""The dicts the functions take and return, as ``TypedDict`` classes that exist at run time
too: ``from solidpend import Trajectory, ImportedArrays`` works in a notebook as in a type
checker. Units: s, m, kg, rad, rad/s, N, J."""

from __future__ import annotations

from typing import Any, List, TypedDict

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]

__all__ = ["ErrorTable", "Failure", "FloatArray", "ImportedArrays", "Trajectory"]


class Failure(TypedDict):
    """A solver that failed (``Run.failed``); the run still returns. ``Run.trajectory(solver)``
    gives its samples before the failure."""

    solver: str
    #: The sample time at which it failed, s.
    t_s: float
    message: str
    #: One sentence, as the report states it: ``<solver> failed at t = <t_s> s: <message>``.
    sentence: str


class _State(TypedDict):
    t: FloatArray  # s
    theta: FloatArray  # rad
    phi: FloatArray  # rad
    theta_dot: FloatArray  # rad/s
    phi_dot: FloatArray  # rad/s


class Trajectory(_State, total=False):
    """One output's samples on the scenario's grid (``Run.trajectory``): read-only views, no
    copy. The state always; the diagnostics its solver provides. It passes back to
    ``compare`` as it is (the diagnostics are ignored there)."""

    tension: FloatArray  # N (the engine's joint force; the exact model's for the ODE solvers)
    energy_residual: FloatArray  # J, E(t) - E(0) - W(t)
    drift: FloatArray  # m, the engine's string-length error
    slack: npt.NDArray[np.bool_]  # whether the engine's rope carried no force


class _Angles(TypedDict):
    theta: npt.ArrayLike  # rad, or deg with "angles": "deg"
    phi: npt.ArrayLike


class ImportedArrays(_Angles, total=False):
    """A trajectory of your own for ``compare``: ``t`` (s) or ``tau`` (= w t, rad), ``theta``,
    ``phi`` (rad or deg), optionally both ``theta_dot``, ``phi_dot`` (per s, or per unit tau);
    ``angles``: ``"rad"`` (default) or ``"deg"``. A ``Trajectory``'s diagnostics are accepted
    and ignored, as an imported CSV file's other columns are."""

    t: npt.ArrayLike
    tau: npt.ArrayLike
    theta_dot: npt.ArrayLike
    phi_dot: npt.ArrayLike
    angles: str
    tension: Any
    energy_residual: Any
    drift: Any
    slack: Any


class ErrorTable(TypedDict):
    """One row per compared solver and quantity (theta, phi, theta_dot, phi_dot)."""

    solver: List[str]
    quantity: List[str]
    max_abs: FloatArray  # rad or rad/s
    rms: FloatArray  # rad or rad/s
    relative: FloatArray  # max-abs over the reference's amplitude of the quantity
