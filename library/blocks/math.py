"""Modelica.Blocks.Math: mathematical functions as input/output blocks.

Gains and sums are linear; the nonlinear functions are CasADi's (sin, exp, atan2, ...).
Abs and Sign evaluate their relation without events unless ``generateEvent=True`` (MSL's
default is False). Vector-valued gains (Sum.k, MultiSum.k) default to ones of the input size.
"""
from __future__ import annotations

import math as _math

import casadi as ca
import numpy as np

from acausal import IntegerParameter, Parameter, RealInput, RealOutput, if_else, noEvent
from .interfaces import (Block, BooleanInput, BooleanOutput, IntegerInput, MIMO, MISO, SI2SO,
                         SISO)


class Gain(Block):
    """y = k*u (k [1])."""

    k = Parameter(1.0, unit="1", description="Gain value multiplied with input signal")
    u = RealInput(description="Input signal connector")
    y = RealOutput(description="Output signal connector")

    def equations(self):
        return [self.y == self.k * self.u]


class MatrixGain(MIMO):
    """y = K*u with the matrix K (nout x nin); nin and nout follow from K."""

    K = Parameter([[1.0, 0.0], [0.0, 1.0]], description="Gain matrix which is multiplied "
                                                        "with the input")

    def build(self):
        K = self.K
        object.__setattr__(self, "nin", int(K.shape[1]))
        object.__setattr__(self, "nout", int(K.shape[0]))
        self._structural.update(nin=self.nin, nout=self.nout)
        super().build()

    def equations(self):
        return [self.y == ca.mtimes(self.K, self.u)]


class Sum(MISO):
    """y = k[1]*u[1] + ... + k[nin]*u[nin] (k defaults to ones)."""

    def build(self):
        super().build()
        self.k = Parameter(np.ones(self.nin), description="Optional: sum coefficients")

    def equations(self):
        return [self.y == ca.dot(self.k, self.u)]


class MultiSum(Block):
    """y = k[1]*u[1] + ... + k[nu]*u[nu]; y = 0 for nu = 0."""

    nu = IntegerParameter(0, description="Number of input connections")
    y = RealOutput()

    def build(self):
        if self.nu > 0:
            self.u = RealInput(shape=self.nu)
            self.k = Parameter(np.ones(self.nu), description="Input gains")

    def equations(self):
        return [self.y == (ca.dot(self.k, self.u) if self.nu > 0 else 0)]


class MultiProduct(Block):
    """y = u[1]*u[2]*...*u[nu]; y = 0 for nu = 0."""

    nu = IntegerParameter(0, description="Number of input connections")
    y = RealOutput()

    def build(self):
        if self.nu > 0:
            self.u = RealInput(shape=self.nu)

    def equations(self):
        if self.nu == 0:
            return [self.y == 0]
        p = self.u[0]
        for i in range(1, self.nu):
            p = p * self.u[i]
        return [self.y == p]


class Feedback(Block):
    """y = u1 - u2 (commanded minus feedback)."""

    u1 = RealInput(description="Commanded input")
    u2 = RealInput(description="Feedback input")
    y = RealOutput()

    def equations(self):
        return [self.y == self.u1 - self.u2]


class Add(SI2SO):
    """y = k1*u1 + k2*u2."""

    k1 = Parameter(1.0, description="Gain of input signal 1")
    k2 = Parameter(1.0, description="Gain of input signal 2")

    def equations(self):
        return [self.y == self.k1 * self.u1 + self.k2 * self.u2]


class Add3(Block):
    """y = k1*u1 + k2*u2 + k3*u3."""

    k1 = Parameter(1.0, description="Gain of input signal 1")
    k2 = Parameter(1.0, description="Gain of input signal 2")
    k3 = Parameter(1.0, description="Gain of input signal 3")
    u1 = RealInput(description="Connector of Real input signal 1")
    u2 = RealInput(description="Connector of Real input signal 2")
    u3 = RealInput(description="Connector of Real input signal 3")
    y = RealOutput(description="Connector of Real output signal")

    def equations(self):
        return [self.y == self.k1 * self.u1 + self.k2 * self.u2 + self.k3 * self.u3]


class Product(SI2SO):
    """y = u1*u2."""

    def equations(self):
        return [self.y == self.u1 * self.u2]


