"""The public classes and functions of :mod:`shake`: thin wrappers over the
compiled module :mod:`shake._shake`.

Each wrapper normalises its arguments (frequencies to a 1-D float64 array,
bands to a pair of floats), calls the core and wraps the result. There is
no physics here.
"""

from __future__ import annotations

import html
import importlib
import json
import numbers
import os
from typing import TYPE_CHECKING, Any, Dict, List, Mapping, NamedTuple, NoReturn, Optional, Tuple, Type, TypeVar, Union

import numpy as np

from . import _shake

if TYPE_CHECKING:  # pragma: no cover
    import pandas
    import xarray

    from ._ride import RideResponse, Road, TimeHistory
    from ._order import OrderResponse, TransferPaths
    from ._static import OperatingPoint, StaticResponse

__all__ = [
    "DEFAULT_PEAK_BAND_HZ",
    "EXAMPLES",
    "Comparison",
    "FrequencyResponse",
    "Model",
    "ModelWarning",
    "Modes",
    "Peak",
    "PowertrainModes",
    "compare",
]

#: Names of the built-in models, for :meth:`Model.example`.
EXAMPLES: Tuple[str, ...] = tuple(_shake.examples())

#: The engine-shake band, Hz: the default band of the CLI's peaks, and the
#: band the examples use (``band=shake.DEFAULT_PEAK_BAND_HZ``).
DEFAULT_PEAK_BAND_HZ: Tuple[float, float] = _shake.DEFAULT_PEAK_BAND_HZ

# --- argument normalisation -------------------------------------------------


def _real_vector(
    value: Any, argument: str, unit: str, described: Optional[str] = None
) -> np.ndarray:
    """``value`` as a contiguous 1-D float64 array (no copy if it is one).

    Raises TypeError for non-real data (strings, booleans, complex, objects):
    ``"<argument>: expected real numbers in <unit>, ..."``, and ValueError
    for anything but one dimension: ``"<argument>: expected <described>,
    ..."`` (default ``a 1-D array in <unit>``). Finiteness, sign and
    emptiness are checked by the core.
    """
    try:
        a = np.asarray(value)
    except (TypeError, ValueError) as e:  # ragged nested sequences
        raise ValueError(f"{argument}: cannot be read as a 1-D array ({e})") from None
    if a.dtype.kind not in "iuf":
        raise TypeError(
            f"{argument}: expected real numbers in {unit}, got an array of dtype {a.dtype}"
        )
    if a.ndim != 1:
        if described is None:
            described = f"a 1-D array in {unit}"
        raise ValueError(f"{argument}: expected {described}, got shape {a.shape}")
    return np.ascontiguousarray(a, dtype=np.float64)


def _frequencies(frequency_hz: Any, argument: str = "frequency_hz") -> np.ndarray:
    """``frequency_hz`` as a contiguous 1-D float64 array (no copy if it is
    one), checked by :func:`_real_vector` in Hz."""
    return _real_vector(frequency_hz, argument, "Hz", "a 1-D array of frequencies in Hz")


def _real_number(value: Any, argument: str, expected: str) -> float:
    """``value`` as a float: a real number, not a bool; TypeError
    ``"<argument>: expected <expected>, got <type>"`` otherwise. Finiteness
    and sign are checked by the core."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise TypeError(f"{argument}: expected {expected}, got {type(value).__name__}")
    return float(value)


def _band(band: Any) -> Optional[Tuple[float, float]]:
    """``None`` or a pair of real numbers ``(low, high)`` in Hz."""
    if band is None:
        return None
    try:
        lo, hi = band
    except (TypeError, ValueError):
        raise TypeError(f"band: expected (low, high) in Hz or None, got {band!r}") from None
    for x in (lo, hi):
        if isinstance(x, bool) or not isinstance(x, numbers.Real):
            raise TypeError(f"band: expected real numbers (low, high) in Hz, got {band!r}")
    return (float(lo), float(hi))


def _optional_hz(value: Any, argument: str) -> Optional[float]:
    """``None`` or a real number in Hz as a float (finiteness and sign are
    checked by the core)."""
    if value is None:
        return None
    return _real_number(value, argument, "a frequency in Hz (a real number) or None")


def _name(value: Any, argument: str) -> str:
    if not isinstance(value, str):
        raise TypeError(f"{argument}: expected a name (str), got {type(value).__name__}")
    return value


def _flag(value: Any, argument: str) -> bool:
    """``value`` as a bool; only ``True``/``False`` (or numpy booleans) are
    accepted, so that ``parallel="no"`` is an error rather than true."""
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    raise TypeError(f"{argument}: expected True or False, got {value!r}")


# JSON has no NaN or infinity; YAML 1.2, which the core reads, spells them
# .nan, .inf and -.inf. Non-finite numbers in a dict are written as marker
# strings, then the markers are replaced, so the core reports them as
# "must be a finite number" with the field's path. numpy scalars become
# Python numbers first (a float32 NaN too); an integer beyond the range of
# a double is reported here, with the same path syntax as the core's.
_NON_FINITE = {"nan": ".nan", "inf": ".inf", "-inf": "-.inf"}
_MARKER = "\u0000shake:{}\u0000"
_FLOAT_MAX = float(np.finfo(np.float64).max)


def _mark_non_finite(value: Any, path: str = "") -> Any:
    if isinstance(value, dict):
        return {
            k: _mark_non_finite(v, f"{path}.{k}" if path else str(k)) for k, v in value.items()
        }
    if isinstance(value, np.ndarray):
        value = value.tolist()
    if isinstance(value, (list, tuple)):
        return [_mark_non_finite(v, f"{path}[{i}]") for i, v in enumerate(value)]
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, int) and not isinstance(value, bool) and abs(value) > _FLOAT_MAX:
        from . import ModelError

        raise ModelError(
            f"{path}: out of range: |value| must be at most {_FLOAT_MAX:.4g}, "
            f"got an integer of {len(str(abs(value)))} digits",
            path,
        )
    if isinstance(value, float) and not np.isfinite(value):
        return _MARKER.format(repr(float(value)))
    return value


def _model_json(d: Dict[str, Any]) -> str:
    text = json.dumps(_mark_non_finite(d), default=_json_default, allow_nan=False)
    for key, yaml in _NON_FINITE.items():
        text = text.replace(json.dumps(_MARKER.format(key)), yaml)
    return text


def _json_default(value: Any) -> Any:
    """Values that are not numbers, strings, lists or dicts are an error."""
    raise TypeError(
        f"model dict: {type(value).__name__} values are not allowed; use numbers, "
        "strings, lists and dicts"
    )


def _require(module: str, needed_by: str, package: str, extra: str) -> Any:
    """Imports the optional `module`, or says which call needs it and how to install it."""
    try:
        return importlib.import_module(module)
    except ImportError:  # pragma: no cover - depends on the environment
        raise ImportError(
            f"{needed_by} needs {package}: pip install {package} "
            f"(or install the package with its extra, 'engine-shake[{extra}]')"
        ) from None


def _require_pandas() -> Any:
    return _require("pandas", "to_pandas()", "pandas", "pandas")


def _html_table(caption: str, header: List[str], rows: List[List[str]]) -> str:
    """A small HTML table for notebooks, every cell escaped (names are user data)."""
    esc = html.escape
    head = "".join(f"<th>{esc(h)}</th>" for h in header)
    body = "".join("<tr>" + "".join(f"<td>{esc(c)}</td>" for c in row) + "</tr>" for row in rows)
    return f"<table><caption>{esc(caption)}</caption><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def _require_xarray() -> Any:
    return _require("xarray", "to_xarray()", "xarray", "xarray")


# --- Model ---------------------------------------------------------------------


_W = TypeVar("_W", bound="_Wrapper")


class ModelWarning(UserWarning):
    """A valid model that looks implausible, most often from a unit slip:
    a radius of gyration far from the mounts' spread (inertia in kg m^2 in
    a millimetre file), powertrain modes outside 1 to 300 Hz, a loss factor
    far below rubber's. Issued once per message when a model is made; the
    list is :attr:`Model.warnings`. Also issued by
    :meth:`Model.frequency_response` when its frequencies leave the data
    range of a measured table that holds its end values
    (``extrapolate: hold``): the response there rests on an assumption.
    """


def _warn_implausible(inner: Any) -> Any:
    """Issues a :class:`ModelWarning` per plausibility warning of ``inner``."""
    import warnings

    for w in inner.plausibility_warnings:
        warnings.warn(w, ModelWarning, stacklevel=3)
    return inner


class _Wrapper:
    """Base of the package's classes: a thin, immutable wrapper of one object
    of the Rust module, made only by the package's own factories."""

    __slots__ = ("_inner",)
    _inner: Any  # the object of shake._shake
    _not_constructible = ""
    _immutable = ""

    def __init__(self) -> None:
        raise TypeError(self._not_constructible)

    @classmethod
    def _wrap(cls: Type[_W], inner: Any, **slots: Any) -> _W:
        """A new wrapper of ``inner``; ``slots`` sets a subclass's own slots."""
        obj = object.__new__(cls)
        object.__setattr__(obj, "_inner", inner)
        for name, value in slots.items():
            object.__setattr__(obj, name, value)
        return obj

    def __setattr__(self, name: str, value: Any) -> NoReturn:
        raise AttributeError(self._immutable)


