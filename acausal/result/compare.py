"""Tube comparison of a result against a reference, MSL regression-test style.

The criterion (the "tube" of the MSL CSV comparison, in the form used by
this project's reference tool):

* The reference of a signal is a polyline through its samples (t_i, y_i);
  an event instant written twice (left and right limit) is a vertical
  segment.
* Value half-width   ``dy = max(abs_tol, rel * max(max(y) - min(y), max|y|))``
  (per signal, from the reference).
* Time half-width    ``dt = rel * (t_end - t_start)`` of the reference, or
  ``time_tol`` when given (the same for all signals).
* The tube is the polyline swept by a 2dt x 2dy box.  At time t its limits
  are ``min / max of the reference over [t - dt, t + dt]`` minus / plus dy,
  so an event that happens up to dt earlier or later than in the reference
  stays inside.
* Tested points: every result sample whose window overlaps the reference
  span, and the result linearly interpolated at every reference time point
  inside the result's span (this catches a result grid too coarse to follow
  the reference between its own samples).
* ``ratio`` of a signal = max over tested points of (distance of y from the
  reference [min, max] over the window) / dy; <= 1 is inside.  A non-finite
  result value counts as outside with ratio = inf.
* The result must cover the reference span to within dt, otherwise every
  signal fails.

Defaults: ``rel = 2e-3`` (the MSL regression tests' relative tolerance);
``abs_tol = 1e-6``, which only matters for signals whose reference stays
within about abs_tol / rel = 5e-4 of zero (a reaction force that should be
exactly zero, say) and keeps solver noise of ~1e-10 on such a signal from
failing it.  Signals that are genuinely tiny (micro-amperes) need a smaller
``abs_tol``.
"""

from __future__ import annotations

import json
import math
import os
from dataclasses import asdict, dataclass, field, replace

import numpy as np

from .result import Result, UnknownVariableError, interpolate

__all__ = ["compare", "ComparisonReport", "SignalComparison", "MissingSignalError",
           "DEFAULT_REL", "DEFAULT_ABS"]

DEFAULT_REL = 2e-3
DEFAULT_ABS = 1e-6
_CHUNK_VALUES = 1 << 21      # tested points x signals handled at once (bounded memory)


class MissingSignalError(UnknownVariableError):
    """Requested signals are missing from the reference or the result;
    the message lists each with close matches."""


@dataclass(frozen=True)
class SignalComparison:
    """Verdict for one signal.

    ``ratio``: worst distance from the reference band divided by
    ``value_tol`` (<= 1 inside; inf for non-finite result values).
    ``t_worst`` / ``value_at_worst``: where that happened (None when no point
    was tested) and ``tube_at_worst`` the tube limits there.
    ``points_outside`` of ``points_checked`` tested points lie outside.
    ``value_tol`` = dy, ``time_tol`` = dt.  ``reason`` explains a failure
    that is not just points outside the tube.
    """
    name: str
    passed: bool
    ratio: float
    t_worst: float | None
    value_at_worst: float | None
    tube_at_worst: tuple[float, float] | None
    points_outside: int
    points_checked: int
    value_tol: float
    time_tol: float
    reason: str = ""


@dataclass
class ComparisonReport:
    """Outcome of :func:`compare`: per-signal :class:`SignalComparison` entries
    and the overall verdict ``passed`` (coverage and every signal)."""
    signals: list[SignalComparison]
    rel_tol: float
    abs_tol: float
    time_tol: float
    reference_span: tuple[float, float]
    result_span: tuple[float, float] | None
    reference_rows: int
    result_rows: int
    coverage_ok: bool
    coverage_message: str = ""
    _by_name: dict = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        self._by_name = {s.name: s for s in self.signals}

    @property
    def passed(self) -> bool:
        return self.coverage_ok and all(s.passed for s in self.signals)

    @property
    def failed(self) -> list[SignalComparison]:
        """The signals that failed."""
        return [s for s in self.signals if not s.passed]

    def __getitem__(self, name: str) -> SignalComparison:
        return self._by_name[name]

    def to_dict(self) -> dict:
        """Plain data (JSON-ready: non-finite numbers become None)."""
        return _finite({
            "passed": self.passed,
            "rel_tol": self.rel_tol, "abs_tol": self.abs_tol, "time_tol": self.time_tol,
            "reference_rows": self.reference_rows, "result_rows": self.result_rows,
            "reference_span": list(self.reference_span),
            "result_span": list(self.result_span) if self.result_span else None,
            "coverage_ok": self.coverage_ok, "coverage_message": self.coverage_message,
            "n_signals": len(self.signals), "n_failed": len(self.failed),
            "signals": [asdict(s) for s in self.signals],
        })

    def to_json(self, indent: int | None = 2) -> str:
        """The report as JSON text (see :meth:`to_dict`)."""
        return json.dumps(self.to_dict(), indent=indent, allow_nan=False)

    def __str__(self) -> str:
        t0, t1 = self.reference_span
        span = (f"t={self.result_span[0]:g}..{self.result_span[1]:g}"
                if self.result_span else "no rows")
        lines = [f"reference: {self.reference_rows} rows, t={t0:g}..{t1:g}",
                 f"result:    {self.result_rows} rows, {span}",
                 f"tube: rel={self.rel_tol:g} abs={self.abs_tol:g} time=+-{self.time_tol:g}"]
        w = max([len("signal")] + [len(s.name) for s in self.signals])
        lines.append(f"{'signal':<{w}}  status  {'ratio':>9}  {'t_worst':>11}  "
                     f"{'outside/checked':>15}  value_tol")
        for s in self.signals:
            tw = f"{s.t_worst:>11.6g}" if s.t_worst is not None else f"{'-':>11}"
            row = (f"{s.name:<{w}}  {'PASS' if s.passed else 'FAIL':<6}  {s.ratio:>9.3g}  "
                   f"{tw}  {f'{s.points_outside}/{s.points_checked}':>15}  {s.value_tol:.3g}")
            lines.append(row + (f"  ({s.reason})" if s.reason else ""))
        if not self.coverage_ok:
            lines.append(f"FAIL: {self.coverage_message}")
        n = len(self.signals)
        lines.append(f"overall: {'PASS' if self.passed else 'FAIL'} "
                     f"({n - len(self.failed)}/{n} signals inside the tube)")
        return "\n".join(lines)


