"""Physics of MSL's RobotR3.OneAxis (models/msl/RobotR3_OneAxis.py and its package
models/msl/RobotR3): the parts on their own (initializeFlange, motor with its current
controller, path planning) and the whole axis (end angle, friction modes, energy balance),
plus minimal reproducers of the compiler/solver problems the example runs into."""
from __future__ import annotations

import importlib.util
import math
import sys

import numpy as np
import pytest

from acausal import Component, Experiment, Model, Parameter, Variable, connect, der
from acausal.library.blocks.continuous import Integrator
from acausal.library.blocks.math import Gain
from acausal.library.blocks.sources import Constant
from acausal.library.mechanics.rotational.components import BearingFriction, Inertia
from acausal.library.mechanics.rotational.sensors import SpeedSensor
from acausal.library.mechanics.rotational.sources import ConstantTorque, Torque
from acausal.simulate import simulate
from msl_examples import MODELS, simulate_example


def _robotr3():
    """The package models/msl/RobotR3 (the sibling package the example imports)."""
    if "RobotR3" not in sys.modules:
        spec = importlib.util.spec_from_file_location(
            "RobotR3", MODELS / "RobotR3" / "__init__.py",
            submodule_search_locations=[str(MODELS / "RobotR3")])
        module = importlib.util.module_from_spec(spec)
        sys.modules["RobotR3"] = module
        spec.loader.exec_module(module)
    return sys.modules["RobotR3"]


R3 = _robotr3()
BUS_MEMBERS = ("motion_ref", "angle_ref", "angle", "speed_ref", "speed", "acceleration_ref",
               "acceleration", "current_ref", "current", "motorAngle", "motorSpeed")


def _quiet_bus(bus, driven):
    """Equations giving 0 to the members of a stand-alone bus that nobody drives."""
    return [getattr(bus, m) == 0 for m in BUS_MEMBERS if m not in driven]


# --- the parts ------------------------------------------------------------------------------
class FlangeStart(Model):
    """A free inertia started by InitializeFlange at phi = 0.5 rad, w = 2 rad/s (its
    acceleration is 0 anyway, so a_start is not used: it would be redundant)."""
    experiment = Experiment(stop_time=1.0, interval=0.01)

    def build(self):
        self.inertia = Inertia(J=2.0)
        self.init = R3.InitializeFlange(stateSelect="prefer", use_a_start=False)
        self.phi0, self.w0 = Constant(k=0.5), Constant(k=2.0)
        connect(self.init.flange, self.inertia.flange_a)
        connect(self.phi0.y, self.init.phi_start)
        connect(self.w0.y, self.init.w_start)


def test_initialize_flange_sets_angle_and_speed_and_takes_no_torque():
    res = simulate(FlangeStart)
    np.testing.assert_allclose(res["init.phi_flange"], 0.5 + 2.0 * res.time, atol=1e-8)
    np.testing.assert_allclose(res["init.w_flange"], 2.0, atol=1e-10)
    np.testing.assert_allclose(res["init.flange.tau"], 0.0, atol=1e-12)


class MotorOnLoad(Model):
    """The r3 motor (current controlled) on a load of 0.05 kg.m2 with current_ref = 2 A."""
    experiment = Experiment(stop_time=0.05, interval=1e-5)

    def build(self):
        self.motor = R3.Motor()
        self.load = Inertia(J=0.05, phi={"start": 0, "fixed": True},
                            w={"start": 0, "fixed": True})
        connect(self.motor.flange_motor, self.load.flange_a)

    def equations(self):
        bus = self.motor.axisControlBus
        return [bus.current_ref == 2.0] + _quiet_bus(
            bus, ("current_ref", "current", "motorAngle", "motorSpeed"))


