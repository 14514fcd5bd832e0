"""Blocks.Sources against their closed forms: values, event instants, parameter checks."""
import math

import numpy as np
import pytest

from acausal import Experiment, Model, ModelError, ParameterError
from acausal.compiler.pipeline import compile_model
from acausal.library.blocks import sources
from acausal.simulate import simulate


def run(blocks: dict, stop_time=2.0, interval=0.01, **kw):
    """Simulate a model holding `blocks` (name -> block) and nothing else."""
    class Sources(Model):
        experiment = Experiment(stop_time=stop_time, interval=interval, tolerance=1e-8)

        def build(self):
            for name, block in blocks.items():
                setattr(self, name, block)
    return simulate(Sources, **kw)


def event_times(res):
    return sorted(t for t, _ in res.events)


def has_event(res, t, tol=1e-9):
    return any(abs(te - t) <= tol for te in event_times(res))


def test_constant():
    res = run({"c": sources.Constant(k=2.5)}, stop_time=1)
    assert np.all(res["c.y"] == 2.5)


def test_step_value_and_event_time():
    res = run({"s": sources.Step(height=2, offset=1, startTime=0.55)})
    assert res.value("s.y", 0.0) == 1.0
    assert res.value("s.y", 0.549) == 1.0
    assert res.value("s.y", 0.55) == 3.0          # right-continuous at the event
    assert res.value("s.y", 2.0) == 3.0
    assert has_event(res, 0.55)
    # left and right limits are both recorded at the event instant
    k = np.nonzero(np.abs(res.time - 0.55) <= 1e-12)[0]
    assert len(k) >= 2 and res["s.y"][k[0]] == 1.0 and res["s.y"][k[-1]] == 3.0


def test_step_at_start_time_zero_is_already_high():
    res = run({"s": sources.Step(height=1, startTime=0)}, stop_time=0.5)
    assert res["s.y"][0] == 1.0


def test_ramp():
    res = run({"r": sources.Ramp(height=3, duration=1.5, offset=-1, startTime=0.25)})
    t = np.array([0.0, 0.2, 0.25, 0.7, 1.0, 1.75, 1.9])
    expected = -1 + np.clip((t - 0.25) / 1.5, 0, 1) * 3
    assert res.value("r.y", t) == pytest.approx(expected, abs=1e-12)
    assert has_event(res, 0.25) and has_event(res, 1.75)


def test_ramp_with_zero_duration_is_a_step():
    res = run({"r": sources.Ramp(height=2, duration=0, startTime=0.5)}, stop_time=1)
    assert res.value("r.y", 0.49) == 0 and res.value("r.y", 0.5) == 2
    assert np.all(np.isfinite(res["r.y"]))


def test_sine_and_cosine():
    blocks = {"s": sources.Sine(amplitude=2, f=1.5, phase=0.3, offset=0.5, startTime=0.2),
              "c": sources.Cosine(amplitude=2, f=1.5, phase=0.3, offset=0.5, startTime=0.2)}
    res = run(blocks)
    t = res.time
    arg = 2 * math.pi * 1.5 * (t - 0.2) + 0.3
    on = t >= 0.2
    # before startTime the output is the offset; right limits at the event
    s_exp = 0.5 + np.where(on, 2 * np.sin(arg), 0)
    c_exp = 0.5 + np.where(on, 2 * np.cos(arg), 0)
    after = t > 0.2 + 1e-9
    before = t < 0.2 - 1e-9
    assert res["s.y"][after] == pytest.approx(s_exp[after], abs=1e-12)
    assert res["c.y"][after] == pytest.approx(c_exp[after], abs=1e-12)
    assert np.all(res["s.y"][before] == 0.5) and np.all(res["c.y"][before] == 0.5)
    assert has_event(res, 0.2)


def test_exp_sine():
    res = run({"e": sources.ExpSine(amplitude=1.5, f=2, damping=0.7, phase=0.1)})
    t = res.time
    assert res["e.y"] == pytest.approx(
        1.5 * np.exp(-0.7 * t) * np.sin(2 * math.pi * 2 * t + 0.1), abs=1e-12)


def test_exponentials():
    res = run({"e": sources.Exponentials(outMax=2, riseTime=0.5, riseTimeConst=0.1,
                                         fallTimeConst=0.2)})
    t = np.array([0.1, 0.4, 0.6, 1.5])
    yr = 2 * (1 - math.exp(-0.5 / 0.1))
    exp = np.where(t < 0.5, 2 * (1 - np.exp(-t / 0.1)), yr * np.exp(-(t - 0.5) / 0.2))
    assert res.value("e.y", t) == pytest.approx(exp, rel=1e-10)
    assert res.value("e.y_riseTime", 1.0) == pytest.approx(yr)


