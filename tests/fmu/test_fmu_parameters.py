"""Parameters in FMUs: a parameter set through fmpy's start_values changes the result as it
does in-process (bound parameters recomputed, initial equations with parameters honoured);
invalid values (declared min/max/nonzero, a component's validate()) are rejected with an
error; calculated parameters and constants cannot be set; fixed parameters cannot change
after initialisation; a tunable parameter changed between co-simulation steps takes effect;
start values of states are start values of the FMU."""
from __future__ import annotations

import numpy as np
import pytest
from fmpy import read_model_description

from acausal.result.compare import compare
from acausal.simulate import simulate
from fmu_helpers import (KIND_IDS, KINDS, SimulationFailed, load_msl_model, ok,
                         simulate_fresh_many, to_result)
from fmu_models import BouncingBall, BoundParameters, InputLag

OSC = ["osc.s", "osc.v", "osc.d"]


@pytest.mark.parametrize("params", [{"c": 10.0, "zeta": 0.3}, {"s0": -0.5, "m": 2.0}],
                         ids=["bound", "initial-equation"])
def test_parameter_changes_the_result_as_in_process(params, build_fmu, tmp_path):
    ref = simulate(BoundParameters, parameters=params)
    default = simulate(BoundParameters)
    fmus = [build_fmu("BoundParameters", BoundParameters, *k) for k in KINDS]
    jobs = [dict(fmu=f, output=OSC, start_values=params, output_interval=0.003) for f in fmus]
    for kind, arr in zip(KIND_IDS, simulate_fresh_many(jobs, tmp_path)):
        res = to_result(ok(arr), OSC)
        report = compare(ref, res, rel=2e-3, signals=OSC)
        assert report.passed, f"{kind}:\n{report}"
        assert not compare(default, res, rel=2e-3, signals=OSC).passed, kind


def test_msl_parameter_change_as_in_process(build_fmu, tmp_path):
    model = load_msl_model("PID_Controller")
    params = {"driveAngle": 1.0, "PI.Ti": 0.2}
    signals = ["inertia1.w", "PI.I.y", "spring.phi_rel"]
    ref = simulate(model, parameters=params)
    jobs = [dict(fmu=build_fmu("PID_Controller", model, *k), output=signals,
                 start_values=params, output_interval=0.0008) for k in KINDS]
    for kind, arr in zip(KIND_IDS, simulate_fresh_many(jobs, tmp_path)):
        report = compare(ref, to_result(ok(arr), signals), rel=2e-3, signals=signals)
        assert report.passed, f"{kind}:\n{report}"


@pytest.mark.parametrize("params,message", [
    ({"zeta": 3.0}, "zeta <= 2"),            # declared max
    ({"m": 0.0}, "m != 0"),                  # declared nonzero
    ({"c": -1.0}, "c >= 0"),                 # declared min
])
def test_invalid_values_are_rejected(params, message, build_fmu, tmp_path):
    jobs = [dict(fmu=build_fmu("BoundParameters", BoundParameters, *k), output=OSC,
                 start_values=params, logger=None) for k in KINDS]
    for kind, r in zip(KIND_IDS, simulate_fresh_many(jobs, tmp_path)):
        assert isinstance(r, SimulationFailed), kind
        assert "status 3" in str(r), (kind, str(r))


