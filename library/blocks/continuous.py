"""Modelica.Blocks.Continuous: linear and limited continuous-time blocks, PID controllers.

initType (Types.Init) selects the initial equations, as in MSL:
NoInit (start values are only guesses), SteadyState (der(states) = 0), InitialState
(states = their *_start parameters), InitialOutput (output = y_start; remaining states in
steady state where MSL does so). MSL's defaults are kept: Integrator, LimIntegrator, PID and
LimPID start with InitialState, the other blocks with NoInit.
"""
from __future__ import annotations

import casadi as ca
import numpy as np

from acausal import (Assert, BooleanInput, Parameter, ParameterError, RealInput, Variable,
                     connect, der, if_else, initial, logical_and, logical_not, logical_or,
                     noEvent, reinit, when)
from .interfaces import MIMO, SISO, SVcontrol, set_default_start, sub_modifiers
from .math import Add, Add3, Gain
from .nonlinear import Limiter
from .sources import Constant
from .types import Init, LimiterHomotopy, SimpleController, enum_parameter, normalise_enums

EPS = float(np.finfo(float).eps)      # Modelica.Constants.eps
SMALL = 1e-60                         # Modelica.Constants.small


def _init_equations(block, states, initial_output=None):
    """The initial equations that block.initType (Types.Init) selects for the block's states
    [(x, x_start), ...]: SteadyState der(x) = 0, InitialState x = x_start, InitialOutput the
    equations initial_output() (None: the same as InitialState), NoInit none."""
    t = block.initType
    if t == "SteadyState":
        return [der(x) == 0 for x, _ in states]
    if t == "InitialOutput" and initial_output is not None:
        return initial_output()
    if t in ("InitialState", "InitialOutput"):
        return [x == x_start for x, x_start in states]
    return []


def _positive(component, value, name, why=""):
    v = value(name)
    if not v > 0:
        raise ParameterError(component, name, "must be > 0" + why, v)


class Integrator(SISO):
    """Integrator: der(y) = k*u (k [1]), with an optional reset.

    initType: InitialState (default) and InitialOutput give y = y_start at the start,
    SteadyState der(y) = 0, NoInit uses y_start as a guess. With use_reset a Boolean input
    ``reset`` reinitialises y, at its rising edge, to the input ``set`` (use_set) or to
    y_start.
    """

    k = Parameter(1.0, unit="1", description="Integrator gain")
    use_reset = Parameter(False, description="= true, if reset port enabled")
    use_set = Parameter(False, description="= true, if set port enabled and used as "
                                           "reinitialization value when reset")
    initType = enum_parameter(Init, "InitialState", "Type of initialization")
    y_start = Parameter(0.0, description="Initial or guess value of output (= state)")

    def build(self):
        normalise_enums(self, "initType")
        set_default_start(self, "y", self.y_start)
        if self.use_reset:
            self.reset = BooleanInput(description="Optional connector of reset signal")
            if self.use_set:
                self.set = RealInput(description="Optional connector of set signal")

    def _reset_value(self):
        return self.set if self.use_reset and self.use_set else self.y_start

    def initial_equations(self):
        return _init_equations(self, [(self.y, self.y_start)])

    def equations(self):
        eqs = [der(self.y) == self.k * self.u]
        if self.use_reset:
            eqs.append(when(self.reset, reinit(self.y, self._reset_value())))
        return eqs


