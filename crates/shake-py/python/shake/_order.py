"""Engine-order analysis: the response to an engine excitation against
engine speed (:meth:`shake.Model.order_response`).

An excitation of the powertrain (a torque about an axis, N m, or a force at
a point, N) of amplitude ``A(rpm)`` acts at the engine-order frequency
``f = order * rpm / 60`` Hz; every response is its complex amplitude at
that frequency, ``A(rpm) H(f)``, with ``H`` the model's response per unit
excitation, in the SI unit of the response (m/s^2, N, N m, m, rad; an
isolation is a ratio, the same for any amplitude). There is no
physics here: the core computes it, this module converts arguments and
results.
"""

from __future__ import annotations

import html
import numbers
from typing import TYPE_CHECKING, Any, Dict, List, Mapping, Optional, Tuple

import numpy as np

from . import _shake
from ._api import _html_table, _Wrapper, _name, _real_number, _real_vector, _require_pandas, _require_xarray

if TYPE_CHECKING:  # pragma: no cover
    import pandas
    import xarray

__all__ = ["OrderResponse", "TransferPaths"]


def _renamed(old: str, new: str) -> None:
    """Warns that attribute ``old`` is now ``new``."""
    import warnings

    warnings.warn(f"OrderResponse.{old} is now OrderResponse.{new}", DeprecationWarning, stacklevel=3)


def _amplitude(
    amplitude: Any,
) -> Tuple[Optional[float], Optional[np.ndarray], Optional[np.ndarray]]:
    """``(constant, table_rpm, table_amplitude)`` from a real number, a pair
    ``(rpm, amplitude)`` of 1-D arrays, or an ``(n, 2)`` array of rows
    ``[rpm, amplitude]``. Values are checked by the core."""
    if isinstance(amplitude, (bool, np.bool_)):
        raise TypeError("amplitude: expected a real number or an (rpm, amplitude) table, got bool")
    if isinstance(amplitude, numbers.Real):
        return float(amplitude), None, None
    if isinstance(amplitude, np.ndarray) and amplitude.ndim == 2:
        if amplitude.shape[1] != 2:
            raise ValueError(
                "amplitude: a 2-D table must have two columns [rpm, amplitude], "
                f"got shape {amplitude.shape}"
            )
        rpm, value = amplitude[:, 0], amplitude[:, 1]
    else:
        try:
            rpm, value = amplitude
        except (TypeError, ValueError):
            raise TypeError(
                "amplitude: expected a real number, a pair (rpm, amplitude) of 1-D arrays "
                f"or an (n, 2) array, got {type(amplitude).__name__}"
            ) from None
    rpm = _real_vector(rpm, "amplitude table rpm", "rpm")
    value = _real_vector(value, "amplitude table amplitude", "N m or N")
    if len(rpm) != len(value):
        raise ValueError(
            f"amplitude: the table's rpm and amplitude differ in length ({len(rpm)} and {len(value)})"
        )
    return None, rpm, value


#: The torque amplitude, N m, of an order analysis given none.
DEFAULT_TORQUE_N_M = 60.0


def _order_response(
    inner: _shake.Model, rpm: Any, order: Any, amplitude: Any, excitation: Any, excitations: Any = None
) -> "OrderResponse":
    """The body of :meth:`shake.Model.order_response` (documented there)."""
    order = _real_number(order, "order", "a real number")
    rpm = _real_vector(rpm, "rpm", "rpm")
    if excitations is not None:
        if excitation is not None:
            raise TypeError("give excitation or excitations, not both")
        return OrderResponse._wrap(inner.order_response_of_loads(rpm, order, _loads(excitations)))
    name = None if excitation is None else _name(excitation, "excitation")
    if amplitude is None:
        loads = inner.load_names
        engine = name if name is not None else (loads[0] if len(loads) == 1 else None)
        amplitude = 1.0 if engine in inner.engine_names else DEFAULT_TORQUE_N_M
    constant, table_rpm, table_amplitude = _amplitude(amplitude)
    return OrderResponse._wrap(
        inner.order_response(rpm, order, constant, table_rpm, table_amplitude, name)
    )


