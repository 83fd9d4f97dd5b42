"""Optimisation of a :class:`~shake.Study`: :meth:`Study.optimize`.

Minimise (or maximise) one metric ``g_0(p)`` over the parameters ``p``
within bounds ``lo <= p <= hi``, subject to ``c_lo <= g_k(p) <= c_hi`` on
other metrics.

- ``"gradient"`` and ``"differential_evolution"`` are the core's
  optimisers (``shake_core::study::optimize``), the ones ``shake-cli
  study`` runs: the same study gives the same result, bit for bit, in both
  faces. They run in Rust with the GIL released (Ctrl-C stops them).
- ``"scipy:slsqp"`` and ``"scipy:differential_evolution"`` are scipy's
  (an optional dependency, ``pip install 'engine-shake[optimize]'``,
  imported only when one starts). The search runs on the unit cube ``u =
  (p - lo) / (hi - lo)``; the objective is divided by its magnitude at the
  start and each constraint by the magnitude of its bound, so that scipy's
  tolerances are relative. SLSQP uses the analytic gradients of
  :meth:`Study.gradient` (``dg/du = dg/dp (hi - lo)``); scipy's
  differential evolution (seeded, no polishing) evaluates each generation
  in one batched call (``vectorized``), the constraints as a
  ``NonlinearConstraint``, a failed design infinitely bad, and stops after
  ``maxiter`` generations or when the spread of the population's objectives
  is below ``DE_TOL`` of their mean (scipy's default, 1e-2, stops far from
  the optimum of a metric that varies by a few percent over the bounds).

Every method reports the core's measures: the violation of a design is the
largest relative amount by which a constrained metric leaves its interval,
``max_k max(0, c_lo - g_k, g_k - c_hi) / max(|c_lo|, |c_hi|)``, and a
design is feasible when it is at most ``FEASIBILITY_TOLERANCE`` (1e-5).
"""

from __future__ import annotations

import inspect
import numbers
from typing import TYPE_CHECKING, Any, Dict, List, NamedTuple, Optional, Tuple

import numpy as np

from . import _shake
from ._api import Model, _require, _require_pandas

if TYPE_CHECKING:  # pragma: no cover
    import pandas

    from ._study import Study

__all__ = ["HistoryEntry", "Optimum", "optimize"]

#: The core's methods (the CLI's), then scipy's.
CORE_METHODS = ("gradient", "differential_evolution")
SCIPY_METHODS = ("scipy:slsqp", "scipy:differential_evolution")
_METHODS = CORE_METHODS + SCIPY_METHODS

#: Largest relative constraint violation of a feasible design (the core's).
FEASIBILITY_TOLERANCE: float = _shake.FEASIBILITY_TOLERANCE

#: Relative convergence tolerance of differential evolution (scipy's ``tol``).
DE_TOL = 1e-7


class HistoryEntry(NamedTuple):
    """One iteration (gradient methods) or generation (differential evolution)."""

    #: 0-based iteration or generation.
    iteration: int
    #: The best design so far (core methods) or scipy's current design, SI
    #: (NaN while no design succeeded).
    design: np.ndarray
    #: Its objective metric (in the metric's unit, not negated when maximising).
    objective: float
    #: Its violation (relative, module docs; 0 when feasible).
    violation: float
    #: Designs evaluated so far.
    evaluations: int