class LimIntegrator(Integrator):
    """Integrator with limited output: der(y) = k*u, except der(y) = 0 while y < outMin and
    k*u < 0 or y > outMax and k*u > 0 (outMin defaults to -outMax).

    The conditions generate state events unless strict (then noEvent). limitsAtInit=false
    ignores the limits during initialisation (and asserts afterwards that y is within them,
    with a tolerance of 0.1 % of the range). A reset clips the new value to the limits.
    """

    outMax = Parameter(1.0, description="Upper limit of output")
    limitsAtInit = Parameter(True, description="= false, if limits are ignored during "
                                               "initialization (i.e., der(y)=k*u)")
    strict = Parameter(False, description="= true, if strict limits with noEvent(..)")

    def build(self):
        self.outMin = Parameter(-self.outMax, description="Lower limit of output")
        super().build()

    def validate(self, value):
        if value("outMax") < value("outMin"):
            raise ParameterError(self, "outMax", f"must be >= outMin = {value('outMin'):g}",
                                 value("outMax"))

    def _reset_value(self):
        s = super()._reset_value()
        return if_else(noEvent(s < self.outMin), self.outMin,
                       if_else(noEvent(s > self.outMax), self.outMax, s))

    def equations(self):
        y, ku = self.y, self.k * self.u
        c1, c2, c3, c4 = y < self.outMin, ku < 0, y > self.outMax, ku > 0
        if self.strict:
            c1, c2, c3, c4 = (noEvent(c) for c in (c1, c2, c3, c4))
        limited = if_else(logical_or(logical_and(c1, c2), logical_and(c3, c4)), 0, ku)
        eqs = []
        if not self.limitsAtInit:
            tol = 0.001 * ca.fabs(self.outMax - self.outMin)
            inside = logical_and(noEvent(y >= self.outMin - tol), noEvent(y <= self.outMax + tol))
            eqs.append(Assert(logical_or(logical_not(initial()), inside),
                              "LimIntegrator: the limits were ignored during initialisation, "
                              "and the output y is not within them"))
            limited = if_else(initial(), ku, limited)
        eqs.append(der(y) == limited)
        if self.use_reset:
            eqs.append(when(self.reset, reinit(self.y, self._reset_value())))
        return eqs


class Derivative(SISO):
    """Approximated derivative: the transfer function k*s/(T*s + 1), T [s] > 0.

    der(x) = (u - x)/T, y = (k/T)*(u - x); if |k| < eps the block outputs 0.
    initType: NoInit (default), SteadyState der(x) = 0, InitialState x = x_start,
    InitialOutput y = y_start.
    """

    k = Parameter(1.0, unit="1", description="Gains")
    T = Parameter(0.01, unit="s", min=SMALL, description="Time constants (T>0 required)")
    initType = enum_parameter(Init, "NoInit", "Type of initialization")
    x_start = Parameter(0.0, description="Initial or guess value of state")
    y_start = Parameter(0.0, description="Initial value of output (= state)")
    x = Variable(description="State of block")

    def build(self):
        normalise_enums(self, "initType")
        set_default_start(self, "x", self.x_start)

    def _zero_gain(self):
        return noEvent(ca.fabs(self.k) < EPS)

    def initial_equations(self):
        return _init_equations(self, [(self.x, self.x_start)], lambda: [
            if_else(self._zero_gain(), self.x - self.u, self.y - self.y_start) == 0])

    def equations(self):
        zg = self._zero_gain()
        return [der(self.x) == if_else(zg, 0, (self.u - self.x) / self.T),
                self.y == if_else(zg, 0, (self.k / self.T) * (self.u - self.x))]


class FirstOrder(SISO):
    """First order lag k/(T*s + 1): der(y) = (k*u - y)/T, T [s] > 0.

    initType: NoInit (default, y_start is a guess), SteadyState der(y) = 0,
    InitialState/InitialOutput y = y_start.
    """

    k = Parameter(1.0, unit="1", description="Gain")
    T = Parameter(1.0, unit="s", description="Time Constant")
    initType = enum_parameter(Init, "NoInit", "Type of initialization")
    y_start = Parameter(0.0, description="Initial or guess value of output (= state)")

    def build(self):
        normalise_enums(self, "initType")
        set_default_start(self, "y", self.y_start)

    def validate(self, value):
        _positive(self, value, "T", " (the time constant divides der(y) = (k*u - y)/T)")

    def initial_equations(self):
        return _init_equations(self, [(self.y, self.y_start)])

    def equations(self):
        return [der(self.y) == (self.k * self.u - self.y) / self.T]


