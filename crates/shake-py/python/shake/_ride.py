"""Ride comfort on a road: :class:`Road`, :func:`weighting`,
:class:`RideResponse` and :class:`TimeHistory`, thin wrappers over the
compiled module :mod:`shake._shake` (the physics is shake-core's
``ride`` module; every formula and unit is in the repository's
docs/ride.md). :meth:`Model.ride` and :meth:`Model.ride_time_history`
delegate here.

Speeds are in km/h, converted to m/s by the core's one conversion.
"""

from __future__ import annotations

import html
import numbers
from typing import TYPE_CHECKING, Any, Dict, List, Optional, Tuple

import numpy as np

from . import _shake
from ._api import (
    _html_table,
    _Wrapper,
    _flag,
    _frequencies,
    _name,
    _real_number,
    _real_vector,
    _require_pandas,
    _require_xarray,
)

if TYPE_CHECKING:  # pragma: no cover
    import pandas
    import xarray

    from ._api import Model

__all__ = ["RideResponse", "Road", "TimeHistory", "WEIGHTINGS", "COHERENCES", "weighting"]

#: Names of the ISO 2631 frequency weightings, for ``weighting=`` arguments.
WEIGHTINGS: Tuple[str, ...] = tuple(_shake.weighting_names())

#: Names of the lateral coherences, for ``coherence=`` arguments.
COHERENCES: Tuple[str, ...] = tuple(_shake.coherence_names())


def _real(value: Any, argument: str, unit: str) -> float:
    """A real number (not a bool) as a float; finiteness and sign are the core's."""
    return _real_number(value, argument, f"a number in {unit}")


def _array(value: Any, argument: str, unit: str) -> np.ndarray:
    """``value`` as a contiguous 1-D float64 array of values in ``unit``."""
    return _real_vector(value, argument, unit)


def _any_shape(value: Any, argument: str) -> Tuple[np.ndarray, Tuple[int, ...]]:
    """``value`` (a number or an array of any shape) flattened to 1-D float64,
    with its shape, for element-wise functions."""
    a = np.asarray(value)
    if a.dtype.kind not in "iuf":
        raise TypeError(f"{argument}: expected real numbers, got an array of dtype {a.dtype}")
    return np.ascontiguousarray(a, dtype=np.float64).reshape(-1), a.shape


# --- Road ----------------------------------------------------------------------