def test_validate_checks_are_compiled_into_the_fmu(build_fmu):
    """LimPID.validate() requires Ti > 0 (integral part) and yMax >= yMin: traced at export
    into checks of the FMU; values that fail them are rejected when they are used (leaving
    Initialization Mode), so that values set one by one may pass through invalid
    combinations."""
    from fmpy import extract
    from fmpy.fmi2 import FMU2Slave
    from fmpy.fmi1 import FMICallException
    model = load_msl_model("PID_Controller")
    fmu = build_fmu("PID_Controller", model, 2, "cs")
    md = read_model_description(str(fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    folder = extract(str(fmu))
    for name, value in [("PI.Ti", -0.1), ("PI.yMax", -20.0), ("PI.k", 0.0)]:
        s = FMU2Slave(guid=md.guid, unzipDirectory=folder,
                      modelIdentifier=md.coSimulation.modelIdentifier)
        s.instantiate()
        s.setReal([vr[name]], [value])     # checked where the values are used:
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        with pytest.raises(FMICallException):
            s.exitInitializationMode()
        s.freeInstance()
    # an accepted value still works
    s = FMU2Slave(guid=md.guid, unzipDirectory=folder,
                  modelIdentifier=md.coSimulation.modelIdentifier)
    s.instantiate()
    s.setReal([vr["PI.Ti"]], [0.3])
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    s.doStep(0.0, 0.01)
    s.terminate()
    s.freeInstance()


def test_variabilities(build_fmu):
    md = read_model_description(str(build_fmu("BoundParameters", BoundParameters, 2, "me")))
    v = {x.name: x for x in md.modelVariables}
    # s0 enters only the initial equation: fixed; c and m enter the dynamics: tunable
    assert (v["s0"].causality, v["s0"].variability) == ("parameter", "fixed")
    assert (v["c"].causality, v["c"].variability) == ("parameter", "tunable")
    assert (v["zeta"].causality, v["zeta"].variability) == ("parameter", "tunable")
    # osc.d = 2 zeta sqrt(c m): a calculated parameter depending on them
    assert v["osc.d"].causality == "calculatedParameter"
    init = {u.variable.name: sorted(d.name for d in u.dependencies) for u in md.initialUnknowns}
    assert init["osc.d"] == ["c", "m", "zeta"]
    assert v["osc.s"].initial == "calculated" and "s0" in init["osc.s"]
    assert v["osc.v"].initial == "exact" and float(v["osc.v"].start) == 0.0
    pid = read_model_description(str(build_fmu("PID_Controller",
                                               load_msl_model("PID_Controller"), 2, "me")))
    pv = {x.name: x for x in pid.modelVariables}
    # PI.Td enters no equation of a PI controller: a constant, not a parameter
    assert (pv["PI.Td"].causality, pv["PI.Td"].variability) == ("local", "constant")
    # xi_start is a start value (initialisation only)
    assert pv["PI.xi_start"].variability == "fixed"


def _slave(fmu):
    from fmpy import extract
    from fmpy.fmi2 import FMU2Slave
    md = read_model_description(str(fmu))
    s = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(fmu)),
                  modelIdentifier=md.coSimulation.modelIdentifier)
    return md, {v.name: v.valueReference for v in md.modelVariables}, s


def test_tunable_parameter_between_steps_and_fixed_rejected(build_fmu):
    """InputLag with u = 1 (gain k applies): x = k (1 - exp(-t/T)); k changes from 2 to 3 at
    t = 0.5, then x = 3 + (x(0.5) - 3) exp(-(t - 0.5)/T). T is tunable too, but the start
    value of x cannot change after initialisation."""
    from fmpy.fmi1 import FMICallException
    md, vr, s = _slave(build_fmu("InputLag", InputLag, 2, "cs"))
    s.instantiate()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.setReal([vr["u"]], [1.0])
    s.exitInitializationMode()
    t, h, T = 0.0, 0.01, 0.2
    xs = []
    while t < 1.0 - 1e-9:
        if abs(t - 0.5) < 1e-9:
            s.setReal([vr["k"]], [3.0])
        s.doStep(t, h)
        t += h
        xs.append((t, s.getReal([vr["x"]])[0]))
    t_arr, x_arr = np.array(xs).T
    x05 = 2 * (1 - np.exp(-0.5 / T))
    expect = np.where(t_arr <= 0.5 + 1e-9, 2 * (1 - np.exp(-t_arr / T)),
                      3 + (x05 - 3) * np.exp(-(t_arr - 0.5) / T))
    assert np.max(np.abs(x_arr - expect)) < 1e-5
    with pytest.raises(FMICallException):
        s.setReal([vr["x"]], [0.0])          # a start value after initialisation
    s.freeInstance()
    md, vr, s = _slave(build_fmu("BoundParameters", BoundParameters, 2, "cs"))
    s.instantiate()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    s.doStep(0.0, 0.01)
    with pytest.raises(FMICallException):
        s.setReal([vr["s0"]], [1.0])         # fixed: enters the initialisation only
    s.freeInstance()
    md, vr, s = _slave(build_fmu("BoundParameters", BoundParameters, 2, "cs"))
    s.instantiate()
    with pytest.raises(FMICallException):
        s.setReal([vr["osc.d"]], [1.0])      # calculated parameter
    s.freeInstance()


