"""assert(): an error-level assertion ends the run with the result up to the violation;
a warning-level one is reported in the result's message and the run goes on."""
import numpy as np
import pytest

from acausal import Assert, Experiment, Model, Variable, der
from acausal.simulate import SimulationError, simulate


class Ramp(Model):
    experiment = Experiment(stop_time=2, interval=0.01)
    x = Variable(start=0, fixed=True)

    def equations(self):
        return [der(self.x) == 1, Assert(self.x < 1.5, "x must stay below 1.5")]


class RampWarning(Model):
    experiment = Experiment(stop_time=2, interval=0.01)
    x = Variable(start=0, fixed=True)

    def equations(self):
        return [der(self.x) == 1, Assert(self.x < 0.5, "x above 0.5", level="warning")]


def test_error_assert_stops_the_run_and_keeps_the_result():
    with pytest.raises(SimulationError, match="x must stay below 1.5") as err:
        simulate(Ramp)
    res = err.value.result
    assert res.status == "failed"
    assert 1.49 <= res.time[-1] <= 1.51
    assert np.allclose(res["x"], res.time, atol=1e-8)


def test_warning_assert_is_reported_and_the_run_completes():
    res = simulate(RampWarning)
    assert res.status == "ok" and res.time[-1] == pytest.approx(2.0)
    assert "x above 0.5" in res.message and "t = 0.5" in res.message
