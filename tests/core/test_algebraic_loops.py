"""Algebraic loops: nonlinear ones torn and iterated, linear ones solved in closed form."""
import casadi as ca
import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from acausal import Experiment, Model, Variable, connect, time
from acausal.compiler.pipeline import compile_model
from acausal.simulate import simulate

from .components import Capacitor, ExpResistor, Ground, Resistor, SignalVoltage

R_LIN, IS, VT = 10.0, 1e-3, 0.3


def u_of(t):
    return 1.0 + 2.0 * np.sin(3.0 * t)


def source():
    return SignalVoltage(lambda s: 1.0 + 2.0 * ca.sin(3.0 * time))


class DiodeResistor(Model):
    """u(t) -> linear resistor -> exponential resistor -> ground: one nonlinear loop."""
    experiment = Experiment(stop_time=2.0, interval=0.01, tolerance=1e-8)

    def build(self):
        self.src = source()
        self.r = Resistor(R=R_LIN)
        self.d = ExpResistor(Is=IS, Vt=VT)
        self.g = Ground()
        connect(self.src.p, self.r.p)
        connect(self.r.n, self.d.p)
        connect(self.d.n, self.src.n)
        connect(self.src.n, self.g.p)


def diode_voltage(u, v_below=0.0):
    """The exponential resistor's voltage: (u - v_below - v)/R = Is (exp(v/Vt) - 1)."""
    return brentq(lambda v: (u - v_below - v) / R_LIN - IS * (np.exp(v / VT) - 1), -60, 60,
                  xtol=1e-15, rtol=1e-15)


def test_nonlinear_loop_is_torn_and_matches_brentq():
    compiled = compile_model(DiodeResistor)
    assert compiled.sorted.torn_blocks, "the resistor-diode loop must be torn"
    block = compiled.sorted.torn_blocks[0]
    assert len(block.tear) == 1 and block.size >= 2
    # nonlinear in its tearing variable: iterated (IDAS algebraic variable), not inlined
    assert len(compiled.emitted.z) == 1
    assert not compiled.emitted.is_ode
    assert "algebraic loops (1)" in compiled.report()
    res = simulate(compiled)
    assert res.status == "ok"
    ref = np.array([diode_voltage(u_of(t)) for t in res.time])
    err = np.max(np.abs(res["d.v"] - ref))
    assert err < 1e-9, err
    # Kirchhoff holds to round-off at every point
    np.testing.assert_allclose(res["r.i"], res["d.i"], rtol=0, atol=1e-15)
    np.testing.assert_allclose(res["r.v"] + res["d.v"], u_of(res.time), rtol=0, atol=1e-12)


class ImplicitScalar(Model):
    """x + exp(x) = u(t): no state at all, one nonlinear equation."""
    experiment = Experiment(stop_time=2.0, interval=0.01, tolerance=1e-8)
    x = Variable(start=0.0)

    def equations(self):
        return [self.x + ca.exp(self.x) == 2.0 + ca.sin(5.0 * time)]


def test_scalar_implicit_equation_matches_brentq():
    compiled = compile_model(ImplicitScalar)
    assert compiled.sorted.torn_blocks
    assert [z.name() for z in compiled.emitted.z] == ["x"]
    res = simulate(compiled)
    ref = np.array([brentq(lambda x: x + np.exp(x) - 2.0 - np.sin(5.0 * t), -10, 10,
                           xtol=1e-15) for t in res.time])
    assert np.max(np.abs(res["x"] - ref)) < 1e-10


class DiodeCapacitor(Model):
    """The nonlinear loop with a capacitor below the diode: a state and an iterated
    algebraic variable, i.e. a genuine index-1 DAE for IDAS."""
    experiment = Experiment(stop_time=2.0, interval=0.01, tolerance=1e-8)

    def build(self):
        self.src = source()
        self.r = Resistor(R=R_LIN)
        self.d = ExpResistor(Is=IS, Vt=VT)
        self.c = Capacitor(C=0.05, v={"start": 0.0, "fixed": True})
        self.g = Ground()
        connect(self.src.p, self.r.p)
        connect(self.r.n, self.d.p)
        connect(self.d.n, self.c.p)
        connect(self.c.n, self.src.n)
        connect(self.src.n, self.g.p)


