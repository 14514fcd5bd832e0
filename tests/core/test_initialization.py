"""Start values, initial equations and parameters that feed them."""
import numpy as np
import pytest

from acausal import Experiment, Model, ModelError, Parameter, connect, der
from acausal.compiler.pipeline import compile_model
from acausal.simulate import simulate

from .components import Capacitor, ConstantVoltage, Ground, Resistor
from .models import RC_V, RCCircuit, rc_reference


class SteadyStart(Model):
    """No start value fixed; der(c.v) = 0 at the start: the capacitor starts charged."""
    experiment = Experiment(stop_time=1.0, interval=0.1, tolerance=1e-8)

    def build(self):
        self.src = ConstantVoltage(V=RC_V)
        self.r = Resistor(R=1.5)
        self.c = Capacitor(C=0.5)
        self.g = Ground()
        connect(self.src.p, self.r.p)
        connect(self.r.n, self.c.p)
        connect(self.c.n, self.src.n)
        connect(self.src.n, self.g.p)

    def initial_equations(self):
        return [der(self.c.v) == 0]


def test_initial_equation_gives_a_steady_start():
    compiled = compile_model(SteadyStart)
    assert compiled.initial.added_start_equations == []
    res = simulate(compiled)
    np.testing.assert_allclose(res["c.v"], RC_V, rtol=0, atol=1e-12)
    np.testing.assert_allclose(res["c.i"], 0.0, atol=1e-12)


def test_unfixed_state_starts_from_its_start_value_and_is_reported():
    class Unfixed(SteadyStart):
        def initial_equations(self):
            return []

    compiled = compile_model(Unfixed)
    assert compiled.initial.added_start_equations == ["c.v"]
    assert "c.v" in compiled.report()
    res = simulate(compiled)
    assert res["c.v"][0] == 0.0


class OverSpecifiedStart(RCCircuit):
    """c.v(0) = 0 is fixed and der(c.v) = 0 asked as well: one condition too many."""

    def initial_equations(self):
        return [der(self.c.v) == 0]


def test_conflicting_initial_conditions_are_reported():
    with pytest.raises(ModelError) as info:
        simulate(OverSpecifiedStart)
    msg = str(info.value)
    assert "der(c.v) = 0" in msg, msg
    assert "initial" in msg


class ParametricStart(Model):
    experiment = Experiment(stop_time=2.0, interval=0.01, tolerance=1e-8)
    v0 = Parameter(0.5)
    R0 = Parameter(1.0)

    def build(self):
        self.src = ConstantVoltage(V=RC_V)
        self.r = Resistor(R=self.R0 * 1.5)          # bound to an expression of R0
        self.c = Capacitor(C=0.5, v={"start": self.v0 * 2, "fixed": True})
        self.g = Ground()
        connect(self.src.p, self.r.p)
        connect(self.r.n, self.c.p)
        connect(self.c.n, self.src.n)
        connect(self.src.n, self.g.p)


@pytest.fixture(scope="module")
def parametric():
    return compile_model(ParametricStart)


@pytest.mark.parametrize("overrides, v0, R", [
    ({}, 1.0, 1.5),
    ({"v0": 0.1}, 0.2, 1.5),         # the start value follows its parameter
    ({"R0": 2.0}, 1.0, 3.0),         # a bound parameter is re-evaluated
    ({"r.R": 0.7}, 1.0, 0.7),        # ... unless it is itself overridden
])
def test_parameters_feed_start_values_and_bindings(parametric, overrides, v0, R):
    res = simulate(parametric, parameters=overrides)
    assert res["c.v"][0] == pytest.approx(v0, abs=1e-14)
    assert res.parameters["r.R"] == pytest.approx(R, rel=1e-15)
    ref = rc_reference(res.time, R=R, C=0.5, v0=v0)
    assert np.max(np.abs(res["c.v"] - ref)) < 1e-7
