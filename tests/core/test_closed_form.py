"""Linear circuits and mechanics against their closed-form solutions.

Runs at rtol 1e-6 (the experiment's tolerance); the global error is asserted below 1e-5
relative to the amplitude.
"""
import numpy as np
import pytest

from acausal import Experiment, Model, connect
from acausal.compiler.pipeline import compile_model
from acausal.simulate import simulate

from .components import Damper, Fixed, Mass, Spring
from .models import RC_C, RC_R, RC_V, RCCircuit, rc_reference


@pytest.fixture(scope="module")
def rc():
    return compile_model(RCCircuit)


def test_rc_circuit_matches_closed_form(rc):
    res = simulate(rc)
    assert res.status == "ok"
    t = res.time
    assert t[0] == 0.0 and t[-1] == 5.0
    assert len(t) == 501                        # 0, 0.01, ..., 5 with no events
    ref = rc_reference(t)
    err = np.max(np.abs(res["c.v"] - ref)) / RC_V
    assert err < 1e-5, err
    # the current follows from the same closed form; the resistor and capacitor share it
    i_ref = RC_V / RC_R * np.exp(-t / (RC_R * RC_C))
    assert np.max(np.abs(res["r.i"] - i_ref)) / (RC_V / RC_R) < 1e-5
    np.testing.assert_array_equal(res["r.i"], res["c.i"])
    np.testing.assert_array_equal(res["c.n.v"], np.zeros_like(t))
    # one state, an ODE
    assert [s.name() for s in rc.reduced.states] == ["c.v"]
    assert rc.emitted.is_ode


def test_rc_error_shrinks_with_tolerance(rc):
    """The error is the integrator's: a 100x tighter tolerance gives a much smaller one."""
    errs = []
    for tol in (1e-6, 1e-8):
        res = simulate(rc, tolerance=tol)
        errs.append(np.max(np.abs(res["c.v"] - rc_reference(res.time))))
    assert errs[1] < errs[0] / 10, errs


MSD_M, MSD_C, MSD_D, MSD_X0 = 2.0, 20.0, 1.5, 0.1


class MassSpringDamper(Model):
    experiment = Experiment(stop_time=5.0, interval=0.005, tolerance=1e-6)

    def build(self):
        self.fixed = Fixed()
        self.spring = Spring(c=MSD_C)
        self.damper = Damper(d=MSD_D)
        self.mass = Mass(m=MSD_M, s={"start": MSD_X0, "fixed": True},
                         v={"start": 0.0, "fixed": True})
        connect(self.fixed.flange, self.spring.flange_a)
        connect(self.spring.flange_b, self.mass.flange_a)
        connect(self.fixed.flange, self.damper.flange_a)
        connect(self.damper.flange_b, self.mass.flange_a)


def msd_reference(t, m=MSD_M, c=MSD_C, d=MSD_D, x0=MSD_X0):
    """Under-damped free response from x0 at rest: position and velocity."""
    wn = np.sqrt(c / m)
    z = d / (2 * np.sqrt(c * m))
    assert z < 1
    wd = wn * np.sqrt(1 - z * z)
    env = x0 * np.exp(-z * wn * t)
    x = env * (np.cos(wd * t) + z * wn / wd * np.sin(wd * t))
    v = -env * (wn ** 2 / wd) * np.sin(wd * t)
    return x, v


@pytest.fixture(scope="module")
def msd():
    return compile_model(MassSpringDamper)


def test_mass_spring_damper_matches_closed_form(msd):
    res = simulate(msd)
    assert res.status == "ok"
    x_ref, v_ref = msd_reference(res.time)
    err_x = np.max(np.abs(res["mass.s"] - x_ref)) / MSD_X0
    v_amp = MSD_X0 * np.sqrt(MSD_C / MSD_M)
    err_v = np.max(np.abs(res["mass.v"] - v_ref)) / v_amp
    assert err_x < 1e-5, err_x
    assert err_v < 1e-5, err_v
    # the spring force is -c x, the damper force -d v (flange_a of the mass sees both)
    np.testing.assert_allclose(res["spring.f"], MSD_C * (res["mass.s"] - 0.0), rtol=1e-12,
                               atol=1e-14)
    np.testing.assert_allclose(res["damper.f"], MSD_D * res["mass.v"], rtol=1e-9, atol=1e-12)
    assert {s.name() for s in msd.reduced.states} == {"mass.s", "mass.v"}


def test_changed_parameters_change_the_result_as_the_closed_form_says(rc, msd):
    res = simulate(rc, parameters={"c.C": 0.2, "src.V": 3.0})
    err = np.max(np.abs(res["c.v"] - rc_reference(res.time, V=3.0, C=0.2))) / 3.0
    assert err < 1e-5, err
    assert res.parameters["c.C"] == 0.2 and res.parameters["src.V"] == 3.0

    res = simulate(msd, parameters={"spring.c": 12.0, "mass.m": 1.5})
    x_ref, _ = msd_reference(res.time, c=12.0, m=1.5)
    assert np.max(np.abs(res["mass.s"] - x_ref)) / MSD_X0 < 1e-5

    # a later run with the defaults is not affected by the earlier overrides
    res = simulate(rc)
    assert np.max(np.abs(res["c.v"] - rc_reference(res.time))) / RC_V < 1e-5
    assert res.parameters["c.C"] == RC_C
