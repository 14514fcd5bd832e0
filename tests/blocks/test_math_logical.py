"""Blocks.Math, Blocks.Nonlinear, Blocks.Logical and Blocks.Routing: values and events."""
import math

import numpy as np
import pytest

from acausal import Experiment, Model, ParameterError, connect, time
from acausal.library.blocks import logical, nonlinear, routing, sources
from acausal.library.blocks import math as bmath
from acausal.simulate import simulate

TOL = 1e-10


def model(build, stop_time=2.0, interval=0.01):
    class M(Model):
        experiment = Experiment(stop_time=stop_time, interval=interval, tolerance=TOL)

        def build(self):
            build(self)
    return M


def run(build, **kw):
    return simulate(model(build, **kw))


def sine_and_ramp(m):
    m.sine = sources.Sine(f=1, amplitude=1.5)
    m.ramp = sources.Ramp(height=2, duration=2)


def state_events(res):
    return sorted(t for t, k in res.events if k == "state event")


def test_linear_blocks():
    def build(m):
        sine_and_ramp(m)
        m.gain = bmath.Gain(k=-3)
        m.add = bmath.Add(k1=2, k2=-0.5)
        m.add3 = bmath.Add3(k1=1, k2=2, k3=3)
        m.fb = bmath.Feedback()
        m.prod = bmath.Product()
        m.div = bmath.Division()
        m.one = sources.Constant(k=1)
        connect(m.sine.y, m.gain.u)
        for b in (m.add, m.fb, m.prod):
            connect(m.sine.y, b.u1)
            connect(m.ramp.y, b.u2)
        connect(m.sine.y, m.add3.u1)
        connect(m.ramp.y, m.add3.u2)
        connect(m.one.y, m.add3.u3)
        connect(m.sine.y, m.div.u1)
        connect(m.one.y, m.div.u2)
    res = run(build)
    s, r = res["sine.y"], res["ramp.y"]
    assert res["sine.y"] == pytest.approx(1.5 * np.sin(2 * math.pi * res.time), abs=1e-12)
    assert res["gain.y"] == pytest.approx(-3 * s)
    assert res["add.y"] == pytest.approx(2 * s - 0.5 * r)
    assert res["add3.y"] == pytest.approx(s + 2 * r + 3)
    assert res["fb.y"] == pytest.approx(s - r)
    assert res["prod.y"] == pytest.approx(s * r)
    assert res["div.y"] == pytest.approx(s)


def test_vector_blocks():
    def build(m):
        sine_and_ramp(m)
        m.mg = bmath.MatrixGain(K=[[1, 2], [3, 4], [5, 6]])
        m.sum = bmath.Sum(nin=3, k=[1, -1, 2])
        m.msum = bmath.MultiSum(nu=2, k=[2, 3])
        m.mprod = bmath.MultiProduct(nu=2)
        m.mm = bmath.MinMax(nu=2)
        connect(m.sine.y, m.mg.u[0])
        connect(m.ramp.y, m.mg.u[1])
        connect(m.mg.y, m.sum.u)
        for b in (m.msum, m.mprod, m.mm):
            connect(m.sine.y, b.u[0])
            connect(m.ramp.y, b.u[1])
    res = run(build)
    s, r = res["sine.y"], res["ramp.y"]
    y = [s + 2 * r, 3 * s + 4 * r, 5 * s + 6 * r]
    for i in range(3):
        assert res[f"mg.y[{i + 1}]"] == pytest.approx(y[i])
    assert res["sum.y"] == pytest.approx(y[0] - y[1] + 2 * y[2])
    assert res["msum.y"] == pytest.approx(2 * s + 3 * r)
    assert res["mprod.y"] == pytest.approx(s * r)
    assert res["mm.yMax"] == pytest.approx(np.maximum(s, r))
    assert res["mm.yMin"] == pytest.approx(np.minimum(s, r))