def test_motor_starts_in_steady_state_and_follows_the_current_reference():
    res = simulate(MotorOnLoad)
    m = R3.Motor
    k = m.k.default
    # initial equations der(C.v) = der(La.i) = 0: the current controller (an integrator)
    # starts settled, so the armature current already equals the reference
    assert res["motor.La.i"][0] == pytest.approx(2.0, abs=1e-9)
    assert res["motor.axisControlBus.current"][0] == pytest.approx(2.0, abs=1e-9)
    # the back-emf grows with the speed; the controller keeps the current
    np.testing.assert_allclose(res["motor.La.i"], 2.0, atol=2e-3)
    # so the drive accelerates with the constant torque k*i
    J = m.J.default + 0.05
    np.testing.assert_allclose(res["motor.axisControlBus.motorSpeed"],
                               k * 2.0 / J * res.time, rtol=2e-3, atol=1e-6)
    np.testing.assert_allclose(res["motor.emf.tau"], -k * res["motor.La.i"], atol=1e-12)
    # motor angle and speed on the bus are the sensors'
    np.testing.assert_allclose(res["motor.axisControlBus.motorAngle"], res["load.phi"],
                               atol=1e-12)


class PathOnly(Model):
    """PathPlanning1 of OneAxis alone: 0 -> 120 deg, 3 rad/s, 10 rad/s2, swingTime 0.5 s."""
    experiment = Experiment(stop_time=2.0, interval=1e-3)

    def build(self):
        self.pathPlanning = R3.PathPlanning1(angleBegDeg=0, angleEndDeg=120, speedMax=3,
                                             accMax=10, swingTime=0.5)

    def equations(self):
        return _quiet_bus(self.pathPlanning.controlBus.axisControlBus1,
                          ("motion_ref", "angle_ref", "speed_ref", "acceleration_ref"))


def _ptp_end_time(dq=2 * math.pi / 3, qd_max=3.0, qdd_max=10.0):
    """KinematicPTP2's end of the motion (a constant-speed phase exists here)."""
    sd_max, sdd_max = qd_max / dq, qdd_max / dq
    assert sd_max / sdd_max < math.sqrt(1 / sdd_max)      # Ta2 < Ta1: with a cruise phase
    return 1 / sd_max + sd_max / sdd_max


def test_path_planning_reaches_the_end_angle_and_stops_the_run_after_the_swing_time():
    res = simulate(PathOnly)
    bus = "pathPlanning.controlBus.axisControlBus1"
    te = _ptp_end_time()
    assert res.status == "terminated"
    assert res.time[-1] == pytest.approx(te + 0.5, abs=1e-6)
    assert res.value(f"{bus}.angle_ref", te + 0.1) == pytest.approx(2 * math.pi / 3, abs=1e-12)
    assert res.value(f"{bus}.motion_ref", te - 0.01) == 1
    assert res.value(f"{bus}.motion_ref", te + 0.01) == 0
    assert np.max(np.abs(res[f"{bus}.speed_ref"])) == pytest.approx(3.0, abs=1e-9)
    # the acceleration on the bus integrates to the speed
    t, qd, qdd = res.time, res[f"{bus}.speed_ref"], res[f"{bus}.acceleration_ref"]
    integral = np.concatenate([[0], np.cumsum(np.diff(t) * 0.5 * (qdd[1:] + qdd[:-1]))])
    np.testing.assert_allclose(integral, qd, atol=5e-3)


def test_gear_friction_table_is_msl_s():
    """GearType1's bearing friction is Rv0 + Rv1*|w| (tau_pos = [0, Rv0; 1, Rv0 + Rv1])."""
    from acausal.compiler.pipeline import compile_model
    tree = compile_model(_one_axis()).tree
    name = "axis.gear.bearingFriction.tau_pos"
    got = [[tree.values[f"{name}[{i},{j}]"] for j in (1, 2)] for i in (1, 2)]
    np.testing.assert_allclose(got, [[0, 0.5], [1, 0.5 + 0.1 / 130]])


# --- the whole axis -------------------------------------------------------------------------
def _one_axis():
    from msl_examples import load_model
    return load_model("RobotR3_OneAxis")



RATIO, RV0, RV1 = 210.0, 0.5, 0.1 / 130
END_ANGLE = 2 * math.pi / 3


def one_axis():
    return simulate_example("RobotR3_OneAxis")


