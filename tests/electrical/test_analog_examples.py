"""models/msl_analytic/CharacteristicIdealDiodes.py and ChuaCircuit.py (MSL Analog examples
without a reference result, hence not in models/msl) against analytic expectations.

CharacteristicIdealDiodes: each diode in series with 1 mOhm follows its piecewise linear
characteristic exactly, and switches where the source voltage crosses the knee.
ChuaCircuit: Chua's resistor follows its characteristic, the energy balance of the circuit
holds, and the trajectory is the double scroll (both outer regions visited, bounded). A
minimal reproducer of the solver problem that stops the full-length Chua run is at the end.
"""
from __future__ import annotations

import importlib.util
import math
from pathlib import Path

import numpy as np
import pytest

from acausal import Experiment, Model, Variable, der, if_else
from acausal.simulate import simulate

MODELS = Path(__file__).resolve().parents[2] / "models" / "msl_analytic"


def load_model(name: str):
    spec = importlib.util.spec_from_file_location(f"msl_model_{name}", MODELS / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return getattr(module, name)


# --- CharacteristicIdealDiodes ----------------------------------------------------------
def _diode_current(u, R, Ron, Goff, Vknee):
    """Current of an ideal diode (Ron, Goff, Vknee) in series with R across the voltage u.

    Conducting (s > 0): v = Ron*s + Vknee, i = s + Goff*Vknee; blocking: i = Goff*v. The
    state changes at s = 0, i.e. at u = Vknee*(1 + R*Goff)."""
    on = u > Vknee * (1 + R * Goff)
    s_on = (u - Vknee - R * Goff * Vknee) / (R + Ron)
    return np.where(on, s_on + Goff * Vknee, Goff * u / (1 + R * Goff))


def test_characteristic_ideal_diodes():
    res = simulate(load_model("CharacteristicIdealDiodes"))
    assert res.status == "ok"
    t = res.time
    sine = 10 * np.sin(2 * math.pi * t)
    R = 1e-3
    cases = [("Ideal", sine, 0.0, 0.0, 0.0),
             ("With_Ron_Goff", sine - 9, 0.1, 0.1, 0.0),
             ("With_Ron_Goff_Vknee", sine, 0.2, 0.2, 5.0)]
    for name, u, Ron, Goff, Vknee in cases:
        expected = _diode_current(u, R, Ron, Goff, Vknee)
        assert np.abs(res[f"{name}.i"] - expected).max() < 1e-9 * max(1, abs(expected).max()), \
            name
        assert np.allclose(res[f"{name}.v"] + R * res[f"{name}.i"], u, atol=1e-9)
    # the perfect diode: no voltage while conducting, no current while blocking
    on = res["Ideal.off"] == 0
    assert np.abs(res["Ideal.v"][on]).max() < 1e-9
    assert np.abs(res["Ideal.i"][~on]).max() < 1e-9
    # state events where the sources cross the knees: 0.5 s (Ideal), sin = 0.9
    # (With_Ron_Goff), sin = 0.5*(1 + 1e-3*0.2) (With_Ron_Goff_Vknee)
    a, b = math.asin(0.9) / (2 * math.pi), math.asin(0.5 * (1 + 2e-4)) / (2 * math.pi)
    expected_events = sorted([0.5, a, 0.5 - a, b, 0.5 - b])
    found = sorted(te for te, kind in res.events if "state" in kind)
    assert found == pytest.approx(expected_events, abs=1e-6)


# --- ChuaCircuit ---------------------------------------------------------------------
@pytest.fixture(scope="module")
def chua():
    return simulate(load_model("ChuaCircuit"), stop_time=3000.0, interval=0.1)


def test_chua_resistor_follows_its_characteristic(chua):
    v, i = chua["Nr.v"], chua["Nr.i"]
    Ga, Gb, Ve = -0.757576, -0.409091, 1.0
    expected = np.where(v < -Ve, Gb * (v + Ve) - Ga * Ve,
                        np.where(v > Ve, Gb * (v - Ve) + Ga * Ve, Ga * v))
    assert np.abs(i - expected).max() < 1e-9
    assert np.allclose(chua["C1.v"], v)


def test_chua_energy_balance(chua):
    """d/dt(C1 v1^2/2 + C2 v2^2/2 + L iL^2/2) = -(G losses) - (Ro losses) - v1*i_Nr."""
    t = chua.time
    v1, v2, iL = chua["C1.v"], chua["C2.v"], chua["L.i"]
    stored = 0.5 * 10 * v1 ** 2 + 0.5 * 100 * v2 ** 2 + 0.5 * 18 * iL ** 2
    dissipated = chua["G.LossPower"] + chua["Ro.LossPower"] + chua["Nr.v"] * chua["Nr.i"]
    balance = stored[-1] - stored[0] + np.trapezoid(dissipated, t)
    assert abs(balance) < 1e-3 * np.trapezoid(np.abs(dissipated), t)


def test_chua_double_scroll(chua):
    v1 = chua["C1.v"]
    late = chua.time > 500
    assert (v1[late] > 1).mean() > 0.1 and (v1[late] < -1).mean() > 0.1
    assert np.abs(v1).max() < 5.0
    # every pass through |v| = Ve is a state event
    assert len([e for e in chua.events if "state" in e[1]]) >= 6




def test_chua_full_length_run():
    res = simulate(load_model("ChuaCircuit"))
    assert res.status == "ok" and np.abs(res["C1.v"]).max() < 5.0


def test_repro_crossing_missed_when_the_frozen_mode_overflows():
    class Runaway(Model):
        """x falls from 2 to 1 (x' = x - 3, which diverges if kept), then rests at 1
        (x' = 1 - x): one state event at t = ln 2."""
        experiment = Experiment(stop_time=5e4, interval=1.0)
        x = Variable(2.0, fixed=True)

        def equations(self):
            return [der(self.x) == if_else(self.x < 1, 1 - self.x, self.x - 3)]

    res = simulate(Runaway)
    # CVODES' own error on the diverging branch at rtol 1e-6 is ~3e-5 in x, so the instant
    # is as accurate as the integration (~1e-5), not more
    assert res.events and res.events[0][0] == pytest.approx(math.log(2), abs=1e-4)
    assert res["x"][-1] == pytest.approx(1.0)
