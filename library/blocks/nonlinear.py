"""Modelica.Blocks.Nonlinear: limiters and dead zones.

As in MSL, the limiting expressions are wrapped in ``smooth(0, ...)`` (they are continuous);
with ``strict=True`` their relations are in addition ``noEvent``. In this framework
``smooth(0, ...)`` already evaluates its relations without events (Modelica allows a tool to
do so for a continuous expression), so both settings integrate across the kinks without
stopping; the results agree within the integration tolerance.

homotopyType selects the simplified model a homotopy initialisation starts from (MSL 4.0.0
Types.LimiterHomotopy): Linear (y = u, default), UpperLimit (y = uMax), LowerLimit
(y = uMin), NoHomotopy (no homotopy operator).
"""
from __future__ import annotations

from acausal import (Assert, Parameter, ParameterError, RealInput, der, homotopy, if_else,
                     noEvent, smooth)
from .interfaces import SISO, set_default_start
from .types import (Init, LimiterHomotopy, VariableLimiterHomotopy, enum_parameter,
                    normalise_enums)


def _clip(u, hi, lo, strict):
    hi_c, lo_c = u > hi, u < lo
    if strict:
        hi_c, lo_c = noEvent(hi_c), noEvent(lo_c)
    return smooth(0, if_else(hi_c, hi, if_else(lo_c, lo, u)))


class Limiter(SISO):
    """y = uMax if u > uMax, uMin if u < uMin, else u (uMin defaults to -uMax).

    With homotopy (homotopyType not NoHomotopy): y = homotopy(actual=limited u,
    simplified=u / uMax / uMin). uMax >= uMin is required.
    """

    uMax = Parameter(1.0, description="Upper limits of input signals")
    strict = Parameter(False, description="= true, if strict limits with noEvent(..)")
    homotopyType = enum_parameter(LimiterHomotopy, "Linear",
                                  "Simplified model for homotopy-based initialization")

    def build(self):
        normalise_enums(self, "homotopyType")
        self.uMin = Parameter(-self.uMax, description="Lower limits of input signals")

    def validate(self, value):
        if value("uMax") < value("uMin"):
            raise ParameterError(self, "uMax", f"the limits must be consistent: uMax < uMin "
                                               f"= {value('uMin'):g}", value("uMax"))

    def equations(self):
        actual = _clip(self.u, self.uMax, self.uMin, self.strict)
        h = self.homotopyType
        if h == "NoHomotopy":
            return [self.y == actual]
        simplified = {"Linear": self.u, "UpperLimit": self.uMax, "LowerLimit": self.uMin}[h]
        return [self.y == homotopy(actual, simplified)]


class VariableLimiter(SISO):
    """Limit u between the inputs limit1 (maximum) and limit2 (minimum); the inputs must
    satisfy limit1 >= limit2 (checked as an assertion). homotopyType (VariableLimiterHomotopy):
    Linear (simplified y = u), Fixed (y = ySimplified), NoHomotopy."""

    strict = Parameter(False, description="= true, if strict limits with noEvent(..)")
    homotopyType = enum_parameter(VariableLimiterHomotopy, "Linear",
                                  "Simplified model for homotopy-based initialization")
    ySimplified = Parameter(0.0, description="Fixed value of output in simplified model")
    limit1 = RealInput(description="Connector of Real input signal used as maximum of "
                                   "input u")
    limit2 = RealInput(description="Connector of Real input signal used as minimum of "
                                   "input u")

    def build(self):
        normalise_enums(self, "homotopyType")

    def equations(self):
        actual = _clip(self.u, self.limit1, self.limit2, self.strict)
        h = self.homotopyType
        out = [Assert(noEvent(self.limit1 >= self.limit2),
                      "VariableLimiter: input signals are not consistent: limit1 < limit2")]
        if h == "NoHomotopy":
            return out + [self.y == actual]
        simplified = self.u if h == "Linear" else self.ySimplified
        return out + [self.y == homotopy(actual, simplified)]


class DeadZone(SISO):
    """Zero output inside [uMin, uMax]: y = u - uMax above, u - uMin below, 0 between
    (uMin defaults to -uMax); homotopy simplified model y = u."""

    uMax = Parameter(1.0, description="Upper limits of dead zones")

    def build(self):
        self.uMin = Parameter(-self.uMax, description="Lower limits of dead zones")

    def validate(self, value):
        if value("uMax") < value("uMin"):
            raise ParameterError(self, "uMax", f"the limits must be consistent: uMax < uMin "
                                               f"= {value('uMin'):g}", value("uMax"))

    def equations(self):
        u = self.u
        actual = smooth(0, if_else(u > self.uMax, u - self.uMax,
                                   if_else(u < self.uMin, u - self.uMin, 0)))
        return [self.y == homotopy(actual, u)]


class SlewRateLimiter(SISO):
    """Limit the slew rate of a signal: der(y) = clip((u - y)/Td, Falling, Rising)
    (Rising > 0, Falling < 0 [1/s]; Falling defaults to -Rising). initType SteadyState
    (default) starts at y = u, InitialState/InitialOutput at y = y_start."""

    Rising = Parameter(1.0, min=1e-60, description="Maximum rising slew rate [+small..+inf)")
    Td = Parameter(0.001, unit="s", min=1e-60, description="Derivative time constant")
    y_start = Parameter(0.0, description="Initial or guess value of output (= state)")
    strict = Parameter(False, description="= true, if strict limits with noEvent(..)")
    initType = enum_parameter(Init, "SteadyState", "Type of initialization (SteadyState "
                                                   "implies y = u)")

    def build(self):
        normalise_enums(self, "initType")
        self.Falling = Parameter(-self.Rising, max=-1e-60,
                                 description="Maximum falling slew rate (-inf..-small]")
        set_default_start(self, "y", self.y_start)

    def initial_equations(self):
        if self.initType == "SteadyState":
            return [self.y == self.u]
        if self.initType in ("InitialState", "InitialOutput"):
            return [self.y == self.y_start]
        return []

    def equations(self):
        val = (self.u - self.y) / self.Td
        lo, hi = val < self.Falling, val > self.Rising
        if self.strict:
            rate = smooth(1, if_else(noEvent(lo), self.Falling,
                                     if_else(noEvent(hi), self.Rising, val)))
        else:
            rate = if_else(lo, self.Falling, if_else(hi, self.Rising, val))
        return [der(self.y) == rate]


__all__ = ["Limiter", "VariableLimiter", "DeadZone", "SlewRateLimiter"]
