"""The physics of the MSL multi-body examples beyond the reference comparison (which
tests/msl/test_msl_references.py does for every example)."""
from __future__ import annotations

import numpy as np
import pytest

from acausal.simulate import simulate
from msl_examples import load_model


def test_pendulum_joint_and_damper_share_angle_and_gravity_torque():
    """The damper between support and axis sees the joint angle; at the start (body
    horizontal, at rest) the joint is accelerated by the weight: a = -m*g*0.5/J_pivot."""
    res = simulate(load_model("Pendulum"), stop_time=0.5)
    assert np.max(np.abs(res["rev.phi"] - res["damper.phi_rel"])) < 1e-12
    # J about the pivot: m*0.5^2 + I_33 (0.001)
    a0 = -1.0 * 9.80665 * 0.5 / (0.25 + 0.001)
    assert res["rev.a"][0] == pytest.approx(a0, rel=1e-6)
    # the support is fixed in the world, the axis flange turns with the joint
    assert np.max(np.abs(res["rev.support.phi"])) == 0.0
    assert np.max(np.abs(res["rev.axis.phi"] - res["rev.phi"])) < 1e-12


def test_springmass_systems_with_1d_and_3d_spring_move_alike():
    """SpringMassSystem: the Translational spring on p1 and the 3-D spring on body2 are the
    same physical system."""
    res = simulate(load_model("SpringMassSystem"))
    assert np.max(np.abs(res["p1.s"] - res["p2.s"])) < 1e-6
    assert np.max(np.abs(res["p1.v"] - res["p2.v"])) < 1e-5


def test_sphericalspherical_rod_keeps_its_length_and_carries_half_the_weight():
    res = simulate(load_model("MT_Joints_SphericalSpherical"))
    r = np.stack([res[f"sphericalSpherical.rRod_0[{i}]"] for i in (1, 2, 3)])
    assert np.max(np.abs(np.linalg.norm(r, axis=0) - 1.04)) < 1e-9
    # point mass 1 kg in the middle of the rod: each end carries m*g/2
    assert res["sphericalSpherical.frame_b.f[2]"][-1] == pytest.approx(9.80665 / 2, rel=1e-9)
