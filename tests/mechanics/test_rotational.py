"""acausal.library.mechanics.rotational against closed-form solutions.

Every model is small enough to be solved by hand: an inertia under a constant torque, a gear
train, a spring-inertia oscillator (energy over a period), a damped inertia, Coulomb friction
stick/slip, a backlash bouncing between its stops, the sensors and sources. The last tests
are the minimal models (acausal.lang only) of two compiler problems this library ran into,
kept as regression tests.
"""
from __future__ import annotations

import contextlib
import math
import signal

import numpy as np
import pytest

from acausal import (Boolean, Experiment, Model, ParameterError, Variable, connect, der,
                     if_else, time)
from acausal.library.blocks.sources import Constant, Sine
from acausal.library.mechanics import rotational as rot
from acausal.library.mechanics.rotational import (AccSensor, Accelerate, AngleSensor,
                                                  BearingFriction, ConstantTorque, Damper,
                                                  ElastoBacklash, Fixed, IdealGear, Inertia,
                                                  Position, PowerSensor,
                                                  QuadraticSpeedDependentTorque,
                                                  RelAngleSensor, RelSpeedSensor, Speed,
                                                  SpeedSensor, Spring, SpringDamper, Torque,
                                                  TorqueSensor, TorqueStep)
from acausal.simulate import simulate
from parameter_checks import Misconfigured, assert_names_the_component


@contextlib.contextmanager
def time_limit(seconds: float):
    """Fail (instead of hanging) when the block takes longer than `seconds`."""
    def expire(signum, frame):
        raise TimeoutError(f"did not finish within {seconds:g} s")
    previous = signal.signal(signal.SIGALRM, expire)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


# --- inertia, gear --------------------------------------------------------------------------
class InertiaUnderTorque(Model):
    experiment = Experiment(stop_time=2.0, interval=0.01)

    def build(self):
        self.torque = ConstantTorque(tau_constant=3.0)
        self.inertia = Inertia(J=2.0, phi={"start": 0.5, "fixed": True},
                               w={"start": 0.0, "fixed": True})
        connect(self.torque.flange, self.inertia.flange_a)


def test_inertia_under_constant_torque():
    res = simulate(InertiaUnderTorque)
    t = res.time
    np.testing.assert_allclose(res["inertia.phi"], 0.5 + 3.0 * t ** 2 / (2 * 2.0), atol=1e-5)
    np.testing.assert_allclose(res["inertia.w"], 3.0 * t / 2.0, atol=1e-5)
    np.testing.assert_allclose(res["inertia.a"], 1.5, atol=1e-9)
    np.testing.assert_allclose(res["torque.w"], res["inertia.w"], atol=1e-9)
    assert res["torque.flange.tau"][-1] == pytest.approx(-3.0)


def test_inertia_parameter_can_change_without_recompiling():
    res = simulate(InertiaUnderTorque, parameters={"inertia.J": 6.0})
    assert res["inertia.phi"][-1] == pytest.approx(0.5 + 3.0 * 4 / 12.0, abs=1e-5)


class GearTrain(Model):
    experiment = Experiment(stop_time=1.0, interval=0.01)

    def build(self):
        self.torque = ConstantTorque(tau_constant=2.0)
        self.motor = Inertia(J=0.1, phi={"start": 0, "fixed": True},
                             w={"start": 0, "fixed": True})
        self.gear = IdealGear(ratio=4.0)
        self.load = Inertia(J=3.2)
        connect(self.torque.flange, self.motor.flange_a)
        connect(self.motor.flange_b, self.gear.flange_a)
        connect(self.gear.flange_b, self.load.flange_a)


def test_gear_ratio_kinematics_and_reflected_inertia():
    res = simulate(GearTrain)
    np.testing.assert_allclose(res["motor.phi"], 4.0 * res["load.phi"], atol=1e-9)
    np.testing.assert_allclose(res["motor.w"], 4.0 * res["load.w"], atol=1e-9)
    # the load inertia seen from the motor is J_load/ratio^2
    a_motor = 2.0 / (0.1 + 3.2 / 16.0)
    np.testing.assert_allclose(res["motor.a"], a_motor, rtol=1e-9)
    # torque on the load side is ratio times the torque on the motor side
    np.testing.assert_allclose(res["gear.flange_b.tau"], -4.0 * res["gear.flange_a.tau"],
                               atol=1e-9)
    np.testing.assert_allclose(res["gear.phi_support"], 0.0)