def test_unary_functions():
    def build(m):
        m.ramp = sources.Ramp(height=2, duration=2, offset=0.1)
        blocks = {"sqrt": bmath.Sqrt(), "sin": bmath.Sin(), "cos": bmath.Cos(),
                  "tan": bmath.Tan(), "atan": bmath.Atan(), "exp": bmath.Exp(),
                  "log": bmath.Log(), "log10": bmath.Log10(), "tanh": bmath.Tanh(),
                  "pow": bmath.Power(base=2), "logb": bmath.Log(base=2),
                  "wrap": bmath.WrapAngle(), "wrap2": bmath.WrapAngle(positiveRange=True)}
        for n, b in blocks.items():
            setattr(m, n, b)
            connect(m.ramp.y, getattr(m, n).u)
    res = run(build, stop_time=2)
    u = res["ramp.y"]
    for name, f in {"sqrt": np.sqrt, "sin": np.sin, "cos": np.cos, "tan": np.tan,
                    "atan": np.arctan, "exp": np.exp, "log": np.log, "log10": np.log10,
                    "tanh": np.tanh, "pow": lambda x: 2 ** x, "logb": np.log2}.items():
        assert res[f"{name}.y"] == pytest.approx(f(u), rel=1e-12), name
    assert res["wrap.y"] == pytest.approx(u)       # u < pi


def test_wrap_angle():
    def build(m):
        m.r = sources.Ramp(height=20, duration=2, offset=-10)
        m.w = bmath.WrapAngle()
        m.wp = bmath.WrapAngle(positiveRange=True)
        connect(m.r.y, m.w.u)
        connect(m.r.y, m.wp.u)
    res = run(build)
    u = res["r.y"]
    a = np.mod(u, 2 * math.pi)
    assert res["wp.y"] == pytest.approx(a, abs=1e-12)
    assert res["w.y"] == pytest.approx(np.where(a > math.pi, a - 2 * math.pi, a), abs=1e-12)
    assert np.all(res["w.y"] > -math.pi) and np.all(res["w.y"] <= math.pi)


def test_abs_and_sign_with_and_without_events():
    def build(m):
        m.sine = sources.Sine(f=1)
        m.abs = bmath.Abs()
        m.absE = bmath.Abs(generateEvent=True)
        m.sign = bmath.Sign()
        m.signE = bmath.Sign(generateEvent=True)
        for b in (m.abs, m.absE, m.sign, m.signE):
            connect(m.sine.y, b.u)
    res = run(build)
    s = res["sine.y"]
    # with events the frozen branch holds up to the located crossing (within ~1e-12)
    assert res["abs.y"] == pytest.approx(np.abs(s)) and res["absE.y"] == pytest.approx(
        np.abs(s), abs=1e-9)
    inner = np.abs(s) > 1e-9
    assert res["signE.y"][inner] == pytest.approx(np.sign(s[inner]))
    assert res["sign.y"][inner] == pytest.approx(np.sign(s[inner]))
    # the events of signE: zero crossings of sin(2 pi t) at t = 0.5, 1, 1.5
    ev = state_events(res)
    for t in (0.5, 1.0, 1.5):
        assert any(abs(te - t) < 1e-8 for te in ev), ev


def test_min_max_and_conversions():
    def build(m):
        sine_and_ramp(m)
        m.mx = bmath.Max()
        m.mn = bmath.Min()
        for b in (m.mx, m.mn):
            connect(m.sine.y, b.u1)
            connect(m.ramp.y, b.u2)
        m.r2b = bmath.RealToBoolean(threshold=0.5)
        m.b2r = bmath.BooleanToReal(realTrue=3, realFalse=-1)
        m.p2r = bmath.PolarToRectangular()
        m.r2p = bmath.RectangularToPolar()
        connect(m.sine.y, m.r2b.u)
        connect(m.r2b.y, m.b2r.u)
        connect(m.ramp.y, m.p2r.u_abs)
        connect(m.sine.y, m.p2r.u_arg)
        connect(m.p2r.y_re, m.r2p.u_re)
        connect(m.p2r.y_im, m.r2p.u_im)
    res = run(build)
    s, r = res["sine.y"], res["ramp.y"]
    assert res["mx.y"] == pytest.approx(np.maximum(s, r))
    assert res["mn.y"] == pytest.approx(np.minimum(s, r))
    on = s >= 0.5
    away = np.abs(s - 0.5) > 1e-6
    assert res["b2r.y"][away] == pytest.approx(np.where(on, 3, -1)[away])
    assert res["r2p.y_abs"] == pytest.approx(r, abs=1e-12)
    later = r > 0.01
    assert res["r2p.y_arg"][later] == pytest.approx(s[later], abs=1e-9)