def test_pulse_values_and_events():
    res = run({"p": sources.Pulse(amplitude=3, width=25, period=0.4, offset=1,
                                  startTime=0.3)}, stop_time=2)
    t = np.arange(0, 2.0, 0.01) + 0.005       # avoid the event instants themselves
    phase = np.mod(t - 0.3, 0.4)
    expected = 1 + np.where((t >= 0.3) & (phase < 0.1), 3, 0)
    assert res.value("p.y", t) == pytest.approx(expected)
    for k in range(4):
        assert has_event(res, 0.3 + 0.4 * k, 1e-9)          # rising edges
        assert has_event(res, 0.3 + 0.4 * k + 0.1, 1e-9)    # falling edges
    assert res.value("p.count", 1.95) == 4


def test_pulse_with_limited_number_of_periods():
    res = run({"p": sources.Pulse(width=50, period=0.5, nperiod=2)}, stop_time=2)
    assert res.value("p.y", 0.1) == 1 and res.value("p.y", 0.6) == 1
    assert res.value("p.y", 1.1) == 0 and res.value("p.y", 1.6) == 0
    res0 = run({"p": sources.Pulse(nperiod=0)}, stop_time=1)
    assert np.all(res0["p.y"] == 0)


def test_sawtooth():
    res = run({"s": sources.SawTooth(amplitude=2, period=0.5, startTime=0.2, nperiod=3)},
              stop_time=2)
    t = np.arange(0, 2.0, 0.01) + 0.003
    n = np.floor((t - 0.2) / 0.5)
    expected = np.where((t >= 0.2) & (n < 3), 2 * ((t - 0.2) - 0.5 * n) / 0.5, 0)
    assert res.value("s.y", t) == pytest.approx(expected, abs=1e-9)


def test_trapezoid():
    res = run({"tr": sources.Trapezoid(amplitude=2, rising=0.1, width=0.2, falling=0.1,
                                       period=0.6, offset=0.5)}, stop_time=1.5)
    t = np.arange(0, 1.5, 0.01) + 0.004
    ph = np.mod(t, 0.6)
    shape = np.where(ph < 0.1, ph / 0.1, np.where(ph < 0.3, 1, np.where(ph < 0.4,
                                                                        (0.4 - ph) / 0.1, 0)))
    assert res.value("tr.y", t) == pytest.approx(0.5 + 2 * shape, abs=1e-9)


def test_time_table_interpolation_jump_and_extrapolation():
    table = [[0, 0], [1, 1], [1, 3], [2, 2]]
    res = run({"tt": sources.TimeTable(table=table, offset=0.5, startTime=0.5)}, stop_time=3)
    # shiftTime defaults to startTime: the table is read at time - 0.5
    assert res.value("tt.y", 0.25) == 0.5                    # offset before startTime
    assert res.value("tt.y", 1.0) == pytest.approx(0.5 + 0.5)
    assert res.value("tt.y", 1.5) == pytest.approx(0.5 + 3)  # right limit of the jump
    assert res.value("tt.y", 1.4999) == pytest.approx(0.5 + 0.9999, abs=1e-9)
    assert res.value("tt.y", 2.0) == pytest.approx(0.5 + 2.5)
    assert res.value("tt.y", 3.0) == pytest.approx(0.5 + 1.5)   # last interval extended
    assert has_event(res, 0.5) and has_event(res, 1.5)


def test_time_table_time_scale_and_shift():
    res = run({"tt": sources.TimeTable(table=[[0, 0], [1, 2]], timeScale=2, shiftTime=0.5)},
              stop_time=2)
    assert res.value("tt.y", 1.5) == pytest.approx(2 * (1.5 - 0.5) / 2)


@pytest.mark.parametrize("table, problem", [
    ([[1, 0], [2, 1]], "first point in time has to be 0"),
    ([[0, 0, 1]], "2 columns"),
    (np.zeros((0, 2)), "no table values"),
    ([[0, 0], [2, 1], [1, 2]], "must not decrease"),
])
def test_time_table_rejects_bad_tables(table, problem):
    with pytest.raises(ParameterError, match=problem) as err:
        run({"tt": sources.TimeTable(table=table)}, stop_time=1)
    assert "tt.table" in str(err.value)


