"""State events (both crossing directions), reinit, terminate and time events."""
import numpy as np
import pytest

from acausal import (Experiment, Integer, Model, Parameter, Variable, der, if_else, pre,
                     terminate, time, when)
from acausal.compiler.pipeline import compile_model
from acausal.simulate import simulate

from .models import BALL_E, BALL_G, BALL_H0, BouncingBall, ball_impacts


def event_rows(res, t_event):
    """Indices of the rows at exactly t_event (left limit first, then right limit)."""
    return np.flatnonzero(res.time == t_event)


def impacts(res):
    """Impact instants: event times where v jumps from negative to positive."""
    out = []
    for t_ev, _ in res.events:
        rows = event_rows(res, t_ev)
        v = res["v"][rows]
        if len(rows) >= 2 and v[0] < 0 < v[-1]:
            out.append((t_ev, v[0], v[-1]))
    return out


@pytest.fixture(scope="module")
def ball():
    compiled = compile_model(BouncingBall)
    return compiled, simulate(compiled)


def test_bouncing_ball_impacts(ball):
    compiled, res = ball
    assert res.status == "ok"
    assert len(compiled.emitted.crossings) == 1 and len(compiled.emitted.whens) == 1
    ref = ball_impacts(2.5)
    got = impacts(res)
    assert len(got) == len(ref) == 4, (got, ref)
    for (t_ev, v_left, v_right), t_ref in zip(got, ref):
        assert t_ev == pytest.approx(t_ref, abs=1e-7)
        # reinit(v, -e*pre(v)): the right limit is -e times the left limit, exactly
        assert v_right == pytest.approx(-BALL_E * v_left, rel=1e-14)
    # impact speeds: sqrt(2 g h0) and then multiplied by e at each bounce
    speeds = np.array([-v_left for _, v_left, _ in got])
    np.testing.assert_allclose(speeds, np.sqrt(2 * BALL_G * BALL_H0) * BALL_E **
                               np.arange(len(got)), rtol=1e-7)
    # h never goes noticeably below the floor, and time stays sorted
    assert np.min(res["h"]) > -1e-6
    assert np.all(np.diff(res.time) >= 0)


def test_bouncing_ball_impact_times_precise(ball):
    """At rtol 1e-10 the impacts can be located to far better than 1e-9 s (the integration
    error is ~1e-10; SimulationOptions.event_tolerance is 1e-12)."""
    _, res = ball
    got = np.array([t for t, _, _ in impacts(res)])
    err = np.abs(got - ball_impacts(2.5))
    assert np.max(err) < 5e-10, err
    # the located point is on the crossing: h is zero there to round-off, on the far side
    for t_ev, _ in res.events:
        h = res["h"][event_rows(res, t_ev)]
        assert np.all(np.abs(h) < 1e-10), (t_ev, h)


def test_short_flights_are_not_missed():
    """e = 0.5: the flights halve; before t = 1.35 (the impacts accumulate at 1.3546) the
    shortest one lasts 7 ms, still far from any numerical limit."""
    res = simulate(BouncingBall, parameters={"e": 0.5}, stop_time=1.35, interval=0.01)
    ref = ball_impacts(1.35, e=0.5)
    got = np.array([t for t, _, _ in impacts(res)])
    assert len(got) == len(ref) == 8, (got, ref)
    np.testing.assert_allclose(got, ref, rtol=0, atol=1e-8)
    assert np.min(res["h"]) > -1e-6, np.min(res["h"])


OSC_W, OSC_LEVEL = 2.0, 0.5


class ThresholdCounter(Model):
    """x = sin(w t) as a harmonic oscillator; count upward and downward crossings of 0.5."""
    experiment = Experiment(stop_time=10.0, interval=0.01, tolerance=1e-10)
    w = Parameter(OSC_W)
    level = Parameter(OSC_LEVEL)
    x = Variable(start=0.0, fixed=True)
    v = Variable(start=OSC_W, fixed=True)
    n_up = Integer(start=0)
    n_down = Integer(start=0)

    def equations(self):
        return [der(self.x) == self.v,
                der(self.v) == -self.w ** 2 * self.x,
                when(self.x > self.level, self.n_up == pre(self.n_up) + 1),
                when(self.x < self.level, self.n_down == pre(self.n_down) + 1)]


def crossing_reference(stop_time, w=OSC_W, level=OSC_LEVEL):
    a = np.arcsin(level)
    k = np.arange(0, 20)
    up = (a + 2 * np.pi * k) / w
    down = (np.pi - a + 2 * np.pi * k) / w
    return up[up < stop_time], down[down < stop_time]


def counter_jumps(res, name):
    """Times at which an Integer counter changes, and its values after each change."""
    n = res[name]
    k = np.flatnonzero(np.diff(n) != 0)
    return res.time[k + 1], n[k + 1]


@pytest.fixture(scope="module")
def counter():
    return simulate(ThresholdCounter)