class Optimum:
    """The result of :meth:`Study.optimize`.

    Attributes
    ----------
    x : numpy.ndarray
        The best design, SI, ``(n_params,)`` in :attr:`param_names` order.
    param_names : list of str
        The parameters, as the study's.
    metrics : dict of str to float
        The objective's and the constraints' metrics at ``x``.
    objective : float
        The objective metric at ``x``.
    feasible : bool
        Whether the violation at ``x`` is at most ``FEASIBILITY_TOLERANCE``.
    violation : float
        The violation at ``x`` (relative, module docs; 0 if feasible).
    method : str
        The method that found it.
    success : bool
        Whether the method met its own stopping test (core gradient:
        converged; core differential evolution: ran all generations;
        scipy: its success flag).
    message : str
        Why it stopped (the CLI's words for the core's methods, scipy's
        message for scipy's).
    n_evaluations : int
        Designs evaluated.
    history : list of HistoryEntry
        One entry per iteration or generation.
    model : Model
        The model of the best design (``model.to_yaml()`` is its model file).
    scipy_result : scipy.optimize.OptimizeResult or None
        scipy's own result (on the unit cube); None for the core's methods.
    """

    def __init__(self, **fields: Any) -> None:
        self.x: np.ndarray = fields["x"]
        self.param_names: List[str] = fields["param_names"]
        self.metrics: Dict[str, float] = fields["metrics"]
        self.objective: float = fields["objective"]
        self.feasible: bool = fields["feasible"]
        self.violation: float = fields["violation"]
        self.method: str = fields["method"]
        self.success: bool = fields["success"]
        self.message: str = fields["message"]
        self.n_evaluations: int = fields["n_evaluations"]
        self.history: List[HistoryEntry] = fields["history"]
        self.model: Model = fields["model"]
        self.scipy_result: Any = fields["scipy_result"]

    def history_to_pandas(self) -> "pandas.DataFrame":
        """The history as a table.

        Returns
        -------
        pandas.DataFrame
            Columns ``iteration, evaluations, objective, violation`` and one
            per parameter.
        """
        pd = _require_pandas()
        columns: Dict[str, Any] = {
            "iteration": [h.iteration for h in self.history],
            "evaluations": [h.evaluations for h in self.history],
            "objective": [h.objective for h in self.history],
            "violation": [h.violation for h in self.history],
        }
        for j, name in enumerate(self.param_names):
            columns[name] = [float(h.design[j]) for h in self.history]
        return pd.DataFrame(columns)

    def __repr__(self) -> str:
        state = "feasible" if self.feasible else f"infeasible (violation {self.violation:.3g})"
        return (
            f"<shake.Optimum objective {self.objective:.6g}, {state}, {self.method}: {self.message}, "
            f"{len(self.history)} iterations, {self.n_evaluations} designs>"
        )


def _bounds(bounds: Any, n: int) -> Tuple[np.ndarray, np.ndarray]:
    try:
        b = np.asarray(bounds, dtype=np.float64)
    except (TypeError, ValueError):
        raise TypeError(f"bounds: expected {n} pairs (lo, hi) of numbers, got {bounds!r}") from None
    if b.shape != (n, 2):
        raise ValueError(f"bounds: expected {n} pairs (lo, hi), one per parameter, got shape {b.shape}")
    for j, (lo, hi) in enumerate(b):
        if not (np.isfinite(lo) and np.isfinite(hi)):
            raise ValueError(f"bounds[{j}]: must be finite, got ({lo}, {hi})")
        if lo > hi:
            raise ValueError(f"bounds[{j}]: lo > hi: ({lo}, {hi})")
    return b[:, 0].copy(), b[:, 1].copy()


def _limits(constraints: Any) -> List[Tuple[str, Optional[float], Optional[float]]]:
    if constraints is None:
        return []
    if not isinstance(constraints, dict):
        raise TypeError(
            "constraints: expected a dict {metric: (lo, hi)}, got " + type(constraints).__name__
        )
    out: List[Tuple[str, Optional[float], Optional[float]]] = []
    for name, pair in constraints.items():
        if not isinstance(name, str):
            raise TypeError(f"constraints: expected metric names (str) as keys, got {name!r}")
        try:
            lo, hi = pair
        except (TypeError, ValueError):
            raise TypeError(f"constraints[{name!r}]: expected (lo, hi) with None for an open side") from None
        side: List[Optional[float]] = []
        for v in (lo, hi):
            if v is None:
                side.append(None)
                continue
            if isinstance(v, bool) or not isinstance(v, numbers.Real) or not np.isfinite(float(v)):
                raise ValueError(f"constraints[{name!r}]: bounds must be finite numbers or None, got {pair!r}")
            side.append(float(v))
        c_lo, c_hi = side
        if c_lo is None and c_hi is None:
            raise ValueError(f"constraints[{name!r}]: give lo, hi or both")
        if c_lo is not None and c_hi is not None and c_lo > c_hi:
            raise ValueError(f"constraints[{name!r}]: lo > hi: {pair!r}")
        out.append((name, c_lo, c_hi))
    return out


