r"""Piecewise-polynomial table interpolation with MSL 4.0.0 semantics.

The numerical core of ``Modelica.Blocks.Sources.CombiTimeTable``
(:class:`TimeTable`) and ``Modelica.Blocks.Tables.CombiTable1Ds``
(:class:`Table1D`), written after ``ModelicaStandardTables.c`` (MSL
v4.0.0).  Pure numpy.

Representation
--------------
A table ``[t_i, y_i]`` (``i = 1..n``, ``t`` non-decreasing) is cut into
*sections* at repeated abscissae: two consecutive rows with (nearly, see
:func:`~.table_data.is_nearly_equal`) the same time form a *jump*.  Each
section is interpolated on its own, and the whole table becomes a list of
breakpoints ``b_0 < b_1 < ... < b_K`` (the distinct times) with one cubic
per interval ``[b_k, b_{k+1})``::

    y(tau) = a_0 + a_1 v + a_2 v^2 + a_3 v^3,     v = tau - b_k

plus one polynomial for ``tau < b_0`` and one for ``tau >= b_K``
(extrapolation).  The function is right-continuous: at a jump it takes the
value of the second row, the left limit is the value of the first row.

For a section with points ``(x_j, y_j)``, ``h_j = x_{j+1} - x_j`` and the
divided differences ``d_j = (y_{j+1} - y_j)/h_j``:

* ``LinearSegments``: ``a_0 = y_j, a_1 = d_j``.
* ``ConstantSegments``: ``a_0 = y_j`` (the value of the last row with
  ``x_j <= tau``).
* the four cubic Hermite splines (sections of 3 or more points; sections
  of 2 points are linear, as MSL does for tables of 2 rows): with slopes
  ``s_j`` at the points,

  .. math::

      a_0 = y_j,\quad a_1 = s_j,\quad
      a_2 = (3 d_j - 2 s_j - s_{j+1})/h_j,\quad
      a_3 = (s_j + s_{j+1} - 2 d_j)/h_j^2 .

  The slopes are those of ``ModelicaStandardTables.c``:

  - ``ContinuousDerivative`` (Akima 1970): extend the differences by two
    on each side, ``d_{-1} = 2 d_0 - d_1``, ``d_{-2} = 3 d_0 - 2 d_1``,
    ``d_{m-1} = 2 d_{m-2} - d_{m-3}``, ``d_m = 3 d_{m-2} - 2 d_{m-3}``
    (Akima's end condition, MSL ``akimaSpline1DInit``); then with
    ``w_1 = |d_{j+1} - d_j|``, ``w_2 = |d_{j-1} - d_{j-2}|``:
    ``s_j = (w_1 d_{j-1} + w_2 d_j)/(w_1 + w_2)``, or
    ``(d_{j-1} + d_j)/2`` if ``w_1 + w_2 = 0``.
  - ``ModifiedContinuousDerivative`` (makima, Ionita 2019): the same with
    ``w_1 = |d_{j+1} - d_j| + |d_{j+1} + d_j|/2``,
    ``w_2 = |d_{j-1} - d_{j-2}| + |d_{j-1} + d_{j-2}|/2`` and ``s_j = 0`` if
    ``w_1 + w_2 = 0``.
  - ``MonotoneContinuousDerivative1`` (Fritsch-Butland 1984): end slopes
    ``s_0 = d_0``, ``s_{m-1} = d_{m-2}``; inner slopes ``0`` where
    ``d_{j-1} d_j <= 0``, else
    ``s_j = 3 (h_{j-1} + h_j) / ((h_{j-1} + 2 h_j)/d_{j-1} + (2 h_{j-1} + h_j)/d_j)``.
  - ``MonotoneContinuousDerivative2`` (Steffen 1990): end slopes as above;
    inner slopes ``0`` where ``d_{j-1} d_j <= 0``, else
    ``p = (d_{j-1} h_j + d_j h_{j-1})/(h_{j-1} + h_j)`` and
    ``s_j = p`` if ``|p|/2 <= min(|d_{j-1}|, |d_j|)``, otherwise
    ``s_j = 2 sign(d_{j-1}) min(|d_{j-1}|, |d_j|)``.

Extrapolation (MSL ``Extrapolation``)
-------------------------------------
* ``HoldLastPoint``: the first/last table value.
* ``LastTwoPoints``: a straight line through the end point with the end
  slope: for linear and constant segments the line through the first/last
  two rows (constant if they are a jump), for the splines the spline's
  slope at the end (``a_1 = s_0``, resp. ``y'(b_K)``).
* ``Periodic``: the table repeats with period ``T = t_n - t_1``; at a
  period boundary the value of the first row holds (right limit), the
  left limit is the last row (for ``ConstantSegments`` the row before it:
  the last row's value is never used).  As in MSL, the splines are built
  with their non-periodic end conditions and then repeated, so their
  derivative may jump at the period boundary.
* ``NoExtrapolation``: :class:`TableRangeError` outside ``[t_1, t_n]``.

A table with a single row is the constant row (no interpolation, no
extrapolation), as in MSL.

Simulation time (CombiTimeTable)
--------------------------------
For simulation time ``t`` (``timeScale`` ``s``, ``shiftTime`` ``t_s``,
``offset`` ``o``, ``startTime`` ``t_0``)::

    y(t) = o                          for t <  t_0
    y(t) = o + f((t - t_s)/s)         for t >= t_0
    d^k y/dt^k = f^(k)((t - t_s)/s) / s^k

where ``f`` is the table function above.  Its breakpoints are at the
simulation times ``E_k = t_s + s (b_k + n T)``, plus ``t_0``; these are the
time events of the table, and :meth:`TimeTable.piece` returns the
polynomial (in simulation time) valid up to the next one.
"""

