"""Blocks.Continuous against analytic solutions: lags, integrators, PID, LimPID."""
import math

import numpy as np
import pytest

from acausal import Experiment, Model, ModelError, ParameterError, connect
from acausal.library.blocks import continuous, sources
from acausal.simulate import simulate

TOL = 1e-10


def loop(source, block, stop_time=2.0, interval=0.01, inputs=("u",), **kw):
    """Simulate `source` (or a dict input name -> source) feeding `block`."""
    srcs = source if isinstance(source, dict) else {inputs[0]: source}

    class Harness(Model):
        experiment = Experiment(stop_time=stop_time, interval=interval, tolerance=TOL)

        def build(self):
            self.b = block
            for k, (inp, src) in enumerate(srcs.items()):
                setattr(self, f"src{k}", src)
                connect(getattr(self, f"src{k}").y, getattr(self.b, inp))
    return simulate(Harness, **kw)


def close(a, b, tol=1e-6):
    return np.max(np.abs(np.asarray(a) - np.asarray(b))) <= tol


# --- first order, integrators ----------------------------------------------------------------
def test_first_order_step_response():
    res = loop(sources.Step(height=2, startTime=0.5),
               continuous.FirstOrder(k=1.5, T=0.3, initType="InitialOutput", y_start=0.4))
    t = res.time
    expected = np.where(t < 0.5, 0.4 * np.exp(-t / 0.3),
                        3.0 + (0.4 * math.exp(-0.5 / 0.3) - 3.0) * np.exp(-(t - 0.5) / 0.3))
    assert close(res["b.y"], expected)


def test_first_order_steady_state_init():
    res = loop(sources.Constant(k=2), continuous.FirstOrder(k=3, T=0.1,
                                                            initType="SteadyState"))
    assert close(res["b.y"], 6.0, 1e-9)


def test_first_order_initial_state_with_msl_spelling():
    block = continuous.FirstOrder(T=0.5, initType="Modelica.Blocks.Types.Init.InitialState",
                                  y_start=1)
    res = loop(sources.Constant(k=0), block, stop_time=1)
    assert close(res["b.y"], np.exp(-res.time / 0.5))


@pytest.mark.parametrize("T", [0.0, -1.0])
def test_first_order_rejects_non_positive_time_constant(T):
    with pytest.raises(ParameterError, match=r"b\.T") as err:
        loop(sources.Constant(), continuous.FirstOrder(T=T))
    assert "FirstOrder 'b'" in str(err.value)


def test_integrator_of_a_ramp():
    res = loop(sources.Ramp(height=2, duration=1, startTime=0.25),
               continuous.Integrator(k=0.5, y_start=1))
    t = res.time
    # u = 2*(t - 0.25) on [0.25, 1.25], then 2
    area = np.where(t < 0.25, 0, np.where(t < 1.25, (t - 0.25) ** 2, 1 + 2 * (t - 1.25)))
    assert close(res["b.y"], 1 + 0.5 * area)


def test_integrator_steady_state_in_a_loop():
    """SteadyState means der(y) = 0: in a loop the integrator's input must vanish, which
    fixes the start point (r = plant output = integrator output)."""
    from acausal.library.blocks import math as bmath

    class L(Model):
        experiment = Experiment(stop_time=1, interval=0.1, tolerance=TOL)

        def build(self):
            self.r = sources.Constant(k=0.7)
            self.fb = bmath.Feedback()
            self.i = continuous.Integrator(initType="SteadyState")
            self.plant = continuous.FirstOrder(T=0.2, initType="SteadyState")
            connect(self.r.y, self.fb.u1)
            connect(self.plant.y, self.fb.u2)
            connect(self.fb.y, self.i.u)
            connect(self.i.y, self.plant.u)
    res = simulate(L)
    assert close(res["i.y"], 0.7, 1e-9) and close(res["plant.y"], 0.7, 1e-9)