class Model(_Wrapper):
    """A validated full-vehicle engine-shake model.

    Make one with :meth:`from_yaml`, :meth:`from_yaml_str`, :meth:`example`
    or :meth:`from_dict`; a model is immutable. To vary a parameter, edit
    :meth:`to_dict` and build a new model with :meth:`from_dict`.

    The degrees of freedom, in order: ``powertrain.x, y, z, rx, ry, rz``,
    ``body.z, rx, ry``, ``wheel.<name>.z`` per wheel, ``mount.<name>.fluid``
    per hydraulic mount. The inputs are the road displacements under the
    wheels, in file order, then the excitations of the file's
    ``excitations:`` list (torques and forces on the powertrain).

    Models compare equal when their model files are equal, and pickle
    (as their YAML text).

    Examples
    --------
    >>> import shake
    >>> m = shake.Model.example("sedan-hem")
    >>> m.name, len(m.dof_names), m.input_names
    ('sedan-hem', 14, ['LF', 'RF', 'LR', 'RR'])
    >>> m.mount_names, m.seat_track_names
    (['right', 'left', 'front', 'rear'], ['driver'])
    """

    __slots__ = ()
    _inner: _shake.Model
    _not_constructible = (
        "make a Model with Model.from_yaml(path), Model.from_yaml_str(text), "
        "Model.example(name) or Model.from_dict(d)"
    )
    _immutable = "Model is immutable: edit to_dict() and use Model.from_dict()"

    # constructors

    @classmethod
    def from_yaml(cls, path: Union[str, "os.PathLike[str]"]) -> "Model":
        """Read and validate a model file.

        Parameters
        ----------
        path : str or os.PathLike
            A YAML 1.2 model file (every field is described in the
            repository's docs/model-file.md).

        Returns
        -------
        Model

        Raises
        ------
        ModelError
            If the file is not a valid model, not UTF-8 text or too large
            for a model file. The message starts with the file name and
            names the field path and line.
        OSError
            If the file cannot be opened (e.g. ``FileNotFoundError``).
        """
        return cls._wrap(_warn_implausible(_shake.Model.from_path(os.fsdecode(path))))

    @classmethod
    def from_yaml_str(cls, text: str) -> "Model":
        """Parse and validate a model from YAML 1.2 (or JSON) text.

        Parameters
        ----------
        text : str
            The model file's text.

        Returns
        -------
        Model

        Raises
        ------
        ModelError
            If the text is not a valid model; the message names the field
            path and line (also ``.path``, ``.line``, ``.column``).
        """
        return cls._wrap(_warn_implausible(_shake.Model.from_yaml_str(_name(text, "text"))))

    @classmethod
    def example(cls, name: str) -> "Model":
        """A built-in model.

        Parameters
        ----------
        name : str
            One of :data:`shake.EXAMPLES`: ``"sedan-hem"`` (14 DOF, a
            hydraulic mount on the right) or ``"sedan-rubber"`` (the same car
            with that mount's main rubber only, 13 DOF), whose rubber is
            viscously damped as in the paper; or ``"sedan-hem-hysteretic"``
            and ``"sedan-rubber-hysteretic"``, the same cars with the rubber
            damped by a loss factor of 0.12 (the comparison depends on it:
            the repository's README, "Rubber damping decides the
            comparison"); or ``"sedan-hem-i4"``, ``"sedan-hem"`` with its
            inline-four engine given by the crank train (the engine
            ``"i4"``: ``order_response(..., excitations={"i4": (1.0, 0.0)})``).

        Returns
        -------
        Model

        Raises
        ------
        ValueError
            If there is no built-in model of that name.
        """
        return cls._wrap(_shake.Model.example(_name(name, "name")))

    @classmethod
    def from_dict(cls, d: Dict[str, Any]) -> "Model":
        """Build a model from a dict of the model file's fields.

        The inverse of :meth:`to_dict`; numpy numbers and arrays are accepted
        as values.

        Parameters
        ----------
        d : dict
            Fields as in the model file, e.g. ``{"name": ..., "body": {...}, ...}``.

        Returns
        -------
        Model

        Raises
        ------
        ModelError
            If the fields do not make a valid model (including numbers that
            are not finite or beyond the range of a float64); the message
            names the field path (there is no line: a dict has no text).
        TypeError
            If a value is not a number, string, list or dict.

        Examples
        --------
        >>> import shake
        >>> d = shake.Model.example("sedan-hem").to_dict()
        >>> d["mounts"][0]["hydraulic"]["track_damping"] *= 2
        >>> more_damped = shake.Model.from_dict(d)
        >>> more_damped == shake.Model.example("sedan-hem")
        False
        """
        if not isinstance(d, dict):
            raise TypeError(f"from_dict: expected a dict, got {type(d).__name__}")
        return cls._wrap(_warn_implausible(_shake.Model.from_json(_model_json(d))))

    # conversions

    def to_dict(self) -> Dict[str, Any]:
        """The model file as a dict of plain Python values (a fresh copy).

        Returns
        -------
        dict
            The fields of the model file as :meth:`to_yaml` writes them:
            optional fields that the model leaves at their defaults (for
            example a mount's ``axes``) are omitted. The round trip is exact:
            ``Model.from_dict(m.to_dict()) == m``.
        """
        d: Dict[str, Any] = json.loads(self._inner.to_json())
        return d

    def to_yaml(self) -> str:
        """The model file as YAML text; :meth:`from_yaml_str` reads it back.

        It is the model as understood: SI units, VCS axes, inertia about
        the CoG, mount axes as u and w, whatever units and axes the file was
        written in; every number reads back as a number in YAML 1.1 parsers
        (PyYAML) too.

        Returns
        -------
        str
        """
        return self._inner.to_yaml()

    # labels

    @property
    def name(self) -> str:
        """Model name, from the file's ``name`` field."""
        return self._inner.name

    @property
    def dof_names(self) -> List[str]:
        """Degree-of-freedom names in matrix order, e.g. ``"body.z"``."""
        return self._inner.dof_names

    @property
    def input_names(self) -> List[str]:
        """Input names, in input order: the wheels (road inputs), then the
        excitations of the model file's ``excitations:`` list."""
        return self._inner.input_names

    @property
    def excitation_names(self) -> List[str]:
        """Names of the model's excitations (torques and forces on the
        powertrain), in file order; empty when the file has none. An engine
        given by its crank train appears as its six inputs
        (``"<name>.fx"`` .. ``"<name>.mz"``)."""
        return self._inner.excitation_names

    @property
    def engine_names(self) -> List[str]:
        """Names of the engines given by their crank trains (``engine:`` in
        the model file's ``excitations:``), in file order."""
        return self._inner.engine_names

    @property
    def load_names(self) -> List[str]:
        """What an order analysis can name: the engines and the excitations
        that are no engine's, in file order."""
        return self._inner.load_names

    @property
    def seat_track_names(self) -> List[str]:
        """Seat-track names, in file order."""
        return self._inner.seat_track_names

    @property
    def mount_names(self) -> List[str]:
        """Engine-mount names, in file order."""
        return self._inner.mount_names

    @property
    def hydraulic_mount_names(self) -> List[str]:
        """Names of the hydraulic mounts, in file order."""
        return self._inner.hydraulic_mount_names

    @property
    def warnings(self) -> List[str]:
        """What looks implausible in this valid model, one line each, e.g.
        ``"mounts: the powertrain's mode(s) on its mounts at 2.4e+04 Hz lie
        outside 1.0 to 300.0 Hz ..."``; each was issued as a
        :class:`ModelWarning` when the model was made. Empty for the
        built-in examples.
        """
        return list(self._inner.plausibility_warnings)

    @property
    def notes(self) -> List[str]:
        """What loading the model adjusted without an error, one line each.

        For example mount axes given as rounded direction cosines and
        re-orthogonalised: ``"mounts[1].axes: u re-orthogonalised to w:
        |u . w| was 1.72e-5 ... (line 30)"``. Empty for exact data.
        """
        return self._inner.notes

    # analysis

    def matrices(self) -> Dict[str, np.ndarray]:
        """The real system matrices of ``M q'' + C q' + K q = K_u z + C_u z' + F_u p``.

        Returns
        -------
        dict of str to numpy.ndarray
            Fresh C-ordered float64 arrays: ``"M"`` (kg, kg m^2),
            ``"C"`` (N s/m) and ``"K"`` (N/m), each ``(n_dof, n_dof)``;
            ``"Ku"`` (N/m), ``"Cu"`` (N s/m) and ``"Fu"`` (the generalized
            force per unit excitation, N or N m per N or N m), each
            ``(n_dof, n_inputs)``: the road columns of ``Ku`` and ``Cu`` and
            the excitation columns of ``Fu`` are the non-zero ones.
            Rows and columns follow :attr:`dof_names` and :attr:`input_names`.
        """
        return self._inner.matrices()

    def natural_frequencies(self) -> np.ndarray:
        """Undamped natural frequencies of the whole model.

        Returns
        -------
        numpy.ndarray
            ``(n_dof,)`` float64, Hz, ascending.
        """
        return self._inner.natural_frequencies()

    def modes(self, at_hz: Optional[float] = None, consistent: bool = False) -> "Modes":
        """Undamped and damped modes of the whole model.

        Undamped: ``K phi = w^2 M phi``, shapes mass-normalised
        (``phi^T M phi = I``), ascending frequency. Damped: the eigenvalues
        of the first-order form with ``C``; each undamped mode carries the
        damped mode whose shape resembles it most (mass-weighted MAC).
        Hydraulic mounts take part through their fluid DOFs. Mounts with a
        loss factor or a measured table (docs/model-file.md) enter with
        their static stiffness by default, their storage stiffness at
        ``at_hz``, or each mode at its own frequency (``consistent``); at a
        frequency ``f > 0`` their loss adds the viscous equivalent
        ``Im k* / (2 pi f)`` to ``C``.

        Parameters
        ----------
        at_hz : float, optional
            Reference frequency of the frequency-dependent mounts' stiffness,
            Hz, finite and >= 0; default ``None``: static.
        consistent : bool, optional
            Each mode at its own frequency: ``f = F(K(f))`` iterated until it
            converges (:attr:`Modes.iterations`); default False. Not with
            ``at_hz``.

        Returns
        -------
        Modes

        Raises
        ------
        ValueError
            If ``at_hz`` is NaN, infinite, negative or outside a measured
            table's range, or given with ``consistent``.
        SolveError
            If an eigenvalue iteration or a consistent mode does not converge.

        Examples
        --------
        >>> import shake
        >>> md = shake.Model.example("sedan-hem").modes()
        >>> md.shapes.shape, md.names[0]
        ((14, 14), 'body bounce 61%')
        >>> print(" ".join(f"{f:.2f}" for f in md.frequency_hz[:4]))
        1.22 1.50 1.71 5.90
        """
        return Modes._wrap(
            self._inner.modes(_optional_hz(at_hz, "at_hz"), _flag(consistent, "consistent"))
        )

    def static(
        self,
        gravity: bool = True,
        torque: float = 0.0,
        load_cases: Any = None,
        *,
        acceleration: Optional[Any] = None,
        full_vehicle: bool = False,
    ) -> "StaticResponse":
        """Static equilibrium: where the powertrain sits on its mounts and
        what each mount carries (docs/statics.md of the repository).

        The cases, in order: gravity alone (1 g along -Z; with ``gravity``),
        then gravity plus ``torque`` about the crank axis (when ``torque``
        is not 0; N m, positive about ``powertrain.crank_axis``: a drive
        torque, an engine torque times the gear ratio), then each load case
        of the model file's ``load_cases:`` named in ``load_cases`` (a list
        of names, or ``True`` for all of them: :attr:`load_case_names`).
        ``acceleration`` (m/s^2, VCS; braking at 0.6 g is
        ``(-6.0, 0.0, -9.81)``: X is rearward) replaces gravity. The body is
        held unless ``full_vehicle`` (the whole vehicle on its tyres). A
        hydraulic mount takes its static rate ``K*(0)``; a mount axis with a
        ``static_curve`` follows it (Newton's method), and a case past a
        stop issues a :class:`StaticWarning`.

        Parameters
        ----------
        gravity : bool, default True
            Include the weight (1 g along -Z).
        torque : float, default 0.0
            N m about the crank axis, added to the field in a case of its own.
        load_cases : list of str or True, optional
            The model file's load cases to solve, in order (``True``: all).
        acceleration : (float, float, float), optional
            m/s^2, VCS: the whole acceleration field instead of gravity.
        full_vehicle : bool, default False
            The whole vehicle on its tyres instead of the body held.

        Returns
        -------
        StaticResponse
            Fixed axes (cases, mounts, u v w), ``to_pandas()``.

        Raises
        ------
        ShakeError
            (a SolveError) when the mounts do not hold the powertrain in
            some direction; ValueError for a number that is not finite.
        """
        from ._static import _static

        return _static(self._inner, gravity, torque, load_cases, acceleration, full_vehicle)

    def at_operating_point(self, case: str = "gravity") -> "Model":
        """This model with its mounts linearised at a static equilibrium
        (docs/statics.md of the repository): each mount axis with a
        ``static_curve`` takes its dynamic rate at the deflection of
        ``case`` (the curve's slope times ``dynamic_ratio``, or its
        ``dynamic_rate`` table at the preload), the body held. Every
        analysis of the returned model (frequency response, modes, orders,
        ride, studies) uses those rates.

        Parameters
        ----------
        case : str, default "gravity"
            ``"gravity"``, or ``"drive:<name>"`` with a load case of the
            model file (:attr:`load_case_names`).

        Returns
        -------
        Model
            The linearised model; its :attr:`operating_point` says where
            and what each rate became. It pickles as its model file (the
            rates, not the record of where they came from).

        Raises
        ------
        ValueError
            (a ShakeError) for a case the model lacks, or a model without
            a static curve; a SolveError where there is no equilibrium.
        """
        from ._static import _at_operating_point

        return Model._wrap(_at_operating_point(self._inner, case))

    @property
    def operating_point(self) -> "Optional[OperatingPoint]":
        """Where this model's mounts were linearised (:meth:`at_operating_point`),
        or None: the case, a one-line description, the static warnings and
        one :class:`OperatingRate` per mount axis with a static curve."""
        from ._static import _operating_point

        return _operating_point(self._inner)

    @property
    def load_case_names(self) -> List[str]:
        """Names of the model file's static load cases (``load_cases:``), in order."""
        return self._inner.load_case_names

    def powertrain_modes(
        self, at_hz: Optional[float] = None, consistent: bool = False
    ) -> "PowertrainModes":
        """Modes of the powertrain mounting system: the powertrain on its
        mounts with the body held fixed.

        The fluid DOFs of hydraulic mounts are condensed out of the mount
        stiffness, statically or at a reference frequency (then the real,
        storage, part of the condensed dynamic stiffness is used); measured
        and loss-factor mounts give their static or storage stiffness the
        same way. The modes are undamped.

        Parameters
        ----------
        at_hz : float, optional
            Reference frequency of the mount stiffness, Hz, finite and >= 0;
            default ``None``: static stiffness (``w -> 0``). Without
            hydraulic or measured mounts the stiffness does not depend on it.
        consistent : bool, optional
            Each mode at its own frequency (fixed-point iteration on the
            mount stiffness, :attr:`PowertrainModes.iterations`); default
            False. Not with ``at_hz``.

        Returns
        -------
        PowertrainModes

        Raises
        ------
        ValueError
            If ``at_hz`` is NaN, infinite, negative or outside a measured
            table's range, or given with ``consistent``.
        TypeError
            If ``at_hz`` is not a real number or None.
        SolveError
            If a consistent mode does not converge.

        Examples
        --------
        >>> import shake
        >>> pm = shake.Model.example("sedan-hem").powertrain_modes()
        >>> print(" ".join(f"{f:.3f}" for f in pm.frequency_hz))
        5.905 6.951 8.031 8.183 9.842 12.768
        >>> pm.names[pm.roll_mode], pm.torque_roll_axis.round(3).tolist()
        ('powertrain roll 57% + powertrain bounce 36%', [0.069, 0.997, 0.043])
        """
        return PowertrainModes._wrap(
            self._inner.powertrain_modes(
                _optional_hz(at_hz, "at_hz"), _flag(consistent, "consistent")
            )
        )

    def hydraulic_mount_stiffness(self, name: str, frequency_hz: Any) -> np.ndarray:
        """Axial dynamic stiffness of a hydraulic mount with the body held fixed.

        ``K*(w) = k_w + j w c_w + k1 - (k1 a)^2 / ((k1 + k2) a^2 - w^2 m_i + j w b_i)``
        for the lumped model; for a mount given by ``hydraulic_table``, its
        measured table, ``k'(f) (1 + j tan delta(f))`` interpolated by PCHIP
        (frequencies outside the table are a ValueError unless it holds).

        Parameters
        ----------
        name : str
            A name from :attr:`hydraulic_mount_names`.
        frequency_hz : array_like
            1-D, finite, >= 0, Hz.

        Returns
        -------
        numpy.ndarray
            ``(n_freq,)`` complex128, N/m: storage stiffness + j loss stiffness.

        Raises
        ------
        ValueError
            For an unknown or non-hydraulic mount, or bad frequencies.
        TypeError
            For non-numeric frequencies or a non-str name.
        """
        return self._inner.hydraulic_mount_stiffness(
            _name(name, "name"), _frequencies(frequency_hz)
        )

    def frequency_response(
        self, frequency_hz: Any, *, parallel: bool = True, mount_forces: bool = True
    ) -> "FrequencyResponse":
        """The response to unit road displacement under each wheel.

        The sweep runs in Rust with the GIL released; other Python threads
        keep running and may sweep at the same time.

        Parameters
        ----------
        frequency_hz : array_like
            1-D, non-empty, finite, >= 0, Hz, in any order (peaks need them
            ascending).
        parallel : bool, default True
            Spread the frequencies over all cores. The results are identical
            to a serial sweep.
        mount_forces : bool, default True
            Also compute the force of each mount on the body. With False the
            result has no mount outputs (``mount_names`` empty,
            ``mount_force`` of shape ``(n_freq, 0, 3, n_inputs)``) and every
            other output is identical, for less work per frequency.

        Returns
        -------
        FrequencyResponse

        Raises
        ------
        ValueError
            For NaN, infinite or negative frequencies, an empty or non-1-D array.
        TypeError
            For non-numeric frequencies.
        SolveError
            If the dynamic stiffness is singular at a frequency.
        MemoryError
            If the result does not fit in memory (nothing is swept).
        KeyboardInterrupt
            On Ctrl-C during the sweep, promptly (signals are checked every
            50 ms in the main thread).

        Examples
        --------
        >>> import numpy as np, shake
        >>> r = shake.Model.example("sedan-rubber").frequency_response(np.arange(1.0, 30.0, 0.5))
        >>> r.displacement.shape, r.displacement.dtype
        ((58, 13, 4), dtype('complex128'))
        """
        mount_forces = _flag(mount_forces, "mount_forces")
        f = _frequencies(frequency_hz)
        import warnings

        for w in self._inner.outside_data(f):
            warnings.warn(w, ModelWarning, stacklevel=2)
        inner = self._inner.frequency_response(f, _flag(parallel, "parallel"), mount_forces)
        r = FrequencyResponse._wrap(inner)
        object.__setattr__(r, "_source", (self, mount_forces))
        return r

    def ride(
        self,
        road: Union["Road", str],
        speed_kmh: float,
        frequency_hz: Any = None,
        coherence: str = "isotropic",
        *,
        parallel: bool = True,
    ) -> "RideResponse":
        """The ride on a road at one speed: input cross-spectral matrix,
        output PSDs, RMS and ISO 2631-1 weighted RMS.

        Wheel ``i`` sees the profile of its line at road position
        ``v t - x_i``; the wheels' input cross-spectral matrix is
        ``S_ij(f) = G(f) g(f / v, |y_i - y_j|) exp(-j 2 pi f (x_i - x_j) / v)``
        and a response's PSD ``h S h^H`` (repository docs/ride.md). The FRF
        sweep runs with the GIL released (Ctrl-C stops it).

        Parameters
        ----------
        road : Road or str
            A spectral road (not a measured profile), or an ISO 8608 class
            name, ``"A"`` .. ``"H"`` (:meth:`Road.iso8608`).
        speed_kmh : float
            Vehicle speed, km/h, > 0.
        frequency_hz : array_like, optional
            1-D, at least two, strictly increasing, finite, >= 0, Hz; it
            must reach into the road's band at this speed. Default: the
            CLI's grid (``shake-cli ride``), 0.4 to 100 Hz every 0.05 Hz,
            which covers the band of the seat weightings (see
            :meth:`RideResponse.band_coverage`): ``m.ride("C", 60)`` is
            ``shake-cli ride MODEL --road C --speed-kmh 60``.
        coherence : str, default "isotropic"
            Lateral coherence of the left and right lines: ``"isotropic"``,
            ``"correlated"`` or ``"independent"`` (:data:`shake.COHERENCES`).
        parallel : bool, default True
            Sweep the FRFs on all cores (same results as serial).

        Returns
        -------
        RideResponse

        Raises
        ------
        ValueError
            For a bad speed, grid or coherence, a measured profile, or a grid
            entirely outside the road's band.
        TypeError
            If ``road`` is not a :class:`Road` or for non-numeric arguments.
        SolveError
            If the dynamic stiffness is singular at a frequency.
        KeyboardInterrupt
            On Ctrl-C during the sweep.

        Examples
        --------
        >>> import numpy as np, shake
        >>> m = shake.Model.example("sedan-hem")
        >>> r = m.ride(shake.Road.iso8608("C"), 60.0, np.arange(0.4, 100.0001, 0.05))
        >>> r.input_psd.shape, r.seat_track_psd.shape
        ((1993, 4, 4), (1993, 1))
        >>> m.ride("C", 60).seat_track_psd.shape  # the CLI's defaults
        (1993, 1)
        """
        from ._ride import ride

        return ride(self, road, speed_kmh, frequency_hz, coherence, _flag(parallel, "parallel"))

    def ride_time_history(
        self,
        road: "Road",
        speed_kmh: float,
        duration_s: float,
        dt_s: float,
        seed: int = 0,
        coherence: str = "isotropic",
    ) -> "TimeHistory":
        """The response time history on a road at one speed: a random
        realisation of a spectral road (reproducible from ``seed``) or a
        measured profile, through the FRFs on the FFT grid. Solved in Rust
        with the GIL released; Ctrl-C stops it, and a record too long for
        memory raises MemoryError before any work.

        Parameters
        ----------
        road : Road
            A spectral road (a random realisation is drawn) or a measured
            profile (which must be at least as long as the wheelbase plus
            ``speed * duration_s``).
        speed_kmh : float
            Vehicle speed, km/h, > 0.
        duration_s : float
            Length of the record, s, > 0.
        dt_s : float
            Time step, s, > 0 (``duration_s / dt_s`` samples, capped by the core).
        seed : int, default 0
            Seed of the random realisation (ignored for a profile).
        coherence : str, default "isotropic"
            Lateral coherence of the random realisation's two lines.

        Returns
        -------
        TimeHistory

        Raises
        ------
        ValueError
            For a bad speed, duration, time step, seed or coherence, or a
            profile too short for the record.
        TypeError
            If ``road`` is not a :class:`Road` or for non-numeric arguments.
        """
        from ._ride import ride_time_history

        return ride_time_history(self, road, speed_kmh, duration_s, dt_s, seed, coherence)

    def order_response(
        self,
        rpm: Any,
        order: float = 2.0,
        amplitude: Any = None,
        excitation: Optional[str] = None,
        *,
        excitations: Optional[Mapping[str, Any]] = None,
    ) -> "OrderResponse":
        """The response to an engine excitation against engine speed.

        At each engine speed the excitation acts at the engine-order
        frequency ``f = order * rpm / 60`` Hz with the amplitude given; every
        response is its complex amplitude there, in the response's SI unit
        (seat-track acceleration in m/s^2, mount forces in N). Solved in Rust
        with the GIL released (Ctrl-C stops it).

        Parameters
        ----------
        rpm : array_like
            1-D engine speeds, rpm, finite and > 0, ascending.
        order : float, default 2.0
            Engine order, > 0 (2: the second order of a four-cylinder engine).
        amplitude : float or table, optional
            The excitation's amplitude, N m for a torque and N for a force: a
            real number (the same at every speed), or a table against engine
            speed, interpolated linearly: a pair ``(rpm, amplitude)`` of 1-D
            arrays or an ``(n, 2)`` array of rows ``[rpm, amplitude]``. A
            table must cover every speed of ``rpm``. For an engine given by
            its crank train, a factor on its own forces, moments and gas
            torque. Default: 60 N m for a torque, 1 for an engine.
        excitation : str, optional
            A name from :attr:`load_names` (or :attr:`excitation_names`).
            Default: the model's only excitation or engine, or a unit torque
            about the powertrain's crank axis named ``"crank_torque"`` when
            the model has none.
        excitations : mapping, optional
            Several excitations at once, summed coherently at the order:
            ``{name: (amplitude, phase_deg)}`` (or ``{name: amplitude}``,
            phase 0), each amplitude as ``amplitude`` above, each phase in
            degrees at the order; e.g. an inline four's second-order torque
            and shaking force ``{"crank": (60.0, 0.0), "shaking": (250.0,
            90.0)}``. Replaces ``amplitude`` and ``excitation`` (give
            ``excitation`` or ``excitations``, not both).

        Returns
        -------
        OrderResponse

        Raises
        ------
        ValueError
            For speeds or an order that are not finite and > 0, a table that
            does not cover the speeds, an unknown excitation, or no
            ``excitation`` given for a model with several.
        TypeError
            For arguments of the wrong type.
        SolveError
            If the dynamic stiffness is singular at an order frequency.

        Examples
        --------
        >>> import numpy as np, shake
        >>> o = shake.Model.example("sedan-hem").order_response(np.arange(600.0, 3001.0, 10.0))
        >>> o.excitation, float(o.frequency_hz[15]), o.resultant_force.shape
        ('crank_torque', 25.0, (241, 3))
        """
        from ._order import _order_response

        return _order_response(self._inner, rpm, order, amplitude, excitation, excitations)

    # Python protocol

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Model):
            return NotImplemented
        return self._inner == other._inner

    __hash__ = None  # type: ignore[assignment]  # equality is by value; models are not dict keys

    def __reduce__(self) -> Tuple[Any, ...]:
        return (type(self).from_yaml_str, (self.to_yaml(),))

    def __repr__(self) -> str:
        return (
            f"<shake.Model {self.name!r}: {len(self.dof_names)} DOF, "
            f"{len(self.mount_names)} mounts ({len(self.hydraulic_mount_names)} hydraulic), "
            f"{len(self.input_names) - len(self.excitation_names)} wheels"
            + (f", {len(self.excitation_names)} excitations>" if self.excitation_names else ">")
        )

    def _repr_html_(self) -> str:
        """A notebook summary: the model and its mounts (SI units, VCS)."""
        summary = html.escape(self.__repr__())
        rows = [[name, "hydraulic" if name in self.hydraulic_mount_names else "rubber"] for name in self.mount_names]
        return f"<p>{summary}</p>" + _html_table("mounts", ["mount", "kind"], rows)


