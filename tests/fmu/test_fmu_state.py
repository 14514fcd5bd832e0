"""FMU state and reset: fmi2GetFMUstate/SetFMUstate (and their serialised form) restore a
co-simulation exactly; fmi2Reset gives a fresh instance whose run repeats the first."""
from __future__ import annotations

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

from fmu_helpers import load_msl_model


def _run(s, vr, t0, t1, h=0.008):
    out = []
    t = t0
    while t < t1 - 1e-12:
        s.doStep(t, h)
        t += h
        out.append(s.getReal([vr])[0])
    return np.array(out)


def test_get_set_and_serialize_state_repeat_the_run(build_fmu):
    fmu = build_fmu("PID_Controller", load_msl_model("PID_Controller"), 2, "cs")
    md = read_model_description(str(fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}["inertia1.w"]
    s = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(fmu)),
                  modelIdentifier=md.coSimulation.modelIdentifier)
    s.instantiate()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    _run(s, vr, 0.0, 0.8)                 # past the first time event (0.5)
    state = s.getFMUState()
    blob = s.serializeFMUState(state)
    first = _run(s, vr, 0.8, 2.0)
    s.setFMUState(state)
    again = _run(s, vr, 0.8, 2.0)
    assert np.array_equal(first, again)
    restored = s.deserializeFMUState(blob)
    s.setFMUState(restored)
    third = _run(s, vr, 0.8, 2.0)
    assert np.array_equal(first, third)
    s.freeFMUState(state)
    s.freeFMUState(restored)
    # reset: the same run from the start
    s.reset()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    _run(s, vr, 0.0, 0.8)
    assert np.array_equal(_run(s, vr, 0.8, 2.0), first)
    s.terminate()
    s.freeInstance()