def _loads(excitations: Any) -> List[Tuple[Any, ...]]:
    """The core's loads from ``{name: (amplitude, phase_deg)}`` (or ``{name:
    amplitude}``, phase 0), in the mapping's order."""
    if not isinstance(excitations, Mapping) or not excitations:
        raise TypeError(
            "excitations: expected a non-empty mapping {name: (amplitude, phase_deg)}, "
            f"got {type(excitations).__name__}"
        )
    loads = []
    for name, spec in excitations.items():
        name = _name(name, "excitations")
        if isinstance(spec, tuple) and len(spec) == 2:
            amplitude, phase = spec
        else:
            amplitude, phase = spec, 0.0
        phase = _real_number(phase, f"excitations[{name!r}] phase_deg", "a real number")
        loads.append((name, *_amplitude(amplitude), phase))
    return loads


class OrderResponse(_Wrapper):
    """The response to one engine excitation against engine speed.

    For each engine speed ``rpm[i]`` the excitation of amplitude
    ``amplitude[i]`` (N m for a torque, N for a force) acts at
    ``frequency_hz[i] = order * rpm[i] / 60``; each response is its complex
    amplitude there, in the response's SI unit (:meth:`response_unit`:
    ``m/s^2`` for accelerations and seat tracks, ``N`` for mount forces, ``m``
    or ``rad`` for displacements). Made by :meth:`Model.order_response`.

    Arrays have the engine speed first and are never squeezed; they are
    read-only.
    """

    __slots__ = ()
    _inner: _shake.OrderResponse
    _not_constructible = "an OrderResponse is made by Model.order_response()"
    _immutable = "OrderResponse is immutable"

    @property
    def rpm(self) -> np.ndarray:
        """``(n_rpm,)`` float64: engine speeds, rpm, as given."""
        return self._inner.rpm

    @property
    def frequency_hz(self) -> np.ndarray:
        """``(n_rpm,)`` float64, Hz: ``order * rpm / 60``."""
        return self._inner.frequency_hz

    @property
    def amplitude(self) -> np.ndarray:
        """``(n_rpm,)`` float64: the excitation's amplitude at each speed, in
        :attr:`excitation_unit`."""
        return self._inner.amplitude

    @property
    def order(self) -> float:
        """The engine order."""
        return self._inner.order

    @property
    def excitation(self) -> str:
        """Name of the excitation (``"crank_torque"`` for the unit torque
        about the crank axis of a model without excitations)."""
        return self._inner.excitation

    @property
    def excitation_unit(self) -> str:
        """Unit of :attr:`amplitude`: ``"N m"`` for a torque, ``"N"`` for a force."""
        return self._inner.excitation_unit

    @property
    def loads(self) -> List[Tuple[str, str, float]]:
        """Every excitation acting, in order: ``(name, amplitude unit,
        phase_deg)``. One for an analysis of one excitation (then
        :attr:`excitation`, :attr:`amplitude` and :attr:`excitation_unit`
        are its); with ``excitations=``, one per entry, summed coherently
        (:attr:`excitation` and :attr:`amplitude` are the first's)."""
        return self._inner.loads

    @property
    def response_names(self) -> List[str]:
        """Every response name, as in :attr:`FrequencyResponse.response_names`
        (``accel:seat.driver``, ``force:mount.right.w`` the right mount's force
        on the body along its axis w, ``force:body.resultant.z``, ...)."""
        return self._inner.response_names

    def response(self, name: str) -> np.ndarray:
        """One response against engine speed.

        Parameters
        ----------
        name : str
            A response name, e.g. ``"accel:seat.driver"`` (see :attr:`response_names`).

        Returns
        -------
        numpy.ndarray
            ``(n_rpm,)`` complex128: the complex amplitude, in :meth:`response_unit`.

        Raises
        ------
        ValueError
            For an unknown response name.
        """
        return self._inner.response(_name(name, "response"))

    def response_unit(self, name: str) -> str:
        """SI unit of a response's amplitude, e.g. ``"m/s^2"`` or ``"N"``.

        Parameters
        ----------
        name : str
            A response name.

        Returns
        -------
        str

        Raises
        ------
        ValueError
            For an unknown response name.
        """
        return self._inner.response_unit(_name(name, "response"))

    @property
    def resultant_force(self) -> np.ndarray:
        """``(n_rpm, 3)`` complex128, N: the resultant force on the body,
        the sum of the mount and link forces on it, VCS x, y, z (the
        responses ``force:body.resultant.x|y|z``). The body's rigid-body
        load; each mount's own force is ``response("force:mount.<m>.w")``
        (its axes u, v, w) or ``.z`` (VCS)."""
        return self._inner.resultant_force

    @property
    def resultant_force_magnitude(self) -> np.ndarray:
        """``(n_rpm,)`` float64, N: the size of the resultant force,
        ``sqrt(|F_x|^2 + |F_y|^2 + |F_z|^2)``."""
        return self._inner.resultant_force_magnitude

    @property
    def transmitted_force(self) -> np.ndarray:
        """Former name of :attr:`resultant_force` (a DeprecationWarning)."""
        _renamed("transmitted_force", "resultant_force")
        return self.resultant_force

    @property
    def transmitted_force_magnitude(self) -> np.ndarray:
        """Former name of :attr:`resultant_force_magnitude` (a DeprecationWarning)."""
        _renamed("transmitted_force_magnitude", "resultant_force_magnitude")
        return self.resultant_force_magnitude

    def value_at_rpm(self, rpm: float) -> "OrderResponse":
        """The same analysis solved at exactly one engine speed (an idle
        speed), not interpolated from the sweep.

        Parameters
        ----------
        rpm : float
            Engine speed, rpm, finite and > 0 (an amplitude table must cover it).

        Returns
        -------
        OrderResponse
            With the one engine speed ``rpm``.

        Raises
        ------
        ValueError
            For a speed that is not finite and > 0, or not covered by the table.
        TypeError
            If ``rpm`` is not a real number.

        Examples
        --------
        >>> import numpy as np, shake
        >>> o = shake.Model.example("sedan-hem").order_response(np.arange(600.0, 3001.0, 10.0))
        >>> idle = o.value_at_rpm(750.0)
        >>> print(f"{idle.resultant_force_magnitude[0]:.2f} N")
        5.14 N
        """
        rpm = _real_number(rpm, "rpm", "a real number")
        return OrderResponse._wrap(self._inner.value_at_rpm(rpm))

    def paths(self, receiver: str) -> "TransferPaths":
        """The transfer paths of a receiver's response through the model's
        body given by its FRFs (``body.frf`` in the model file).

        The powertrain on its mounts is coupled to the body's FRFs at this
        response's frequencies (Lagrange-multiplier frequency-based
        substructuring, in Rust with the GIL released); the receiver's
        vertical acceleration is split into one path per mount or link and
        VCS direction, which sum to the coupled response exactly.

        Parameters
        ----------
        receiver : str
            One of the model's ``body.receivers``.

        Returns
        -------
        TransferPaths

        Raises
        ------
        ValueError
            If the model's body is not given by FRFs, the receiver is unknown,
            the FRF file is missing, corrupt or does not cover the frequencies.
        """
        return TransferPaths._wrap(self._inner.paths(_name(receiver, "receiver")))

    def to_xarray(self) -> "xarray.DataArray":
        """The response as a labelled array with fixed dimensions.

        Returns
        -------
        xarray.DataArray
            complex128, dims ``(rpm, response)`` (never squeezed): the
            complex amplitude of each response; coordinates ``rpm``,
            ``frequency_hz`` (Hz, along ``rpm``), ``response`` (in
            :attr:`response_names` order) and ``unit`` along ``response``
            (the SI unit of each, :meth:`response_unit`). ``attrs``:
            ``order``, ``excitation`` and ``excitation_unit``. Needs xarray.
        """
        xr = _require_xarray()
        names = list(self.response_names)
        values = np.stack([self.response(n) for n in names], axis=1) if names else np.zeros((len(self.rpm), 0), complex)
        array: "xarray.DataArray" = xr.DataArray(
            values,
            dims=("rpm", "response"),
            coords={
                "rpm": ("rpm", np.array(self.rpm, copy=True), {"units": "rpm"}),
                "frequency_hz": ("rpm", np.array(self.frequency_hz, copy=True), {"units": "Hz"}),
                "response": names,
                "unit": ("response", [self.response_unit(n) for n in names]),
            },
            name="order_response",
            attrs={
                "order": self.order,
                "excitation": self.excitation,
                "excitation_unit": self.excitation_unit,
                "units": "per response: the `unit` coordinate",
            },
        )
        return array

    def to_pandas(self) -> "pandas.DataFrame":
        """The response as a long table, as the CLI's ``order.csv``.

        Returns
        -------
        pandas.DataFrame
            The core's columns, in its order: ``rpm``, ``frequency_hz``,
            ``response`` (a categorical), ``magnitude`` (in the response's
            unit), ``phase_deg`` and ``unit`` (the response's SI unit, a
            categorical); one row per engine speed (outer) and response.
            ``.attrs`` holds ``excitation``, ``order`` and
            ``excitation_unit``.
        """
        pd = _require_pandas()
        columns: Dict[str, Any] = dict(self._inner.table())
        for name in ("response", "unit"):
            if name in columns:
                columns[name] = pd.Categorical(columns[name])
        df = pd.DataFrame(columns)
        df.attrs.update(
            excitation=self.excitation, order=self.order, excitation_unit=self.excitation_unit
        )
        return df

    def __len__(self) -> int:
        return len(self.rpm)

    def _repr_html_(self) -> str:
        """A notebook summary: each seat track's largest amplitude over the speeds."""
        rows = []
        for name in self.response_names:
            if not name.startswith("accel:seat."):
                continue
            values = np.abs(self.response(name))
            i = int(np.argmax(values))
            rows.append([name, f"{self.rpm[i]:g}", f"{values[i]:.5g}", self.response_unit(name)])
        header = ["response", "at rpm", "largest amplitude", "unit"]
        return f"<p>{html.escape(self.__repr__())}</p>" + _html_table("seat tracks", header, rows)

    def __repr__(self) -> str:
        rpm = self.rpm
        return (
            f"<shake.OrderResponse {self.excitation!r} order {self.order:g}, "
            f"{len(rpm)} speeds {rpm.min():g}..{rpm.max():g} rpm>"
        )


