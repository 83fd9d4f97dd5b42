"""Design studies: :class:`Study`, many designs of one model evaluated in
one call of the Rust core (in parallel, GIL released), their gradients,
DOE tables and optimisation.

A study is a base model, parameters (paths into the model file such as
``mounts.right.stiffness.u``, SI values), metrics (names such as
``peak:accel:seat.driver:LF+RF``), a frequency grid and the band of the
peaks; the grammar of both is in the repository's docs/study.md. A design
is one value per parameter (absolute, SI); evaluating it applies the
values to the base model, validates the result like a model file and
computes each metric. Invariants: the metrics of a design do not depend
on the other designs of the call, on their order, on chunking (Dask) or on
parallelism (bit for bit); a design that fails gives a NaN row and never
stops the others.
"""

from __future__ import annotations

import numbers
import warnings
from typing import TYPE_CHECKING, Any, Dict, List, Optional, Sequence, Tuple

import numpy as np

from . import ShakeError, _shake
from ._api import Model, _band, _flag, _frequencies, _real_vector, _require_pandas, _require_xarray

if TYPE_CHECKING:  # pragma: no cover
    import pandas
    import xarray

    from ._optimize import Optimum

__all__ = ["DesignError", "DesignWarning", "Study"]

#: ``errors=`` choices of :meth:`Study.evaluate`.
_ERROR_MODES = ("warn", "raise", "ignore")


class DesignWarning(UserWarning):
    """A design of :meth:`Study.evaluate` failed; its row of the result is NaN.

    The message names the design (its row index) and why it failed, e.g.
    ``design 3: mounts.right.stiffness.u: mounts[0].stiffness[0]: must be > 0, got -1``.
    """


class DesignError(ShakeError, ValueError):
    """Designs of :meth:`Study.evaluate` failed (with ``errors="raise"``).

    The designs that did not fail were evaluated all the same: their
    metrics are in :attr:`values`.

    Attributes
    ----------
    values : numpy.ndarray
        ``(n_designs, n_metrics)`` float64, NaN in the rows of the failed designs.
    errors : list of (int, str)
        ``(design, reason)`` of each failed design, ascending.
    """

    def __init__(
        self,
        message: str,
        values: Optional[np.ndarray] = None,
        errors: Optional[List[Tuple[int, str]]] = None,
    ) -> None:
        super().__init__(message)
        self.values = values
        self.errors: List[Tuple[int, str]] = list(errors or [])

    def __reduce__(self) -> Tuple[Any, ...]:
        return (type(self), (str(self), self.values, self.errors))


def _names(value: Any, argument: str, what: str) -> List[str]:
    """A non-string sequence of str as a list."""
    if isinstance(value, str) or not isinstance(value, Sequence) and not isinstance(value, np.ndarray):
        raise TypeError(f"{argument}: expected a list of {what} (str), got {type(value).__name__}")
    out = list(value)
    for v in out:
        if not isinstance(v, str):
            raise TypeError(f"{argument}: expected a list of {what} (str), got an entry {v!r}")
    return out


def _designs(designs: Any) -> np.ndarray:
    """``designs`` as a C-ordered 2-D float64 array ``(n_designs, n_params)``.

    The number of columns, emptiness and finiteness are the core's checks
    (errors name ``designs``)."""
    try:
        a = np.asarray(designs)
    except (TypeError, ValueError) as e:  # ragged nested sequences
        raise ValueError(f"designs: cannot be read as a 2-D array ({e})") from None
    if a.dtype.kind not in "iuf":
        raise TypeError(f"designs: expected real numbers (SI), got an array of dtype {a.dtype}")
    if a.ndim == 1:
        raise ValueError(
            f"designs: expected a 2-D array (n_designs, n_params), got shape {a.shape}; "
            "for one design pass [design]"
        )
    if a.ndim != 2:
        raise ValueError(f"designs: expected a 2-D array (n_designs, n_params), got shape {a.shape}")
    return np.ascontiguousarray(a, dtype=np.float64)