class SecondOrder(SISO):
    """Second order k*w^2/(s^2 + 2*D*w*s + w^2): der(y) = yd,
    der(yd) = w*(w*(k*u - y) - 2*D*yd) (w [rad/s], D damping).

    initType: NoInit (default), SteadyState der(y) = der(yd) = 0, InitialState/InitialOutput
    y = y_start, yd = yd_start.
    """

    k = Parameter(1.0, unit="1", description="Gain")
    w = Parameter(1.0, description="Angular frequency")
    D = Parameter(1.0, description="Damping")
    initType = enum_parameter(Init, "NoInit", "Type of initialization")
    y_start = Parameter(0.0, description="Initial or guess value of output (= state)")
    yd_start = Parameter(0.0, description="Initial or guess value of derivative of output "
                                          "(= state)")
    yd = Variable(description="Derivative of y")

    def build(self):
        normalise_enums(self, "initType")
        set_default_start(self, "y", self.y_start)
        set_default_start(self, "yd", self.yd_start)

    def initial_equations(self):
        return _init_equations(self, [(self.y, self.y_start), (self.yd, self.yd_start)])

    def equations(self):
        return [der(self.y) == self.yd,
                der(self.yd) == self.w * (self.w * (self.k * self.u - self.y) -
                                          2 * self.D * self.yd)]


class PI(SISO):
    """PI controller k*(1 + 1/(T*s)): der(x) = u/T, y = k*(x + u), T [s] > 0.

    initType: NoInit (default), SteadyState der(x) = 0, InitialState x = x_start,
    InitialOutput y = y_start.
    """

    k = Parameter(1.0, unit="1", description="Gain")
    T = Parameter(1.0, unit="s", min=SMALL, description="Time Constant (T>0 required)")
    initType = enum_parameter(Init, "NoInit", "Type of initialization")
    x_start = Parameter(0.0, description="Initial or guess value of state")
    y_start = Parameter(0.0, description="Initial value of output")
    x = Variable(description="State of block")

    def build(self):
        normalise_enums(self, "initType")
        set_default_start(self, "x", self.x_start)

    def initial_equations(self):
        return _init_equations(self, [(self.x, self.x_start)], lambda: [self.y == self.y_start])

    def equations(self):
        return [der(self.x) == self.u / self.T, self.y == self.k * (self.x + self.u)]


def _integrator_init(init):
    return {"SteadyState": "SteadyState", "InitialState": "InitialState"}.get(init, "NoInit")


def _derivative_init(init):
    return {"SteadyState": "SteadyState", "InitialOutput": "SteadyState",
            "InitialState": "InitialState"}.get(init, "NoInit")