def test_limiter_and_dead_zone():
    def build(m):
        m.sine = sources.Sine(f=1, amplitude=2)
        m.lim = nonlinear.Limiter(uMax=1, uMin=-0.5)
        m.limS = nonlinear.Limiter(uMax=1, strict=True, homotopyType="NoHomotopy")
        m.dz = nonlinear.DeadZone(uMax=0.5)
        m.vl = nonlinear.VariableLimiter()
        m.hi = sources.Ramp(height=1, duration=2, offset=0.5)
        m.lo = sources.Constant(k=-1)
        for b in (m.lim, m.limS, m.dz, m.vl):
            connect(m.sine.y, b.u)
        connect(m.hi.y, m.vl.limit1)
        connect(m.lo.y, m.vl.limit2)
    res = run(build)
    s = res["sine.y"]
    assert res["lim.y"] == pytest.approx(np.clip(s, -0.5, 1))
    assert res["limS.y"] == pytest.approx(np.clip(s, -1, 1))      # uMin = -uMax
    assert res["dz.y"] == pytest.approx(np.where(s > 0.5, s - 0.5,
                                                 np.where(s < -0.5, s + 0.5, 0)))
    assert res["vl.y"] == pytest.approx(np.clip(s, -1, res["hi.y"]))
    # smooth(0, ...): the limiter does not stop the integration at its corners
    assert not state_events(res)


def test_limiter_parameter_checks():
    with pytest.raises(ParameterError, match=r"lim\.uMax"):
        run(lambda m: setattr(m, "lim", nonlinear.Limiter(uMax=1, uMin=2)), stop_time=0.1)
    with pytest.raises(ParameterError, match="homotopyType"):
        run(lambda m: setattr(m, "lim", nonlinear.Limiter(homotopyType="Upper")),
            stop_time=0.1)


def test_slew_rate_limiter():
    def build(m):
        m.step = sources.Step(height=1, startTime=0.5)
        m.srl = nonlinear.SlewRateLimiter(Rising=2, Td=1e-4)
        connect(m.step.y, m.srl.u)
    res = run(build, stop_time=1.5)
    t = res.time
    expected = np.clip((t - 0.5) * 2, 0, 1)
    assert res["srl.y"] == pytest.approx(expected, abs=1e-3)


def test_comparisons_and_events():
    def build(m):
        sine_and_ramp(m)
        m.gt = logical.GreaterThreshold(threshold=0.75)
        m.ge = logical.GreaterEqualThreshold(threshold=0.75)
        m.lt = logical.LessThreshold(threshold=-0.75)
        m.le = logical.LessEqualThreshold(threshold=-0.75)
        for b in (m.gt, m.ge, m.lt, m.le):
            connect(m.sine.y, b.u)
        m.g = logical.Greater()
        m.l = logical.Less()
        for b in (m.g, m.l):
            connect(m.sine.y, b.u1)
            connect(m.ramp.y, b.u2)
    res = run(build)
    s, r = res["sine.y"], res["ramp.y"]
    away = np.abs(np.abs(s) - 0.75) > 1e-6
    assert res["gt.y"][away] == pytest.approx((s > 0.75)[away].astype(float))
    assert res["ge.y"][away] == pytest.approx((s >= 0.75)[away].astype(float))
    assert res["lt.y"][away] == pytest.approx((s < -0.75)[away].astype(float))
    assert res["le.y"][away] == pytest.approx((s <= -0.75)[away].astype(float))
    far = np.abs(s - r) > 1e-6
    assert res["g.y"][far] == pytest.approx((s > r)[far].astype(float))
    assert res["l.y"][far] == pytest.approx((s < r)[far].astype(float))
    # 1.5*sin(2 pi t) = 0.75 at t = 1/12 and 5/12 (+ 1): state events located precisely
    ev = state_events(res)
    for t0 in (1 / 12, 5 / 12, 13 / 12, 17 / 12):
        assert any(abs(te - t0) < 1e-8 for te in ev), (t0, ev)
    k = np.nonzero(np.abs(res.time - 1 / 12) < 1e-8)[0]
    assert res["gt.y"][k[0]] == 0 and res["gt.y"][k[-1]] == 1     # left and right limit