def _failure_message(errors: List[Tuple[int, str]], n_designs: int, shown: int = 5) -> str:
    lines = [f"design {i}: {why}" for i, why in errors[:shown]]
    more = f"; and {len(errors) - shown} more" if len(errors) > shown else ""
    return f"{len(errors)} of {n_designs} designs failed: " + "; ".join(lines) + more


class Study:
    """A design study: many designs of one model, evaluated in Rust.

    Parameters
    ----------
    model : Model
        The base model; a design sets its parameters on a copy.
    params : list of str
        Parameter paths, one column of a design each, e.g.
        ``"mounts.right.stiffness.u"`` (N/m), ``"powertrain.mass"`` (kg);
        the grammar is in the repository's docs/study.md. An unknown path is
        a ValueError that lists the close matches.
    metrics : list of str
        Metric names, one column of the result each, e.g.
        ``"peak:accel:seat.driver:LF+RF"`` (the largest refined peak over
        those inputs in ``band``), ``"peak_hz:..."``, ``"natural_hz:1"``,
        ``"powertrain_hz:roll"``, ``"decoupling:roll"`` (docs/study.md).
    frequency_hz : array_like
        The grid of the peaks, Hz, 1-D, ascending. (``freq=`` is the
        former name of this argument: it still works, with a
        DeprecationWarning.)
    band : (float, float), default (4, 25)
        ``(low, high)`` Hz, the band the peaks are searched in, inside the grid.

    Raises
    ------
    ValueError
        For an unknown parameter or metric, a parameter the model cannot
        honour, a bad grid or band.
    TypeError
        For arguments of the wrong type.

    Notes
    -----
    Studies pickle (as their model and specification, rebuilt on
    unpickling), so they travel to Dask workers.

    Examples
    --------
    >>> import numpy as np, shake
    >>> m = shake.Model.example("sedan-hem")
    >>> study = shake.Study(m, ["mounts.right.stiffness.w", "mounts.left.stiffness.w"],
    ...                     ["peak:accel:seat.driver:LF+RF"], np.arange(0.5, 30.0, 0.05))
    >>> designs = study.base_values * np.array([[1.0, 1.0], [0.8, 1.2]])
    >>> study.evaluate(designs).shape
    (2, 1)
    """

    __slots__ = ("_inner", "_model", "_spec", "_last")
    _inner: _shake.Study

    def __init__(
        self,
        model: Model,
        params: Sequence[str],
        metrics: Sequence[str],
        frequency_hz: Any = None,
        band: Tuple[float, float] = (4.0, 25.0),
        *,
        freq: Any = None,
    ) -> None:
        if not isinstance(model, Model):
            raise TypeError(f"model: expected a shake.Model, got {type(model).__name__}")
        if freq is not None:
            if frequency_hz is not None:
                raise TypeError("give frequency_hz (or its former name freq), not both")
            import warnings

            warnings.warn("Study(freq=) is now Study(frequency_hz=)", DeprecationWarning, stacklevel=2)
            frequency_hz = freq
        if frequency_hz is None:
            raise TypeError("Study() missing the frequency grid: frequency_hz")
        p = _names(params, "params", "parameter paths")
        k = _names(metrics, "metrics", "metric names")
        f = _frequencies(frequency_hz, "frequency_hz")
        b = _band(band)
        if b is None:
            raise TypeError("band: expected (low, high) in Hz, got None")
        self._inner = _shake.Study(model._inner, p, k, f, b)
        self._model = model
        self._spec = (p, k, f.copy(), b)
        self._last: Optional[Tuple[np.ndarray, np.ndarray, List[Tuple[int, str]]]] = None

    # labels

    @property
    def model(self) -> Model:
        """The base model."""
        return self._model

    @property
    def param_names(self) -> List[str]:
        """Parameter paths, in the column order of a design."""
        return self._inner.param_names

    @property
    def metric_names(self) -> List[str]:
        """Canonical metric names, in the column order of the result."""
        return self._inner.metric_names

    @property
    def param_units(self) -> List[str]:
        """SI unit of each parameter, e.g. ``"N/m"``."""
        return self._inner.param_units

    @property
    def metric_units(self) -> List[str]:
        """Unit of each metric, e.g. ``"(m/s^2)/m"``, ``"Hz"``, ``"%"``."""
        return self._inner.metric_units

    @property
    def units(self) -> Dict[str, str]:
        """The unit of every parameter and metric, by name."""
        return {
            **dict(zip(self.param_names, self.param_units)),
            **dict(zip(self.metric_names, self.metric_units)),
        }

    @property
    def base_values(self) -> np.ndarray:
        """The base model's values of the parameters, SI, ``(n_params,)`` (a copy)."""
        return self._inner.base_values

    @property
    def frequency_hz(self) -> np.ndarray:
        """The grid, Hz (a copy)."""
        return self._inner.frequency_hz

    @property
    def band(self) -> Tuple[float, float]:
        """The band of the peaks, Hz."""
        return self._inner.band

    # evaluation

    def evaluate(
        self,
        designs: Any,
        errors: str = "warn",
        client: Any = None,
        chunk_size: Optional[int] = None,
        *,
        parallel: bool = True,
    ) -> np.ndarray:
        """The metrics of many designs, in one call of the Rust core.

        Designs are evaluated in parallel with the GIL released (other
        Python threads keep running); Ctrl-C stops the call promptly. The
        values of a design are identical (to the bit) whatever the other
        designs, their order, ``parallel`` or ``client``.

        Parameters
        ----------
        designs : array_like
            ``(n_designs, n_params)``: one row per design, one column per
            parameter (:attr:`param_names`), absolute SI values
            (:meth:`values_from_factors` turns factors into values). A
            single design is ``[design]``.
        errors : {"warn", "raise", "ignore"}, default "warn"
            What a failed design (an invalid model, a failed solve) does
            besides its NaN row: a :class:`DesignWarning` per failed design
            naming it and why, a :class:`DesignError` after all designs ran
            (carrying the values and the errors), or nothing (see
            :meth:`to_pandas` for the reasons).
        client : dask.distributed.Client, optional
            Evaluate on a Dask cluster: the designs are split into chunks,
            each chunk evaluated by the batched Rust call on a worker, and
            the results gathered in order (identical to a local call). The
            workers need this package installed.
        chunk_size : int, optional
            Designs per Dask task; default ``n_designs / (2 x workers)``,
            at least 1. Only with ``client``.
        parallel : bool, default True
            Spread the designs over all cores (of each worker with Dask).

        Returns
        -------
        numpy.ndarray
            ``(n_designs, n_metrics)`` float64, columns in
            :attr:`metric_names` order, never squeezed; NaN rows for failed designs.

        Raises
        ------
        ValueError
            For an empty array, a wrong number of columns, NaN or infinite
            values, a 1-D array (pass ``[design]``), a bad ``errors`` or
            ``chunk_size``.
        DesignError
            With ``errors="raise"``, if any design failed.
        TypeError
            For non-numeric designs.
        MemoryError
            If the result does not fit in memory.
        KeyboardInterrupt
            On Ctrl-C (local evaluation; signals are checked every 50 ms).
        """
        if errors not in _ERROR_MODES:
            raise ValueError(f"errors: expected one of {list(_ERROR_MODES)}, got {errors!r}")
        d = _designs(designs)
        parallel = _flag(parallel, "parallel")
        if client is None:
            if chunk_size is not None:
                raise ValueError("chunk_size: only with a Dask client (client=...)")
            values, failed = self._inner.evaluate(d, parallel)
        else:
            from ._dask import evaluate_on

            values, failed = evaluate_on(client, self, d, chunk_size, parallel)
        self._last = (d.copy(), values, failed)
        if failed and errors == "raise":
            raise DesignError(_failure_message(failed, d.shape[0]), values, failed)
        if errors == "warn":
            for i, why in failed:
                warnings.warn(f"design {i}: {why}", DesignWarning, stacklevel=2)
        return values

    def _evaluate_local(self, designs: np.ndarray, parallel: bool) -> Tuple[np.ndarray, List[Tuple[int, str]]]:
        """The core's batched call (on a Dask worker): ``(values, errors)``."""
        return self._inner.evaluate(designs, parallel)

    def _design(self, design: Any) -> np.ndarray:
        return _real_vector(design, "design", "SI units", f"a 1-D array of {len(self.param_names)} values")

    def model_at(self, design: Any) -> Model:
        """The model of one design: the base model with the design's values.

        Parameters
        ----------
        design : array_like
            ``(n_params,)`` absolute SI values, in :attr:`param_names` order.

        Returns
        -------
        Model

        Raises
        ------
        ModelError
            If the values make an invalid model (the message names the parameter and field).
        ValueError
            For a wrong number of values or non-finite values.
        """
        return Model._wrap(self._inner.model_at(self._design(design)))

    def gradient(self, design: Any) -> np.ndarray:
        """The analytic derivatives of every metric with respect to every
        parameter at one design.

        Parameters
        ----------
        design : array_like
            ``(n_params,)`` absolute SI values, in :attr:`param_names` order.

        Returns
        -------
        numpy.ndarray
            ``(n_metrics, n_params)`` float64: ``[i, j] = d metric_i / d
            param_j`` in metric units per parameter unit.

        Raises
        ------
        ModelError
            If the values make an invalid model.
        SolveError
            If the design cannot be solved.
        ValueError
            For a wrong number of values or non-finite values.
        """
        _, g = self._inner.gradient(self._design(design))
        return g

    def values_from_factors(self, factors: Any) -> np.ndarray:
        """Absolute values from factors of the base values.

        Parameters
        ----------
        factors : array_like
            ``(n_params,)`` or ``(n_designs, n_params)``: value = factor x
            base value (:attr:`base_values`).

        Returns
        -------
        numpy.ndarray
            float64 of the shape of ``factors``, SI.

        Raises
        ------
        ValueError
            For a wrong number of columns.
        """
        a = np.asarray(factors, dtype=np.float64)
        n = len(self.param_names)
        if a.ndim not in (1, 2) or a.shape[-1] != n:
            raise ValueError(f"factors: expected shape ({n},) or (n_designs, {n}), got {a.shape}")
        rows = a.reshape(-1, n)
        out = np.array([self._inner.values_from_factors(np.ascontiguousarray(r)) for r in rows])
        return out.reshape(a.shape)

    def _last_evaluation(self, caller: str) -> Tuple[np.ndarray, np.ndarray, List[str]]:
        """The designs and metrics of the last :meth:`evaluate` and, per
        design, why it failed (empty if it did not)."""
        if self._last is None:
            raise ValueError(f"{caller}: nothing evaluated yet; call evaluate(designs) first")
        designs, values, failed = self._last
        why = [""] * designs.shape[0]
        for i, reason in failed:
            why[i] = reason
        return designs, values, why

    def to_xarray(self) -> "xarray.Dataset":
        """The last evaluation as labelled arrays.

        Returns
        -------
        xarray.Dataset
            Variables ``value`` ``(design, parameter)`` (the designs, SI),
            ``metric_value`` ``(design, metric)`` (NaN where a design
            failed) and ``error`` ``(design,)`` (why it failed, empty if it
            did not); coordinates ``parameter`` and ``metric`` with their
            units, ``parameter_unit`` and ``metric_unit`` (:attr:`param_units`,
            :attr:`metric_units`).

        Raises
        ------
        ValueError
            If nothing was evaluated yet.
        """
        designs, values, why = self._last_evaluation("to_xarray")
        xr = _require_xarray()
        dataset: "xarray.Dataset" = xr.Dataset(
            {
                "value": (("design", "parameter"), np.array(designs, copy=True)),
                "metric_value": (("design", "metric"), np.array(values, copy=True)),
                "error": ("design", why),
            },
            coords={
                "design": np.arange(designs.shape[0]),
                "parameter": list(self.param_names),
                "parameter_unit": ("parameter", list(self.param_units)),
                "metric": list(self.metric_names),
                "metric_unit": ("metric", list(self.metric_units)),
            },
        )
        return dataset

    def to_pandas(self) -> "pandas.DataFrame":
        """The last evaluation as a table, one row per design.

        Returns
        -------
        pandas.DataFrame
            Index ``design`` (the row of ``designs``); one column per
            parameter (its values, SI), one per metric, and ``error``: why
            the design failed, empty for designs that did not.
            ``.attrs["units"]`` is :attr:`units` (the CLI's designs.csv
            writes the same columns as ``NAME [UNIT]``).

        Raises
        ------
        ValueError
            If nothing was evaluated yet.
        """
        designs, values, why = self._last_evaluation("to_pandas")
        pd = _require_pandas()
        columns: Dict[str, Any] = {}
        for j, name in enumerate(self.param_names):
            columns[name] = designs[:, j]
        for j, name in enumerate(self.metric_names):
            columns[name] = values[:, j]
        columns["error"] = why
        df = pd.DataFrame(columns)
        df.index.name = "design"
        df.attrs["units"] = self.units
        return df

    def optimize(
        self,
        objective: str,
        bounds: Any,
        constraints: Optional[Dict[str, Tuple[Optional[float], Optional[float]]]] = None,
        method: str = "gradient",
        seed: Optional[int] = None,
        maxiter: Optional[int] = None,
        *,
        maximize: bool = False,
        x0: Any = None,
        population: Optional[int] = None,
    ) -> "Optimum":
        """The design that minimises (or maximises) one metric within
        bounds, subject to bounds on other metrics.

        Parameters
        ----------
        objective : str
            A metric name (any: the objective and the constraints are
            evaluated by a study of the same model, parameters, grid and band).
        bounds : sequence of (float, float)
            ``(lo, hi)`` per parameter, SI, ``lo <= hi``.
        constraints : dict, optional
            ``{metric: (lo, hi)}`` with ``None`` for an open side, e.g.
            ``{"powertrain_hz:z": (9, 12), "decoupling:roll": (85, None)}``.
        method : str, default "gradient"
            The core's optimisers, the ones ``shake-cli study`` runs (the
            same study gives the same result in both faces):
            ``"gradient"`` (augmented Lagrangian with PANOC on the analytic
            gradients, from ``x0``) or ``"differential_evolution"``
            (seeded, ``population`` designs for ``maxiter`` generations,
            defaults ``max(20, 10 n_params)`` and 100); or scipy's:
            ``"scipy:slsqp"`` (SLSQP on the analytic gradients, from
            ``x0``, ``maxiter`` iterations, default 100) or
            ``"scipy:differential_evolution"`` (``maxiter`` generations,
            default 100).
        seed : int, optional
            Seed of a differential evolution (reproducible; default 0 for
            the core's, as the CLI's).
        maxiter : int, optional
            Generations (differential evolution) or iterations (scipy's
            SLSQP); not for the core's gradient method, whose limits are
            fixed (50 outer, 500 inner iterations).
        maximize : bool, default False
            Maximise the objective instead.
        x0 : array_like, optional
            Start of the gradient methods, SI, within the bounds; default
            the base values clipped to the bounds.
        population : int, optional
            Designs per generation of the core's differential evolution (5
            to 10 000).

        Returns
        -------
        Optimum
            The best design, its metrics, feasibility, history and model.

        Raises
        ------
        ValueError
            For bounds with lo > hi or non-finite, an unknown metric or
            method, an argument the method does not take, a start that fails
            (gradient methods) or when every design evaluated fails.
        ImportError
            If scipy is not installed, for scipy's methods only
            (``pip install 'engine-shake[optimize]'``).
        """
        from ._optimize import optimize

        return optimize(
            self, objective, bounds, constraints, method, seed, maxiter, _flag(maximize, "maximize"), x0,
            population,
        )

    # Python protocol

    def __reduce__(self) -> Tuple[Any, ...]:
        p, k, f, b = self._spec
        return (type(self), (self._model, p, k, f, b))

    def __repr__(self) -> str:
        return (
            f"<shake.Study of {self._model.name!r}: {len(self.param_names)} parameters, "
            f"{len(self.metric_names)} metrics, {len(self._spec[2])} frequencies, band {self.band}>"
        )


def _chunk_of(study: Study, designs: np.ndarray, parallel: bool) -> Tuple[np.ndarray, List[Tuple[int, str]]]:
    """One Dask task: the batched call on a chunk (module-level, so it pickles by name)."""
    return study._evaluate_local(designs, parallel)


def _count(value: Any, argument: str) -> int:
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{argument}: expected an integer, got {type(value).__name__}")
    return int(value)

