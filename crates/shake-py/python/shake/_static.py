"""Static equilibrium of the mounting system (:meth:`shake.Model.static`):
where the powertrain sits under its weight and a torque about the crank
axis, and what each mount carries there. The core computes it; this module
converts arguments and results."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Dict, List, NamedTuple, Optional, Tuple

import numpy as np

from . import _shake
from ._api import _Wrapper, _real_number, _require_pandas, _require_xarray

if TYPE_CHECKING:  # pragma: no cover
    import pandas
    import xarray

__all__ = ["OperatingPoint", "OperatingRate", "StaticResponse", "StaticWarning", "STANDARD_GRAVITY"]

#: m/s^2, the acceleration of 1 g.
STANDARD_GRAVITY = 9.80665

_AXES = ("u", "v", "w")


class StaticWarning(UserWarning):
    """What a static load case does that an engineer must know: a mount
    past the stop of its static curve, or deflected beyond the curve's data
    (then carried on along its end slope). Issued by :meth:`Model.static`
    and :meth:`Model.at_operating_point`; the list is
    :attr:`StaticResponse.warnings`."""


class OperatingRate(NamedTuple):
    """One mount axis's rate at an operating point (N/m; m and N)."""

    mount: str
    axis: str
    deflection_m: float
    load_n: float
    static_rate_n_per_m: float
    dynamic_rate_n_per_m: float
    rate_before_n_per_m: float


class OperatingPoint(NamedTuple):
    """Where a model's mounts were linearised (:meth:`Model.at_operating_point`)."""

    case: str
    description: str
    warnings: Tuple[str, ...]
    rates: Tuple[OperatingRate, ...]


def _warn(messages: List[str]) -> None:
    import warnings

    for w in messages:
        warnings.warn(w, StaticWarning, stacklevel=4)


def _operating_point(inner: Any) -> Optional[OperatingPoint]:
    """The operating point of the Rust model ``inner``, if it has one."""
    p = inner.operating_point
    if p is None:
        return None
    case, description, warnings, rates = p
    return OperatingPoint(case, description, tuple(warnings), tuple(OperatingRate(*r) for r in rates))


def _at_operating_point(inner: Any, case: Any) -> Any:
    """The body of :meth:`shake.Model.at_operating_point` (documented there)."""
    if not isinstance(case, str):
        raise TypeError(f"case: expected a str (`gravity` or `drive:<name>`), got {type(case).__name__}")
    out = inner.at_operating_point(case)
    _warn(out.operating_point[2])
    return out


def _static(
    inner: Any, gravity: Any, torque: Any, load_cases: Any, acceleration: Any, full_vehicle: Any
) -> "StaticResponse":
    """The body of :meth:`shake.Model.static` (documented there)."""
    if not isinstance(gravity, (bool, np.bool_)):
        raise TypeError(f"gravity: expected True or False, got {type(gravity).__name__}")
    if not isinstance(full_vehicle, (bool, np.bool_)):
        raise TypeError(f"full_vehicle: expected True or False, got {type(full_vehicle).__name__}")
    torque = _real_number(torque, "torque", "a torque in N m")
    field: Optional[Tuple[float, float, float]] = None
    if acceleration is not None:
        try:
            ax, ay, az = acceleration
        except (TypeError, ValueError):
            raise TypeError(f"acceleration: expected (ax, ay, az) in m/s^2, got {acceleration!r}") from None
        field = tuple(_real_number(a, "acceleration", "a number in m/s^2") for a in (ax, ay, az))  # type: ignore[assignment]
    if load_cases is None:
        names: List[str] = []
    elif load_cases is True:
        names = list(inner.load_case_names)
    elif isinstance(load_cases, str) or not all(isinstance(n, str) for n in load_cases):
        raise TypeError("load_cases: expected None, True (all of the model's) or a list of names")
    else:
        names = list(load_cases)
    torques = [torque] if torque != 0.0 else []
    if field is None and not gravity and not torques and not names:
        raise ValueError("static: nothing to solve (gravity=False, no acceleration, torque or load case)")
    result = inner.static_response(bool(gravity), field, torques, names, bool(full_vehicle))
    _warn(result.warnings)
    return StaticResponse._wrap(result)