def test_integrator_steady_state_with_a_given_input_is_over_determined():
    # der(y) = k*u with u = 1 and der(y) = 0: the redundant initial equation is named as
    # inconsistent at the start point
    from acausal.lang import ModelError
    with pytest.raises(ModelError, match="inconsistent") as err:
        loop(sources.Constant(k=1), continuous.Integrator(initType="SteadyState"))
    assert "b" in str(err.value)


def test_integrator_reset_to_set_input():
    class R(Model):
        experiment = Experiment(stop_time=2, interval=0.01, tolerance=TOL)

        def build(self):
            self.one = sources.Constant(k=1)
            self.setv = sources.Constant(k=-3)
            self.rst = sources.BooleanStep(startTime=1.0)
            self.i = continuous.Integrator(use_reset=True, use_set=True)
            self.j = continuous.Integrator(use_reset=True, y_start=0.5)
            connect(self.one.y, self.i.u)
            connect(self.one.y, self.j.u)
            connect(self.setv.y, self.i.set)
            connect(self.rst.y, self.i.reset)
            connect(self.rst.y, self.j.reset)
    res = simulate(R)
    assert res.value("i.y", 0.999) == pytest.approx(0.999)
    assert res.value("i.y", 1.0) == pytest.approx(-3.0)
    assert res.value("i.y", 2.0) == pytest.approx(-2.0)
    assert res.value("j.y", 2.0) == pytest.approx(1.5)     # reset to y_start = 0.5


def test_lim_integrator_stops_at_limits():
    res = loop(sources.Sine(amplitude=1, f=0.25),
               continuous.LimIntegrator(k=1, outMax=0.5, outMin=-0.2), stop_time=6)
    y = res["b.y"]
    assert y.max() == pytest.approx(0.5, abs=1e-6)
    assert y.min() == pytest.approx(-0.2, abs=1e-6)
    # integral of sin(pi/2 t) reaches 0.5 at cos(pi t/2) = 1 - 0.25*pi
    t_hit = 2 / math.pi * math.acos(1 - 0.25 * math.pi)
    assert res.value("b.y", t_hit - 0.05) < 0.5 - 1e-3
    assert res.value("b.y", t_hit + 0.01) == pytest.approx(0.5, abs=1e-6)
    # after the input turns negative at t = 2 the output leaves the upper limit at once
    assert res.value("b.y", 2.5) == pytest.approx(
        0.5 - 2 / math.pi * (1 - math.cos(math.pi / 2 * 0.5)), abs=1e-5)
    assert any(abs(t - t_hit) < 1e-6 for t, k in res.events if k == "state event")


def test_derivative_of_a_ramp():
    res = loop(sources.Ramp(height=1, duration=10), continuous.Derivative(k=2, T=0.1),
               stop_time=1)
    # u = t/10: y = k/10*(1 - exp(-t/T))
    assert close(res["b.y"], 0.2 * (1 - np.exp(-res.time / 0.1)))


def test_second_order_critically_damped_step():
    res = loop(sources.Constant(k=1), continuous.SecondOrder(k=2, w=4, D=1), stop_time=3)
    wt = 4 * res.time
    assert close(res["b.y"], 2 * (1 - (1 + wt) * np.exp(-wt)))
    assert close(res["b.yd"], 2 * 16 * res.time * np.exp(-wt))


def test_pi_block():
    res = loop(sources.Constant(k=1), continuous.PI(k=2, T=0.5, initType="InitialState",
                                                     x_start=0.25), stop_time=1)
    assert close(res["b.y"], 2 * (0.25 + res.time / 0.5 + 1))
    with pytest.raises(ParameterError, match=r"b\.T"):
        loop(sources.Constant(), continuous.PI(T=0))


def test_pid_on_a_ramp():
    k, Ti, Td, Nd = 2.0, 0.5, 0.2, 10.0
    res = loop(sources.Ramp(height=1, duration=10), continuous.PID(k=k, Ti=Ti, Td=Td, Nd=Nd),
               stop_time=1)
    t = res.time
    u = t / 10
    i_part = t ** 2 / 20 / Ti
    d_part = Td / 10 * (1 - np.exp(-t / (Td / Nd)))
    assert close(res["b.y"], k * (u + i_part + d_part))
    assert close(res["b.I.y"], i_part) and close(res["b.D.y"], d_part)


