"""Models shared by several core tests (and by the determinism subprocesses).

Every model is written with acausal.lang and the helper components of ``components.py``;
each has a closed-form or independent reference in the tests that use it.
"""
from __future__ import annotations

import casadi as ca
import numpy as np

from acausal import (Experiment, Model, Parameter, Variable, connect, der, pre, reinit,
                     when)

from .components import Capacitor, ConstantVoltage, Ground, Resistor

# --- RC circuit: v_C(t) = V (1 - exp(-t / (R C))) ------------------------------------------
RC_V, RC_R, RC_C = 2.0, 1.5, 0.5


class RCCircuit(Model):
    experiment = Experiment(stop_time=5.0, interval=0.01, tolerance=1e-6)

    def build(self):
        self.src = ConstantVoltage(V=RC_V)
        self.r = Resistor(R=RC_R)
        self.c = Capacitor(C=RC_C, v={"start": 0.0, "fixed": True})
        self.g = Ground()
        connect(self.src.p, self.r.p)
        connect(self.r.n, self.c.p)
        connect(self.c.n, self.src.n)
        connect(self.src.n, self.g.p)


def rc_reference(t, V=RC_V, R=RC_R, C=RC_C, v0=0.0):
    return V + (v0 - V) * np.exp(-np.asarray(t) / (R * C))


# --- two capacitors directly in parallel (a capacitor loop: index 2) ----------------------
CL_C1, CL_C2 = 0.2, 0.3


class CapacitorLoop(Model):
    experiment = Experiment(stop_time=5.0, interval=0.01, tolerance=1e-6)

    def build(self):
        self.src = ConstantVoltage(V=RC_V)
        self.r = Resistor(R=RC_R)
        self.c1 = Capacitor(C=CL_C1, v={"start": 0.0, "fixed": True})
        self.c2 = Capacitor(C=CL_C2)
        self.g = Ground()
        connect(self.src.p, self.r.p)
        connect(self.r.n, self.c1.p)
        connect(self.r.n, self.c2.p)
        connect(self.c1.n, self.src.n)
        connect(self.c2.n, self.src.n)
        connect(self.src.n, self.g.p)


# --- Cartesian pendulum (index 3) and the same pendulum in minimal coordinates -------------
PEND_M, PEND_L, PEND_G, PEND_TH0 = 0.7, 1.3, 9.81, 0.6


class CartesianPendulum(Model):
    experiment = Experiment(stop_time=10.0, interval=0.01, tolerance=1e-8)
    m = Parameter(PEND_M)
    L = Parameter(PEND_L)
    g = Parameter(PEND_G)
    x = Variable(start=PEND_L * np.sin(PEND_TH0), fixed=True)
    y = Variable(start=-PEND_L * np.cos(PEND_TH0))
    vx = Variable(start=0.0, fixed=True)
    vy = Variable(start=0.0)
    lam = Variable()

    def equations(self):
        return [der(self.x) == self.vx,
                der(self.y) == self.vy,
                self.m * der(self.vx) == -self.x * self.lam,
                self.m * der(self.vy) == -self.y * self.lam - self.m * self.g,
                self.x ** 2 + self.y ** 2 == self.L ** 2]


class MinimalPendulum(Model):
    experiment = Experiment(stop_time=10.0, interval=0.01, tolerance=1e-10)
    L = Parameter(PEND_L)
    g = Parameter(PEND_G)
    theta = Variable(start=PEND_TH0, fixed=True)
    omega = Variable(start=0.0, fixed=True)

    def equations(self):
        return [der(self.theta) == self.omega,
                der(self.omega) == -self.g / self.L * ca.sin(self.theta)]


# --- bouncing ball -------------------------------------------------------------------------
BALL_H0, BALL_G, BALL_E = 1.0, 9.81, 0.8


class BouncingBall(Model):
    experiment = Experiment(stop_time=2.5, interval=0.01, tolerance=1e-10)
    g = Parameter(BALL_G)
    e = Parameter(BALL_E, min=0, max=1)
    h = Variable(start=BALL_H0, fixed=True)
    v = Variable(start=0.0, fixed=True)

    def equations(self):
        return [der(self.h) == self.v,
                der(self.v) == -self.g,
                when(self.h < 0, reinit(self.v, -self.e * pre(self.v)))]


def ball_impacts(stop_time, h0=BALL_H0, g=BALL_G, e=BALL_E, max_count=50):
    """Analytic impact times: t1 = sqrt(2 h0 / g), then each flight time multiplied by e
    (at most max_count of them: they accumulate at t1 (1 + e) / (1 - e))."""
    t1 = np.sqrt(2 * h0 / g)
    out, flight = [t1], 2 * t1 * e
    while out[-1] + flight < stop_time and len(out) < max_count:
        out.append(out[-1] + flight)
        flight *= e
    return np.array(out)


MODELS = {m.__name__: m for m in (RCCircuit, CapacitorLoop, CartesianPendulum,
                                   MinimalPendulum, BouncingBall)}


# --- finite-time blow-up -------------------------------------------------------------------
class BlowUp(Model):
    """x' = x^2, x(0) = 1: x = 1/(1 - t) blows up at t = 1."""
    experiment = Experiment(stop_time=1.5, interval=0.01)
    x = Variable(start=1.0, fixed=True)

    def equations(self):
        return [der(self.x) == self.x ** 2]