from __future__ import annotations

import math
from typing import NamedTuple, Optional, Sequence, Tuple, Union

import numpy as np

from .table_data import TableFileError, is_nearly_equal, validate_time_table

__all__ = [
    "TimeTable",
    "Table1D",
    "Polynomial1D",
    "TableRangeError",
    "SMOOTHNESS",
    "EXTRAPOLATION",
    "TIME_EVENTS",
    "akima_slopes",
    "fritsch_butland_slopes",
    "steffen_slopes",
    "hermite_coefficients",
]

#: MSL ``Modelica.Blocks.Types.Smoothness`` names, in enumeration order
SMOOTHNESS = (
    "LinearSegments",
    "ContinuousDerivative",
    "ConstantSegments",
    "MonotoneContinuousDerivative1",
    "MonotoneContinuousDerivative2",
    "ModifiedContinuousDerivative",
)
#: MSL ``Modelica.Blocks.Types.Extrapolation`` names, in enumeration order
EXTRAPOLATION = ("HoldLastPoint", "LastTwoPoints", "Periodic",
                 "NoExtrapolation")

#: MSL ``Modelica.Blocks.Types.TimeEvents`` names, in enumeration order
TIME_EVENTS = ("Always", "AtDiscontinuities", "NoTimeEvents")

_SPLINES = ("ContinuousDerivative", "MonotoneContinuousDerivative1",
            "MonotoneContinuousDerivative2", "ModifiedContinuousDerivative")


class TableRangeError(ValueError):
    """Evaluation outside the table with ``extrapolation = NoExtrapolation``.

    Attributes ``time`` (the offending abscissa, simulation time for
    :class:`TimeTable`), ``lower`` and ``upper`` (the admissible range in
    the same units).
    """

    def __init__(self, time: float, lower: float, upper: float,
                 what: str = "Time"):
        self.time = float(time)
        self.lower = float(lower)
        self.upper = float(upper)
        side = ("greater than or equal to the minimum" if time < lower
                else "less than or equal to the maximum")
        bound = lower if time < lower else upper
        super().__init__(
            f"Extrapolation error: {what} (={self.time!r}) must be {side} "
            f"abscissa value (={bound!r}) defined in the table; the table "
            f"range is [{self.lower!r}, {self.upper!r}] and extrapolation = "
            "NoExtrapolation")

    def __reduce__(self):
        return (type(self), (self.time, self.lower, self.upper))


def _enum_name(value, names, kind):
    """Accept 'Name', 'Modelica.Blocks.Types.X.Name', an int code, an enum."""
    if isinstance(value, (int, np.integer)) and not isinstance(value, bool):
        if 1 <= int(value) <= len(names):
            return names[int(value) - 1]
    elif isinstance(value, str) or hasattr(value, "name"):
        name = value if isinstance(value, str) else value.name
        name = str(name).rsplit(".", 1)[-1]
        if name in names:
            return name
    raise ValueError(f"unknown {kind} {value!r}; expected one of "
                     f"{', '.join(names)} (or their MSL codes 1..{len(names)})")


# ---------------------------------------------------------------------------
# slopes of the cubic Hermite splines (one section, strictly increasing x)


def _differences(x, y):
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    if y.ndim == 1:
        y = y[:, None]
    h = np.diff(x)[:, None]
    return h, np.diff(y, axis=0) / h, y


def akima_slopes(x, y, modified: bool = False) -> np.ndarray:
    """Akima (``modified=False``) or makima slopes at the points, as MSL.

    ``x`` (m,) strictly increasing with m >= 3, ``y`` (m,) or (m, nc).
    Returns (m, nc).  Formulas: module docstring (``akimaSpline1DInit``,
    ``makimaSpline1DInit`` of ModelicaStandardTables.c).
    """
    h, d, y = _differences(x, y)
    m = y.shape[0]
    if m < 3:
        raise ValueError("Akima slopes need at least 3 points")
    D = np.empty((m + 3, y.shape[1]))
    D[2:m + 1] = d
    D[1] = 2 * d[0] - d[1]
    D[0] = 3 * d[0] - 2 * d[1]
    D[m + 1] = 2 * d[-1] - d[-2]
    D[m + 2] = 3 * d[-1] - 2 * d[-2]
    # point j uses D[j], D[j+1] (= d_{j-2}, d_{j-1}), D[j+2], D[j+3] (= d_j, d_{j+1})
    w1 = np.abs(D[3:] - D[2:-1])
    w2 = np.abs(D[1:-2] - D[:-3])
    if modified:
        w1 = w1 + 0.5 * np.abs(D[3:] + D[2:-1])
        w2 = w2 + 0.5 * np.abs(D[1:-2] + D[:-3])
    den = w1 + w2
    pos = den > 0
    a = np.divide(w2, den, out=np.zeros_like(den), where=pos)
    s = (1 - a) * D[1:-2] + a * D[2:-1]
    fallback = 0.0 if modified else 0.5 * D[1:-2] + 0.5 * D[2:-1]
    return np.where(pos, s, fallback)