class Road(_Wrapper):
    """A road under the four wheels: a spatial displacement PSD (an ISO 8608
    class, a power law or a table), or a measured profile.

    Make one with :meth:`iso8608`, :meth:`power_law`, :meth:`table` or
    :meth:`profile`. The PSD of a spectral road is ``Gd(n)`` in m^3 at
    wavenumber ``n`` in cycles/m, defined on its band (ISO 8608:
    0.011..2.83 cycles/m) and zero outside it unless :meth:`extrapolate`
    is on; at speed ``v`` the temporal PSD is ``G(f) = Gd(f / v) / v`` in
    m^2/Hz. A measured profile has no PSD: use it with
    :meth:`Model.ride_time_history`. Immutable; compares by value.

    Examples
    --------
    >>> import shake
    >>> road = shake.Road.iso8608("C")
    >>> float(road.spatial_psd(0.1))      # Gd(n0), m^3
    0.000256
    """

    __slots__ = ("_recipe",)
    _inner: _shake.Road
    _recipe: Tuple[str, Tuple[Any, ...], bool]  # constructor, arguments, extrapolate (pickling)
    _not_constructible = (
        "a Road is made by Road.iso8608(), Road.power_law(), Road.table() or Road.profile()"
    )
    _immutable = "Road is immutable"

    @classmethod
    def _make(cls, inner: Any, recipe: Tuple[str, Tuple[Any, ...], bool]) -> "Road":
        return cls._wrap(inner, _recipe=recipe)

    @classmethod
    def iso8608(cls, road_class: str) -> "Road":
        """An ISO 8608 road class: ``Gd(n) = Gd(n0) (n / n0)^-2``, ``n0 = 0.1``
        cycles/m, on 0.011..2.83 cycles/m.

        Parameters
        ----------
        road_class : str
            ``"A"`` (very good) to ``"H"`` (very poor), either case; ``Gd(n0)``
            is 16e-6 m^3 for A and four times more per class.

        Returns
        -------
        Road

        Raises
        ------
        ValueError
            For an unknown class.
        TypeError
            If ``road_class`` is not a str.
        """
        road_class = _name(road_class, "road_class")
        return cls._make(_shake.Road.iso8608(road_class), ("iso8608", (road_class,), False))

    @classmethod
    def power_law(cls, gd_n0: float, w: float = 2.0) -> "Road":
        """A power-law road ``Gd(n) = gd_n0 (n / 0.1)^-w`` on the ISO 8608 band.

        Parameters
        ----------
        gd_n0 : float
            ``Gd(n0)`` at ``n0 = 0.1`` cycles/m, m^3, > 0.
        w : float, default 2
            Waviness, ``0 < w <= 10``.

        Returns
        -------
        Road

        Raises
        ------
        ValueError
            For a non-finite or non-positive ``gd_n0`` or a waviness out of range.
        TypeError
            For non-numeric arguments.
        """
        args = (_real(gd_n0, "gd_n0", "m^3"), _real(w, "w", "1"))
        return cls._make(_shake.Road.power_law(*args), ("power_law", args, False))

    @classmethod
    def table(cls, n: Any, gd: Any) -> "Road":
        """A road PSD given as a table, interpolated log-log between its points.

        Parameters
        ----------
        n : array_like
            Wavenumbers, cycles/m, > 0, strictly increasing, at least two.
        gd : array_like
            ``Gd`` at each wavenumber, m^3, > 0.

        Returns
        -------
        Road

        Raises
        ------
        ValueError
            For fewer than two points, lengths that differ, values that are
            not finite and > 0, or wavenumbers that do not increase.
        """
        a, b = _array(n, "n", "cycles/m"), _array(gd, "gd", "m^3")
        return cls._make(_shake.Road.table(a, b), ("table", (a.copy(), b.copy()), False))

    @classmethod
    def profile(cls, distance: Any, left: Any, right: Any) -> "Road":
        """A measured road profile: the height of the left and right wheel
        lines along the road (sampled uniformly or not).

        Parameters
        ----------
        distance : array_like
            Distance along the road, m, strictly increasing, at least two points.
        left, right : array_like
            Profile height of the left and right lines at each distance, m.

        Returns
        -------
        Road

        Raises
        ------
        ValueError
            For fewer than two points, lengths that differ, non-finite values
            or a distance that does not increase.
        """
        d, l, r = (
            _array(distance, "distance", "m"),
            _array(left, "left", "m"),
            _array(right, "right", "m"),
        )
        return cls._make(
            _shake.Road.profile(d, l, r), ("profile", (d.copy(), l.copy(), r.copy()), False)
        )

    def extrapolate(self, on: bool = True) -> "Road":
        """This road with its PSD continued beyond its band (``on=True``: the
        power law, or a table's end segments, at every ``n > 0``).

        Parameters
        ----------
        on : bool, default True

        Returns
        -------
        Road
        """
        on = _flag(on, "on")
        kind, args, _ = self._recipe
        return Road._make(self._inner.extrapolate(on), (kind, args, on))

    @property
    def extrapolates(self) -> bool:
        """Whether the PSD is continued beyond its band."""
        return self._inner.extrapolates

    @property
    def iso8608_class(self) -> Optional[str]:
        """The ISO 8608 class (``"A"``..``"H"``), or None for another road."""
        return self._inner.class_

    @property
    def is_profile(self) -> bool:
        """Whether the road is a measured profile (no PSD)."""
        return self._inner.is_profile

    @property
    def band_cycles_per_m(self) -> Optional[Tuple[float, float]]:
        """The wavenumber band of the PSD, cycles/m; None for a profile."""
        return self._inner.band_cycles_per_m

    @property
    def description(self) -> str:
        """One line, e.g. ``"ISO 8608 class C (Gd(n0) = 2.56e-4 m^3, w = 2)"``."""
        return self._inner.description

    def spatial_psd(self, n: Any) -> np.ndarray:
        """The displacement PSD ``Gd(n)``, m^3.

        Parameters
        ----------
        n : float or array_like
            Wavenumbers, cycles/m, >= 0.

        Returns
        -------
        numpy.ndarray
            float64, the shape of ``n``.

        Raises
        ------
        ValueError
            For a profile road or negative or non-finite wavenumbers.
        """
        flat, shape = _any_shape(n, "n")
        return self._inner.spatial_psd(flat).reshape(shape)

    def temporal_psd(self, frequency_hz: Any, speed_kmh: float) -> np.ndarray:
        """The temporal PSD ``G(f) = Gd(f / v) / v`` at speed ``v``, m^2/Hz.

        Parameters
        ----------
        frequency_hz : float or array_like
            Frequencies, Hz, >= 0.
        speed_kmh : float
            Speed, km/h, > 0.

        Returns
        -------
        numpy.ndarray
            float64, the shape of ``frequency_hz``.

        Raises
        ------
        ValueError
            For a profile road, a bad speed or bad frequencies.
        """
        flat, shape = _any_shape(frequency_hz, "frequency_hz")
        v = _real(speed_kmh, "speed_kmh", "km/h")
        return self._inner.temporal_psd(flat, v).reshape(shape)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Road):
            return NotImplemented
        return bool(self._inner == other._inner)

    __hash__ = None  # type: ignore[assignment]

    def __reduce__(self) -> Tuple[Any, ...]:
        return (_road_again, self._recipe)

    def __repr__(self) -> str:
        return f"<shake.Road {self.description}>"


