"""Small models for the FMU tests, written with acausal.lang only.

Each exercises one part of the runtime: state events with reinit, a nonlinear algebraic loop
(iteration variables z solved by Newton in the FMU), top-level inputs and outputs, terminate,
a discrete variable with pre() (hysteresis), parameters that bind others and start values.
"""
from __future__ import annotations

import casadi as ca

from acausal import (Boolean, Component, Experiment, Model, Parameter, ParameterError, RealInput,
                     RealOutput, Variable,
                     der, if_else, logical_and, logical_not, logical_or, pre, reinit,
                     terminate, time, when)


class BouncingBall(Model):
    """A ball bouncing on the floor: state events (h < 0) with reinit of v."""
    experiment = Experiment(stop_time=2.5, interval=0.005, tolerance=1e-8)
    g = Parameter(9.81, unit="m/s2", description="gravity")
    e = Parameter(0.8, min=0, max=1, description="coefficient of restitution")
    h = Variable(start=1.0, fixed=True, unit="m", description="height")
    v = Variable(start=0.0, fixed=True, unit="m/s", description="velocity")

    def equations(self):
        return [der(self.h) == self.v,
                der(self.v) == -self.g,
                when(self.h < 0, reinit(self.v, -self.e * pre(self.v)))]


class DiodeRC(Model):
    """Sine source, series resistor and diode charging a capacitor with a load resistor.

    The diode current is implicit (i = Is (exp(vd/Vt) - 1), vd = Vs - v - R i): a nonlinear
    algebraic loop, so the FMU solves an iteration variable by Newton's method."""
    experiment = Experiment(stop_time=2.0, interval=0.002, tolerance=1e-7)
    R = Parameter(2.0, unit="Ohm", min=0, nonzero=True)
    C = Parameter(0.2, unit="F", min=0, nonzero=True)
    Rl = Parameter(5.0, unit="Ohm", min=0, nonzero=True)
    Is = Parameter(1e-3, unit="A")
    Vt = Parameter(0.1, unit="V", nonzero=True)
    A = Parameter(2.0, unit="V", description="amplitude of the source")
    v = Variable(start=0.0, fixed=True, unit="V")
    i = Variable(start=0.1, unit="A")
    vd = Variable(unit="V")
    vs = Variable(unit="V")

    def equations(self):
        return [self.vs == self.A * ca.sin(3 * time),
                self.vd == self.vs - self.v - self.R * self.i,
                self.i == self.Is * (ca.exp(self.vd / self.Vt) - 1),
                self.C * der(self.v) == self.i - self.v / self.Rl]


class InputLag(Model):
    """First-order lag of a top-level input, gain switched by a relation of the input."""
    experiment = Experiment(stop_time=1.5, interval=0.005, tolerance=1e-7)
    T = Parameter(0.2, unit="s", min=0, nonzero=True)
    k = Parameter(2.0)
    u = RealInput(start=0.0, unit="V", description="input signal")
    y = RealOutput(unit="V", description="output signal")
    x = Variable(start=0.0, fixed=True, unit="V")

    def equations(self):
        return [self.T * der(self.x) == if_else(self.u > 0.75, self.k, 1.0) * self.u - self.x,
                self.y == 2 * self.x]


def input_signal_points():
    """The step input of the InputLag tests: (times, values), repeated times are jumps."""
    return ([0.0, 0.3, 0.3, 0.7, 0.7, 1.1, 1.1, 1.5],
            [0.0, 0.0, 1.0, 1.0, 0.5, 0.5, -0.25, -0.25])


class InputLagOfTime(Model):
    """InputLag with its input written as the same step function of time (in-process)."""
    experiment = InputLag.experiment
    T = Parameter(0.2, unit="s", min=0, nonzero=True)
    k = Parameter(2.0)
    y = RealOutput(unit="V")
    x = Variable(start=0.0, fixed=True, unit="V")
    u = Variable(unit="V")

    def equations(self):
        step = (if_else(time >= 0.3, 1.0, 0.0) + if_else(time >= 0.7, -0.5, 0.0) +
                if_else(time >= 1.1, -0.75, 0.0))
        return [self.u == step,
                self.T * der(self.x) == if_else(self.u > 0.75, self.k, 1.0) * self.u - self.x,
                self.y == 2 * self.x]