def _inner(d):
    """d_{j-1}, d_j for the inner points and whether they share a sign."""
    d0, d1 = d[:-1], d[1:]
    same = ((d0 > 0) & (d1 > 0)) | ((d0 < 0) & (d1 < 0))
    return d0, d1, same


def fritsch_butland_slopes(x, y) -> np.ndarray:
    """Fritsch-Butland slopes (MSL ``fritschButlandSpline1DInit``).

    ``x`` (m,) strictly increasing, m >= 2; returns (m, nc).  Ends: the
    secants; inner: weighted harmonic mean of the neighbouring secants,
    zero at extrema (module docstring).
    """
    h, d, y = _differences(x, y)
    s = np.empty_like(y)
    s[0] = d[0]
    s[-1] = d[-1]
    if y.shape[0] > 2:
        d0, d1, same = _inner(d)
        h0, h1 = h[:-1], h[1:]
        with np.errstate(divide="ignore", invalid="ignore"):
            val = 3 * (h0 + h1) / ((h0 + 2 * h1) / d0 + (h1 + 2 * h0) / d1)
        s[1:-1] = np.where(same, val, 0.0)
    return s


def steffen_slopes(x, y) -> np.ndarray:
    """Steffen slopes (MSL ``steffenSpline1DInit``).

    ``x`` (m,) strictly increasing, m >= 2; returns (m, nc).  Ends: the
    secants; inner: the parabola slope, limited to twice the smaller
    neighbouring secant, zero at extrema (module docstring).
    """
    h, d, y = _differences(x, y)
    s = np.empty_like(y)
    s[0] = d[0]
    s[-1] = d[-1]
    if y.shape[0] > 2:
        d0, d1, same = _inner(d)
        h0, h1 = h[:-1], h[1:]
        p = (d0 * h1 + d1 * h0) / (h0 + h1)
        lim = np.minimum(np.abs(d0), np.abs(d1))
        half = 0.5 * np.abs(p)
        clipped = np.where(d0 > 0, 2.0, -2.0) * lim
        p = np.where((half > np.abs(d0)) | (half > np.abs(d1)), clipped, p)
        s[1:-1] = np.where(same, p, 0.0)
    return s


def hermite_coefficients(x, y, s) -> np.ndarray:
    """Cubic Hermite coefficients per interval, shape (m-1, nc, 4).

    ``c[j, :, k]`` multiplies ``(tau - x_j)**k``:
    ``[y_j, s_j, (3 d_j - 2 s_j - s_{j+1})/h_j, (s_j + s_{j+1} - 2 d_j)/h_j**2]``.
    """
    h, d, y = _differences(x, y)
    s = np.asarray(s, dtype=float)
    if s.ndim == 1:
        s = s[:, None]
    c = np.empty((y.shape[0] - 1, y.shape[1], 4))
    c[..., 0] = y[:-1]
    c[..., 1] = s[:-1]
    c[..., 2] = (3 * d - 2 * s[:-1] - s[1:]) / h
    c[..., 3] = (s[:-1] + s[1:] - 2 * d) / (h * h)
    return c


def _section_coefficients(x, y, smoothness):
    """Coefficients (m-1, nc, 4) of one section (x strictly increasing)."""
    m, nc = y.shape
    c = np.zeros((m - 1, nc, 4))
    if smoothness == "ConstantSegments":
        c[..., 0] = y[:-1]
        return c
    if smoothness == "LinearSegments" or m == 2:
        c[..., 0] = y[:-1]
        c[..., 1] = np.diff(y, axis=0) / np.diff(x)[:, None]
        return c
    if smoothness == "ContinuousDerivative":
        s = akima_slopes(x, y)
    elif smoothness == "ModifiedContinuousDerivative":
        s = akima_slopes(x, y, modified=True)
    elif smoothness == "MonotoneContinuousDerivative1":
        s = fritsch_butland_slopes(x, y)
    else:
        s = steffen_slopes(x, y)
    return hermite_coefficients(x, y, s)


def _poly_eval(c, v, derivative):
    """sum_k c[..., k] d^j/dv^j v^k for coefficient arrays c (..., 4)."""
    out = np.zeros(np.broadcast_shapes(c.shape[:-1], np.shape(v)))
    with np.errstate(over="ignore", invalid="ignore"):   # huge values -> inf
        for k in range(3, derivative - 1, -1):
            fac = math.factorial(k) // math.factorial(k - derivative)
            out = out * v + fac * c[..., k]
    return out