class TorqueOnHousing(Model):
    """A torque source mounted (useSupport=True) on a free housing inertia: the reaction
    torque accelerates the housing backwards."""
    experiment = Experiment(stop_time=1.0, interval=0.01)

    def build(self):
        self.torque = ConstantTorque(tau_constant=1.0, useSupport=True)
        self.rotor = Inertia(J=0.5, phi={"start": 0, "fixed": True},
                             w={"start": 0, "fixed": True})
        self.housing = Inertia(J=2.0, phi={"start": 0, "fixed": True},
                               w={"start": 0, "fixed": True})
        connect(self.torque.flange, self.rotor.flange_a)
        connect(self.torque.support, self.housing.flange_a)


def test_support_takes_the_reaction_torque():
    res = simulate(TorqueOnHousing)
    np.testing.assert_allclose(res["rotor.a"], 1.0 / 0.5, rtol=1e-9)
    np.testing.assert_allclose(res["housing.a"], -1.0 / 2.0, rtol=1e-9)
    # angular momentum is conserved
    np.testing.assert_allclose(0.5 * res["rotor.w"] + 2.0 * res["housing.w"], 0.0, atol=1e-9)
    # phi of the source is relative to the housing
    np.testing.assert_allclose(res["torque.phi"], res["rotor.phi"] - res["housing.phi"],
                               atol=1e-9)


def test_use_support_false_has_no_support_connector():
    grounded = InertiaUnderTorque().instantiate()
    assert not hasattr(grounded.torque, "support")
    mounted = TorqueOnHousing().instantiate()
    assert isinstance(mounted.torque.support, rot.Support)


# --- spring, damper ----------------------------------------------------------------------------
class SpringInertia(Model):
    experiment = Experiment(stop_time=2 * math.pi * math.sqrt(0.5 / 200.0), interval=1e-4)

    def build(self):
        self.fixed = Fixed()
        self.spring = Spring(c=200.0, phi_rel0=0.1)
        self.inertia = Inertia(J=0.5, phi={"start": 0.3, "fixed": True},
                               w={"start": 0.0, "fixed": True})
        connect(self.fixed.flange, self.spring.flange_a)
        connect(self.spring.flange_b, self.inertia.flange_a)


def test_spring_inertia_energy_over_one_period():
    res = simulate(SpringInertia, tolerance=1e-8)
    phi, w = res["inertia.phi"], res["inertia.w"]
    energy = 0.5 * 200.0 * (phi - 0.1) ** 2 + 0.5 * 0.5 * w ** 2
    np.testing.assert_allclose(energy, 0.5 * 200.0 * 0.2 ** 2, rtol=1e-5)
    omega = math.sqrt(200.0 / 0.5)
    np.testing.assert_allclose(phi, 0.1 + 0.2 * np.cos(omega * res.time), atol=1e-5)
    # back at the start after one period
    assert phi[-1] == pytest.approx(0.3, abs=1e-5)
    assert w[-1] == pytest.approx(0.0, abs=1e-4)
    np.testing.assert_allclose(res["spring.tau"], 200.0 * (res["spring.phi_rel"] - 0.1),
                               atol=1e-9)


class DampedInertia(Model):
    experiment = Experiment(stop_time=1.0, interval=0.01)

    def build(self):
        self.fixed = Fixed()
        self.damper = Damper(d=2.0)
        self.inertia = Inertia(J=0.5, phi={"start": 0, "fixed": True},
                               w={"start": 3.0, "fixed": True})
        connect(self.fixed.flange, self.damper.flange_a)
        connect(self.damper.flange_b, self.inertia.flange_a)


