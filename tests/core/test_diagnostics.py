"""Errors a user meets: structurally singular models, bad parameters, a failing solver."""
import contextlib
import io
import os
import re
import sys
import tempfile
import time as time_module

import casadi as ca
import numpy as np
import pytest

from acausal import (Component, Experiment, IntegerParameter, Model, ModelError, Parameter,
                     ParameterError, Variable, connect, der, time)
from acausal.compiler.pipeline import compile_model
from acausal.compiler.structure import StructuralError
from acausal.simulate import SimulationError, simulate

from .components import ConstantVoltage, Ground, Pin, Resistor, SignalVoltage
from .models import BlowUp, RCCircuit, rc_reference


# --- over-determined ------------------------------------------------------------------------
class ThreeEquationsTwoUnknowns(Model):
    x = Variable()
    y = Variable()

    def equations(self):
        return [self.x + self.y == 1, self.x - self.y == ca.sin(time),
                self.x * self.y == 3 + time]


def test_over_determined_flat_model_names_the_equations():
    with pytest.raises(StructuralError) as info:
        compile_model(ThreeEquationsTwoUnknowns)
    msg = str(info.value)
    assert "over-determined" in msg
    assert "3 equations for 2 unknowns" in msg
    for text in ("(x+y) = 1", "(x-y) = sin(time)", "(x*y) = (3+time)"):
        assert text in msg, msg
    assert len(info.value.over_determined) == 3


class ParallelSources(Model):
    """Two voltage sources in parallel: the loop voltage is fixed twice, and the split of
    the current between the sources is not determined."""

    def build(self):
        self.src1 = SignalVoltage(lambda s: ca.sin(time))
        self.src2 = SignalVoltage(lambda s: 2 * ca.cos(time))
        self.load = Resistor()
        self.g = Ground()
        connect(self.src1.p, self.load.p)
        connect(self.load.n, self.src1.n)
        connect(self.src1.n, self.g.p)
        connect(self.src1.p, self.src2.p)
        connect(self.src1.n, self.src2.n)


def test_over_determined_circuit_names_components_and_variables():
    with pytest.raises(StructuralError) as info:
        compile_model(ParallelSources)
    err = info.value
    msg = str(err)
    assert "over-determined" in msg and "under-determined" in msg
    # both sources' equations, with the components that declared them
    assert "[component, src1]" in msg and "[component, src2]" in msg, msg
    assert "src1.v = sin(time)" in msg and "src2.v = (2.*cos(time))" in msg, msg
    # the currents nobody determines
    assert "src1.i" in msg and "src2.i" in msg
    assert {e.origin for e in err.over_determined} == {"src1", "src2"}
    assert {"src1.i", "src2.i"} <= {v.name for v in err.under_determined}
    assert "load" not in {e.origin for e in err.over_determined}


class Pinned(Component):
    p = Pin()

    def equations(self):
        return [self.p.v == 1.0]


class ShortedSource(Model):
    """The source's + pin is grounded as well: its voltage equation has nothing left."""

    def build(self):
        self.src = ConstantVoltage(V=1.0)
        self.load = Resistor()
        self.g = Ground()
        self.g2 = Ground()
        connect(self.src.p, self.load.p)
        connect(self.load.n, self.src.n)
        connect(self.src.n, self.g.p)
        connect(self.src.p, self.g2.p)


class ConflictingConstants(Model):
    """The grounded node is also pinned to 1 V."""

    def build(self):
        self.src = ConstantVoltage(V=1.0)
        self.load = Resistor()
        self.g = Ground()
        self.pin = Pinned()
        connect(self.src.p, self.load.p)
        connect(self.load.n, self.src.n)
        connect(self.src.n, self.g.p)
        connect(self.src.n, self.pin.p)


@pytest.mark.parametrize("model, culprits", [(ShortedSource, ("src", "g2")),
                                             (ConflictingConstants, ("g", "pin"))])
def test_over_determined_by_constants_names_both_sides(model, culprits):
    with pytest.raises(StructuralError) as info:
        compile_model(model)
    msg = str(info.value)
    for name in culprits:
        assert re.search(rf"\b{re.escape(name)}\b", msg), (name, msg)


# --- under-determined -----------------------------------------------------------------------
class Dangling(Component):
    """Declares a variable that no equation determines."""
    p = Pin()
    w = Variable()

    def equations(self):
        return [self.p.i == 0]


class DanglingVariable(Model):
    def build(self):
        self.src = ConstantVoltage(V=1.0)
        self.r = Resistor()
        self.g = Ground()
        self.dang = Dangling()
        connect(self.src.p, self.r.p)
        connect(self.r.n, self.src.n)
        connect(self.src.n, self.g.p)
        connect(self.r.p, self.dang.p)


def test_under_determined_names_the_variable_and_its_component():
    with pytest.raises(StructuralError) as info:
        compile_model(DanglingVariable)
    msg = str(info.value)
    assert "under-determined" in msg
    assert "dang.w" in msg and "'dang'" in msg, msg
    assert [v.name for v in info.value.under_determined] == ["dang.w"]
    assert info.value.over_determined == []


class FloatingCircuit(Model):
    """No ground: every node potential is free."""

    def build(self):
        self.src = ConstantVoltage(V=1.0)
        self.r = Resistor()
        self.c = Resistor()
        connect(self.src.p, self.r.p)
        connect(self.r.n, self.c.p)
        connect(self.c.n, self.src.n)


def test_under_determined_circuit_without_ground():
    with pytest.raises(StructuralError) as info:
        compile_model(FloatingCircuit)
    msg = str(info.value)
    assert "under-determined" in msg
    # the free potentials are reported with the connectors that hold them
    assert re.search(r"\b(r|c|src)\.(p|n)\.v\b", msg), msg
    assert info.value.under_determined