class Division(SI2SO):
    """y = u1/u2."""

    def equations(self):
        return [self.y == self.u1 / self.u2]


class Abs(SISO):
    """y = |u|; the relation u >= 0 generates events only if generateEvent."""

    generateEvent = Parameter(False, description="Choose whether events shall be generated")

    def equations(self):
        c = (self.u >= 0) if self.generateEvent else noEvent(self.u >= 0)
        return [self.y == if_else(c, self.u, -self.u)]


class Sign(SISO):
    """y = 1 for u > 0, -1 for u < 0, 0 for u = 0; events only if generateEvent."""

    generateEvent = Parameter(False, description="Choose whether events shall be generated")

    def equations(self):
        pos, neg = self.u > 0, self.u < 0
        if not self.generateEvent:
            pos, neg = noEvent(pos), noEvent(neg)
        return [self.y == if_else(pos, 1, if_else(neg, -1, 0))]


def _unary(name, fn, doc, u_unit="", y_unit=""):
    def equations(self):
        return [self.y == fn(self.u)]
    attrs = {"__doc__": doc, "equations": equations, "__module__": __name__}
    cls = type(name, (SISO,), attrs)
    if u_unit or y_unit:
        def build(self, _u=u_unit, _y=y_unit):
            for v in self._variables:
                local = v.name.rsplit(".", 1)[-1]
                if local == "u" and _u and not v.attrs.get("unit"):
                    v.attrs["unit"] = _u
                if local == "y" and _y and not v.attrs.get("unit"):
                    v.attrs["unit"] = _y
        cls.build = build
    return cls


Sqrt = _unary("Sqrt", ca.sqrt, "y = sqrt(u) (u >= 0 required).")
Sin = _unary("Sin", ca.sin, "y = sin(u), u [rad].", u_unit="rad")
Cos = _unary("Cos", ca.cos, "y = cos(u), u [rad].", u_unit="rad")
Tan = _unary("Tan", ca.tan, "y = tan(u), u [rad].", u_unit="rad")
Asin = _unary("Asin", ca.asin, "y = asin(u) [rad].", y_unit="rad")
Acos = _unary("Acos", ca.acos, "y = acos(u) [rad].", y_unit="rad")
Atan = _unary("Atan", ca.atan, "y = atan(u) [rad].", y_unit="rad")
Sinh = _unary("Sinh", ca.sinh, "y = sinh(u).")
Cosh = _unary("Cosh", ca.cosh, "y = cosh(u).")
Tanh = _unary("Tanh", ca.tanh, "y = tanh(u).")
Exp = _unary("Exp", ca.exp, "y = exp(u).")
Log10 = _unary("Log10", lambda u: ca.log(u) / _math.log(10.0),
               "y = log10(u) (u > 0 required).")


class Atan2(SI2SO):
    """y = atan2(u1, u2) [rad]."""

    def build(self):
        _set_unit(self, "y", "rad")

    def equations(self):
        return [self.y == ca.atan2(self.u1, self.u2)]


class Power(SISO):
    """y = base^u (as exp(u*log(base)) if useExp)."""

    base = Parameter(_math.e, description="Base of power")
    useExp = Parameter(True, description="Use exp function in implementation")

    def equations(self):
        if self.useExp:
            return [self.y == ca.exp(self.u * ca.log(self.base))]
        return [self.y == self.base ** self.u]


class Log(SISO):
    """y = log(u)/log(base) (u > 0 required; natural logarithm by default)."""

    base = Parameter(_math.e, description="Base of logarithm")

    def equations(self):
        return [self.y == ca.log(self.u) / ca.log(self.base)]


class Max(SI2SO):
    """y = max(u1, u2)."""

    def equations(self):
        return [self.y == ca.fmax(self.u1, self.u2)]


class Min(SI2SO):
    """y = min(u1, u2)."""

    def equations(self):
        return [self.y == ca.fmin(self.u1, self.u2)]


class MinMax(Block):
    """yMax = max(u), yMin = min(u) over the input vector u[nu] (nu >= 1)."""

    nu = IntegerParameter(1, description="Number of input connections")
    yMax = RealOutput(description="Maximal element of u")
    yMin = RealOutput(description="Minimal element of u")

    def build(self):
        self.u = RealInput(shape=self.nu)

    def validate(self, value):
        self._check_sizes(value, "nu")

    def equations(self):
        return [self.yMax == ca.mmax(self.u), self.yMin == ca.mmin(self.u)]


