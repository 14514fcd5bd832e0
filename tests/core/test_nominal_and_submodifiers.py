"""Modelica's nominal attribute sets a variable's absolute tolerance (rtol * |nominal|), and
a modifier reaches a sub-component that the enclosing component creates in build()."""
import math

import numpy as np
import pytest

from acausal import Component, Experiment, Model, ModelError, Parameter, Variable, der
from acausal.compiler.pipeline import compile_model
from acausal.simulate import simulate
from acausal.solver.simulate import Simulator


class Decay(Component):
    k = Parameter(1.0)
    x = Variable(1.0, fixed=True)

    def equations(self):
        return [der(self.x) == -self.k * self.x]


class Holder(Component):
    """Creates its Decay in build(): modifiers for 'inner' come from outside."""

    def build(self):
        self.inner = Decay()


class Big(Model):
    """(IDAS takes per-variable absolute tolerances; CasADi's CVODES a scalar only.)"""
    experiment = Experiment(stop_time=1.0, interval=0.01, tolerance=1e-6, solver="idas")

    def build(self):
        self.holder = Holder(inner={"x": {"start": 1e6, "nominal": 1e6}, "k": 2.0})
        self.plain = Decay(x={"start": 1e6})


def test_modifier_reaches_a_component_created_in_build():
    res = simulate(Big)
    assert res["holder.inner.x"][-1] == pytest.approx(1e6 * math.exp(-2.0), rel=1e-5)


def test_unknown_nested_modifier_names_the_component():
    class Bad(Model):
        def build(self):
            self.holder = Holder(inner={"y": {"start": 1.0}})
    with pytest.raises(ModelError, match=r"Decay 'holder.inner' has no parameter or variable 'y'"):
        compile_model(Bad)


def test_nominal_scales_the_absolute_tolerance():
    """tol * |nominal| for the variable with a nominal value, tol * 1e-2 for the others."""
    compiled = compile_model(Big)
    sim = Simulator(compiled)
    atol = dict(zip(compiled.emitted.x_names, sim._absolute_tolerances(1e-6)))
    assert atol["holder.inner.x"] == pytest.approx(1.0)
    assert atol["plain.x"] == pytest.approx(1e-8)
    res = simulate(compiled)
    assert np.max(np.abs(res["plain.x"] - 1e6 * np.exp(-res.time))) < 1.0


class HolderWithStart(Component):
    """Creates its Decay in build() with a start value of its own."""

    def build(self):
        self.inner = Decay(x={"start": 5.0})


def test_outer_modifiers_merge_attribute_by_attribute():
    class Merged(Model):
        experiment = Experiment(stop_time=0.1, interval=0.01, solver="idas")

        def build(self):
            self.holder = HolderWithStart(inner={"x": {"nominal": 10.0}})
    compiled = compile_model(Merged)
    x = compiled.flat.variables["holder.inner.x"]
    assert x.start == 5.0 and x.nominal == 10.0


def test_a_plain_value_for_a_sub_component_is_an_error():
    class Wrong(Model):
        def build(self):
            self.holder = Holder(inner=3.0)
    with pytest.raises(ModelError, match=r"the modifier inner=3.0 is for the sub-component "
                                         r"inner \(Decay\)"):
        compile_model(Wrong)