class PID(SISO):
    """PID controller in additive form: y = k*(u + I + D) with the integral part
    I = (1/Ti)*integral(u) (block I, an Integrator) and the derivative part D = Td*s/(Td/Nd*s
    + 1)*u (block D, a Derivative). Ti [s] > 0, Td [s] >= 0, Nd > 0.

    initType (default InitialState): SteadyState puts both parts in steady state,
    InitialState starts I at xi_start and D at xd_start, InitialOutput gives y = y_start with
    the derivative part in steady state, NoInit uses the start values as guesses.
    Sub-blocks, as in MSL: P, I, D, Gain, Add.
    """

    k = Parameter(1.0, unit="1", description="Gain")
    Ti = Parameter(0.5, unit="s", min=SMALL, description="Time Constant of Integrator")
    Td = Parameter(0.1, unit="s", min=0.0, description="Time Constant of Derivative block")
    Nd = Parameter(10.0, min=SMALL, description="The higher Nd, the more ideal the "
                                                "derivative block")
    initType = enum_parameter(Init, "InitialState", "Type of initialization")
    xi_start = Parameter(0.0, description="Initial or guess value for integrator output "
                                          "(= integrator state)")
    xd_start = Parameter(0.0, description="Initial or guess value for state of derivative "
                                          "block")
    y_start = Parameter(0.0, description="Initial value of output")

    def build(self):
        normalise_enums(self, "initType")
        self.P = Gain(**sub_modifiers(self, "P", k=1))
        self.I = Integrator(**sub_modifiers(self, "I", k=1 / self.Ti, y_start=self.xi_start,
                                            initType=_integrator_init(self.initType)))
        self.D = Derivative(**sub_modifiers(self, "D", k=self.Td,
                                            T=ca.fmax(self.Td / self.Nd, 100 * EPS),
                                            x_start=self.xd_start,
                                            initType=_derivative_init(self.initType)))
        self.Gain = Gain(**sub_modifiers(self, "Gain", k=self.k))
        self.Add = Add3(**sub_modifiers(self, "Add"))
        connect(self.u, self.P.u)
        connect(self.u, self.I.u)
        connect(self.u, self.D.u)
        connect(self.P.y, self.Add.u1)
        connect(self.I.y, self.Add.u2)
        connect(self.D.y, self.Add.u3)
        connect(self.Add.y, self.Gain.u)
        connect(self.Gain.y, self.y)

    def initial_equations(self):
        return [self.y == self.y_start] if self.initType == "InitialOutput" else []