class TransferPaths(_Wrapper):
    """The transfer paths of one receiver's response through a body given
    by its FRFs: of an engine-order response (made by
    :meth:`OrderResponse.paths`: complex amplitudes against engine speed) or
    of a frequency response (made by :meth:`FrequencyResponse.paths`: per
    unit of one input, against frequency).

    Paths are ``(connector, direction)``: a mount or link and a VCS
    direction ``x``, ``y``, ``z``; :attr:`contribution` is each path's part
    of the receiver's acceleration (the body's FRF from that interface point
    to the receiver times the coupled interface force). The paths and
    :attr:`direct` (the road's own path through the suspensions, zero for an
    engine excitation) sum to :attr:`total`, the coupled response, exactly.
    Arrays have the speed or frequency first, are never squeezed and are
    read-only.
    """

    __slots__ = ()
    _inner: _shake.Paths
    _not_constructible = "TransferPaths are made by OrderResponse.paths() or FrequencyResponse.paths()"
    _immutable = "TransferPaths are immutable"

    @property
    def rpm(self) -> Optional[np.ndarray]:
        """``(n,)`` float64: engine speeds, rpm, of an order response's
        paths; ``None`` for a frequency response's."""
        return self._inner.rpm

    @property
    def frequency_hz(self) -> np.ndarray:
        """``(n,)`` float64, Hz."""
        return self._inner.frequency_hz

    @property
    def receiver(self) -> str:
        """The receiver's name."""
        return self._inner.receiver

    @property
    def input(self) -> Optional[str]:
        """The input of a frequency response's paths (a wheel or an
        excitation); ``None`` for an order response's."""
        return self._inner.input

    @property
    def unit(self) -> str:
        """Unit of the values: ``m/s^2`` (an order response; ``Pa`` for a
        microphone), or per unit input (``(m/s^2)/m``, ``(m/s^2)/N``,
        ``(m/s^2)/(N m)``; ``Pa/m``, ``Pa/N``, ``Pa/(N m)``)."""
        return self._inner.unit

    @property
    def paths(self) -> List[Tuple[str, str]]:
        """``(connector, direction)`` of each path: mounts, then links, each
        along x, y, z (VCS)."""
        return self._inner.paths

    @property
    def contribution(self) -> np.ndarray:
        """``(n, n_paths)`` complex128, :attr:`unit`: each path's part of the
        receiver's acceleration."""
        return self._inner.contribution

    @property
    def direct(self) -> np.ndarray:
        """``(n,)`` complex128, :attr:`unit`: the road's direct path (zero
        for an engine excitation)."""
        return self._inner.direct

    @property
    def total(self) -> np.ndarray:
        """``(n,)`` complex128, :attr:`unit`: the coupled receiver
        acceleration, the sum of the paths and the direct path."""
        return self._inner.total

    @property
    def interface_force(self) -> np.ndarray:
        """``(n, n_paths)`` complex128, N (per unit input for a frequency
        response): each connector's force on the body along the path's
        direction, coupled."""
        return self._inner.interface_force

    @property
    def blocked_force(self) -> np.ndarray:
        """``(n, n_paths)`` complex128, N: the same on a body held still
        (the source's own property; zero for a road input)."""
        return self._inner.blocked_force

    def _axis(self) -> np.ndarray:
        rpm = self.rpm
        return self.frequency_hz if rpm is None else rpm

    def ranked(self, at: Optional[float] = None) -> List[Tuple[str, str]]:
        """The paths, largest first.

        Parameters
        ----------
        at : float, optional
            Rank at this engine speed (rpm, an order response's paths) or
            frequency (Hz, a frequency response's), one of the grid's;
            default: by each path's peak over the grid.

        Returns
        -------
        list of (str, str)
            ``(connector, direction)``, largest first.

        Raises
        ------
        ValueError
            If ``at`` is not a point of the grid.
        """
        row = None
        if at is not None:
            at = _real_number(at, "at", "a real number")
            hits = np.flatnonzero(self._axis() == at)
            if hits.size == 0:
                raise ValueError(f"at: {at} is not a point of these paths' grid")
            row = int(hits[0])
        paths = self.paths
        return [paths[k] for k in self._inner.ranked(row)]

    def share_percent(self) -> np.ndarray:
        """Each path's share of the total: its part in phase with it.

        Returns
        -------
        numpy.ndarray
            ``(n, n_paths)`` float64, percent: ``100 Re(c conj(t)) / |t|^2``;
            with the direct path's share the shares sum to 100 (a negative
            share cancels).
        """
        return np.asarray(self._inner.share_percent()[:, :-1])

    def to_pandas(self) -> "pandas.DataFrame":
        """The paths as a long table, as the CLI's ``paths.csv``.

        Returns
        -------
        pandas.DataFrame
            Columns ``rpm`` (an order response's paths only),
            ``frequency_hz``, ``receiver``, ``input`` (a frequency
            response's only), ``path`` (the connector, ``direct`` or
            ``total``), ``direction``, ``real``, ``imag``, ``magnitude``,
            ``phase_deg``, ``share_percent`` and ``unit``; one row per grid
            point (outer) and path, then the direct path (a frequency
            response's) and the total.
        """
        pd = _require_pandas()
        n, n_paths = self.contribution.shape
        t = self.total
        extra = [] if self.rpm is not None else [self.direct]
        values = np.concatenate([self.contribution] + [v[:, None] for v in extra + [t]], axis=1)
        part_shares = self._inner.share_percent()
        if self.rpm is not None:
            part_shares = part_shares[:, :-1]  # no direct path in an order response
        shares = np.concatenate([part_shares, np.full((n, 1), 100.0)], axis=1)
        names = [p[0] for p in self.paths] + ["direct"] * len(extra) + ["total"]
        directions = [p[1] for p in self.paths] + [""] * (len(extra) + 1)
        width = len(names)
        flat = values.reshape(-1)
        columns: Dict[str, Any] = {}
        if self.rpm is not None:
            columns["rpm"] = np.repeat(self.rpm, width)
        columns["frequency_hz"] = np.repeat(self.frequency_hz, width)
        columns["receiver"] = self.receiver
        if self.input is not None:
            columns["input"] = self.input
        columns.update(
            path=pd.Categorical(names * n),
            direction=pd.Categorical(directions * n),
            real=flat.real,
            imag=flat.imag,
            magnitude=np.abs(flat),
            phase_deg=np.degrees(np.angle(flat)),
            share_percent=shares.reshape(-1),
            unit=self.unit,
        )
        return pd.DataFrame(columns)

    def __len__(self) -> int:
        return len(self.frequency_hz)

    def __repr__(self) -> str:
        what = f"{len(self)} speeds" if self.rpm is not None else f"{len(self)} frequencies, input {self.input!r}"
        return f"TransferPaths(receiver={self.receiver!r}, {what}, {len(self.paths)} paths)"
