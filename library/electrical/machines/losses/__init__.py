"""Modelica.Electrical.Machines.Losses: loss parameter records and the friction loss model.

Every record's losses are zero by default (PRef = 0 or V = 0), and then the loss component
contributes nothing: the loss-free equations (tau = 0, i = 0, v = 0) are chosen when the model
is built, as Modelica tools evaluate if-equations with parameter conditions. Parameters that MSL derives (``final parameter``) are derived here as
well and cannot be modified. The loss components compute ``lossPower`` [W] as MSL does; there
is no heat port (the machines run at fixed temperatures). ``dc_machines`` holds the brush,
core and stray load loss models of DC machines.
"""
from __future__ import annotations

import casadi as ca

from acausal import IntegerParameter, Parameter, ParameterError, Variable, if_else, noEvent

from .._records import (ParameterRecord, build_time_value, check_build_time_choice, final,
                        record)
from ..interfaces import FlangeSupport

#: Modelica.Constants.small
SMALL = 1e-60


def _check(record, value, nonnegative=(), positive=()):
    """MSL's min attributes of a loss record (PRef >= 0, references > 0), checked in
    validate() so that a machine's own checks (which run first) can name the machine
    parameter a reference is derived from."""
    for name in nonnegative:
        if value(name) < 0:
            raise ParameterError(record, name, "must be >= 0", value(name))
    for name in positive:
        if not value(name) >= SMALL:
            raise ParameterError(record, name, "must be > 0", value(name))


class FrictionParameters(ParameterRecord):
    """Friction losses: PRef [W] >= 0 at the reference speed wRef [rad/s] > 0, friction torque
    proportional to (w/wRef)^power_w (power_w > 0, default 2).

    Derived (final): tauRef = PRef/wRef (0 if PRef <= 0) [N.m]; linear = 0.001;
    wLinear = linear*wRef [rad/s]; tauLinear = tauRef*(wLinear/wRef)^power_w (0 if
    PRef <= 0) [N.m].
    """
    PRef = Parameter(0.0, unit="W", description="Reference friction losses at wRef")
    wRef = Parameter(unit="rad/s", description="Reference angular velocity that the PRef "
                                               "refer to")
    power_w = Parameter(2.0, description="Exponent of friction torque w.r.t. angular velocity")

    def build(self):
        super().build()
        off = noEvent(self.PRef <= 0)
        final(self, "tauRef", if_else(off, 0, self.PRef / self.wRef), unit="N.m",
              description="Reference friction torque at reference angular velocity")
        final(self, "linear", 0.001, description="Linear angular velocity range with respect "
                                                 "to reference angular velocity")
        final(self, "wLinear", self.linear * self.wRef, unit="rad/s",
              description="Linear angular velocity range")
        final(self, "tauLinear", if_else(off, 0, self.tauRef * (self.wLinear / self.wRef) **
                                         self.power_w), unit="N.m",
              description="Torque corresponding with linear angular velocity range")

    def validate(self, value):
        _check(self, value, ("PRef",), ("wRef", "power_w"))


class CoreParameters(ParameterRecord):
    """Core (eddy current) losses: PRef [W] >= 0 at the inner RMS voltage VRef [V] > 0 and the
    angular velocity wRef [rad/s] > 0; m phases (1 for DC machines).

    Derived (final): ratioHysteresis = 0 (hysteresis losses are not modelled, as in MSL);
    GcRef = PRef/VRef^2/m (0 if PRef <= 0) [S]; wMin = 1e-6*wRef [rad/s].
    """
    m = IntegerParameter(1, description="Number of phases (1 for DC, 3 for induction "
                                        "machines)")
    PRef = Parameter(0.0, unit="W",
                     description="Reference core losses at reference inner voltage VRef")
    VRef = Parameter(unit="V", description="Reference inner RMS voltage that reference core "
                                           "losses PRef refer to")
    wRef = Parameter(unit="rad/s", description="Reference angular velocity that reference "
                                               "core losses PRef refer to")

    def build(self):
        super().build()
        final(self, "ratioHysteresis", 0.0, description="Ratio of hysteresis losses with "
                                                        "respect to the total core losses at "
                                                        "VRef and fRef")
        final(self, "GcRef", if_else(noEvent(self.PRef <= 0), 0,
                                     self.PRef / self.VRef ** 2 / self.m), unit="S",
              description="Reference conductance at reference frequency and voltage")
        final(self, "wMin", 1e-6 * self.wRef, unit="rad/s",
              description="Angular velocity limit")

    def validate(self, value):
        if self.m < 1:
            raise ParameterError(self, "m", "must be an integer >= 1", self.m)
        _check(self, value, ("PRef",), ("VRef", "wRef"))


