"""The physics of the MSL Blocks examples beyond the reference comparison (which
tests/msl/test_msl_references.py does for every example)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from msl_examples import simulate_example


@pytest.fixture
def results():
    return simulate_example


def test_pid_controller_saturates_and_recovers(results):
    """The physics of the example: the motor holds the load torque (10 N.m, driving
    forward) with -10 N.m at rest, hits the limit yMin = -yMax = -12 N.m while braking, and
    the drive follows the reference speed at the end."""
    res = results("PID_Controller")
    tau = res["PI.y"]
    assert res.value("PI.y", 0.0) == pytest.approx(-10.0, rel=1e-9)
    assert tau.min() == pytest.approx(-12.0, abs=1e-9)
    assert tau.max() <= -6.0
    braking = (res.time > 2.2) & (res.time < 3.4)
    assert np.all(np.abs(tau[braking] + 12) < 1e-9)
    # the planned move has exactly the four switching instants of KinematicPTP
    assert sorted(round(t, 9) for t, k in res.events if k == "time event") == pytest.approx(
        [0.5, 1.5, 0.5 + math.pi / 2, 1.5 + math.pi / 2])
    assert res.value("inertia1.w", 4.0) == pytest.approx(res.value("integrator.y", 4.0),
                                                         abs=1e-3)
    # the reference speed is the integral of the planned acceleration: back to 0 at the end
    assert res.value("integrator.y", 4.0) == pytest.approx(0.0, abs=1e-9)


def test_mt_limpid_initial_saturation(results):
    """PID2 starts saturated at yMax and PID3 at yMin (steady state), PID1 and PID4
    inside the limits; the homotopy simplified models only guide the initialisation."""
    res = results("MT_LimPID")
    assert res.value("PID2.y", 0.0) == pytest.approx(1.0)
    assert res.value("PID3.y", 0.0) == pytest.approx(0.0, abs=1e-12)
    assert res.value("PID1.y", 0.0) == pytest.approx(0.5)
    assert res.value("PID4.y", 0.0) == pytest.approx(0.5)
    # steady state: the integrators do not move before the set-point steps at t = 1
    for k in range(1, 5):
        assert res.value(f"PID{k}.I.y", 0.99) == pytest.approx(res.value(f"PID{k}.I.y", 0))
