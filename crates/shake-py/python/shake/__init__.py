"""shake: engine-shake analysis of a full-vehicle model.

A 6-DOF powertrain on rubber or hydraulic engine mounts, a 3-DOF body
(bounce, roll, pitch) and one unsprung mass per wheel on its suspension and
tire, driven by vertical road displacement under each wheel. Per frequency
``w = 2 pi f`` the model solves

    (K - w^2 M + j w C) X(w) = K_u + j w C_u,

so column ``j`` of ``X`` is the response to unit road displacement under
wheel ``j``. Units are SI; positions are in the vehicle coordinate system
(X rearward, Y right, Z up). The numerics are the Rust core ``shake-core``;
this package converts arguments and results, numpy in and numpy out.

Examples
--------
>>> import numpy as np
>>> import shake
>>> m = shake.Model.example("sedan-hem")
>>> r = m.frequency_response(np.linspace(4.0, 25.0, 2101))
>>> r.seat_track_acceleration.shape       # (n_freq, n_seat_tracks, n_inputs)
(2101, 1, 4)
>>> p = r.peak("accel:seat.driver", "LF", band=shake.DEFAULT_PEAK_BAND_HZ)
>>> print(f"{p.frequency_hz:.3f} Hz, {p.magnitude:.2f} (m/s^2)/m")
11.113 Hz, 461.14 (m/s^2)/m
>>> md = m.modes()                        # modes of the whole vehicle
>>> md.names[0], md.shapes.shape          # shapes: (n_dof, n_modes)
('body bounce 61%', (14, 14))

Errors
------
Invalid models raise :class:`ModelError`, singular systems
:class:`SolveError`, bad arguments ``ValueError`` or ``TypeError``. Both
``ModelError`` and ``SolveError`` derive from :class:`ShakeError`.
"""

from __future__ import annotations

import os as _os
from typing import Any as _Any
from typing import Optional as _Optional
from typing import Tuple as _Tuple

__all__ = [
    "COHERENCES",
    "DEFAULT_PEAK_BAND_HZ",
    "EXAMPLES",
    "FEASIBILITY_TOLERANCE",
    "WEIGHTINGS",
    "Comparison",
    "DesignError",
    "DesignWarning",
    "FrequencyResponse",
    "Model",
    "ModelError",
    "ModelWarning",
    "Modes",
    "OperatingPoint",
    "OperatingRate",
    "MountFit",
    "Optimum",
    "OrderResponse",
    "Peak",
    "PowertrainModes",
    "RideResponse",
    "Road",
    "ShakeError",
    "SolveError",
    "StaticResponse",
    "StaticWarning",
    "TransferPaths",
    "Study",
    "TimeHistory",
    "compare",
    "fit_hydraulic_mount",
    "full_factorial",
    "latin_hypercube",
    "read_design_table",
    "weighting",
    "__version__",
]


class ShakeError(Exception):
    """Base class of the errors that shake raises for models and solves.

    Bad arguments (a NaN frequency, an unknown response name) are not
    ``ShakeError`` but the built-in ``ValueError`` or ``TypeError``.
    """


class ModelError(ShakeError, ValueError):
    """An invalid model: unreadable text, an unknown or missing field, a
    non-physical value.

    The message names the field by its path in the model file and, when the
    model came from text, the line and column, e.g.
    ``mounts[0].hydraulic.track_area: must be > 0, got -1 (line 17, column 19)``.

    Attributes
    ----------
    path : str
        Field path, e.g. ``"mounts[0].hydraulic.track_area"``; empty when
        the error concerns the whole file (for example a YAML syntax error
        before any field).
    line, column : int or None
        1-based position in the model text; ``None`` for models made from a
        dict or when unknown.
    file : str or None
        The file the text was read from, for :meth:`Model.from_yaml`.
    """

    def __init__(
        self,
        message: str,
        path: str = "",
        line: _Optional[int] = None,
        column: _Optional[int] = None,
        file: _Optional[str] = None,
    ) -> None:
        super().__init__(message)
        self.path = path
        self.line = line
        self.column = column
        self.file = file

    def __reduce__(self) -> _Tuple[_Any, ...]:  # keep the attributes through pickling
        return (type(self), (str(self), self.path, self.line, self.column, self.file))


class SolveError(ShakeError, ArithmeticError):
    """The model could not be solved: the dynamic stiffness
    ``K - w^2 M + j w C`` is singular at a frequency (for example a model
    part with no stiffness path to ground at 0 Hz), or an eigenvalue
    iteration did not converge.

    Attributes
    ----------
    frequency_hz : float or None
        The first frequency of the grid at which the system is singular;
        ``None`` when the failure is not at a frequency.
    """

    def __init__(self, message: str, frequency_hz: _Optional[float] = None) -> None:
        super().__init__(message)
        self.frequency_hz = frequency_hz

    def __reduce__(self) -> _Tuple[_Any, ...]:
        return (type(self), (str(self), self.frequency_hz))


from . import _shake  # noqa: E402  (the exceptions above must exist first)
from ._api import (  # noqa: E402
    DEFAULT_PEAK_BAND_HZ,
    EXAMPLES,
    Comparison,
    FrequencyResponse,
    Model,
    ModelWarning,
    Modes,
    Peak,
    PowertrainModes,
    compare,
)
from ._fit import MountFit, fit_hydraulic_mount  # noqa: E402
from ._order import OrderResponse, TransferPaths  # noqa: E402
from ._static import OperatingPoint, OperatingRate, StaticResponse, StaticWarning  # noqa: E402
from ._ride import COHERENCES, WEIGHTINGS, RideResponse, Road, TimeHistory, weighting  # noqa: E402
from ._study import DesignError, DesignWarning, Study  # noqa: E402
from ._optimize import FEASIBILITY_TOLERANCE, Optimum  # noqa: E402
from ._doe import full_factorial, latin_hypercube, read_design_table  # noqa: E402

__version__: str = _shake.__version__

# The public objects live in shake._api; they present themselves (help,
# repr, pickle) under their public name.
for _obj in (
    Comparison,
    DesignError,
    DesignWarning,
    FrequencyResponse,
    Model,
    ModelWarning,
    Modes,
    MountFit,
    Optimum,
    OrderResponse,
    Peak,
    PowertrainModes,
    RideResponse,
    Road,
    TransferPaths,
    OperatingPoint,
    OperatingRate,
    StaticResponse,
    StaticWarning,
    Study,
    TimeHistory,
    compare,
    fit_hydraulic_mount,
    full_factorial,
    latin_hypercube,
    read_design_table,
    weighting,
):
    _obj.__module__ = __name__
del _obj

# rayon's thread pool does not survive fork(); a forked child of a process
# that used it sweeps serially instead of hanging (see src/lib.rs).
if hasattr(_os, "register_at_fork"):
    _os.register_at_fork(after_in_child=_shake._after_fork_in_child)
