"""Identifying a hydraulic engine mount from measured dynamic stiffness.

The lumped hydraulic mount's axial dynamic stiffness (body held fixed) is

    K*(w) = k_w + j w c_w + k1 - k1^2 / (k1 + k2 - w^2 m_i/a^2 + j w b_i/a^2),

which measured ``K*(f)`` determines through five quantities only: static
stiffness ``K_0``, fluid stiffness step ``Delta``, rubber damping ``c_w``,
fluid resonance ``f_n`` and its damping ratio ``zeta``. The six groups follow
for a chosen chamber ratio ``C_1/C_2 = k2/k1``, the model-file fields for
chosen piston and track areas; neither changes the fitted ``K*``. Formulas:
docs/fit-mount.md. The numerics are the Rust core's (``shake_core::fit``).
"""

from __future__ import annotations

import warnings
from typing import TYPE_CHECKING, Any, Dict, List, Tuple

import numpy as np

from . import _shake
from ._api import _frequencies, _real_number, _require_pandas, _require_xarray, _Wrapper

if TYPE_CHECKING:
    import pandas
    import xarray

__all__ = ["MountFit", "fit_hydraulic_mount"]

_DEFAULT_CHAMBER_RATIO, _DEFAULT_PISTON_AREA, _DEFAULT_TRACK_AREA = _shake.fit_defaults()


class MountFit(_Wrapper):
    """A lumped hydraulic mount fitted to measured dynamic stiffness.

    Made by :func:`fit_hydraulic_mount`. Values are SI; uncertainties are
    standard uncertainties from the Jacobian at the optimum
    (``cov = s^2 (J^T J)^-1``), ``inf`` where the data do not determine a
    value. The groups' uncertainties hold at the fixed chamber ratio.
    """

    __slots__ = ()
    _inner: _shake.MountFit
    _not_constructible = "MountFit is made by shake.fit_hydraulic_mount()"
    _immutable = "MountFit is immutable"

    @property
    def identified(self) -> Dict[str, float]:
        """What ``K*`` determines: ``static_stiffness`` (N/m),
        ``fluid_stiffness`` (N/m), ``c_w`` (N s/m), ``fluid_frequency_hz``
        (Hz), ``fluid_damping_ratio`` (1)."""
        return dict(zip(self._inner.identified_names, self._inner.identified))

    @property
    def identified_uncertainty(self) -> Dict[str, float]:
        """Standard uncertainty of each of :attr:`identified`, same units."""
        return dict(zip(self._inner.identified_names, self._inner.identified_uncertainty))

    @property
    def groups(self) -> Dict[str, float]:
        """The six groups at :attr:`chamber_ratio`: ``k_w`` (N/m), ``c_w``
        (N s/m), ``k1`` (N/m), ``k2`` (N/m), ``m_i/a^2`` (kg), ``b_i/a^2``
        (N s/m)."""
        return dict(zip(self._inner.group_names, self._inner.groups))

    @property
    def uncertainty(self) -> Dict[str, float]:
        """Standard uncertainty of each of :attr:`groups`, same units."""
        return dict(zip(self._inner.group_names, self._inner.group_uncertainty))

    @property
    def units(self) -> Dict[str, str]:
        """SI unit of every key of :attr:`identified` and :attr:`groups`."""
        u = dict(zip(self._inner.identified_names, self._inner.identified_units))
        u.update(zip(self._inner.group_names, self._inner.group_units))
        return u

    @property
    def chamber_ratio(self) -> float:
        """``C_1/C_2 = k2/k1`` the groups were split with (chosen, not fitted)."""
        return self._inner.chamber_ratio

    @property
    def hydraulic(self) -> Dict[str, float]:
        """The model file's ``hydraulic`` fields (SI) for the chosen areas."""
        return self._inner.hydraulic

    @property
    def rms_storage_percent(self) -> float:
        """RMS over the points of the relative storage-stiffness error, %."""
        return self._inner.rms_storage_percent

    @property
    def rms_loss_angle_deg(self) -> float:
        """RMS over the points of the loss-angle error, deg."""
        return self._inner.rms_loss_angle_deg

    @property
    def rubber(self) -> str:
        """The main rubber's damping form fitted: ``"viscous"`` (``k_w + j w
        c_w``) or ``"loss_factor"`` (``k_w (1 + j eta_w)``)."""
        return self._inner.rubber

    @property
    def residual_correlation(self) -> float:
        """Lag-1 autocorrelation of the residuals along frequency (0 for
        noise, near 1 when the form does not fit); the uncertainties include
        its factor ``sqrt((1 + rho) / (1 - rho))``."""
        return self._inner.residual_correlation

    @property
    def residual_runs_z(self) -> Tuple[float, float]:
        """Runs-test ``z`` of the real and imaginary residuals along
        frequency; below -3 is a warning (a form that does not fit)."""
        return self._inner.residual_runs_z

    @property
    def warnings(self) -> List[str]:
        """Why the result should be read with care; empty for a sound fit."""
        return self._inner.warnings

    @property
    def frequency_hz(self) -> np.ndarray:
        """``(n_points,)`` float64, Hz: the data's frequencies."""
        return self._inner.frequency_hz

    @property
    def stiffness(self) -> np.ndarray:
        """``(n_points,)`` complex128, N/m: the data's ``K*``."""
        return self._inner.stiffness

    def dynamic_stiffness(self, frequency_hz: Any) -> np.ndarray:
        """The fitted axial dynamic stiffness.

        Parameters
        ----------
        frequency_hz : array_like of float
            1-D, Hz, each finite and >= 0.

        Returns
        -------
        numpy.ndarray
            ``(n_freq,)`` complex128, N/m.
        """
        return self._inner.dynamic_stiffness(_frequencies(frequency_hz))

    def to_yaml(self, source: str = "data") -> str:
        """A model-file snippet: a mount entry with the fitted axial rates
        and the fluid part.

        Parameters
        ----------
        source : str
            Names the data in the snippet's comment.

        Returns
        -------
        str
            YAML; the position and radial rates, which an axial test does not
            identify, are the placeholders ``X, Y, Z, K_U, K_V, C_U, C_V``.
        """
        return self._inner.to_yaml(str(source))

    def to_xarray(self) -> "xarray.Dataset":
        """The data and the fit at the data's frequencies, labelled.

        Returns
        -------
        xarray.Dataset
            Variables ``measured`` (the data's ``K*``) and ``fitted`` (the
            fitted ``K*`` there), complex128, N/m, dim ``frequency_hz``
            (Hz); ``attrs``: the identified values (SI) and ``rubber``.
            Needs xarray.
        """
        xr = _require_xarray()
        f = np.array(self.frequency_hz, copy=True)
        dataset: "xarray.Dataset" = xr.Dataset(
            {
                "measured": ("frequency_hz", np.array(self.stiffness), {"units": "N/m"}),
                "fitted": ("frequency_hz", self.dynamic_stiffness(f), {"units": "N/m"}),
            },
            coords={"frequency_hz": ("frequency_hz", f, {"units": "Hz"})},
            attrs={**self.identified, "rubber": self.rubber},
        )
        return dataset

    def to_pandas(self) -> "pandas.DataFrame":
        """The data against the fit, one row per point.

        Returns
        -------
        pandas.DataFrame
            Columns ``frequency_hz, storage_n_per_m, loss_angle_deg,
            fit_storage_n_per_m, fit_loss_angle_deg`` (as ``fit.csv``).
        """
        pd = _require_pandas()
        return pd.DataFrame(self._inner.rows(), columns=self._inner.columns)

    def __repr__(self) -> str:
        return (
            f"MountFit({len(self.frequency_hz)} points, RMS error "
            f"{self.rms_storage_percent:.3g} % storage, {self.rms_loss_angle_deg:.3g} deg)"
        )


