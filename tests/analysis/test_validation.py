"""acausal.analysis.validation: statistics against numpy, the AET and MPET against the published
SP7 numbers, flags, alignment, resampling and the plots."""
from __future__ import annotations

import math

import numpy as np
import pytest

from acausal.analysis import (Flags, align_to_flags, average_error_test, common_grid,
                              error_statistics, find_flags, maximum_error_test,
                              plot_error_boxplot, plot_errors, resample, smooth)

# the published SP7 accuracy (model vs robot, joint space, degrees)
PUBLISHED = dict(n=564347, rmse=0.2514, median=0.0695, p95=0.5777, p997=1.0961, mean=0.1488,
                 variance=0.0410, max=1.6408)


# --------------------------------------------------------------------------------------------
# statistics


def test_error_statistics_against_numpy():
    rng = np.random.default_rng(11)
    errors = np.abs(rng.normal(0.1, 0.2, size=(5000, 7)))
    s = error_statistics(errors)
    flat = errors.ravel()
    assert s.n == 35000
    assert s.rmse == pytest.approx(np.sqrt(np.mean(flat ** 2)), rel=1e-14)
    assert s.median == pytest.approx(np.median(flat), rel=1e-14)
    assert s.p95 == pytest.approx(np.percentile(flat, 95), rel=1e-14)
    assert s.p997 == pytest.approx(np.percentile(flat, 99.7), rel=1e-14)
    assert s.mean == pytest.approx(flat.mean(), rel=1e-14)
    assert s.variance == pytest.approx(np.var(flat, ddof=1), rel=1e-12)
    assert (s.max, s.min) == (flat.max(), flat.min())


def test_error_statistics_on_small_known_data():
    s = error_statistics([0.0, 1.0, 2.0, 3.0, 4.0])
    assert (s.n, s.mean, s.median, s.variance, s.max, s.min) == (5, 2.0, 2.0, 2.5, 4.0, 0.0)
    assert s.rmse == pytest.approx(math.sqrt(6.0))
    assert s.p95 == pytest.approx(3.8) and s.p997 == pytest.approx(3.988)
    with pytest.raises(ValueError, match="at least 2"):
        error_statistics([1.0])
    with pytest.raises(ValueError, match="finite"):
        error_statistics([1.0, np.nan])


def test_published_summary_is_of_absolute_errors():
    """RMSE^2 = mean^2 + variance holds for the published numbers (to their rounding)."""
    assert math.sqrt(PUBLISHED["mean"] ** 2 + PUBLISHED["variance"]) == pytest.approx(
        PUBLISHED["rmse"], abs=2e-4)


# --------------------------------------------------------------------------------------------
# AET


def test_aet_formula_and_decision():
    test = average_error_test(mean=0.52, variance=0.04, n=400, limit=0.5, alpha=0.05)
    assert test.statistic == pytest.approx((0.52 - 0.5) / math.sqrt(0.04 / 400))  # 2.0
    assert test.critical == pytest.approx(1.6449, abs=1e-4) and not test.accepted
    test = average_error_test(mean=0.52, variance=0.04, n=100)
    assert test.statistic == pytest.approx(1.0) and test.accepted
    assert average_error_test(0.52, 0.04, 400, alpha=0.01).accepted       # z_0.01 = 2.326
    with pytest.raises(ValueError):
        average_error_test(0.1, 0.0, 10)


def test_aet_on_the_published_summary_statistics():
    """Fed the published N, mean and variance, the stated formula (mean - 0.5)/sqrt(s^2/N)
    gives -1302.97, not the published -174.69; both accept H0 (z < 1.6449).

    No reading of the published numbers reproduces -174.69: with this mean and variance it
    needs N = 1.01e4 (not 564347), or with this N a variance of 2.28 deg^2 (not 0.0410).
    """
    test = average_error_test(PUBLISHED["mean"], PUBLISHED["variance"], PUBLISHED["n"])
    assert test.statistic == pytest.approx(-1302.97, abs=0.01)
    assert test.accepted and test.critical == pytest.approx(1.6449, abs=5e-5)
    n_for_published = (174.69 * math.sqrt(PUBLISHED["variance"]) / (0.5 - PUBLISHED["mean"])) ** 2
    assert n_for_published == pytest.approx(1.01e4, rel=0.01)


# --------------------------------------------------------------------------------------------
# MPET


