"""Directional derivatives of the FMUs (fmi2GetDirectionalDerivative,
fmi3GetDirectionalDerivative): partial derivatives of the state derivatives and outputs with
respect to states and inputs, the torn algebraic loops eliminated exactly (implicit function
theorem), checked against central finite differences of the FMU's own functions and against
the Jacobian CasADi computes in-process from the compiled model."""
from __future__ import annotations

import xml.etree.ElementTree as ET
import zipfile
from ctypes import POINTER, c_double, c_uint, cast

import casadi as ca
import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (FMU2Model, FMU2Slave, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE)
from fmpy.fmi3 import FMU3Model, fmi3LogMessageCallback

from acausal import Model, Parameter, RealInput, RealOutput, Variable, der
from acausal.compiler.pipeline import compile_model
from acausal.fmu.model_data import fmi_name
from fmu_helpers import load_msl_model
from fmu_models import InputLag


class DiodeInput(Model):
    """DiodeRC with the source voltage a top-level input: the input enters the algebraic
    loop of the diode current (g_u != 0), the output is the loop's iteration variable."""
    R = Parameter(2.0, unit="Ohm")
    C = Parameter(0.2, unit="F")
    Rl = Parameter(5.0, unit="Ohm")
    Is = Parameter(1e-3, unit="A")
    Vt = Parameter(0.1, unit="V")
    vs = RealInput(start=1.0, unit="V")
    i = RealOutput(start=0.1, unit="A")
    v = Variable(start=0.2, fixed=True, unit="V")
    vd = Variable(unit="V")

    def equations(self):
        return [self.vd == self.vs - self.v - self.R * self.i,
                self.i == self.Is * (ca.exp(self.vd / self.Vt) - 1),
                self.C * der(self.v) == self.i - self.v / self.Rl]


_compiled = {}


def _compiled_model(name):
    if name not in _compiled:
        model = {"InputLag": InputLag, "DiodeInput": DiodeInput}.get(name) or \
            load_msl_model(name)
        if model is None:
            pytest.skip(f"models/msl/{name}.py is not there")
        _compiled[name] = compile_model(model)
    return _compiled[name]


class Logged:
    """The messages an instance logs (status, category, message)."""

    def __init__(self):
        self.messages = []

    def text(self):
        return "\n".join(m for _, _, m in self.messages)


class Instance:
    """One FMU instance through fmpy's low-level API, with the same calls for FMI 2 / 3."""

    def __init__(self, fmu, version, kind="me", init=True):
        self.md = read_model_description(str(fmu))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.version, self.kind = version, kind
        self.log = Logged()
        unzip = extract(str(fmu))
        ident = (self.md.modelExchange if kind == "me" else self.md.coSimulation).modelIdentifier
        if version == 2:
            cls = FMU2Model if kind == "me" else FMU2Slave
            self.fmu = cls(guid=self.md.guid, unzipDirectory=unzip, modelIdentifier=ident)
            cb = fmi2CallbackFunctions()
            self._logger = fmi2CallbackLoggerTYPE(
                lambda env, name, status, cat, msg:
                self.log.messages.append((status, cat.decode(), msg.decode())))
            cb.logger = self._logger
            self.fmu.instantiate(callbacks=cb)
            self.fmu.setupExperiment(startTime=0.0)
            if init:
                self.fmu.enterInitializationMode()
                self.fmu.exitInitializationMode()
        else:
            assert kind == "me"
            self.fmu = FMU3Model(guid=self.md.guid, unzipDirectory=unzip, modelIdentifier=ident)
            self._logger = fmi3LogMessageCallback(
                lambda env, status, cat, msg:
                self.log.messages.append((status, cat.decode(), msg.decode())))
            self.fmu.instantiate(logMessage=self._logger)
            if init:
                self.fmu.enterInitializationMode(startTime=0.0)
                self.fmu.exitInitializationMode()
        if init and kind == "me":
            if version == 2:
                self.fmu.newDiscreteStates()
            else:
                self.fmu.updateDiscreteStates()
            self.fmu.enterContinuousTimeMode()
        ders = [u.variable for u in self.md.derivatives]
        self.der_vr = [d.valueReference for d in ders]
        self.x_vr = [d.derivative.valueReference for d in ders]
        self.nx = len(ders)
        self.out_vr = [u.variable.valueReference for u in self.md.outputs]
        self.in_vr = [v.valueReference for v in self.md.modelVariables
                      if v.causality == "input" and v.type in ("Real", "Float64")]
        self._x = (c_double * max(self.nx, 1))()
        self._dx = (c_double * max(self.nx, 1))()

    def states(self):
        if self.version == 2:
            self.fmu.getContinuousStates(self._x, self.nx)
        else:
            self.fmu.getContinuousStates(self._x, self.nx)
        return np.array(self._x[:self.nx])

    def set_states(self, x):
        for k in range(self.nx):
            self._x[k] = x[k]
        self.fmu.setContinuousStates(self._x, self.nx)

    def derivatives(self):
        if self.version == 2:
            self.fmu.getDerivatives(self._dx, self.nx)
        else:
            self.fmu.getContinuousStateDerivatives(self._dx, self.nx)
        return np.array(self._dx[:self.nx])

    def get(self, vrs):
        f = self.fmu.getReal if self.version == 2 else self.fmu.getFloat64
        return np.array(f(list(vrs)))

    def set(self, vrs, values):
        f = self.fmu.setReal if self.version == 2 else self.fmu.setFloat64
        f(list(vrs), [float(v) for v in values])

    def dd(self, unknowns, knowns, seed):
        return np.array(self.fmu.getDirectionalDerivative(list(unknowns), list(knowns),
                                                          [float(s) for s in seed]))

    def jacobian(self, unknowns, knowns):
        """Column by column, one known at a time."""
        J = np.zeros((len(unknowns), len(knowns)))
        for j, k in enumerate(knowns):
            J[:, j] = self.dd(unknowns, [k], [1.0])
        return J

    def free(self):
        self.fmu.freeInstance()