# --- FrequencyResponse -----------------------------------------------------------


class Peak(NamedTuple):
    """A peak of one response for one input, refined off the grid.

    Attributes
    ----------
    frequency_hz : float
        Peak frequency, Hz, to about 1e-7 Hz.
    magnitude : float
        ``|H|`` at the peak, in the response's unit.
    at_band_edge : bool
        True when the maximum is at an edge of the band (no resonance inside).
    """

    frequency_hz: float
    magnitude: float
    at_band_edge: bool


class FrequencyResponse(_Wrapper):
    """A model's response to unit road displacement under each wheel.

    Every array has the frequency first and the input last, and no axis is
    ever squeezed: ``(n_freq, n_outputs, n_inputs)``. The arrays are
    read-only views of the result (no copy); use ``.copy()`` for a writable
    one. Made by :meth:`Model.frequency_response`.

    Response names, as in the CLI's ``frf.csv``: ``disp:<dof>``,
    ``accel:<dof>``, ``accel:seat.<seat track>``; per mount its force on
    the body ``force:mount.<mount>.<x|y|z>`` (VCS) and ``.<u|v|w>`` (its own
    axes), ``moment:mount.<mount>.<x|y|z>`` (a mount with rotational
    rates), ``deflection:mount.<mount>.<u|v|w>`` (powertrain side minus body
    side, m) and ``isolation:mount.<mount>.<u|v|w>`` (active over passive
    side acceleration, a complex ratio: ``20 log10 |.|`` is the isolation in
    dB; only with a body); per link ``force:link.<link>.<x|y|z|u>`` and
    ``deflection:link.<link>.u``; the resultant on the body
    ``force:body.resultant.<x|y|z>`` and ``moment:body.resultant.<x|y|z>``
    (about its centre of gravity). E.g. ``accel:seat.driver``,
    ``disp:body.z``, ``force:mount.right.w``. docs/theory.md, "Mount and
    link responses", states each.

    Immutable: ``copy.copy`` and ``copy.deepcopy`` return the object itself
    (as for a tuple). It pickles as its model, frequencies and
    ``mount_forces``; unpickling sweeps again, which gives the same numbers
    bit for bit (the sweep is deterministic, serial or parallel).
    """

    __slots__ = ("_source",)
    _inner: _shake.FrequencyResponse
    _source: Tuple[Model, bool]  # the model swept and mount_forces, for pickling
    _not_constructible = "a FrequencyResponse is made by Model.frequency_response()"
    _immutable = "FrequencyResponse is immutable"

    @property
    def frequency_hz(self) -> np.ndarray:
        """``(n_freq,)`` float64, Hz, as given."""
        return self._inner.frequency_hz

    @property
    def displacement(self) -> np.ndarray:
        """``(n_freq, n_dof, n_inputs)`` complex128: DOF displacement per
        metre of road input, m/m (rad/m for rotations)."""
        return self._inner.displacement

    @property
    def acceleration(self) -> np.ndarray:
        """``(n_freq, n_dof, n_inputs)`` complex128: ``-w^2 displacement``,
        (m/s^2)/m ((rad/s^2)/m for rotations). Formed from the displacement
        on each access (a new read-only array): keep it in a variable when
        used repeatedly."""
        return self._inner.acceleration

    @property
    def seat_track_acceleration(self) -> np.ndarray:
        """``(n_freq, n_seat_tracks, n_inputs)`` complex128: vertical
        acceleration of each seat track, (m/s^2)/m."""
        return self._inner.seat_track_acceleration

    @property
    def mount_force(self) -> np.ndarray:
        """``(n_freq, n_mounts, 3, n_inputs)`` complex128: force of each
        mount on the body, VCS x, y, z, N/m."""
        return self._inner.mount_force

    @property
    def hydraulic_stiffness(self) -> np.ndarray:
        """``(n_freq, n_hydraulic_mounts)`` complex128: axial dynamic
        stiffness of each hydraulic mount with the body held fixed, N/m."""
        return self._inner.hydraulic_stiffness

    @property
    def dof_names(self) -> List[str]:
        """Labels of axis 1 of :attr:`displacement` and :attr:`acceleration`."""
        return self._inner.dof_names

    @property
    def input_names(self) -> List[str]:
        """Labels of the last axis of every input-dependent array (wheel names)."""
        return self._inner.input_names

    @property
    def seat_track_names(self) -> List[str]:
        """Labels of axis 1 of :attr:`seat_track_acceleration`."""
        return self._inner.seat_track_names

    @property
    def mount_names(self) -> List[str]:
        """Labels of axis 1 of :attr:`mount_force`."""
        return self._inner.mount_names

    @property
    def hydraulic_mount_names(self) -> List[str]:
        """Labels of axis 1 of :attr:`hydraulic_stiffness`."""
        return self._inner.hydraulic_mount_names

    @property
    def response_names(self) -> List[str]:
        """Every response name: displacements, accelerations, seat tracks,
        then mount by mount its forces (x, y, z, u, v, w), moments (x, y, z,
        with rotational rates), deflections and isolations (u, v, w), link
        by link its forces (x, y, z, u) and deflection, then the resultant
        force and moment on the body."""
        return self._inner.response_names

    @property
    def response_units(self) -> List[str]:
        """Unit of each of :attr:`response_names`, per metre of road input."""
        return self._inner.response_units

    def response(self, name: str) -> np.ndarray:
        """One response for every input.

        Parameters
        ----------
        name : str
            A response name, e.g. ``"accel:seat.driver"`` or
            ``"force:mount.right.w"`` (see :attr:`response_names`).

        Returns
        -------
        numpy.ndarray
            ``(n_freq, n_inputs)`` complex128, read-only: a view of the
            result (a new array for an acceleration or an isolation, formed
            on demand).

        Raises
        ------
        ValueError
            For an unknown response name.
        """
        return self._inner.response(_name(name, "response"))

    def response_unit(self, name: str, input_name: Union[str, int, None] = None) -> str:
        """Unit of a response per unit of an input, e.g. ``"(m/s^2)/m"`` per
        metre of road input or ``"(m/s^2)/(N m)"`` per newton metre of a torque.

        Parameters
        ----------
        name : str
            A response name.
        input_name : str or int, optional
            Input name or index: the unit for that input (m for a wheel, N for
            a force, N m for a torque). Default: per metre of road input.

        Returns
        -------
        str

        Raises
        ------
        ValueError
            For an unknown response or input.
        """
        index = None if input_name is None else self._input_index(input_name)
        return self._inner.response_unit(_name(name, "response"), index)

    def _input_index(self, input_name: Union[str, int]) -> int:
        """Index of an input given by name or (possibly negative) index."""
        names = self.input_names
        if isinstance(input_name, (int, np.integer)) and not isinstance(input_name, (bool, np.bool_)):
            if not -len(names) <= input_name < len(names):
                raise ValueError(f"input_name: index {input_name} out of range for inputs {names}")
            return int(input_name) % len(names)
        name = _name(input_name, "input")
        if name not in names:
            raise ValueError(f"unknown input `{name}`; inputs: {names}")
        return names.index(name)

    def peak(
        self,
        response: str,
        input_name: Union[str, int],
        band: Optional[Tuple[float, float]] = None,
    ) -> Peak:
        """The largest peak of one response for one input, refined off the grid.

        The grid maximum in the band brackets the peak; a golden-section
        search that solves the model at each trial frequency refines it to
        about 1e-7 Hz, so the result does not depend on the grid step as
        long as the grid resolves which resonance is the largest.

        Parameters
        ----------
        response : str
            A response name, e.g. ``"accel:seat.driver"``.
        input_name : str or int
            Input (wheel) name, e.g. ``"LF"``, or its index.
        band : (float, float), optional
            ``(low, high)`` in Hz, inclusive, inside the grid's range;
            default the whole grid. The CLI's engine-shake band is
            :data:`shake.DEFAULT_PEAK_BAND_HZ`.

        Returns
        -------
        Peak
            ``(frequency_hz, magnitude, at_band_edge)``.

        Raises
        ------
        ValueError
            For an unknown response or input, a band that is not inside
            the grid's range or holds no grid point, a grid of fewer than
            two frequencies, or frequencies that are not strictly ascending.
        TypeError
            For arguments of the wrong type.
        """
        if isinstance(input_name, (int, np.integer)) and not isinstance(input_name, (bool, np.bool_)):
            names = self.input_names
            if not -len(names) <= input_name < len(names):
                raise ValueError(f"input_name: index {input_name} out of range for inputs {names}")
            input_name = names[input_name]
        f, mag, edge = self._inner.peak(
            _name(response, "response"), _name(input_name, "input"), _band(band)
        )
        return Peak(f, mag, edge)

    def to_xarray(self) -> "xarray.DataArray":
        """The response as a labelled array with fixed dimensions.

        Returns
        -------
        xarray.DataArray
            complex128, dims ``(frequency_hz, response, input)`` (never
            squeezed), coordinates ``frequency_hz`` (Hz), ``response`` (in
            :attr:`response_names` order), ``input`` (:attr:`input_names`) and
            ``unit`` over ``(response, input)``: the unit of each response
            per unit of each input (:meth:`response_unit`, e.g.
            ``"(m/s^2)/m"``). The values equal :meth:`to_pandas`'s ``real``
            and ``imag`` (and the CLI's ``frf.csv``). Needs xarray (the
            ``xarray`` extra).
        """
        xr = _require_xarray()
        table, _, _ = self._inner.frf_table()
        units, unit_codes = self._inner.unit_table()
        unit = np.asarray(units, dtype=object)[np.asarray(unit_codes)]
        array: "xarray.DataArray" = xr.DataArray(
            table,
            dims=("frequency_hz", "response", "input"),
            coords={
                "frequency_hz": ("frequency_hz", np.array(self.frequency_hz, copy=True), {"units": "Hz"}),
                "response": list(self.response_names),
                "input": list(self.input_names),
                "unit": (("response", "input"), unit),
            },
            name="frequency_response",
            attrs={
                "description": "complex response per unit input: per metre of road displacement "
                "under a wheel, per N of an excitation force, per N m of a torque",
                "units": "per (response, input): the `unit` coordinate",
            },
        )
        return array

    def paths(self, receiver: str, input_name: str) -> "TransferPaths":
        """The transfer paths of a receiver's response to one input through
        the model's body given by its FRFs (``body.frf`` in the model file),
        at these frequencies.

        The powertrain on its mounts is coupled to the body's FRFs (read
        again, at these frequencies; the road's where ``body.road`` gives
        them), in Rust with the GIL released; the receiver's acceleration per
        unit input is split into one path per mount or link and VCS
        direction, plus the road's direct path, which sum to the coupled
        response exactly.

        Parameters
        ----------
        receiver : str
            One of the model's ``body.receivers``.
        input_name : str
            A wheel (its road input; needs ``body.road``) or an excitation,
            as ``response_unit``'s ``input_name``.

        Returns
        -------
        TransferPaths

        Raises
        ------
        ValueError
            If the model's body is not given by FRFs, the receiver or input
            is unknown, the FRF file is missing, corrupt or does not cover
            the frequencies.
        """
        from ._order import TransferPaths

        inner = self._inner.paths(_name(receiver, "receiver"), _name(input_name, "input_name"))
        return TransferPaths._wrap(inner)

    def to_pandas(self) -> "pandas.DataFrame":
        """The response as a long table, one row per frequency, response and input.

        Returns
        -------
        pandas.DataFrame
            Columns ``frequency_hz, response, input, real, imag, magnitude,
            phase_deg, unit`` as in the CLI's ``frf.csv``; ``response``,
            ``input`` and ``unit`` are categoricals. Rows run over frequency
            (outer), response (in :attr:`response_names` order) and input
            (inner). ``phase_deg`` is ``atan2(imag, real)`` in degrees (the
            core's phase function, as the CLI's); ``unit`` is the unit of the
            row's response per unit of its input (:meth:`response_unit`).
            The numbers equal ``frf.csv``'s.
        """
        pd = _require_pandas()
        # (freq, response, input) arrays in the core's response order
        table, magnitude, phase_deg = self._inner.frf_table()
        # (response, input) codes into the distinct units, in the core's order
        units, unit_codes = self._inner.unit_table()
        nf, _, ni = table.shape
        values = table.reshape(-1)
        responses = self.response_names
        nr = len(responses)
        return pd.DataFrame(
            {
                "frequency_hz": np.repeat(self.frequency_hz, nr * ni),
                "response": pd.Categorical.from_codes(
                    np.tile(np.repeat(np.arange(nr), ni), nf), categories=responses
                ),
                "input": pd.Categorical.from_codes(
                    np.tile(np.arange(ni), nf * nr), categories=self.input_names
                ),
                "real": values.real,
                "imag": values.imag,
                "magnitude": magnitude.reshape(-1),
                "phase_deg": phase_deg.reshape(-1),
                "unit": pd.Categorical.from_codes(np.tile(unit_codes.reshape(-1), nf), categories=units),
            }
        )

    def __copy__(self) -> "FrequencyResponse":
        return self

    def __deepcopy__(self, memo: Dict[int, Any]) -> "FrequencyResponse":
        return self

    def __reduce__(self) -> Tuple[Any, ...]:
        model, mount_forces = self._source
        return (_sweep_again, (model, self.frequency_hz.copy(), mount_forces))

    def __len__(self) -> int:
        return len(self.frequency_hz)

    def __repr__(self) -> str:
        f = self.frequency_hz
        return (
            f"<shake.FrequencyResponse {len(f)} frequencies "
            f"{f.min():g}..{f.max():g} Hz, {len(self.dof_names)} DOF, "
            f"{len(self.input_names)} inputs>"
        )

    def _repr_html_(self) -> str:
        """A notebook summary: the grid, and the seat-track peaks per input."""
        rows = []
        for seat in self.seat_track_names:
            name = f"accel:seat.{seat}"
            for input_name in self.input_names:
                values = np.abs(self.response(name)[:, self.input_names.index(input_name)])
                i = int(np.argmax(values))
                rows.append([name, input_name, f"{self.frequency_hz[i]:.3f}", f"{values[i]:.5g}",
                             self.response_unit(name, input_name)])
        caption = "largest seat-track acceleration on the grid (not refined: see peak())"
        header = ["response", "input", "frequency (Hz)", "magnitude", "unit"]
        return f"<p>{html.escape(self.__repr__())}</p>" + _html_table(caption, header, rows)


