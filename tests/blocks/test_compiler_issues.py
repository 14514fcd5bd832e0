"""Minimal reproducers of compiler/solver problems found while building library/blocks.

An open problem is marked xfail(strict=True): it fails today and will report XPASS (and so
fail the suite) once the problem is fixed, as a reminder to remove the marker. Fixed problems
stay here as regression tests.
"""
import pytest

from acausal import (Experiment, Integer, Model, Parameter, Variable, connect, der, if_else,
                     pre, time, when)
from acausal.library.blocks import math, sources
from acausal.simulate import simulate


class StepIntoGain(Model):
    """Step -> Gain: the connection set {step.y, gain.u} gets the input gain.u as its
    representative, and the structure check then drops it from the unknowns."""

    experiment = Experiment(stop_time=1.0, interval=0.1)

    def build(self):
        self.step = sources.Step(startTime=0.5, height=2)
        self.gain = math.Gain(k=3)
        connect(self.step.y, self.gain.u)


def test_output_connected_to_input_of_another_block():
    res = simulate(StepIntoGain)
    assert res["gain.y"][-1] == pytest.approx(6.0)


class CoincidingTimeEvents(Model):
    """Two time events at the 'same' instant that differ by rounding (0.3 vs 0.1*3)."""

    experiment = Experiment(stop_time=1.0, interval=0.1)
    a = Parameter(0.1)
    b = Parameter(3.0)
    y1 = Variable()
    y2 = Variable()

    def equations(self):
        return [self.y1 == if_else(time < 0.3, 1, 0),
                self.y2 == if_else(time < self.a * self.b, 1, 0)]


def test_time_events_that_coincide_up_to_rounding():
    res = simulate(CoincidingTimeEvents)
    assert res["y1"][-1] == 0.0
    assert res["y2"][-1] == 0.0


class PeriodCounter(Model):
    """A when-clause whose time-event relation depends on the value it updates
    (the period counter of Pulse/SawTooth/Trapezoid/BooleanPulse)."""

    experiment = Experiment(stop_time=0.9, interval=0.1)
    n = Integer(0)

    def equations(self):
        return [when(time >= 0.25 * (pre(self.n) + 1), self.n == pre(self.n) + 1)]



def test_when_clause_counting_periods_with_time_events():
    res = simulate(PeriodCounter)
    assert [round(t, 12) for t, _ in res.events] == [0.25, 0.5, 0.75]
    assert res["n"][-1] == 3


class StartFromParameter(Model):
    """A state without initial equation whose start value is a parameter (MSL's
    FirstOrder(initType=NoInit, y_start=2): y(start=y_start))."""

    experiment = Experiment(stop_time=0.1, interval=0.1)
    x0 = Parameter(2.0)

    def build(self):
        self.x = Variable(start=self.x0)

    def equations(self):
        return [der(self.x) == -self.x]


def test_start_value_given_by_a_parameter():
    res = simulate(StartFromParameter)
    assert res["x"][0] == pytest.approx(2.0)


class PIControlLoop(Model):
    """Step -> LimPID(PI) -> FirstOrder (NoInit) -> back to the measurement."""

    experiment = Experiment(stop_time=0.1, interval=0.01)

    def build(self):
        from acausal.library.blocks import continuous
        self.sp = sources.Step(height=1, startTime=0.5)
        self.pid = continuous.LimPID(controllerType="PI", k=5, Ti=0.5, yMax=1.2)
        self.plant = continuous.FirstOrder(T=1)
        connect(self.sp.y, self.pid.u_s)
        connect(self.plant.y, self.pid.u_m)
        connect(self.pid.y, self.plant.u)


# Found with an arbitrary maximum matching in initial_system (the state plant.y was matched to
# an algebraic equation, so no 'x = start' was added: 14 equations for 15 unknowns); the lead
# engineer's matching that prefers non-state unknowns fixes it.
def test_state_without_initial_condition_in_a_control_loop():
    res = simulate(PIControlLoop)
    assert res["plant.y"][0] == 0.0