def _capability(fmu, kind):
    """providesDirectionalDerivative(s) of modelDescription.xml (fmpy reads FMI 2's only)."""
    with zipfile.ZipFile(fmu) as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
    el = root.find(kind)
    attr = "providesDirectionalDerivative" + ("s" if root.get("fmiVersion") == "3.0" else "")
    return el.get(attr)


def _fd(f, x0, rel=1e-6):
    """Central finite differences of f at x0 (columns)."""
    f0 = f(x0)
    J = np.zeros((len(f0), len(x0)))
    for j in range(len(x0)):
        h = rel * max(1.0, abs(x0[j]))
        e = np.zeros(len(x0))
        e[j] = h
        J[:, j] = (f(x0 + e) - f(x0 - e)) / (2 * h)
    f(x0)
    return J


def _close(J, Jref, rtol=1e-6):
    scale = max(1.0, float(np.max(np.abs(Jref)))) if Jref.size else 1.0
    err = float(np.max(np.abs(J - Jref))) if J.size else 0.0
    assert err <= rtol * scale, f"max deviation {err:.3g} (scale {scale:.3g})\n{J}\n{Jref}"


def _inprocess_jacobian(compiled, inst):
    """d der(x)/dx and d outputs/dx with z eliminated, by CasADi from the emitted system at
    the FMU's current point (x from the FMU, z read through its variables, default
    parameters, the relations evaluated literally)."""
    em = compiled.emitted
    x, z, p, d, t = em.args()
    names = {v.name: v.valueReference for v in inst.md.modelVariables}
    xv = inst.get([names[fmi_name(n)] for n in em.x_names])
    zv = inst.get([names[fmi_name(s.name())] for s in em.z]) if len(em.z) else np.zeros(0)
    tv = float(inst.get([names["time"]])[0])
    dv = np.zeros(len(em.d_names))
    for k, (n, kind) in enumerate(zip(em.d_names, em.d_kinds)):
        if n == "homotopy_lambda":
            dv[k] = 1.0
    cond = [k for k, kind in enumerate(em.d_kinds) if kind == "condition"]
    if cond:
        cross = ca.Function("c", [x, z, p, d, t], [ca.vertcat(*em.crossings)])
        g = np.array(cross(xv, zv, em.p_values, dv, tv)).ravel()
        for c, k in enumerate(cond):
            dv[k] = float(g[c] > 0 if em.crossing_strict[c] else g[c] >= 0)
    ode = ca.vertcat(*em.xdot)
    out_index = {n: j for j, n in enumerate(em.out_names)}
    out_index = {fmi_name(n): j for n, j in out_index.items()}
    outs = ca.vertcat(*[em.outputs[out_index[v.name]] for v in
                        (u.variable for u in inst.md.outputs)]) \
        if inst.md.outputs else ca.SX(0, 1)
    f = ca.vertcat(ode, outs)
    if len(em.z):
        alg = ca.vertcat(*em.alg)
        fn = ca.Function("J", [x, z, p, d, t], [ca.jacobian(f, x), ca.jacobian(f, z),
                                                 ca.jacobian(alg, z), ca.jacobian(alg, x)])
        fx, fz, gz, gx = (np.array(a) for a in fn(xv, zv, em.p_values, dv, tv))
        Jv = fx - fz @ np.linalg.solve(gz, gx)
    else:
        fn = ca.Function("J", [x, z, p, d, t], [ca.jacobian(f, x)])
        Jv = np.array(fn(xv, zv, em.p_values, dv, tv))
    # rows in the order of the FMU's unknowns: derivatives (state order of the FMU), outputs
    order_x = [[fmi_name(n) for n in em.x_names].index(n) for n in
               (d.derivative.name for d in (u.variable for u in inst.md.derivatives))]
    rows = order_x + list(range(len(em.x_names), Jv.shape[0]))
    return Jv[np.ix_(rows, order_x)]