# --- parameters -----------------------------------------------------------------------------
class NegativeResistance(RCCircuit):
    def build(self):
        super().build()
        self.r2 = Resistor(R=-3.0)
        connect(self.r2.p, self.r.p)
        connect(self.r2.n, self.r.n)


def test_negative_parameter_value_is_rejected_at_compile_time():
    with pytest.raises(ParameterError) as info:
        compile_model(NegativeResistance)
    err = info.value
    msg = str(err)
    assert "r2.R" in msg and "'r2'" in msg and "Resistor" in msg, msg
    assert "-3" in msg and ">= 0" in msg
    assert err.parameter == "r2.R"
    assert err.component.full_name() == "r2"


class ZeroResistance(RCCircuit):
    def build(self):
        super().build()
        self.r2 = Resistor(R=0.0)
        connect(self.r2.p, self.r.p)
        connect(self.r2.n, self.r.n)


def test_nonzero_parameter():
    with pytest.raises(ParameterError, match=r"r2\.R.*zero"):
        compile_model(ZeroResistance)


@pytest.fixture(scope="module")
def rc():
    return compile_model(RCCircuit)


def test_negative_parameter_override_is_rejected_at_simulation(rc):
    with pytest.raises(ParameterError) as info:
        simulate(rc, parameters={"c.C": -1.0})
    msg = str(info.value)
    assert "c.C" in msg and "Capacitor" in msg and "'c'" in msg and "-1" in msg, msg
    # the compiled model is unharmed
    res = simulate(rc)
    assert np.max(np.abs(res["c.v"] - rc_reference(res.time))) < 1e-5


def test_unknown_parameter_override_suggests_names(rc):
    with pytest.raises(ModelError, match=r"c\.Cx.*c\.C"):
        simulate(rc, parameters={"c.Cx": 1.0})


# --- a failing simulation ---------------------------------------------------------------------
@contextlib.contextmanager
def captured_output():
    """Capture what a run prints: SUNDIALS writes to file descriptors 1 and 2 directly,
    CasADi's warnings go through Python's sys.stdout / sys.stderr."""
    sys.stdout.flush()
    sys.stderr.flush()
    saved = {fd: os.dup(fd) for fd in (1, 2)}
    py_out, py_err = io.StringIO(), io.StringIO()
    out = {}
    with tempfile.TemporaryFile(mode="w+b") as tmp:
        for fd in (1, 2):
            os.dup2(tmp.fileno(), fd)
        try:
            with contextlib.redirect_stdout(py_out), contextlib.redirect_stderr(py_err):
                yield out
        finally:
            for fd in (1, 2):
                os.dup2(saved[fd], fd)
                os.close(saved[fd])
            tmp.seek(0)
            out["text"] = tmp.read().decode(errors="replace") + py_out.getvalue() + \
                py_err.getvalue()


@pytest.fixture(scope="module")
def blow_up():
    """Run the failing model once: (SimulationError, what it printed, CPU seconds)."""
    t0 = time_module.process_time()
    with captured_output() as cap:
        with pytest.raises(SimulationError) as info:
            simulate(BlowUp)
    return info.value, cap["text"], time_module.process_time() - t0


def test_failing_simulation_keeps_the_partial_result(blow_up):
    err, _, _ = blow_up
    res = err.result
    assert res is not None
    assert res.status == "failed"
    assert 0.98 <= res.time[-1] < 1.0, res.time[-3:]
    # the rows that were kept are right (the error grows like x near the singularity)
    early = res.time <= 0.9
    np.testing.assert_allclose(res["x"][early], 1.0 / (1.0 - res.time[early]), rtol=1e-3)
    np.testing.assert_allclose(res["x"], 1.0 / (1.0 - res.time), rtol=1e-2)
    assert res["x"][-1] > 50
    # the message says when it failed
    times = [float(m) for m in re.findall(r"t = ([0-9.eE+-]+)", str(err))]
    assert any(0.98 <= t <= 1.0 + 1e-9 for t in times), str(err)
    assert res.message == str(err)


def test_failing_simulation_fails_fast_and_quietly(blow_up):
    _, printed, cpu = blow_up
    lines = printed.count("\n")
    assert lines < 1000, f"{lines} lines printed"
    assert cpu < 2.0, cpu


class _Cells(Component):
    """n states x[i] = exp(-(i + 1) t); the sign of the decay flipped when ``grow``."""
    n = IntegerParameter(2)
    grow = Parameter(False)

    def build(self):
        self.x = Variable(shape=(self.n,), start=1.0, fixed=True)

    def equations(self):
        sign = 1.0 if self.grow else -1.0
        return [der(self.x[i]) == sign * (i + 1) * self.x[i] for i in range(self.n)]


class _CellsInBuild(Model):
    experiment = Experiment(stop_time=0.5, interval=0.1)

    def build(self):
        self.cells = _Cells(n=3)


@pytest.mark.parametrize("name, value, wanted", [
    ("cells.n", 2.5, "give an integer"), ("cells.n", "two", "give an integer"),
    ("cells.grow", 2, "give true or false")])
def test_a_structural_override_of_the_wrong_type_names_the_parameter(name, value, wanted):
    with pytest.raises(ParameterError, match=rf"parameter {re.escape(name)} = .*{wanted}"):
        compile_model(_CellsInBuild, {name: value})


def test_structural_overrides_are_coerced_to_the_declared_type():
    c = compile_model(_CellsInBuild, {"cells.n": 4.0, "cells.grow": "true"})
    assert len(c.emitted.x_names) == 4
    res = simulate(c)
    np.testing.assert_allclose(res["cells.x[4]"], np.exp(4 * res.time), rtol=1e-4)