def _scipy() -> Any:
    return _require("scipy.optimize", "Study.optimize", "scipy", "optimize")


class _Problem:
    """The objective and constraints on the unit cube, with a cache of the
    last designs evaluated (scipy asks for the objective, the constraints
    and their gradients at the same point separately)."""

    def __init__(self, study: "Study", lo: np.ndarray, hi: np.ndarray, sign: float,
                 limits: List[Tuple[str, Optional[float], Optional[float]]]) -> None:
        self.study = study
        self.lo, self.span = lo, hi - lo
        self.sign = sign
        # rows of g(u) >= 0: (metric column, bound, +1 for a lower bound / -1 for an upper)
        self.rows: List[Tuple[int, float, float]] = []
        # the core's scale of each row's constraint (its violation is relative to it)
        self.scale_v: List[float] = []
        for k, (_, c_lo, c_hi) in enumerate(limits, start=1):
            scale = max(abs(c_lo or 0.0), abs(c_hi or 0.0)) or 1.0
            if c_lo is not None:
                self.rows.append((k, c_lo, 1.0))
                self.scale_v.append(scale)
            if c_hi is not None:
                self.rows.append((k, c_hi, -1.0))
                self.scale_v.append(scale)
        self.scale_g = np.array([max(abs(b), 1e-12) for _, b, _ in self.rows])
        self.scale_f = 1.0
        self.n_evaluations = 0
        self._values: Dict[bytes, np.ndarray] = {}
        self._gradients: Dict[bytes, np.ndarray] = {}

    def design(self, u: np.ndarray) -> np.ndarray:
        p: np.ndarray = self.lo + np.clip(u, 0.0, 1.0) * self.span
        return p

    def metrics(self, u: np.ndarray) -> np.ndarray:
        key = b"1" + u.tobytes()
        if key not in self._values:
            if len(self._values) > 64:
                self._values.clear()
            self._values[key] = self.study.evaluate(self.design(u)[None, :], errors="ignore")[0]
            self.n_evaluations += 1
        return self._values[key]

    def metrics_many(self, u: np.ndarray) -> np.ndarray:
        """``(S, n_metrics)`` for ``u`` of shape ``(N, S)`` (one batched call;
        scipy asks for an empty batch when no member of a generation is
        feasible)."""
        if u.shape[1] == 0:
            return np.empty((0, len(self.study.metric_names)))
        key = b"S" + u.tobytes()
        if key not in self._values:
            if len(self._values) > 64:
                self._values.clear()
            designs = self.lo[None, :] + np.clip(u.T, 0.0, 1.0) * self.span[None, :]
            self._values[key] = self.study.evaluate(designs, errors="ignore")
            self.n_evaluations += designs.shape[0]
        return self._values[key]

    def gradient(self, u: np.ndarray) -> np.ndarray:
        """``(n_metrics, n_params)`` on the unit cube."""
        key = u.tobytes()
        if key not in self._gradients:
            if len(self._gradients) > 64:
                self._gradients.clear()
            self._gradients[key] = self.study.gradient(self.design(u)) * self.span[None, :]
        return self._gradients[key]

    def violation(self, m: np.ndarray) -> float:
        """The violation of metrics ``m`` (relative, module docs)."""
        v = [max(0.0, -s * (m[k] - b)) / sc for (k, b, s), sc in zip(self.rows, self.scale_v)]
        worst = max(v, default=0.0)
        return float("inf") if not np.all(np.isfinite(m)) else worst

    # SLSQP
    def f(self, u: np.ndarray) -> float:
        return float(self.sign * self.metrics(u)[0] / self.scale_f)

    def df(self, u: np.ndarray) -> np.ndarray:
        d: np.ndarray = self.sign * self.gradient(u)[0] / self.scale_f
        return d

    def g(self, u: np.ndarray) -> np.ndarray:
        m = self.metrics(u)
        g: np.ndarray = np.array([s * (m[k] - b) for k, b, s in self.rows]) / self.scale_g
        return g

    def dg(self, u: np.ndarray) -> np.ndarray:
        d = self.gradient(u)
        dg: np.ndarray = np.array([s * d[k] for k, _, s in self.rows]) / self.scale_g[:, None]
        return dg

    # differential evolution (vectorized: u is (N, S))
    def f_many(self, u: np.ndarray) -> np.ndarray:
        m = self.metrics_many(u.reshape(len(self.lo), -1))[:, 0]
        out = self.sign * m
        return np.where(np.isfinite(out), out, np.inf)

    def g_many(self, u: np.ndarray) -> np.ndarray:
        """``(M, S)`` for ``u`` of shape ``(N, S)``; ``(M,)`` for one design ``(N,)``."""
        m = self.metrics_many(u.reshape(len(self.lo), -1))
        rows = [s * (m[:, k] - b) / sc for (k, b, s), sc in zip(self.rows, self.scale_g)]
        g = np.array(rows).reshape(len(self.rows), m.shape[0])
        g = np.where(np.isfinite(g), g, -np.inf)
        return g[:, 0] if u.ndim == 1 else g


