"""The Radau IIA integrator (acausal.solver.radau): accuracy and order on a linear ODE, a
stiff ODE against a tight CVODES reference, energy drift of a double pendulum, index-1 DAEs,
consistent z0, failures, MX models with parameters, and step-for-step agreement with
Hairer's RADAU5 (its counters recorded from radau5.f)."""
from __future__ import annotations

import re

import casadi as ca
import numpy as np
import pytest

from acausal.solver.radau import RadauIntegrator

# --- damped oscillator x'' + 2 zeta omega x' + omega^2 x = 0, x(0) = 1, x'(0) = 0 --------
ZETA, OMEGA = 0.1, 2 * np.pi


def oscillator():
    x, p = ca.SX.sym("x", 2), ca.SX.sym("p", 2)
    return {"x": x, "p": p, "ode": ca.vertcat(x[1], -2 * p[0] * p[1] * x[1] - p[1] ** 2 * x[0])}


def oscillator_exact(t):
    wd = OMEGA * np.sqrt(1 - ZETA ** 2)
    decay, a = np.exp(-ZETA * OMEGA * t), ZETA * OMEGA / wd
    pos = decay * (np.cos(wd * t) + a * np.sin(wd * t))
    vel = -decay * (OMEGA ** 2 / wd) * np.sin(wd * t)
    return np.vstack([pos, vel])


def test_linear_ode_error_is_of_the_order_of_the_tolerance():
    times = np.linspace(0.05, 5.0, 100)
    for tol in (1e-4, 1e-6, 1e-8):
        X, Z = RadauIntegrator(oscillator(), tol, tol).integrate(0.0, times, [1.0, 0.0], [],
                                                                  [ZETA, OMEGA])
        assert X.shape == (2, 100) and Z.shape == (0, 100)
        err = np.max(np.abs(X - oscillator_exact(times)))
        assert tol / 100 < err < tol, (tol, err)


def test_order_five():
    """At the end point (a step point) the global error falls as h^5: as N^-5 in the number
    of steps N."""
    steps, errors = [], []
    for tol in (1e-4, 1e-5, 1e-6, 1e-7, 1e-8):
        integ = RadauIntegrator(oscillator(), tol, tol)
        X, _ = integ.integrate(0.0, [5.0], [1.0, 0.0], [], [ZETA, OMEGA])
        steps.append(integ.stats["steps"])
        errors.append(np.max(np.abs(X[:, -1] - oscillator_exact(np.array([5.0]))[:, 0])))
    slope = np.polyfit(np.log(steps), np.log(errors), 1)[0]
    assert -6.0 < slope < -4.6, slope


def test_stiff_van_der_pol_against_tight_cvodes():
    y, mu = ca.SX.sym("y", 2), ca.SX.sym("mu")
    dae = {"x": y, "p": mu, "ode": ca.vertcat(y[1], mu * (1 - y[0] ** 2) * y[1] - y[0])}
    times = np.linspace(10.0, 2000.0, 200)
    ref = ca.integrator("ref", "cvodes", dae, 0.0, times,
                        {"reltol": 1e-12, "abstol": 1e-12, "max_num_steps": 10 ** 7})
    Xref = np.array(ref(x0=[2.0, 0.0], p=1e3)["xf"])
    integ = RadauIntegrator(dae, 1e-6, 1e-8)
    X, _ = integ.integrate(0.0, times, [2.0, 0.0], [], [1e3])
    assert np.max(np.abs(X[0] - Xref[0])) < 5e-6
    assert np.max(np.abs(X[1] - Xref[1]) / (np.abs(Xref[1]) + 1e-3)) < 2e-5
    assert integ.stats["steps"] < 1500          # stiff: far fewer steps than an explicit method


def test_stiff_robertson_against_tight_cvodes():
    x = ca.SX.sym("x", 3)
    dae = {"x": x, "ode": ca.vertcat(-0.04 * x[0] + 1e4 * x[1] * x[2],
                                     0.04 * x[0] - 1e4 * x[1] * x[2] - 3e7 * x[1] ** 2,
                                     3e7 * x[1] ** 2)}
    times = np.logspace(-5, 7, 25)
    ref = ca.integrator("ref", "cvodes", dae, 0.0, times,
                        {"reltol": 1e-12, "abstol": 1e-20, "max_num_steps": 10 ** 7})
    Xref = np.array(ref(x0=[1.0, 0.0, 0.0])["xf"])
    rtol, atol = 1e-6, np.array([1e-10, 1e-16, 1e-10])      # per variable
    X, _ = RadauIntegrator(dae, rtol, atol).integrate(0.0, times, [1.0, 0.0, 0.0], [], [])
    weighted = np.abs(X - Xref) / (atol[:, None] + rtol * np.abs(Xref))
    assert weighted.max() < 3.0
    assert np.max(np.abs(X[1] - Xref[1]) / Xref[1]) < 1e-6   # the small, stiff component


