"""Higher-index models: Pantelides + dummy derivatives against independent references."""
import casadi as ca
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from acausal import Experiment, Model, Variable, connect, time
from acausal.compiler.pipeline import compile_model
from acausal.simulate import simulate

from .components import (Capacitor, ConstantVoltage, Fixed, Ground, Inductor, Mass, Resistor,
                         SignalVoltage, Spring)
from .models import (CL_C1, CL_C2, PEND_G, PEND_L, PEND_M, PEND_TH0, RC_R, RC_V,
                     CapacitorLoop, CartesianPendulum, MinimalPendulum, rc_reference)


@pytest.fixture(scope="module")
def pendulum():
    compiled = compile_model(CartesianPendulum)
    return compiled, simulate(compiled)


@pytest.fixture(scope="module")
def minimal():
    return simulate(MinimalPendulum)


def test_pendulum_state_selection_and_dummy_derivatives(pendulum):
    compiled, _ = pendulum
    red = compiled.reduced
    states = [s.name() for s in red.states]
    # index 3: two of the four differential variables remain states; x and vx have fixed
    # start values and |x| < |y| at the start, so the constraint is solved for y
    assert sorted(states) == ["vx", "x"], states
    assert sorted(compiled.emitted.x_names) == ["vx", "x"]
    # the constraint was differentiated twice, the kinematic equations once
    texts = [t for t, _ in red.differentiated]
    assert max(k for _, k in red.differentiated) == 2
    assert sum("sq(x)" in t for t in texts) == 2, texts
    # dummy derivatives of the variables that are no longer states
    for d in ("der(y)", "der(vy)"):
        assert d in red.dummies, red.dummies
    for d in red.dummies:
        assert d not in {s.name() for s in red.state_derivatives}
    # the square index-1 system
    assert len(red.equations) == len(red.unknowns)
    assert "dummy derivatives" in compiled.report()


def test_pendulum_consistent_initialisation(pendulum):
    _, res = pendulum
    x0, y0 = PEND_L * np.sin(PEND_TH0), -PEND_L * np.cos(PEND_TH0)
    assert res["x"][0] == pytest.approx(x0, abs=1e-14)
    assert res["y"][0] == pytest.approx(y0, abs=1e-12)
    assert res["vx"][0] == 0.0
    assert res["vy"][0] == pytest.approx(0.0, abs=1e-12)
    # at rest: lambda L = m g cos(theta)
    assert res["lam"][0] == pytest.approx(PEND_M * PEND_G * np.cos(PEND_TH0) / PEND_L,
                                          rel=1e-10)


def test_pendulum_keeps_the_length_constraint_without_drift(pendulum):
    _, res = pendulum
    assert res.status == "ok" and res.time[-1] == 10.0
    g = res["x"] ** 2 + res["y"] ** 2 - PEND_L ** 2
    assert np.max(np.abs(g)) < 1e-9, np.max(np.abs(g))
    # the velocity constraint (first derivative) holds as well
    gv = res["x"] * res["vx"] + res["y"] * res["vy"]
    assert np.max(np.abs(gv)) < 1e-9, np.max(np.abs(gv))


def test_pendulum_angle_matches_minimal_coordinates(pendulum, minimal):
    _, res = pendulum
    np.testing.assert_array_equal(res.time, minimal.time)
    theta = np.arctan2(res["x"], -res["y"])
    err = np.max(np.abs(theta - minimal["theta"]))
    assert err < 1e-6, err
    # lambda: the rod force over L, m (L omega^2 + g cos theta) / L
    lam_ref = PEND_M * (PEND_L * minimal["omega"] ** 2 + PEND_G * np.cos(minimal["theta"])) \
        / PEND_L
    assert np.max(np.abs(res["lam"] - lam_ref)) / np.max(np.abs(lam_ref)) < 1e-5


def test_minimal_pendulum_against_scipy(minimal):
    """The reference itself, cross-checked against an independent integrator."""
    sol = solve_ivp(lambda t, s: [s[1], -PEND_G / PEND_L * np.sin(s[0])], (0, 10),
                    [PEND_TH0, 0.0], method="DOP853", rtol=1e-12, atol=1e-12,
                    dense_output=True)
    assert np.max(np.abs(minimal["theta"] - sol.sol(minimal.time)[0])) < 1e-7