def _sweep_again(model: Model, frequency_hz: np.ndarray, mount_forces: bool) -> FrequencyResponse:
    """Unpickles a FrequencyResponse: the same sweep of the same model."""
    return model.frequency_response(frequency_hz, mount_forces=mount_forces)


# --- modes -------------------------------------------------------------------------


def _energy_columns(names: List[str], energy_percent: np.ndarray) -> Dict[str, np.ndarray]:
    """The energy table's columns (names from the core, one per DOF row of
    ``energy_percent``), one value per mode."""
    return {name: energy_percent[i].copy() for i, name in enumerate(names)}


def _modes_dataset(modes: Any, extra: Dict[str, Any]) -> "xarray.Dataset":
    """The Dataset of :meth:`Modes.to_xarray` and
    :meth:`PowertrainModes.to_xarray`: shapes and energy shares over
    ``(dof, mode)``, the frequencies and names along ``mode``, and ``extra``
    variables."""
    xr = _require_xarray()
    both = ("dof", "mode")
    variables = {
        "shape": (both, np.array(modes.shapes), {"units": "kg^(-1/2) or rad/(kg^(1/2) m) per DOF"}),
        "energy_percent": (both, np.array(modes.energy_percent), {"units": "%"}),
        **extra,
    }
    dataset: "xarray.Dataset" = xr.Dataset(
        variables,
        coords={
            "mode": np.arange(1, len(modes.frequency_hz) + 1),
            "frequency_hz": ("mode", np.array(modes.frequency_hz, copy=True), {"units": "Hz"}),
            "name": ("mode", list(modes.names)),
            "dof": list(modes.dof_names),
        },
    )
    return dataset


