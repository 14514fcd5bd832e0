"""models/msl multi-body examples against the MSL 4.0.0 reference results (Dymola).

Each model is simulated with its own experiment settings (those of the reference run), the
result is written to CSV and compared with the reference twice: with the project's
``acausal.result.compare`` and with the independent tool ``tools/compare_results.py`` of the
shared folder (exit status 0), both with the MSL regression tolerance rel = 2e-3. Reference
files are read from the shared folder, never copied into the repository.

Examples that the compiler cannot simulate yet are xfail(strict=True) with the reason; the
minimal reproducers of those compiler problems are in tests/multibody/test_physics.py.
"""
from __future__ import annotations

import importlib.util
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from acausal.result.compare import compare
from acausal.simulate import simulate

MODELS = Path(__file__).resolve().parents[2] / "models" / "msl"

TEARING_ZERO_PIVOT = (
    "compiler (sort_tear.ExplicitSolver): tearing solves equations explicitly for a variable "
    "whose coefficient depends on other unknowns and is zero at the operating point (an entry "
    "of a rotation matrix such as sin(phi) at phi = 0; in PendulumWithSpringDamper also an "
    "entry that is constant 0 once the World's constants are substituted) -> NaN at the first "
    "right-hand side evaluation. Accepting only constant or parameter coefficients for "
    "explicit solutions makes PendulumWithSpringDamper and Fourbar1 pass (Engine1a then stops "
    "at the IDAS restart at t = 4 with IDACalcIC IDA_LINESEARCH_FAIL); reproducers "
    "test_repro_runtime_zero_pivot and test_repro_zero_after_substitution in "
    "tests/multibody/test_physics.py")

EXAMPLES = {
    "Pendulum": None,
    "DoublePendulum": None,
    "FreeBody": None,
    "SpringMassSystem": None,
    "PendulumWithSpringDamper": TEARING_ZERO_PIVOT,
    "Fourbar1": TEARING_ZERO_PIVOT,
    "Engine1a": TEARING_ZERO_PIVOT,
    "MT_Joints_SphericalSpherical": None,
}


def load_model(name: str):
    """The Model class `name` of models/msl/<name>.py."""
    spec = importlib.util.spec_from_file_location(f"msl_model_{name}", MODELS / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return getattr(module, name)


def _param(name):
    reason = EXAMPLES[name]
    marks = [pytest.mark.xfail(reason=reason, strict=True)] if reason else []
    return pytest.param(name, marks=marks, id=name)


@pytest.mark.parametrize("name", list(EXAMPLES))
def test_experiment_settings_are_the_reference_runs(name, msl_reference):
    exp = load_model(name).experiment
    ref = json.loads((msl_reference(name) / "experiment.json").read_text())
    assert exp.start_time == ref["start_time"] and exp.stop_time == ref["stop_time"]
    assert exp.interval == pytest.approx(ref["interval"], rel=1e-12)
    assert exp.tolerance == ref["tolerance"]


@pytest.mark.parametrize("name", [_param(n) for n in EXAMPLES])
def test_matches_msl_reference(name, msl_reference, compare_tool, tmp_path):
    folder = msl_reference(name)
    signals = json.loads((folder / "experiment.json").read_text())["signals"]
    res = simulate(load_model(name))
    assert res.status == "ok", res.message
    csv = tmp_path / f"{name}.csv"
    res.to_csv(csv)
    reference = folder / "reference.csv"

    report = compare(reference, csv, rel=2e-3)
    assert sorted(s.name for s in report.signals) == sorted(signals)
    assert report.passed, str(report)

    tool = subprocess.run([sys.executable, str(compare_tool), str(reference), str(csv),
                           "--rel", "2e-3"], capture_output=True, text=True)
    assert tool.returncode == 0, tool.stdout + tool.stderr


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