def test_mpet_reproduces_the_published_value():
    """0.2189 = (2 - 1.6408) / (1.6408 - 0): d_max the largest absolute error (the published
    max 1.6408 deg), d_min = 0 the smallest; any d_min in about (-0.0004, 0.0004) rounds to it."""
    test = maximum_error_test(d_max=PUBLISHED["max"], d_min=0.0, limit=2.0, alpha=0.05)
    assert round(test.statistic, 4) == 0.2189
    assert test.critical == pytest.approx(0.05 / 0.95) and test.accepted
    assert round(maximum_error_test(1.6408, 0.0069).statistic, 4) != 0.2189


def test_mpet_decision_and_its_equivalent_form():
    for d_max, d_min in [(1.9, 0.0), (1.91, 0.1), (1.5, 0.2), (2.1, 0.0), (1.95, 0.0)]:
        test = maximum_error_test(d_max, d_min, limit=2.0, alpha=0.05)
        assert test.accepted == (2.0 - d_max >= 0.05 * (2.0 - d_min))
    assert not maximum_error_test(2.1, 0.0).accepted
    with pytest.raises(ValueError, match="d_max > d_min"):
        maximum_error_test(0.3, 0.3)


# --------------------------------------------------------------------------------------------
# flags, alignment, resampling


def flagged_signal(t, head=3.0, tail=40.0, noise=0.0, seed=0):
    """Rest 0, a dip of -1 at `head`, harmonic wiggles of +-3 between, a peak of +2 at `tail`."""
    y = -np.exp(-0.5 * ((t - head) / 0.3) ** 2) + 2 * np.exp(-0.5 * ((t - tail) / 0.3) ** 2)
    middle = (t > head + 2) & (t < tail - 2)
    y[middle] += 3 * np.sin(2 * np.pi * 0.2 * (t[middle] - head - 2)) ** 3
    return y + np.random.default_rng(seed).normal(0, noise, t.size)


def test_find_flags_first_minimum_and_last_maximum():
    t = np.arange(0, 45, 1 / 120)
    flags = find_flags(t, flagged_signal(t), prominence=0.5)
    assert flags == pytest.approx((3.0, 40.0), abs=1e-4)
    noisy = find_flags(t, flagged_signal(t, noise=0.05), prominence=0.5, sigma=0.1)
    assert noisy == pytest.approx((3.0, 40.0), abs=0.01)
    # between sample points: the parabola refines the time
    t60 = np.arange(0, 45, 1 / 60)
    shifted = find_flags(t60, flagged_signal(t60, head=3.004, tail=40.007), prominence=0.5)
    assert shifted.head == pytest.approx(3.004, abs=5e-4)
    assert shifted.tail == pytest.approx(40.007, abs=5e-4)


def test_find_flags_errors():
    t = np.arange(0, 10, 0.01)
    with pytest.raises(ValueError, match="no head flag"):
        find_flags(t, np.zeros_like(t), prominence=0.1)
    with pytest.raises(ValueError, match="'min' or 'max'"):
        find_flags(t, np.zeros_like(t), prominence=0.1, head="low")
    with pytest.raises(ValueError, match="uniformly sampled"):
        find_flags(np.r_[t, 10.5], np.zeros(t.size + 1), prominence=0.1)
    with pytest.raises(ValueError, match="does not precede"):
        find_flags(t, np.exp(-((t - 5) / 0.2) ** 2), prominence=0.1, head="max", tail="max")


def test_smooth_keeps_a_line_and_lowers_noise():
    t = np.arange(0, 10, 0.01)
    assert smooth(t, 3 * t + 1, 0.1)[100:-100] == pytest.approx((3 * t + 1)[100:-100])
    noise = np.random.default_rng(1).normal(0, 1, t.size)
    assert smooth(t, noise, 0.1).std() < 0.3


def test_align_to_flags_maps_offset_and_clock_rate():
    t = np.linspace(0, 50, 11)
    mapped = align_to_flags(t, Flags(2.0, 42.0), (1.0, 41.0 * 1.001 - 0.001))
    truth = 1.0 + (t - 2.0) * (40.0 * 1.001) / 40.0
    assert mapped == pytest.approx(truth)
    assert align_to_flags([2.0, 42.0], (2.0, 42.0), (5.0, 9.0)) == pytest.approx([5.0, 9.0])
    with pytest.raises(ValueError, match="head < tail"):
        align_to_flags(t, (3.0, 1.0), (0.0, 1.0))


