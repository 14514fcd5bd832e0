"""Invalid calls to an FMU's binary through ctypes, in a fresh process:
``python _robustness_child.py FMU.fmu`` prints a JSON object with what each call returned and
which messages the FMU logged. The parent test asserts on it; a crash shows as a non-zero
exit status of this process."""
from __future__ import annotations

import ctypes
import json
import sys
import tempfile
import zipfile
from ctypes import (CFUNCTYPE, POINTER, Structure, byref, c_bool, c_char_p, c_double, c_int,
                    c_size_t, c_uint, c_uint32, c_void_p)
from pathlib import Path

from fmpy import read_model_description

MESSAGES: list[str] = []

# --- FMI 2 ---------------------------------------------------------------------------------
LOGGER2 = CFUNCTYPE(None, c_void_p, c_char_p, c_int, c_char_p, c_char_p)


class Callbacks2(Structure):
    _fields_ = [("logger", LOGGER2), ("allocateMemory", c_void_p), ("freeMemory", c_void_p),
                ("stepFinished", c_void_p), ("componentEnvironment", c_void_p)]


@LOGGER2
def _log2(env, name, status, category, message):
    MESSAGES.append(message.decode(errors="replace").replace("%%", "%"))


LOGGER3 = CFUNCTYPE(None, c_void_p, c_int, c_char_p, c_char_p)


@LOGGER3
def _log3(env, status, category, message):
    MESSAGES.append(message.decode(errors="replace"))


def rss_kb():
    with open("/proc/self/statm") as f:
        pages = int(f.read().split()[1])
    import resource
    return pages * resource.getpagesize() // 1024


def last_message():
    return MESSAGES[-1] if MESSAGES else ""