def _finite(obj):
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {k: _finite(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_finite(v) for v in obj]
    return obj


def compare(reference: Result | str | os.PathLike, result: Result | str | os.PathLike, *,
            rel: float = DEFAULT_REL, abs_tol: float = DEFAULT_ABS,
            signals: str | list[str] | None = None,
            time_tol: float | None = None) -> ComparisonReport:
    """Check ``result`` against ``reference`` with the tube described in the
    module docstring.

    ``reference``, ``result``: :class:`Result` objects or paths of result
    files (CSV or MAT).  ``signals``: names to compare (default: all
    trajectories of the reference); parameters may be named too.
    ``time_tol``: time half-width in seconds (default ``rel`` times the
    reference span).

    Raises :class:`MissingSignalError` (a KeyError) listing the signals
    absent from either side with close matches, and ValueError for invalid
    tolerances, a reference without a positive time span, or a reference
    value that is NaN/inf.
    """
    ref = reference if isinstance(reference, Result) else Result.read(reference)
    res = result if isinstance(result, Result) else Result.read(result)
    for label, value in (("rel", rel), ("abs_tol", abs_tol)):
        if not (math.isfinite(value) and value >= 0):
            raise ValueError(f"{label} must be a finite non-negative number, got {value!r}")
    if rel == 0 and abs_tol == 0:
        raise ValueError("rel and abs_tol are both zero: the tube would have no width")
    t_ref, t_res = ref.time, res.time
    if len(t_ref) < 2 or not t_ref[-1] > t_ref[0]:
        raise ValueError("the reference needs at least two rows spanning a positive time "
                         "interval")
    dt = rel * float(t_ref[-1] - t_ref[0]) if time_tol is None else float(time_tol)
    if not (math.isfinite(dt) and dt >= 0):
        raise ValueError(f"time_tol must be a finite non-negative number, got {time_tol!r}")

    names = _signal_names(ref, res, signals)

    if len(t_res) == 0:
        covered, note = False, "the result has no rows"
    elif t_res[0] > t_ref[0] + dt or t_res[-1] < t_ref[-1] - dt:
        covered, note = False, (f"result covers t=[{t_res[0]:g}, {t_res[-1]:g}] but the "
                                f"reference spans [{t_ref[0]:g}, {t_ref[-1]:g}] "
                                f"(time tolerance {dt:g})")
    else:
        covered, note = True, ""

    n_points = len(t_res) + len(t_ref)
    chunk = max(1, _CHUNK_VALUES // max(1, n_points))
    entries: list[SignalComparison] = []
    for first in range(0, len(names), chunk):
        part = names[first:first + chunk]
        entries.extend(_compare_chunk(part, ref, res, rel, abs_tol, dt))
    if not covered:
        entries = [replace(e, passed=False,
                           reason=e.reason or "result does not cover the reference time span")
                   for e in entries]
    return ComparisonReport(
        signals=entries, rel_tol=rel, abs_tol=abs_tol, time_tol=dt,
        reference_span=(float(t_ref[0]), float(t_ref[-1])),
        result_span=(float(t_res[0]), float(t_res[-1])) if len(t_res) else None,
        reference_rows=len(t_ref), result_rows=len(t_res),
        coverage_ok=covered, coverage_message=note)


def _signal_names(ref: Result, res: Result, signals) -> list[str]:
    if signals is None:
        names = ref.names
    elif isinstance(signals, str):
        names = [signals]
    else:
        names = list(signals)
    if not names:
        raise ValueError("no signals to compare")
    problems = []
    for side, r in (("reference", ref), ("result", res)):
        for nm in names:
            if nm not in r:
                hint = r.close_matches(nm)
                problems.append(f"'{nm}' is not in the {side}"
                                + ("; close matches: " + ", ".join(hint) if hint else ""))
    if problems:
        raise MissingSignalError("missing signal(s):\n  " + "\n  ".join(problems))
    return names


def _compare_chunk(names, ref: Result, res: Result, rel, abs_tol, dt):
    t_ref, t_res = ref.time, res.time
    y_ref = np.column_stack([ref[nm] for nm in names])
    y_res = (np.column_stack([res[nm] for nm in names]) if len(t_res)
             else np.empty((0, len(names))))
    bad = ~np.isfinite(y_ref)
    if bad.any():
        i, j = np.argwhere(bad)[0]
        raise ValueError(f"reference signal '{names[j]}' is {y_ref[i, j]} at t={t_ref[i]!r} "
                         f"(row {i + 1}); a reference must be finite")
    dy = np.maximum(abs_tol, rel * np.maximum(np.ptp(y_ref, axis=0), np.abs(y_ref).max(axis=0)))
    if not np.all(dy > 0):
        raise ValueError(f"signal '{names[int(np.argmin(dy))]}' is identically zero in the "
                         f"reference and abs_tol is 0: its tube would have no width")

    # tested points: result samples, and the result interpolated on the reference grid
    sets = [(t_res, y_res)]
    if len(t_res):
        on_grid = t_ref[(t_ref >= t_res[0]) & (t_ref <= t_res[-1])]
        sets.append((on_grid, interpolate(t_res, y_res, on_grid)))
    tq_all, yq_all, lo_all, hi_all = [], [], [], []
    for tq, yq in sets:
        lo, hi, valid = _window_extrema(t_ref, y_ref, tq, dt)
        tq_all.append(tq[valid])
        yq_all.append(yq[valid])
        lo_all.append(lo)
        hi_all.append(hi)
    tq, yq = np.concatenate(tq_all), np.concatenate(yq_all)
    lo, hi = np.concatenate(lo_all), np.concatenate(hi_all)

    with np.errstate(invalid="ignore"):
        distance = np.maximum(np.maximum(yq - hi, lo - yq), 0.0)
    ratio = np.where(np.isfinite(yq), distance / dy, np.inf)
    outside = np.count_nonzero(ratio > 1.0, axis=0)
    checked = len(tq)
    worst = np.argmax(ratio, axis=0) if checked else None

    out = []
    for j, nm in enumerate(names):
        if checked:
            k = int(worst[j])
            entry = dict(ratio=float(ratio[k, j]), t_worst=float(tq[k]),
                         value_at_worst=float(yq[k, j]),
                         tube_at_worst=(float(lo[k, j] - dy[j]), float(hi[k, j] + dy[j])))
            reason = ("non-finite values in the result" if not np.all(np.isfinite(yq[:, j]))
                      else "")
        else:
            entry = dict(ratio=0.0, t_worst=None, value_at_worst=None, tube_at_worst=None)
            reason = "no result points inside the reference time span"
        out.append(SignalComparison(
            name=nm, passed=bool(checked and outside[j] == 0), points_outside=int(outside[j]),
            points_checked=checked, value_tol=float(dy[j]), time_tol=float(dt),
            reason=reason, **entry))
    return out


def _window_extrema(t_ref, y_ref, tq, dt):
    """Min and max of the reference polylines (columns of ``y_ref``) over the
    windows [tq - dt, tq + dt] clipped to the reference span.

    Returns ``(lo, hi, valid)``: ``valid`` marks the query points whose window
    overlaps the span, ``lo``/``hi`` have one row per valid point.  The
    extremum of a polyline over an interval is attained at its ends
    (interpolated) or at a sample inside; the samples inside are reduced with
    ``np.minimum/maximum.reduceat`` over index pairs.  ``tq`` should be sorted
    (then the work is O(samples in the windows + len(t_ref)))."""
    a = np.maximum(tq - dt, t_ref[0])
    b = np.minimum(tq + dt, t_ref[-1])
    valid = a <= b
    a, b = a[valid], b[valid]
    ya, yb = interpolate(t_ref, y_ref, a), interpolate(t_ref, y_ref, b)
    lo, hi = np.minimum(ya, yb), np.maximum(ya, yb)
    start = np.searchsorted(t_ref, a, side="left")
    stop = np.searchsorted(t_ref, b, side="right")
    inner = stop > start
    if inner.any():
        # reduceat reduces y[i_k:i_{k+1}]: interleave (start, stop) pairs and keep the
        # even entries; one padding row makes stop == len(t_ref) a valid index
        padded = np.vstack([y_ref, y_ref[-1:]])
        bounds = np.column_stack([start[inner], stop[inner]]).ravel()
        lo[inner] = np.minimum(lo[inner], np.minimum.reduceat(padded, bounds, axis=0)[::2])
        hi[inner] = np.maximum(hi[inner], np.maximum.reduceat(padded, bounds, axis=0)[::2])
    return lo, hi, valid