def test_state_start_value_is_settable(build_fmu, tmp_path):
    jobs = [dict(fmu=build_fmu("BouncingBall", BouncingBall, *k), output=["h", "v"],
                 start_values={"h": 2.0}, output_interval=0.005) for k in KINDS]
    g = 9.81
    t1 = np.sqrt(2 * 2.0 / g)
    for kind, arr in zip(KIND_IDS, simulate_fresh_many(jobs, tmp_path)):
        arr = ok(arr)
        t = arr["time"]
        before = t < t1 - 0.01
        assert np.allclose(arr["h"][before], 2.0 - g * t[before] ** 2 / 2, atol=1e-6), kind


def test_checks_with_branches(build_fmu, tmp_path):
    """Drop.validate(): V > 0 needs I > 0; V < 0 is invalid. The defaults (V = 0, I = 0)
    take one branch; V = 1, I = 0.5 another that is valid (accepted, result as in-process);
    V = 1, I = 0 and V = -1 end in an error (rejected with the check's message)."""
    from fmu_models import CheckedDrop
    good = {"drop.V": 1.0, "drop.I": 0.5}
    ref = simulate(CheckedDrop, parameters=good)
    jobs = [dict(fmu=build_fmu("CheckedDrop", CheckedDrop, *k), output=["drop.y"],
                 start_values=good, output_interval=0.01) for k in KINDS]
    for kind, arr in zip(KIND_IDS, simulate_fresh_many(jobs, tmp_path)):
        report = compare(ref, to_result(ok(arr), ["drop.y"]), rel=2e-3, signals=["drop.y"])
        assert report.passed, f"{kind}:\n{report}"
    jobs = [dict(fmu=build_fmu("CheckedDrop", CheckedDrop, 2, "cs"), output=["drop.y"],
                 start_values=bad) for bad in ({"drop.V": 1.0}, {"drop.V": -1.0})]
    for r in simulate_fresh_many(jobs, tmp_path):
        assert isinstance(r, SimulationFailed) and "fmi2ExitInitializationMode" in str(r)


def test_export_keeps_start_values_settable():
    """The FMU's initial system is the compiler's, rebuilt with symbolic start values; the
    export reports when it had to fall back to the compiled one (start values fixed)."""
    from acausal.fmu import export_fmu
    import tempfile
    from fmu_models import Hysteresis
    with tempfile.TemporaryDirectory() as d:
        for model in (load_msl_model("PID_Controller"), Hysteresis, BoundParameters):
            info = export_fmu(model, f"{d}/m.fmu", 2, "me", info=True)
            assert not any("not settable" in w for w in info.warnings), info.warnings


def _messages_of_rejection(fmu, values):
    """Set `values` before initialisation, initialise; the FMU's log messages."""
    from fmpy import extract
    from fmpy.fmi1 import FMICallException
    from fmpy.fmi2 import (FMU2Slave, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE,
                           fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE)
    from ctypes import cast, c_void_p
    md = read_model_description(str(fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    messages = []
    cb = fmi2CallbackFunctions()
    cb.logger = fmi2CallbackLoggerTYPE(
        lambda env, name, status, cat, msg: messages.append(msg.decode()))
    cb.allocateMemory = cast(None, fmi2CallbackAllocateMemoryTYPE)
    cb.freeMemory = cast(None, fmi2CallbackFreeMemoryTYPE)
    s = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(fmu)),
                  modelIdentifier=md.coSimulation.modelIdentifier)
    s.instantiate(callbacks=cb)
    s.setReal([vr[n] for n in values], list(values.values()))
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    with pytest.raises(FMICallException):
        s.exitInitializationMode()
    s.freeInstance()
    return " | ".join(messages)