@pytest.fixture(scope="module")
def cap_loop():
    compiled = compile_model(CapacitorLoop)
    return compiled, simulate(compiled)


def test_capacitor_loop_structure(cap_loop):
    compiled, _ = cap_loop
    red = compiled.reduced
    # two capacitor voltages, one degree of freedom
    assert len(red.states) == 1
    assert red.states[0].name() in ("c1.v", "c2.v", "r.n.v")
    assert red.differentiated, "the loop constraint must be differentiated"
    assert red.dummies, "one capacitor's derivative must become a dummy"
    assert any(d in red.dummies for d in ("der(c1.v)", "der(c2.v)"))


def test_capacitor_loop_matches_rc_with_summed_capacitance(cap_loop):
    _, res = cap_loop
    assert res.status == "ok"
    t = res.time
    ref = rc_reference(t, C=CL_C1 + CL_C2)
    for name in ("c1.v", "c2.v"):
        err = np.max(np.abs(res[name] - ref)) / RC_V
        assert err < 1e-5, (name, err)
    # the source current splits in proportion to the capacitances
    i = RC_V / RC_R * np.exp(-t / (RC_R * (CL_C1 + CL_C2)))
    assert np.max(np.abs(res["r.i"] - i)) < 1e-5 * RC_V / RC_R
    assert np.max(np.abs(res["c1.i"] - i * CL_C1 / (CL_C1 + CL_C2))) < 1e-5 * RC_V / RC_R
    np.testing.assert_allclose(res["c1.i"] + res["c2.i"], res["r.i"], rtol=0, atol=1e-12)
    # the start value c1.v = 0 holds for both capacitors
    assert res["c1.v"][0] == 0.0 and abs(res["c2.v"][0]) < 1e-14


# --- more index-2 structures ----------------------------------------------------------------
class SourceAcrossCapacitor(Model):
    """A capacitor directly across u = 2 sin(3t): its current is C du/dt (differentiating
    the source equation, which depends on time)."""
    experiment = Experiment(stop_time=2.0, interval=0.01, tolerance=1e-8)

    def build(self):
        self.src = SignalVoltage(lambda s: 2.0 * ca.sin(3.0 * time))
        self.c = Capacitor(C=0.5)
        self.r = Resistor(R=2.0)
        self.g = Ground()
        connect(self.src.p, self.c.p)
        connect(self.c.n, self.g.p)
        connect(self.src.p, self.r.p)
        connect(self.r.n, self.g.p)
        connect(self.src.n, self.g.p)


def test_capacitor_across_a_source_has_no_state():
    compiled = compile_model(SourceAcrossCapacitor)
    assert compiled.reduced.states == []
    assert "der(c.v)" in compiled.reduced.dummies
    res = simulate(compiled)
    t = res.time
    np.testing.assert_allclose(res["c.i"], 0.5 * 6.0 * np.cos(3.0 * t), rtol=0, atol=1e-13)
    np.testing.assert_allclose(res["src.i"], -(3.0 * np.cos(3.0 * t) + np.sin(3.0 * t)),
                               rtol=0, atol=1e-13)


L1, L2, RL_R = 0.3, 0.2, 2.0


class SeriesInductors(Model):
    """Two inductors in series (their currents are equal: an inductor cut-set)."""
    experiment = Experiment(stop_time=2.0, interval=0.01, tolerance=1e-8)

    def build(self):
        self.src = ConstantVoltage(V=RC_V)
        self.l1 = Inductor(L=L1, i={"start": 0.0, "fixed": True})
        self.l2 = Inductor(L=L2)
        self.r = Resistor(R=RL_R)
        self.g = Ground()
        connect(self.src.p, self.l1.p)
        connect(self.l1.n, self.l2.p)
        connect(self.l2.n, self.r.p)
        connect(self.r.n, self.g.p)
        connect(self.src.n, self.g.p)


