"""The physics of models/msl/First.py and Oscillator.py beyond the reference comparison
(which tests/msl/test_msl_references.py does for every example)."""
from __future__ import annotations

from acausal.simulate import simulate
from msl_examples import load_model


def test_first_gear_couples_motor_and_gear_side_inertias():
    res = simulate(load_model("First"))
    # ratio 10: the motor turns 10 times the gear-side inertia; both start at rest at 0
    assert abs(res["inertia1.phi"] - 10 * res["inertia2.phi"]).max() < 1e-9
    assert res["idealGear.phi_support"].max() == 0.0


def test_oscillator_undamped_branch_grows_at_resonance():
    res = simulate(load_model("Oscillator"))
    early = abs(res["mass1.s"][res.time < 0.2] + 0.5).max()
    late = abs(res["mass1.s"][res.time > 0.8] + 0.5).max()
    damped = abs(res["mass2.s"][res.time > 0.8] + 0.5).max()
    assert late > 3 * early and damped < late