class StaticResponse(_Wrapper):
    """The static equilibrium of load cases. Made by :meth:`Model.static`.

    Axes are fixed and never squeezed: cases (:attr:`cases`), then mounts
    in model order (:attr:`mount_names`), then the mount's axes u, v, w.
    Deflection is the powertrain-side minus the body-side displacement of
    the mount point (m); load is the force the mount puts on the body (N):
    the sign rules of the mount responses of :meth:`Model.frequency_response`
    at 0 Hz. A hydraulic mount takes its static rate ``K*(0)``. Arrays are
    read-only views."""

    __slots__ = ()
    _inner: _shake.StaticResponse
    _not_constructible = "StaticResponse objects are made by Model.static()"
    _immutable = "a StaticResponse is immutable"

    @property
    def cases(self) -> List[str]:
        """The load cases' names, in order."""
        return self._inner.cases

    @property
    def mount_names(self) -> List[str]:
        """The mounts, in model order."""
        return self._inner.mount_names

    @property
    def full_vehicle(self) -> bool:
        """True for the whole vehicle on its tyres, False with the body held."""
        return self._inner.full_vehicle

    @property
    def residual(self) -> float:
        """Largest relative residual ``|f - F(q)| / |f|`` of the solves."""
        return self._inner.residual

    @property
    def newton_steps(self) -> int:
        """Most Newton steps one case took (0: every mount linear, one solve)."""
        return self._inner.newton_steps

    @property
    def warnings(self) -> List[str]:
        """Mounts past a stop or beyond their static curve's data, per case
        (each also issued as a :class:`StaticWarning`)."""
        return self._inner.warnings

    @property
    def displacement(self) -> np.ndarray:
        """``(n_cases, n_dof)`` float64: every DOF's displacement, m or rad
        (:attr:`Model.dof_names`; held DOFs 0)."""
        return self._inner.displacement

    @property
    def powertrain_displacement(self) -> np.ndarray:
        """``(n_cases, 6)`` float64: x, y, z (m) and rx, ry, rz (rad) of the
        powertrain at its centre of gravity, VCS."""
        return self._inner.powertrain_displacement

    @property
    def mount_deflection(self) -> np.ndarray:
        """``(n_cases, n_mounts, 3)`` float64, m: each mount's deflection
        along its u, v, w."""
        return self._inner.mount_deflection

    @property
    def mount_load(self) -> np.ndarray:
        """``(n_cases, n_mounts, 3)`` float64, N: each mount's force on the
        body along its u, v, w."""
        return self._inner.mount_load

    @property
    def mount_moment(self) -> np.ndarray:
        """``(n_cases, n_mounts, 3)`` float64, N m: each mount's moment on
        the body about VCS x, y, z (0 without rotational rates)."""
        return self._inner.mount_moment

    @property
    def mount_rate(self) -> np.ndarray:
        """``(n_cases, n_mounts, 3)`` float64, N/m: each axis's static
        tangent rate at the case's deflection (its static curve's slope,
        else its linear rate; ``K*(0)`` along a hydraulic mount's w)."""
        return self._inner.mount_rate

    @property
    def mount_clearance(self) -> np.ndarray:
        """``(n_cases, n_mounts, 3)`` float64, m: the distance to the nearer
        stop of the axis's static curve, negative past it; ``inf`` where the
        axis has no stops."""
        return self._inner.mount_clearance

    @property
    def resultant_force(self) -> np.ndarray:
        """``(n_cases, 3)`` float64, N: the mounts' and links' resultant
        force on the body, VCS."""
        return self._inner.resultant_force

    def to_xarray(self) -> "xarray.Dataset":
        """The equilibrium of every load case as labelled arrays.

        Returns
        -------
        xarray.Dataset
            Variables ``deflection`` (m), ``load`` (N), ``rate`` (N/m),
            ``clearance`` (m, NaN without stops) and ``moment`` (N m), dims
            ``(case, mount, axis)`` with ``axis`` u, v, w (``moment``: x, y,
            z of the VCS, the same index), and ``powertrain_displacement``
            ``(case, dof)`` (x, y, z in m, rx, ry, rz in rad) and
            ``resultant_force`` ``(case, direction)`` (N), each with its
            ``units``; never squeezed. Needs xarray.
        """
        xr = _require_xarray()
        dims = ("case", "mount", "axis")
        dataset: "xarray.Dataset" = xr.Dataset(
            {
                "deflection": (dims, np.array(self.mount_deflection), {"units": "m"}),
                "load": (dims, np.array(self.mount_load), {"units": "N"}),
                "rate": (dims, np.array(self.mount_rate), {"units": "N/m"}),
                "clearance": (dims, np.array(self.mount_clearance), {"units": "m"}),
                "moment": (dims, np.array(self.mount_moment), {"units": "N m"}),
                "powertrain_displacement": (("case", "dof"), np.array(self.powertrain_displacement),
                                            {"units": "m (x, y, z), rad (rx, ry, rz)"}),
                "resultant_force": (("case", "direction"), np.array(self.resultant_force), {"units": "N"}),
            },
            coords={
                "case": list(self.cases),
                "mount": list(self.mount_names),
                "axis": ["u", "v", "w"],
                "dof": ["x", "y", "z", "rx", "ry", "rz"],
                "direction": ["x", "y", "z"],
            },
        )
        return dataset

    def to_pandas(self) -> "pandas.DataFrame":
        """The result as a table.

        Returns
        -------
        pandas.DataFrame
            One row per case and mount (cases outermost): ``case``,
            ``mount``, then ``deflection_u_m`` .. ``deflection_w_m`` (m),
            ``load_u_n`` .. ``load_w_n`` (N), ``rate_u_n_per_m`` ..
            ``rate_w_n_per_m`` (N/m) and ``clearance_u_m`` ..
            ``clearance_w_m`` (m, ``inf`` without stops).
        """
        pd = _require_pandas()
        n_c, n_m = len(self.cases), len(self.mount_names)
        columns: Dict[str, Any] = {
            "case": np.repeat(np.array(self.cases, dtype=object), n_m),
            "mount": np.tile(np.array(self.mount_names, dtype=object), n_c),
        }
        for i, a in enumerate(_AXES):
            columns[f"deflection_{a}_m"] = self.mount_deflection[:, :, i].reshape(-1).copy()
        for i, a in enumerate(_AXES):
            columns[f"load_{a}_n"] = self.mount_load[:, :, i].reshape(-1).copy()
        for i, a in enumerate(_AXES):
            columns[f"rate_{a}_n_per_m"] = self.mount_rate[:, :, i].reshape(-1).copy()
        for i, a in enumerate(_AXES):
            columns[f"clearance_{a}_m"] = self.mount_clearance[:, :, i].reshape(-1).copy()
        return pd.DataFrame(columns)

    def __len__(self) -> int:
        return len(self.cases)

    def __repr__(self) -> str:
        support = "full vehicle" if self.full_vehicle else "body held"
        return f"<shake.StaticResponse {len(self)} case(s), {len(self.mount_names)} mounts, {support}>"
