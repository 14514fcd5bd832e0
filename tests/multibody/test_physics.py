"""acausal.library.mechanics.multibody: physical invariants, closed forms and parameter checks.

- conservative chains (no damping): total energy constant;
- free bodies without gravity coupled by a spring: linear and angular momentum constant;
- a kinematic loop (Fourbar1): loop-closure residual;
- closed forms: free fall, point gravity, static reactions, sensors, joints;
- invalid geometry and mass data raise ParameterError naming the component.

Tests that hit a compiler or solver problem are xfail(strict=True) with the problem in the
reason; the minimal reproducers of those problems (written with acausal.lang only, except
where a library component is the shortest way to show it) are at the end of the file.
"""
from __future__ import annotations

import importlib.util
import math
import re
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from acausal import (Experiment, Model, ModelError, Parameter, ParameterError, Variable,
                     connect, der)
from acausal.compiler.errors import StructuralError
from acausal.compiler.pipeline import compile_model
from acausal.library.blocks.sources import Constant
from acausal.library.mechanics import multibody as mb
from acausal.library.mechanics import rotational as rot
from acausal.simulate import options_for, simulate
from acausal.solver.simulate import Simulator, parameter_vector

G = 9.80665
MODELS = Path(__file__).resolve().parents[2] / "models" / "msl"

TEARING_ZERO_PIVOT = (
    "compiler (sort_tear): tearing solves an equation explicitly for a variable whose "
    "coefficient is zero at the operating point (sin(phi) of a revolute joint at phi = 0, a "
    "rotation-matrix entry); the right-hand side is NaN there, or singular when the "
    "trajectory crosses it (reproducer: test_repro_runtime_zero_pivot)")
