"""Minimal reproducers of compiler/solver problems found while building library/blocks.

Each test is marked xfail(strict=True): it fails today and will report XPASS (and so fail
the suite) once the problem is fixed, as a reminder to remove the marker.
"""
import pytest

from acausal import Experiment, Model, Parameter, Variable, connect, if_else, time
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