def fit_hydraulic_mount(
    frequency_hz: Any,
    stiffness: Any,
    *,
    piston_area: float = _DEFAULT_PISTON_AREA,
    track_area: float = _DEFAULT_TRACK_AREA,
    chamber_ratio: float = _DEFAULT_CHAMBER_RATIO,
    rubber: str = "viscous",
) -> MountFit:
    """Fit the lumped hydraulic-mount model to measured dynamic stiffness.

    Non-linear least squares on the relative complex residuals, from
    starting values read off the data (static and high-frequency stiffness,
    loss-angle peak). Each warning of the fit is also issued as a
    ``UserWarning``.

    Parameters
    ----------
    frequency_hz : array_like of float
        1-D, Hz, strictly increasing; at least 10 points, across the
        loss-angle peak.
    stiffness : array_like of complex
        1-D, same length: measured axial ``K*`` (storage + j loss), N/m;
        ``storage * (1 + 1j * tan(loss_angle))`` from storage stiffness and
        loss angle.
    piston_area, track_area : float
        ``A_p`` and ``A_i``, m^2, for the model-file fields.
    chamber_ratio : float
        ``C_1/C_2 = k2/k1``, which splits the fit into the six groups.
    rubber : {"viscous", "loss_factor"}, default "viscous"
        The main rubber's damping: viscous ``k_w + j w c_w`` (the paper's)
        or a constant loss factor ``k_w (1 + j eta_w)`` (filled rubbers);
        the identified ``c_w`` becomes the loss stiffness
        ``rubber_loss_stiffness = eta_w k_w`` and the group ``c_w`` becomes
        ``eta_w``. A warning says when the residuals are structured (the
        form does not fit: try the other).

    Returns
    -------
    MountFit

    Raises
    ------
    ValueError
        Bad data, or data that cannot support the model (too few points, no
        loss-angle peak inside their range), with the reason.
    """
    f = _frequencies(frequency_hz)
    k = np.ascontiguousarray(np.asarray(stiffness, dtype=np.complex128))
    if k.ndim != 1:
        raise ValueError(f"stiffness: must be 1-D, got shape {k.shape}")
    inner = _shake.fit_hydraulic_mount(
        f,
        k,
        _real_number(chamber_ratio, "chamber_ratio", "a number"),
        _real_number(piston_area, "piston_area", "a number"),
        _real_number(track_area, "track_area", "a number"),
        rubber,
    )
    fit = MountFit._wrap(inner)
    for w in fit.warnings:
        warnings.warn(w, UserWarning, stacklevel=2)
    return fit