def test_pid_initial_output():
    res = loop(sources.Constant(k=0), continuous.PID(initType="InitialOutput", y_start=3),
               stop_time=0.5)
    assert close(res["b.y"], 3.0)


# --- LimPID ----------------------------------------------------------------------------------
def open_loop_limpid(u_s, u_m=0.0, stop_time=1.0, **kw):
    return loop({"u_s": sources.Constant(k=u_s), "u_m": sources.Constant(k=u_m)},
                continuous.LimPID(**kw), stop_time=stop_time)


def test_limpid_p_control_saturates():
    res = open_loop_limpid(0.3, controllerType="P", k=10, yMax=2, stop_time=0.1)
    assert close(res["b.y"], 2.0) and close(res["b.limiter.u"], 3.0)
    res = open_loop_limpid(-0.3, controllerType="P", k=10, yMax=2, yMin=-1, stop_time=0.1)
    assert close(res["b.y"], -1.0)
    res = open_loop_limpid(0.1, 0.05, controllerType="P", k=10, yMax=2, wp=0.5,
                           stop_time=0.1)
    assert close(res["b.y"], 10 * (0.5 * 0.1 - 0.05))
    assert close(res["b.controlError"], 0.05)


def test_limpid_anti_windup_converges_to_the_limit():
    """Open loop with a constant error e and the output limited at yMax: the anti-windup
    feedback gives der(I) = (e + (yMax - k*(e + I))/(k*Ni))/Ti, so I tends exponentially
    (time constant Ti*Ni) to I* = yMax/k - e + Ni*e instead of winding up."""
    k, Ti, Ni, e, yMax = 2.0, 0.5, 0.4, 1.0, 1.0
    res = open_loop_limpid(e, controllerType="PI", k=k, Ti=Ti, Ni=Ni, yMax=yMax,
                           stop_time=2.0)
    t = res.time
    I_star = yMax / k - e + Ni * e
    assert close(res["b.I.y"], I_star * (1 - np.exp(-t / (Ti * Ni))), 1e-6)
    assert close(res["b.y"], yMax)
    # without the anti-windup (huge Ni) the integral winds up linearly
    res2 = open_loop_limpid(e, controllerType="PI", k=k, Ti=Ti, Ni=1e9, yMax=yMax,
                            stop_time=2.0)
    assert res2.value("b.I.y", 2.0) == pytest.approx(e * 2.0 / Ti, rel=1e-6)


def test_limpid_closed_loop_recovers_faster_with_anti_windup():
    """A PI loop around a first order lag, saturated by a large set-point step: with
    anti-windup the overshoot is smaller than with a practically disabled one."""
    def run(Ni):
        class Loop(Model):
            experiment = Experiment(stop_time=10, interval=0.01, tolerance=1e-8)

            def build(self):
                self.sp = sources.Step(height=1, startTime=0.5)
                self.pid = continuous.LimPID(controllerType="PI", k=5, Ti=0.5, yMax=1.2,
                                             Ni=Ni)
                self.plant = continuous.FirstOrder(T=1)
                connect(self.sp.y, self.pid.u_s)
                connect(self.plant.y, self.pid.u_m)
                connect(self.pid.y, self.plant.u)
        return simulate(Loop)
    good, wound = run(0.9), run(1e6)
    assert good["pid.y"].max() == pytest.approx(1.2, abs=1e-9)
    over_good = good["plant.y"].max() - 1
    over_wound = wound["plant.y"].max() - 1
    assert over_good < 0.5 * over_wound
    assert good.value("plant.y", 10) == pytest.approx(1.0, abs=1e-3)


