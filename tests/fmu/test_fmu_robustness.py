"""Invalid calls return an error status with a logged message and never crash, and 1000
instantiate/initialise/step/free cycles do not grow the process memory. The calls go to the
binary through ctypes in a fresh process (tests/fmu/_robustness_child.py)."""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from fmu_helpers import KIND_IDS, KINDS, load_msl_model

CHILD = Path(__file__).resolve().parent / "_robustness_child.py"
ERROR = 3


@pytest.fixture(scope="module")
def pid():
    return load_msl_model("PID_Controller")


@pytest.mark.parametrize("kind", KINDS, ids=KIND_IDS)
def test_invalid_calls_are_errors_with_messages(kind, pid, build_fmu):
    fmu = build_fmu("PID_Controller", pid, *kind)
    r = subprocess.run([sys.executable, str(CHILD), str(fmu)], capture_output=True, text=True,
                       timeout=600)
    assert r.returncode == 0, r.stderr[-3000:]
    out = json.loads(r.stdout.strip().splitlines()[-1])
    # a NULL instance (also: any call before instantiation) is an error for every function
    assert all(s == ERROR for s in out["null"]), out["null"]
    assert out["wrong_guid"] == 0 and "does not match" in out["wrong_guid_message"]
    assert out["instance"]
    assert out["bad_vr_get"] == ERROR and "invalid value reference" in out["bad_vr_message"]
    # after an error the instance refuses further work until reset
    assert out["after_failure"] == ERROR and "error state" in out["after_failure_message"]
    assert out["reset"] == 0
    assert out["exit_before_enter"] == ERROR
    assert out["enter"] == 0 and out["exit"] == 0
    if kind[1] == "cs":
        assert out["step_before_init"] == ERROR
        assert "not allowed in Instantiated" in out["step_before_init_message"]
        assert out["step_wrong_time"] == ERROR
        assert "differs from the FMU's time" in out["step_wrong_time_message"]
        assert out["step_after_failure"] == ERROR
        assert "error state" in out["step_after_failure_message"]
    else:
        assert out["wrong_nx"] == ERROR and "states given" in out["wrong_nx_message"]
        assert out["derivatives_after_failure"] == ERROR
    # 1000 cycles after a warm-up: no growth beyond allocator noise (a leak of 100 bytes per
    # cycle would be 100 kB)
    assert out["rss_growth_kb"] < 96, out["rss_growth_kb"]