class _Pieces:
    """Breakpoints and polynomials of a table function f(tau).

    * ``bp`` (K+1,): distinct abscissae ``b_0 < ... < b_K``;
    * ``coef`` (K+3, nc, 4) and ``origin`` (K+3,): index 0 is the left
      extrapolation (``tau < b_0``), 1..K the intervals, K+1 the right
      extrapolation (``tau >= b_K``), K+2 the "end" polynomial used exactly
      at ``b_K`` when the table is not extrapolated (value of the last
      row, slope of the last interval at its end).
    * ``first_section``/``last_section`` sizes (rows).
    """

    def __init__(self, x, y, smoothness, extrapolation):
        n, nc = y.shape
        jump = is_nearly_equal(x[:-1], x[1:])
        cuts = [0] + [int(i) + 1 for i in np.nonzero(jump)[0]] + [n]
        bp = [x[0]]
        origin = [x[0]]                 # left extrapolation
        coefs = [np.zeros((nc, 4))]
        sections = []
        for r0, r1 in zip(cuts[:-1], cuts[1:]):
            sections.append((r0, r1))
            if r1 - r0 < 2:
                continue
            xs, ys = x[r0:r1], y[r0:r1]
            c = _section_coefficients(xs, ys, smoothness)
            coefs.extend(c)
            origin.extend(xs[:-1])
            bp.extend(xs[1:])
        self.bp = np.array(bp, dtype=float)
        self.K = len(bp) - 1

        first, last = sections[0], sections[-1]
        self.first_section = first[1] - first[0]
        self.last_section = last[1] - last[0]
        linear_like = smoothness in ("LinearSegments", "ConstantSegments")

        # slopes at the two ends (for LastTwoPoints and the end polynomial)
        if self.first_section == 1:
            left_slope = np.zeros(nc)
        elif linear_like or self.first_section == 2:
            left_slope = (y[1] - y[0]) / (x[1] - x[0])
        else:
            left_slope = coefs[1][:, 1].copy()
        if self.last_section == 1:
            right_slope = np.zeros(nc)
        elif linear_like or self.last_section == 2:
            right_slope = (y[-1] - y[-2]) / (x[-1] - x[-2])
        else:
            cl = coefs[-1]
            hl = x[-1] - origin[-1]
            right_slope = _poly_eval(cl, hl, 1)

        left = np.zeros((nc, 4))
        right = np.zeros((nc, 4))
        left[:, 0] = y[0]
        right[:, 0] = y[-1]
        if extrapolation == "LastTwoPoints":
            left[:, 1] = left_slope
            right[:, 1] = right_slope
        end = np.zeros((nc, 4))
        end[:, 0] = y[-1]
        if smoothness != "ConstantSegments":
            end[:, 1] = right_slope
        coefs[0] = left
        coefs.append(right)
        origin.append(self.bp[-1])
        coefs.append(end)
        origin.append(self.bp[-1])
        self.coef = np.array(coefs)
        self.origin = np.array(origin, dtype=float)


def _check_finite(pieces, x, source):
    """Differences of huge table values may overflow: refuse such tables."""
    with np.errstate(over="ignore", invalid="ignore"):
        steps = np.diff(x)
    if not np.all(np.isfinite(steps)):
        raise TableFileError(
            "the steps of the first column overflow (|t[i+1] - t[i]| too "
            "large to represent)", source)
    if not np.all(np.isfinite(pieces.coef)):
        raise TableFileError(
            "the table values are too large to interpolate (the polynomial "
            "coefficients overflow)", source)


def _as_1d(t):
    arr = np.asarray(t, dtype=float)
    return arr.ndim == 0, np.atleast_1d(arr).ravel()


def _check_derivative(derivative):
    if not isinstance(derivative, (int, np.integer)) or not 0 <= derivative <= 3:
        raise ValueError(f"derivative must be 0, 1, 2 or 3, got {derivative!r}")
    return int(derivative)


# ---------------------------------------------------------------------------
# CombiTimeTable