class InverseBlockConstraints(Block):
    """Inverts a block: u1 = u2 and y1 = y2 (the connected block is solved backwards)."""

    u1 = RealInput(description="Input signal 1 (u1 = u2)")
    u2 = RealInput(description="Input signal 2 (u1 = u2)")
    y1 = RealOutput(description="Output signal 1 (y1 = y2)")
    y2 = RealOutput(description="Output signal 2 (y1 = y2)")

    def equations(self):
        return [self.u1 == self.u2, self.y1 == self.y2]


class WrapAngle(SISO):
    """Wrap an angle [rad] to ]-pi, pi] (or [0, 2*pi[ if positiveRange), without events."""

    positiveRange = Parameter(False, description="Use only positive output range, if true")

    def equations(self):
        two_pi = 2 * _math.pi
        a = self.u - two_pi * ca.floor(self.u / two_pi)          # in [0, 2*pi[
        w = a if self.positiveRange else if_else(noEvent(a <= _math.pi), a, a - two_pi)
        return [self.y == w]


class IntegerToReal(Block):
    """y = u (Integer to Real)."""

    u = IntegerInput(description="Connector of Integer input signal")
    y = RealOutput(description="Connector of Real output signal")

    def equations(self):
        return [self.y == self.u]


class BooleanToReal(Block):
    """y = realTrue if u else realFalse."""

    realTrue = Parameter(1.0, description="Output signal for true Boolean input")
    realFalse = Parameter(0.0, description="Output signal for false Boolean input")
    u = BooleanInput(description="Connector of Boolean input signal")
    y = RealOutput(description="Connector of Real output signal")

    def equations(self):
        return [self.y == if_else(self.u, self.realTrue, self.realFalse)]


class RealToBoolean(Block):
    """y = u >= threshold (an event when u crosses the threshold)."""

    threshold = Parameter(0.5, description="Output signal y is true, if input u >= "
                                           "threshold")
    u = RealInput(description="Connector of Real input signal")
    y = BooleanOutput(description="Connector of Boolean output signal")

    def equations(self):
        return [self.y == (self.u >= self.threshold)]


class RectangularToPolar(Block):
    """y_abs = sqrt(u_re^2 + u_im^2), y_arg = atan2(u_im, u_re) [rad]."""

    u_re = RealInput(description="Real part of rectangular representation")
    u_im = RealInput(description="Imaginary part of rectangular representation")
    y_abs = RealOutput(description="Length of polar representation")
    y_arg = RealOutput(unit="rad", description="Angle of polar representation")

    def equations(self):
        return [self.y_abs == ca.sqrt(self.u_re * self.u_re + self.u_im * self.u_im),
                self.y_arg == ca.atan2(self.u_im, self.u_re)]


class PolarToRectangular(Block):
    """y_re = u_abs*cos(u_arg), y_im = u_abs*sin(u_arg)."""

    u_abs = RealInput(description="Length of polar representation")
    u_arg = RealInput(unit="rad", description="Angle of polar representation")
    y_re = RealOutput(description="Real part of rectangular representation")
    y_im = RealOutput(description="Imaginary part of rectangular representation")

    def equations(self):
        return [self.y_re == self.u_abs * ca.cos(self.u_arg),
                self.y_im == self.u_abs * ca.sin(self.u_arg)]


def _set_unit(component, local, unit):
    full = component.full_name(local)
    for v in component._variables:
        if v.name == full and not v.attrs.get("unit"):
            v.attrs["unit"] = unit


__all__ = ["Gain", "MatrixGain", "Sum", "MultiSum", "MultiProduct", "Feedback", "Add", "Add3",
           "Product", "Division", "Abs", "Sign", "Sqrt", "Sin", "Cos", "Tan", "Asin", "Acos",
           "Atan", "Atan2", "Sinh", "Cosh", "Tanh", "Exp", "Power", "Log", "Log10", "Max",
           "Min", "MinMax", "InverseBlockConstraints", "WrapAngle", "IntegerToReal",
           "BooleanToReal", "RealToBoolean", "RectangularToPolar", "PolarToRectangular"]