ME_CASES = [("First", 2), ("First", 3), ("Fourbar1", 2), ("Fourbar1", 3)]


@pytest.mark.parametrize("name,version", ME_CASES,
                         ids=[f"{n}-fmi{v}-me" for n, v in ME_CASES])
def test_state_jacobian_model_exchange(name, version, build_fmu):
    """d der(x)/dx and d y/dx against central differences of getDerivatives / the outputs
    after setting the states, and against CasADi in-process."""
    compiled = _compiled_model(name)
    fmu = build_fmu(name, compiled, version, "me")
    assert _capability(fmu, "ModelExchange") == "true"
    inst = Instance(fmu, version)
    try:
        inst.fmu.setTime(0.01)
        x0 = inst.states() + 0.01 * np.arange(1, inst.nx + 1)
        inst.set_states(x0)
        unknowns = inst.der_vr + inst.out_vr
        J = inst.jacobian(unknowns, inst.x_vr)

        def f(x):
            inst.set_states(x)
            return np.concatenate([inst.derivatives(), inst.get(inst.out_vr)])
        Jfd = _fd(f, x0)
        _close(J, Jfd)
        _close(J, _inprocess_jacobian(compiled, inst), 1e-9)
        # nonzeros only where ModelStructure declares a dependency
        deps = [{d.valueReference for d in u.dependencies}
                for u in list(inst.md.derivatives) + list(inst.md.outputs)]
        for i, row in enumerate(deps):
            for j, k in enumerate(inst.x_vr):
                if k not in row:
                    assert J[i, j] == 0.0, (i, j)
        # several knowns at once: the directional derivative J v
        v = np.linspace(-1.0, 2.0, inst.nx)
        _close(inst.dd(unknowns, inst.x_vr, v), J @ v, 1e-12)
        # a subset of unknowns, in another order, a known given twice (seeds add up)
        sub = unknowns[::-1][:2]
        got = inst.dd(sub, [inst.x_vr[0], inst.x_vr[0]], [0.5, 0.5])
        _close(got, J[[unknowns.index(s) for s in sub], 0], 1e-12)
    finally:
        inst.free()


def test_state_jacobian_co_simulation(build_fmu):
    """FMI 2 Co-Simulation of Fourbar1: after a few steps, the Jacobian at the FMU's point
    equals CasADi's in-process Jacobian there; der and outputs of the states and z."""
    compiled = _compiled_model("Fourbar1")
    fmu = build_fmu("Fourbar1", compiled, 2, "cs")
    assert _capability(fmu, "CoSimulation") == "true"
    inst = Instance(fmu, 2, "cs")
    try:
        t = 0.0
        for _ in range(5):
            inst.fmu.doStep(t, 0.01)
            t += 0.01
        J = inst.jacobian(inst.der_vr + inst.out_vr, inst.x_vr)
        _close(J, _inprocess_jacobian(compiled, inst), 1e-9)
        # the derivative of der(x) in x_k for the state x_j with der(x_j) = x_k
        assert np.isfinite(J).all() and np.abs(J).max() > 0
    finally:
        inst.free()


@pytest.mark.parametrize("name,version", [("InputLag", 2), ("DiodeInput", 2),
                                          ("DiodeInput", 3)],
                         ids=["InputLag-fmi2", "DiodeInput-fmi2", "DiodeInput-fmi3"])
def test_input_jacobian(name, version, build_fmu):
    """Derivatives with respect to inputs (DiodeInput: through the algebraic loop) against
    central differences after setting the input."""
    compiled = _compiled_model(name)
    fmu = build_fmu(name, compiled, version, "me")
    inst = Instance(fmu, version)
    try:
        assert inst.in_vr and inst.out_vr
        unknowns = inst.der_vr + inst.out_vr
        knowns = inst.x_vr + inst.in_vr
        x0 = inst.states() + 0.05
        inst.set_states(x0)
        u0 = inst.get(inst.in_vr) + 0.1
        inst.set(inst.in_vr, u0)
        J = inst.jacobian(unknowns, knowns)

        def f(v):
            inst.set_states(v[:inst.nx])
            inst.set(inst.in_vr, v[inst.nx:])
            return np.concatenate([inst.derivatives(), inst.get(inst.out_vr)])
        Jfd = _fd(f, np.concatenate([x0, u0]))
        _close(J, Jfd)
        assert np.abs(J[:, inst.nx:]).max() > 0.1
    finally:
        inst.free()