def _road_again(kind: str, args: Tuple[Any, ...], extrapolate: bool) -> Road:
    """Unpickles a Road: the same constructor with the same arguments."""
    road: Road = getattr(Road, kind)(*args)
    return road.extrapolate(extrapolate) if extrapolate else road


def _road(road: Any) -> Any:
    if not isinstance(road, Road):
        raise TypeError(f"road: expected a shake.Road, got {type(road).__name__}")
    return road._inner


# --- weighting -----------------------------------------------------------------


def weighting(name: str, frequency_hz: Any) -> np.ndarray:
    """An ISO 2631 frequency weighting ``W(j 2 pi f)``, complex.

    Built from the standard's transfer functions (band limiting, the
    acceleration-velocity transition and the upward step, ISO 2631-1
    Annex A and ISO 8041); ``|W|`` matches the standard's tables to their
    printed rounding.

    Parameters
    ----------
    name : str
        One of :data:`shake.WEIGHTINGS`: ``"Wk"`` (vertical, seat), ``"Wd"``
        (horizontal), ``"Wc"``, ``"We"``, ``"Wj"``, ``"Wf"``, ``"Wb"``;
        either case.
    frequency_hz : float or array_like
        Frequencies, Hz, finite and >= 0.

    Returns
    -------
    numpy.ndarray
        complex128, the shape of ``frequency_hz``.

    Raises
    ------
    ValueError
        For an unknown weighting or negative or non-finite frequencies.

    Examples
    --------
    >>> import shake
    >>> print(f"{abs(shake.weighting('Wk', 1.0)):.3f}")
    0.482
    """
    flat, shape = _any_shape(frequency_hz, "frequency_hz")
    return _shake.weighting(_name(name, "name"), flat).reshape(shape)


# --- results at one speed ------------------------------------------------------