def test_common_grid_and_resample_to_60_hz():
    t_a = np.arange(0, 10.001, 1 / 120)
    t_b = 0.37 + np.sort(np.random.default_rng(2).uniform(0, 12, 3000))
    grid = common_grid(t_a, t_b, rate=60.0)
    assert grid[0] == t_b[0] and grid[-1] <= 10.0 and 10.0 - grid[-1] < 1 / 60
    assert np.diff(grid) == pytest.approx(np.full(grid.size - 1, 1 / 60))
    y = np.column_stack([2 * t_b - 1, -t_b])               # linear: interpolation is exact
    assert resample(t_b, y, grid) == pytest.approx(np.column_stack([2 * grid - 1, -grid]))
    assert resample(t_a, np.sin(t_a), grid) == pytest.approx(np.sin(grid), abs=1e-5)
    assert common_grid(t_a, rate=60.0, start=1.0, stop=2.0).size == 61
    with pytest.raises(ValueError, match="not inside the overlap"):
        common_grid(t_a, t_b, start=0.0)
    with pytest.raises(ValueError, match="leaves the recording"):
        resample(t_a, np.sin(t_a), [11.0])


def test_alignment_pipeline_recovers_a_shifted_measurement():
    """A 'measurement' with a clock offset of 0.8 s and a 0.1 % rate error, aligned by its
    flags and resampled at 60 Hz, matches the model to interpolation accuracy."""
    t_model = np.arange(0, 45, 1 / 120)
    t_true = np.arange(0, 44, 1 / 100)
    t_meas = 0.8 + 1.001 * t_true                       # the measurement's own clock
    y_model, y_meas = flagged_signal(t_model), flagged_signal(t_true)
    model_flags = find_flags(t_model, y_model, prominence=0.5)
    meas_flags = find_flags(t_meas, y_meas, prominence=0.5)
    aligned = align_to_flags(t_meas, meas_flags, model_flags)
    grid = common_grid(t_model, aligned, rate=60.0)
    err = np.abs(resample(t_model, y_model, grid) - resample(aligned, y_meas, grid))
    assert error_statistics(err).max < 2e-3
    unaligned_grid = common_grid(t_model, t_meas, rate=60.0)
    raw = np.abs(resample(t_model, y_model, unaligned_grid)
                 - resample(t_meas, y_meas, unaligned_grid))
    assert raw.max() > 1.0


# --------------------------------------------------------------------------------------------
# plots


def test_error_plots(tmp_path):
    t = np.arange(0, 5, 1 / 60)
    errors = np.abs(np.random.default_rng(4).normal(0, 0.2, size=(t.size, 7)))
    names = [f"leg {i}" for i in range(1, 7)] + ["j_vertical"]
    fig = plot_errors(t, errors, names, output=tmp_path / "errors.png", title="SP7")
    assert len(fig.axes) == 7 and fig.axes[6].get_ylabel() == "j_vertical [deg]"
    assert (tmp_path / "errors.png").stat().st_size > 1000
    box = plot_error_boxplot(errors, names, output=tmp_path / "box.pdf")
    assert [tick.get_text() for tick in box.axes[0].get_xticklabels()] == names
    assert (tmp_path / "box.pdf").read_bytes().startswith(b"%PDF")
    ragged = plot_error_boxplot([errors[:100, 0], errors[:, 1]], ["a", "b"])
    assert len(ragged.axes[0].get_xticklabels()) == 2
    with pytest.raises(ValueError, match="2 labels for 7 columns"):
        plot_errors(t, errors, ["a", "b"])


# --------------------------------------------------------------------------------------------
# layering


def test_analysis_is_a_ground_layer():
    """acausal/analysis imports the standard library, numpy, scipy and matplotlib only (and
    its own modules), like acausal/result."""
    import ast
    import sys
    from pathlib import Path

    import acausal.analysis

    allowed = {"numpy", "scipy", "matplotlib", "__future__"} | set(sys.stdlib_module_names)
    for path in Path(acausal.analysis.__file__).parent.glob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                roots = [alias.name.split(".")[0] for alias in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0:
                roots = [node.module.split(".")[0]]
            else:
                continue
            assert set(roots) <= allowed, f"{path.name} imports {roots}"
