"""Validation of a model against measurements: alignment by flags, resampling, error
statistics, the average error test (AET), the maximum permissible error test (MPET), plots.

Ground layer: numpy, scipy and matplotlib only. Signals are a time array ``t`` (N,) [s] and
values ``y`` (N,) or (N, m) (columns, e.g. joint angles), in any unit; the tests take errors in
the unit of the data (the SP7 protocol uses degrees).

Typical use (model result and measured data of the same experiment)::

    head, tail = find_flags(t_meas, flag_signal_meas, prominence=...)   # and for the model
    t_meas = align_to_flags(t_meas, (head, tail), (head_model, tail_model))
    grid = common_grid(t_model, t_meas, rate=60.0)
    err = np.abs(resample(t_model, y_model, grid) - resample(t_meas, y_meas, grid))
    stats = error_statistics(err)
    aet = average_error_test(stats.mean, stats.variance, stats.n, limit=0.5)
    mpet = maximum_error_test(stats.max, stats.min, limit=2.0)

Flags are short, distinct excursions of one signal at the start (head) and the end (tail) of
an experiment, recorded by both the model and the measurement; their extrema give the time
shift and scale between the two clocks.
"""
from __future__ import annotations

import math
import os
from dataclasses import dataclass
from typing import TYPE_CHECKING, NamedTuple, Optional, Sequence

import numpy as np
from scipy import ndimage, signal, stats

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["Flags", "ErrorStatistics", "HypothesisTest", "smooth", "find_flags",
           "align_to_flags", "common_grid", "resample", "error_statistics",
           "average_error_test", "maximum_error_test", "plot_errors", "plot_error_boxplot"]


class Flags(NamedTuple):
    """Times [s] of the head flag's and the tail flag's extremum (a (head, tail) pair)."""

    head: float
    tail: float


@dataclass(frozen=True)
class ErrorStatistics:
    """Summary of errors e_1..e_N (unit of the data).

    rmse = sqrt(mean(e^2)); median, p95, p997 = 50th, 95th, 99.7th percentiles (linear
    interpolation between order statistics, numpy's default); mean; variance = sum((e -
    mean)^2) / (N - 1) (the sample variance s^2 of the AET); max, min.
    """

    n: int
    rmse: float
    median: float
    p95: float
    p997: float
    mean: float
    variance: float
    max: float
    min: float


@dataclass(frozen=True)
class HypothesisTest:
    """Outcome of a test: ``statistic``, the ``critical`` value it is compared with, and
    whether the null hypothesis is ``accepted`` (not rejected)."""

    name: str
    statistic: float
    critical: float
    accepted: bool


def _uniform_step(t) -> float:
    t = np.asarray(t, dtype=float)
    if t.ndim != 1 or len(t) < 3:
        raise ValueError("need a 1-D time array of at least 3 samples")
    dt = np.diff(t)
    if not np.all(dt > 0):
        raise ValueError("time must increase")
    step = float(np.median(dt))
    if np.abs(dt - step).max() > 1e-6 * step + 1e-12:
        raise ValueError("smoothing needs uniformly sampled data; resample() first")
    return step


def smooth(t, y, sigma: float) -> np.ndarray:
    """Gaussian smoothing of uniformly sampled ``y`` along time: a kernel of standard
    deviation ``sigma`` [s], the ends continued by their last value (``mode="nearest"``)."""
    step = _uniform_step(t)
    return ndimage.gaussian_filter1d(np.asarray(y, dtype=float), sigma / step, axis=0,
                                     mode="nearest")


def _refined_time(t, y, k) -> float:
    """Time of the extremum at sample k, refined by the parabola through k-1, k, k+1."""
    if 0 < k < len(y) - 1:
        curvature = y[k - 1] - 2 * y[k] + y[k + 1]
        if curvature != 0:
            offset = 0.5 * (y[k - 1] - y[k + 1]) / curvature
            return float(t[k] + offset * (t[k + 1] - t[k]))
    return float(t[k])