def optimize(
    study: "Study",
    objective: str,
    bounds: Any,
    constraints: Any,
    method: str,
    seed: Optional[int],
    maxiter: Optional[int],
    maximize: bool,
    x0: Any,
    population: Optional[int],
) -> Optimum:
    """:meth:`Study.optimize` (documented there)."""
    from ._study import Study, _count

    if not isinstance(objective, str):
        raise TypeError(f"objective: expected a metric name (str), got {type(objective).__name__}")
    if method not in _METHODS:
        raise ValueError(f"method: expected one of {list(_METHODS)}, got {method!r}")
    if maxiter is not None:
        maxiter = _count(maxiter, "maxiter")
        if maxiter < 1:
            raise ValueError(f"maxiter: must be >= 1, got {maxiter}")
        if method == "gradient":
            raise ValueError("maxiter: the gradient method's iteration limits are the core's "
                             "(50 outer, 500 inner); give maxiter to a differential evolution or scipy")
    if population is not None:
        population = _count(population, "population")
        if method != "differential_evolution":
            raise ValueError("population: only for method='differential_evolution'")
    if seed is not None:
        seed = _count(seed, "seed")
        if seed < 0:
            raise ValueError(f"seed: must be >= 0, got {seed}")
    n = len(study.param_names)
    lo, hi = _bounds(bounds, n)
    limits = _limits(constraints)
    start = study.base_values if x0 is None else np.asarray(x0, dtype=np.float64)
    if start.shape != (n,):
        raise ValueError(f"x0: expected {n} values, got shape {start.shape}")
    if x0 is None:
        start = np.clip(start, lo, hi)
    # The metrics the optimisation needs: objective first, then the constraints'.
    p, _, f, b = study._spec
    inner = Study(study.model, p, [objective] + [name for name, _, _ in limits], f, b)
    if method in CORE_METHODS:
        return _core(inner, list(study.param_names), method, lo, hi, limits, maximize, start,
                     seed, population, maxiter)
    return _with_scipy(inner, list(study.param_names), method, lo, hi, limits, maximize, start,
                       seed, 100 if maxiter is None else maxiter)