class TimeTable:
    """Interpolation of a CombiTimeTable with MSL 4.0.0 semantics.

    Parameters (names and defaults as in MSL)
    -----------------------------------------
    table : array (n, m)
        First column time, the others data.  Validated with
        :func:`~.table_data.validate_time_table` (non-decreasing time, at
        most two equal consecutive times = a jump, finite values).
    columns : sequence of int, optional
        1-based columns to interpolate; default ``2..m``.
    smoothness : str or int
        One of :data:`SMOOTHNESS` (or the MSL code 1..6).
    extrapolation : str or int
        One of :data:`EXTRAPOLATION` (or the MSL code 1..4).
    timeScale : float > 0
        Unit of the time column: table time = (t - shiftTime)/timeScale.
    offset : float or sequence
        Added to the outputs (one value for all, or one per column).
    startTime : float
        Output = offset for t < startTime (may be -inf).
    shiftTime : float, optional
        Shift of the time column; default ``startTime`` (MSL 4.0).

    The smooth methods cannot jump, so a table with repeated times is split
    into sections at the jumps, each interpolated on its own (MSL 4.0.0
    itself rejects repeated times for the cubic methods; for tables it
    accepts, the result is the same).
    timeEvents : str or int
        One of :data:`TIME_EVENTS` (or the MSL code 1..3): where the solver
        stops for a new piece. Always: at every breakpoint (MSL's default);
        AtDiscontinuities: only where the signal jumps, the pieces between
        are evaluated as a function of time inside the integrator
        (:meth:`pieces`); NoTimeEvents: never. :meth:`piece` reports every
        breakpoint whatever the setting.
    """

    def __init__(self, table, columns: Optional[Sequence[int]] = None,
                 smoothness: Union[str, int] = "LinearSegments",
                 extrapolation: Union[str, int] = "LastTwoPoints",
                 timeScale: float = 1.0, offset=0.0, startTime: float = 0.0,
                 shiftTime: Optional[float] = None, *,
                 timeEvents: Union[str, int] = "Always",
                 source: Optional[str] = None):
        tab = validate_time_table(table, source)
        self.timeEvents = _enum_name(timeEvents, TIME_EVENTS, "timeEvents")
        tab.flags.writeable = False
        self.table = tab            #: the validated table (read-only copy)
        self.smoothness = _enum_name(smoothness, SMOOTHNESS, "smoothness")
        self.extrapolation = _enum_name(extrapolation, EXTRAPOLATION,
                                        "extrapolation")
        ncol_tab = tab.shape[1]
        if columns is None:
            columns = range(2, ncol_tab + 1)
        cols = [int(c) for c in np.atleast_1d(np.asarray(columns))]
        if not cols:
            raise ValueError("columns must name at least one column")
        for c in cols:
            if not 1 <= c <= ncol_tab:
                raise ValueError(
                    f"column index {c} is out of range for a table with "
                    f"{ncol_tab} columns (1-based)")
        self.columns = tuple(cols)
        self.ncols = len(cols)
        off = np.atleast_1d(np.asarray(offset, dtype=float)).ravel()
        if off.size == 1:
            off = np.full(self.ncols, off[0])
        elif off.size != self.ncols:
            raise ValueError(f"offset has {off.size} values but "
                             f"{self.ncols} columns are interpolated")
        if not np.all(np.isfinite(off)):
            raise ValueError("offset must be finite")
        self.offset = off
        self.timeScale = float(timeScale)
        if not (math.isfinite(self.timeScale) and self.timeScale > 0):
            raise ValueError(f"timeScale must be positive and finite, got "
                             f"{timeScale!r}")
        self.startTime = float(startTime)
        if math.isnan(self.startTime) or self.startTime == math.inf:
            raise ValueError(f"startTime must be a number < inf, got "
                             f"{startTime!r}")
        self.shiftTime = (self.startTime if shiftTime is None
                          else float(shiftTime))
        if not math.isfinite(self.shiftTime):
            raise ValueError(f"shiftTime must be finite, got {self.shiftTime!r}"
                             " (set it explicitly when startTime = -inf)")

        x = tab[:, 0]
        y = tab[:, [c - 1 for c in cols]]
        self._single = tab.shape[0] == 1
        self._periodic = self.extrapolation == "Periodic" and not self._single
        if self._single:
            self._row = y[0].copy()
            return
        if self._periodic and not x[-1] > x[0]:
            raise TableFileError(
                f"table does not have a positive period (t_max - t_min = "
                f"{x[-1] - x[0]!r}) for periodic extrapolation", source)
        with np.errstate(over="ignore", invalid="ignore"):
            self._p = _Pieces(x, y, self.smoothness, self.extrapolation)
            # period in table units (0 when not periodic: n is always 0)
            self._T = float(x[-1] - x[0]) if self._periodic else 0.0
            self._Es = self.shiftTime + self.timeScale * self._p.bp
        _check_finite(self._p, x, source)
        if self._periodic and self._p.K == 0:
            raise TableFileError(
                "table does not have a positive period for periodic "
                "extrapolation: all its times are (nearly) equal", source)
        if not (np.all(np.isfinite(self._Es)) and math.isfinite(self._T)
                and math.isfinite(self._T * self.timeScale)):
            raise TableFileError(
                "the table times overflow in simulation time (shiftTime + "
                "timeScale*t is not finite)", source)

    # -- MSL parameters ---------------------------------------------------

    @property
    def t_minScaled(self) -> float:
        """First abscissa of the table (table units, no shift)."""
        return float(self.table[0, 0])

    @property
    def t_maxScaled(self) -> float:
        """Last abscissa of the table (table units, no shift)."""
        return float(self.table[-1, 0])

    @property
    def t_min(self) -> float:
        """``t_minScaled*timeScale`` (as MSL: without shiftTime)."""
        return self.t_minScaled * self.timeScale

    @property
    def t_max(self) -> float:
        """``t_maxScaled*timeScale`` (as MSL: without shiftTime)."""
        return self.t_maxScaled * self.timeScale

    @property
    def period(self) -> Optional[float]:
        """Period in simulation time for periodic extrapolation, else None."""
        return self._T * self.timeScale if self._periodic else None

    # -- locating pieces --------------------------------------------------

    def _E(self, n, k):
        """Simulation time of breakpoint k of period n (k may be -1..K+1)."""
        p = self._p
        if self._periodic:
            wrap = k >= p.K
            n = np.where(wrap, n + 1, n)
            k = np.where(wrap, k - p.K, k)
            with np.errstate(over="ignore", invalid="ignore"):
                return self.shiftTime + self.timeScale * (p.bp[k] + n * self._T)
        Es = np.concatenate(([-np.inf], self._Es, [np.inf]))
        return Es[np.clip(k, -1, p.K + 1) + 1]

    def _step(self, n, k, mask, direction):
        if not mask.any():
            return n, k
        k = np.where(mask, k + direction, k)
        if self._periodic:
            K = self._p.K
            n = np.where(k < 0, n - 1, np.where(k >= K, n + 1, n))
            k = np.mod(k, K)
        else:
            k = np.clip(k, -1, self._p.K)
        return n, k

    def _locate(self, t, left: bool):
        """(n, k): period and piece index with E(n,k) <= t < E(n,k+1).

        With ``left`` the half-open interval is the other way round
        (E(n,k) < t <= E(n,k+1)), which selects the left limit.
        ``k`` is -1 (left extrapolation) .. K (right extrapolation) for a
        non-periodic table, 0..K-1 for a periodic one.
        """
        p = self._p
        with np.errstate(over="ignore", invalid="ignore"):
            tau = (t - self.shiftTime) / self.timeScale
        side = "left" if left else "right"
        if self._periodic:
            with np.errstate(over="ignore", invalid="ignore"):
                n = np.floor((tau - p.bp[0]) / self._T)
                tl = tau - n * self._T
            k = np.searchsorted(p.bp, tl, side=side) - 1
            n = np.where(k < 0, n - 1, np.where(k >= p.K, n + 1, n))
            k = np.mod(k, p.K)
        else:
            n = np.zeros_like(tau)
            k = np.searchsorted(p.bp, tau, side=side) - 1
        # make the result consistent with the event times in simulation time
        for _ in range(64):
            lo = self._E(n, k)
            hi = self._E(n, k + 1)
            back = (t <= lo) if left else (t < lo)
            fwd = (t > hi) if left else (t >= hi)
            if not (back.any() or fwd.any()):
                break
            n, k = self._step(n, k, back, -1)
            n, k = self._step(n, k, fwd, +1)
        return n, k

    def _range_check(self, t, k, left):
        """NoExtrapolation: raise for the first t outside [E_0, E_K].

        (right lookup: k = K only for t >= E_K, and t = E_K is admissible;
        left lookup: k = -1 means t <= E_0 and k = K means t > E_K, both
        are limits from outside the table.)
        """
        if self.extrapolation != "NoExtrapolation":
            return
        K = self._p.K
        if left:
            bad = (k < 0) | (k >= K)
        else:
            bad = (k < 0) | ((k >= K) & (t > self._Es[-1]))
        if bad.any():
            raise TableRangeError(t[np.argmax(bad)], self._Es[0], self._Es[-1])

    def _index(self, k, t):
        """Row of _Pieces.coef for piece k (the 'end' polynomial at E_K)."""
        K = self._p.K
        idx = k + 1
        if self.extrapolation == "NoExtrapolation" and not self._periodic:
            idx = np.where(k >= K, K + 2, idx)
        return idx

    # -- evaluation -------------------------------------------------------

    def _evaluate(self, t, derivative, left):
        derivative = _check_derivative(derivative)
        scalar, t = _as_1d(t)
        if not np.all(np.isfinite(t)):
            raise ValueError("time must be finite")
        out = np.zeros((t.size, self.ncols))
        active = (t > self.startTime) if left else (t >= self.startTime)
        if derivative == 0:
            out[~active] = self.offset
        ta = t[active]
        if ta.size:
            if self._single:
                val = (np.broadcast_to(self._row + self.offset,
                                       (ta.size, self.ncols))
                       if derivative == 0 else 0.0)
            else:
                p = self._p
                n, k = self._locate(ta, left)
                self._range_check(ta, k, left)
                idx = self._index(k, ta)
                with np.errstate(over="ignore", invalid="ignore"):
                    tau = (ta - self.shiftTime) / self.timeScale - n * self._T
                    v = tau - p.origin[idx]
                val = _poly_eval(p.coef[idx], v[:, None], derivative)
                if derivative:
                    val = val / self.timeScale ** derivative
                else:
                    val = val + self.offset
            out[active] = val
        return out[0] if scalar else out

    def evaluate(self, t, derivative: int = 0) -> np.ndarray:
        """Outputs (or their ``derivative``-th time derivative) at times t.

        ``t`` scalar -> shape (ncols,); array -> (len(t), ncols).
        Right-continuous: at a jump the value after it.  ``derivative`` 0..3
        (the derivative of the piece valid at t: right derivative at a
        breakpoint; zero for constant segments and before startTime).
        Raises :class:`TableRangeError` (NoExtrapolation) for t outside
        ``[shiftTime + t_minScaled*timeScale, shiftTime + t_maxScaled*timeScale]``
        (and t >= startTime).
        """
        return self._evaluate(t, derivative, left=False)

    def evaluate_left(self, t, derivative: int = 0) -> np.ndarray:
        """Left limits ``lim_{tau -> t-}`` of :meth:`evaluate` (same shapes)."""
        return self._evaluate(t, derivative, left=True)

    # -- piece protocol ---------------------------------------------------

    def piece(self, t: float) -> Tuple[float, np.ndarray, float]:
        """The polynomial valid from ``t`` to the next time event.

        Returns ``(t_origin, coefficients, t_next_event)`` such that for
        ``t <= tau < t_next_event``::

            y_col(tau) = sum_k coefficients[col, k] * (tau - t_origin)**k

        in simulation time (timeScale, shiftTime, startTime and offset are
        folded in: ``coefficients[:, k] = a_k / timeScale**k``, plus the
        offset in ``k = 0``).  ``coefficients`` has shape (ncols, 4).  At an
        event (``t`` = a breakpoint) the piece is the one after it (right
        limit).  ``t_next_event > t`` is the next breakpoint, jump, period
        boundary, table end or startTime, or ``inf``.

        NoExtrapolation: raises :class:`TableRangeError` for ``t`` outside
        the table (and ``t >= startTime``); at exactly the table end the
        piece holds for that instant only, signalled by
        ``t_next_event == t``.
        """
        t = float(t)
        if not math.isfinite(t):
            raise ValueError("time must be finite")
        coef = np.zeros((self.ncols, 4))
        if t < self.startTime:
            coef[:, 0] = self.offset
            return t, coef, self.startTime
        if self._single:
            coef[:, 0] = self._row + self.offset
            return t, coef, math.inf
        p = self._p
        ta = np.array([t])
        n, k = self._locate(ta, left=False)
        self._range_check(ta, k, left=False)
        idx = int(self._index(k, ta)[0])
        n0, k0 = float(n[0]), int(k[0])
        with np.errstate(over="ignore", invalid="ignore"):
            scale = self.timeScale ** -np.arange(4.0)
            coef = p.coef[idx] * scale
            coef[:, 0] += self.offset
            t_origin = self.shiftTime + self.timeScale * (p.origin[idx]
                                                          + n0 * self._T)
        if self.extrapolation == "NoExtrapolation" and k0 >= p.K:
            return float(t_origin), coef, t
        t_next = float(self._E(n, k + 1)[0])
        return float(t_origin), coef, t_next

    def pieces(self, t0: float, t1: float):
        """Every piece of :meth:`piece` met from ``t0`` up to ``t1``, for evaluation as a
        function of time (timeEvents other than Always).

        Returns ``(starts, origins, coefficients, jumps)``: piece k holds on
        [starts[k], starts[k+1]) (the last one from starts[-1] on) with
        y = sum_j coefficients[k, :, j] * (t - origins[k])**j; ``jumps[k]`` tells
        whether the signal jumps at starts[k] (k >= 1; False for k = 0). The pieces are
        those of :meth:`piece` at each start (t0 and the events of :meth:`event_times` in
        between), computed for all starts at once.
        """
        t0, t1 = float(t0), float(t1)
        ev = self.event_times(t0, t1)
        starts = np.concatenate(([t0], ev[(ev > t0) & (ev < t1)]))
        m = len(starts)
        coefs = np.zeros((m, self.ncols, 4))
        origins = starts.copy()
        coefs[:, :, 0] = self.offset                     # before startTime: the offset
        inside = starts >= self.startTime
        if self._single:
            coefs[inside, :, 0] = self._row + self.offset
        elif np.any(inside):
            ta = starts[inside]
            n, k = self._locate(ta, left=False)
            self._range_check(ta, k, left=False)
            idx = self._index(k, ta)
            p = self._p
            with np.errstate(over="ignore", invalid="ignore"):
                c = p.coef[idx] * self.timeScale ** -np.arange(4.0)
                c[:, :, 0] += self.offset
                origins[inside] = self.shiftTime + self.timeScale * (p.origin[idx] +
                                                                     n * self._T)
            coefs[inside] = c
        powers = np.arange(4.0)
        left = np.einsum("kcj,kj->kc", coefs[:-1],
                         (starts[1:] - origins[:-1])[:, None] ** powers)
        right = np.einsum("kcj,kj->kc", coefs[1:],
                          (starts[1:] - origins[1:])[:, None] ** powers)
        jumps = np.concatenate(([False], np.any(np.abs(left - right) >
                                                1e-12 * (1.0 + np.abs(right)), axis=1)))
        return starts, origins, coefs, jumps

    def event_times(self, t0: float, t1: float) -> np.ndarray:
        """Sorted time events in ``[t0, t1]`` (both ends included).

        These are startTime and the simulation times ``E`` >= startTime of
        all breakpoints (every distinct table time, including jumps, the
        table ends and, when periodic, the period boundaries), i.e. the
        instants where :meth:`piece` switches polynomial.
        """
        t0, t1 = float(t0), float(t1)
        ev = []
        if math.isfinite(self.startTime) and t0 <= self.startTime <= t1:
            ev.append(self.startTime)
        lo = max(t0, self.startTime)
        if not self._single and lo <= t1:
            p = self._p
            if self._periodic:
                ts, T = self.timeScale, self._T
                n_lo = math.floor(((lo - self.shiftTime) / ts - p.bp[0]) / T) - 1
                n_hi = math.floor(((t1 - self.shiftTime) / ts - p.bp[0]) / T) + 1
                count = (n_hi - n_lo + 1) * p.K
                if count > 10_000_000:
                    raise ValueError(f"[{t0}, {t1}] holds about {count} table "
                                     "events; ask for a shorter range")
                nn = np.repeat(np.arange(n_lo, n_hi + 1, dtype=float), p.K)
                kk = np.tile(np.arange(p.K), n_hi - n_lo + 1)
                E = self._E(nn, kk)
            else:
                E = self._Es
            ev.extend(E[(E >= lo) & (E <= t1)])
        return np.unique(np.array(ev, dtype=float))

    def __repr__(self):
        return (f"TimeTable({self.table.shape[0]}x{self.table.shape[1]}, "
                f"columns={list(self.columns)}, smoothness={self.smoothness!r}, "
                f"extrapolation={self.extrapolation!r})")