def find_flags(t, y, prominence: float, sigma: float = 0.05, head: str = "min",
               tail: str = "max") -> Flags:
    """The head flag (first extremum) and tail flag (last extremum) of a flag signal.

    ``y`` (N,) is smoothed (:func:`smooth`, ``sigma`` [s]); the head flag is the first local
    ``head`` ("min" or "max") of the smoothed signal whose prominence (scipy's
    ``find_peaks``: the height above the higher of the two neighbouring valleys) is at least
    ``prominence`` (unit of y), the tail flag the last such local ``tail``. ``prominence``
    must lie between the noise and the flags' depth; later excursions of the same size do not
    matter, only order does. The times are refined to a fraction of a sample by a parabola
    through the three samples around each extremum. Raises ValueError when a flag is
    missing.
    """
    for which in (head, tail):
        if which not in ("min", "max"):
            raise ValueError(f"flag kinds must be 'min' or 'max', got {which!r}")
    t = np.asarray(t, dtype=float)
    ys = smooth(t, y, sigma)
    found = []
    for label, kind, pick in (("head", head, 0), ("tail", tail, -1)):
        oriented = -ys if kind == "min" else ys
        peaks, _ = signal.find_peaks(oriented, prominence=prominence)
        if not peaks.size:
            raise ValueError(f"no {label} flag: the signal has no local {kind}imum with "
                             f"prominence >= {prominence:g}")
        found.append(_refined_time(t, oriented, peaks[pick]))
    if not found[0] < found[1]:
        raise ValueError(f"the head flag ({found[0]:g} s) does not precede the tail flag "
                         f"({found[1]:g} s)")
    return Flags(*found)


def align_to_flags(t, flags, reference) -> np.ndarray:
    """Map times ``t`` of one recording onto the clock of another by its flags.

    The affine map t' = ref.head + (t - flags.head) (ref.tail - ref.head) / (flags.tail -
    flags.head) puts both flags of the recording on the reference's (offset and clock rate).
    ``flags``, ``reference``: :class:`Flags` or (head, tail) pairs [s].
    """
    head, tail = flags
    ref_head, ref_tail = reference
    if not tail > head or not ref_tail > ref_head:
        raise ValueError("flags must be (head, tail) with head < tail")
    return ref_head + (np.asarray(t, dtype=float) - head) * ((ref_tail - ref_head)
                                                             / (tail - head))


def common_grid(*times, rate: float = 60.0, start: Optional[float] = None,
                stop: Optional[float] = None) -> np.ndarray:
    """Uniform grid t_k = start + k / rate [s] within every recording's time span.

    ``start``/``stop`` default to the overlap of ``times`` (latest start, earliest end); a
    given start or stop outside the overlap raises ValueError (no extrapolation). The last
    point is the last one <= stop (up to 1e-9 of a step).
    """
    if not times:
        raise ValueError("give at least one time array")
    if not rate > 0:
        raise ValueError(f"rate must be positive, got {rate!r}")
    lo = max(float(np.min(t)) for t in times)
    hi = min(float(np.max(t)) for t in times)
    start = lo if start is None else float(start)
    stop = hi if stop is None else float(stop)
    if start < lo or stop > hi or not stop >= start:
        raise ValueError(f"the grid [{start:g}, {stop:g}] s is not inside the overlap of the "
                         f"recordings [{lo:g}, {hi:g}] s")
    count = math.floor((stop - start) * rate + 1e-9) + 1
    return start + np.arange(count) / rate


def resample(t, y, grid) -> np.ndarray:
    """``y`` (N,) or (N, m) interpolated linearly at the times ``grid`` [s] (no
    extrapolation: the grid must lie within t, see :func:`common_grid`)."""
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    grid = np.asarray(grid, dtype=float)
    if len(y) != len(t):
        raise ValueError(f"y has {len(y)} samples, t has {len(t)}")
    if not np.all(np.diff(t) > 0):
        raise ValueError("time must increase")
    if grid.min() < t[0] or grid.max() > t[-1]:
        raise ValueError(f"grid [{grid.min():g}, {grid.max():g}] s leaves the recording "
                         f"[{t[0]:g}, {t[-1]:g}] s")
    if y.ndim == 1:
        return np.interp(grid, t, y)
    return np.column_stack([np.interp(grid, t, column) for column in y.T])


def error_statistics(errors) -> ErrorStatistics:
    """:class:`ErrorStatistics` of all values of ``errors`` (any shape, pooled).

    The published SP7 numbers are of absolute errors |model - measured| [deg] (their RMSE^2 =
    mean^2 + variance), which is what the caller passes for that protocol.
    """
    e = np.asarray(errors, dtype=float).ravel()
    if e.size < 2:
        raise ValueError("need at least 2 errors")
    if not np.all(np.isfinite(e)):
        raise ValueError("errors must be finite")
    p50, p95, p997 = np.percentile(e, [50.0, 95.0, 99.7])
    return ErrorStatistics(n=int(e.size), rmse=float(np.sqrt(np.mean(e * e))),
                           median=float(p50), p95=float(p95), p997=float(p997),
                           mean=float(e.mean()), variance=float(e.var(ddof=1)),
                           max=float(e.max()), min=float(e.min()))


