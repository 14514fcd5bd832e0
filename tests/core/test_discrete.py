"""Discrete-time behaviour: periodic time events, initial(), edge(), noEvent, assert."""
import numpy as np
import pytest

from acausal import (Assert, Boolean, Experiment, Integer, Model, Variable, der, edge,
                     if_else, initial, noEvent, pre, time, when)
from acausal.compiler.pipeline import compile_model
from acausal.simulate import SimulationError, simulate


class PeriodCounter(Model):
    """A sampler written out: every 0.1 s, n := n + 1; x integrates n."""
    experiment = Experiment(stop_time=1.05, interval=0.25, tolerance=1e-10)
    t_next = Variable(start=0.1, fixed=True, variability="discrete")
    n = Integer(start=0)
    x = Variable(start=0.0, fixed=True)

    def equations(self):
        return [der(self.x) == self.n,
                when(time >= pre(self.t_next), self.t_next == pre(self.t_next) + 0.1,
                     self.n == pre(self.n) + 1)]


def test_periodic_time_events():
    res = simulate(PeriodCounter)
    assert res.status == "ok"
    times = np.array([t for t, _ in res.events])
    np.testing.assert_allclose(times, 0.1 * np.arange(1, 11), rtol=0, atol=1e-12)
    assert all("time" in kind for _, kind in res.events)
    assert res["n"][-1] == 10
    # x = sum over the periods of n * 0.1, plus the last 0.05 s at n = 10
    assert res["x"][-1] == pytest.approx(0.1 * sum(range(1, 10)) + 10 * 0.05, abs=1e-10)
    for t_ev in times:
        rows = np.flatnonzero(np.abs(res.time - t_ev) < 1e-12)
        assert len(rows) == 2
        assert res["n"][rows[1]] == res["n"][rows[0]] + 1


class InitialWhen(Model):
    experiment = Experiment(stop_time=1.0, interval=0.5)
    k = Integer(start=0)
    x = Variable(start=0.0, fixed=True)

    def equations(self):
        return [der(self.x) == 1, when(initial(), self.k == 7)]


def test_when_initial_fires_at_the_start_only():
    res = simulate(InitialWhen)
    np.testing.assert_array_equal(res["k"], 7)
    assert res.events == []


class EdgeCounter(Model):
    experiment = Experiment(stop_time=2.0, interval=0.1, tolerance=1e-10)
    b = Boolean()
    n = Integer(start=0)
    x = Variable(start=0.0, fixed=True)

    def equations(self):
        return [der(self.x) == 1, self.b == (self.x > 0.55),
                when(edge(self.b), self.n == pre(self.n) + 1)]


def test_edge_of_a_boolean():
    res = simulate(EdgeCounter)
    assert [round(t, 9) for t, _ in res.events] == [0.55]
    assert res["n"][-1] == 1 and res["b"][-1] == 1
    assert np.all(res["b"][res.time < 0.55 - 1e-9] == 0)


class NoEventAbs(Model):
    experiment = Experiment(stop_time=2.0, interval=0.1, tolerance=1e-10)
    x = Variable(start=-1.0, fixed=True)
    y = Variable()

    def equations(self):
        return [der(self.x) == 1, self.y == noEvent(if_else(self.x > 0, self.x, -self.x))]


def test_no_event_relations_make_no_events():
    compiled = compile_model(NoEventAbs)
    assert compiled.emitted.crossings == []
    res = simulate(compiled)
    assert res.events == []
    np.testing.assert_allclose(res["y"], np.abs(res.time - 1.0), rtol=0, atol=1e-12)


class LateStart(Model):
    experiment = Experiment(start_time=1.0, stop_time=2.0, interval=0.3, tolerance=1e-10)
    x = Variable(start=0.0, fixed=True)

    def equations(self):
        return [der(self.x) == if_else(time >= 1.5, 2.0, 1.0)]


def test_start_time_and_an_interval_that_does_not_divide_the_range():
    res = simulate(LateStart)
    np.testing.assert_allclose(res.time, [1.0, 1.3, 1.5, 1.5, 1.6, 1.9, 2.0], rtol=0,
                               atol=1e-12)
    assert res["x"][-1] == pytest.approx(0.5 + 2 * 0.5, abs=1e-10)


class Guarded(Model):
    experiment = Experiment(stop_time=2.0, interval=0.1)
    x = Variable(start=0.0, fixed=True)

    def equations(self):
        return [der(self.x) == 1, Assert(self.x < 1.25, "x too large")]


def test_violated_assert_stops_the_simulation():
    with pytest.raises(SimulationError) as info:
        simulate(Guarded)
    assert "x too large" in str(info.value)
    res = info.value.result
    assert res.status == "failed"
    assert res.time[-1] == pytest.approx(1.25, abs=0.1)
