"""Top-level RealInput/RealOutput become FMI inputs/outputs. Co-simulated (and model-exchange
simulated) with a step input signal, the FMU matches the in-process simulation of the same
model with the input written as the same step function of time (in-process runs have no
input signals: a top-level input is a discrete value there)."""
from __future__ import annotations

import numpy as np
import pytest
from fmpy import read_model_description

from acausal.result.compare import compare
from acausal.simulate import simulate
from fmu_helpers import KIND_IDS, KINDS, ok, simulate_fresh_many, to_result
from fmu_models import InputLag, InputLagOfTime, input_signal_points


def _signal():
    t, u = input_signal_points()
    return np.array(list(zip(t, u)), dtype=[("time", float), ("u", float)])


@pytest.mark.parametrize("kind", KINDS, ids=KIND_IDS)
def test_inputs_and_outputs_in_the_model_description(kind, build_fmu):
    md = read_model_description(str(build_fmu("InputLag", InputLag, *kind)))
    v = {x.name: x for x in md.modelVariables}
    assert v["u"].causality == "input" and v["u"].variability == "continuous"
    assert float(v["u"].start) == 0.0 and v["u"].unit == "V"
    assert v["y"].causality == "output" and v["y"].description == "output signal"
    outputs = {u.variable.name: [d.name for d in u.dependencies] for u in md.outputs}
    assert outputs == {"y": ["x"]}
    ders = {u.variable.name: sorted(d.name for d in u.dependencies) for u in md.derivatives}
    assert ders == {"der(x)": ["u", "x"]}


def test_input_signal_matches_in_process(build_fmu, tmp_path):
    ref = simulate(InputLagOfTime)
    fmus = [build_fmu("InputLag", InputLag, *k) for k in KINDS]
    jobs = [dict(fmu=f, output=["y", "x"], input=_signal(), output_interval=0.005)
            for f in fmus]
    for kind, arr in zip(KIND_IDS, simulate_fresh_many(jobs, tmp_path)):
        res = to_result(ok(arr), ["y", "x"])
        report = compare(ref, res, rel=2e-3, signals=["y", "x"])
        assert report.passed, f"{kind}:\n{report}"
        # the gain switch (u > 0.75) happened: y reaches 2*k*1 = 4 before t = 0.7
        assert res["y"][res.time < 0.7].max() > 3.0, kind


def test_constant_input_changes_the_result(build_fmu, tmp_path):
    fmu = build_fmu("InputLag", InputLag, 2, "cs")
    const = np.array([(0.0, 0.5), (1.5, 0.5)], dtype=[("time", float), ("u", float)])
    arr = ok(simulate_fresh_many([dict(fmu=fmu, output=["y"], input=const,
                                       output_interval=0.005)], tmp_path)[0])
    t = arr["time"]
    assert np.allclose(arr["y"], 2 * 0.5 * (1 - np.exp(-t / 0.2)), atol=1e-5)