class Modes(_Wrapper):
    """The modes of a whole model, in order of undamped frequency.

    Mode ``j`` is column ``j`` of every matrix and element ``j`` of every
    vector; matrices are ``(n_dof, n_modes)`` with rows in
    :attr:`dof_names` order (the model's DOFs, so ``n_modes == n_dof``),
    never squeezed. The arrays are read-only views (no copy); use
    ``.copy()`` for a writable one. Made by :meth:`Model.modes`.

    The damped quantities belong to the damped mode (eigenvalue of the
    first-order form) whose shape resembles undamped mode ``j`` most, so
    :attr:`damped_frequency_hz` need not be below :attr:`frequency_hz` when
    the damping is not proportional.
    """

    __slots__ = ()
    _inner: _shake.Modes
    _not_constructible = "Modes are made by Model.modes()"
    _immutable = "Modes is immutable"

    @property
    def frequency_hz(self) -> np.ndarray:
        """``(n_modes,)`` float64, Hz: undamped natural frequencies,
        ascending (equal to :meth:`Model.natural_frequencies`)."""
        return self._inner.frequency_hz

    @property
    def shapes(self) -> np.ndarray:
        """``(n_dof, n_modes)`` float64: undamped mode shapes, mass-normalised
        (``shapes.T @ M @ shapes == I``), m or rad per unit modal
        coordinate; each column's largest component is positive."""
        return self._inner.shapes

    @property
    def damped_frequency_hz(self) -> np.ndarray:
        """``(n_modes,)`` float64, Hz: damped natural frequency ``w_d / 2 pi``
        of the matching damped mode; 0 when it is overdamped, NaN when no
        damped mode matches."""
        return self._inner.damped_frequency_hz

    @property
    def damping_ratio(self) -> np.ndarray:
        """``(n_modes,)`` float64: damping ratio ``zeta`` of the matching
        damped mode (>= 1 when overdamped; NaN when no damped mode matches)."""
        return self._inner.damping_ratio

    @property
    def overdamped(self) -> np.ndarray:
        """``(n_modes,)`` bool: whether the matching damped mode is a pair of
        real roots (never for a rigid-body mode)."""
        return self._inner.overdamped

    @property
    def rigid_body(self) -> np.ndarray:
        """``(n_modes,)`` bool: whether the mode is a rigid-body mode (no
        stiffness along its shape, judged on the stiffness matrix): its
        frequency is 0, its damped frequency 0 and its damping ratio NaN."""
        return self._inner.rigid_body

    @property
    def damped_shapes(self) -> np.ndarray:
        """``(n_dof, n_modes)`` complex128: displacement part of the matching
        damped mode's eigenvector, scaled so its largest component is 1."""
        return self._inner.damped_shapes

    @property
    def energy_percent(self) -> np.ndarray:
        """``(n_dof, n_modes)`` float64, percent: kinetic-energy distribution
        of each mode over the DOFs, ``100 phi_ij (M phi_j)_i / (phi_j^T M phi_j)``;
        each column sums to 100 (entries may be slightly negative where DOFs
        are coupled by mass)."""
        return self._inner.energy_percent

    @property
    def names(self) -> List[str]:
        """Plain name of each mode from its energy column: the dominant DOF
        and its share, and the second when it holds at least 25 %, e.g.
        ``"body bounce 61%"`` or ``"body pitch 70% + body bounce 27%"``."""
        return self._inner.names

    @property
    def dof_names(self) -> List[str]:
        """Labels of the rows of :attr:`shapes`, :attr:`damped_shapes` and
        :attr:`energy_percent` (the model's :attr:`Model.dof_names`)."""
        return self._inner.dof_names

    @property
    def at_hz(self) -> Optional[float]:
        """Reference frequency of the frequency-dependent mounts' stiffness,
        Hz; ``None`` for static (or consistent)."""
        return self._inner.at_hz

    @property
    def consistent(self) -> bool:
        """Whether each mode was found at its own frequency."""
        return self._inner.consistent

    @property
    def iterations(self) -> np.ndarray:
        """``(n_modes,)`` int64: fixed-point iterations each consistent mode
        took (1 when its stiffness does not depend on frequency); all 0
        unless :attr:`consistent`."""
        return self._inner.iterations

    def to_xarray(self) -> "xarray.Dataset":
        """The modes as labelled arrays with fixed dimensions.

        Returns
        -------
        xarray.Dataset
            Dim ``mode`` (1-based, ascending frequency) with coordinates
            ``frequency_hz`` (Hz) and ``name``; variables ``shape``
            (mass-normalised: ``kg^(-1/2)`` for a displacement DOF,
            ``rad/(kg^(1/2) m)`` for a rotation) and ``energy_percent`` (%),
            dims ``(dof, mode)``; ``damped_frequency_hz`` (Hz) and
            ``damping_ratio`` along ``mode``; never squeezed. Needs xarray.
        """
        return _modes_dataset(
            self,
            {
                "damped_frequency_hz": ("mode", np.array(self.damped_frequency_hz), {"units": "Hz"}),
                "damping_ratio": ("mode", np.array(self.damping_ratio), {"units": "1"}),
            },
        )

    def to_pandas(self) -> "pandas.DataFrame":
        """The modes as a table, one row per mode, as the CLI's ``modes.csv``.

        Returns
        -------
        pandas.DataFrame
            Columns ``mode`` (1-based number), ``frequency_hz``,
            ``damped_frequency_hz``, ``damping_ratio``, ``overdamped``,
            ``rigid_body``, ``name``, then ``energy_percent:<dof>`` per DOF
            (percent).
        """
        pd = _require_pandas()
        columns: Dict[str, Any] = {
            "mode": np.arange(1, len(self) + 1),
            "frequency_hz": self.frequency_hz.copy(),
            "damped_frequency_hz": self.damped_frequency_hz.copy(),
            "damping_ratio": self.damping_ratio.copy(),
            "overdamped": self.overdamped.copy(),
            "rigid_body": self.rigid_body.copy(),
            "name": self.names,
        }
        columns.update(_energy_columns(self._inner.energy_columns, self.energy_percent))
        return pd.DataFrame(columns)

    def __len__(self) -> int:
        return len(self.frequency_hz)

    def _repr_html_(self) -> str:
        """A notebook summary: each mode's frequency, damping and name."""
        rows = [[str(j + 1), f"{f:.4g}", f"{z:.3g}", name]
                for j, (f, z, name) in enumerate(zip(self.frequency_hz, self.damping_ratio, self.names))]
        header = ["mode", "frequency (Hz)", "damping ratio", "name"]
        return f"<p>{html.escape(self.__repr__())}</p>" + _html_table("modes", header, rows)

    def __repr__(self) -> str:
        f = self.frequency_hz
        return f"<shake.Modes {len(f)} modes {f[0]:.4g}..{f[-1]:.4g} Hz, {len(self.dof_names)} DOF>"


