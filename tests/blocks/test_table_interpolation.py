"""Tests of library/blocks/tables/interpolation.py (MSL CombiTimeTable semantics).

Independent checks: np.interp (linear), a textbook Akima implementation
written here (and scipy's Akima1DInterpolator, whose end condition is the
same as MSL's: d_{-1} = 2 d_0 - d_1, d_{-2} = 3 d_0 - 2 d_1; the two differ
only in the degenerate case w_1 + w_2 ~ 0, where scipy uses a relative
cut-off of 1e-9 and MSL an exact zero test, so random data are used),
scipy's makima, hand-computed Fritsch-Butland and Steffen values, finite
differences, and the MSL reference results of
ModelicaTest.Tables.CombiTimeTable.Test1/Test4/Test9 (Dymola).
"""

import csv
import importlib
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.interpolate import Akima1DInterpolator, PchipInterpolator

ROOT = Path(__file__).resolve().parents[2]


from acausal.library.blocks.tables import interpolation as ip  # noqa: E402
from acausal.library.blocks.tables import table_data as td  # noqa: E402
TimeTable, Table1D = ip.TimeTable, ip.Table1D
TableRangeError, TableFileError = ip.TableRangeError, td.TableFileError

SMOOTH = ["ContinuousDerivative", "ModifiedContinuousDerivative",
          "MonotoneContinuousDerivative1", "MonotoneContinuousDerivative2"]
ALL_SMOOTHNESS = list(ip.SMOOTHNESS)

# ModelicaTest.Tables.CombiTimeTable (MSL v4.0.0)
TEST1 = [[0.1, 0], [0.3, 0], [0.5, -1], [0.51, -2], [0.51, -3], [0.6, -2],
         [0.7, -2], [0.7, -2], [1, -4]]
TEST4 = [[0.3, 0], [0.4, 1], [0.5, 0], [0.6, -1], [0.7, 0]]
TEST9 = [[0, 0], [2.5, 0], [2.5, 1], [3, 1], [3, 0]]


def random_table(rng, n=9, ncols=2, monotone=False):
    x = np.cumsum(rng.uniform(0.2, 1.5, n))
    if monotone:
        y = np.cumsum(rng.uniform(0, 2, (n, ncols)) * (rng.random((n, ncols)) < 0.7), axis=0)
    else:
        y = rng.normal(size=(n, ncols))
    return np.column_stack([x, y])


def between_breakpoints(x, per=7):
    """Points strictly inside the intervals of x (and outside the ends)."""
    x = np.unique(x)
    f = (np.arange(per) + 0.5) / per
    inner = (x[:-1, None] + np.diff(x)[:, None] * f[None, :]).ravel()
    return inner


# ---------------------------------------------------------------------------
# linear segments


def test_linear_matches_np_interp():
    rng = np.random.default_rng(3)
    tab = random_table(rng, n=15, ncols=3)
    tt = TimeTable(tab, extrapolation="HoldLastPoint", startTime=-np.inf, shiftTime=0)
    tq = np.linspace(tab[0, 0] - 1, tab[-1, 0] + 1, 3001)
    got = tt.evaluate(tq)
    assert got.shape == (tq.size, 3)
    for j in range(3):
        np.testing.assert_allclose(got[:, j], np.interp(tq, tab[:, 0], tab[:, j + 1]),
                                   rtol=0, atol=1e-13)


def test_msl_documentation_example_linear():
    # CombiTimeTable documentation: extrapolation LastTwoPoints, jump at 1
    tt = TimeTable([[0, 0], [1, 0], [1, 1], [2, 4], [3, 9], [4, 16]])
    assert tt.evaluate_left(1.0)[0] == 0.0 and tt.evaluate(1.0)[0] == 1.0
    assert tt.evaluate(1.5)[0] == 2.5
    assert tt.evaluate(2.0)[0] == 4.0
    assert tt.evaluate(5.0)[0] == 23.0
    assert tt.evaluate(-1.0)[0] == 0.0
    assert tt.evaluate(5.0, 1)[0] == 7.0 and tt.evaluate(1.5, 1)[0] == 3.0
    assert tt.evaluate(1.5, 2)[0] == 0.0


def test_scalar_and_vector_shapes():
    tt = TimeTable([[0, 1, 2, 3], [1, 2, 3, 4]], columns=[4, 2])
    assert tt.ncols == 2 and tt.columns == (4, 2)
    np.testing.assert_array_equal(tt.evaluate(0.5), [3.5, 1.5])
    assert tt.evaluate([0.5]).shape == (1, 2)
    assert tt.evaluate(np.zeros((2, 3))).shape == (6, 2)
    np.testing.assert_array_equal(TimeTable([[0, 1, 2], [1, 2, 3]]).evaluate(1.0), [2, 3])


# ---------------------------------------------------------------------------
# Akima and makima