# ---------------------------------------------------------------------------
# CombiTable1Ds


class Polynomial1D(NamedTuple):
    """A 1-D table function as polynomial pieces (see :meth:`Table1D.polynomial`)."""

    breakpoints: np.ndarray     #: (K+1,) distinct abscissae, increasing
    origins: np.ndarray         #: (K+3,) expansion point of each piece
    coefficients: np.ndarray    #: (K+3, ncols, 4) coefficients of (u - origin)**k


class Table1D:
    """Interpolation of a CombiTable1Ds (y = f(u)) with MSL 4.0.0 semantics.

    ``table`` (n, m): first column u (strictly increasing, as MSL requires
    for 1-D tables), the others data; ``columns`` 1-based, default 2..m;
    ``smoothness`` and ``extrapolation`` as for :class:`TimeTable`.
    Periodic extrapolation maps u into ``[u_min, u_max]`` as MSL does
    (``u_max + k T`` maps to ``u_max``, ``u_min - k T`` to ``u_min``).
    """

    def __init__(self, table, columns: Optional[Sequence[int]] = None,
                 smoothness: Union[str, int] = "LinearSegments",
                 extrapolation: Union[str, int] = "LastTwoPoints", *,
                 source: Optional[str] = None):
        tab = validate_time_table(table, source)
        x = tab[:, 0]
        if tab.shape[0] > 1:
            bad = np.nonzero(~(x[1:] > x[:-1]) | is_nearly_equal(x[:-1], x[1:]))[0]
            if bad.size:
                i = int(bad[0])
                raise TableFileError(
                    f"the first column of the table is not strictly "
                    f"increasing at row {i + 2} (u = {x[i + 1]!r} after "
                    f"{x[i]!r}); 1-D tables cannot jump", source, row=i + 2)
        tab.flags.writeable = False
        self.table = tab
        self.smoothness = _enum_name(smoothness, SMOOTHNESS, "smoothness")
        self.extrapolation = _enum_name(extrapolation, EXTRAPOLATION,
                                        "extrapolation")
        if columns is None:
            columns = range(2, tab.shape[1] + 1)
        cols = [int(c) for c in np.atleast_1d(np.asarray(columns))]
        if not cols:
            raise ValueError("columns must name at least one column")
        for c in cols:
            if not 1 <= c <= tab.shape[1]:
                raise ValueError(
                    f"column index {c} is out of range for a table with "
                    f"{tab.shape[1]} columns (1-based)")
        self.columns = tuple(cols)
        self.ncols = len(cols)
        y = tab[:, [c - 1 for c in cols]]
        self._single = tab.shape[0] == 1
        if self._single:
            self._row = y[0].copy()
            return
        with np.errstate(over="ignore", invalid="ignore"):
            self._p = _Pieces(x, y, self.smoothness, self.extrapolation)
            period = float(x[-1] - x[0])
        _check_finite(self._p, x, source)
        if self.extrapolation == "Periodic" and not math.isfinite(period):
            raise TableFileError("the period u_max - u_min overflows", source)

    @property
    def u_min(self) -> float:
        return float(self.table[0, 0])

    @property
    def u_max(self) -> float:
        return float(self.table[-1, 0])

    def polynomial(self) -> "Polynomial1D":
        """The function f(u) of :meth:`evaluate` as breakpoints and polynomial pieces.

        With ``b = breakpoints`` (``b_0 = u_min < ... < b_K = u_max``), piece ``j``
        is ``f(u) = sum_k coefficients[j, :, k] * (u - origins[j])**k`` and

        * ``j = 0`` for ``u < b_0`` (left extrapolation),
        * ``j = k + 1`` for ``b_k <= u < b_{k+1}``,
        * ``j = K + 2`` at exactly ``u = b_K`` (the last row),
        * ``j = K + 1`` for ``u > b_K`` (right extrapolation).

        Extrapolation ``Periodic`` maps u into ``[u_min, u_max]`` first and
        ``NoExtrapolation`` refuses u outside it (see :meth:`evaluate`); the
        extrapolation pieces then never apply.  A table of one row gives
        ``K = 0`` and three constant pieces.  The arrays are read-only copies.
        """
        if self._single:
            coef = np.zeros((3, self.ncols, 4))
            coef[:, :, 0] = self._row
            bp = np.array([self.u_min])
            origin = np.full(3, self.u_min)
        else:
            bp, origin, coef = (self._p.bp.copy(), self._p.origin.copy(),
                                self._p.coef.copy())
        for a in (bp, origin, coef):
            a.flags.writeable = False
        return Polynomial1D(bp, origin, coef)

    def evaluate(self, u, derivative: int = 0) -> np.ndarray:
        """Outputs (or d^k/du^k) at u: scalar -> (ncols,), array -> (len, ncols)."""
        derivative = _check_derivative(derivative)
        scalar, u = _as_1d(u)
        if not np.all(np.isfinite(u)):
            raise ValueError("u must be finite")
        if self._single:
            out = np.zeros((u.size, self.ncols))
            if derivative == 0:
                out[:] = self._row
            return out[0] if scalar else out
        p = self._p
        lo, hi = self.u_min, self.u_max
        if self.extrapolation == "Periodic":
            T = hi - lo
            u = np.where(u < lo, lo + np.mod(u - lo, T),
                         np.where(u > hi, hi - np.mod(hi - u, T), u))
        elif self.extrapolation == "NoExtrapolation":
            bad = (u < lo) | (u > hi)
            if bad.any():
                raise TableRangeError(u[np.argmax(bad)], lo, hi, what="u")
        k = np.searchsorted(p.bp, u, side="right") - 1
        idx = k + 1
        # exactly at u_max inside the table: value of the last row
        idx = np.where((k >= p.K) & (u <= hi), p.K + 2, idx)
        v = u - p.origin[idx]
        out = _poly_eval(p.coef[idx], v[:, None], derivative)
        return out[0] if scalar else out

    def __repr__(self):
        return (f"Table1D({self.table.shape[0]}x{self.table.shape[1]}, "
                f"columns={list(self.columns)}, smoothness={self.smoothness!r}, "
                f"extrapolation={self.extrapolation!r})")