class StrayLoadParameters(ParameterRecord):
    """Stray load losses: PRef [W] >= 0 at the RMS current IRef [A] > 0 and the angular
    velocity wRef [rad/s] > 0; the loss torque is proportional to (i/IRef)^2 and
    (w/wRef)^power_w (power_w > 0, default 1).

    Derived (final): tauRef = PRef/wRef (0 if PRef <= 0) [N.m].
    """
    PRef = Parameter(0.0, unit="W", description="Reference stray load losses at IRef and wRef")
    IRef = Parameter(unit="A", description="Reference RMS current that PRef refers to")
    wRef = Parameter(unit="rad/s", description="Reference angular velocity that PRef refers "
                                               "to")
    power_w = Parameter(1.0, description="Exponent of stray load loss torque w.r.t. angular "
                                         "velocity")

    def build(self):
        super().build()
        final(self, "tauRef", if_else(noEvent(self.PRef <= 0), 0, self.PRef / self.wRef),
              unit="N.m", description="Reference stray load torque at reference angular "
                                      "velocity and reference current")

    def validate(self, value):
        _check(self, value, ("PRef",), ("IRef", "wRef", "power_w"))


class BrushParameters(ParameterRecord):
    """Brush losses: total voltage drop V [V] (default 0: no losses) for currents above
    ILinear [A] (> 0 when V > 0); linear in the current below."""
    V = Parameter(0.0, unit="V", description="Total voltage drop of brushes for currents > "
                                             "ILinear")
    ILinear = Parameter(0.01, unit="A", description="Current indicating linear voltage region "
                                                    "of brush voltage drop")

    def validate(self, value):
        if value("V") > 0 and not value("ILinear") > 0:
            raise ParameterError(self, "ILinear", "must be > 0 when the brush voltage drop V "
                                                  "is > 0 (the drop is V*i/ILinear below "
                                                  "ILinear)", value("ILinear"))


class PermanentMagnetLossParameters(ParameterRecord):
    """Permanent magnet losses (MSL record, used by synchronous machines): PRef [W] >= 0 at
    IRef [A] > 0 and wRef [rad/s] > 0, c in [0, 1) the constant part, power_w > 0."""
    PRef = Parameter(0.0, unit="W", description="Reference permanent magnet losses at IRef, "
                                                "wRef")
    c = Parameter(0.0, min=0.0, max=1.0, description="Part of permanent magnet losses at "
                                                     "current = 0")
    IRef = Parameter(unit="A", description="Reference current")
    wRef = Parameter(unit="rad/s", description="Reference angular velocity")
    power_I = Parameter(2.0, description="Exponent of permanent magnet loss torque w.r.t. "
                                         "current")
    power_w = Parameter(1.0, description="Exponent of permanent magnet loss torque w.r.t. "
                                         "angular velocity")

    def build(self):
        super().build()
        final(self, "tauRef", if_else(noEvent(self.PRef <= 0), 0, self.PRef / self.wRef),
              unit="N.m", description="Reference permanent magnet loss torque at reference "
                                      "angular velocity and reference current")

    def validate(self, value):
        _check(self, value, ("PRef",), ("IRef", "wRef", "power_I", "power_w"))


class Friction(FlangeSupport):
    """Speed dependent friction losses between shaft and support.

    tau = 0 if PRef <= 0, else
    tau = -tauRef*sign(w)*(|w|/wRef)^power_w   for |w| > wLinear,
    tau = -tauLinear*w/wLinear                 otherwise (linear near standstill, no event);
    lossPower = -tau*w [W] (>= 0). Parameters from the record ``frictionParameters``
    (FrictionParameters; a dict or another record). As in Modelica, the condition
    PRef <= 0 of the if-equation is evaluated when the model is built (a simulation with a
    PRef on the other side of 0 is rejected by validate()).
    """
    lossPower = Variable(unit="W", description="Loss power leaving component via heatPort "
                                               "(> 0, if heat is flowing out of component)")

    def build(self):
        super().build()
        record(self, "frictionParameters", FrictionParameters)
        self._lossless = build_time_value(self.frictionParameters.PRef) <= 0

    def validate(self, value):
        check_build_time_choice(self, value, "frictionParameters.PRef", self._lossless, "<= 0")

    def equations(self):
        fp, w = self.frictionParameters, self.w
        if self._lossless:
            tau = 0
        else:
            tau = -if_else(noEvent(ca.fabs(w) > fp.wLinear),
                           fp.tauRef * ca.sign(w) * (ca.fabs(w) / fp.wRef) ** fp.power_w,
                           fp.tauLinear * w / fp.wLinear)
        return super().equations() + [self.tau == tau, self.lossPower == -self.tau * self.w]


__all__ = ["FrictionParameters", "CoreParameters", "StrayLoadParameters", "BrushParameters",
           "PermanentMagnetLossParameters", "Friction"]
