"""FMUs of the SP7 model (models/sp7.py) in all four kinds: fmpy's validation reports nothing,
and fmpy's simulation in a fresh process stays inside the 2e-3 tube of acausal's own result
over the first 6 s of the default trajectory (the head flag, a heave down and up, and the
start of the harmonic motion with the seat turning)."""
from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest
from fmpy.validation import validate_fmu

from acausal.cli import load_module
from acausal.compiler.pipeline import compile_model
from acausal.result.compare import compare
from acausal.simulate import simulate
from fmu_helpers import KIND_IDS, KINDS, ok, simulate_fresh_many, to_result

MODELS = Path(__file__).resolve().parents[2] / "models"
STOP = 6.0
SIGNALS = [f"mechanics.legs.leg[{i}].revolute.phi" for i in range(1, 7)] + \
    ["mechanics.platform.j_vertical.phi"] + \
    [f"controlUnit.axis[{i}].current" for i in (1, 4, 7)] + \
    ["mechanics.platform.frame_plate.r_0[3]"]


@pytest.fixture(scope="module")
def sp7():
    if str(MODELS) not in sys.path:
        sys.path.insert(0, str(MODELS))
    module = load_module(str(MODELS / "sp7.py"))
    compiled = compile_model(module.SP7)
    reference = simulate(compiled, stop_time=STOP,
                         variable_filter="^(" + "|".join(s.replace(".", r"\.")
                                                         .replace("[", r"\[")
                                                         .replace("]", r"\]")
                                                         for s in SIGNALS) + ")$")
    return compiled, reference


@pytest.fixture(scope="module")
def fmus(sp7, build_fmu):
    compiled, _ = sp7
    return {kind: build_fmu("SP7", compiled, *kind) for kind in KINDS}


@pytest.fixture(scope="module")
def validations(fmus):
    """fmpy's validate_fmu of each kind, the four side by side in worker processes (fmpy
    parses each of SP7's 7000 variable names with its grammar: ~50 s an FMU)."""
    from concurrent.futures import ProcessPoolExecutor
    with ProcessPoolExecutor(max_workers=min(len(KINDS), os.cpu_count() or 1)) as pool:
        problems = pool.map(validate_fmu, [str(fmus[kind]) for kind in KINDS])
        return dict(zip(KINDS, problems))


@pytest.mark.parametrize("kind", KINDS, ids=KIND_IDS)
def test_sp7_fmu_validates(validations, kind):
    assert validations[kind] == []


def test_sp7_fmus_match_the_in_process_result(sp7, fmus, tmp_path):
    compiled, reference = sp7
    interval = compiled.experiment.interval
    results = simulate_fresh_many([dict(fmu=fmus[kind], stop_time=STOP, output=SIGNALS,
                                        output_interval=interval) for kind in KINDS],
                                  tmp_path, timeout=900)
    for kind, arr in zip(KIND_IDS, results):
        report = compare(reference, to_result(ok(arr), SIGNALS), rel=2e-3)
        worst = max(report.signals, key=lambda s: s.ratio)
        print(f"SP7 {kind}: worst tube ratio {worst.ratio:.3g} ({worst.name})")
        assert report.passed, f"{kind}: {report}"