def test_damper_decay_and_loss_power():
    res = simulate(DampedInertia)
    w = 3.0 * np.exp(-2.0 / 0.5 * res.time)
    np.testing.assert_allclose(res["inertia.w"], w, atol=1e-5)
    np.testing.assert_allclose(res["damper.w_rel"], w, atol=1e-5)
    np.testing.assert_allclose(res["damper.lossPower"], 2.0 * w ** 2, atol=1e-4)


class SpringDamperInertia(Model):
    experiment = Experiment(stop_time=1.0, interval=0.001)

    def build(self):
        self.fixed = Fixed()
        self.springDamper = SpringDamper(c=100.0, d=2.0)
        self.inertia = Inertia(J=1.0, phi={"start": 0.1, "fixed": True},
                               w={"start": 0.0, "fixed": True})
        connect(self.fixed.flange, self.springDamper.flange_a)
        connect(self.springDamper.flange_b, self.inertia.flange_a)


def test_spring_damper_closed_form():
    res = simulate(SpringDamperInertia, tolerance=1e-8)
    zeta_w, wd = 1.0, math.sqrt(100.0 - 1.0)      # d/(2J), sqrt(c/J - (d/2J)^2)
    t = res.time
    phi = 0.1 * np.exp(-zeta_w * t) * (np.cos(wd * t) + zeta_w / wd * np.sin(wd * t))
    np.testing.assert_allclose(res["inertia.phi"], phi, atol=1e-6)
    np.testing.assert_allclose(res["springDamper.tau"],
                               res["springDamper.tau_c"] + res["springDamper.tau_d"], atol=1e-9)


# --- backlash, friction ------------------------------------------------------------------------
class BacklashBounce(Model):
    """An inertia moving at 1 rad/s inside a backlash of 0.2 rad with stiff stops: it flies
    0.2 rad freely, spends half a spring period pi*sqrt(J/c) in contact and comes back."""
    experiment = Experiment(stop_time=1.0, interval=0.001)

    def build(self):
        self.fixed = Fixed()
        self.backlash = ElastoBacklash(b=0.2, c=1e4, d=0)
        self.inertia = Inertia(J=1.0, phi={"start": 0, "fixed": True},
                               w={"start": 1.0, "fixed": True})
        connect(self.fixed.flange, self.backlash.flange_a)
        connect(self.backlash.flange_b, self.inertia.flange_a)


def test_elasto_backlash_bounces_between_its_stops():
    res = simulate(BacklashBounce, tolerance=1e-8)
    contact = math.pi * math.sqrt(1.0 / 1e4)
    period = 2 * (0.2 + contact)
    starts = [t for t, kind in res.events if kind == "state event"]
    # entering contact at phi = b/2 = 0.1 (t = 0.1) and leaving it half a spring period later
    assert starts[0] == pytest.approx(0.1, abs=1e-6)
    assert starts[1] == pytest.approx(0.1 + contact, abs=1e-5)
    assert res.value("inertia.w", 0.1 + contact + 0.05) == pytest.approx(-1.0, abs=1e-4)
    assert res.value("inertia.phi", period) == pytest.approx(0.0, abs=1e-3)
    free = (res.time > 0.2) & (res.time < 0.3)
    np.testing.assert_allclose(res["backlash.tau"][free], 0.0, atol=1e-12)


class FrictionStickSlip(Model):
    """An inertia on a bearing with friction torque 1 + 0.1*w N.m (breakaway 1.5 N.m): a
    torque of 1.2 N.m (t >= 0.5) keeps it stuck, 2.2 N.m (t >= 1.5) makes it slide."""
    experiment = Experiment(stop_time=3.0, interval=0.01)

    def build(self):
        self.inertia = Inertia(J=2.0, phi={"start": 0, "fixed": True},
                               w={"start": 0, "fixed": True})
        self.friction = BearingFriction(tau_pos=[[0, 1.0], [10, 2.0]], peak=1.5)
        self.torque1 = TorqueStep(stepTorque=1.2, startTime=0.5)
        self.torque2 = TorqueStep(stepTorque=1.0, startTime=1.5)
        connect(self.torque1.flange, self.inertia.flange_a)
        connect(self.torque2.flange, self.inertia.flange_a)
        connect(self.inertia.flange_b, self.friction.flange_a)


