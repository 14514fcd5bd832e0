"""acausal.library.electrical.analog against closed-form solutions.

Every circuit is small enough to be solved by hand: RC, RL and RLC step responses, the ideal
diode in a half-wave rectifier and a peak detector (state events), OpAmp amplifiers (ideal
and limited), the EMF driving an inertia (speed, power balance, support reaction), switches,
controlled sources, the ideal transformer, sensors, temperature dependent resistors, sources,
and the parameter checks. The minimal reproducer of a compiler problem met while writing the
library (written with acausal.lang only) is at the end.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from acausal import Component, Experiment, Model, ModelError, Parameter, ParameterError, connect
from acausal.library.blocks.sources import BooleanStep, Constant
from acausal.library.electrical import analog
from acausal.library.electrical.analog import (CCC, CCV, VCC, VCV, Capacitor, Conductor,
                                               ConstantCurrent, ConstantVoltage,
                                               ControlledIdealClosingSwitch, CurrentSensor,
                                               Ground, IdealClosingSwitch, IdealDiode,
                                               IdealOpAmp, IdealOpAmp3Pin, IdealOpAmpLimited,
                                               IdealOpeningSwitch, IdealThyristor,
                                               IdealTransformer, Idle, Inductor, MultiSensor,
                                               OpAmp, PotentialSensor, PowerSensor,
                                               RampVoltage, Resistor, RotationalEMF, Short,
                                               SignalCurrent, SignalVoltage, SineVoltage,
                                               StepCurrent, StepVoltage, VoltageSensor)
from acausal.library.mechanics.rotational import Fixed, Inertia
from acausal.simulate import simulate


def series(model, source, *parts):
    """connect(source.p, first.p), then a.n to b.p along the chain of two-pin components."""
    connect(source.p, parts[0].p)
    for a, b in zip(parts, parts[1:]):
        connect(a.n, b.p)


# --- RC, RL, RLC ------------------------------------------------------------------------
class RC(Model):
    experiment = Experiment(stop_time=3.0, interval=0.01, tolerance=1e-8)
    V = Parameter(10.0)

    def build(self):
        self.source = StepVoltage(V=self.V, startTime=0.5)
        self.resistor = Resistor(R=2.0)
        self.capacitor = Capacitor(C=0.25, v={"fixed": True})
        self.ground = Ground()
        series(self, self.source, self.resistor, self.capacitor)
        connect(self.capacitor.n, self.ground.p)
        connect(self.source.n, self.ground.p)


def test_rc_step_response():
    res = simulate(RC)
    t = res.time
    tau = 2.0 * 0.25
    expected = np.where(t < 0.5, 0.0, 10.0 * (1 - np.exp(-(t - 0.5) / tau)))
    assert np.abs(res["capacitor.v"] - expected).max() < 1e-5
    # the current is the capacitor's charging current; the source supplies it
    assert np.allclose(res["resistor.i"], res["capacitor.i"], atol=1e-9)
    assert np.allclose(res["source.i"], -res["capacitor.i"], atol=1e-9)
    assert np.allclose(res["source.signalSource.y"], res["source.v"])
    # the resistor dissipates v*i
    assert np.allclose(res["resistor.LossPower"], res["resistor.v"] * res["resistor.i"])


def test_rc_parameter_change_without_recompiling():
    res = simulate(RC, parameters={"V": -4.0})
    assert res["capacitor.v"][-1] == pytest.approx(-4.0 * (1 - math.exp(-2.5 / 0.5)), rel=1e-5)


class RL(Model):
    experiment = Experiment(stop_time=1.0, interval=0.005, tolerance=1e-8)

    def build(self):
        self.source = ConstantVoltage(V=12.0)
        self.resistor = Resistor(R=4.0)
        self.inductor = Inductor(L=0.5, i={"fixed": True})
        self.ground = Ground()
        series(self, self.source, self.resistor, self.inductor)
        connect(self.inductor.n, self.ground.p)
        connect(self.source.n, self.ground.p)


def test_rl_step_response():
    res = simulate(RL)
    t = res.time
    expected = 12.0 / 4.0 * (1 - np.exp(-4.0 * t / 0.5))
    assert np.abs(res["inductor.i"] - expected).max() < 1e-5
    assert np.abs(res["inductor.v"] - 12.0 * np.exp(-4.0 * t / 0.5)).max() < 1e-4


class RLC(Model):
    experiment = Experiment(stop_time=2.0, interval=0.002, tolerance=1e-9)

    def build(self):
        self.source = StepVoltage(V=1.0)
        self.resistor = Resistor(R=1.0)
        self.inductor = Inductor(L=0.1, i={"fixed": True})
        self.capacitor = Capacitor(C=0.1, v={"fixed": True})
        self.ground = Ground()
        series(self, self.source, self.resistor, self.inductor, self.capacitor)
        connect(self.capacitor.n, self.ground.p)
        connect(self.source.n, self.ground.p)


def test_rlc_underdamped_step_response_and_energy():
    res = simulate(RLC)
    t = res.time
    R, L, C = 1.0, 0.1, 0.1
    a = R / (2 * L)
    wd = math.sqrt(1 / (L * C) - a ** 2)
    expected = 1 - np.exp(-a * t) * (np.cos(wd * t) + a / wd * np.sin(wd * t))
    assert np.abs(res["capacitor.v"] - expected).max() < 1e-5
    # energy balance: supplied = stored + dissipated
    supplied = np.trapezoid(-res["source.v"] * res["source.i"], t)
    dissipated = np.trapezoid(res["resistor.LossPower"], t)
    stored = 0.5 * L * res["inductor.i"][-1] ** 2 + 0.5 * C * res["capacitor.v"][-1] ** 2
    assert supplied == pytest.approx(stored + dissipated, rel=1e-4)


# --- diodes -------------------------------------------------------------------------------
class HalfWave(Model):
    experiment = Experiment(stop_time=0.1, interval=1e-4, tolerance=1e-8)

    def build(self):
        self.source = SineVoltage(V=10.0, f=50.0)
        self.diode = IdealDiode()
        self.load = Resistor(R=100.0)
        self.ground = Ground()
        series(self, self.source, self.diode, self.load)
        connect(self.load.n, self.ground.p)
        connect(self.source.n, self.ground.p)


def test_half_wave_rectifier_follows_the_ideal_characteristic_with_events():
    res = simulate(HalfWave)
    t = res.time
    u = 10.0 * np.sin(2 * math.pi * 50.0 * t)
    Ron, Goff, R = 1e-5, 1e-5, 100.0
    # exact piecewise linear solution: conducting R/(R + Ron), blocking R*Goff/(1 + R*Goff)
    exact = np.where(u >= 0, u * R / (R + Ron), u * R * Goff / (1 + R * Goff))
    assert np.abs(res["load.v"] - exact).max() < 1e-6
    # 5 periods: the diode switches twice per period (state events at the zero crossings)
    state_events = [e for e in res.events if "state" in e[1]]
    # nine crossings inside the run; the tenth is at the stop time itself and may be
    # located a rounding error before or after it
    assert len([e for e in state_events if e[0] < 0.1 - 1e-9]) == 9
    assert len(state_events) in (9, 10)
    for te, _ in state_events:
        assert min(abs(te - k * 0.01) for k in range(11)) < 1e-6
    off = res["diode.off"]
    assert set(np.unique(off)) == {0.0, 1.0}
    assert np.all(off[(u < -0.5)] == 1) and np.all(off[(u > 0.5)] == 0)
    assert np.allclose(res["diode.LossPower"], res["diode.v"] * res["diode.i"])


class PeakDetector(Model):
    experiment = Experiment(stop_time=0.1, interval=1e-4, tolerance=1e-8)

    def build(self):
        self.source = SineVoltage(V=10.0, f=50.0)
        self.diode = IdealDiode(Vknee=0.7, Goff=1e-9)
        self.resistor = Resistor(R=0.1)
        self.capacitor = Capacitor(C=1e-3, v={"fixed": True})
        self.ground = Ground()
        series(self, self.source, self.diode, self.resistor, self.capacitor)
        connect(self.capacitor.n, self.ground.p)
        connect(self.source.n, self.ground.p)


def test_peak_detector_holds_the_peak_minus_the_knee_voltage():
    res = simulate(PeakDetector)
    v = res["capacitor.v"]
    assert v.max() == pytest.approx(10.0 - 0.7, abs=0.02)
    # after the first peak the capacitor only leaks through Goff = 1e-9 S
    after = res.time > 0.01
    assert v[after].max() - v[after].min() < 0.02
    assert np.all(np.diff(v[res.time < 0.005]) >= -1e-9)


class ThyristorCircuit(Model):
    experiment = Experiment(stop_time=0.04, interval=1e-5, tolerance=1e-8)

    def build(self):
        self.source = SineVoltage(V=10.0, f=50.0)
        self.thyristor = IdealThyristor()
        self.load = Resistor(R=10.0)
        self.gate = BooleanStep(startTime=0.0025)
        self.ground = Ground()
        series(self, self.source, self.thyristor, self.load)
        connect(self.load.n, self.ground.p)
        connect(self.source.n, self.ground.p)
        connect(self.gate.y, self.thyristor.fire)


def test_thyristor_conducts_from_firing_until_the_current_reverses():
    res = simulate(ThyristorCircuit)
    t, i = res.time, res["load.i"]
    assert abs(i[t < 0.0024]).max() < 1e-4          # not fired yet: blocking
    on = (t > 0.003) & (t < 0.0095)
    assert np.allclose(i[on], np.sin(2 * math.pi * 50 * t[on]), atol=1e-4)
    assert abs(i[(t > 0.0105) & (t < 0.0195)]).max() < 1e-4   # reverse: blocking
    # fire stays true: it conducts again through the whole second positive half wave
    on2 = (t > 0.0205) & (t < 0.0295)
    assert np.allclose(i[on2], np.sin(2 * math.pi * 50 * t[on2]), atol=1e-4)


# --- operational amplifiers ----------------------------------------------------------------
class InvertingAmplifier(Model):
    experiment = Experiment(stop_time=1.0, interval=0.01)

    def build(self):
        self.source = SineVoltage(V=1.0, f=1.0)
        self.r1 = Resistor(R=1e3)
        self.r2 = Resistor(R=4.7e3)
        self.opAmp = IdealOpAmp3Pin()
        self.ground = Ground()
        self.vOut = VoltageSensor()
        series(self, self.source, self.r1, self.r2)
        connect(self.r1.n, self.opAmp.in_n)
        connect(self.r2.n, self.opAmp.out)
        connect(self.opAmp.in_p, self.ground.p)
        connect(self.source.n, self.ground.p)
        connect(self.vOut.p, self.opAmp.out)
        connect(self.vOut.n, self.ground.p)


def test_ideal_inverting_amplifier_gain():
    res = simulate(InvertingAmplifier)
    assert np.abs(res["vOut.v"] + 4.7 * res["source.v"]).max() < 1e-9
    assert np.abs(res["opAmp.in_n.v"]).max() < 1e-12      # virtual ground
    assert np.abs(res["opAmp.in_n.i"]).max() == 0.0


class NonInvertingAmplifier(Model):
    experiment = Experiment(stop_time=1.0, interval=0.01)

    def build(self):
        self.source = SineVoltage(V=0.5, f=2.0)
        self.opAmp = IdealOpAmp()
        self.rf = Resistor(R=9e3)
        self.rg = Resistor(R=1e3)
        self.ground = Ground()
        connect(self.source.p, self.opAmp.p1)       # v1 = p1.v - n1.v = 0
        connect(self.opAmp.n1, self.rg.p)
        connect(self.rg.n, self.ground.p)
        connect(self.opAmp.p2, self.rf.p)
        connect(self.rf.n, self.opAmp.n1)
        connect(self.opAmp.n2, self.ground.p)
        connect(self.source.n, self.ground.p)


def test_ideal_non_inverting_amplifier_gain():
    res = simulate(NonInvertingAmplifier)
    assert np.abs(res["opAmp.v2"] - 10.0 * res["source.v"]).max() < 1e-9
    assert np.abs(res["opAmp.i1"]).max() == 0.0


def _supplied(model, opamp):
    model.vMax = ConstantVoltage(V=15.0)
    model.vMin = ConstantVoltage(V=15.0)
    connect(model.vMax.p, opamp.VMax)
    connect(model.vMax.n, model.ground.p)
    connect(model.vMin.n, opamp.VMin)
    connect(model.vMin.p, model.ground.p)


class LimitedAmplifier(Model):
    """Inverting amplifier, gain -10, driven to +-50 V: the output saturates at +-15 V."""
    experiment = Experiment(stop_time=1.0, interval=1e-3, tolerance=1e-8)
    kind = Parameter("simple", choices=("simple", "ideal"))

    def build(self):
        self.source = SineVoltage(V=5.0, f=1.0)
        self.r1 = Resistor(R=1e3)
        self.r2 = Resistor(R=10e3)
        self.opAmp = OpAmp(Slope=1e6) if self.kind == "simple" else IdealOpAmpLimited()
        self.ground = Ground()
        series(self, self.source, self.r1, self.r2)
        connect(self.r1.n, self.opAmp.in_n)
        connect(self.r2.n, self.opAmp.out)
        connect(self.opAmp.in_p, self.ground.p)
        connect(self.source.n, self.ground.p)
        _supplied(self, self.opAmp)


@pytest.mark.parametrize("kind", ["simple", "ideal"])
def test_opamp_gain_and_saturation(kind):
    class Model_(LimitedAmplifier):
        pass
    Model_.kind = Parameter(kind, choices=("simple", "ideal"))
    res = simulate(Model_)
    u, y = res["source.v"], res["opAmp.out.v"]
    linear = np.abs(u) < 1.2
    tol = 2e-3 if kind == "simple" else 1e-9
    assert np.abs(y[linear] + 10 * u[linear]).max() < tol
    assert y.max() == pytest.approx(15.0, abs=1e-3)
    assert y.min() == pytest.approx(-15.0, abs=1e-3)
    assert np.all(np.abs(y) <= 15.0 + 1e-9)
    # the supply pins and inputs take no current
    assert np.abs(res["opAmp.VMax.i"]).max() == 0.0
    assert np.abs(res["opAmp.in_p.i"]).max() == 0.0


# --- EMF -----------------------------------------------------------------------------------
class Motor(Model):
    """A voltage source through a resistor feeds an EMF that accelerates an inertia."""
    experiment = Experiment(stop_time=2.0, interval=0.002, tolerance=1e-9)
    useSupport = Parameter(False)

    def build(self):
        self.source = ConstantVoltage(V=10.0)
        self.resistor = Resistor(R=2.0)
        self.emf = RotationalEMF(k=0.5, useSupport=self.useSupport)
        self.inertia = Inertia(J=0.1, phi={"fixed": True, "start": 0.0},
                               w={"fixed": True, "start": 0.0})
        self.ground = Ground()
        series(self, self.source, self.resistor, self.emf)
        connect(self.emf.n, self.ground.p)
        connect(self.source.n, self.ground.p)
        connect(self.emf.flange, self.inertia.flange_a)
        if self.useSupport:
            self.housing = Fixed()
            connect(self.emf.support, self.housing.flange)


@pytest.mark.parametrize("use_support", [False, True])
def test_emf_speed_and_power_balance(use_support):
    class M(Motor):
        pass
    M.useSupport = Parameter(use_support)
    res = simulate(M)
    t = res.time
    V, R, k, J = 10.0, 2.0, 0.5, 0.1
    w = V / k * (1 - np.exp(-t * k ** 2 / (R * J)))
    assert np.abs(res["inertia.w"] - w).max() < 1e-5
    assert np.allclose(res["emf.v"], k * res["emf.w"], atol=1e-9)
    assert np.allclose(res["emf.tauElectrical"], k * res["emf.i"], atol=1e-9)
    # what enters electrically leaves at the flange
    p_el = res["emf.v"] * res["emf.i"]
    p_mech = res["emf.w"] * res["emf.flange.tau"]
    assert np.abs(p_el + p_mech).max() < 1e-8
    assert p_el.max() > 1.0
    if use_support:
        assert np.allclose(res["emf.support.tau"], -res["emf.tau"], atol=1e-9)
        # the housing takes the reaction: its flange torque balances the support's
        assert np.allclose(res["housing.flange.tau"], res["emf.tau"], atol=1e-9)


def test_emf_is_the_msl3_name_of_rotational_emf():
    assert issubclass(analog.EMF, RotationalEMF)


# --- switches ---------------------------------------------------------------------------------
class SwitchedRC(Model):
    experiment = Experiment(stop_time=2.0, interval=0.002, tolerance=1e-9)

    def build(self):
        self.source = ConstantVoltage(V=5.0)
        self.switch = IdealClosingSwitch()
        self.resistor = Resistor(R=1.0)
        self.capacitor = Capacitor(C=0.2, v={"fixed": True})
        self.closer = BooleanStep(startTime=0.5)
        self.ground = Ground()
        series(self, self.source, self.switch, self.resistor, self.capacitor)
        connect(self.capacitor.n, self.ground.p)
        connect(self.source.n, self.ground.p)
        connect(self.closer.y, self.switch.control)


def test_closing_switch_starts_the_charge():
    res = simulate(SwitchedRC)
    t, v = res.time, res["capacitor.v"]
    Ron, Goff, R, C = 1e-5, 1e-5, 1.0, 0.2
    # open: the switch conductance Goff leaks a tiny charge in
    assert abs(v[t < 0.5]).max() < 5 * Goff * 0.5 / C
    v05 = np.interp(0.5, t, v)
    tau = (R + Ron) * C
    expected = 5.0 - (5.0 - v05) * np.exp(-(t - 0.5) / tau)
    assert np.abs(v[t > 0.5] - expected[t > 0.5]).max() < 1e-5
    assert res["switch.off"][0] == 1 and res["switch.off"][-1] == 0


class OpeningSwitch(Model):
    experiment = Experiment(stop_time=1.0, interval=0.01)

    def build(self):
        self.source = ConstantVoltage(V=1.0)
        self.switch = IdealOpeningSwitch(Ron=0.0, Goff=0.0)
        self.resistor = Resistor(R=1.0)
        self.opener = BooleanStep(startTime=0.5)
        self.ground = Ground()
        series(self, self.source, self.switch, self.resistor)
        connect(self.resistor.n, self.ground.p)
        connect(self.source.n, self.ground.p)
        connect(self.opener.y, self.switch.control)


def test_opening_switch_with_ideal_on_and_off_values():
    res = simulate(OpeningSwitch)
    t, i = res.time, res["resistor.i"]
    assert np.allclose(i[t < 0.5], 1.0) and np.allclose(i[t > 0.5], 0.0)
    assert np.allclose(res["switch.v"][t > 0.5], 1.0)


class PinControlledSwitch(Model):
    experiment = Experiment(stop_time=1.0, interval=0.001, tolerance=1e-8)

    def build(self):
        self.source = ConstantVoltage(V=2.0)
        self.switch = ControlledIdealClosingSwitch(level=0.5)
        self.resistor = Resistor(R=1.0)
        self.control = RampVoltage(V=1.0, duration=1.0)
        self.ground = Ground()
        series(self, self.source, self.switch, self.resistor)
        connect(self.resistor.n, self.ground.p)
        connect(self.source.n, self.ground.p)
        connect(self.control.p, self.switch.control)
        connect(self.control.n, self.ground.p)


def test_pin_controlled_switch_closes_when_the_control_crosses_the_level():
    res = simulate(PinControlledSwitch)
    t, i = res.time, res["resistor.i"]
    assert abs(i[t < 0.499]).max() < 1e-4
    assert np.allclose(i[t > 0.501], 2.0 / (1.0 + 1e-5), rtol=1e-9)
    # the crossing depends on time only (a ramp), so it is found as a time event
    assert any(abs(te - 0.5) < 1e-9 for te, _ in res.events)
    assert np.abs(res["switch.control.i"]).max() == 0.0


# --- controlled sources, transformer, short and idle ------------------------------------------
class Controlled(Model):
    """Each controlled source drives a 10 Ohm load from port 2; the voltage controlled ones
    see 2 V on port 1, the current controlled ones 1.5 A through port 1."""
    experiment = Experiment(stop_time=1.0, interval=0.1)

    def build(self):
        self.ground = Ground()
        self.vcv = VCV(gain=3.0)
        self.vcc = VCC(transConductance=0.5)
        self.ccv = CCV(transResistance=4.0)
        self.ccc = CCC(gain=2.0)
        self.u = ConstantVoltage(V=2.0)
        self.iv = ConstantCurrent(I=1.5)
        self.ic = ConstantCurrent(I=1.5)
        self.loads = [Resistor(R=10.0) for _ in range(4)]
        for k, c in enumerate((self.vcv, self.vcc, self.ccv, self.ccc)):
            connect(c.n1, self.ground.p)
            connect(c.n2, self.ground.p)
            connect(c.p2, self.loads[k].p)
            connect(self.loads[k].n, self.ground.p)
        connect(self.u.p, self.vcv.p1)
        connect(self.u.p, self.vcc.p1)
        connect(self.u.n, self.ground.p)
        for src, c in ((self.iv, self.ccv), (self.ic, self.ccc)):
            connect(src.p, self.ground.p)
            connect(src.n, c.p1)


def test_controlled_sources():
    res = simulate(Controlled)
    assert res["vcv.v2"][-1] == pytest.approx(6.0)
    assert res["vcv.i1"][-1] == 0.0
    assert res["vcc.i2"][-1] == pytest.approx(1.0)
    assert res["loads[2].v"][-1] == pytest.approx(-10.0)
    assert res["ccv.i1"][-1] == pytest.approx(1.5)
    assert res["ccv.v1"][-1] == pytest.approx(0.0)
    assert res["ccv.v2"][-1] == pytest.approx(6.0)
    assert res["ccc.i2"][-1] == pytest.approx(3.0)
    assert res["loads[4].v"][-1] == pytest.approx(-30.0)


class ShortAndIdle(Model):
    experiment = Experiment(stop_time=1.0, interval=0.5)

    def build(self):
        self.source = ConstantVoltage(V=1.0)
        self.short = Short()
        self.idle = Idle()
        self.r1 = Resistor(R=2.0)
        self.r2 = Resistor(R=2.0)
        self.ground = Ground()
        series(self, self.source, self.short, self.r1)
        connect(self.r1.n, self.ground.p)
        connect(self.source.n, self.ground.p)
        connect(self.idle.p, self.source.p)
        connect(self.idle.n, self.r2.p)
        connect(self.r2.n, self.ground.p)


def test_short_and_idle_branches():
    res = simulate(ShortAndIdle)
    assert res["short.v"][-1] == 0.0 and res["short.i"][-1] == pytest.approx(0.5)
    assert res["idle.i"][-1] == 0.0 and res["idle.v"][-1] == pytest.approx(1.0)


class Transformer(Model):
    experiment = Experiment(stop_time=0.04, interval=1e-4, tolerance=1e-9)
    considerMagnetization = Parameter(False)

    def build(self):
        self.source = SineVoltage(V=230 * math.sqrt(2), f=50.0)
        self.transformer = IdealTransformer(n=10.0,
                                            considerMagnetization=self.considerMagnetization,
                                            Lm1=1.0, psim1={"fixed": True, "start": 0.0}
                                            if self.considerMagnetization else {})
        self.load = Resistor(R=2.0)
        self.ground = Ground()
        self.ground2 = Ground()
        connect(self.source.p, self.transformer.p1)
        connect(self.source.n, self.transformer.n1)
        connect(self.source.n, self.ground.p)
        connect(self.transformer.p2, self.load.p)
        connect(self.load.n, self.transformer.n2)
        connect(self.transformer.n2, self.ground2.p)


@pytest.mark.parametrize("magnetization", [False, True])
def test_ideal_transformer(magnetization):
    class T(Transformer):
        pass
    T.considerMagnetization = Parameter(magnetization)
    res = simulate(T)
    assert np.allclose(res["transformer.v1"], 10 * res["transformer.v2"], atol=1e-9)
    im1 = res["transformer.i1"] + res["transformer.i2"] / 10
    if magnetization:
        # v1 = Lm1*der(im1): the magnetizing current is the integral of the voltage
        t = res.time
        u = 230 * math.sqrt(2)
        expected = u / (2 * math.pi * 50) * (1 - np.cos(2 * math.pi * 50 * t))
        assert np.abs(im1 - expected).max() < 1e-5
    else:
        assert np.abs(im1).max() < 1e-9
    # power: primary = secondary (+ magnetization)
    p2 = res["load.LossPower"]
    assert p2.max() == pytest.approx((23 * math.sqrt(2)) ** 2 / 2.0, rel=1e-3)


# --- sensors, sources, temperature ------------------------------------------------------------
class Measured(Model):
    experiment = Experiment(stop_time=1.0, interval=0.01)

    def build(self):
        self.source = SineVoltage(V=3.0, f=2.0, offset=1.0, startTime=0.1)
        self.resistor = Resistor(R=5.0, alpha=0.004, T_ref=293.15, T=343.15)
        self.ground = Ground()
        self.currentSensor = CurrentSensor()
        self.voltageSensor = VoltageSensor()
        self.powerSensor = PowerSensor()
        self.potentialSensor = PotentialSensor()
        self.multiSensor = MultiSensor()
        connect(self.source.p, self.currentSensor.p)
        connect(self.currentSensor.n, self.powerSensor.pc)
        connect(self.powerSensor.nc, self.multiSensor.pc)
        connect(self.multiSensor.nc, self.resistor.p)
        connect(self.resistor.n, self.ground.p)
        connect(self.source.n, self.ground.p)
        for s in (self.voltageSensor, ):
            connect(s.p, self.resistor.p)
            connect(s.n, self.resistor.n)
        connect(self.powerSensor.pv, self.resistor.p)
        connect(self.powerSensor.nv, self.resistor.n)
        connect(self.multiSensor.pv, self.resistor.p)
        connect(self.multiSensor.nv, self.resistor.n)
        connect(self.potentialSensor.p, self.resistor.p)


def test_sensors_sources_and_temperature_dependence():
    res = simulate(Measured)
    t = res.time
    u = 1.0 + np.where(t < 0.1, 0.0, 3.0 * np.sin(2 * math.pi * 2.0 * (t - 0.1)))
    R = 5.0 * (1 + 0.004 * 50.0)
    assert np.allclose(res["resistor.R_actual"], R)
    assert np.allclose(res["voltageSensor.v"], u, atol=1e-9)
    assert np.allclose(res["potentialSensor.phi"], u, atol=1e-9)
    assert np.allclose(res["currentSensor.i"], u / R, atol=1e-9)
    assert np.allclose(res["powerSensor.power"], u ** 2 / R, atol=1e-9)
    assert np.allclose(res["multiSensor.power"], res["powerSensor.power"], atol=1e-9)
    assert np.allclose(res["multiSensor.i"], res["currentSensor.i"], atol=1e-12)
    assert np.allclose(res["resistor.LossPower"], u ** 2 / R, atol=1e-9)


class SignalDriven(Model):
    experiment = Experiment(stop_time=1.0, interval=0.01)

    def build(self):
        self.k = Constant(k=2.0)
        self.current = SignalCurrent()
        self.voltage = SignalVoltage()
        self.step = StepCurrent(I=1.0, startTime=0.5)
        self.conductor = Conductor(G=4.0)
        self.resistor = Resistor(R=3.0)
        self.ground = Ground()
        connect(self.k.y, self.current.i)
        connect(self.k.y, self.voltage.v)
        connect(self.current.p, self.ground.p)
        connect(self.current.n, self.conductor.p)
        connect(self.step.p, self.ground.p)
        connect(self.step.n, self.conductor.p)
        connect(self.conductor.n, self.ground.p)
        connect(self.voltage.p, self.resistor.p)
        connect(self.voltage.n, self.ground.p)
        connect(self.resistor.n, self.ground.p)


def test_signal_and_step_sources():
    res = simulate(SignalDriven)
    t = res.time
    away = np.abs(t - 0.5) > 1e-9
    assert np.allclose(res["conductor.v"][away], np.where(t < 0.5, 2.0, 3.0)[away] / 4.0)
    # the source delivers the power: its current (p to n inside) is negative
    assert np.allclose(res["voltage.i"], -2.0 / 3.0)
    assert np.allclose(res["current.v"], -res["conductor.v"])


# --- parameter checks ---------------------------------------------------------------------
def _one(component_factory, stop=0.1):
    class One(Model):
        experiment = Experiment(stop_time=stop, interval=stop / 10)

        def build(self):
            self.source = ConstantVoltage(V=1.0)
            self.dut = component_factory()
            self.r = Resistor(R=1.0)
            self.ground = Ground()
            connect(self.source.p, self.dut.p)
            connect(self.dut.n, self.r.p)
            connect(self.r.n, self.ground.p)
            connect(self.source.n, self.ground.p)
    return One


@pytest.mark.parametrize("factory, name, fragment", [
    (lambda: Resistor(R=0.0), "dut.R", "Ideal.Short"),
    (lambda: Conductor(G=0.0), "dut.G", "Ideal.Idle"),
    (lambda: Capacitor(C=0.0), "dut.C", "must be > 0"),
    (lambda: Capacitor(C=-1e-6), "dut.C", "must be > 0"),
    (lambda: Inductor(L=0.0), "dut.L", "must be > 0"),
    (lambda: Inductor(L=-1.0), "dut.L", "must be > 0"),
    (lambda: Resistor(alpha=-0.1, T=320.0), "dut.alpha", "temperature outside scope"),
    (lambda: IdealDiode(Ron=-1.0), "dut.Ron", ">= 0"),
    (lambda: IdealClosingSwitch(Goff=-1e-3), "dut.Goff", ">= 0"),
    (lambda: RampVoltage(duration=0.0), "dut.duration", ">= 1e-60"),
])
def test_invalid_parameters_name_the_component(factory, name, fragment):
    with pytest.raises(ParameterError) as err:
        simulate(_one(factory))
    assert name in str(err.value) and fragment in str(err.value)


def test_invalid_parameter_at_simulation_time():
    with pytest.raises(ParameterError, match=r"capacitor\.C"):
        simulate(RC, parameters={"capacitor.C": -1.0})
    with pytest.raises(ParameterError, match=r"resistor\.R "):
        simulate(RC, parameters={"resistor.R": 0.0})


def test_transformer_ratio_must_not_be_zero():
    class T(Transformer):
        pass
    T.considerMagnetization = Parameter(False)
    with pytest.raises(ParameterError, match=r"transformer\.n .*must not be zero"):
        simulate(T, parameters={"transformer.n": 0.0})


def test_heat_port_is_not_available():
    with pytest.raises(ModelError, match="useHeatPort=true is not available"):
        simulate(_one(lambda: Resistor(useHeatPort=True)))


def test_unknown_modifier_is_reported():
    with pytest.raises(ModelError, match="did you mean R"):
        simulate(_one(lambda: Resistor(RR=1.0)))


# --- reproducer of a compiler problem ---------------------------------------------------------
ZERO_COEFFICIENT_BUG = (
    "compiler (sort_tear.solve_for): an equation is solved explicitly for a variable whose "
    "coefficient is a parameter (v = R*i solved as i = v/R) although the parameter's value is "
    "0; the torn loop then returns NaN and the simulation reports status 'ok' "
    "(Analog.Basic.Resistor and Conductor therefore reject R = 0 and G = 0)")


def test_repro_division_by_a_zero_parameter_coefficient():
    from acausal import Connector, Flow, Potential, Variable

    class P(Connector):
        v = Potential()
        i = Flow()

    class Port(Component):
        p = P()
        n = P()
        v = Variable()
        i = Variable()

        def equations(self):
            return [self.v == self.p.v - self.n.v, 0 == self.p.i + self.n.i,
                    self.i == self.p.i]

    class Res(Port):
        R = Parameter(1.0)

        def equations(self):
            return super().equations() + [self.v == self.R * self.i]

    class Src(Port):
        def equations(self):
            return super().equations() + [self.i == 1.0]

    class Gnd(Component):
        p = P()

        def equations(self):
            return [self.p.v == 0]

    class Parallel(Model):
        """1 A into a zero resistor in parallel with 2 Ohm: all current in the short."""
        experiment = Experiment(stop_time=1.0, interval=0.5)

        def build(self):
            self.src, self.r1, self.r2, self.g = Src(), Res(R=0.0), Res(R=2.0), Gnd()
            connect(self.src.n, self.r1.p)
            connect(self.src.n, self.r2.p)
            connect(self.r1.n, self.g.p)
            connect(self.r2.n, self.g.p)
            connect(self.src.p, self.g.p)

    res = simulate(Parallel)
    assert res["r1.i"][-1] == pytest.approx(1.0)
    assert res["r2.i"][-1] == pytest.approx(0.0)