def test_limpid_pd_and_feed_forward():
    class FF(Model):
        experiment = Experiment(stop_time=1, interval=0.01, tolerance=TOL)

        def build(self):
            self.us = sources.Ramp(height=1, duration=10)
            self.um = sources.Constant(k=0)
            self.ff = sources.Constant(k=0.5)
            self.pid = continuous.LimPID(controllerType="PD", k=2, Td=0.1, Nd=10, wd=1,
                                         yMax=100, withFeedForward=True, kFF=3,
                                         initType="InitialState")
            connect(self.us.y, self.pid.u_s)
            connect(self.um.y, self.pid.u_m)
            connect(self.ff.y, self.pid.u_ff)
    res = simulate(FF)
    t = res.time
    d_part = 0.1 / 10 * (1 - np.exp(-t / 0.01))
    assert close(res["pid.y"], 2 * (t / 10 + d_part) + 3 * 0.5)
    assert "pid.I.y" not in res.names and "pid.Izero.y" in res.names


def test_limpid_initial_output():
    res = open_loop_limpid(0.0, controllerType="PID", initType="InitialOutput", y_start=0.3,
                           stop_time=0.2)
    assert res.value("b.y", 0.0) == pytest.approx(0.3)
    assert res.value("b.gainPID.y", 0.0) == pytest.approx(0.3)


def test_limpid_sub_block_modifier():
    res = open_loop_limpid(0.2, controllerType="PI", limiter={"u": {"nominal": 2.0}},
                           stop_time=0.1)
    assert res.value("b.limiter.u", 0.0) == pytest.approx(0.2)


@pytest.mark.parametrize("kw, name, text", [
    (dict(controllerType="PI", Ti=0), "b.Ti", "integral part"),
    (dict(controllerType="PID", Ti=-1), "b.Ti", "integral part"),
    (dict(controllerType="PD", Td=-0.1), "b.Td", ">= 0"),
    (dict(Nd=-1), "b.Nd", ">="),
    (dict(Ni=-0.5), "b.Ni", ">="),
    (dict(k=-1), "b.k", ">="),
    (dict(controllerType="PI", k=0), "b.k", "anti-windup"),
    (dict(yMax=1, yMin=2), "b.yMax", "yMin"),
    (dict(initType="InitialOutput", y_start=5, yMax=1), "b.y_start", "outside"),
])
def test_limpid_invalid_parameters(kw, name, text):
    with pytest.raises(ParameterError, match=text) as err:
        open_loop_limpid(0.0, stop_time=0.1, **kw)
    assert name in str(err.value) and "LimPID 'b'" in str(err.value)


def test_limpid_without_i_part_accepts_any_ti():
    res = open_loop_limpid(0.1, controllerType="P", Ti=0, stop_time=0.1)
    assert close(res["b.y"], 0.1)


def test_limpid_rejects_unknown_controller_type():
    with pytest.raises(ParameterError, match="controllerType"):
        open_loop_limpid(0.0, controllerType="PIDD", stop_time=0.1)
    res = open_loop_limpid(0.1, controllerType="Modelica.Blocks.Types.SimpleController.P",
                           stop_time=0.1)
    assert close(res["b.y"], 0.1)


def test_limpid_parameter_change_without_recompiling():
    from acausal.compiler.pipeline import compile_model

    class O(Model):
        experiment = Experiment(stop_time=0.1, interval=0.01)

        def build(self):
            self.us = sources.Constant(k=0.3)
            self.um = sources.Constant(k=0)
            self.pid = continuous.LimPID(controllerType="P", k=2, yMax=10)
            connect(self.us.y, self.pid.u_s)
            connect(self.um.y, self.pid.u_m)
    compiled = compile_model(O)
    assert close(simulate(compiled)["pid.y"], 0.6)
    # yMin follows yMax (bound to -yMax) when yMax changes
    res = simulate(compiled, parameters={"pid.yMax": 0.5, "pid.k": 4})
    assert close(res["pid.y"], 0.5)
    assert res.parameters["pid.yMin"] == -0.5