def test_bearing_friction_sticks_below_and_slides_above_breakaway():
    with time_limit(30):
        res = simulate(FrictionStickSlip)
    stuck = res.time < 1.5
    np.testing.assert_allclose(res["inertia.w"][stuck], 0.0, atol=1e-12)
    assert res.value("friction.locked", 1.0) == 1
    assert res.value("friction.tau", 1.0) == pytest.approx(1.2)
    assert res.value("friction.mode", 2.0) == rot.PartialFriction.Forward
    # sliding: J*dw/dt = 2.2 - (1 + 0.1*w)  =>  w = 12*(1 - exp(-0.05*(t - 1.5)))
    t = res.time[res.time > 1.6]
    np.testing.assert_allclose(res["inertia.w"][res.time > 1.6],
                               12.0 * (1 - np.exp(-0.05 * (t - 1.5))), atol=1e-4)
    assert len(res.events) < 10


class FrictionStop(Model):
    """A spinning inertia (J = 1.5 kg.m2) on a bearing with constant friction 1 N.m, mounted on
    a fixed housing (useSupport=True): it decelerates, stops at t = J*|w0|/1 and stays stuck."""
    experiment = Experiment(stop_time=5.0, interval=0.01)
    w0 = 2.0

    def build(self):
        self.inertia = Inertia(J=1.5, phi={"start": 0, "fixed": True},
                               w={"start": self.w0, "fixed": True})
        self.friction = BearingFriction(tau_pos=[[0, 1.0]], useSupport=True)
        self.fixed = Fixed()
        connect(self.inertia.flange_b, self.friction.flange_a)
        connect(self.friction.support, self.fixed.flange)


@pytest.mark.parametrize("w0", [2.0, -2.0])
def test_bearing_friction_stops_a_spinning_inertia(w0):
    model = type("FrictionStop", (FrictionStop,), {"w0": w0})
    res = simulate(model)
    sign = math.copysign(1.0, w0)
    assert [t for t, _ in res.events] == [pytest.approx(3.0, abs=1e-6)]
    assert res.value("friction.mode", 1.0) == (rot.PartialFriction.Forward if w0 > 0 else
                                               rot.PartialFriction.Backward)
    assert res.value("inertia.w", 1.0) == pytest.approx(w0 - sign * 1.0 / 1.5)
    after = res.time > 3.05
    np.testing.assert_allclose(res["inertia.w"][after], 0.0, atol=1e-12)
    np.testing.assert_allclose(res["inertia.phi"][after], sign * 3.0, atol=1e-6)
    assert res["friction.locked"][-1] == 1 and res["friction.mode"][-1] == 0
    # the housing takes the friction torque while sliding
    assert res.value("friction.support.tau", 1.0) == pytest.approx(-sign * 1.0)


# --- sensors and sources -----------------------------------------------------------------------
class Sensed(Model):
    """InertiaUnderTorque with every sensor attached (torque and power sensors in the path)."""
    experiment = Experiment(stop_time=1.0, interval=0.01)

    def build(self):
        self.fixed = Fixed(phi0=0.2)
        self.torque = ConstantTorque(tau_constant=3.0)
        self.torqueSensor = TorqueSensor()
        self.powerSensor = PowerSensor()
        self.inertia = Inertia(J=2.0, phi={"start": 0, "fixed": True},
                               w={"start": 0, "fixed": True})
        self.angleSensor = AngleSensor()
        self.speedSensor = SpeedSensor()
        self.accSensor = AccSensor()
        self.relAngleSensor = RelAngleSensor()
        self.relSpeedSensor = RelSpeedSensor()
        connect(self.torque.flange, self.torqueSensor.flange_a)
        connect(self.torqueSensor.flange_b, self.powerSensor.flange_a)
        connect(self.powerSensor.flange_b, self.inertia.flange_a)
        for s in (self.angleSensor, self.speedSensor, self.accSensor):
            connect(self.inertia.flange_b, s.flange)
        connect(self.fixed.flange, self.relAngleSensor.flange_a)
        connect(self.inertia.flange_b, self.relAngleSensor.flange_b)
        connect(self.fixed.flange, self.relSpeedSensor.flange_a)
        connect(self.inertia.flange_b, self.relSpeedSensor.flange_b)