def _long_table(
    pd: Any,
    outer: str,
    outer_values: np.ndarray,
    names: List[str],
    columns: Dict[str, np.ndarray],
    units: List[str],
) -> "pandas.DataFrame":
    """A long table with rows over ``outer_values`` (outer) and ``names``
    (inner): column ``outer``, ``response`` (a categorical in ``names``
    order), then each of ``columns``, an ``(n_outer, n_names)`` array, and
    ``unit``, a categorical with ``units[k]`` on the rows of ``names[k]``."""
    n = len(names)
    codes = np.tile(np.arange(n), len(outer_values))
    table: Dict[str, Any] = {
        outer: np.repeat(outer_values, n),
        "response": pd.Categorical.from_codes(codes, categories=names),
    }
    table.update((name, column.reshape(-1)) for name, column in columns.items())
    distinct = list(dict.fromkeys(units))
    table["unit"] = pd.Categorical.from_codes(
        np.asarray([distinct.index(u) for u in units], dtype=np.int64)[codes]
        if n
        else np.zeros(0, dtype=np.int64),
        categories=distinct,
    )
    return pd.DataFrame(table)


class _AtSpeed(_Wrapper):
    """Base of the results on a road at one speed: the speed as given."""

    __slots__ = ("_speed_kmh",)
    _speed_kmh: float

    @property
    def speed_kmh(self) -> float:
        """The speed, km/h, as given."""
        return self._speed_kmh


# --- RideResponse --------------------------------------------------------------