def test_rejections_name_the_check(build_fmu):
    from fmu_models import CheckedDrop
    fmu = build_fmu("CheckedDrop", CheckedDrop, 2, "cs")
    assert "drop.I must be > 0 when V > 0" in _messages_of_rejection(fmu, {"drop.V": 1.0})
    assert "drop.V must be >= 0" in _messages_of_rejection(fmu, {"drop.V": -1.0})
    fmu = build_fmu("BoundParameters", BoundParameters, 2, "cs")
    assert "zeta <= 2" in _messages_of_rejection(fmu, {"zeta": 3.0})
    pid = build_fmu("PID_Controller", load_msl_model("PID_Controller"), 2, "cs")
    assert "PI.yMax must be >= yMin" in _messages_of_rejection(pid, {"PI.yMax": -20.0})


def test_structural_parameters_are_constants(build_fmu):
    from fmpy.fmi1 import FMICallException
    for kind in [(2, "cs"), (3, "me")]:
        fmu = build_fmu("PID_Controller", load_msl_model("PID_Controller"), *kind)
        md = read_model_description(str(fmu))
        v = {x.name: x for x in md.modelVariables}
        for name, typ, start in [("PI.controllerType", "String", "PI"),
                                 ("torque.useSupport", "Boolean", False),
                                 ("kinematicPTP.nout", "Int32" if kind[0] == 3 else "Integer",
                                  1)]:
            assert (v[name].type, v[name].causality, v[name].variability) == \
                (typ, "local", "constant"), name
            assert v[name].start == start or str(v[name].start).lower() == str(start).lower()
    md, vr, s = _slave(build_fmu("PID_Controller", load_msl_model("PID_Controller"), 2, "cs"))
    s.instantiate()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    assert s.getString([vr["PI.controllerType"]]) == [b"PI"] or \
        s.getString([vr["PI.controllerType"]]) == ["PI"]
    assert s.getBoolean([vr["torque.useSupport"]]) == [False]
    assert s.getInteger([vr["kinematicPTP.nout"]]) == [1]
    with pytest.raises(FMICallException):
        s.setBoolean([vr["torque.useSupport"]], [True])
    s.freeInstance()


def test_tunable_parameter_in_event_mode_model_exchange(build_fmu):
    """The same change of k through Model Exchange: set in Event Mode at t = 0.5, taken by
    fmi2NewDiscreteStates; a fixed-step Runge-Kutta loop on fmi2GetDerivatives."""
    from ctypes import c_double
    from fmpy import extract
    from fmpy.fmi2 import FMU2Model
    fmu = build_fmu("InputLag", InputLag, 2, "me")
    md = read_model_description(str(fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    m = FMU2Model(guid=md.guid, unzipDirectory=extract(str(fmu)),
                  modelIdentifier=md.modelExchange.modelIdentifier)
    m.instantiate()
    m.setupExperiment(startTime=0.0)
    m.enterInitializationMode()
    m.setReal([vr["u"]], [1.0])
    m.exitInitializationMode()
    m.newDiscreteStates()
    m.enterContinuousTimeMode()
    x = (c_double * 1)()
    dx = (c_double * 1)()

    def f(t, xv):
        m.setTime(t)
        x[0] = xv
        m.fmi2SetContinuousStates(m.component, x, 1)
        m.fmi2GetDerivatives(m.component, dx, 1)
        return dx[0]

    m.fmi2GetContinuousStates(m.component, x, 1)
    xv, t, h, T = x[0], 0.0, 1e-3, 0.2
    out = []
    for k in range(1000):
        if k == 500:
            m.enterEventMode()
            m.setReal([vr["k"]], [3.0])
            m.newDiscreteStates()
            m.enterContinuousTimeMode()
        k1 = f(t, xv)
        k2 = f(t + h / 2, xv + h / 2 * k1)
        k3 = f(t + h / 2, xv + h / 2 * k2)
        k4 = f(t + h, xv + h * k3)
        xv += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        t += h
        out.append((t, xv))
    t_arr, x_arr = np.array(out).T
    x05 = 2 * (1 - np.exp(-0.5 / T))
    expect = np.where(t_arr <= 0.5 + 1e-9, 2 * (1 - np.exp(-t_arr / T)),
                      3 + (x05 - 3) * np.exp(-(t_arr - 0.5) / T))
    assert np.max(np.abs(x_arr - expect)) < 1e-6