class LimPID(SVcontrol):
    """P, PI, PD or PID controller with limited output, anti-windup, set-point weighting
    and optional feed-forward (MSL 4.0.0 Blocks.Continuous.LimPID).

    With e_P = wp*u_s - u_m, e_D = wd*u_s - u_m:
        y_unlimited = k*(e_P + I + D) + kFF*u_ff     (u_ff only if withFeedForward)
        der(I) = (1/Ti)*(u_s - u_m + (y - y_unlimited)/(k*Ni))    (PI, PID)
        D = Td*s/(Td/Nd*s + 1) applied to e_D                      (PD, PID)
        y = limiter(y_unlimited) within [yMin, yMax]               (yMin defaults to -yMax)
    The term (y - y_unlimited)/(k*Ni) is the anti-windup feedback: while the output is
    limited it drives the integrator back, with time constant Ni*Ti. Ti [s] > 0 with an
    I part, Td [s] >= 0 with a D part, k >= 0, wp, wd >= 0, Ni, Nd >= 100*eps.

    initType (default InitialState): SteadyState (der(I) = der(D state) = 0), InitialState
    (I = xi_start, D state = xd_start), InitialOutput (y = y_start, D in steady state),
    NoInit. homotopyType and strict are passed to the limiter.
    Sub-blocks have MSL's names (addP, P, I, D, gainPID, addPID, addI, addSat, gainTrack,
    limiter, addFF, Dzero, Izero, FFzero); a sub-block can be modified with a dict, e.g.
    ``LimPID(limiter={"u": {"start": 0}})``.
    """

    controllerType = enum_parameter(SimpleController, "PID", "Type of controller")
    k = Parameter(1.0, unit="1", min=0.0, description="Gain of controller")
    Ti = Parameter(0.5, unit="s", description="Time constant of Integrator block")
    Td = Parameter(0.1, unit="s", description="Time constant of Derivative block")
    yMax = Parameter(1.0, description="Upper limit of output")
    wp = Parameter(1.0, min=0.0, description="Set-point weight for Proportional block (0..1)")
    wd = Parameter(0.0, min=0.0, description="Set-point weight for Derivative block (0..1)")
    Ni = Parameter(0.9, min=100 * EPS, description="Ni*Ti is time constant of anti-windup "
                                                   "compensation")
    Nd = Parameter(10.0, min=100 * EPS, description="The higher Nd, the more ideal the "
                                                    "derivative block")
    withFeedForward = Parameter(False, description="Use feed-forward input?")
    kFF = Parameter(1.0, description="Gain of feed-forward input")
    initType = enum_parameter(Init, "InitialState", "Type of initialization")
    xi_start = Parameter(0.0, description="Initial or guess value for integrator output "
                                          "(= integrator state)")
    xd_start = Parameter(0.0, description="Initial or guess value for state of derivative "
                                          "block")
    y_start = Parameter(0.0, description="Initial value of output")
    homotopyType = enum_parameter(LimiterHomotopy, "Linear",
                                  "Simplified model for homotopy-based initialization")
    strict = Parameter(False, description="= true, if strict limits with noEvent(..)")
    controlError = Variable(description="Control error (set point - measurement)")

    @property
    def with_I(self):
        return self.controllerType in ("PI", "PID")

    @property
    def with_D(self):
        return self.controllerType in ("PD", "PID")

    def build(self):
        normalise_enums(self, "controllerType", "initType", "homotopyType")
        self.yMin = Parameter(-self.yMax, description="Lower limit of output")
        if self.withFeedForward:
            self.u_ff = RealInput(description="Optional connector of feed-forward input "
                                              "signal")
        m = lambda name, **kw: sub_modifiers(self, name, **kw)  # noqa: E731
        self.addP = Add(**m("addP", k1=self.wp, k2=-1))
        if self.with_D:
            self.addD = Add(**m("addD", k1=self.wd, k2=-1))
        self.P = Gain(**m("P", k=1))
        if self.with_I:
            self.I = Integrator(**m("I", k=1 / self.Ti, y_start=self.xi_start,
                                    initType=_integrator_init(self.initType)))
        if self.with_D:
            self.D = Derivative(**m("D", k=self.Td, T=ca.fmax(self.Td / self.Nd, 1e-14),
                                    x_start=self.xd_start,
                                    initType=_derivative_init(self.initType)))
        self.gainPID = Gain(**m("gainPID", k=self.k))
        self.addPID = Add3(**m("addPID"))
        if self.with_I:
            self.addI = Add3(**m("addI", k2=-1))
            self.addSat = Add(**m("addSat", k1=1, k2=-1))
            self.gainTrack = Gain(**m("gainTrack", k=1 / (self.k * self.Ni)))
        self.limiter = Limiter(**m("limiter", uMax=self.yMax, uMin=self.yMin,
                                   strict=self.strict, homotopyType=self.homotopyType))
        if not self.with_D:
            self.Dzero = Constant(**m("Dzero", k=0))
        if not self.with_I:
            self.Izero = Constant(**m("Izero", k=0))
        if not self.withFeedForward:
            self.FFzero = Constant(**m("FFzero", k=0))
        self.addFF = Add(**m("addFF", k1=1, k2=self.kFF))

        connect(self.u_s, self.addP.u1)
        connect(self.u_m, self.addP.u2)
        connect(self.addP.y, self.P.u)
        connect(self.P.y, self.addPID.u1)
        if self.with_D:
            connect(self.u_s, self.addD.u1)
            connect(self.u_m, self.addD.u2)
            connect(self.addD.y, self.D.u)
            connect(self.D.y, self.addPID.u2)
        else:
            connect(self.Dzero.y, self.addPID.u2)
        if self.with_I:
            connect(self.u_s, self.addI.u1)
            connect(self.u_m, self.addI.u2)
            connect(self.addI.y, self.I.u)
            connect(self.I.y, self.addPID.u3)
            connect(self.limiter.y, self.addSat.u1)
            connect(self.addFF.y, self.addSat.u2)
            connect(self.addSat.y, self.gainTrack.u)
            connect(self.gainTrack.y, self.addI.u3)
        else:
            connect(self.Izero.y, self.addPID.u3)
        connect(self.addPID.y, self.gainPID.u)
        connect(self.gainPID.y, self.addFF.u1)
        if self.withFeedForward:
            connect(self.u_ff, self.addFF.u2)
        else:
            connect(self.FFzero.y, self.addFF.u2)
        connect(self.addFF.y, self.limiter.u)
        connect(self.limiter.y, self.y)

    def validate(self, value):
        if self.with_I:
            _positive(self, value, "Ti", f" for a controller with an integral part "
                                         f"(controllerType {self.controllerType})")
            _positive(self, value, "k", " for a controller with an integral part (the "
                                        "anti-windup gain is 1/(k*Ni))")
        if self.with_D and value("Td") < 0:
            raise ParameterError(self, "Td", "must be >= 0", value("Td"))
        if value("yMax") < value("yMin"):
            raise ParameterError(self, "yMax", f"must be >= yMin = {value('yMin'):g}",
                                 value("yMax"))
        if self.initType == "InitialOutput" and not (value("yMin") <= value("y_start") <=
                                                     value("yMax")):
            raise ParameterError(self, "y_start", f"is outside of the limits yMin = "
                                                  f"{value('yMin'):g} and yMax = "
                                                  f"{value('yMax'):g}", value("y_start"))

    def initial_equations(self):
        if self.initType == "InitialOutput":
            return [self.gainPID.y == self.y_start]
        return []

    def equations(self):
        return [self.controlError == self.u_s - self.u_m]