def textbook_akima_slopes(x, y):
    """Akima (1970), written from the paper's formulas, one column.

    m_i = (y_{i+1} - y_i)/(x_{i+1} - x_i); two extra slopes at each end from
    the parabola condition (m_{-1} = 2 m_0 - m_1, m_{-2} = 2 m_{-1} - m_0,
    likewise at the right); t_i = (|m_{i+1} - m_i| m_{i-1} + |m_{i-1} -
    m_{i-2}| m_i) / (|m_{i+1} - m_i| + |m_{i-1} - m_{i-2}|), or
    (m_{i-1} + m_i)/2 if both weights vanish.
    """
    m = list(np.diff(y) / np.diff(x))
    m = [2 * (2 * m[0] - m[1]) - m[0], 2 * m[0] - m[1]] + m
    m = m + [2 * m[-1] - m[-2]]
    m = m + [2 * m[-1] - m[-2]]
    t = []
    for i in range(len(x)):
        mm2, mm1, m0, mp1 = m[i], m[i + 1], m[i + 2], m[i + 3]
        w1, w2 = abs(mp1 - m0), abs(mm1 - mm2)
        t.append((w1 * mm1 + w2 * m0) / (w1 + w2) if w1 + w2 > 0 else 0.5 * (mm1 + m0))
    return np.array(t)


def hermite_eval(x, y, s, xq):
    i = np.clip(np.searchsorted(x, xq, side="right") - 1, 0, len(x) - 2)
    h = x[i + 1] - x[i]
    u = (xq - x[i]) / h
    h00, h10 = 2 * u**3 - 3 * u**2 + 1, u**3 - 2 * u**2 + u
    h01, h11 = -2 * u**3 + 3 * u**2, u**3 - u**2
    return h00 * y[i] + h10 * h * s[i] + h01 * y[i + 1] + h11 * h * s[i + 1]