def test_boolean_logic_and_switches():
    def build(m):
        m.a = sources.BooleanStep(startTime=0.5)
        m.b = sources.BooleanStep(startTime=1.0, startValue=True)
        for name, cls in (("and_", logical.And), ("or_", logical.Or), ("xor", logical.Xor),
                          ("nor", logical.Nor), ("nand", logical.Nand)):
            setattr(m, name, cls())
            connect(m.a.y, getattr(m, name).u1)
            connect(m.b.y, getattr(m, name).u2)
        m.not_ = logical.Not()
        connect(m.a.y, m.not_.u)
        m.sine = sources.Sine(f=1)
        m.ramp = sources.Ramp(duration=2)
        m.sw = logical.Switch()
        connect(m.sine.y, m.sw.u1)
        connect(m.a.y, m.sw.u2)
        connect(m.ramp.y, m.sw.u3)
        m.lsw = logical.LogicalSwitch()
        connect(m.b.y, m.lsw.u1)
        connect(m.a.y, m.lsw.u2)
        connect(m.not_.y, m.lsw.u3)
    res = run(build)
    for t, (a, b) in {0.25: (0, 1), 0.75: (1, 1), 1.5: (1, 0)}.items():
        v = lambda n: res.value(n, t)  # noqa: E731
        assert v("and_.y") == (a and b) and v("or_.y") == (a or b)
        assert v("xor.y") == (a != b) and v("nor.y") == (not (a or b))
        assert v("nand.y") == (not (a and b)) and v("not_.y") == (not a)
        assert v("lsw.y") == (b if a else (not a))
    t = res.time
    assert res["sw.y"][t > 0.5] == pytest.approx(res["sine.y"][t > 0.5])
    assert res["sw.y"][t < 0.5] == pytest.approx(res["ramp.y"][t < 0.5])


def test_hysteresis_and_on_off_controller():
    def build(m):
        m.sine = sources.Sine(f=1)
        m.hy = logical.Hysteresis(uLow=-0.5, uHigh=0.5)
        m.ref = sources.Constant(k=0.0)
        m.oo = logical.OnOffController(bandwidth=1.0)
        connect(m.sine.y, m.hy.u)
        connect(m.ref.y, m.oo.reference)
        connect(m.sine.y, m.oo.u)
    res = run(build)
    # on when sin > 0.5 (t = 1/12), off when sin < -0.5 (t = 7/12)
    assert res.value("hy.y", 0.05) == 0 and res.value("hy.y", 0.1) == 1
    assert res.value("hy.y", 0.55) == 1 and res.value("hy.y", 0.6) == 0
    # on-off: on below reference - 0.5, stays on until above reference + 0.5
    assert res.value("oo.y", 0.55) == 0 and res.value("oo.y", 0.6) == 1
    assert res.value("oo.y", 1.05) == 1 and res.value("oo.y", 1.1) == 0
    with pytest.raises(ParameterError, match="uHigh"):
        run(lambda m: setattr(m, "h", logical.Hysteresis(uLow=1, uHigh=0)), stop_time=0.1)