class TransferFunction(SISO):
    """Linear transfer function y/u = (b[1]*s^(nb-1) + ... + b[nb])/(a[1]*s^(na-1) + ... +
    a[na]), realised in controller canonical form with the scaled state x_scaled
    (x = x_scaled/a_end, a_end = a[na] unless it is ~0). b and a are vectors (sizes fixed at
    build); nb <= na (proper).

    initType: NoInit (default), SteadyState der(x) = 0, InitialState x = x_start,
    InitialOutput y = y_start with the higher derivatives in steady state.
    """

    b = Parameter([1.0], description="Numerator coefficients of transfer function (e.g., "
                                     "2*s+3 is specified as [2, 3])")
    a = Parameter([1.0], description="Denominator coefficients of transfer function")
    initType = enum_parameter(Init, "NoInit", "Type of initialization")
    y_start = Parameter(0.0, description="Initial value of output (derivatives of y are "
                                         "zero up to nx-1-th derivative)")

    def build(self):
        normalise_enums(self, "initType")
        na, nb = self.a.numel(), self.b.numel()
        if nb > na:
            raise ParameterError(self, "b", f"has {nb} coefficients, more than a ({na}): the "
                                            f"transfer function is not proper")
        nx = na - 1
        object.__setattr__(self, "nx", nx)
        if nx > 0:
            self.x_start = Parameter(np.zeros(nx), description="Initial or guess values of "
                                                               "states")
            self.x = Variable(shape=nx, description="State of transfer function from "
                                                    "controller canonical form")
            self.x_scaled = Variable(shape=nx, description="Scaled vector x")
            set_default_start(self, "x", self.x_start)

    def _coefficients(self):
        a, b = self.a, self.b
        na, nb = a.numel(), b.numel()
        bb = ca.vertcat(ca.SX.zeros(na - nb, 1), b) if na > nb else b
        d = bb[0] / a[0]
        a_end = if_else(noEvent(a[na - 1] > 100 * EPS * ca.sqrt(ca.dot(a, a))), a[na - 1], 1.0)
        return a, bb, d, a_end

    def validate(self, value):
        a = np.atleast_1d(value("a"))
        if a[0] == 0:
            raise ParameterError(self, "a", "the leading coefficient a[1] must not be zero", a)

    def initial_equations(self):
        nx, t = self.nx, self.initType
        if nx == 0:
            return []
        a, bb, d, a_end = self._coefficients()
        if t == "SteadyState":
            return [der(self.x_scaled) == 0]
        if t == "InitialState":
            return [self.x_scaled == self.x_start * a_end]
        if t == "InitialOutput":
            eqs = [self.y == self.y_start]
            if nx > 1:
                eqs.append(der(self.x_scaled[1:]) == 0)
            return eqs
        return []

    def equations(self):
        a, bb, d, a_end = self._coefficients()
        nx = self.nx
        if nx == 0:
            return [self.y == d * self.u]
        xs = self.x_scaled
        na = nx + 1
        eqs = [der(xs[0]) == (-ca.dot(a[1:na], xs) + a_end * self.u) / a[0]]
        if nx > 1:
            eqs.append(der(xs[1:]) == xs[:nx - 1])
        eqs += [self.y == ca.dot(bb[1:na] - d * a[1:na], xs) / a_end + d * self.u,
                self.x == xs / a_end]
        return eqs