def test_dae_with_nonlinear_loop_matches_reference():
    compiled = compile_model(DiodeCapacitor)
    assert compiled.emitted.x_names == ["c.v"]
    assert len(compiled.emitted.z) == 1 and compiled.sorted.torn_blocks
    res = simulate(compiled)
    assert res.status == "ok"

    def current(t, vc):
        return (u_of(t) - vc - diode_voltage(u_of(t), vc)) / R_LIN

    # the algebraic part at each output point, given the state there
    i_ref = np.array([current(t, vc) for t, vc in zip(res.time, res["c.v"])])
    assert np.max(np.abs(res["r.i"] - i_ref)) < 1e-12
    # the state against an independent integration
    sol = solve_ivp(lambda t, s: [current(t, s[0]) / 0.05], (0.0, 2.0), [0.0],
                    rtol=1e-11, atol=1e-13, dense_output=True)
    assert np.max(np.abs(res["c.v"] - sol.sol(res.time)[0])) < 1e-7


class Bridge(Model):
    """A Wheatstone bridge with an unbalanced middle resistor: a linear loop."""
    experiment = Experiment(stop_time=1.0, interval=0.01)

    def build(self):
        self.src = source()
        self.r1, self.r2, self.r3 = Resistor(R=1.0), Resistor(R=2.0), Resistor(R=3.0)
        self.r4, self.r5 = Resistor(R=4.0), Resistor(R=5.0)
        self.g = Ground()
        connect(self.src.p, self.r1.p)
        connect(self.src.p, self.r2.p)
        connect(self.r1.n, self.r5.p)
        connect(self.r2.n, self.r5.n)
        connect(self.r1.n, self.r3.p)
        connect(self.r2.n, self.r4.p)
        connect(self.r3.n, self.g.p)
        connect(self.r4.n, self.g.p)
        connect(self.src.n, self.g.p)


def test_linear_loop_is_solved_in_closed_form():
    compiled = compile_model(Bridge)
    assert compiled.sorted.torn_blocks, "the bridge is an algebraic loop"
    assert compiled.emitted.z == [], "a linear loop must be solved in closed form"
    assert compiled.emitted.is_ode
    res = simulate(compiled)
    # nodal analysis: nodes b (r1.n) and c (r2.n) with the source voltage u at node a
    G = np.array([[1 / 1 + 1 / 5 + 1 / 3, -1 / 5], [-1 / 5, 1 / 2 + 1 / 5 + 1 / 4]])
    u = u_of(res.time)
    vb, vc = np.linalg.solve(G, np.vstack([u / 1, u / 2]))
    assert np.max(np.abs(res["r3.v"] - vb)) < 1e-13
    assert np.max(np.abs(res["r4.v"] - vc)) < 1e-13
    assert np.max(np.abs(res["r5.i"] - (vb - vc) / 5)) < 1e-13
    np.testing.assert_allclose(res["src.i"], -(res["r1.i"] + res["r2.i"]), rtol=0, atol=1e-13)


def test_cvodes_is_refused_for_a_dae_and_idas_agrees_on_an_ode():
    from acausal import ModelError
    from .models import RCCircuit, rc_reference

    compiled = compile_model(DiodeCapacitor)
    try:
        simulate(compiled, solver="cvodes")
    except ModelError as err:
        assert "r.v" in str(err) and "idas" in str(err)
    else:
        raise AssertionError("CVODES accepted a DAE with algebraic iteration variables")
    # IDAS on an ODE gives the closed form as well
    res = simulate(RCCircuit, solver="idas")
    assert np.max(np.abs(res["c.v"] - rc_reference(res.time))) < 2e-5


class CoupledImplicit(Model):
    """x + exp(y) = 2 + sin(t), y + x^3 = 1: a two-equation nonlinear block."""
    experiment = Experiment(stop_time=2.0, interval=0.05, tolerance=1e-8)
    x = Variable(start=0.0)
    y = Variable(start=0.0)

    def equations(self):
        return [self.x + ca.exp(self.y) == 2 + ca.sin(time), self.y + self.x ** 3 == 1]


def test_two_equation_nonlinear_block():
    compiled = compile_model(CoupledImplicit)
    (block,) = compiled.sorted.torn_blocks
    assert block.size == 2 and len(block.tear) == 1
    res = simulate(compiled)
    x, y = res["x"], res["y"]
    # residuals at every point, and the root of x + exp(1 - x^3) = u(t) on the branch the
    # start point picks (the only one in [1.5, 3.5], where the left side increases; x = 1 is
    # another root at t = 0)
    np.testing.assert_allclose(x + np.exp(y), 2 + np.sin(res.time), rtol=0, atol=1e-11)
    np.testing.assert_allclose(y + x ** 3, 1.0, rtol=0, atol=1e-11)
    ref = np.array([brentq(lambda v: v + np.exp(1 - v ** 3) - 2 - np.sin(t), 1.5, 3.5,
                           xtol=1e-15) for t in res.time])
    np.testing.assert_allclose(x, ref, rtol=0, atol=1e-10)