@pytest.mark.parametrize("seed", range(5))
def test_akima_against_textbook_and_scipy(seed):
    rng = np.random.default_rng(seed)
    tab = random_table(rng, n=int(rng.integers(3, 14)), ncols=2)
    x = tab[:, 0]
    tt = TimeTable(tab, smoothness="ContinuousDerivative")
    tq = np.linspace(x[0], x[-1], 2001)
    got = tt.evaluate(tq)
    for j in range(2):
        s = textbook_akima_slopes(x, tab[:, j + 1])
        np.testing.assert_allclose(ip.akima_slopes(x, tab[:, j + 1])[:, 0], s,
                                   rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(got[:, j], hermite_eval(x, tab[:, j + 1], s, tq),
                                   rtol=0, atol=1e-12)
    ref = Akima1DInterpolator(x, tab[:, 1:])
    np.testing.assert_allclose(got, ref(tq), rtol=0, atol=1e-12)
    np.testing.assert_allclose(tt.evaluate(tq, 1), ref(tq, 1), rtol=0, atol=1e-10)
    np.testing.assert_allclose(tt.evaluate(tq[:-1], 2), ref(tq[:-1], 2), rtol=0, atol=1e-8)


def test_akima_degenerate_weights_use_the_mean():
    # d = [1, 1, 0, 0]: at x=2 both Akima weights vanish -> (1 + 0)/2
    x = np.array([0.0, 1, 2, 3, 4])
    y = np.array([0.0, 1, 2, 2, 2])
    s = ip.akima_slopes(x, y)[:, 0]
    assert s[2] == 0.5
    np.testing.assert_allclose(s, textbook_akima_slopes(x, y), atol=1e-15)


@pytest.mark.parametrize("seed", range(5))
def test_makima_against_scipy(seed):
    rng = np.random.default_rng(100 + seed)
    tab = random_table(rng, n=int(rng.integers(3, 14)), ncols=2)
    tab[2:4, 1] = 1.0              # flat part: the case makima is made for
    x = tab[:, 0]
    tt = TimeTable(tab, smoothness="ModifiedContinuousDerivative")
    tq = np.linspace(x[0], x[-1], 2001)
    ref = Akima1DInterpolator(x, tab[:, 1:], method="makima")
    np.testing.assert_allclose(tt.evaluate(tq), ref(tq), rtol=0, atol=1e-12)
    np.testing.assert_allclose(tt.evaluate(tq, 1), ref(tq, 1), rtol=0, atol=1e-10)


def test_makima_all_flat_is_zero_slope():
    s = ip.akima_slopes([0, 1, 2, 3], [5, 5, 5, 5], modified=True)
    np.testing.assert_array_equal(s, 0.0)


# ---------------------------------------------------------------------------
# Fritsch-Butland and Steffen


def test_fritsch_butland_hand_computed():
    # x = 0,1,3; y = 0,1,2: d = 1, 1/2; s = [1, 3*3/((1+4)/1 + (2+2)/(1/2)), 1/2]
    tab = [[0, 0], [1, 1], [3, 2]]
    tt = TimeTable(tab, smoothness="MonotoneContinuousDerivative1")
    np.testing.assert_allclose(ip.fritsch_butland_slopes([0, 1, 3], [0, 1, 2])[:, 0],
                               [1, 9 / 13, 0.5], rtol=1e-15)
    # on [0,1]: y = v + (4/13) v^2 - (4/13) v^3 -> y(1/2) = 7/13
    assert tt.evaluate(0.5)[0] == pytest.approx(7 / 13, rel=1e-15)
    assert tt.evaluate(0.5, 1)[0] == pytest.approx(1 + 4 / 13 - 3 / 13, rel=1e-14)
    assert tt.evaluate(1.0, 1)[0] == pytest.approx(9 / 13, rel=1e-14)
    # clipped example: d = 0.1, 1.9 -> s1 = 6/(3/0.1 + 3/1.9) = 0.19
    np.testing.assert_allclose(ip.fritsch_butland_slopes([0, 1, 2], [0, 0.1, 2])[1], 0.19,
                               rtol=1e-14)
    # extremum -> zero slope
    assert ip.fritsch_butland_slopes([0, 1, 2], [0, 1, 0])[1, 0] == 0.0


def test_steffen_hand_computed():
    tt = TimeTable([[0, 0], [1, 1], [3, 2]], smoothness="MonotoneContinuousDerivative2")
    # p = (1*2 + 0.5*1)/3 = 5/6 <= 2*min(1, 0.5): s = [1, 5/6, 1/2]
    np.testing.assert_allclose(ip.steffen_slopes([0, 1, 3], [0, 1, 2])[:, 0],
                               [1, 5 / 6, 0.5], rtol=1e-15)
    assert tt.evaluate(0.5)[0] == pytest.approx(25 / 48, rel=1e-15)
    # p = 1 > 2*0.1 -> limited to 2*min(|d|) = 0.2
    assert ip.steffen_slopes([0, 1, 2], [0, 0.1, 2])[1, 0] == pytest.approx(0.2, rel=1e-15)
    assert ip.steffen_slopes([0, 1, 2], [0, -0.1, -2])[1, 0] == pytest.approx(-0.2, rel=1e-15)
    assert ip.steffen_slopes([0, 1, 2], [1, 1, 3])[1, 0] == 0.0


def test_fritsch_butland_inner_slopes_equal_pchip():
    # MSL's inner formula is the Fritsch-Butland/Brodlie weighted harmonic
    # mean that scipy's PCHIP uses; only the end slopes differ (MSL: secants)
    rng = np.random.default_rng(7)
    tab = random_table(rng, n=12, ncols=1)
    x, y = tab[:, 0], tab[:, 1]
    s = ip.fritsch_butland_slopes(x, y)[:, 0]
    np.testing.assert_allclose(s[1:-1], PchipInterpolator(x, y)(x, 1)[1:-1],
                               rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(s[[0, -1]], [(y[1] - y[0]) / (x[1] - x[0]),
                                            (y[-1] - y[-2]) / (x[-1] - x[-2])])


@pytest.mark.parametrize("smoothness", ["MonotoneContinuousDerivative1",
                                        "MonotoneContinuousDerivative2"])
@pytest.mark.parametrize("seed", range(6))
def test_monotone_methods_preserve_monotonicity(smoothness, seed):
    rng = np.random.default_rng(seed)
    tab = random_table(rng, n=10, ncols=2, monotone=True)
    tab[:, 2] = -tab[:, 2]                       # one increasing, one decreasing
    tt = TimeTable(tab, smoothness=smoothness)
    tq = np.linspace(tab[0, 0], tab[-1, 0], 5001)
    y = tt.evaluate(tq)
    scale = np.ptp(tab[:, 1:])
    assert np.all(np.diff(y[:, 0]) >= -1e-12 * scale)
    assert np.all(np.diff(y[:, 1]) <= 1e-12 * scale)
    # ... and stays within the data range of each interval
    np.testing.assert_allclose(tt.evaluate(tab[:, 0]), tab[:, 1:], atol=1e-14)


def test_akima_is_not_monotone_on_such_data():
    # control: on this monotone table (plain and modified) Akima overshoot,
    # the monotone methods do not
    tab = [[0, 0], [1, 1], [2, 1.1], [3, 3], [4, 3.05]]
    tq = np.linspace(0, 4, 6001)
    for sm, monotone in ((2, False), (6, False), (4, True), (5, True)):
        dy = np.diff(TimeTable(tab, smoothness=sm).evaluate(tq)[:, 0])
        assert (dy.min() > 0) == monotone, sm


# ---------------------------------------------------------------------------
# extrapolation


@pytest.mark.parametrize("smoothness", ALL_SMOOTHNESS)
def test_hold_last_point(smoothness):
    tt = TimeTable(TEST4, smoothness=smoothness, extrapolation="HoldLastPoint")
    np.testing.assert_array_equal(tt.evaluate([-5, 0.29, 0.7, 0.71, 9])[:, 0],
                                  [0, 0, 0, 0, 0])
    assert np.all(tt.evaluate([-5, 9], 1) == 0)


def test_last_two_points():
    # linear and constant segments: line through the first/last two rows
    for sm in ("LinearSegments", "ConstantSegments"):
        tt = TimeTable([[1, 1], [2, 3], [4, 4]], smoothness=sm)
        assert tt.evaluate(0.0)[0] == -1.0 and tt.evaluate(0.0, 1)[0] == 2.0
        assert tt.evaluate(6.0)[0] == 5.0 and tt.evaluate(6.0, 1)[0] == 0.5
    # constant segments: a jump to the last value at the end
    tt = TimeTable([[1, 1], [2, 3], [4, 4]], smoothness="ConstantSegments")
    assert tt.evaluate_left(4.0)[0] == 3.0 and tt.evaluate(4.0)[0] == 4.0
    assert tt.evaluate(3.9)[0] == 3.0 and tt.evaluate(3.9, 1)[0] == 0.0
    # a jump at the table end: constant extrapolation with the last value
    tt = TimeTable(TEST9)
    assert tt.evaluate(7.0)[0] == 0.0 and tt.evaluate(7.0, 1)[0] == 0.0
    tt = TimeTable([[0, 5], [0, 1], [1, 2]], startTime=-np.inf, shiftTime=0)
    assert tt.evaluate(-1.0)[0] == 5.0 and tt.evaluate(0.0)[0] == 1.0


@pytest.mark.parametrize("smoothness", SMOOTH)
def test_last_two_points_splines_use_the_end_slopes(smoothness):
    rng = np.random.default_rng(11)
    tab = random_table(rng, n=7, ncols=2)
    tt = TimeTable(tab, smoothness=smoothness, startTime=-np.inf, shiftTime=0)
    t0, t1 = tab[0, 0], tab[-1, 0]
    s0 = tt.evaluate(t0, 1)
    s1 = tt.evaluate_left(t1, 1)
    np.testing.assert_allclose(tt.evaluate(t0 - 2.0), tab[0, 1:] - 2.0 * s0, rtol=1e-13)
    np.testing.assert_allclose(tt.evaluate(t1 + 3.0), tab[-1, 1:] + 3.0 * s1, rtol=1e-13)
    np.testing.assert_allclose(tt.evaluate(t1 + 3.0, 1), s1, rtol=1e-13)
    assert np.all(tt.evaluate([t0 - 1, t1 + 1], 2) == 0)
    # C1 at the ends
    np.testing.assert_allclose(tt.evaluate_left(t0, 1), s0, rtol=1e-13)
    np.testing.assert_allclose(tt.evaluate(t1, 1), s1, rtol=1e-12)


def test_msl_test4_boundary_slope():
    # Akima end condition of MSL: slope 20 at t = 0.3 (reference y(0) = -6)
    tt = TimeTable(TEST4, smoothness="ContinuousDerivative")
    assert tt.evaluate(0.0)[0] == pytest.approx(-6.0, abs=1e-13)
    assert tt.evaluate(0.0, 1)[0] == pytest.approx(20.0, abs=1e-12)


@pytest.mark.parametrize("smoothness", ALL_SMOOTHNESS)
def test_periodic(smoothness):
    tab = [[0.1, 0], [0.3, 0.5], [0.5, -1], [0.6, -2], [1, -4]]
    tt = TimeTable(tab, smoothness=smoothness, extrapolation="Periodic",
                   startTime=-np.inf, shiftTime=0)
    T = 0.9
    assert tt.period == pytest.approx(T)
    tq = np.linspace(0.1, 1.0, 301)[:-1] + 1e-6
    for k in (-3, -1, 1, 2, 50):
        np.testing.assert_allclose(tt.evaluate(tq + k * T), tt.evaluate(tq),
                                   rtol=0, atol=1e-10)
        np.testing.assert_allclose(tt.evaluate(tq + k * T, 1), tt.evaluate(tq, 1),
                                   rtol=0, atol=1e-6)
    # at a period boundary: right limit = first row, left limit = last row
    # (ConstantSegments: the last row is never used, the row before holds)
    for k in (1, 2):
        assert tt.evaluate(0.1 + k * T)[0] == pytest.approx(0.0, abs=1e-12)
        left = -2.0 if smoothness == "ConstantSegments" else -4.0
        assert tt.evaluate_left(0.1 + k * T)[0] == pytest.approx(left, abs=1e-9)


def test_periodic_linear_values():
    tt = TimeTable(TEST1, extrapolation="Periodic")
    # t = 0 is 0.9 in the table: -2 + (-2)*(0.2/0.3)
    assert tt.evaluate(0.0)[0] == pytest.approx(-2 - 4 / 3, rel=1e-14)
    assert tt.evaluate(0.0, 1)[0] == pytest.approx(-20 / 3, rel=1e-14)
    assert tt.evaluate(0.1 + 0.9 * 7 + 0.1)[0] == pytest.approx(0.0, abs=1e-9)
    assert tt.evaluate(0.51 + 0.9 * 3)[0] == pytest.approx(-3, abs=1e-9)
    assert tt.evaluate_left(0.51 + 0.9 * 3)[0] == pytest.approx(-2, abs=1e-9)


def test_periodic_needs_a_positive_period():
    with pytest.raises(TableFileError, match="positive period"):
        TimeTable([[1, 0], [1, 1]], extrapolation="Periodic")
    # nearly equal times (MSL isNearlyEqual) are a jump, not a period
    with pytest.raises(TableFileError, match="positive period"):
        TimeTable([[0, 0], [4e-219, 1]], extrapolation="Periodic")
    # a single row is just a constant, periodic or not
    np.testing.assert_array_equal(
        TimeTable([[1, 4]], extrapolation="Periodic", startTime=-np.inf,
                  shiftTime=0).evaluate([-9, 9])[:, 0], [4, 4])


def test_no_extrapolation():
    tt = TimeTable(TEST4, extrapolation="NoExtrapolation", startTime=0.0,
                   shiftTime=0.0)
    assert tt.evaluate([0.3, 0.5, 0.7]).shape == (3, 1)
    with pytest.raises(TableRangeError) as info:
        tt.evaluate([0.5, 0.71])
    e = info.value
    assert isinstance(e, ValueError)
    assert e.time == 0.71 and (e.lower, e.upper) == (0.3, 0.7)
    assert "0.71" in str(e) and "[0.3, 0.7]" in str(e)
    with pytest.raises(TableRangeError, match="greater"):
        tt.evaluate(0.1)
    with pytest.raises(TableRangeError):
        tt.evaluate_left(0.3)            # the left limit comes from outside
    with pytest.raises(TableRangeError):
        tt.piece(0.2)
    with pytest.raises(TableRangeError):
        tt.piece(0.75)
    # before startTime there is no table, hence no error
    tt2 = TimeTable(TEST4, extrapolation="NoExtrapolation", startTime=0.2, offset=3)
    assert tt2.evaluate(0.1)[0] == 3.0
    # exactly at the end: the last value, for that instant only
    assert tt.evaluate(0.7)[0] == 0.0
    t_origin, coef, t_next = tt.piece(0.7)
    assert t_next == 0.7 and coef[0, 0] == 0.0


def test_table1d_periodic_and_errors():
    t1 = Table1D([[0, 0], [1, 1], [2, 0]], extrapolation="Periodic")
    np.testing.assert_allclose(t1.evaluate([2.5, -0.5, 4.0, 3.0, -2.0])[:, 0],
                               [0.5, 0.5, 0.0, 1.0, 0.0])
    assert t1.u_min == 0.0 and t1.u_max == 2.0
    np.testing.assert_allclose(t1.evaluate([2.5, -0.5], 1)[:, 0], [1, -1])
    with pytest.raises(TableFileError, match="strictly increasing"):
        Table1D([[0, 0], [1, 1], [1, 2]])
    with pytest.raises(TableRangeError, match="u"):
        Table1D([[0, 0], [1, 1]], extrapolation="NoExtrapolation").evaluate(1.5)


def test_table1d_matches_time_table_without_time_features():
    rng = np.random.default_rng(5)
    tab = random_table(rng, n=8, ncols=2)
    uq = np.linspace(tab[0, 0] - 2, tab[-1, 0] + 2, 999)
    for sm in ALL_SMOOTHNESS:
        for ex in ("HoldLastPoint", "LastTwoPoints"):
            a = Table1D(tab, smoothness=sm, extrapolation=ex)
            b = TimeTable(tab, smoothness=sm, extrapolation=ex, startTime=-np.inf,
                          shiftTime=0.0)
            for d in range(4):
                np.testing.assert_allclose(a.evaluate(uq, d), b.evaluate(uq, d),
                                           rtol=1e-13, atol=1e-13)
    # exactly at u_max: the last value (MSL), also for constant segments
    assert Table1D(tab, smoothness="ConstantSegments").evaluate(tab[-1, 0])[0] == tab[-1, 1]
    np.testing.assert_allclose(Table1D(tab).evaluate(tab[:, 0]), tab[:, 1:])


# ---------------------------------------------------------------------------
# jumps


def test_jumps_are_right_continuous():
    tt = TimeTable(TEST9)
    assert tt.evaluate(2.5)[0] == 1.0 and tt.evaluate_left(2.5)[0] == 0.0
    assert tt.evaluate(3.0)[0] == 0.0 and tt.evaluate_left(3.0)[0] == 1.0
    np.testing.assert_array_equal(tt.evaluate([0, 1, 2.49, 2.51, 2.99, 3.01])[:, 0],
                                  [0, 0, 0, 1, 1, 0])
    assert np.all(tt.evaluate([1, 2.7, 4], 1) == 0)
    np.testing.assert_array_equal(tt.event_times(0, 3.5), [0.0, 2.5, 3.0])


@pytest.mark.parametrize("smoothness", ALL_SMOOTHNESS)
def test_sections_are_interpolated_on_their_own(smoothness):
    rng = np.random.default_rng(21)
    a = random_table(rng, n=6, ncols=2)
    b = random_table(rng, n=5, ncols=2)
    b[:, 0] += a[-1, 0] - b[0, 0]           # b starts where a ends: a jump
    both = np.vstack([a, b])
    tt = TimeTable(both, smoothness=smoothness)
    ta = TimeTable(a, smoothness=smoothness)
    tb = TimeTable(b, smoothness=smoothness)
    qa = between_breakpoints(a[:, 0])
    qb = between_breakpoints(b[:, 0])
    np.testing.assert_allclose(tt.evaluate(qa), ta.evaluate(qa), rtol=1e-14, atol=1e-14)
    np.testing.assert_allclose(tt.evaluate(qb), tb.evaluate(qb), rtol=1e-14, atol=1e-14)
    tj = a[-1, 0]
    left = a[-1, 1:] if smoothness != "ConstantSegments" else a[-2, 1:]
    np.testing.assert_allclose(tt.evaluate_left(tj), left, rtol=1e-13)
    np.testing.assert_array_equal(tt.evaluate(tj), b[0, 1:])
    # the derivative jumps too: right derivative is b's
    np.testing.assert_allclose(tt.evaluate(tj, 1), tb.evaluate(tj, 1), rtol=1e-13, atol=1e-13)


def test_two_row_sections_and_jump_at_start_are_linear():
    tt = TimeTable([[0, 0], [0, 1], [1, 2], [1, 0], [2, 2], [3, 5]],
                   smoothness="ContinuousDerivative")
    assert tt.evaluate(0.5)[0] == 1.5 and tt.evaluate(0.5, 1)[0] == 1.0
    assert tt.evaluate(-1.0)[0] == 0.0     # first section is one point: constant
    # last section [1,0],[2,2],[3,5] is a spline of 3 points
    ref = Akima1DInterpolator([1, 2, 3], [0, 2, 5])
    np.testing.assert_allclose(tt.evaluate([1.25, 2.5])[:, 0], ref([1.25, 2.5]), atol=1e-14)


# ---------------------------------------------------------------------------
# time scaling, shift, offset, start time, single row


def test_time_features_fold_into_the_table_function():
    tab = np.array([[0, 0, 1], [1, 2, 1], [2, 1, 5], [4, 3, 0]], float)
    base = TimeTable(tab, smoothness="ContinuousDerivative")
    tt = TimeTable(tab, smoothness="ContinuousDerivative", timeScale=10.0,
                   offset=[1.0, -2.0], startTime=5.0, shiftTime=3.0)
    t = np.array([5.0, 7.5, 13.0, 22.0, 40.0, 60.0])
    tau = (t - 3.0) / 10.0
    np.testing.assert_allclose(tt.evaluate(t), base.evaluate(tau) + [1.0, -2.0], rtol=1e-14)
    for d in (1, 2, 3):
        np.testing.assert_allclose(tt.evaluate(t, d), base.evaluate(tau, d) / 10.0**d,
                                   rtol=1e-13, atol=1e-15)
    # before startTime: the offset, derivatives zero; left limit at startTime too
    np.testing.assert_array_equal(tt.evaluate([0.0, 4.99]), [[1, -2], [1, -2]])
    np.testing.assert_array_equal(tt.evaluate(4.0, 1), [0, 0])
    np.testing.assert_array_equal(tt.evaluate_left(5.0), [1, -2])
    assert tt.t_minScaled == 0.0 and tt.t_maxScaled == 4.0
    assert tt.t_min == 0.0 and tt.t_max == 40.0      # MSL: without shiftTime
    # MSL 4.0 default: shiftTime = startTime
    tt2 = TimeTable(tab, startTime=2.0)
    assert tt2.shiftTime == 2.0
    np.testing.assert_allclose(tt2.evaluate(3.0), tab[1, 1:])


def test_single_row():
    tt = TimeTable([[0.5, 1, 2]], offset=0.5)
    np.testing.assert_array_equal(tt.evaluate([0, 0.2, 9]), [[1.5, 2.5]] * 3)
    np.testing.assert_array_equal(tt.evaluate([0, 9], 1), 0)
    assert tt.event_times(-1, 10).tolist() == [0.0]          # startTime only
    assert tt.piece(1.0)[2] == math.inf
    assert tt.t_min == tt.t_max == 0.5


@pytest.mark.filterwarnings("error::RuntimeWarning")
def test_huge_values_are_refused_or_evaluated_without_warnings():
    for tab in ([[0, -1e308], [1, 1e308]], [[-1e308, 0], [1e308, 1]]):
        with pytest.raises(TableFileError, match="overflow"):
            TimeTable(tab, smoothness="ContinuousDerivative")
    tt = TimeTable([[0, 0], [9e307, 1]], extrapolation="Periodic")
    assert np.all(np.isfinite(tt.evaluate([0.0, 1e300, 9e307 + 1e300])))
    tt.piece(1.7e308)


def test_parameter_errors():
    with pytest.raises(ValueError, match="smoothness"):
        TimeTable(TEST4, smoothness="Spline")
    with pytest.raises(ValueError, match="extrapolation"):
        TimeTable(TEST4, extrapolation=7)
    with pytest.raises(ValueError, match="out of range"):
        TimeTable(TEST4, columns=[3])
    with pytest.raises(ValueError, match="offset"):
        TimeTable(TEST4, offset=[1, 2])
    with pytest.raises(ValueError, match="timeScale"):
        TimeTable(TEST4, timeScale=0)
    with pytest.raises(ValueError, match="derivative"):
        TimeTable(TEST4).evaluate(0.5, 4)
    for bad in (np.nan, np.inf):
        with pytest.raises(ValueError, match="finite"):
            TimeTable(TEST4).evaluate([0.5, bad])
        with pytest.raises(ValueError, match="finite"):
            TimeTable(TEST4).piece(bad)
        with pytest.raises(ValueError, match="finite"):
            Table1D(TEST4).evaluate(bad)
    with pytest.raises(TableFileError, match="decreases"):
        TimeTable([[0, 0], [1, 1], [0.5, 2]])
    # MSL enumeration codes and qualified names are accepted
    tt = TimeTable(TEST4, smoothness=2, extrapolation="Modelica.Blocks.Types.Extrapolation.Periodic")
    assert (tt.smoothness, tt.extrapolation) == ("ContinuousDerivative", "Periodic")


# ---------------------------------------------------------------------------
# derivatives by finite differences


@pytest.mark.parametrize("smoothness", ALL_SMOOTHNESS)
@pytest.mark.parametrize("extrapolation", ["LastTwoPoints", "Periodic"])
def test_derivatives_by_finite_differences(smoothness, extrapolation):
    rng = np.random.default_rng(42)
    tab = random_table(rng, n=8, ncols=2)
    tt = TimeTable(tab, smoothness=smoothness, extrapolation=extrapolation,
                   timeScale=2.0, shiftTime=0.3, startTime=-np.inf)
    E = tt.event_times(-20, 40)
    tq = np.sort(rng.uniform(-10, 30, 400))
    h = 1e-5
    ok = np.min(np.abs(tq[:, None] - E[None, :]), axis=1) > 10 * h
    tq = tq[ok]
    for d in (1, 2, 3):
        fd = (tt.evaluate(tq + h, d - 1) - tt.evaluate(tq - h, d - 1)) / (2 * h)
        ex = tt.evaluate(tq, d)
        scale = max(1.0, np.abs(ex).max())
        np.testing.assert_allclose(ex, fd, rtol=0, atol=1e-5 * scale)


# ---------------------------------------------------------------------------
# piece protocol


def walk_pieces(tt, t0, t1):
    pieces = []
    t = t0
    while t < t1:
        t_origin, coef, t_next = tt.piece(t)
        assert coef.shape == (tt.ncols, 4)
        assert t_next > t
        pieces.append((t, t_origin, coef, t_next))
        t = t_next
    return pieces


CASES = [
    dict(table=TEST1, extrapolation="Periodic"),
    dict(table=TEST1, extrapolation="Periodic", timeScale=3.7, shiftTime=-0.4,
         startTime=0.3, offset=2.5),
    dict(table=TEST4, smoothness="ContinuousDerivative"),
    dict(table=TEST9),
    dict(table=TEST9, smoothness="ConstantSegments", extrapolation="Periodic",
         timeScale=0.3),
    dict(table=TEST4, smoothness="ModifiedContinuousDerivative",
         extrapolation="HoldLastPoint", startTime=-1.0, shiftTime=0.25, timeScale=2.0),
    dict(table=[[0, 1, 2], [1, 3, 4], [1, 0, 0], [2, 1, 2], [3, 5, 1], [4, 4, 4]],
         smoothness="MonotoneContinuousDerivative1", extrapolation="Periodic",
         offset=[1, -1], timeScale=1e-3),
    dict(table=[[0, 1, 2], [1, 3, 4], [1, 0, 0], [2, 1, 2], [3, 5, 1], [4, 4, 4]],
         smoothness="MonotoneContinuousDerivative2", timeScale=3600.0, startTime=100.0),
]


@pytest.mark.parametrize("case", CASES)
def test_piece_reproduces_evaluate(case):
    tt = TimeTable(**case)
    span = (np.ptp(np.asarray(case["table"])[:, 0]) * tt.timeScale)
    t0 = tt.shiftTime + tt.t_min - 1.3 * span - 0.5
    t1 = tt.shiftTime + tt.t_max + 2.6 * span + 0.5
    pieces = walk_pieces(tt, t0, t1)
    # breakpoints: the piece boundaries are exactly the event times
    bounds = [p[3] for p in pieces[:-1]]
    np.testing.assert_array_equal(bounds, tt.event_times(t0, t1)[
        tt.event_times(t0, t1) > t0][:len(bounds)])
    grid = np.linspace(t0, t1, 20001)
    ref = tt.evaluate(grid)
    scale = max(1.0, np.abs(ref).max())
    starts = np.array([p[0] for p in pieces])
    idx = np.searchsorted(starts, grid, side="right") - 1
    worst = 0.0
    for i, (ts, t_origin, coef, t_next) in enumerate(pieces):
        m = idx == i
        if not m.any():
            continue
        assert np.all(grid[m] < t_next)
        v = grid[m] - t_origin
        y = sum(coef[None, :, k] * v[:, None] ** k for k in range(4))
        worst = max(worst, np.abs(y - ref[m]).max())
        # at the start of the piece: the right limit
        y0 = sum(coef[:, k] * (ts - t_origin) ** k for k in range(4))
        np.testing.assert_allclose(y0, tt.evaluate(ts), rtol=0, atol=1e-12 * scale)
        # at its end: the left limit of the next one
        if math.isfinite(t_next):
            y1 = sum(coef[:, k] * (t_next - t_origin) ** k for k in range(4))
            np.testing.assert_allclose(y1, tt.evaluate_left(t_next), rtol=0,
                                       atol=1e-12 * scale)
    assert worst <= 1e-12 * scale


def test_piece_derivative_coefficients_and_events():
    tt = TimeTable(TEST4, smoothness="ContinuousDerivative", timeScale=2.0)
    t_origin, c, t_next = tt.piece(0.9)
    assert (t_origin, t_next) == (0.8, 1.0)
    v = 0.9 - t_origin
    assert c[0, 1] + 2 * c[0, 2] * v + 3 * c[0, 3] * v**2 == pytest.approx(
        tt.evaluate(0.9, 1)[0], rel=1e-13)
    assert 6 * c[0, 3] == pytest.approx(tt.evaluate(0.9, 3)[0], rel=1e-13)
    # before the table: straight line up to t_min
    t_origin, c, t_next = tt.piece(0.0)
    assert t_next == 0.6 and c[0, 2] == c[0, 3] == 0.0
    # after it: forever
    assert tt.piece(1.4)[2] == math.inf
    np.testing.assert_allclose(tt.event_times(-1, 5), [0, 0.6, 0.8, 1.0, 1.2, 1.4])
    np.testing.assert_allclose(tt.event_times(0.7, 1.0), [0.8, 1.0])


def test_piece_is_robust_at_rounded_event_times():
    # event times t_s + s*(b + n*T) that do not round-trip through table time
    tt = TimeTable(TEST1, extrapolation="Periodic", timeScale=0.1, shiftTime=1 / 3)
    pieces = walk_pieces(tt, 0.0, 50.0)
    ev = tt.event_times(0.0, 50.0)
    assert len(pieces) == len(ev[(ev > 0) & (ev < 50.0)]) + 1
    for t, _, _, t_next in pieces:
        assert tt.piece(t)[2] == t_next


# ---------------------------------------------------------------------------
# MSL reference results (ModelicaTest.Tables.CombiTimeTable, Dymola)


def read_reference(short_name):
    from shared_data import shared_path
    path = shared_path("reference", "msl", short_name, "reference.csv")
    with open(path, newline="") as fh:
        rows = list(csv.reader(fh))
    names = rows[0]
    data = np.array([[float(v) for v in r] for r in rows[1:]])
    return path, names, data


def model_output(tt, t, events):
    """Our values at the reference times: at an event instant written twice
    (left, right limit) the left and the right limit at our event time
    (Dymola's event times may differ from ours by an ulp).  Returns
    [y, y', y''] at all rows."""
    t = np.asarray(t)
    dup_first = np.r_[t[1:] == t[:-1], False]
    dup = dup_first | np.r_[False, t[1:] == t[:-1]]
    dist = np.abs(t[:, None] - events[None, :])
    near = dist.min(axis=1)
    snap = dup & (near <= 1e-9)
    tq = np.where(snap, events[dist.argmin(axis=1)], t)
    out = []
    for d in range(3):
        right = tt.evaluate(tq, d)[:, 0]
        left = tt.evaluate_left(tq, d)[:, 0]
        out.append(np.where(snap & dup_first, left, right))
    return out


MSL_CASES = {
    "MT_CombiTimeTable_Test1": (dict(table=TEST1, extrapolation="Periodic"),
                                ["t_new.y[1]", "d_t_new.y"], 18),
    "MT_CombiTimeTable_Test4": (dict(table=TEST4, smoothness="ContinuousDerivative"),
                                ["t_new.y[1]", "d_t_new.y", "d2_t_new.y"], 2),
    "MT_CombiTimeTable_Test9": (dict(table=TEST9), ["t_new.y[1]", "d_t_new.y"], 2),
}


@pytest.mark.parametrize("short_name", sorted(MSL_CASES))
def test_msl_reference_pointwise(short_name):
    params, signals, dymola_events = MSL_CASES[short_name]
    path, names, data = read_reference(short_name)
    tt = TimeTable(**params)
    t = data[:, 0]
    events = tt.event_times(t[0], t[-1])
    ours = model_output(tt, t, events)
    for d, name in enumerate(signals):
        ref = data[:, names.index(name)]
        rng = max(np.ptp(ref), 1e-12)
        err = np.abs(ours[d] - ref)
        # the brief's criterion (2e-3 of the range) and what we actually reach
        assert err.max() <= 2e-3 * rng, (name, err.max())
        assert err.max() <= 1e-9 * rng, (name, err.max())
    # Dymola's count of time events: every time event of ours that changes
    # more than the polynomial in C1 fashion (Test4: Akima knots are no
    # events in MSL, only t_min and t_max)
    inner = events[(events > t[0]) & (events <= t[-1])]
    if params.get("smoothness", "LinearSegments") == "LinearSegments":
        assert len(inner) == dymola_events
    else:
        assert {tt.t_min, tt.t_max} <= set(np.round(inner, 12))


@pytest.mark.parametrize("short_name", sorted(MSL_CASES))
def test_msl_reference_tube(short_name):
    compare_mod = importlib.import_module("acausal.result.compare")   # (the function of the
    result_mod = importlib.import_module("acausal.result.result")     # same name shadows it)
    params, signals, _ = MSL_CASES[short_name]
    path, names, data = read_reference(short_name)
    tt = TimeTable(**params)
    t0, t1 = data[0, 0], data[-1, 0]
    events = tt.event_times(t0, t1)
    grid = np.union1d(np.linspace(t0, t1, 4001), events)
    inner = np.isin(grid, events) & (grid > t0)
    # a simulator-like output: event instants twice (left, right limit)
    times = np.sort(np.concatenate([grid, grid[inner]]))
    first = np.r_[times[1:] == times[:-1], False]
    cols = []
    for d in range(len(signals)):
        cols.append(np.where(first, tt.evaluate_left(times, d)[:, 0],
                             tt.evaluate(times, d)[:, 0]))
    ours = result_mod.Result(times, signals, np.column_stack(cols))
    report = compare_mod.compare(path, ours, signals=signals)
    assert report.passed, str(report)