def main(fmu):
    md = read_model_description(fmu)
    version = 2 if md.fmiVersion == "2.0" else 3
    is_cs = md.coSimulation is not None
    ident = (md.coSimulation or md.modelExchange).modelIdentifier
    folder = Path(tempfile.mkdtemp())
    with zipfile.ZipFile(fmu) as zf:
        zf.extractall(folder)
    plat = "linux64" if version == 2 else "x86_64-linux"
    dll = ctypes.CDLL(str(folder / "binaries" / plat / f"{ident}.so"))
    token = (md.guid if version == 2 else md.instantiationToken).encode()
    out = {}
    vrs = {v.name: v.valueReference for v in md.modelVariables}
    real_vr = next(v.valueReference for v in md.modelVariables
                   if v.type in ("Real", "Float64") and v.causality == "parameter")
    bad_vr = max(vrs.values()) + 1000
    vr = (c_uint * 1)(real_vr)
    bad = (c_uint * 1)(bad_vr)
    val = (c_double * 1)(1.0)

    if version == 2:
        cb = Callbacks2(_log2, None, None, None, None)
        for f in ("fmi2Instantiate",):
            getattr(dll, f).restype = c_void_p
        dll.fmi2Instantiate.argtypes = [c_char_p, c_int, c_char_p, c_char_p,
                                        POINTER(Callbacks2), c_int, c_int]
        dll.fmi2FreeInstance.argtypes = [c_void_p]
        for f in ("fmi2GetReal", "fmi2SetReal"):
            getattr(dll, f).argtypes = [c_void_p, POINTER(c_uint), c_size_t, POINTER(c_double)]
        dll.fmi2DoStep.argtypes = [c_void_p, c_double, c_double, c_int]
        dll.fmi2SetupExperiment.argtypes = [c_void_p, c_int, c_double, c_double, c_int,
                                            c_double]
        for f in ("fmi2EnterInitializationMode", "fmi2ExitInitializationMode",
                  "fmi2Terminate", "fmi2Reset", "fmi2EnterEventMode",
                  "fmi2EnterContinuousTimeMode"):
            getattr(dll, f).argtypes = [c_void_p]
        dll.fmi2GetDerivatives.argtypes = [c_void_p, POINTER(c_double), c_size_t]
        dll.fmi2SetContinuousStates.argtypes = [c_void_p, POINTER(c_double), c_size_t]
        kind = 1 if is_cs else 0

        def new():
            return dll.fmi2Instantiate(b"robust", kind, token, b"", byref(cb), 0, 0)

        # NULL instance: every function returns fmi2Error (3), FreeInstance does nothing
        out["null"] = [dll.fmi2GetReal(None, vr, 1, val), dll.fmi2SetReal(None, vr, 1, val),
                       dll.fmi2EnterInitializationMode(None), dll.fmi2Terminate(None),
                       dll.fmi2Reset(None), dll.fmi2SetupExperiment(None, 0, 0, 0, 0, 0),
                       dll.fmi2DoStep(None, 0.0, 0.1, 1) if is_cs else
                       dll.fmi2EnterEventMode(None)]
        dll.fmi2FreeInstance(None)
        out["wrong_guid"] = dll.fmi2Instantiate(b"x", kind, b"{00000000-0000}", b"",
                                                byref(cb), 0, 0) or 0
        out["wrong_guid_message"] = last_message()
        c = new()
        out["instance"] = bool(c)
        out["bad_vr_get"] = dll.fmi2GetReal(c, bad, 1, val)
        out["bad_vr_message"] = last_message()
        out["after_failure"] = dll.fmi2SetReal(c, vr, 1, val)
        out["after_failure_message"] = last_message()
        out["reset"] = dll.fmi2Reset(c)
        if is_cs:
            out["step_before_init"] = dll.fmi2DoStep(c, 0.0, 0.1, 1)
            out["step_before_init_message"] = last_message()
            dll.fmi2Reset(c)
        out["exit_before_enter"] = dll.fmi2ExitInitializationMode(c)
        dll.fmi2Reset(c)
        out["setup"] = dll.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0)
        out["enter"] = dll.fmi2EnterInitializationMode(c)
        out["exit"] = dll.fmi2ExitInitializationMode(c)
        if is_cs:
            out["step_wrong_time"] = dll.fmi2DoStep(c, 5.0, 0.1, 1)
            out["step_wrong_time_message"] = last_message()
            out["step_after_failure"] = dll.fmi2DoStep(c, 0.0, 0.1, 1)
            out["step_after_failure_message"] = last_message()
        else:
            x = (c_double * 1)(0.0)
            out["wrong_nx"] = dll.fmi2SetContinuousStates(c, x, 12345)
            out["wrong_nx_message"] = last_message()
            out["derivatives_after_failure"] = dll.fmi2GetDerivatives(c, x, 0)
        dll.fmi2FreeInstance(c)

        def cycle():
            c = new()
            dll.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0)
            dll.fmi2EnterInitializationMode(c)
            dll.fmi2ExitInitializationMode(c)
            if is_cs:
                dll.fmi2DoStep(c, 0.0, 1e-3, 1)
            dll.fmi2Terminate(c)
            dll.fmi2FreeInstance(c)
    else:
        dll.fmi3InstantiateCoSimulation.restype = c_void_p
        dll.fmi3InstantiateCoSimulation.argtypes = [c_char_p, c_char_p, c_char_p, c_bool,
                                                    c_bool, c_bool, c_bool, c_void_p,
                                                    c_size_t, c_void_p, LOGGER3, c_void_p]
        dll.fmi3InstantiateModelExchange.restype = c_void_p
        dll.fmi3InstantiateModelExchange.argtypes = [c_char_p, c_char_p, c_char_p, c_bool,
                                                     c_bool, c_void_p, LOGGER3]
        dll.fmi3FreeInstance.argtypes = [c_void_p]
        for f in ("fmi3GetFloat64", "fmi3SetFloat64"):
            getattr(dll, f).argtypes = [c_void_p, POINTER(c_uint32), c_size_t,
                                        POINTER(c_double), c_size_t]
        dll.fmi3EnterInitializationMode.argtypes = [c_void_p, c_bool, c_double, c_double,
                                                    c_bool, c_double]
        for f in ("fmi3ExitInitializationMode", "fmi3Terminate", "fmi3Reset",
                  "fmi3EnterEventMode", "fmi3EnterContinuousTimeMode"):
            getattr(dll, f).argtypes = [c_void_p]
        dll.fmi3DoStep.argtypes = [c_void_p, c_double, c_double, c_bool, POINTER(c_bool),
                                   POINTER(c_bool), POINTER(c_bool), POINTER(c_double)]
        dll.fmi3GetContinuousStateDerivatives.argtypes = [c_void_p, POINTER(c_double),
                                                          c_size_t]
        dll.fmi3SetContinuousStates.argtypes = [c_void_p, POINTER(c_double), c_size_t]
        vr = (c_uint32 * 1)(real_vr)
        bad = (c_uint32 * 1)(bad_vr)
        flags = [c_bool() for _ in range(3)]
        last = c_double()

        def new(tok=token):
            if is_cs:
                return dll.fmi3InstantiateCoSimulation(b"robust", tok, b"", False, False,
                                                       False, False, None, 0, None, _log3,
                                                       None)
            return dll.fmi3InstantiateModelExchange(b"robust", tok, b"", False, False, None,
                                                    _log3)

        def step(c, t, h):
            return dll.fmi3DoStep(c, t, h, True, byref(flags[0]), byref(flags[1]),
                                  byref(flags[2]), byref(last))

        out["null"] = [dll.fmi3GetFloat64(None, vr, 1, val, 1),
                       dll.fmi3SetFloat64(None, vr, 1, val, 1),
                       dll.fmi3EnterInitializationMode(None, False, 0, 0, False, 0),
                       dll.fmi3Terminate(None), dll.fmi3Reset(None),
                       step(None, 0.0, 0.1) if is_cs else dll.fmi3EnterEventMode(None)]
        dll.fmi3FreeInstance(None)
        out["wrong_guid"] = new(b"{00000000-0000}") or 0
        out["wrong_guid_message"] = last_message()
        c = new()
        out["instance"] = bool(c)
        out["bad_vr_get"] = dll.fmi3GetFloat64(c, bad, 1, val, 1)
        out["bad_vr_message"] = last_message()
        out["after_failure"] = dll.fmi3SetFloat64(c, vr, 1, val, 1)
        out["after_failure_message"] = last_message()
        out["reset"] = dll.fmi3Reset(c)
        if is_cs:
            out["step_before_init"] = step(c, 0.0, 0.1)
            out["step_before_init_message"] = last_message()
            dll.fmi3Reset(c)
        out["exit_before_enter"] = dll.fmi3ExitInitializationMode(c)
        dll.fmi3Reset(c)
        out["setup"] = 0
        out["enter"] = dll.fmi3EnterInitializationMode(c, False, 0.0, 0.0, False, 0.0)
        out["exit"] = dll.fmi3ExitInitializationMode(c)
        if is_cs:
            out["step_wrong_time"] = step(c, 5.0, 0.1)
            out["step_wrong_time_message"] = last_message()
            out["step_after_failure"] = step(c, 0.0, 0.1)
            out["step_after_failure_message"] = last_message()
        else:
            x = (c_double * 1)(0.0)
            out["wrong_nx"] = dll.fmi3SetContinuousStates(c, x, 12345)
            out["wrong_nx_message"] = last_message()
            out["derivatives_after_failure"] = dll.fmi3GetContinuousStateDerivatives(c, x, 0)
        dll.fmi3FreeInstance(c)

        def cycle():
            c = new()
            dll.fmi3EnterInitializationMode(c, False, 0.0, 0.0, False, 0.0)
            dll.fmi3ExitInitializationMode(c)
            if is_cs:
                step(c, 0.0, 1e-3)
            dll.fmi3Terminate(c)
            dll.fmi3FreeInstance(c)

    for _ in range(100):
        cycle()
    before = rss_kb()
    for _ in range(1000):
        cycle()
    out["rss_growth_kb"] = rss_kb() - before
    print(json.dumps(out))


if __name__ == "__main__":
    main(sys.argv[1])