def test_axis_follows_the_path_and_reaches_the_end_angle():
    res = one_axis()
    assert res.status == "terminated"
    assert res.time[-1] == pytest.approx(_ptp_end_time() + 0.5, abs=1e-6)
    phi = res["axis.initializeFlange.phi_flange"]
    assert phi[-1] == pytest.approx(END_ANGLE, abs=1e-3)
    # the cascade controller keeps the joint within a few mrad of the reference path
    error = phi - res["axis.axisControlBus.angle_ref"]
    assert np.max(np.abs(error)) < 0.02
    assert abs(error[-1]) < 1e-3
    # the motor angle is ratio times the joint angle, up to the gear elasticity
    np.testing.assert_allclose(res["axis.axisControlBus.motorAngle"],
                               RATIO * phi - res["axis.gear.spring.phi_rel"], atol=1e-8)


def test_friction_sticks_at_the_start_slides_while_moving_and_sticks_when_the_motor_stops():
    res = one_axis()
    mode = res["axis.gear.bearingFriction.mode"]
    t = res.time
    w = res["axis.gear.bearingFriction.w"]
    assert mode[0] == 0                                  # stuck at rest
    breakaway = t[np.argmax(mode != 0)]
    assert 0 < breakaway < 2e-3                          # the motor torque exceeds Rv0 at once
    moving = (t > 0.01) & (t < 0.99)
    assert np.all(mode[moving] == 1)                     # forward during the whole motion
    assert np.any(mode[t > 1.0] == 0)                    # stuck again after the motion
    assert np.any(mode[(t > 0.99) & (t < 1.2)] == -1)    # after overshooting backwards
    # kinematics of each mode: stuck means w = 0, sliding has the sign of the mode
    np.testing.assert_allclose(w[mode == 0], 0.0, atol=1e-9)
    assert np.all(w[mode == 1] >= -1e-9) and np.all(w[mode == -1] <= 1e-9)
    # the friction torque: Rv0 + Rv1*|w| against the motion, at most Rv0 while stuck
    tau = res["axis.gear.bearingFriction.tau"]
    np.testing.assert_allclose(tau[mode == 1], RV0 + RV1 * w[mode == 1], rtol=1e-9)
    np.testing.assert_allclose(tau[mode == -1], -(RV0 - RV1 * w[mode == -1]), rtol=1e-9)
    assert np.all(np.abs(tau[mode == 0]) <= RV0 * (1 + 1e-9))


def test_mechanical_energy_balance():
    """d/dt(kinetic + spring energy) = emf power - friction and damper losses."""
    res = one_axis()
    t = res.time
    J_m = 0.0013
    J_L = 19.5
    c = 8.0
    E = (0.5 * J_m * res["axis.motor.Jmotor.w"] ** 2 + 0.5 * J_L * res["load.w"] ** 2
         + 0.5 * c * res["axis.gear.spring.phi_rel"] ** 2)
    P = (res["axis.motor.emf.v"] * res["axis.motor.emf.i"]
         - res["axis.gear.bearingFriction.lossPower"] - res["axis.gear.spring.lossPower"])
    dt = np.diff(t)
    work = np.concatenate([[0], np.cumsum(dt * 0.5 * (P[1:] + P[:-1]))])
    scale = np.sum(dt * 0.5 * np.abs(P[1:] + P[:-1]))
    np.testing.assert_allclose(E - E[0], work, atol=1e-3 * scale)
    # the emf converts without loss: v*i = tau*w on the shaft
    np.testing.assert_allclose(res["axis.motor.emf.v"] * res["axis.motor.emf.i"],
                               -res["axis.motor.emf.tau"] * res["axis.motor.emf.w"],
                               atol=1e-9 * np.max(np.abs(P)))


def test_armature_power_balance():
    """Power amplifier output = armature resistor loss + inductor power + emf power."""
    res = one_axis()
    i = res["axis.motor.La.i"]
    p_out = res["axis.motor.Ra.p.v"] * i - res["axis.motor.emf.n.v"] * i
    p_parts = (res["axis.motor.Ra.LossPower"] + res["axis.motor.La.v"] * i
               + res["axis.motor.emf.v"] * res["axis.motor.emf.i"])
    np.testing.assert_allclose(p_out, p_parts, atol=1e-9 * np.max(np.abs(p_out)))
    # the current controller keeps the armature current at the reference (1 V/A) but for
    # short transients where the reference acceleration jumps
    settled = res.time > 0.01
    dev = np.abs(i - res["axis.axisControlBus.current_ref"])[settled]
    assert np.max(dev) < 0.1 * np.max(np.abs(i))
    assert np.median(dev) < 0.005 * np.max(np.abs(i))