def _core(inner: "Study", param_names: List[str], method: str, lo: np.ndarray, hi: np.ndarray,
          limits: List[Tuple[str, Optional[float], Optional[float]]], maximize: bool,
          start: np.ndarray, seed: Optional[int], population: Optional[int],
          generations: Optional[int]) -> Optimum:
    x, m, violation, feasible, converged, stop, evaluations, rows = inner._inner.optimize(
        list(zip(lo.tolist(), hi.tolist())), [(c_lo, c_hi) for _, c_lo, c_hi in limits],
        maximize, method, np.ascontiguousarray(start), 0 if seed is None else seed,
        population, generations,
    )
    history = [
        HistoryEntry(i, d if d.size else np.full(len(param_names), np.nan), obj, v, e)
        for i, e, obj, v, _, d in rows
    ]
    return Optimum(
        x=x, param_names=param_names,
        metrics=dict(zip(inner.metric_names, (float(v) for v in m))),
        objective=float(m[0]), feasible=feasible, violation=violation, method=method,
        success=converged, message=stop, n_evaluations=evaluations, history=history,
        model=inner.model_at(x), scipy_result=None,
    )


def _with_scipy(inner: "Study", param_names: List[str], method: str, lo: np.ndarray, hi: np.ndarray,
                limits: List[Tuple[str, Optional[float], Optional[float]]], maximize: bool,
                start: np.ndarray, seed: Optional[int], maxiter: int) -> Optimum:
    opt = _scipy()
    n = len(param_names)
    problem = _Problem(inner, lo, hi, -1.0 if maximize else 1.0, limits)
    span = np.where(problem.span > 0, problem.span, 1.0)
    history: List[HistoryEntry] = []

    def record(u: np.ndarray) -> None:
        m = problem.metrics(np.asarray(u, dtype=np.float64))
        history.append(HistoryEntry(len(history), problem.design(u), float(m[0]), problem.violation(m),
                                    problem.n_evaluations))

    if method == "scipy:slsqp":
        u0 = np.clip((start - lo) / span, 0.0, 1.0)
        m0 = problem.metrics(u0)
        if not np.all(np.isfinite(m0)):
            inner.evaluate(problem.design(u0)[None, :], errors="raise")  # raises DesignError with the reason
        problem.scale_f = max(abs(float(m0[0])), 1e-12)
        cons = [{"type": "ineq", "fun": problem.g, "jac": problem.dg}] if problem.rows else []
        record(u0)
        res = opt.minimize(
            problem.f, u0, jac=problem.df, bounds=[(0.0, 1.0)] * n, constraints=cons,
            method="SLSQP", callback=record, options={"maxiter": maxiter},
        )
    else:
        kwargs: Dict[str, Any] = {}
        if problem.rows:
            kwargs["constraints"] = opt.NonlinearConstraint(problem.g_many, 0.0, np.inf)
        # scipy >= 1.15 names the seed `rng` (an int seeds it as `seed` did).
        seed_name = "rng" if "rng" in inspect.signature(opt.differential_evolution).parameters else "seed"
        kwargs[seed_name] = seed

        def generation(xk: np.ndarray, convergence: Any = None) -> None:
            record(xk)

        res = opt.differential_evolution(
            problem.f_many, [(0.0, 1.0)] * n, maxiter=maxiter, polish=False,
            vectorized=True, updating="deferred", callback=generation, tol=DE_TOL, **kwargs,
        )
    u = np.asarray(res.x, dtype=np.float64)
    m = problem.metrics(u)
    x = problem.design(u)
    if not np.all(np.isfinite(m)):
        # As the core says it: every design failed (scipy's best is a failed one).
        reason = _design_error(inner, x)
        raise ValueError(f"optimize: every design evaluated failed; the best: {reason}")
    violation = problem.violation(m)
    return Optimum(
        x=x, param_names=param_names,
        metrics=dict(zip(inner.metric_names, (float(v) for v in m))),
        objective=float(m[0]), feasible=bool(violation <= FEASIBILITY_TOLERANCE),
        violation=violation, method=method, success=bool(res.success), message=str(res.message),
        n_evaluations=problem.n_evaluations, history=history, model=inner.model_at(x),
        scipy_result=res,
    )


def _design_error(study: "Study", x: np.ndarray) -> str:
    """Why design ``x`` of ``study`` fails (its evaluation's error)."""
    import warnings

    from ._study import DesignError

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            study.evaluate(x[None, :], errors="raise")
        except DesignError as e:
            return e.errors[0][1] if e.errors else str(e)
    return "the design's metrics are not finite"