def _switching_times(dq, qd_max, qdd_max, t0):
    sd_max = 1 / max(abs(d) / v for d, v in zip(dq, qd_max))
    sdd_max = 1 / max(abs(d) / a for d, a in zip(dq, qdd_max))
    Ta1, Ta2 = math.sqrt(1 / sdd_max), sd_max / sdd_max
    if Ta2 >= Ta1:
        return [t0, t0 + Ta1, t0 + 2 * Ta1]
    return [t0, t0 + Ta2, t0 + 1 / sd_max, t0 + 1 / sd_max + Ta2]


def ptp_closed_form(t, dq, qd_max, qdd_max, t0=0.0):
    """(s, sd, sdd) of the time-optimal path for the most constrained axis."""
    sd_max = 1 / max(abs(d) / v for d, v in zip(dq, qd_max))
    sdd_max = 1 / max(abs(d) / a for d, a in zip(dq, qdd_max))
    Ta1 = math.sqrt(1 / sdd_max)
    Ta2 = sd_max / sdd_max
    tau = t - t0
    if Ta2 >= Ta1:        # never reaches the speed limit: bang-bang
        Te = 2 * Ta1
        sdd = np.where(tau < 0, 0, np.where(tau < Ta1, sdd_max, np.where(tau < Te, -sdd_max, 0)))
        sd = np.where(tau < 0, 0, np.where(tau < Ta1, sdd_max * tau, np.where(
            tau < Te, sdd_max * (Te - tau), 0)))
        s = np.where(tau < 0, 0, np.where(tau < Ta1, sdd_max * tau ** 2 / 2, np.where(
            tau < Te, 1 - sdd_max * (Te - tau) ** 2 / 2, 1)))
        return s, sd, sdd, Te
    Tv = 1 / sd_max
    Te = Tv + Ta2
    sdd = np.where(tau < 0, 0, np.where(tau < Ta2, sdd_max, np.where(
        tau < Tv, 0, np.where(tau < Te, -sdd_max, 0))))
    sd = np.where(tau < 0, 0, np.where(tau < Ta2, sdd_max * tau, np.where(
        tau < Tv, sd_max, np.where(tau < Te, sdd_max * (Te - tau), 0))))
    s = np.where(tau < 0, 0, np.where(tau < Ta2, sdd_max * tau ** 2 / 2, np.where(
        tau < Tv, sd_max * Ta2 / 2 + sd_max * (tau - Ta2), np.where(
            tau < Te, 1 - sdd_max * (Te - tau) ** 2 / 2, 1))))
    return s, sd, sdd, Te


@pytest.mark.parametrize("dq, qd, qdd", [([1.5708], [1], [1]),       # with constant speed
                                         ([1.0, -2.0], [2, 2], [1, 1]),  # bang-bang
                                         ([1.0, 2.0], [1], [1])])
def test_kinematic_ptp_acceleration(dq, qd, qdd):
    res = run({"ptp": sources.KinematicPTP(deltaq=dq, qd_max=qd, qdd_max=qdd,
                                           startTime=0.5)}, stop_time=5)
    t = np.arange(0, 5, 0.01) + 0.003
    _, _, sdd, Te = ptp_closed_form(t, dq, qd * len(dq) if len(qd) == 1 else qd,
                                    qdd * len(dq) if len(qdd) == 1 else qdd, 0.5)
    for i, d in enumerate(dq):
        assert res.value(f"ptp.y[{i + 1}]", t) == pytest.approx(d * sdd, abs=1e-12)
    assert has_event(res, 0.5) and has_event(res, 0.5 + Te, 1e-9)


@pytest.mark.parametrize("q_begin, q_end, qd, qdd", [([0.5], [2.0], [1], [2]),
                                                     ([0.0], [1.0], [4], [1]),
                                                     ([1.0, 0.0], [0.0, 3.0], [1, 2], [2, 1])])