# --- reproducers of compiler/solver problems ------------------------------------------------
MATRIX_BINDING_BUG = (
    "compiler (instantiate): a matrix parameter bound to an SX matrix expression gets its "
    "element values in CasADi's column-major order while its element symbols are row-major "
    "(p.value[k] with a linear k), so P[1,2] receives the value of P[2,1]; RobotR3.gears "
    "passes the transposed friction table as a workaround")


class _Holder(Component):
    P = Parameter([[0.0, 0.0], [0.0, 0.0]])


class MatrixBinding(Model):
    experiment = Experiment(stop_time=1.0, interval=0.5)
    a = Parameter(2.0)
    b = Parameter(3.0)

    def build(self):
        import casadi as ca
        self.h = _Holder(P=ca.vertcat(ca.horzcat(0, self.a), ca.horzcat(1, self.b)))


def test_repro_matrix_parameter_bound_to_an_expression():
    from acausal.compiler.pipeline import compile_model
    values = compile_model(MatrixBinding).tree.values
    assert [values[f"h.P[{i},{j}]"] for i in (1, 2) for j in (1, 2)] == [0, 2, 1, 3]




class StuckAtRest(Model):
    """An inertia held by bearing friction, driven by an integrator of its own speed (no
    initial condition of its own): at rest with a = 0 the stuck torque and the integrator
    state are only fixed by their start values (0)."""
    experiment = Experiment(stop_time=0.1, interval=0.01)
    integrator_init = "NoInit"

    def build(self):
        self.inertia = Inertia(J=1.0, phi={"start": 0, "fixed": True},
                               w={"start": 0, "fixed": True}, a={"start": 0, "fixed": True})
        self.friction = BearingFriction(tau_pos=[[0, 1.0]])
        self.torque = Torque()
        self.speed = SpeedSensor()
        self.gain = Gain(k=-1)
        self.integrator = Integrator(initType=self.integrator_init)
        connect(self.torque.flange, self.inertia.flange_a)
        connect(self.inertia.flange_b, self.friction.flange_a)
        connect(self.inertia.flange_b, self.speed.flange)
        connect(self.speed.w, self.gain.u)
        connect(self.gain.y, self.integrator.u)
        connect(self.integrator.y, self.torque.tau)


def test_repro_nan_initialisation_of_a_stuck_friction():
    res = simulate(StuckAtRest)
    np.testing.assert_allclose(res["integrator.y"], 0.0, atol=1e-12)
    np.testing.assert_allclose(res["friction.sa"], 0.0, atol=1e-12)




class StuckAtRestFixedIntegrator(StuckAtRest):
    """As StuckAtRest with the integrator started at 0: a = 0 is then redundant (and holds)."""
    integrator_init = "InitialState"


def test_repro_redundant_initial_equation_checked_before_the_modes_settle():
    """Fixed: the initialisation used to check redundant initial equations are checked inside
    the first pass of the discrete fixed point, with the discrete start values (locked =
    false), so a consistent redundant equation (a = 0 of a stuck inertia) is reported as
    violated (residual = tau0_max) before 'locked' has its initial value"""
    res = simulate(StuckAtRestFixedIntegrator)
    np.testing.assert_allclose(res["inertia.w"], 0.0, atol=1e-12)




class LightStop(Model):
    """J = 1 g.m2 spinning at 1 rad/s against 1 N.m friction with 0.5 N.m drive: it stops at
    t = J*w0/(1 - 0.5) = 2 ms and stays stuck (0.5 N.m < breakaway 1 N.m)."""
    experiment = Experiment(stop_time=0.01, interval=1e-4)

    def build(self):
        self.inertia = Inertia(J=1e-3, phi={"start": 0, "fixed": True},
                               w={"start": 1.0, "fixed": True})
        self.friction = BearingFriction(tau_pos=[[0, 1.0]])
        self.torque = ConstantTorque(tau_constant=0.5)
        connect(self.torque.flange, self.inertia.flange_a)
        connect(self.inertia.flange_b, self.friction.flange_a)