class StateSpace(MIMO):
    """Linear state space system der(x) = A*x + B*u, y = C*x + D*u (matrices; nin and nout
    follow from B and C, D defaults to zeros).

    initType: NoInit (default), SteadyState der(x) = 0, InitialState x = x_start,
    InitialOutput: x is the least-squares steady state with C*x + D*u = y_start (MSL's
    equalityLeastSquares(A, -B*u, C, y_start - D*u)).
    """

    A = Parameter([[1.0, 0.0], [0.0, 1.0]], description="Matrix A of state space model")
    B = Parameter([[1.0], [1.0]], description="Matrix B of state space model")
    C = Parameter([[1.0, 1.0]], description="Matrix C of state space model")
    initType = enum_parameter(Init, "NoInit", "Type of initialization")

    def build(self):
        normalise_enums(self, "initType")
        A, B, C = self.A, self.B, self.C
        nx = A.shape[0]
        if A.shape[1] != nx or B.shape[0] != nx or C.shape[1] != nx:
            raise ParameterError(self, "A", f"the matrix sizes do not fit: A {A.shape}, "
                                            f"B {B.shape}, C {C.shape}")
        object.__setattr__(self, "nin", int(B.shape[1]))
        object.__setattr__(self, "nout", int(C.shape[0]))
        object.__setattr__(self, "nx", int(nx))
        self._structural.update(nin=self.nin, nout=self.nout)
        super().build()
        self.D = Parameter(np.zeros((self.nout, self.nin)), description="Matrix D of state "
                                                                       "space model")
        if self.D.shape != (self.nout, self.nin):
            raise ParameterError(self, "D", f"must be {self.nout} x {self.nin}, is "
                                            f"{self.D.shape[0]} x {self.D.shape[1]}")
        self.x_start = Parameter(np.zeros(nx), description="Initial or guess values of states")
        self.y_start = Parameter(np.zeros(self.nout), description="Initial values of outputs "
                                 "(remaining states are in steady state if possible)")
        self.x = Variable(shape=nx, description="State vector")
        set_default_start(self, "x", self.x_start)

    def _least_squares_start(self):
        """InitialOutput: minimise |A*x + B*u| subject to C*x = y_start - D*u (KKT system)."""
        A, B, C, D = self.A, self.B, self.C, self.D
        nx, ny = self.nx, self.nout
        K = ca.vertcat(ca.horzcat(ca.mtimes(A.T, A), C.T),
                       ca.horzcat(C, ca.SX.zeros(ny, ny)))
        rhs = ca.vertcat(-ca.mtimes(A.T, ca.mtimes(B, self.u)),
                         self.y_start - ca.mtimes(D, self.u))
        sol = ca.solve(K, rhs)
        return [self.x == sol[:nx]]

    def initial_equations(self):
        return _init_equations(self, [(self.x, self.x_start)], self._least_squares_start)

    def equations(self):
        return [der(self.x) == ca.mtimes(self.A, self.x) + ca.mtimes(self.B, self.u),
                self.y == ca.mtimes(self.C, self.x) + ca.mtimes(self.D, self.u)]


class Der(SISO):
    """y = der(u): the exact time derivative of the input (the signal source is
    differentiated symbolically)."""

    def equations(self):
        return [self.y == der(self.u)]


__all__ = ["Integrator", "LimIntegrator", "Derivative", "FirstOrder", "SecondOrder", "PI",
           "PID", "LimPID", "TransferFunction", "StateSpace", "Der"]