class RideResponse(_AtSpeed):
    """The ride of a model on a road at one speed: the road's input
    cross-spectral matrix over the wheels and the output PSD of every
    response, ``S_r(f) = h S h^H``.

    Response names are those of :class:`FrequencyResponse`
    (``accel:seat.driver``, ``disp:body.z``, ...). RMS values integrate the
    PSD over the grid by the trapezoidal rule; the weighted RMS ``a_w``
    integrates ``|W(f)|^2 S_r(f)``. Arrays are read-only views with fixed
    axes (frequency first). Made by :meth:`Model.ride`.
    """

    __slots__ = ()
    _inner: _shake.RideResponse
    _not_constructible = "a RideResponse is made by Model.ride()"
    _immutable = "RideResponse is immutable"

    @property
    def frequency_hz(self) -> np.ndarray:
        """``(n_freq,)`` float64, Hz, strictly increasing."""
        return self._inner.frequency_hz

    @property
    def speed_m_s(self) -> float:
        """The speed, m/s."""
        return self._inner.speed_m_s

    @property
    def input_psd(self) -> np.ndarray:
        """``(n_freq, n_inputs, n_inputs)`` complex128, m^2/Hz: the road's
        cross-spectral matrix ``S_ij(f)`` over the road inputs (the wheels,
        :attr:`input_names`), Hermitian at each frequency."""
        return self._inner.input_psd

    @property
    def seat_track_psd(self) -> np.ndarray:
        """``(n_freq, n_seat_tracks)`` float64, (m/s^2)^2/Hz: the seat tracks'
        vertical acceleration PSD."""
        return self._inner.seat_track_psd

    @property
    def input_names(self) -> List[str]:
        """The road inputs (wheels), axes 1 and 2 of :attr:`input_psd`."""
        return self._inner.input_names

    @property
    def seat_track_names(self) -> List[str]:
        """Seat-track names, axis 1 of :attr:`seat_track_psd`."""
        return self._inner.seat_track_names

    @property
    def response_names(self) -> List[str]:
        """Every response name, seat tracks first (the order of the CLI's
        ``ride_psd.csv`` and of :meth:`to_pandas`)."""
        return self._inner.response_names

    @property
    def road(self) -> str:
        """Description of the road."""
        return self._inner.road

    @property
    def coherence(self) -> str:
        """The lateral coherence of the wheel lines."""
        return self._inner.coherence

    def psd(self, response: str) -> np.ndarray:
        """The PSD of one response.

        Parameters
        ----------
        response : str
            A response name, e.g. ``"accel:seat.driver"``.

        Returns
        -------
        numpy.ndarray
            ``(n_freq,)`` float64, in :meth:`psd_unit` (e.g. (m/s^2)^2/Hz).

        Raises
        ------
        ValueError
            For an unknown response.
        """
        return self._inner.psd(_name(response, "response"))

    def psd_unit(self, response: str) -> str:
        """Unit of :meth:`psd`, e.g. ``"(m/s^2)^2/Hz"``.

        Parameters
        ----------
        response : str

        Returns
        -------
        str
        """
        return self._inner.psd_unit(_name(response, "response"))

    def rms(self, response: str) -> float:
        """RMS of one response over the grid (trapezoidal rule over the PSD).

        Parameters
        ----------
        response : str

        Returns
        -------
        float
            In the response's unit (m/s^2 for an acceleration).

        Raises
        ------
        ValueError
            For an unknown response.
        """
        return self._inner.rms(_name(response, "response"))

    def weighted_rms(self, response: str, weighting: str = "Wk") -> float:
        """The frequency-weighted RMS ``a_w = sqrt(int |W(f)|^2 S_r(f) df)`` over the grid.

        Parameters
        ----------
        response : str
        weighting : str, default "Wk"
            One of :data:`shake.WEIGHTINGS`.

        Returns
        -------
        float
            m/s^2 for an acceleration.

        Raises
        ------
        ValueError
            For an unknown response or weighting.
        """
        return self._inner.weighted_rms(_name(response, "response"), _name(weighting, "weighting"))

    def comfort(self, response: str) -> str:
        """ISO 2631-1 Annex C's comfort reaction to the Wk-weighted RMS.

        Parameters
        ----------
        response : str
            A translational acceleration, e.g. ``"accel:seat.driver"``.

        Returns
        -------
        str
            E.g. ``"a little uncomfortable"``; two neighbouring reactions
            joined by ``" to "`` inside an overlap of Annex C's ranges.

        Raises
        ------
        ValueError
            For an unknown response or one that is not an acceleration in m/s^2.
        """
        return self._inner.comfort(_name(response, "response"))

    def band_coverage(self, weighting: str = "Wk") -> Dict[str, Any]:
        """Which part of the weighting's band the grid covers.

        Parameters
        ----------
        weighting : str, default "Wk"

        Returns
        -------
        dict
            ``weighting``, ``band_hz`` (the band's edges), ``grid_hz`` (the
            grid's), ``covered_hz`` (the part covered, or None), ``complete``
            (bool) and ``note`` (one line, as the CLI prints it).
        """
        return dict(self._inner.band_coverage(_name(weighting, "weighting")))

    def to_xarray(self) -> "xarray.DataArray":
        """Every response's PSD as a labelled array with fixed dimensions.

        Returns
        -------
        xarray.DataArray
            float64, dims ``(frequency_hz, response)`` (never squeezed),
            coordinates ``frequency_hz`` (Hz), ``response`` (the rows of
            :meth:`to_pandas`) and ``unit`` along ``response``
            (:meth:`psd_unit`, e.g. ``(m/s^2)^2/Hz``); ``attrs``: ``road`` and
            ``speed_kmh``. Needs xarray.
        """
        xr = _require_xarray()
        names, table = self._inner.psd_table()
        array: "xarray.DataArray" = xr.DataArray(
            np.array(table, copy=True),
            dims=("frequency_hz", "response"),
            coords={
                "frequency_hz": ("frequency_hz", np.array(self.frequency_hz, copy=True), {"units": "Hz"}),
                "response": list(names),
                "unit": ("response", [self.psd_unit(n) for n in names]),
            },
            name="psd",
            attrs={"road": str(self.road), "speed_kmh": self.speed_kmh,
                   "units": "per response: the `unit` coordinate"},
        )
        return array

    def to_pandas(self) -> "pandas.DataFrame":
        """Every response's PSD as a long table, as the CLI's ``ride_psd.csv``.

        Returns
        -------
        pandas.DataFrame
            Columns ``frequency_hz``, ``response`` (categorical, in
            :attr:`response_names` order), ``psd`` and ``unit`` (categorical:
            :meth:`psd_unit`, (unit)^2/Hz); rows over frequency (outer) and
            response (inner).
        """
        pd = _require_pandas()
        names, table = self._inner.psd_table()
        units = [self.psd_unit(n) for n in names]
        return _long_table(pd, "frequency_hz", self.frequency_hz, names, {"psd": table}, units)

    def __len__(self) -> int:
        return len(self.frequency_hz)

    def _repr_html_(self) -> str:
        """A notebook summary: each seat track's RMS and Wk-weighted RMS."""
        rows = [[name, f"{self.rms(name):.4g}", f"{self.weighted_rms(name):.4g}"]
                for name in self.response_names if name.startswith("accel:seat.")]
        header = ["response", "rms (m/s^2)", "a_w Wk (m/s^2)"]
        return f"<p>{html.escape(self.__repr__())}</p>" + _html_table("seat tracks", header, rows)

    def __repr__(self) -> str:
        f = self.frequency_hz
        return (
            f"<shake.RideResponse {self.road}, {self.speed_kmh:g} km/h, "
            f"{len(f)} frequencies {f[0]:g}..{f[-1]:g} Hz>"
        )