# --- double pendulum: two uniform steel bars, hinged at the origin and at the end of the
# first, absolute angles from the horizontal x axis, gravity along -y -------------------
def double_pendulum():
    length, width, density, g = 0.5, 0.06, 7700.0, 9.80665
    m = density * length * width ** 2
    inertia = m * (length ** 2 + width ** 2) / 12      # about the centre of mass
    c = length / 2
    x = ca.SX.sym("x", 4)                              # th1, th2, w1, w2
    th1, th2, w1, w2 = x[0], x[1], x[2], x[3]
    d = th1 - th2
    m11, m12, m22 = inertia + m * c ** 2 + m * length ** 2, m * length * c * ca.cos(d), \
        inertia + m * c ** 2
    b1 = -m * length * c * ca.sin(d) * w2 ** 2 - m * g * (c + length) * ca.cos(th1)
    b2 = m * length * c * ca.sin(d) * w1 ** 2 - m * g * c * ca.cos(th2)
    det = m11 * m22 - m12 ** 2
    ode = ca.vertcat(w1, w2, (m22 * b1 - m12 * b2) / det, (m11 * b2 - m12 * b1) / det)
    kinetic = 0.5 * m11 * w1 ** 2 + m12 * w1 * w2 + 0.5 * m22 * w2 ** 2
    potential = m * g * ((c + length) * ca.sin(th1) + c * ca.sin(th2))
    energy = ca.Function("energy", [x], [kinetic + potential, kinetic])
    return {"x": x, "ode": ode}, energy


def test_double_pendulum_energy_drift():
    dae, energy = double_pendulum()
    times = np.arange(1, 2001) * 0.01
    X, _ = RadauIntegrator(dae, 1e-8, 1e-10).integrate(0.0, times, np.zeros(4), [], [])
    E, K = (np.array(v).ravel() for v in energy.map(X.shape[1])(X))
    drift = np.max(np.abs(E - 0.0)) / K.max()          # E(0) = 0: at rest, horizontal
    assert drift < 1e-7, drift
    assert K.max() > 100.0                             # it did swing (max K ~ 136 J)


# --- index-1 DAEs ---------------------------------------------------------------------
def quadratic_dae():
    """x' = -z, 0 = z - x^2: x = x0/(1 + x0 t), z = x^2."""
    x, z = ca.SX.sym("x"), ca.SX.sym("z")
    return {"x": x, "z": z, "ode": -z, "alg": z - x ** 2}


def test_index1_dae_against_closed_form_and_constraint():
    times = np.linspace(0.1, 10.0, 50)
    tol = 1e-7
    X, Z = RadauIntegrator(quadratic_dae(), tol, tol).integrate(0.0, times, [2.0], [4.0], [])
    x_exact = 2.0 / (1 + 2.0 * times)
    assert np.max(np.abs(X[0] - x_exact)) < 10 * tol
    assert np.max(np.abs(Z[0] - x_exact ** 2)) < 10 * tol
    assert np.max(np.abs(Z[0] - X[0] ** 2)) < tol        # g = 0 at the outputs


def test_inconsistent_z0_is_made_consistent():
    integ = RadauIntegrator(quadratic_dae(), 1e-7, 1e-7)
    times = np.array([0.0, 0.5, 1.0])                   # t0 itself gets the initial values
    X, Z = integ.integrate(0.0, times, [2.0], [-7.0], [])
    assert Z[0, 0] == pytest.approx(4.0, abs=1e-12)
    assert np.max(np.abs(X[0] - 2.0 / (1 + 2.0 * times))) < 1e-6
    assert np.max(np.abs(Z[0] - X[0] ** 2)) < 1e-7


def pendulum_dae():
    """Point mass on a massless rod of length 1, index 1: the rod force lam (per unit mass
    and length) from the twice differentiated constraint."""
    x, lam = ca.SX.sym("x", 4), ca.SX.sym("lam")
    px, py, vx, vy = x[0], x[1], x[2], x[3]
    ax, ay = -lam * px, -lam * py - 9.81
    return {"x": x, "z": lam, "ode": ca.vertcat(vx, vy, ax, ay),
            "alg": px * ax + py * ay + vx ** 2 + vy ** 2}


def test_pendulum_dae_constraint_and_energy():
    times = np.linspace(0.01, 3.0, 300)
    X, Z = RadauIntegrator(pendulum_dae(), 1e-8, 1e-8).integrate(
        0.0, times, [1.0, 0.0, 0.0, 0.0], [0.0], [])
    px, py, vx, vy = X
    assert np.max(np.abs(px ** 2 + py ** 2 - 1)) < 1e-6
    assert np.max(np.abs(px * vx + py * vy)) < 1e-6
    assert np.max(np.abs(0.5 * (vx ** 2 + vy ** 2) + 9.81 * py)) < 1e-6
    # the rod force of the pendulum released from the horizontal: lam = 3 g (-py)
    assert np.max(np.abs(Z[0] + 3 * 9.81 * py)) < 1e-5