@pytest.mark.parametrize("version", [2, 3])
def test_invalid_calls(version, build_fmu):
    """Invalid calls return an error with a logged message: before the initialisation, in
    Initialization Mode, unknown value references, knowns/unknowns outside ModelStructure's
    states, inputs, derivatives and outputs, NULL pointers and (FMI 3) wrong sizes."""
    compiled = _compiled_model("Fourbar1")
    fmu = build_fmu("Fourbar1", compiled, version, "me")

    def expect_error(inst, call, words):
        n = len(inst.log.messages)
        with pytest.raises(FMICallException) as e:
            call()
        assert e.value.status == 3
        text = "\n".join(m for _, _, m in inst.log.messages[n:])
        for w in words:
            assert w in text, text
        inst.fmu.reset()

    inst = Instance(fmu, version, init=False)
    try:
        der0, x0 = inst.der_vr[0], inst.x_vr[0]
        expect_error(inst, lambda: inst.dd([der0], [x0], [1.0]), ["after the initialisation"])
        if version == 2:
            inst.fmu.setupExperiment(startTime=0.0)
            inst.fmu.enterInitializationMode()
        else:
            inst.fmu.enterInitializationMode(startTime=0.0)
        expect_error(inst, lambda: inst.dd([der0], [x0], [1.0]), ["Initialization Mode"])

        def init():
            if version == 2:
                inst.fmu.setupExperiment(startTime=0.0)
                inst.fmu.enterInitializationMode()
            else:
                inst.fmu.enterInitializationMode(startTime=0.0)
            inst.fmu.exitInitializationMode()

        nvr = len(inst.md.modelVariables) + (len(inst.md.eventIndicators)
                                             if version == 3 else 0) + 100
        init()
        expect_error(inst, lambda: inst.dd([10 ** 6], [x0], [1.0]), ["invalid value reference"])
        init()
        expect_error(inst, lambda: inst.dd([der0], [nvr], [1.0]), ["invalid value reference"])
        par = next(v.valueReference for v in inst.md.modelVariables
                   if v.causality == "parameter")
        init()
        expect_error(inst, lambda: inst.dd([der0], [par], [1.0]), ["is not a known"])
        init()
        expect_error(inst, lambda: inst.dd([x0], [x0], [1.0]), ["is not an unknown"])
        init()
        expect_error(inst, lambda: inst.dd([der0], [x0], [float("nan")]), ["not finite"])
        # NULL pointers
        vr1 = (c_uint * 1)(der0)
        vk1 = (c_uint * 1)(x0)
        sd1 = (c_double * 1)(1.0)
        out1 = (c_double * 1)()
        null_d = cast(None, POINTER(c_double))
        null_u = cast(None, POINTER(c_uint))
        if version == 2:
            f = inst.fmu.fmi2GetDirectionalDerivative
            c = inst.fmu.component
            for args in [(null_u, 1, vk1, 1, sd1, out1), (vr1, 1, null_u, 1, sd1, out1),
                         (vr1, 1, vk1, 1, null_d, out1), (vr1, 1, vk1, 1, sd1, null_d)]:
                init()
                expect_error(inst, lambda: f(c, *args), ["NULL"])
        else:
            f = inst.fmu.fmi3GetDirectionalDerivative
            c = inst.fmu.component
            for args in [(null_u, 1, vk1, 1, sd1, 1, out1, 1),
                         (vr1, 1, vk1, 1, null_d, 1, out1, 1),
                         (vr1, 1, vk1, 1, sd1, 1, null_d, 1)]:
                init()
                expect_error(inst, lambda: f(c, *args), ["NULL"])
            init()
            expect_error(inst, lambda: f(c, vr1, 1, vk1, 1, sd1, 2, out1, 1), ["sizes"])
            init()
            expect_error(inst, lambda: f(c, vr1, 1, vk1, 1, sd1, 1, out1, 3), ["sizes"])
        # and a valid call after a reset works again
        init()
        if version == 2:
            inst.fmu.newDiscreteStates()
        else:
            inst.fmu.updateDiscreteStates()
        assert np.isfinite(inst.dd([der0], [x0], [1.0])).all()
        # no unknowns / no knowns: nothing to do, no error
        assert inst.dd([], [x0], [1.0]).size == 0
        assert (inst.dd([der0], [], []) == 0).all()
    finally:
        inst.free()