# `shake-cli ride`'s default grid, Hz: START + i STEP up to STOP (as the
# CLI forms it: inclusive where STOP lies on the grid, within 1e-9 steps).
_RIDE_GRID_HZ = (0.4, 100.0, 0.05)


def _default_ride_grid() -> np.ndarray:
    start, stop, step = _RIDE_GRID_HZ
    n = int(np.floor((stop - start) / step + 1e-9)) + 1
    grid: np.ndarray = np.minimum(start + np.arange(n) * step, stop)
    return grid


def ride(
    model: "Model",
    road: Any,
    speed_kmh: Any,
    frequency_hz: Any = None,
    coherence: str = "isotropic",
    parallel: bool = True,
) -> RideResponse:
    """:meth:`Model.ride` (documented there)."""
    v = _real(speed_kmh, "speed_kmh", "km/h")
    if isinstance(road, str):
        road = Road.iso8608(road)
    if frequency_hz is None:
        frequency_hz = _default_ride_grid()
    inner = _shake.ride(
        model._inner,
        _road(road),
        v,
        _frequencies(frequency_hz),
        _name(coherence, "coherence"),
        parallel,
    )
    return RideResponse._wrap(inner, _speed_kmh=v)


# --- TimeHistory ---------------------------------------------------------------


class TimeHistory(_AtSpeed):
    """Response time histories on a road at one speed: a random realisation
    of a spectral road or a measured profile, through the model's FRFs on
    the FFT grid, unweighted and frequency-weighted.

    Response names are those of :class:`FrequencyResponse`. Made by
    :meth:`Model.ride_time_history`.
    """

    __slots__ = ()
    _inner: _shake.TimeHistory
    _not_constructible = "a TimeHistory is made by Model.ride_time_history()"
    _immutable = "TimeHistory is immutable"

    @property
    def time_s(self) -> np.ndarray:
        """``(n_samples,)`` float64, s, from 0 by ``dt_s``."""
        return self._inner.time_s

    @property
    def response_names(self) -> List[str]:
        """Every response name."""
        return self._inner.response_names

    def response(self, name: str) -> np.ndarray:
        """One response's time history, unweighted.

        Parameters
        ----------
        name : str
            A response name, e.g. ``"accel:seat.driver"``.

        Returns
        -------
        numpy.ndarray
            ``(n_samples,)`` float64, in the response's unit (m/s^2 for an
            acceleration).

        Raises
        ------
        ValueError
            For an unknown response.
        """
        return self._inner.response(_name(name, "name"))

    def weighted(self, name: str, weighting: str = "Wk") -> np.ndarray:
        """One response's time history, frequency-weighted (the weighting
        applied on the FFT grid).

        Parameters
        ----------
        name : str
        weighting : str, default "Wk"
            One of :data:`shake.WEIGHTINGS`.

        Returns
        -------
        numpy.ndarray
            ``(n_samples,)`` float64.

        Raises
        ------
        ValueError
            For an unknown response or weighting.
        """
        return self._inner.weighted(_name(name, "name"), _name(weighting, "weighting"))

    def metrics(self, name: str, weighting: str = "Wk") -> Dict[str, float]:
        """ISO 2631-1 metrics of one response's history.

        Parameters
        ----------
        name : str
        weighting : str, default "Wk"
            The weighting of ``weighted_rms``, ``mtvv``, ``vdv`` and ``crest_factor``.

        Returns
        -------
        dict
            ``rms`` and ``weighted_rms`` (the response's unit, m/s^2),
            ``mtvv`` (the largest 1 s running RMS of the weighted history,
            m/s^2), ``vdv`` (``(int a_w^4 dt)^(1/4)``, m/s^1.75) and
            ``crest_factor`` (peak over RMS of the weighted history).

        Raises
        ------
        ValueError
            For an unknown response or weighting.
        """
        return dict(self._inner.metrics(_name(name, "name"), _name(weighting, "weighting")))

    def to_xarray(self) -> "xarray.Dataset":
        """The seat tracks' histories as labelled arrays with fixed dimensions.

        Returns
        -------
        xarray.Dataset
            Variables ``value`` and ``weighted`` (Wk), float64, dims
            ``(time_s, response)`` (never squeezed; the seat tracks), in
            m/s^2 (``units`` attribute); coordinate ``time_s`` (s);
            ``attrs``: ``speed_kmh``. Needs xarray.
        """
        xr = _require_xarray()
        names = [n for n in self.response_names if n.startswith("accel:seat.")]
        shape = (len(self.time_s), 0)
        value = np.stack([self.response(n) for n in names], axis=1) if names else np.zeros(shape)
        weighted = np.stack([self.weighted(n) for n in names], axis=1) if names else np.zeros(shape)
        dims = ("time_s", "response")
        dataset: "xarray.Dataset" = xr.Dataset(
            {
                "value": (dims, value, {"units": "m/s^2"}),
                "weighted": (dims, weighted, {"units": "m/s^2", "weighting": "Wk"}),
            },
            coords={"time_s": ("time_s", np.array(self.time_s, copy=True), {"units": "s"}), "response": names},
            attrs={"speed_kmh": self.speed_kmh},
        )
        return dataset

    def to_pandas(self) -> "pandas.DataFrame":
        """The seat tracks' histories as a long table, as the CLI's ``ride_time.csv``.

        Returns
        -------
        pandas.DataFrame
            Columns ``time_s``, ``response`` (categorical), ``value`` and
            ``weighted`` (Wk), ``unit`` (m/s^2); rows over time (outer) and
            seat track.
        """
        pd = _require_pandas()
        names = [n for n in self.response_names if n.startswith("accel:seat.")]
        t = self.time_s
        if not names:
            return pd.DataFrame(
                {"time_s": [], "response": [], "value": [], "weighted": [], "unit": []}
            )
        value = np.stack([self.response(n) for n in names], axis=1)
        weighted = np.stack([self.weighted(n) for n in names], axis=1)
        units = ["m/s^2"] * len(names)
        return _long_table(
            pd, "time_s", t, names, {"value": value, "weighted": weighted}, units
        )

    def __len__(self) -> int:
        return len(self.time_s)

    def __repr__(self) -> str:
        t = self.time_s
        dt = t[1] - t[0] if len(t) > 1 else 0.0
        return f"<shake.TimeHistory {len(t)} samples at dt = {dt:g} s, {self.speed_kmh:g} km/h>"


def ride_time_history(
    model: "Model",
    road: Road,
    speed_kmh: Any,
    duration_s: Any,
    dt_s: Any,
    seed: Any = 0,
    coherence: str = "isotropic",
) -> TimeHistory:
    """:meth:`Model.ride_time_history` (documented there)."""
    if isinstance(seed, (bool, np.bool_)) or not isinstance(seed, numbers.Integral):
        raise TypeError(f"seed: expected an int, got {type(seed).__name__}")
    if not 0 <= int(seed) < 2**64:
        raise ValueError(f"seed: must be in 0..2^64-1, got {seed}")
    v = _real(speed_kmh, "speed_kmh", "km/h")
    inner = _shake.ride_time_history(
        model._inner,
        _road(road),
        v,
        _real(duration_s, "duration_s", "s"),
        _real(dt_s, "dt_s", "s"),
        int(seed),
        _name(coherence, "coherence"),
    )
    return TimeHistory._wrap(inner, _speed_kmh=v)