def test_repro_friction_stop_of_a_light_inertia():
    """When a light inertia on BearingFriction stops (|net torque| < tau0_max), a plain
    fixed-point iteration over the discrete values never tries 'locked': the algebraic
    solution for startForward lands at sa < -tau0_max and the one for startBackward at
    sa > tau0_max (J small), so they alternate forever. Only the consistent combination of
    the relations (all false: stuck) ends it; Simulator.settle searches the relations that
    switch in the cycle."""
    res = simulate(LightStop)
    after = res.time > 2.1e-3
    np.testing.assert_allclose(res["inertia.w"][after], 0.0, atol=1e-8)
    assert np.all(res["friction.mode"][after] == 0)
    assert res.value("friction.tau", 5e-3) == pytest.approx(0.5)


ALIASED_DERIVATIVE_BUG = (
    "compiler (initial system, since 530b402): an initial equation on der(v), where v is a "
    "second name of a state's derivative (v = der(q), q = phi, w = der(phi)), is declared "
    "redundant and its residual keeps the symbol der(v), which is no unknown of the initial "
    "system: building the CasADi function 'init_redundant' fails ('variables [der(v)] are "
    "free'). RobotR3's InitializeFlange (a_start) hits this at compile time")


class AliasedSpeedAccelStart(Model):
    """der(w) = -4*phi with w = der(phi); a second name of the speed, v = der(q), q = phi,
    carries the initial conditions v = 0 and der(v) = -2, so phi(0) = 0.5."""
    experiment = Experiment(stop_time=1.0, interval=0.1)
    phi = Variable()
    w = Variable()
    q = Variable()
    v = Variable()

    def equations(self):
        return [self.w == der(self.phi), der(self.w) == -4.0 * self.phi,
                self.q == self.phi, self.v == der(self.q)]

    def initial_equations(self):
        return [self.v == 0, der(self.v) == -2.0]


def test_repro_initial_equation_on_the_derivative_of_an_aliased_speed():
    res = simulate(AliasedSpeedAccelStart)
    np.testing.assert_allclose(res["phi"], 0.5 * np.cos(2 * res.time), atol=1e-5)


class Breakaway(Model):
    """J = 1 kg.m2 held by bearing friction (tau0 = 1 N.m, breakaway peak*tau0 = 1.5 N.m)
    under a torque 2*t N.m: it breaks away at t = 0.75 s with a = 1.5 - 1 = 0.5 rad/s2."""
    experiment = Experiment(stop_time=1.0, interval=0.01)

    def build(self):
        self.inertia = Inertia(J=1.0, phi={"start": 0, "fixed": True},
                               w={"start": 0, "fixed": True})
        self.friction = BearingFriction(tau_pos=[[0, 1.0]], peak=1.5)
        self.torque = Torque()
        connect(self.torque.flange, self.inertia.flange_a)
        connect(self.inertia.flange_b, self.friction.flange_a)

    def equations(self):
        from acausal import time
        return [self.torque.tau == 2.0 * time]


def test_breakaway_slides_forward_in_the_same_event():
    """At the breakaway w = 0 with a > 0: w > 0 holds just after the instant, so the event
    iteration goes stuck -> forward at once (as Dymola's RobotR3 reference: startForward is
    never true at an output row) rather than stopping at startForward and waiting for a
    second event where w has become positive. (sa = 2t while stuck: the breakaway is a time
    event here, the rule is the same for state events.)"""
    res = simulate(Breakaway)
    t, mode = res.time, res["friction.mode"]
    assert np.all(res["friction.startForward"] == 0)
    breakaway = t[np.argmax(mode != 0)]
    assert breakaway == pytest.approx(0.75, abs=1e-9)
    assert np.all(mode[t < breakaway] == 0) and np.all(mode[t > breakaway] == 1)
    # one event at the breakaway, not two (t = 0.5, where sa passes tau0, is another)
    assert [round(e, 9) for e, _ in res.events if abs(e - 0.75) < 0.01] == [0.75]
    after = t > breakaway
    # sliding: J*a = 2t - 1, so w = (t^2 - t) - (0.75^2 - 0.75) from the breakaway
    np.testing.assert_allclose(res["inertia.w"][after],
                               t[after] ** 2 - t[after] - (0.75 ** 2 - 0.75), atol=1e-6)
