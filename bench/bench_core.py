"""Core benchmark: compile time and simulation time against hand-written CasADi ODEs.

For each model: compile time (all compiler stages), then simulation time of 10 s with 5000
output points at rtol 1e-6, and the ratio to a hand-written CasADi ODE of the same system
integrated by the same SUNDIALS solver on the same grid, in the same process (best of 5).
The ratio is printed twice: with every variable as a result column (the default of
simulate()) and with the states only (what the hand-written run returns; the goal is judged
on this one). Goals (issue 2): ratio <= 2 and compile < 0.5 s. Run: python bench/bench_core.py
"""
from __future__ import annotations

import math
import re
import sys
import time

import casadi as ca
import numpy as np

from common import best_of, load_msl

from acausal import Experiment, Model, Parameter, Variable, der
from acausal.compiler.pipeline import compile_model
from acausal.simulate import options_for
from acausal.solver.simulate import Simulator, parameter_vector

T_END, N_OUT, RTOL = 10.0, 5000, 1e-6
G = 9.81


class DoublePendulumMinimal(Model):
    """Damped double pendulum (point masses) in joint angles, as one component."""
    experiment = Experiment(stop_time=T_END)
    m1 = Parameter(1.0)
    m2 = Parameter(1.0)
    l1 = Parameter(0.5)
    l2 = Parameter(0.5)
    d = Parameter(0.1)
    q1 = Variable(start=0.5, fixed=True)
    q2 = Variable(start=0.0, fixed=True)
    w1 = Variable(start=0.0, fixed=True)
    w2 = Variable(start=0.0, fixed=True)

    def equations(self):
        m1, m2, l1, l2 = self.m1, self.m2, self.l1, self.l2
        q1, q2, w1, w2 = self.q1, self.q2, self.w1, self.w2
        a1, a2 = der(w1), der(w2)
        c, s = ca.cos(q1 - q2), ca.sin(q1 - q2)
        return [der(q1) == w1, der(q2) == w2,
                (m1 + m2) * l1 * a1 + m2 * l2 * c * a2 ==
                -m2 * l2 * s * w2 ** 2 - (m1 + m2) * G * ca.sin(q1) - self.d * w1 / l1,
                l1 * c * a1 + l2 * a2 == l1 * s * w1 ** 2 - G * ca.sin(q2)]


class CartesianPendulum(Model):
    """Pendulum in x, y and the rod force lam: index 3."""
    experiment = Experiment(stop_time=T_END)
    L = Parameter(1.0)
    m = Parameter(1.0)
    x = Variable(start=0.6, fixed=True)
    y = Variable(start=-0.8)
    vx = Variable(start=0.0, fixed=True)
    vy = Variable(start=0.0)
    lam = Variable(start=0.0)

    def equations(self):
        return [der(self.x) == self.vx, der(self.y) == self.vy,
                self.m * der(self.vx) == -self.x * self.lam,
                self.m * der(self.vy) == -self.y * self.lam - self.m * G,
                self.x ** 2 + self.y ** 2 == self.L ** 2]


def hand_first():
    x = ca.SX.sym("x", 4)   # phi2, w2, phi3, w3
    t = ca.SX.sym("t")
    J1, ratio, J2, J3, c, d = 0.1, 10.0, 2.0, 2.0, 1e4, 10.0
    tau = 10 * ca.sin(2 * math.pi * 5 * t)
    a2 = (ratio * tau - c * (x[0] - x[2]) - d * x[1]) / (J1 * ratio ** 2 + J2)
    a3 = c * (x[0] - x[2]) / J3
    return {"x": x, "t": t, "ode": ca.vertcat(x[1], a2, x[3], a3)}, np.zeros(4)


def hand_double_pendulum():
    x = ca.SX.sym("x", 4)
    q1, q2, w1, w2 = x[0], x[1], x[2], x[3]
    m1 = m2 = 1.0
    l1 = l2 = 0.5
    dmp = 0.1
    c, s = ca.cos(q1 - q2), ca.sin(q1 - q2)
    M = ca.vertcat(ca.horzcat((m1 + m2) * l1, m2 * l2 * c), ca.horzcat(l1 * c, l2))
    rhs = ca.vertcat(-m2 * l2 * s * w2 ** 2 - (m1 + m2) * G * ca.sin(q1) - dmp * w1 / l1,
                     l1 * s * w1 ** 2 - G * ca.sin(q2))
    a = ca.solve(M, rhs)
    return {"x": x, "ode": ca.vertcat(w1, w2, a)}, np.array([0.5, 0.0, 0.0, 0.0])


def hand_pendulum():
    x = ca.SX.sym("x", 2)
    return {"x": x, "ode": ca.vertcat(x[1], -G * ca.sin(x[0]))}, \
        np.array([math.atan2(0.6, 0.8), 0.0])


def bench(name, model, hand):
    t0 = time.perf_counter()
    compiled = compile_model(model)
    t_compile = time.perf_counter() - t0
    t0 = time.perf_counter()
    sim = Simulator(compiled)
    t_functions = time.perf_counter() - t0
    opts = options_for(compiled, stop_time=T_END, interval=T_END / N_OUT, tolerance=RTOL)
    p = parameter_vector(compiled)
    t_sim, _ = best_of(lambda: sim.run(opts, p))
    # like for like: the hand-written run returns its states only
    states = "^(" + "|".join(re.escape(n) for n in compiled.emitted.x_names) + ")$"
    t_states, _ = best_of(lambda: sim.run(opts, p, variable_filter=states))
    dae, x0 = hand
    grid = list(np.linspace(0, T_END, N_OUT + 1)[1:])

    def run_hand():
        F = ca.integrator("F", "cvodes", dae, 0.0, grid,
                          {"reltol": RTOL, "abstol": RTOL * 1e-2})
        F(x0=x0)
    t_hand, _ = best_of(run_hand)
    print(f"{name:24s} compile {t_compile * 1e3:7.1f} ms  (+ functions {t_functions * 1e3:5.1f} ms)"
          f"  simulate {t_sim * 1e3:7.1f} ms (states only {t_states * 1e3:6.1f} ms)  "
          f"hand-written {t_hand * 1e3:6.1f} ms  ratio {t_sim / t_hand:5.2f} "
          f"(states only {t_states / t_hand:5.2f})  [{opts.solver}, "
          f"{len(compiled.emitted.x)} states]")
    return t_compile, t_states / t_hand


def main():
    print(f"simulation of {T_END:g} s, {N_OUT} output points, rtol {RTOL:g}; best of 5")
    rows = [bench("MSL First", load_msl("First"), hand_first()),
            bench("DoublePendulumMinimal", DoublePendulumMinimal, hand_double_pendulum()),
            bench("CartesianPendulum idx3", CartesianPendulum, hand_pendulum())]
    ok = all(c < 0.5 and r <= 2 for c, r in rows)
    print("goals (compile < 0.5 s, ratio <= 2 with the states as result, like the "
          "hand-written run):", "met" if ok else "not met")
    return 0


if __name__ == "__main__":
    sys.exit(main())