def test_sensors():
    res = simulate(Sensed)
    t = res.time
    np.testing.assert_allclose(res["angleSensor.phi"], 0.75 * t ** 2, atol=1e-5)
    np.testing.assert_allclose(res["speedSensor.w"], 1.5 * t, atol=1e-5)
    np.testing.assert_allclose(res["accSensor.a"], 1.5, atol=1e-9)
    np.testing.assert_allclose(res["torqueSensor.tau"], 3.0, atol=1e-9)
    np.testing.assert_allclose(res["powerSensor.power"], 3.0 * 1.5 * t, atol=1e-4)
    np.testing.assert_allclose(res["relAngleSensor.phi_rel"], 0.75 * t ** 2 - 0.2, atol=1e-5)
    np.testing.assert_allclose(res["relSpeedSensor.w_rel"], 1.5 * t, atol=1e-5)
    assert res.units["angleSensor.phi"] == "rad"


class StepAndFan(Model):
    """A torque step driving an inertia against a quadratic (fan) load."""
    experiment = Experiment(stop_time=5.0, interval=0.01)

    def build(self):
        self.step = TorqueStep(stepTorque=4.0, offsetTorque=0.0, startTime=1.0)
        self.fan = QuadraticSpeedDependentTorque(tau_nominal=-1.0, w_nominal=2.0,
                                                 TorqueDirection=False)
        self.inertia = Inertia(J=1.0, phi={"start": 0, "fixed": True},
                               w={"start": 0, "fixed": True})
        connect(self.step.flange, self.inertia.flange_a)
        connect(self.fan.flange, self.inertia.flange_b)


def test_torque_step_and_quadratic_load():
    res = simulate(StepAndFan, tolerance=1e-8)
    assert (1.0, "time event") in [(round(t, 12), k) for t, k in res.events]
    np.testing.assert_allclose(res["inertia.w"][res.time < 1.0], 0.0, atol=1e-12)
    # dw/dt = 4 - w^2/4  =>  w = 4*tanh(t - 1) (terminal speed 4 rad/s)
    t = res.time[res.time >= 1.0]
    np.testing.assert_allclose(res["inertia.w"][res.time >= 1.0], 4.0 * np.tanh(t - 1.0),
                               atol=1e-5)
    np.testing.assert_allclose(res["fan.tau"], -(res["fan.w"] / 2.0) ** 2, atol=1e-9)


class SineDrive(Model):
    """The First example's drive without gear: a Sine connected to a Torque source."""
    experiment = Experiment(stop_time=0.5, interval=0.001)

    def build(self):
        self.sine = Sine(amplitude=2.0, f=1.0)
        self.torque = Torque()
        self.inertia = Inertia(J=1.0, phi={"start": 0, "fixed": True},
                               w={"start": 0, "fixed": True})
        connect(self.sine.y, self.torque.tau)
        connect(self.torque.flange, self.inertia.flange_a)


def test_torque_from_a_signal():
    res = simulate(SineDrive, tolerance=1e-8)
    t, w0 = res.time, 2 * math.pi
    np.testing.assert_allclose(res["inertia.w"], 2.0 / w0 * (1 - np.cos(w0 * t)), atol=1e-6)


class Prescribed(Model):
    """Position (exact and filtered), Speed and Accelerate driven by constant signals."""
    experiment = Experiment(stop_time=1.0, interval=0.001)

    def build(self):
        self.ref = Constant(k=2.0)
        self.exact = Position(exact=True)
        self.filtered = Position(f_crit=5.0)
        self.speed = Speed(exact=True)
        self.accelerate = Accelerate()
        self.loads = [Inertia(J=1.0) for _ in range(4)]
        for src, load in zip((self.exact, self.filtered, self.speed, self.accelerate),
                             self.loads):
            connect(src.flange, load.flange_a)
        connect(self.ref.y, self.exact.phi_ref)
        connect(self.ref.y, self.filtered.phi_ref)
        connect(self.ref.y, self.speed.w_ref)
        connect(self.ref.y, self.accelerate.a_ref)