# --- transfer functions, state space, Der ----------------------------------------------------
def test_transfer_function_equals_first_order():
    res = loop(sources.Step(startTime=0.1), continuous.TransferFunction(b=[2], a=[0.5, 1]),
               stop_time=2)
    t = res.time
    assert close(res["b.y"], np.where(t < 0.1, 0, 2 * (1 - np.exp(-(t - 0.1) / 0.5))))


def test_transfer_function_second_order_with_zero_and_steady_state():
    # (s + 2)/(s^2 + 3 s + 2) = 1/(s + 1): from steady state at u = 1, y = 1 for ever
    res = loop(sources.Constant(k=1), continuous.TransferFunction(b=[1, 2], a=[1, 3, 2],
                                                                  initType="SteadyState"))
    assert close(res["b.y"], 1.0, 1e-9)
    # from rest, a unit step: y = 1 - exp(-t)
    res = loop(sources.Constant(k=1), continuous.TransferFunction(b=[1, 2], a=[1, 3, 2]))
    assert close(res["b.y"], 1 - np.exp(-res.time))


def test_transfer_function_static_gain_and_improper():
    res = loop(sources.Constant(k=2), continuous.TransferFunction(b=[3], a=[1.5]))
    assert close(res["b.y"], 4.0)
    with pytest.raises(ParameterError, match="not proper"):
        loop(sources.Constant(), continuous.TransferFunction(b=[1, 2], a=[1]))


def test_state_space():
    block = continuous.StateSpace(A=[[-1, 0], [0, -2]], B=[[1], [1]], C=[[1, 1]],
                                  initType="InitialState", x_start=[1, 0])
    res = _state_space_run(block)
    t = res.time
    x1 = 1.0 + 0 * t                      # der(x1) = -x1 + 1 from 1
    x2 = 0.5 * (1 - np.exp(-2 * t))
    assert close(res["b.x[1]"], x1) and close(res["b.x[2]"], x2)
    assert close(res["b.y[1]"], x1 + x2)


def _state_space_run(block):
    class SS(Model):
        experiment = Experiment(stop_time=2, interval=0.01, tolerance=TOL)

        def build(self):
            self.one = sources.Constant(k=1)
            self.b = block
            connect(self.one.y, self.b.u[0])
    return simulate(SS)


def test_state_space_initial_output():
    block = continuous.StateSpace(A=[[-1, 0], [0, -2]], B=[[1], [1]], C=[[1, 1]],
                                  initType="InitialOutput", y_start=[1.5])
    res = _state_space_run(block)
    # steady state of x for u = 1 is [1, 0.5], whose output C*x = 1.5 = y_start
    assert res.value("b.x[1]", 0) == pytest.approx(1.0)
    assert res.value("b.x[2]", 0) == pytest.approx(0.5)
    assert close(res["b.y[1]"], 1.5)


def test_der_block():
    res = loop(sources.Sine(f=0.5, amplitude=2), continuous.Der(), stop_time=2)
    assert close(res["b.y"], 2 * math.pi * np.cos(math.pi * res.time), 1e-9)


def test_unknown_init_type():
    with pytest.raises(ParameterError, match="initType"):
        loop(sources.Constant(), continuous.FirstOrder(initType="Steady"))
    with pytest.raises(ModelError, match="y_strat"):
        loop(sources.Constant(), continuous.FirstOrder(y_strat=1))


def test_no_init_starts_from_the_start_values():
    """NoInit: no initial equation; the state takes its start value y(start=y_start) (and
    a start modifier on y wins over y_start)."""
    class N(Model):
        experiment = Experiment(stop_time=1, interval=0.01, tolerance=TOL)

        def build(self):
            self.c = sources.Constant(k=1)
            self.a = continuous.FirstOrder(T=0.5, initType="NoInit", y_start=2)
            self.b = continuous.FirstOrder(T=0.5, y_start=2, y={"start": 3})
            connect(self.c.y, self.a.u)
            connect(self.c.y, self.b.u)
    res = simulate(N)
    assert close(res["a.y"], 1 + np.exp(-res.time / 0.5))
    assert close(res["b.y"], 1 + 2 * np.exp(-res.time / 0.5))