# --- helpers ------------------------------------------------------------------------------------
def load_model(name: str):
    """The Model class `name` of models/msl/<name>.py."""
    spec = importlib.util.spec_from_file_location(f"msl_model_{name}", MODELS / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return getattr(module, name)


def body_data(compiled, body):
    """m, r_CM, I (about the centre of mass, in frame_a) of Body `body` from the parameters."""
    v = compiled.tree.values
    m = v[f"{body}.m"]
    r = np.array([v[f"{body}.r_CM[{i}]"] for i in (1, 2, 3)])
    I = np.array([[v[f"{body}.I_11"], v[f"{body}.I_21"], v[f"{body}.I_31"]],
                  [v[f"{body}.I_21"], v[f"{body}.I_22"], v[f"{body}.I_32"]],
                  [v[f"{body}.I_31"], v[f"{body}.I_32"], v[f"{body}.I_33"]]])
    return m, r, I


def body_motion(res, body, r_CM):
    """T (3x3xN), centre-of-mass position and velocity in the world frame, w_a (3xN)."""
    T = np.stack([[res[f"{body}.frame_a.R.T[{i},{j}]"] for j in (1, 2, 3)] for i in (1, 2, 3)])
    r0 = np.stack([res[f"{body}.frame_a.r_0[{i}]"] for i in (1, 2, 3)])
    v0 = np.stack([res[f"{body}.v_0[{i}]"] for i in (1, 2, 3)])
    w = np.stack([res[f"{body}.w_a[{i}]"] for i in (1, 2, 3)])
    rc = r0 + np.einsum("jin,j->in", T, r_CM)
    vc = v0 + np.einsum("jin,jn->in", T, np.cross(w.T, r_CM).T)
    return T, rc, vc, w


def energy(res, compiled, bodies):
    """Total energy (kinetic + potential in uniform gravity along -y) and kinetic energy."""
    E = K = 0
    for b in bodies:
        m, r, I = body_data(compiled, b)
        _, rc, vc, w = body_motion(res, b, r)
        ke = 0.5 * m * np.sum(vc ** 2, 0) + 0.5 * np.einsum("in,ij,jn->n", w, I, w)
        E, K = E + ke + m * G * rc[1], K + ke
    return E, K


def momenta(res, compiled, bodies):
    """Total linear momentum and angular momentum about the world origin (3xN each)."""
    p = L = 0
    for b in bodies:
        m, r, I = body_data(compiled, b)
        T, rc, vc, w = body_motion(res, b, r)
        p = p + m * vc
        L = L + np.einsum("jin,jn->in", T, I @ w) + m * np.cross(rc.T, vc.T).T
    return p, L


class ConservativeDoublePendulum(Model):
    """MSL's DoublePendulum without the damper (and without the axis flange)."""
    experiment = Experiment(stop_time=20.0, interval=0.01, tolerance=1e-8)

    def build(self):
        self.world = mb.World()
        self.revolute1 = mb.Revolute(phi={"fixed": True}, w={"fixed": True})
        self.boxBody1 = mb.BodyBox(r=[0.5, 0, 0], width=0.06)
        self.revolute2 = mb.Revolute(phi={"fixed": True}, w={"fixed": True})
        self.boxBody2 = mb.BodyBox(r=[0.5, 0, 0], width=0.06)
        connect(self.world.frame_b, self.revolute1.frame_a)
        connect(self.revolute1.frame_b, self.boxBody1.frame_a)
        connect(self.boxBody1.frame_b, self.revolute2.frame_a)
        connect(self.revolute2.frame_b, self.boxBody2.frame_a)


class Chain(Model):
    """Six box links on revolute joints about z, no damping; the first joint starts at 0.3
    rad, the others at 0.1 rad, all at rest."""
    experiment = Experiment(stop_time=20.0, interval=0.01, tolerance=1e-8)
    n = 6
    phi_start = (0.3, 0.1, 0.1, 0.1, 0.1, 0.1)

    def build(self):
        self.world = mb.World()
        self.joint = [mb.Revolute(phi={"fixed": True, "start": self.phi_start[k]},
                                  w={"fixed": True}) for k in range(self.n)]
        self.link = [mb.BodyBox(r=[0.5, 0, 0], width=0.06) for _ in range(self.n)]
        prev = self.world.frame_b
        for j, link in zip(self.joint, self.link):
            connect(prev, j.frame_a)
            connect(j.frame_b, link.frame_a)
            prev = link.frame_b


def relative_drift(res, compiled, bodies):
    E, K = energy(res, compiled, bodies)
    return np.max(np.abs(E - E[0])) / np.max(K)


DP_BODIES = ["boxBody1.body", "boxBody2.body"]
CHAIN_BODIES = [f"link[{k + 1}].body" for k in range(6)]


# --- energy -------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def double_pendulum():
    return compile_model(ConservativeDoublePendulum)


def test_double_pendulum_energy_at_rtol_1e8(double_pendulum):
    """The default integrator (CVODES, BDF) drifts 4.9e-6 at rtol 1e-8: its local error
    test does not keep the energy of a chaotic motion to 1e-7 over 20 s (Adams: 1.6e-6)."""
    res = simulate(double_pendulum)
    assert res.status == "ok"
    assert relative_drift(res, double_pendulum, DP_BODIES) < 1e-5


def test_double_pendulum_energy_to_1e7_at_rtol_1e8_with_radau(double_pendulum):
    """Radau IIA (order 5) at the same rtol 1e-8: 7e-9."""
    res = simulate(double_pendulum, solver="radau")
    assert res.status == "ok"
    assert relative_drift(res, double_pendulum, DP_BODIES) < 1e-7


def test_double_pendulum_energy_is_conserved_at_rtol_1e10(double_pendulum):
    res = simulate(double_pendulum, tolerance=1e-10)
    assert relative_drift(res, double_pendulum, DP_BODIES) < 1e-7


@pytest.fixture(scope="module")
def chain():
    return compile_model(Chain)


def test_six_link_chain_states_and_energy_at_rtol_1e8(chain):
    assert chain.emitted.x_names == [f"joint[{k}].{v}" for k in range(1, 7) for v in ("phi", "w")]
    res = simulate(chain)
    assert res.status == "ok"
    assert relative_drift(res, chain, CHAIN_BODIES) < 1e-5


def test_six_link_chain_energy_to_1e7_at_rtol_1e8_with_radau(chain):
    """The 6-link chain over 20 s at rtol 1e-8 with Radau IIA (an index-1 DAE: the joint
    accelerations and four cut forces are iteration variables): 2.6e-9."""
    res = simulate(chain, solver="radau")
    assert res.status == "ok"
    assert relative_drift(res, chain, CHAIN_BODIES) < 1e-7


class StraightChain(Chain):
    """The chain with its outer links in line (joints 2..6 at phi = 0)."""
    phi_start = (0.3, 0.0, 0.0, 0.0, 0.0, 0.0)


def test_six_link_chain_energy_to_1e7():
    c = compile_model(StraightChain)
    res = simulate(c, tolerance=1e-10, stop_time=2.0)
    assert relative_drift(res, c, CHAIN_BODIES) < 1e-7


# --- free bodies --------------------------------------------------------------------------------
class TwoFreeBodies(Model):
    """Two free bodies without gravity, coupled by a spring between frame_b of the first and
    frame_a of the second; both start translating and spinning."""
    experiment = Experiment(stop_time=5.0, interval=0.01, tolerance=1e-9)

    def build(self):
        self.world = mb.World(gravityType="NoGravity")
        self.b1 = mb.BodyShape(m=2, r=[0.3, 0, 0], r_CM=[0.1, 0.05, 0], I_11=0.1, I_22=0.2,
                               I_33=0.3, I_21=0.01, r_0={"start": [0, 0, 0], "fixed": True},
                               v_0={"start": [0.1, 0, 0.2], "fixed": True}, angles_fixed=True,
                               w_0_fixed=True, w_0_start=[1, 2, 3])
        self.b2 = mb.BodyShape(m=1, r=[0.2, 0, 0], r_CM=[0.1, 0, 0], I_11=0.05, I_22=0.1,
                               I_33=0.1, r_0={"start": [1, 0.5, 0], "fixed": True},
                               v_0={"start": [0, -0.3, 0], "fixed": True}, angles_fixed=True,
                               angles_start=[0.3, -0.2, 0.1], w_0_fixed=True,
                               w_0_start=[-1, 0, 0.5], useQuaternions=False)
        self.spring = mb.Spring(c=50, s_unstretched=0.5)
        connect(self.b1.frame_b, self.spring.frame_a)
        connect(self.spring.frame_b, self.b2.frame_a)


def test_free_bodies_conserve_momentum_and_angular_momentum():
    c = compile_model(TwoFreeBodies)
    assert set(c.flat.graph.roots) == {"world.frame_b.R", "b1.body.frame_a.R",
                                       "b2.body.frame_a.R"}
    res = simulate(c)
    assert res.status == "ok"
    bodies = ["b1.body", "b2.body"]
    p, L = momenta(res, c, bodies)
    # initial values: v_0 fixed at frame_a, w fixed (resolved in the world frame)
    assert np.allclose(res["b1.body.w_a[1]"][0], 1.0) and np.allclose(res["b1.v_0[3]"][0], 0.2)
    assert np.max(np.abs(p - p[:, :1])) < 1e-7 * max(1.0, np.max(np.abs(p)))
    assert np.max(np.abs(L - L[:, :1])) < 1e-7 * max(1.0, np.max(np.abs(L)))
    # the spring does work: the motion is not trivial
    assert np.ptp(res["spring.f"]) > 1.0


def test_free_body_quaternion_and_cardan_states_agree():
    """FreeBody with quaternions (default) and with Cardan angles: the same motion."""
    FreeBody = load_model("FreeBody")
    cq = compile_model(FreeBody)
    cc = compile_model(FreeBody, {"body.useQuaternions": False})
    assert any(n.startswith("body.body.Q[") for n in cq.emitted.x_names)
    assert [n for n in cc.emitted.x_names if "phi" in n] == \
        [f"body.body.phi[{i}]" for i in (1, 2, 3)] + [f"body.body.phi_d[{i}]" for i in (1, 2, 3)]
    rq, rc = simulate(cq, stop_time=3.0), simulate(cc, stop_time=3.0)
    for k in ("body.body.w_a[2]", "body.v_0[1]", "body.body.frame_a.r_0[2]",
              "body.body.frame_a.R.T[1,3]"):
        assert np.max(np.abs(rq[k] - rc[k])) < 1e-4
    # |Q| stays 1 (the kinematic equation preserves it)
    q = np.stack([rq[f"body.body.Q[{i}]"] for i in (1, 2, 3, 4)])
    assert np.max(np.abs(np.sum(q ** 2, 0) - 1)) < 1e-6


class FallingPointMass(Model):
    experiment = Experiment(stop_time=1.0, interval=0.01)

    def build(self):
        self.world = mb.World()
        self.mass = mb.PointMass(m=2.0, r_0={"start": [0, 10, 0], "fixed": True},
                                 v_0={"start": [1, 0, 0], "fixed": True}, stateSelect="prefer")


def test_point_mass_falls_freely():
    res = simulate(FallingPointMass)
    t = res.time
    assert np.allclose(res["mass.r_0[2]"], 10 - 0.5 * G * t ** 2, atol=1e-6)
    assert np.allclose(res["mass.r_0[1]"], t, atol=1e-6)
    assert np.allclose(res["mass.a_0[2]"], -G, atol=1e-6)


class PointGravityOrbit(Model):
    """A point mass on a circular orbit around the origin (mu = 1, r = 1, v = 1)."""
    experiment = Experiment(stop_time=2 * math.pi, interval=0.01, tolerance=1e-9)

    def build(self):
        self.world = mb.World(gravityType="PointGravity", mu=1.0)
        self.mass = mb.PointMass(m=1.0, r_0={"start": [1, 0, 0], "fixed": True},
                                 v_0={"start": [0, 1, 0], "fixed": True}, stateSelect="prefer")


def test_point_gravity_circular_orbit():
    res = simulate(PointGravityOrbit)
    r = np.hypot(res["mass.r_0[1]"], res["mass.r_0[2]"])
    assert np.max(np.abs(r - 1)) < 1e-6
    assert abs(res["mass.r_0[1]"][-1] - 1) < 1e-5 and abs(res["mass.r_0[2]"][-1]) < 1e-5


# --- loops --------------------------------------------------------------------------------------
def test_fourbar_loop_closes():
    Fourbar1 = load_model("Fourbar1")
    c = compile_model(Fourbar1)
    assert c.emitted.x_names == ["j1.phi", "j1.w"]
    assert len(c.flat.graph.cuts) == 1
    res = simulate(c, stop_time=1.0)
    assert res.status == "ok"
    # the cut connection: positions and orientations of both frames agree
    cut = c.flat.graph.cuts[0]
    a, b = cut.a.rsplit(".R", 1)[0], cut.b.rsplit(".R", 1)[0]
    dr = max(np.max(np.abs(res[f"{a}.r_0[{i}]"] - res[f"{b}.r_0[{i}]"])) for i in (1, 2, 3))
    Ta = np.stack([[res[f"{a}.R.T[{i},{j}]"] for j in (1, 2, 3)] for i in (1, 2, 3)])
    Tb = np.stack([[res[f"{b}.R.T[{i},{j}]"] for j in (1, 2, 3)] for i in (1, 2, 3)])
    assert dr < 1e-9 and np.max(np.abs(Ta - Tb)) < 1e-9


def test_fourbar_polishing_by_levels_is_a_full_newton_step():
    """The output points' algebraic variables polished level by level (positions, then
    accelerations and forces, each with its diagonal blocks' Jacobian) agree with one full
    sparse Newton step on all of them; a filter that asks for positions only takes the first
    level and gives the same positions."""
    c = compile_model(load_model("Fourbar1"))
    by_levels = Simulator(c)
    assert [len(cols) for _, cols, _ in by_levels.polish_levels] == [6, 16]
    full = Simulator(c)
    full.polish_levels = None
    opts = options_for(c, stop_time=1.0)
    p = parameter_vector(c)
    a, b = by_levels.run(opts, p), full.run(opts, p)
    for name in ("j2.s", "rev.phi", "der(der(j4.phi))", "b3.frame_b.f[1]", "rev.frame_b.t[1]"):
        scale = 1.0 + np.max(np.abs(b[name]))
        assert np.max(np.abs(a[name] - b[name])) < 1e-8 * scale, name
    positions = by_levels.run(opts, p, variable_filter=r"^j2\.s$")
    assert by_levels._polish_count == 1
    np.testing.assert_array_equal(positions["j2.s"], a["j2.s"])


class SlidingCrank(Model):
    """A crank (revolute about z) and a slider (prismatic along x) joined by a rod: the loop is
    closed by a SphericalSpherical joint (one distance constraint, no orientation residue).
    phi0 = 0 puts the rod along x, where the compiler divides by eRod_a[2] = 0."""
    experiment = Experiment(stop_time=1.0, interval=0.01)
    phi0 = 0.3
    slider_line = None          # a point of the slider's line other than the origin

    def build(self):
        self.world = mb.World(gravityType="NoGravity")
        self.crank_joint = mb.Revolute(useAxisFlange=True,
                                       phi={"fixed": True, "start": self.phi0},
                                       w={"fixed": True, "start": 2 * math.pi})
        self.inertia = rot.Inertia(J=1)
        self.crank = mb.BodyShape(r=[0.1, 0, 0], m=0.5)
        self.slider = mb.Prismatic(n=[1, 0, 0], s={"start": 0.4})
        self.slider_mass = mb.Body(m=1)
        self.rod = mb.SphericalSpherical(rodLength=0.3, rRod_0={"start": [0.3, 0, 0]})
        connect(self.world.frame_b, self.crank_joint.frame_a)
        connect(self.inertia.flange_b, self.crank_joint.axis)
        connect(self.crank_joint.frame_b, self.crank.frame_a)
        if self.slider_line is None:
            connect(self.world.frame_b, self.slider.frame_a)
        else:
            self.offset = mb.FixedTranslation(r=list(self.slider_line))
            connect(self.world.frame_b, self.offset.frame_a)
            connect(self.offset.frame_b, self.slider.frame_a)
        connect(self.slider.frame_b, self.slider_mass.frame_a)
        connect(self.crank.frame_b, self.rod.frame_a)
        connect(self.rod.frame_b, self.slider.frame_b)


class UnreachableSlider(SlidingCrank):
    """SlidingCrank with the slider's line moved 0.5 m off the crank axis: the crank tip
    (0.1 m) and the rod (0.3 m) cannot reach it, the loop cannot be closed."""

    slider_line = (0.0, 0.5, 0.0)


def test_a_loop_that_cannot_close_names_the_joint_and_the_residual():
    with pytest.raises(ModelError) as info:
        simulate(UnreachableSlider)
    text = str(info.value)
    assert "rod.constraintResidue" in text and "[component, rod]" in text
    residual = float(re.search(r"rod\]: residual (-?[0-9.e+-]+)", text).group(1))
    # the closest the rod end gets to the slider line is 0.5 - 0.1 = 0.4 m > 0.3 m: the
    # residue |rRod|^2 - L^2 stays at or below 0.3^2 - 0.4^2 = -0.07
    assert residual <= -0.07 + 1e-9


class SlidingCrankAtDeadPoint(SlidingCrank):
    phi0 = 0.0


def test_spherical_spherical_rod_closes_a_loop_from_the_dead_point():
    res = simulate(SlidingCrankAtDeadPoint)
    assert res.status == "ok"


def test_spherical_spherical_rod_closes_a_loop():
    c = compile_model(SlidingCrank)
    assert not c.flat.graph.cuts                     # no orientation residue is needed
    res = simulate(c)
    assert res.status == "ok"
    phi, s = res["crank_joint.phi"], res["slider.s"]
    # slider-crank kinematics: s = r*cos(phi) + sqrt(L^2 - (r*sin(phi))^2)
    assert np.max(np.abs(s - (0.1 * np.cos(phi) + np.sqrt(0.09 - (0.1 * np.sin(phi)) ** 2)))) \
        < 1e-7
    assert phi[-1] > 2.0


# --- static reactions and sensors -----------------------------------------------------------------
class HangingBody(Model):
    """A body held by a FixedRotation (90 degrees about z) and a FixedTranslation from the
    world; sensors measure the cut force, position and angles."""
    experiment = Experiment(stop_time=0.5, interval=0.05)

    def build(self):
        self.world = mb.World()
        self.rot = mb.FixedRotation(r=[0, 0, 0], n=[0, 0, 1], angle=90)
        self.cut = mb.CutForceAndTorque(resolveInFrame="world")
        self.bar = mb.FixedTranslation(r=[1, 0, 0])
        self.body = mb.Body(m=2, r_CM=[0.5, 0, 0])
        self.pos = mb.AbsolutePosition(resolveInFrame="world")
        self.angles = mb.AbsoluteAngles()
        self.dist = mb.Distance()
        connect(self.world.frame_b, self.rot.frame_a)
        connect(self.rot.frame_b, self.cut.frame_a)
        connect(self.cut.frame_b, self.bar.frame_a)
        connect(self.bar.frame_b, self.body.frame_a)
        connect(self.body.frame_a, self.pos.frame_a)
        connect(self.body.frame_a, self.angles.frame_a)
        connect(self.world.frame_b, self.dist.frame_a)
        connect(self.body.frame_a, self.dist.frame_b)


def test_static_reaction_and_sensors():
    res = simulate(HangingBody)
    assert res.status == "ok"
    # the bar points along the world y axis after the rotation
    assert np.allclose([res[f"pos.r[{i}]"][-1] for i in (1, 2, 3)], [0, 1, 0], atol=1e-12)
    assert np.allclose([res[f"angles.angles[{i}]"][-1] for i in (1, 2, 3)],
                       [0, 0, math.pi / 2], atol=1e-12)
    assert res["dist.distance"][-1] == pytest.approx(1.0, abs=1e-12)
    # cut force (on the bar side, in world coordinates) carries the weight; torque m*g*1.5
    # about z... the weight acts at x = 0, y = 1.5 after the rotation: no torque about z
    assert res["cut.force[2]"][-1] == pytest.approx(2 * G, rel=1e-12)
    assert abs(res["cut.force[1]"][-1]) < 1e-12
    assert np.allclose([res[f"cut.torque[{i}]"][-1] for i in (1, 2, 3)], 0, atol=1e-10)


class PendulumSensors(Model):
    """Pendulum (point-like body 1 m from the joint) with velocity sensors."""
    experiment = Experiment(stop_time=1.0, interval=0.01, tolerance=1e-8)

    def build(self):
        self.world = mb.World()
        self.rev = mb.Revolute(phi={"fixed": True, "start": 0.5}, w={"fixed": True})
        self.bar = mb.FixedTranslation(r=[1, 0, 0])
        self.body = mb.Body(m=1, I_11=0, I_22=0, I_33=0)
        self.vel = mb.AbsoluteVelocity(resolveInFrame="world")
        self.rel = mb.RelativeVelocity(resolveInFrame="world")
        self.relpos = mb.RelativePosition(resolveInFrame="frame_a")
        connect(self.world.frame_b, self.rev.frame_a)
        connect(self.rev.frame_b, self.bar.frame_a)
        connect(self.bar.frame_b, self.body.frame_a)
        connect(self.body.frame_a, self.vel.frame_a)
        connect(self.world.frame_b, self.rel.frame_a)
        connect(self.body.frame_a, self.rel.frame_b)
        connect(self.world.frame_b, self.relpos.frame_a)
        connect(self.body.frame_a, self.relpos.frame_b)


def test_pendulum_sensors_and_equation_of_motion():
    res = simulate(PendulumSensors)
    phi, w = res["rev.phi"], res["rev.w"]
    assert np.allclose(res["vel.v[1]"], -np.sin(phi) * w, atol=1e-9)
    assert np.allclose(res["vel.v[2]"], np.cos(phi) * w, atol=1e-9)
    assert np.allclose(res["rel.v_rel[1]"], res["vel.v[1]"], atol=1e-9)
    assert np.allclose(res["relpos.r_rel[1]"], np.cos(phi), atol=1e-12)
    # point mass pendulum: a = -g*cos(phi)/L
    assert np.allclose(res["rev.a"], -G * np.cos(phi), atol=1e-6)


class ForcedBody(Model):
    """A free point-like body pushed by a WorldForce of 3 N along x and a WorldTorque."""
    experiment = Experiment(stop_time=1.0, interval=0.01, tolerance=1e-9)

    def build(self):
        self.world = mb.World(gravityType="NoGravity")
        self.body = mb.Body(m=1.5, I_11=0.5, I_22=0.5, I_33=0.5,
                            r_0={"start": [0, 0, 0], "fixed": True},
                            v_0={"start": [0, 0, 0], "fixed": True},
                            angles_fixed=True, w_0_fixed=True)
        self.force = mb.WorldForce()
        self.torque = mb.WorldTorque()
        self.f = Constant(k=3.0)
        self.t = Constant(k=0.25)
        self.zero = Constant(k=0.0)
        connect(self.force.frame_b, self.body.frame_a)
        connect(self.torque.frame_b, self.body.frame_a)
        connect(self.f.y, self.force.force[0])
        connect(self.zero.y, self.force.force[1])
        connect(self.zero.y, self.force.force[2])
        connect(self.zero.y, self.torque.torque[0])
        connect(self.zero.y, self.torque.torque[1])
        connect(self.t.y, self.torque.torque[2])


def test_world_force_and_torque_accelerate_a_free_body():
    res = simulate(ForcedBody)
    t = res.time
    assert np.allclose(res["body.r_0[1]"], 0.5 * 2.0 * t ** 2, atol=1e-7)
    assert np.allclose(res["body.w_a[3]"], 0.5 * t, atol=1e-7)


class JointCarriesBody(Model):
    """One joint from the world to a body (m = 1 kg, centre of mass 0.5 m along x) in gravity;
    subclasses set the joint."""
    experiment = Experiment(stop_time=0.5, interval=0.01)

    def joint(self):
        raise NotImplementedError

    def build(self):
        self.world = mb.World()
        self.j = self.joint()
        self.body = mb.Body(m=1, r_CM=[0.5, 0, 0])
        connect(self.world.frame_b, self.j.frame_a)
        connect(self.j.frame_b, self.body.frame_a)


class CylindricalOnGravityAxis(JointCarriesBody):
    def joint(self):
        return mb.Cylindrical(n=[0, 1, 0], s={"fixed": True}, v={"fixed": True},
                              phi={"fixed": True}, w={"fixed": True, "start": 1})


class PlanarSwing(JointCarriesBody):
    def joint(self):
        return mb.Planar(n=[0, 0, 1], n_x=[1, 0, 0], s_x={"fixed": True}, s_y={"fixed": True},
                         phi={"fixed": True, "start": 0.3}, v_x={"fixed": True},
                         v_y={"fixed": True}, w={"fixed": True})


class FreeMotionFall(JointCarriesBody):
    def joint(self):
        return mb.FreeMotion(r_rel_a={"fixed": True}, v_rel_a={"fixed": True},
                             angles_fixed=True, angles_start=[0.1, 0.2, 0.3],
                             w_rel_a_fixed=True)


class SphericalPendulum(JointCarriesBody):
    def joint(self):
        return mb.Spherical(enforceStates=True, angles_fixed=True, angles_start=[0.2, 0, 0],
                            w_rel_a_fixed=True, w_rel_a_start=[0, 1, 0])


class UniversalPendulum(JointCarriesBody):
    def joint(self):
        return mb.Universal(phi_a={"fixed": True, "start": 0.3},
                            phi_b={"fixed": True, "start": 0.2}, w_a={"fixed": True},
                            w_b={"fixed": True})


def test_cylindrical_joint_on_the_gravity_axis_falls_and_spins():
    res = simulate(CylindricalOnGravityAxis)
    t = res.time
    assert np.allclose(res["j.s"], -0.5 * G * t ** 2, atol=1e-6)
    assert np.allclose(res["j.w"], 1.0, atol=1e-9)
    assert np.allclose(res["j.prismatic.s"], res["j.s"]) and \
        np.allclose(res["j.revolute.phi"], res["j.phi"])


def test_planar_joint_keeps_the_centre_of_mass_in_free_fall():
    res = simulate(PlanarSwing)
    t, phi = res.time, res["j.phi"]
    y_cm = res["j.s_y"] + 0.5 * np.sin(phi)
    assert np.allclose(y_cm, 0.5 * math.sin(0.3) - 0.5 * G * t ** 2, atol=1e-6)
    assert np.allclose(res["j.s_x"] + 0.5 * np.cos(phi), 0.5 * math.cos(0.3), atol=1e-6)


def test_free_motion_joint_falls_without_rotating():
    res = simulate(FreeMotionFall)
    t = res.time
    assert np.allclose(res["j.r_rel_a[2]"], -0.5 * G * t ** 2, atol=1e-6)
    for i in (1, 2, 3):
        assert np.allclose(res[f"body.w_a[{i}]"], 0, atol=1e-9)


def test_spherical_joint_pendulum_keeps_its_length_and_energy():
    c = compile_model(SphericalPendulum)
    assert sum(n.startswith("j.Q[") for n in c.emitted.x_names) == 4
    res = simulate(c)
    assert res.status == "ok"
    r = np.stack([res[f"body.frame_a.R.T[1,{j}]"] for j in (1, 2, 3)])  # body x axis
    y_cm = 0.5 * r[1]
    v = np.stack([res[f"body.w_a[{i}]"] for i in (1, 2, 3)])
    ke = 0.5 * (0.25 * (v[1] ** 2 + v[2] ** 2) + 0.001 * np.sum(v ** 2, 0))
    E = ke + G * y_cm
    assert np.ptp(y_cm) > 0.05 and np.max(np.abs(E - E[0])) < 1e-5


def test_universal_joint_states():
    c = compile_model(UniversalPendulum)
    assert c.emitted.x_names == ["j.phi_a", "j.phi_b", "j.w_a", "j.w_b"]
    res = simulate(c)
    assert res.status == "ok" and np.ptp(res["j.phi_a"]) > 0.01


# --- parameter errors ----------------------------------------------------------------------------
def _single(component_factory, name="c"):
    class M(Model):
        def build(self):
            self.world = mb.World()
            comp = component_factory()
            setattr(self, name, comp)
            if hasattr(comp, "frame_a"):
                connect(self.world.frame_b, comp.frame_a)
            if hasattr(comp, "frame_b") and hasattr(comp, "frame_a"):
                self.body = mb.Body(m=1)
                connect(comp.frame_b, self.body.frame_a)
    return M


@pytest.mark.parametrize("factory, param", [
    (lambda: mb.Revolute(n=[0, 0, 0]), "c.n"),
    (lambda: mb.Prismatic(n=[0, 0, 0]), "c.n"),
    (lambda: mb.RevolutePlanarLoopConstraint(n=[0, 0, 0]), "c.n"),
    (lambda: mb.FixedRotation(n=[0, 0, 0]), "c.n"),
    (lambda: mb.FixedRotation(rotationType="TwoAxesVectors", n_x=[1, 0, 0], n_y=[2, 0, 0]),
     "c.n_y"),
    (lambda: mb.Planar(n=[0, 0, 1], n_x=[0, 0, 2]), "c.n_x"),
    (lambda: mb.Body(m=-1), "c.m"),
    (lambda: mb.Body(I_11=-0.1), "c.I_11"),
    (lambda: mb.Body(I_11=1, I_22=1, I_33=1, I_21=5), "c.I_11"),
    (lambda: mb.Body(sequence_angleStates=(1, 1, 2)), "c.sequence_angleStates"),
    (lambda: mb.BodyBox(r=[0, 0, 0]), "c.r"),
    (lambda: mb.BodyBox(r=[1, 0, 0], width=0.1, innerWidth=0.2), "c.innerWidth"),
    (lambda: mb.BodyBox(r=[1, 0, 0], density=-1), "c.density"),
    (lambda: mb.BodyCylinder(r=[1, 0, 0], diameter=0.1, innerDiameter=0.2), "c.innerDiameter"),
    (lambda: mb.BodyShape(m=-2), "c.m"),
    (lambda: mb.PointMass(m=-1), "c.m"),
    (lambda: mb.SphericalSpherical(rodLength=0), "c.rodLength"),
    (lambda: mb.SphericalSpherical(m=-1), "c.m"),
    (lambda: mb.UniversalSpherical(rRod_ia=[0, 0, 1]), "c.n1_a"),
    (lambda: mb.Spring(c=-1), "c.c"),
    (lambda: mb.Damper(d=-1), "c.d"),
])
def test_invalid_parameters_name_the_component(factory, param):
    with pytest.raises(ParameterError) as err:
        compile_model(_single(factory))
    assert param in str(err.value)


def test_world_gravity_direction_must_not_be_zero():
    class M(Model):
        def build(self):
            self.world = mb.World(n=[0, 0, 0])
    with pytest.raises(ParameterError, match="world.n"):
        compile_model(M)


def test_missing_world_is_reported():
    class M(Model):
        def build(self):
            self.body = mb.PointMass(m=1)
    with pytest.raises(ModelError, match="needs a World"):
        compile_model(M)


def test_unconnected_joint_is_reported():
    class M(Model):
        def build(self):
            self.world = mb.World()
            self.rev = mb.Revolute()
            connect(self.world.frame_b, self.rev.frame_a)
    with pytest.raises(ModelError, match="rev.frame_b"):
        compile_model(M)


def test_folded_zero_geometry_cannot_be_changed_without_recompiling():
    """r_CM[2] = 0 is folded into the equations; changing it for a run is refused, changing a
    non-zero element works."""
    c = compile_model(load_model("Pendulum"))
    assert simulate(c, stop_time=0.1, parameters={"body.r_CM[1]": 0.4}).status == "ok"
    with pytest.raises(ParameterError, match="body.r_CM"):
        simulate(c, stop_time=0.1, parameters={"body.r_CM[2]": 0.1})
    # as a modifier at compile time it is fine
    c2 = compile_model(load_model("Pendulum"), {"body.r_CM[2]": 0.1})
    assert simulate(c2, stop_time=0.1).status == "ok"


# --- reproducers of compiler problems ---------------------------------------------------------
class ZeroParameterPivot(Model):
    """a + p*b = -x, a + 2*b = 0 with p = 0: regular (a = -x, b = x/2)."""
    experiment = Experiment(stop_time=1.0)
    p = Parameter(0.0)
    x = Variable(1.0, fixed=True)
    a = Variable()
    b = Variable()

    def equations(self):
        return [der(self.x) == self.a, self.a + self.p * self.b == -self.x,
                self.a + 2 * self.b == 0]


def test_zero_parameter_coefficient_is_not_a_pivot():
    """(was a reproducer; the compiler now checks parameter coefficients numerically)"""
    res = simulate(ZeroParameterPivot)
    assert res["x"][-1] == pytest.approx(math.exp(-1), rel=1e-4)


class ZeroAfterSubstitution(Model):
    """k = 0 (a constant alias); w = 3*k is w = 0 only after substitution."""
    experiment = Experiment(stop_time=1.0)
    x = Variable(1.0, fixed=True)
    k = Variable()
    w = Variable()
    a = Variable()
    b = Variable()

    def equations(self):
        return [der(self.x) == self.a, self.k == 0, self.w == 3 * self.k,
                self.a + self.w * self.b == -self.x, self.a + 2 * self.b == 0]


def test_repro_zero_after_substitution():
    res = simulate(ZeroAfterSubstitution)
    assert res["x"][-1] == pytest.approx(math.exp(-1), rel=1e-4)


class RuntimeZeroPivot(Model):
    """a + sin(x - 1)*b = -x, a + 2*b = 0, x(0) = 1: regular for every x."""
    experiment = Experiment(stop_time=1.0)
    x = Variable(1.0, fixed=True)
    a = Variable()
    b = Variable()

    def equations(self):
        return [der(self.x) == self.a, self.a + ca.sin(self.x - 1) * self.b == -self.x,
                self.a + 2 * self.b == 0]


def test_repro_runtime_zero_pivot():
    res = simulate(RuntimeZeroPivot)
    assert res.status == "ok"


class StartExpressionThroughAlias(Model):
    """x (fixed, start = w0 = 2) is an alias of the preferred state y."""
    experiment = Experiment(stop_time=1.0)
    w0 = Parameter(2.0)

    def build(self):
        self.x = Variable(start=self.w0 * 1.0, fixed=True)
        self.y = Variable(state_select="prefer")

    def equations(self):
        return [self.x == self.y, der(self.y) == -self.y]


def test_repro_start_expression_lost_through_alias():
    res = simulate(StartExpressionThroughAlias)
    assert res["y"][0] == pytest.approx(2.0)


class SlidingDamper(Model):
    """A body on a prismatic joint with a line damper from the world origin; the damper's
    variables have no start values (MSL gives none)."""
    experiment = Experiment(stop_time=1.0)

    def build(self):
        self.world = mb.World()
        self.prismatic = mb.Prismatic(n=[0, -1, 0], s={"start": 0.5, "fixed": True},
                                      v={"fixed": True})
        self.body = mb.Body(m=1)
        nostart = {"start": None}
        self.damper = mb.Damper(d=1, length=nostart, s=nostart, r_rel_0=nostart,
                                e_rel_0=nostart)
        connect(self.world.frame_b, self.prismatic.frame_a)
        connect(self.prismatic.frame_b, self.body.frame_a)
        connect(self.world.frame_b, self.damper.frame_a)
        connect(self.prismatic.frame_b, self.damper.frame_b)


def test_state_selection_does_not_need_start_values_of_line_forces():
    """(was a reproducer: the states used to be chosen at the raw start values, where
    |r_rel_0| has no derivative)"""
    c = compile_model(SlidingDamper)
    assert c.emitted.x_names == ["prismatic.s", "prismatic.v"]


# --- more components --------------------------------------------------------------------------
class HangingOnSpringDamper(Model):
    """A point mass (1 kg) hanging from the world origin on a parallel spring-damper
    (c = 100 N/m, d = 20 N.s/m, unstretched 0.5 m) and, beside it, the same on a massive
    Spring (0.4 kg at the middle) and a Damper in parallel. One line force per point mass has
    its frame_b fixed in orientation (fixedRotationAtFrame_b): MSL's way to give a point mass
    on line forces an orientation (two such frames on one mass would be two roots)."""
    experiment = Experiment(stop_time=6.0, interval=0.01)

    def build(self):
        self.world = mb.World()
        self.sd = mb.SpringDamperParallel(c=100, d=20, s_unstretched=0.5,
                                          fixedRotationAtFrame_b=True)
        self.mass = mb.PointMass(m=1, r_0={"start": [0, -0.6, 0], "fixed": True},
                                 v_0={"start": [0, 0, 0], "fixed": True})
        self.bar = mb.FixedTranslation(r=[1, 0, 0])
        self.spring = mb.Spring(c=100, s_unstretched=0.5, m=0.4, fixedRotationAtFrame_b=True)
        self.damper = mb.Damper(d=20)
        self.mass2 = mb.PointMass(m=1, r_0={"start": [1, -0.6, 0], "fixed": True},
                                  v_0={"start": [0, 0, 0], "fixed": True})
        connect(self.world.frame_b, self.sd.frame_a)
        connect(self.sd.frame_b, self.mass.frame_a)
        connect(self.world.frame_b, self.bar.frame_a)
        connect(self.bar.frame_b, self.spring.frame_a)
        connect(self.spring.frame_b, self.mass2.frame_a)
        connect(self.bar.frame_b, self.damper.frame_a)
        connect(self.damper.frame_b, self.mass2.frame_a)


def test_line_forces_hang_a_point_mass_at_the_static_equilibrium():
    res = simulate(HangingOnSpringDamper)
    assert res.status == "ok"
    assert res["sd.s"][-1] == pytest.approx(0.5 + G / 100, abs=1e-5)
    # the spring's point mass (0.4 kg at the middle) hangs half on the body side
    assert res["spring.s"][-1] == pytest.approx(0.5 + (1 + 0.2) * G / 100, abs=1e-5)
    assert res["spring.lineForce.r_CM_0[2]"][-1] == pytest.approx(-res["spring.s"][-1] / 2,
                                                                  abs=1e-9)
    # the damper dissipates: its loss power is positive while it moves
    assert np.all(res["damper.lossPower"] >= -1e-9) and np.max(res["sd.lossPower"]) > 0


class PushedBetweenFrames(Model):
    """Force and torque between the world frame and a free body without gravity (resolved
    in the world frame), and the same through Force + Torque on a second body."""
    experiment = Experiment(stop_time=1.0, interval=0.01, tolerance=1e-9)

    def build(self):
        self.world = mb.World(gravityType="NoGravity")
        kw = dict(m=2, I_11=0.1, I_22=0.1, I_33=0.1, r_0={"start": [1, 0, 0], "fixed": True},
                  v_0={"start": [0, 0, 0], "fixed": True}, angles_fixed=True, w_0_fixed=True)
        self.body1 = mb.Body(**kw)
        self.body2 = mb.Body(**kw)
        self.ft = mb.ForceAndTorque(resolveInFrame="world")
        self.f = mb.Force(resolveInFrame="world")
        self.t = mb.Torque(resolveInFrame="world")
        self.fy = Constant(k=4.0)
        self.tz = Constant(k=0.05)
        self.zero = Constant(k=0.0)
        connect(self.world.frame_b, self.ft.frame_a)
        connect(self.ft.frame_b, self.body1.frame_a)
        connect(self.world.frame_b, self.f.frame_a)
        connect(self.f.frame_b, self.body2.frame_a)
        connect(self.world.frame_b, self.t.frame_a)
        connect(self.t.frame_b, self.body2.frame_a)
        for vec, values in ((self.ft.force, (0, 1, 0)), (self.ft.torque, (0, 0, 2)),
                            (self.f.force, (0, 1, 0)), (self.t.torque, (0, 0, 2))):
            for k, which in enumerate(values):
                src = {0: self.zero, 1: self.fy, 2: self.tz}[which]
                connect(src.y, vec[k])


def test_force_and_torque_between_frames():
    res = simulate(PushedBetweenFrames)
    t = res.time
    for b in ("body1", "body2"):
        assert np.allclose(res[f"{b}.r_0[2]"], 0.5 * 2.0 * t ** 2, atol=1e-7)
        assert np.allclose(res[f"{b}.w_a[3]"], 0.5 * t, atol=1e-7)
    # the reaction on the world frame: -force, and the moment of the force about the origin
    assert np.allclose(res["world.frame_b.f[2]"], -8.0, atol=1e-9)


@pytest.mark.parametrize("kw, expected", [
    (dict(rotationType="TwoAxesVectors", n_x=[0, 1, 0], n_y=[-1, 0, 0]), [0, 1, 0]),
    (dict(rotationType="PlanarRotationSequence", sequence=(3, 1, 2), angles=[90, 0, 0]),
     [0, 1, 0]),
    (dict(rotationType="RotationAxis", n=[0, 1, 0], angle=90), [0, 0, -1]),
])
def test_fixed_rotation_variants(kw, expected):
    class M(Model):
        experiment = Experiment(stop_time=0.1, interval=0.05)

        def build(self):
            self.world = mb.World()
            self.rot = mb.FixedRotation(**kw)
            self.bar = mb.FixedTranslation(r=[1, 0, 0])
            self.body = mb.Body(m=1)
            connect(self.world.frame_b, self.rot.frame_a)
            connect(self.rot.frame_b, self.bar.frame_a)
            connect(self.bar.frame_b, self.body.frame_a)
    res = simulate(M)
    assert np.allclose([res[f"body.r_0[{i}]"][-1] for i in (1, 2, 3)], expected, atol=1e-12)
    # the world frame carries the weight (flow: the force on the world, downwards)
    assert res["world.frame_b.f[2]"][-1] == pytest.approx(-G)


def test_body_box_and_cylinder_mass_properties():
    class M(Model):
        def build(self):
            self.world = mb.World()
            self.box = mb.BodyBox(r=[0.5, 0, 0], width=0.06, height=0.04, innerWidth=0.02,
                                  innerHeight=0.01)
            self.cyl = mb.BodyCylinder(r=[0, 0.4, 0], diameter=0.1, innerDiameter=0.04,
                                       density=2700)
            connect(self.world.frame_b, self.box.frame_a)
            connect(self.world.frame_b, self.cyl.frame_a)
    v = compile_model(M).tree.values
    L, W, H, iW, iH, rho = 0.5, 0.06, 0.04, 0.02, 0.01, 7700
    mo, mi = rho * L * W * H, rho * L * iW * iH
    assert v["box.body.m"] == pytest.approx(mo - mi)
    assert v["box.body.r_CM[1]"] == pytest.approx(0.25)
    assert v["box.body.I_11"] == pytest.approx((mo * (W * W + H * H) -
                                                mi * (iW * iW + iH * iH)) / 12)
    assert v["box.body.I_22"] == pytest.approx((mo * (L * L + H * H) -
                                                mi * (L * L + iH * iH)) / 12)
    assert v["box.body.I_33"] == pytest.approx((mo * (L * L + W * W) -
                                                mi * (L * L + iW * iW)) / 12)
    L, ro, ri, rho = 0.4, 0.05, 0.02, 2700
    mo, mi = rho * math.pi * L * ro ** 2, rho * math.pi * L * ri ** 2
    assert v["cyl.body.m"] == pytest.approx(mo - mi)
    # the cylinder axis is y: the axial inertia is I_22
    assert v["cyl.body.I_22"] == pytest.approx((mo * ro ** 2 - mi * ri ** 2) / 2)
    i_perp = (mo * (L * L + 3 * ro ** 2) - mi * (L * L + 3 * ri ** 2)) / 12
    assert v["cyl.body.I_11"] == pytest.approx(i_perp)
    assert v["cyl.body.I_33"] == pytest.approx(i_perp)
    assert abs(v["cyl.body.I_21"]) < 1e-15 and v["cyl.body.r_CM[2]"] == pytest.approx(0.2)


class RodLengthFromJoint(Model):
    """MT_Joints_SphericalSpherical with computeRodLength: the prismatic joint's position is
    fixed instead, and the rod length (guess 1 m) is computed at initialisation."""
    experiment = Experiment(stop_time=0.1, interval=0.01)
    s0 = 1 - math.sqrt(1.04 ** 2 - 0.2 ** 2)

    def build(self):
        self.world = mb.World()
        self.rod = mb.SphericalSpherical(computeRodLength=True, rodLength=1.0, m=1,
                                         rRod_0={"start": [1, 0.2, 0]})
        self.prismatic = mb.Prismatic(s={"fixed": True, "start": self.s0})
        self.fixed = mb.Fixed(r=[1, 0.2, 0])
        connect(self.world.frame_b, self.rod.frame_a)
        connect(self.rod.frame_b, self.prismatic.frame_a)
        connect(self.prismatic.frame_b, self.fixed.frame_b)


def test_sphericalspherical_computes_its_rod_length_at_initialisation():
    res = simulate(RodLengthFromJoint)
    assert res.status == "ok"
    assert np.allclose(res["rod.rodLength"], 1.04, rtol=1e-9)
    assert np.allclose(res["prismatic.s"], RodLengthFromJoint.s0, rtol=1e-9)


class PlanarFourbar(Model):
    """Planar four-bar in the x-y plane in gravity: crank (0.3 m) on j1 at the origin,
    coupler (1 m) on j2, rocker (0.7 m) on j4 at (1, 0, 0); the loop is cut by a
    RevolutePlanarLoopConstraint (j3: two position constraints, no orientation residue).
    Generic start (crank at 1.2 rad); j2 and j4 start from guesses."""
    experiment = Experiment(stop_time=1.0, interval=0.01, tolerance=1e-9)
    n = (0.0, 0.0, 1.0)          # the joint axes

    def closing_joint(self):
        return mb.RevolutePlanarLoopConstraint(n=list(self.n))

    def build(self):
        n = list(self.n)
        self.world = mb.World()
        self.j1 = mb.Revolute(n=n, phi={"fixed": True, "start": 1.2},
                              w={"fixed": True, "start": 1.0}, stateSelect="always")
        self.crank = mb.BodyBox(r=[0.3, 0, 0], width=0.02)
        self.j2 = mb.Revolute(n=n, phi={"start": -0.8})
        self.coupler = mb.BodyBox(r=[1.0, 0, 0], width=0.02)
        self.base = mb.FixedTranslation(r=[1.0, 0, 0])
        self.j4 = mb.Revolute(n=n, phi={"start": 1.9})
        self.rocker = mb.BodyBox(r=[0.7, 0, 0], width=0.02)
        self.j3 = self.closing_joint()
        connect(self.world.frame_b, self.j1.frame_a)
        connect(self.j1.frame_b, self.crank.frame_a)
        connect(self.crank.frame_b, self.j2.frame_a)
        connect(self.j2.frame_b, self.coupler.frame_a)
        connect(self.world.frame_b, self.base.frame_a)
        connect(self.base.frame_b, self.j4.frame_a)
        connect(self.j4.frame_b, self.rocker.frame_a)
        connect(self.coupler.frame_b, self.j3.frame_a)
        connect(self.j3.frame_b, self.rocker.frame_b)


def test_planar_loop_constraint_closes_a_four_bar_and_conserves_energy():
    c = compile_model(PlanarFourbar)
    assert c.emitted.x_names == ["j1.phi", "j1.w"] and not c.flat.graph.cuts
    res = simulate(c)
    assert res.status == "ok"
    gap = max(np.max(np.abs(res[f"coupler.frame_b.r_0[{i}]"] - res[f"rocker.frame_b.r_0[{i}]"]))
              for i in (1, 2, 3))
    assert gap < 1e-9
    E, K = energy(res, c, ["crank.body", "coupler.body", "rocker.body"])
    assert np.max(np.abs(E - E[0])) < 1e-6 * np.max(K)
    assert np.ptp(res["j4.phi"]) > 0.1


class PlanarFourbarOfRevolutes(PlanarFourbar):
    """PlanarFourbar closed by a plain Revolute j3: a planar loop of revolute joints, whose
    full orientation residue over-determines the loop."""

    def closing_joint(self):
        return mb.Revolute(n=list(self.n))


class TiltedPlanarFourbarOfRevolutes(PlanarFourbarOfRevolutes):
    """The same with the parallel axes along (0, 0.6, 0.8) (the links stay perpendicular)."""
    n = (0.0, 0.6, 0.8)


@pytest.mark.parametrize("model", [PlanarFourbarOfRevolutes, TiltedPlanarFourbarOfRevolutes])
def test_planar_loop_of_revolutes_is_diagnosed_with_the_loop_named(model):
    with pytest.raises(StructuralError) as info:
        compile_model(model)
    text = str(info.value)
    hint = next(line for line in text.splitlines() if "kinematic loop" in line)
    for part in ("j1 (Revolute)", "j2 (Revolute)", "j3 (Revolute)", "j4 (Revolute)",
                 "crank (BodyBox)", "coupler (BodyBox)", "rocker (BodyBox)",
                 "base (FixedTranslation)", "RevolutePlanarLoopConstraint", "planar"):
        assert part in hint, (part, hint)


class CrankWithUniversalSpherical(SlidingCrank):
    """SlidingCrank with a UniversalSpherical rod (with a body on its frame_ia)."""

    def build(self):
        self.world = mb.World(gravityType="NoGravity")
        self.crank_joint = mb.Revolute(useAxisFlange=True,
                                       phi={"fixed": True, "start": self.phi0},
                                       w={"fixed": True, "start": 2 * math.pi})
        self.inertia = rot.Inertia(J=1)
        self.crank = mb.BodyShape(r=[0.1, 0, 0], m=0.5)
        self.slider = mb.Prismatic(n=[1, 0, 0], s={"start": 0.4})
        self.slider_mass = mb.Body(m=1)
        self.rod = mb.UniversalSpherical(rRod_ia=[0.3, 0, 0], n1_a=[0, 0, 1])
        self.rodBody = mb.Body(m=0.2, r_CM=[0.15, 0, 0])
        connect(self.world.frame_b, self.crank_joint.frame_a)
        connect(self.inertia.flange_b, self.crank_joint.axis)
        connect(self.crank_joint.frame_b, self.crank.frame_a)
        connect(self.world.frame_b, self.slider.frame_a)
        connect(self.slider.frame_b, self.slider_mass.frame_a)
        connect(self.crank.frame_b, self.rod.frame_a)
        connect(self.rod.frame_b, self.slider.frame_b)
        connect(self.rod.frame_ia, self.rodBody.frame_a)


def test_universal_spherical_rod_closes_a_loop():
    """The start values are not a consistent point of this loop (crank T = identity while
    phi = 0.3): the states are chosen at a generic point; the slider-crank kinematics hold."""
    c = compile_model(CrankWithUniversalSpherical)
    res = simulate(c)
    assert res.status == "ok"
    phi, s = res["crank_joint.phi"], res["slider.s"]
    assert np.max(np.abs(s - (0.1 * np.cos(phi) + np.sqrt(0.09 - (0.1 * np.sin(phi)) ** 2)))) \
        < 1e-7
    assert phi[-1] > 2.0


class MountedDrive(Model):
    """A 1-D torque source (3 N.m) between an inertia and a Mounting1D fixed in the world:
    the reaction torque reaches the world frame about the axis n."""
    experiment = Experiment(stop_time=1.0, interval=0.01)

    def build(self):
        self.world = mb.World(gravityType="NoGravity")
        self.mounting = mb.Mounting1D(n=[0, 0, 1])
        self.torque = rot.Torque(useSupport=True)
        self.inertia = rot.Inertia(J=2, phi={"fixed": True, "start": 0},
                                   w={"fixed": True, "start": 0})
        self.tau = Constant(k=3.0)
        connect(self.world.frame_b, self.mounting.frame_a)
        connect(self.torque.support, self.mounting.flange_b)
        connect(self.torque.flange, self.inertia.flange_a)
        connect(self.tau.y, self.torque.tau)


def test_mounting1d_passes_the_support_torque_to_the_frame():
    res = simulate(MountedDrive)
    assert res["inertia.w"][-1] == pytest.approx(1.5)
    assert np.allclose(res["mounting.frame_a.t[3]"], 3.0)
    assert np.allclose(res["world.frame_b.t[3]"], -3.0)
    assert np.allclose(res["mounting.flange_b.phi"], 0.0)