def test_prescribed_motion_sources():
    res = simulate(Prescribed, tolerance=1e-8)
    t = res.time
    np.testing.assert_allclose(res["exact.phi"], 2.0, atol=1e-9)
    # the filter starts at phi = phi_ref and stays there for a constant reference
    np.testing.assert_allclose(res["filtered.phi"], 2.0, atol=1e-6)
    np.testing.assert_allclose(res["speed.phi"], 2.0 * t, atol=1e-6)
    np.testing.assert_allclose(res["accelerate.phi"], t ** 2, atol=1e-6)
    np.testing.assert_allclose(res["loads[4].a"], 2.0, atol=1e-9)


# --- parameter checks -------------------------------------------------------------------------
@pytest.mark.parametrize("name, cls, kw, parameter", [
    ("motor", Inertia, dict(J=-1.0), "motor.J"),
    ("spring", Spring, dict(c=-5.0), "spring.c"),
    ("damper", Damper, dict(d=-0.1), "damper.d"),
    ("springDamper", SpringDamper, dict(d=-1.0), "springDamper.d"),
    ("gear", IdealGear, dict(ratio=0.0), "gear.ratio"),
    ("backlash", ElastoBacklash, dict(c=0.0), "backlash.c"),
    ("backlash", ElastoBacklash, dict(b=-0.1), "backlash.b"),
    ("bearing", BearingFriction, dict(peak=0.5), "bearing.peak"),
    ("bearing", BearingFriction, dict(tau_pos=[[0, 1], [0, 2]]), "bearing.tau_pos"),
    ("bearing", BearingFriction, dict(tau_pos=[0, 1, 2]), "bearing.tau_pos"),
])
def test_invalid_parameters_name_the_component(name, cls, kw, parameter):
    assert_names_the_component(name, cls, kw, parameter)


def test_invalid_parameter_given_at_simulation_time():
    with pytest.raises(ParameterError, match="inertia.J"):
        simulate(InertiaUnderTorque, parameters={"inertia.J": -2.0})


def test_parameter_without_msl_default_must_be_given():
    from acausal import ModelError
    with pytest.raises(ModelError, match="tau_constant"):
        simulate(Misconfigured(torque=(ConstantTorque, {})))


# --- compiler regressions found with this library ------------------------------------------
class ModeCoefficient(Model):
    """0 = if b then y - 1 else z - 1, y + z = 3: z must not be solved explicitly from the
    first equation, whose coefficient of z is 0 when b is true (PartialFriction's sa)."""
    experiment = Experiment(stop_time=1.0, interval=0.1)
    b = Boolean()
    x = Variable(0.0, fixed=True)
    y = Variable()
    z = Variable()

    def equations(self):
        return [self.b == (time >= 0.5), der(self.x) == self.y,
                0 == if_else(self.b, self.y - 1, self.z - 1), self.y + self.z == 3]


def test_mode_dependent_coefficient_is_not_divided_by():
    res = simulate(ModeCoefficient)
    assert res["x"][-1] == pytest.approx(1.5, abs=1e-6)


class TwoDerivativeAliases(Model):
    """v = der(x) and y = der(x) (a Position source driving an Inertia); only x has an initial
    equation, so the state v takes its start value."""
    experiment = Experiment(stop_time=1.0, interval=0.01)
    x = Variable()
    v = Variable(0.0)
    y = Variable()

    def initial_equations(self):
        return [self.x == 2.0]

    def equations(self):
        return [self.v == der(self.x), der(self.v) == -self.x, self.y == der(self.x)]


def test_initial_system_with_two_derivative_aliases():
    res = simulate(TwoDerivativeAliases, tolerance=1e-8)
    np.testing.assert_allclose(res["x"], 2.0 * np.cos(res.time), atol=1e-5)