# --- failures ------------------------------------------------------------------------
def test_blow_up_raises_with_the_time():
    x = ca.SX.sym("x")
    integ = RadauIntegrator({"x": x, "ode": x ** 2}, 1e-6, 1e-6)
    with pytest.raises(RuntimeError, match="step size became too small") as info:
        integ.integrate(0.0, [0.5, 2.0], [1.0], [], [])
    t_fail = float(re.search(r"t = ([0-9.eE+-]+)", str(info.value)).group(1))
    assert abs(t_fail - 1.0) < 1e-6                    # the solution is 1/(1 - t)


def test_max_steps_raises():
    integ = RadauIntegrator(oscillator(), 1e-6, 1e-6, max_steps=20)
    with pytest.raises(RuntimeError, match=r"max_steps = 20 reached after the last output "
                                           r"point, at t = "):
        integ.integrate(0.0, [5.0], [1.0, 0.0], [], [ZETA, OMEGA])


def test_max_steps_counts_from_the_last_output_point():
    """As SUNDIALS' max_num_steps: a long run with many output points may take many more
    steps in all than max_steps."""
    integ = RadauIntegrator(oscillator(), 1e-6, 1e-6, max_steps=20)
    times = np.linspace(0.05, 5.0, 100)
    integ.integrate(0.0, times, [1.0, 0.0], [], [ZETA, OMEGA])
    assert integ.stats["steps"] > 40


def test_no_consistent_z0_raises():
    x, z = ca.SX.sym("x"), ca.SX.sym("z")
    integ = RadauIntegrator({"x": x, "z": z, "ode": -z, "alg": z ** 2 + 1 + x ** 2}, 1e-6, 1e-6)
    with pytest.raises(RuntimeError, match=r"no consistent algebraic variables at t = 0"):
        integ.integrate(0.0, [1.0], [1.0], [0.5], [])


# --- interface: MX with Function calls, parameters, reuse, determinism --------------------
def test_mx_model_with_parameters_reused_and_deterministic():
    xs, ks = ca.SX.sym("xs"), ca.SX.sym("ks")
    decay = ca.Function("decay", [xs, ks], [-ks * xs])
    x, z, p, t = ca.MX.sym("x"), ca.MX.sym("z"), ca.MX.sym("p"), ca.MX.sym("t")
    dae = {"x": x, "z": z, "p": p, "t": t, "ode": decay(x, p) + ca.cos(t), "alg": z - 2 * x}
    integ = RadauIntegrator(dae, 1e-8, 1e-10)
    times = np.linspace(0.5, 4.0, 8)
    for k in (0.5, 3.0):
        X, Z = integ.integrate(0.0, times, [1.0], [0.0], [k])
        # x' = -k x + cos t, x(0) = 1
        a = 1.0 / (1 + k ** 2)
        exact = a * (k * np.cos(times) + np.sin(times)) + (1 - a * k) * np.exp(-k * times)
        assert np.max(np.abs(X[0] - exact)) < 1e-8
        assert np.max(np.abs(Z[0] - 2 * X[0])) < 1e-12
    X2, Z2 = integ.integrate(0.0, times, [1.0], [0.0], [3.0])
    assert np.array_equal(X, X2) and np.array_equal(Z, Z2)


# --- step-for-step agreement with Hairer's RADAU5 ---------------------------------------
# counters of radau5.f (full analytic Jacobian, default parameters, H = 0, ITOL = 1) on the
# same problems: NSTEP, NACCPT, NREJCT, NJAC, NDEC, NSOL
@pytest.mark.parametrize("problem, tol, counts", [
    ("vdp", 1e-4, (275, 238, 8, 161, 248, 660)),
    ("vdp", 1e-7, (702, 693, 8, 431, 582, 1651)),
    ("pendulum", 1e-6, (116, 109, 1, 104, 116, 318)),
    ("pendulum", 1e-9, (324, 319, 1, 308, 320, 924)),
])
def test_same_steps_as_hairers_radau5(problem, tol, counts):
    if problem == "vdp":           # van der Pol, eps = 1e-6, on [0, 2]
        y = ca.SX.sym("y", 2)
        dae = {"x": y, "ode": ca.vertcat(y[1], ((1 - y[0] ** 2) * y[1] - y[0]) / 1e-6)}
        x0, z0, tend = [2.0, -0.66], [], 2.0
    else:                          # the index-1 pendulum (mass matrix diag(1,1,1,1,0)), [0, 3]
        dae = pendulum_dae()
        x0, z0, tend = [1.0, 0.0, 0.0, 0.0], [0.0], 3.0
    integ = RadauIntegrator(dae, tol, tol, radau5_tolerances=True)
    integ.integrate(0.0, [tend], x0, z0, [])
    s = integ.stats
    assert (s["steps"], s["accepted"], s["rejected"], s["jacobians"], s["decompositions"],
            s["newton"]) == counts