class PowertrainModes(_Wrapper):
    """The modes of the powertrain mounting system: the powertrain (6 DOF)
    on its mounts with the body held fixed, undamped.

    Mode ``j`` is column ``j`` of :attr:`shapes` and :attr:`energy_percent`
    (``(6 dofs, 6 modes)``, rows ``powertrain.x, y, z, rx, ry, rz``) and
    element ``j`` of :attr:`frequency_hz`. The arrays are read-only views.
    Made by :meth:`Model.powertrain_modes`.

    The torque roll axis is the unit vector along ``I^-1 e`` (``I`` the
    powertrain's inertia tensor about its centre of gravity, ``e`` the
    crank axis): the axis the powertrain rotates about under a torque about
    the crank axis when unconstrained. Mount systems are designed so that
    one mode, the torque-roll mode, rotates about it.
    """

    __slots__ = ()
    _inner: _shake.PowertrainModes
    _not_constructible = "PowertrainModes are made by Model.powertrain_modes()"
    _immutable = "PowertrainModes is immutable"

    @property
    def frequency_hz(self) -> np.ndarray:
        """``(6,)`` float64, Hz, ascending: natural frequencies."""
        return self._inner.frequency_hz

    @property
    def shapes(self) -> np.ndarray:
        """``(6, 6)`` float64, ``[dof, mode]``: mode shapes, mass-normalised
        with the powertrain's 6 x 6 mass matrix; each column's largest
        component is positive."""
        return self._inner.shapes

    @property
    def energy_percent(self) -> np.ndarray:
        """``(6, 6)`` float64, percent, ``[dof, mode]``: kinetic-energy
        distribution (the energy-decoupling table); each column sums to 100."""
        return self._inner.energy_percent

    @property
    def energy_percent_crank(self) -> np.ndarray:
        """``(6, 6)`` float64, percent, ``[row, mode]``: the same distribution
        in the crank frame, rows :attr:`crank_frame_rows` (``x_crank`` along
        the crank axis, ``y_crank`` the pitch axis, ``z_crank`` the vertical
        made perpendicular to it, then ``roll``, ``pitch``, ``yaw`` about
        them); each column sums to 100."""
        return self._inner.energy_percent_crank

    @property
    def crank_frame_rows(self) -> List[str]:
        """Row names of :attr:`energy_percent_crank`."""
        return self._inner.crank_frame_rows

    @property
    def torque_roll_axis(self) -> np.ndarray:
        """``(3,)`` float64: unit vector along ``I^-1 e`` in vehicle
        coordinates (X rearward, Y right, Z up), pointing along the crank
        axis ``e``."""
        return self._inner.torque_roll_axis

    @property
    def roll_mode(self) -> int:
        """0-based index of the torque-roll mode: the mode whose rotation is
        largest about the torque roll axis (rotational energy share times
        ``|cos|`` of the angle between the axes)."""
        return self._inner.roll_mode

    @property
    def roll_axis_angle_deg(self) -> float:
        """Angle between the rotation axis of the torque-roll mode and the
        torque roll axis, degrees, 0 to 90."""
        return self._inner.roll_axis_angle_deg

    @property
    def rigid_body(self) -> np.ndarray:
        """``(6,)`` bool: whether the mode is a rigid-body mode of the
        powertrain on its mounts (no mount stiffness along its shape)."""
        return self._inner.rigid_body

    @property
    def at_hz(self) -> Optional[float]:
        """Reference frequency of the mount stiffness, Hz; ``None`` for static
        (or consistent)."""
        return self._inner.at_hz

    @property
    def consistent(self) -> bool:
        """Whether each mode was found at its own frequency."""
        return self._inner.consistent

    @property
    def iterations(self) -> np.ndarray:
        """``(6,)`` int64: fixed-point iterations each consistent mode took;
        all 0 unless :attr:`consistent`."""
        return self._inner.iterations

    @property
    def names(self) -> List[str]:
        """Plain name of each mode from its energy column, e.g.
        ``"powertrain roll 93%"``."""
        return self._inner.names

    @property
    def dof_names(self) -> List[str]:
        """Labels of the rows of :attr:`shapes` and :attr:`energy_percent`:
        ``powertrain.x`` ... ``powertrain.rz``."""
        return self._inner.dof_names

    def to_xarray(self) -> "xarray.Dataset":
        """The powertrain modes as labelled arrays with fixed dimensions.

        Returns
        -------
        xarray.Dataset
            As :meth:`Modes.to_xarray`: ``shape`` and ``energy_percent``
            over ``(dof, mode)`` (the six powertrain DOFs), ``frequency_hz``
            (Hz) and ``name`` along ``mode``; never squeezed. Needs xarray.
        """
        return _modes_dataset(self, {})

    def to_pandas(self) -> "pandas.DataFrame":
        """The modes as a table, one row per mode, as the CLI's ``powertrain_modes.csv``.

        Returns
        -------
        pandas.DataFrame
            Columns ``mode`` (1-based number), ``frequency_hz``, ``name``,
            ``roll_mode`` (bool, True for the torque-roll mode),
            ``rigid_body`` (bool), then
            ``energy_percent:<dof>`` per DOF (percent). ``.attrs`` holds
            ``at_hz``, ``torque_roll_axis`` (a tuple) and
            ``roll_axis_angle_deg``.
        """
        pd = _require_pandas()
        n = len(self)
        columns: Dict[str, Any] = {
            "mode": np.arange(1, n + 1),
            "frequency_hz": self.frequency_hz.copy(),
            "name": self.names,
            "roll_mode": np.arange(n) == self.roll_mode,
            "rigid_body": self.rigid_body.copy(),
        }
        columns.update(_energy_columns(self._inner.energy_columns, self.energy_percent))
        df = pd.DataFrame(columns)
        df.attrs.update(
            at_hz=self.at_hz,
            torque_roll_axis=tuple(self.torque_roll_axis.tolist()),
            roll_axis_angle_deg=self.roll_axis_angle_deg,
        )
        return df

    def __len__(self) -> int:
        return len(self.frequency_hz)

    def _repr_html_(self) -> str:
        """A notebook summary: each mode's frequency and name, the roll mode marked."""
        rows = [[str(j + 1), f"{f:.4g}", name + (" (roll)" if j == self.roll_mode else "")]
                for j, (f, name) in enumerate(zip(self.frequency_hz, self.names))]
        header = ["mode", "frequency (Hz)", "name"]
        return f"<p>{html.escape(self.__repr__())}</p>" + _html_table("powertrain modes", header, rows)

    def __repr__(self) -> str:
        f = self.frequency_hz
        stiffness = (
            "consistent"
            if self.consistent
            else "static" if self.at_hz is None else f"at {self.at_hz:g} Hz"
        )
        return (
            f"<shake.PowertrainModes {f[0]:.4g}..{f[-1]:.4g} Hz ({stiffness} mount stiffness), "
            f"roll_mode={self.roll_mode} ({f[self.roll_mode]:.4g} Hz)>"
        )