class Terminating(Model):
    """x grows linearly; terminate() when x exceeds x_end."""
    experiment = Experiment(stop_time=2.0, interval=0.01, tolerance=1e-8)
    rate = Parameter(1.0)
    x_end = Parameter(0.555)
    x = Variable(start=0.0, fixed=True)

    def equations(self):
        return [der(self.x) == self.rate,
                when(self.x > self.x_end, terminate("x reached x_end"))]


class Hysteresis(Model):
    """A relay with hysteresis (a discrete Boolean with pre) drives an integrator."""
    experiment = Experiment(stop_time=3.0, interval=0.003, tolerance=1e-8)
    uHigh = Parameter(0.5)
    uLow = Parameter(-0.5)
    on = Boolean(start=False)
    x = Variable(start=0.0, fixed=True)
    s = Variable()

    def equations(self):
        return [self.s == ca.sin(2 * ca.pi * time),
                self.on == logical_or(logical_and(logical_not(pre(self.on)), self.s > self.uHigh),
                                      logical_and(pre(self.on), self.s >= self.uLow)),
                der(self.x) == if_else(self.on, 1.0, -1.0)]


class MassSpringDamper(Component):
    """m der(v) = -c s - d v, der(s) = v."""
    m = Parameter(1.0, unit="kg", min=0, nonzero=True)
    c = Parameter(1.0, unit="N/m", min=0)
    d = Parameter(0.0, unit="N.s/m", min=0)
    s = Variable(unit="m")
    v = Variable(unit="m/s")

    def equations(self):
        return [der(self.s) == self.v,
                self.m * der(self.v) == -self.c * self.s - self.d * self.v]


class BoundParameters(Model):
    """Parameters bound to others (d = 2 zeta sqrt(c m)), an initial equation with a
    parameter (s = s0), bounded parameters (zeta in [0, 2])."""
    experiment = Experiment(stop_time=3.0, interval=0.003, tolerance=1e-8)
    m = Parameter(1.0, unit="kg", min=0, nonzero=True)
    c = Parameter(40.0, unit="N/m", min=0)
    zeta = Parameter(0.1, min=0, max=2)
    s0 = Parameter(0.2, unit="m", description="initial position")

    def build(self):
        self.osc = MassSpringDamper(m=self.m, c=self.c, d=2 * self.zeta * ca.sqrt(self.c * self.m),
                                    v={"start": 0.0, "fixed": True})

    def initial_equations(self):
        return [self.osc.s == self.s0]


class Drop(Component):
    """y = V * tanh(u / I): a drop V > 0 needs I > 0 (validate), V = 0 is no drop."""
    V = Parameter(0.0)
    I = Parameter(0.0)
    u = Variable()
    y = Variable()

    def validate(self, value):
        if value("V") > 0 and not value("I") > 0:
            raise ParameterError(self, "I", "must be > 0 when V > 0")
        if value("V") < 0:
            raise ParameterError(self, "V", "must be >= 0")

    def equations(self):
        return [self.y == self.V * ca.tanh(self.u / ca.fmax(self.I, 1e-12))]


class CheckedDrop(Model):
    """A check with branches (Drop.validate): the FMU accepts values that take another
    branch without an error and rejects those that end in one."""
    experiment = Experiment(stop_time=1.0, interval=0.01)

    def build(self):
        self.drop = Drop()

    def equations(self):
        return [self.drop.u == ca.sin(2 * ca.pi * time)]


MODELS = {m.__name__: m for m in (BouncingBall, DiodeRC, InputLag, InputLagOfTime, Terminating,
                                   Hysteresis, BoundParameters, CheckedDrop)}