def average_error_test(mean: float, variance: float, n: int, limit: float = 0.5,
                       alpha: float = 0.05) -> HypothesisTest:
    """AET: one-sided z-test of H0 "mean error <= limit".

    statistic z = (mean - limit) / sqrt(s^2 / N) (s^2 the sample variance, N the number of
    errors); critical value z_alpha = Phi^-1(1 - alpha) (1.6449 for alpha = 0.05); H0 is
    accepted when z <= z_alpha.
    """
    if not (n >= 2 and variance > 0 and 0 < alpha < 1):
        raise ValueError("need n >= 2, variance > 0 and 0 < alpha < 1")
    z = (mean - limit) / math.sqrt(variance / n)
    critical = float(stats.norm.ppf(1.0 - alpha))
    return HypothesisTest("AET", float(z), critical, bool(z <= critical))


def maximum_error_test(d_max: float, d_min: float, limit: float = 2.0,
                       alpha: float = 0.05) -> HypothesisTest:
    """MPET: test of H0 "maximum error <= limit" (delta_max = ``limit``).

    statistic (delta_max - d_max) / (d_max - d_min), with d_max and d_min the largest and
    smallest observed error, compared with alpha / (1 - alpha); H0 is accepted when the
    statistic is at least that. Equivalently delta_max - d_max >= alpha (delta_max - d_min):
    the observed maximum leaves at least the fraction alpha of the span [d_min, delta_max]
    free. (The published SP7 value 0.2189 is (2 - 1.6408) / (1.6408 - 0): d_max the largest
    absolute error, d_min = 0 the smallest.)
    """
    if not d_max > d_min:
        raise ValueError(f"need d_max > d_min, got {d_max!r} and {d_min!r}")
    if not 0 < alpha < 1:
        raise ValueError(f"need 0 < alpha < 1, got {alpha!r}")
    statistic = (limit - d_max) / (d_max - d_min)
    critical = alpha / (1.0 - alpha)
    return HypothesisTest("MPET", float(statistic), float(critical), bool(statistic >= critical))


def _figure(rows: int, height: float):
    from matplotlib.figure import Figure

    fig = Figure(figsize=(8.0, height))
    return fig, fig.subplots(rows, 1, sharex=True, squeeze=False)[:, 0]


def _save(fig, output) -> None:
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    FigureCanvasAgg(fig)
    fig.savefig(os.fspath(output))


def _labels(labels, count):
    if labels is None:
        return [f"column {k + 1}" for k in range(count)]
    if len(labels) != count:
        raise ValueError(f"{len(labels)} labels for {count} columns")
    return list(labels)


def plot_errors(t, errors, labels: Optional[Sequence[str]] = None, output=None,
                unit: str = "deg", title: Optional[str] = None) -> "Figure":
    """One axes per column of ``errors`` (N, m) against time ``t`` [s], shared time axis.

    Drawn with the Agg renderer (no pyplot, no display needed); saved to ``output`` when given
    (format from the suffix). Returns the matplotlib Figure.
    """
    errors = np.asarray(errors, dtype=float)
    errors = errors[:, None] if errors.ndim == 1 else errors
    names = _labels(labels, errors.shape[1])
    fig, axes = _figure(errors.shape[1], 1.6 * errors.shape[1] + 1.0)
    for ax, column, name in zip(axes, errors.T, names):
        ax.plot(t, column, linewidth=0.8)
        ax.set_ylabel(f"{name} [{unit}]")
        ax.grid(True, linewidth=0.3)
    axes[-1].set_xlabel("time [s]")
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    if output is not None:
        _save(fig, output)
    return fig


def plot_error_boxplot(errors, labels: Optional[Sequence[str]] = None, output=None,
                       unit: str = "deg", title: Optional[str] = None) -> "Figure":
    """Box plot of each column of ``errors`` (N, m), or of each array in a list of arrays
    (recordings of different lengths): median, quartiles, whiskers at 1.5 IQR, outliers.
    Agg renderer; saved to ``output`` when given. Returns the Figure."""
    if isinstance(errors, np.ndarray) and errors.ndim == 2:
        columns = list(errors.T)
    elif isinstance(errors, np.ndarray) and errors.ndim == 1:
        columns = [errors]
    else:
        columns = [np.asarray(c, dtype=float).ravel() for c in errors]
    names = _labels(labels, len(columns))
    fig, axes = _figure(1, 4.5)
    ax = axes[0]
    ax.boxplot(columns)
    ax.set_xticks(range(1, len(columns) + 1), names)
    ax.set_ylabel(f"error [{unit}]")
    ax.grid(True, axis="y", linewidth=0.3)
    if title:
        ax.set_title(title)
    fig.tight_layout()
    if output is not None:
        _save(fig, output)
    return fig