def test_series_inductors_match_rl_with_summed_inductance():
    compiled = compile_model(SeriesInductors)
    assert len(compiled.reduced.states) == 1
    res = simulate(compiled)
    tau = (L1 + L2) / RL_R
    i = RC_V / RL_R * (1 - np.exp(-res.time / tau))
    for name in ("l1.i", "l2.i", "r.i"):
        assert np.max(np.abs(res[name] - i)) < 1e-7, name
    # each inductor takes its share of the voltage: L_k di/dt
    didt = RC_V / RL_R / tau * np.exp(-res.time / tau)
    assert np.max(np.abs(res["l1.v"] - L1 * didt)) < 1e-6
    assert np.max(np.abs(res["l2.v"] - L2 * didt)) < 1e-6


class RigidMasses(Model):
    """Two masses bolted together on one spring: one oscillator of mass m1 + m2."""
    experiment = Experiment(stop_time=3.0, interval=0.01, tolerance=1e-8)

    def build(self):
        self.fixed = Fixed()
        self.spring = Spring(c=20.0)
        self.m1 = Mass(m=1.5, s={"start": 0.1, "fixed": True}, v={"start": 0.0, "fixed": True})
        self.m2 = Mass(m=0.5)
        connect(self.fixed.flange, self.spring.flange_a)
        connect(self.spring.flange_b, self.m1.flange_a)
        connect(self.m1.flange_b, self.m2.flange_a)


def test_rigidly_connected_masses():
    compiled = compile_model(RigidMasses)
    assert len(compiled.reduced.states) == 2
    assert compiled.reduced.dummies
    res = simulate(compiled)
    w = np.sqrt(20.0 / 2.0)
    x = 0.1 * np.cos(w * res.time)
    assert np.max(np.abs(res["m1.s"] - x)) < 1e-6
    np.testing.assert_array_equal(res["m1.s"], res["m2.s"])
    # the force through the bolt accelerates m2 only
    assert np.max(np.abs(res["m2.flange_a.f"] - 0.5 * (-w * w * x))) < 1e-5


# --- a large swing: the state choice made at the start does not hold throughout ---------------
TH_BIG = 2.0


class SwingingPendulum(CartesianPendulum):
    """theta0 = 2 rad: |x| > |y| at the start, so y and vy are chosen as states; the swing
    passes the bottom (x = 0) where x can no longer be computed from y."""
    x = Variable(start=PEND_L * np.sin(TH_BIG), fixed=True)
    y = Variable(start=-PEND_L * np.cos(TH_BIG))


class SwingingMinimal(MinimalPendulum):
    theta = Variable(start=TH_BIG, fixed=True)


def test_large_swing_pendulum_matches_minimal_coordinates():
    res = simulate(SwingingPendulum)
    ref = simulate(SwingingMinimal)
    assert res.status == "ok"
    theta = np.arctan2(res["x"], -res["y"])
    err = np.max(np.abs(np.unwrap(theta) - ref["theta"]))
    assert err < 1e-5, err


def test_singular_state_selection_is_reported_without_dynamic_selection():
    """With dynamic state selection switched off, a selection that becomes singular stops
    the run with an error naming the states and the time, and keeps the result up to there
    (it is never integrated through)."""
    from acausal.compiler.pipeline import compile_model
    from acausal.simulate import options_for
    from acausal.solver.simulate import SimulationError, Simulator, parameter_vector
    compiled = compile_model(SwingingPendulum)
    sim = Simulator(compiled)
    sim.dynamic_state_selection = False
    with pytest.raises(SimulationError, match="stop determining") as err:
        sim.run(options_for(compiled), parameter_vector(compiled))
    partial = err.value.result
    assert partial is not None and partial.status == "failed"
    # it stops near the bottom, x = 0, where the chosen y, vy no longer determine x
    assert abs(partial["x"][-1]) < 0.2


def test_dynamic_state_selection_switches_between_x_and_y():
    res = simulate(SwingingPendulum)
    switches = [(t, e) for t, e in res.events if e.startswith("states re-selected")]
    assert switches and switches[0][1].endswith("x, vx")
    assert len(set(e for _, e in switches)) == 2
    # the length constraint holds through the switches
    assert np.max(np.abs(res["x"] ** 2 + res["y"] ** 2 - PEND_L ** 2)) < 1e-9