def test_kinematic_ptp2_profile(q_begin, q_end, qd, qdd):
    res = run({"p": sources.KinematicPTP2(q_begin=q_begin, q_end=q_end, qd_max=qd,
                                          qdd_max=qdd, startTime=0.2)}, stop_time=6)
    dq = [e - b for b, e in zip(q_begin, q_end)]
    n = len(dq)
    qdv = qd * n if len(qd) == 1 else qd
    qddv = qdd * n if len(qdd) == 1 else qdd
    # compare on the output grid (the profile is quadratic between the samples), away from
    # the switching instants where left and right limits differ
    t = res.time
    s, sd, sdd, Te = ptp_closed_form(t, dq, qdv, qddv, 0.2)
    for i in range(n):
        k = f"[{i + 1}]"
        assert res["p.q" + k] == pytest.approx(q_begin[i] + dq[i] * s, abs=1e-12)
        assert res["p.qd" + k] == pytest.approx(dq[i] * sd, abs=1e-12)
        sw = _switching_times(dq, qdv, qddv, 0.2)
        away = np.all(np.abs(t[:, None] - np.array(sw)[None, :]) > 1e-9, axis=1)
        assert res["p.qdd" + k][away] == pytest.approx(dq[i] * sdd[away], abs=1e-12)
        assert res.value("p.q" + k, 6.0) == pytest.approx(q_end[i])
        # the velocity limit holds on every axis
        assert np.max(np.abs(res["p.qd" + k])) <= qdv[i] * (1 + 1e-12)
    assert res.value("p.endTime", 1.0) == pytest.approx(0.2 + Te)
    assert res.value("p.moving[1]", 0.2 + Te - 0.01) == 1
    assert res.value("p.moving[1]", 0.2 + Te + 0.01) == 0


def test_kinematic_ptp2_zero_distance_stays_at_rest():
    res = run({"p": sources.KinematicPTP2(q_begin=[1.0], q_end=[1.0])}, stop_time=1)
    assert np.all(res["p.q[1]"] == 1.0) and np.all(res["p.qd[1]"] == 0)
    assert np.all(res["p.moving[1]"] == 0)


def test_kinematic_ptp_sizes_must_agree():
    with pytest.raises(ParameterError, match="qd_max"):
        run({"p": sources.KinematicPTP(deltaq=[1, 2, 3], qd_max=[1, 2])}, stop_time=1)


@pytest.mark.parametrize("block, name", [
    (lambda: sources.Pulse(period=0), "p.period"),
    (lambda: sources.Pulse(width=150), "p.width"),
    (lambda: sources.Ramp(duration=-1), "p.duration"),
    (lambda: sources.KinematicPTP(qd_max=[0]), "p.qd_max"),
    (lambda: sources.Trapezoid(rising=-0.1), "p.rising"),
])
def test_invalid_parameters_name_the_component(block, name):
    with pytest.raises(ParameterError) as err:
        run({"p": block()}, stop_time=1)
    assert name in str(err.value)


def test_unknown_modifier_is_reported():
    with pytest.raises(ModelError, match="amplitde"):
        run({"s": sources.Sine(amplitde=2)}, stop_time=1)


def test_parameters_change_without_recompiling():
    class S(Model):
        experiment = Experiment(stop_time=1, interval=0.1)

        def build(self):
            self.s = sources.Step(startTime=0.5)
    compiled = compile_model(S)
    a = simulate(compiled)
    b = simulate(compiled, parameters={"s.startTime": 0.25, "s.height": 4})
    assert a.value("s.y", 0.3) == 0 and b.value("s.y", 0.3) == 4
    assert has_event(b, 0.25)


def test_boolean_sources():
    res = run({"bs": sources.BooleanStep(startTime=0.5),
               "bs2": sources.BooleanStep(startTime=0.5, startValue=True),
               "bc": sources.BooleanConstant(k=False),
               "bp": sources.BooleanPulse(width=40, period=0.5, startTime=0.2),
               "ic": sources.IntegerConstant(k=3),
               "ist": sources.IntegerStep(height=2, offset=1, startTime=0.3)}, stop_time=2)
    assert res.value("bs.y", 0.4) == 0 and res.value("bs.y", 0.6) == 1
    assert res.value("bs2.y", 0.4) == 1 and res.value("bs2.y", 0.6) == 0
    assert np.all(res["bc.y"] == 0) and np.all(res["ic.y"] == 3)
    assert res.value("ist.y", 0.2) == 1 and res.value("ist.y", 0.4) == 3
    t = np.arange(0, 2, 0.01) + 0.004
    expected = (t >= 0.2) & (np.mod(t - 0.2, 0.5) < 0.2)
    assert res.value("bp.y", t) == pytest.approx(expected.astype(float))


def test_real_expression():
    import casadi as ca
    from acausal import time

    class E(Model):
        experiment = Experiment(stop_time=1, interval=0.1)

        def build(self):
            self.e = sources.RealExpression(y=2 * ca.sin(time))
            self.z = sources.RealExpression()
    res = simulate(E)
    assert res["e.y"] == pytest.approx(2 * np.sin(res.time))
    assert np.all(res["z.y"] == 0)


def test_clock():
    res = run({"c": sources.ContinuousClock(offset=1, startTime=0.5)}, stop_time=1)
    assert res.value("c.y", 0.25) == 1 and res.value("c.y", 0.75) == pytest.approx(1.25)