# --- comparison --------------------------------------------------------------------


class Comparison(Dict[str, Any]):
    """A comparison table: a dict of equal-length columns, so
    ``pandas.DataFrame(c)`` works directly (or use :meth:`to_pandas`).

    One row per response and input present in both models. The columns are
    those of the CLI's ``comparison.csv``, in its order (one list in the
    core): ``response``, ``input``, ``unit`` (lists of str), ``band`` (the
    ``(low, high)`` band in Hz of each row), ``a_model`` (str), then
    ``a_frequency_hz``, ``a_magnitude`` (float64 arrays), ``a_at_band_edge``
    (bool array), the same four for ``b``, and
    ``frequency_change_percent`` (``100 (f_b - f_a) / f_a``) and
    ``magnitude_change_percent`` (float64 arrays).

    Attributes
    ----------
    a_name, b_name : str
        The models' names.
    band : (float, float)
        The band of the peaks, Hz.
    """

    def __init__(self, a_name: str, b_name: str, band: Tuple[float, float], columns: Dict[str, Any]):
        super().__init__(columns)
        self.a_name = a_name
        self.b_name = b_name
        self.band = band

    def __reduce__(self) -> Tuple[Any, ...]:
        return (type(self), (self.a_name, self.b_name, self.band, dict(self)))

    def to_xarray(self) -> "xarray.Dataset":
        """The comparison as labelled arrays.

        Returns
        -------
        xarray.Dataset
            Every column over one dim ``row`` (a response and input each,
            the rows of :meth:`to_pandas`; ``band`` over ``(row, edge)``,
            edges ``low`` and ``high``, Hz), with ``response``, ``input`` and
            ``unit`` as coordinates along it; ``attrs``: ``a_name``,
            ``b_name`` and ``band`` (Hz). Needs xarray.
        """
        xr = _require_xarray()
        labels = ("response", "input", "unit")
        variables = {}
        for name in self:
            if name in labels:
                continue
            column = np.asarray(self[name])
            # the band of each row: (row, edge), edges low and high, Hz
            variables[name] = (("row", "edge") if column.ndim == 2 else ("row",), column)
        coords: Dict[str, Any] = {name: ("row", list(self[name])) for name in labels if name in self}
        coords["edge"] = ["low", "high"]
        dataset: "xarray.Dataset" = xr.Dataset(
            variables,
            coords=coords,
            attrs={"a_name": self.a_name, "b_name": self.b_name, "band": list(self.band)},
        )
        return dataset

    def to_pandas(self) -> "pandas.DataFrame":
        """The table as a DataFrame; ``a_name``, ``b_name`` and ``band`` are in ``.attrs``.

        Returns
        -------
        pandas.DataFrame
        """
        pd = _require_pandas()
        df = pd.DataFrame(dict(self))
        df.attrs.update(a_name=self.a_name, b_name=self.b_name, band=self.band)
        return df

    def __repr__(self) -> str:
        n = len(self.get("response", []))
        return (
            f"<shake.Comparison {self.a_name!r} vs {self.b_name!r}, {n} rows, "
            f"band {self.band[0]:g}..{self.band[1]:g} Hz>"
        )


