"""acausal.library.mechanics.translational against closed-form solutions.

A mass under a constant force, a mass-spring-damper (underdamped closed form), the energy of
an undamped mass-spring over one period, a rod between two masses, a force source mounted on
a free housing (momentum), the sensors and the prescribed-motion sources, parameter errors.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from acausal import Experiment, Model, ModelError, ParameterError, connect
from acausal.library.blocks.sources import Constant, Sine
from acausal.library.mechanics import translational as tr
from acausal.library.mechanics.translational import (Accelerate, ConstantForce, Damper, Fixed,
                                                     Force, ForceSensor, Mass, Position,
                                                     PositionSensor, PowerSensor,
                                                     RelPositionSensor, RelSpeedSensor, Rod,
                                                     Speed, SpeedSensor, Spring, SpringDamper)
from acausal.simulate import simulate
from parameter_checks import Misconfigured, assert_names_the_component


class PushedMass(Model):
    experiment = Experiment(stop_time=2.0, interval=0.01)

    def build(self):
        self.force = ConstantForce(f_constant=4.0)
        self.mass = Mass(m=2.0, L=0.4, s={"start": 1.0, "fixed": True},
                         v={"start": 0.5, "fixed": True})
        connect(self.force.flange, self.mass.flange_a)


def test_mass_under_constant_force():
    res = simulate(PushedMass)
    t = res.time
    np.testing.assert_allclose(res["mass.s"], 1.0 + 0.5 * t + 4.0 * t ** 2 / (2 * 2.0),
                               atol=1e-5)
    np.testing.assert_allclose(res["mass.a"], 2.0, atol=1e-9)
    # the flanges sit at -L/2 and +L/2 from the centre
    np.testing.assert_allclose(res["mass.flange_a.s"], res["mass.s"] - 0.2, atol=1e-12)
    np.testing.assert_allclose(res["mass.flange_b.s"], res["mass.s"] + 0.2, atol=1e-12)
    # MSL sign: f = flange.f = -f_constant (the force the flange exerts on the source)
    np.testing.assert_allclose(res["force.f"], -4.0)
    np.testing.assert_allclose(res["force.s"], res["mass.flange_a.s"], atol=1e-12)


class MassSpringDamper(Model):
    experiment = Experiment(stop_time=2.0, interval=0.001)

    def build(self):
        self.fixed = Fixed(s0=0.5)
        self.spring = Spring(c=400.0, s_rel0=0.5)
        self.damper = Damper(d=8.0)
        self.mass = Mass(m=1.0, s={"start": 1.1, "fixed": True},
                         v={"start": 0.0, "fixed": True})
        connect(self.fixed.flange, self.spring.flange_a)
        connect(self.fixed.flange, self.damper.flange_a)
        connect(self.spring.flange_b, self.mass.flange_a)
        connect(self.damper.flange_b, self.mass.flange_a)


def test_mass_spring_damper_closed_form():
    res = simulate(MassSpringDamper, tolerance=1e-8)
    # x = s - 1 (rest position s0 + s_rel0 = 1): x'' + 8 x' + 400 x = 0, x(0) = 0.1, x'(0) = 0
    sigma, wd = 4.0, math.sqrt(400.0 - 16.0)
    t = res.time
    x = 0.1 * np.exp(-sigma * t) * (np.cos(wd * t) + sigma / wd * np.sin(wd * t))
    np.testing.assert_allclose(res["mass.s"], 1.0 + x, atol=1e-6)
    np.testing.assert_allclose(res["damper.v_rel"], res["mass.v"], atol=1e-9)
    np.testing.assert_allclose(res["damper.lossPower"], 8.0 * res["mass.v"] ** 2, atol=1e-9)
    np.testing.assert_allclose(res["spring.f"], 400.0 * (res["spring.s_rel"] - 0.5), atol=1e-9)


class SpringDamperMass(Model):
    experiment = Experiment(stop_time=2.0, interval=0.001)

    def build(self):
        self.fixed = Fixed(s0=0.5)
        self.springDamper = SpringDamper(c=400.0, d=8.0, s_rel0=0.5)
        self.mass = Mass(m=1.0, s={"start": 1.1, "fixed": True},
                         v={"start": 0.0, "fixed": True})
        connect(self.fixed.flange, self.springDamper.flange_a)
        connect(self.springDamper.flange_b, self.mass.flange_a)


def test_spring_damper_equals_spring_parallel_to_damper():
    a = simulate(MassSpringDamper, tolerance=1e-8)
    b = simulate(SpringDamperMass, tolerance=1e-8)
    np.testing.assert_allclose(b["mass.s"], a["mass.s"], atol=1e-7)
    np.testing.assert_allclose(b["springDamper.f"],
                               b["springDamper.f_c"] + b["springDamper.f_d"], atol=1e-9)
    np.testing.assert_allclose(b["springDamper.lossPower"], a["damper.lossPower"], atol=1e-6)


class MassSpring(Model):
    experiment = Experiment(stop_time=2 * math.pi * math.sqrt(0.25 / 100.0), interval=1e-4)

    def build(self):
        self.fixed = Fixed()
        self.spring = Spring(c=100.0)
        self.mass = Mass(m=0.25, s={"start": 0.0, "fixed": True},
                         v={"start": 2.0, "fixed": True})
        connect(self.fixed.flange, self.spring.flange_a)
        connect(self.spring.flange_b, self.mass.flange_a)


def test_mass_spring_energy_over_one_period():
    res = simulate(MassSpring, tolerance=1e-8)
    s, v = res["mass.s"], res["mass.v"]
    energy = 0.5 * 100.0 * s ** 2 + 0.5 * 0.25 * v ** 2
    np.testing.assert_allclose(energy, 0.5 * 0.25 * 2.0 ** 2, rtol=1e-5)
    assert s[-1] == pytest.approx(0.0, abs=1e-5)
    assert v[-1] == pytest.approx(2.0, abs=1e-4)


class RodBetweenMasses(Model):
    experiment = Experiment(stop_time=1.0, interval=0.01)

    def build(self):
        self.force = ConstantForce(f_constant=3.0)
        self.mass1 = Mass(m=1.0, L=0.2, s={"start": 0.0, "fixed": True},
                          v={"start": 0.0, "fixed": True})
        self.rod = Rod(L=1.0)
        self.mass2 = Mass(m=2.0, L=0.2)
        connect(self.force.flange, self.mass1.flange_a)
        connect(self.mass1.flange_b, self.rod.flange_a)
        connect(self.rod.flange_b, self.mass2.flange_a)


def test_rod_keeps_its_length():
    res = simulate(RodBetweenMasses)
    np.testing.assert_allclose(res["mass2.s"] - res["mass1.s"], 0.1 + 1.0 + 0.1, atol=1e-12)
    np.testing.assert_allclose(res["mass1.a"], 1.0, atol=1e-9)
    # the rod pushes mass2 with m2*a = 2 N (flange forces act into their component)
    np.testing.assert_allclose(res["mass2.flange_a.f"], 2.0, atol=1e-9)
    np.testing.assert_allclose(res["rod.flange_b.f"], -2.0, atol=1e-9)


class ForceOnHousing(Model):
    """A force source mounted (useSupport=True) on a free housing mass."""
    experiment = Experiment(stop_time=1.0, interval=0.01)

    def build(self):
        self.force = ConstantForce(f_constant=1.0, useSupport=True)
        self.slider = Mass(m=0.5, s={"start": 0, "fixed": True}, v={"start": 0, "fixed": True})
        self.housing = Mass(m=2.0, s={"start": 0, "fixed": True},
                            v={"start": 0, "fixed": True})
        connect(self.force.flange, self.slider.flange_a)
        connect(self.force.support, self.housing.flange_a)


def test_support_takes_the_reaction_force():
    res = simulate(ForceOnHousing)
    np.testing.assert_allclose(res["slider.a"], 2.0, rtol=1e-9)
    np.testing.assert_allclose(res["housing.a"], -0.5, rtol=1e-9)
    np.testing.assert_allclose(0.5 * res["slider.v"] + 2.0 * res["housing.v"], 0.0, atol=1e-9)
    np.testing.assert_allclose(res["force.s"], res["slider.s"] - res["housing.s"], atol=1e-9)
    assert not hasattr(PushedMass().instantiate().force, "support")
    assert isinstance(ForceOnHousing().instantiate().force.support, tr.Support)


class SensedMass(Model):
    experiment = Experiment(stop_time=1.0, interval=0.01)

    def build(self):
        self.fixed = Fixed(s0=-1.0)
        self.force = ConstantForce(f_constant=2.0)
        self.forceSensor = ForceSensor()
        self.powerSensor = PowerSensor()
        self.mass = Mass(m=1.0, s={"start": 0, "fixed": True}, v={"start": 0, "fixed": True})
        self.positionSensor = PositionSensor()
        self.speedSensor = SpeedSensor()
        self.accSensor = tr.AccSensor()
        self.relPositionSensor = RelPositionSensor()
        self.relSpeedSensor = RelSpeedSensor()
        connect(self.force.flange, self.forceSensor.flange_a)
        connect(self.forceSensor.flange_b, self.powerSensor.flange_a)
        connect(self.powerSensor.flange_b, self.mass.flange_a)
        for s in (self.positionSensor, self.speedSensor, self.accSensor):
            connect(self.mass.flange_b, s.flange)
        connect(self.fixed.flange, self.relPositionSensor.flange_a)
        connect(self.mass.flange_b, self.relPositionSensor.flange_b)
        connect(self.fixed.flange, self.relSpeedSensor.flange_a)
        connect(self.mass.flange_b, self.relSpeedSensor.flange_b)


def test_sensors():
    res = simulate(SensedMass)
    t = res.time
    np.testing.assert_allclose(res["positionSensor.s"], t ** 2, atol=1e-5)
    np.testing.assert_allclose(res["speedSensor.v"], 2 * t, atol=1e-5)
    np.testing.assert_allclose(res["accSensor.a"], 2.0, atol=1e-9)
    np.testing.assert_allclose(res["forceSensor.f"], 2.0, atol=1e-9)
    np.testing.assert_allclose(res["powerSensor.power"], 2.0 * 2 * t, atol=1e-4)
    np.testing.assert_allclose(res["relPositionSensor.s_rel"], t ** 2 + 1.0, atol=1e-5)
    np.testing.assert_allclose(res["relSpeedSensor.v_rel"], 2 * t, atol=1e-5)


class SineForcedMass(Model):
    experiment = Experiment(stop_time=0.5, interval=0.001)

    def build(self):
        self.sine = Sine(amplitude=3.0, f=2.0)
        self.force = Force()
        self.mass = Mass(m=1.5, s={"start": 0, "fixed": True}, v={"start": 0, "fixed": True})
        connect(self.sine.y, self.force.f)
        connect(self.force.flange, self.mass.flange_a)


def test_force_from_a_signal():
    res = simulate(SineForcedMass, tolerance=1e-8)
    w0, t = 4 * math.pi, res.time
    np.testing.assert_allclose(res["mass.v"], 3.0 / 1.5 / w0 * (1 - np.cos(w0 * t)), atol=1e-6)
    np.testing.assert_allclose(res["force.flange.f"], -res["sine.y"], atol=1e-12)


class PrescribedSlider(Model):
    """Position (exact), Speed (filtered) and Accelerate driving masses from signals."""
    experiment = Experiment(stop_time=1.0, interval=0.001)

    def build(self):
        self.ref = Constant(k=0.5)
        self.position = Position(exact=True)
        self.speed = Speed(f_crit=20.0)
        self.accelerate = Accelerate()
        self.masses = [Mass(m=2.0) for _ in range(3)]
        for src, m in zip((self.position, self.speed, self.accelerate), self.masses):
            connect(src.flange, m.flange_a)
        connect(self.ref.y, self.position.s_ref)
        connect(self.ref.y, self.speed.v_ref)
        connect(self.ref.y, self.accelerate.a_ref)


def test_prescribed_motion_sources():
    res = simulate(PrescribedSlider, tolerance=1e-8)
    t = res.time
    np.testing.assert_allclose(res["position.s"], 0.5, atol=1e-9)
    np.testing.assert_allclose(res["masses[1].s"], 0.5, atol=1e-9)
    # the speed filter starts at v = v_ref, so the flange moves at 0.5 m/s from s = 0
    np.testing.assert_allclose(res["speed.v"], 0.5, atol=1e-6)
    np.testing.assert_allclose(res["speed.s"], 0.5 * t, atol=1e-6)
    np.testing.assert_allclose(res["accelerate.s"], 0.25 * t ** 2, atol=1e-6)
    # the force to accelerate mass 3 is m*a = 1 N
    np.testing.assert_allclose(res["masses[3].flange_a.f"], 1.0, atol=1e-9)


# --- parameter checks -------------------------------------------------------------------------
@pytest.mark.parametrize("name, cls, kw, parameter", [
    ("slider", Mass, dict(m=-1.0), "slider.m"),
    ("spring", Spring, dict(c=-1.0), "spring.c"),
    ("damper", Damper, dict(d=-2.0), "damper.d"),
    ("springDamper", SpringDamper, dict(c=-1.0), "springDamper.c"),
])
def test_invalid_parameters_name_the_component(name, cls, kw, parameter):
    assert_names_the_component(name, cls, kw, parameter)


def test_invalid_parameter_given_at_simulation_time():
    with pytest.raises(ParameterError, match="mass.m"):
        simulate(PushedMass, parameters={"mass.m": -1.0})


def test_unknown_modifier_is_reported():
    with pytest.raises(ModelError, match="did you mean s_rel0"):
        simulate(Misconfigured(spring=(Spring, dict(srel0=1.0))))