def test_edge_change_pre_and_timer():
    def build(m):
        m.p = sources.BooleanPulse(width=50, period=1, startTime=0.25)
        m.e = logical.Edge()
        m.f = logical.FallingEdge()
        m.c = logical.Change()
        m.timer = logical.Timer()
        for b in (m.e, m.f, m.c, m.timer):
            connect(m.p.y, b.u)
    res = run(build, stop_time=2)
    # edge() is true only at the event instant: never at an output point between events
    t = res.time
    between = np.ones_like(t, dtype=bool)
    for te, _ in res.events:
        between &= np.abs(t - te) > 1e-9
    for n in ("e.y", "f.y", "c.y"):
        assert np.all(res[n][between] == 0), n
    assert res.value("timer.y", 0.5) == pytest.approx(0.25)
    assert res.value("timer.y", 1.6) == pytest.approx(0.35)
    assert res.value("timer.y", 0.9) == 0


def test_terminate_simulation():
    class T(Model):
        experiment = Experiment(stop_time=5, interval=0.01)

        def build(self):
            self.ramp = sources.Ramp(duration=2)
            self.stop = logical.TerminateSimulation(condition=self.ramp.y >= 0.5,
                                                    terminationText="half way")
    res = simulate(T)
    assert res.status == "terminated" and res.message == "half way"
    assert res.time[-1] == pytest.approx(1.0, abs=1e-8)

    class Never(Model):
        experiment = Experiment(stop_time=0.5, interval=0.1)

        def build(self):
            self.stop = logical.TerminateSimulation()
    assert simulate(Never).status == "ok"


def test_routing():
    def build(m):
        sine_and_ramp(m)
        m.rep = routing.Replicator(nout=3)
        m.mux = routing.Multiplex2(n1=1, n2=2)
        m.demux = routing.DeMultiplex2(n1=2, n2=1)
        m.mux3 = routing.Multiplex3()
        m.pt = routing.RealPassThrough()
        m.multi = routing.Multiplex(n=2)
        m.demulti = routing.DeMultiplex(n=2)
        connect(m.sine.y, m.rep.u)
        connect(m.ramp.y, m.mux.u1[0])
        connect(m.rep.y[0], m.mux.u2[0])
        connect(m.rep.y[2], m.mux.u2[1])
        connect(m.mux.y, m.demux.u)
        connect(m.sine.y, m.mux3.u1[0])
        connect(m.ramp.y, m.mux3.u2[0])
        connect(m.pt.y, m.mux3.u3[0])
        connect(m.ramp.y, m.pt.u)
        connect(m.sine.y, m.multi.u[0])
        connect(m.ramp.y, m.multi.u[1])
        connect(m.multi.y, m.demulti.u)
    res = run(build)
    s, r = res["sine.y"], res["ramp.y"]
    for i in range(3):
        assert res[f"rep.y[{i + 1}]"] == pytest.approx(s)
    assert res["mux.y[1]"] == pytest.approx(r) and res["mux.y[3]"] == pytest.approx(s)
    assert res["demux.y1[1]"] == pytest.approx(r) and res["demux.y2[1]"] == pytest.approx(s)
    assert res["mux3.y[3]"] == pytest.approx(r)
    assert res["demulti.y[2]"] == pytest.approx(r)


def test_vector_size_parameters_are_checked():
    with pytest.raises(ParameterError, match=r"rep\.nout"):
        run(lambda m: setattr(m, "rep", routing.Replicator(nout=0)), stop_time=0.1)
    with pytest.raises(ParameterError, match=r"s\.nin"):
        run(lambda m: setattr(m, "s", bmath.Sum(nin=0)), stop_time=0.1)


def test_real_expression_drives_a_block():
    def build(m):
        m.e = sources.RealExpression(y=time ** 2)
        m.g = bmath.Gain(k=2)
        connect(m.e.y, m.g.u)
    res = run(build, stop_time=1)
    assert res["g.y"] == pytest.approx(2 * res.time ** 2)