def compare(
    a: Model,
    b: Model,
    frequency_hz: Any,
    band: Optional[Tuple[float, float]] = None,
    *,
    parallel: bool = True,
) -> Comparison:
    """Compare the peaks of two models, response by response.

    Both models are swept on ``frequency_hz``; for each response and input
    present in both (matched by name) the refined peak in ``band`` is found
    in each, with the change from ``a`` to ``b`` in percent. The main
    result of the paper the model comes from (see the repository's
    docs/theory.md) is such a table: rubber mount (a) against hydraulic
    mount (b).

    Parameters
    ----------
    a, b : Model
        The reference and the changed model.
    frequency_hz : array_like
        1-D, strictly ascending, finite, >= 0, Hz.
    band : (float, float), optional
        ``(low, high)`` in Hz, inside the grid's range; default the whole
        grid. The CLI's engine-shake band is :data:`shake.DEFAULT_PEAK_BAND_HZ`.
    parallel : bool, default True
        Sweep on all cores (same results as serial).

    Returns
    -------
    Comparison
        A dict of columns with ``a_name``, ``b_name`` and ``band``
        attributes; ``Comparison.to_pandas()`` gives a DataFrame.

    Raises
    ------
    ValueError
        For bad frequencies or a bad band.
    TypeError
        If ``a`` or ``b`` is not a Model, or for non-numeric frequencies.
    SolveError
        If either model is singular at a frequency of the grid.
    MemoryError
        If a sweep's result does not fit in memory.
    KeyboardInterrupt
        On Ctrl-C during the sweeps, promptly.

    Examples
    --------
    >>> import numpy as np, shake
    >>> c = shake.compare(shake.Model.example("sedan-rubber"), shake.Model.example("sedan-hem"),
    ...                   np.linspace(4.0, 25.0, 421), band=shake.DEFAULT_PEAK_BAND_HZ)
    >>> i = [k for k, (r, w) in enumerate(zip(c["response"], c["input"]))
    ...      if r == "accel:seat.driver" and w == "LF"][0]
    >>> print(f'{c["a_magnitude"][i]:.2f} -> {c["b_magnitude"][i]:.2f} (m/s^2)/m')
    628.18 -> 461.14 (m/s^2)/m
    """
    for arg, value in (("a", a), ("b", b)):
        if not isinstance(value, Model):
            raise TypeError(f"compare: {arg} must be a shake.Model, got {type(value).__name__}")
    a_name, b_name, band_used, columns = _shake.compare(
        a._inner, b._inner, _frequencies(frequency_hz), _band(band), _flag(parallel, "parallel")
    )
    return Comparison(a_name, b_name, band_used, columns)