def test_crossings_in_both_directions(counter):
    res = counter
    assert res.status == "ok"
    up_ref, down_ref = crossing_reference(10.0)
    t_up, n_up = counter_jumps(res, "n_up")
    t_down, n_down = counter_jumps(res, "n_down")
    # every crossing counted once, in its own direction; no event at the start
    assert res["n_up"][0] == 0 and res["n_down"][0] == 0
    np.testing.assert_array_equal(n_up, np.arange(1, len(up_ref) + 1))
    np.testing.assert_array_equal(n_down, np.arange(1, len(down_ref) + 1))
    np.testing.assert_allclose(t_up, up_ref, rtol=0, atol=1e-7)
    np.testing.assert_allclose(t_down, down_ref, rtol=0, atol=1e-7)
    # each jump is an event with a left row (old count) and a right row (new count)
    for t_ev in np.concatenate([t_up, t_down]):
        rows = event_rows(res, t_ev)
        assert len(rows) == 2, rows
    assert len(res.events) == len(up_ref) + len(down_ref)
    # at the upward events x rises through the level, at the downward ones it falls
    for t_ev in t_up:
        assert res["v"][event_rows(res, t_ev)[0]] > 0
    for t_ev in t_down:
        assert res["v"][event_rows(res, t_ev)[0]] < 0


def test_crossing_times_precise(counter):
    up_ref, down_ref = crossing_reference(10.0)
    t_up, _ = counter_jumps(counter, "n_up")
    t_down, _ = counter_jumps(counter, "n_down")
    err = np.abs(np.concatenate([t_up - up_ref, t_down - down_ref]))
    # the located instants are as accurate as the integrated trajectory (a few 1e-9 at this
    # tolerance: CVODES' global error accumulates over the crossings)
    assert np.max(err) < 2e-8, err
    # ... and the located points lie on the computed trajectory: x is the level there, to
    # round-off, on the side the crossing leads to (checked against the trajectory itself,
    # whose own error is a few 1e-9 at the later crossings)
    res = counter
    for t_ev in t_up:
        x = res["x"][event_rows(res, t_ev)]
        assert np.all((x - OSC_LEVEL >= 0) & (x - OSC_LEVEL < 1e-10)), (t_ev, x - OSC_LEVEL)
    for t_ev in t_down:
        x = res["x"][event_rows(res, t_ev)]
        assert np.all((x - OSC_LEVEL < 0) & (x - OSC_LEVEL > -1e-10)), (t_ev, x - OSC_LEVEL)


class Growth(Model):
    """x' = x from 0.2; terminate when x > 1, i.e. at t = ln 5."""
    experiment = Experiment(stop_time=10.0, interval=0.01, tolerance=1e-10)
    x = Variable(start=0.2, fixed=True)

    def equations(self):
        return [der(self.x) == self.x, when(self.x > 1, terminate("x exceeded 1"))]


@pytest.fixture(scope="module")
def growth():
    return simulate(Growth)


def test_terminate_ends_the_run_with_the_result_kept(growth):
    res = growth
    assert res.status == "terminated"
    assert "x exceeded 1" in res.message
    t_end = np.log(5.0)
    assert res.time[-1] == pytest.approx(t_end, abs=1e-7)
    assert res["x"][-1] == pytest.approx(1.0, abs=1e-7)
    # the trajectory up to the end is kept and correct
    assert len(res.time) >= 160
    grid = res.time < t_end - 1e-6
    np.testing.assert_allclose(res["x"][grid], 0.2 * np.exp(res.time[grid]), rtol=1e-8)
    assert np.all(res.time <= res.time[-1])
    assert res.events and res.events[-1][0] == res.time[-1]


def test_terminate_time_precise(growth):
    # the crossing is located on the computed trajectory to event_tolerance: at the last row
    # x is the threshold to ~1e-12; the instant itself carries the integration error (~2e-9)
    assert abs(growth["x"][-1] - 1.0) < 1e-11
    assert abs(growth.time[-1] - np.log(5.0)) < 1e-8


class StepIntegrator(Model):
    """y' = (time >= t_step ? 1 : 0): a time event."""
    experiment = Experiment(stop_time=1.0, interval=0.1, tolerance=1e-10)
    t_step = Parameter(0.5)
    y = Variable(start=0.0, fixed=True)

    def equations(self):
        return [der(self.y) == if_else(time >= self.t_step, 1, 0)]


@pytest.fixture(scope="module")
def step():
    return compile_model(StepIntegrator)


@pytest.mark.parametrize("t_step", [0.5, 0.537])
def test_time_event_at_exact_instant_with_left_and_right_rows(step, t_step):
    res = simulate(step, parameters={"t_step": t_step})
    assert res.status == "ok"
    assert [t for t, _ in res.events] == [t_step]
    assert "time" in res.events[0][1]
    rows = event_rows(res, t_step)
    assert len(rows) == 2, res.time
    left, right = rows
    assert right == left + 1
    assert res["der(y)"][left] == 0.0 and res["der(y)"][right] == 1.0
    assert res["y"][left] == res["y"][right] == pytest.approx(0.0, abs=1e-14)
    # the output grid is kept around the event, and y ramps from the step on
    grid = np.round(np.arange(0, 1.0001, 0.1), 12)
    for g in grid:
        assert np.any(np.abs(res.time - g) < 1e-12), g
    after = res.time > t_step
    np.testing.assert_allclose(res["y"][after], res.time[after] - t_step, rtol=0, atol=1e-10)
    assert np.all(res["y"][res.time < t_step] == 0.0)
