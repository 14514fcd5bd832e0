"""Modelica.Electrical.Analog.Ideal: ideal switching elements, ideal OpAmps, the ideal
transformer, short and idle branches.

Switching elements use MSL's piecewise linear characteristic with the auxiliary variable
``s`` (see ``interfaces.IdealSwitch`` and ``interfaces.IdealSemiconductor``): their state
``off`` changes at events (``s < 0`` crossing zero, or a Boolean control signal).
"""
from __future__ import annotations

import casadi as ca

from acausal import (BooleanInput, Component, Parameter, ParameterError, Variable, der,
                     logical_and, logical_not, logical_or, pre, smooth)

from .interfaces import (IdealSemiconductor, IdealSwitch, NegativePin, OnePort, Pin,
                         PositivePin, TwoPort, _OpAmpWithSupply)


class IdealDiode(IdealSemiconductor):
    """Ideal diode: off = s < 0 (blocking below the knee, conducting above).

    Conducting: v = Ron*s + Vknee, i = s + Goff*Vknee; blocking: v = s + Vknee,
    i = Goff*(s + Vknee) = Goff*v. Each change of state is a state event.
    """

    def equations(self):
        return super().equations() + [self.off == (self.s < 0)]


class IdealThyristor(IdealSemiconductor):
    """Ideal thyristor: off = s < 0 or (pre(off) and not fire).

    It starts conducting when fired (``fire`` true) with forward voltage, and stays on until
    the current reverses (s < 0).
    """
    fire = BooleanInput(description="Gate: fires the thyristor when true")

    def equations(self):
        return super().equations() + [
            self.off == logical_or(self.s < 0, logical_and(pre(self.off),
                                                           logical_not(self.fire)))]


class IdealGTOThyristor(IdealSemiconductor):
    """Ideal GTO thyristor: off = s < 0 or not fire (turned off by the gate as well)."""
    fire = BooleanInput(description="Gate: conducting while true (and forward biased)")

    def equations(self):
        return super().equations() + [self.off == logical_or(self.s < 0,
                                                             logical_not(self.fire))]


class IdealOpeningSwitch(IdealSwitch):
    """Ideal opener: off = control (open while the Boolean input ``control`` is true)."""
    control = BooleanInput(description="true => switch open, false => p--n connected")

    def equations(self):
        return super().equations() + [self.off == self.control]


class IdealClosingSwitch(IdealSwitch):
    """Ideal closer: off = not control (closed while the Boolean input ``control`` is true)."""
    control = BooleanInput(description="true => p--n connected, false => switch open")

    def equations(self):
        return super().equations() + [self.off == logical_not(self.control)]


class ControlledIdealOpeningSwitch(IdealSwitch):
    """Opener controlled by the potential of the pin ``control``: off = control.v > level
    [V] (state event); control.i = 0."""
    level = Parameter(0.5, unit="V", description="Switch level")
    control = Pin()

    def equations(self):
        return super().equations() + [self.off == (self.control.v > self.level),
                                      self.control.i == 0]


class ControlledIdealClosingSwitch(IdealSwitch):
    """Closer controlled by the potential of the pin ``control``: off = control.v < level
    [V] (state event); control.i = 0."""
    level = Parameter(0.5, unit="V", description="Switch level")
    control = Pin()

    def equations(self):
        return super().equations() + [self.off == (self.control.v < self.level),
                                      self.control.i == 0]


class IdealOpAmp(Component):
    """Ideal operational amplifier (nullator-norator pair) with two ports.

    Left port (p1, n1): v1 = p1.v - n1.v = 0 and i1 = p1.i = 0 (nullator); right port
    (p2, n2): v2 and i2 are whatever the circuit needs (norator); 0 = p1.i + n1.i,
    0 = p2.i + n2.i. Only usable with feedback that fixes v2.
    """
    v1 = Variable(unit="V", description="Voltage drop over the left port")
    v2 = Variable(unit="V", description="Voltage drop over the right port")
    i1 = Variable(unit="A", description="Current flowing from pos. to neg. pin of the left "
                                        "port")
    i2 = Variable(unit="A", description="Current flowing from pos. to neg. pin of the right "
                                        "port")
    p1 = PositivePin()
    n1 = NegativePin()
    p2 = PositivePin()
    n2 = NegativePin()

    def equations(self):
        return [self.v1 == self.p1.v - self.n1.v,
                self.v2 == self.p2.v - self.n2.v,
                0 == self.p1.i + self.n1.i,
                0 == self.p2.i + self.n2.i,
                self.i1 == self.p1.i,
                self.i2 == self.p2.i,
                self.v1 == 0,
                self.i1 == 0]


class IdealOpAmp3Pin(Component):
    """Ideal operational amplifier with three pins (output referred to ground).

    in_p.v = in_n.v;  in_p.i = 0;  in_n.i = 0 [A]; the output pin ``out`` supplies the current
    and voltage the feedback network needs (norator).
    """
    in_p = PositivePin()
    in_n = NegativePin()
    out = PositivePin()

    def equations(self):
        return [self.in_p.v == self.in_n.v, self.in_p.i == 0, self.in_n.i == 0]


class IdealOpAmpLimited(_OpAmpWithSupply):
    """Ideal operational amplifier whose output is limited by the supply pins VMax, VMin.

    in_p.i = in_n.i = VMax.i = VMin.i = 0;  vin = in_p.v - in_n.v [V];
    vin = (s + 1 if s < -1, s - 1 if s > 1, else 0)*1 V;
    out.v = VMin.v if s < -1, VMax.v if s > 1, else (VMax.v - VMin.v)*s/2 + (VMax.v +
    VMin.v)/2  (s [1] the position on the characteristic; smooth(0, ..): no events).
    """
    s = Variable(0.0, unit="1", description="Auxiliary variable")

    def equations(self):
        s = self.s
        return super().equations() + [
            self.in_p.v - self.in_n.v == smooth(0, ca.if_else(
                s < -1, s + 1, ca.if_else(s > 1, s - 1, 0))),
            self.out.v == smooth(0, ca.if_else(
                s < -1, self.VMin.v, ca.if_else(
                    s > 1, self.VMax.v,
                    (self.VMax.v - self.VMin.v) * s / 2 + (self.VMax.v + self.VMin.v) / 2)))]


class IdealTransformer(TwoPort):
    """Ideal transformer core, with or without magnetization.

    v1 = n*v2 (n the turns ratio primary:secondary, nonzero);  im1 = i1 + i2/n [A];
    considerMagnetization: psim1 = Lm1*im1 [Wb], v1 = der(psim1) (Lm1 [H] > 0);
    otherwise psim1 = 0 and im1 = 0 (i1 = -i2/n).
    """
    n = Parameter(1.0, description="Turns ratio primary:secondary voltage")
    considerMagnetization = Parameter(False, description="Choice of considering magnetization")
    Lm1 = Parameter(1.0, unit="H", description="Magnetization inductance w.r.t. primary side")
    im1 = Variable(unit="A", description="Magnetization current w.r.t. primary side")
    psim1 = Variable(unit="Wb", description="Magnetic flux w.r.t. primary side")

    def validate(self, value):
        if value("n") == 0:
            raise ParameterError(self, "n", "must not be zero (im1 = i1 + i2/n)", value("n"))
        if self.considerMagnetization and not value("Lm1") > 0:
            raise ParameterError(self, "Lm1", "must be > 0 with considerMagnetization",
                                 value("Lm1"))

    def equations(self):
        eqs = [self.im1 == self.i1 + self.i2 / self.n, self.v1 == self.n * self.v2]
        if self.considerMagnetization:
            eqs += [self.psim1 == self.Lm1 * self.im1, self.v1 == der(self.psim1)]
        else:
            eqs += [self.psim1 == 0, self.im1 == 0]
        return super().equations() + eqs


class Short(OnePort):
    """Short-cut branch: v = 0."""

    def equations(self):
        return super().equations() + [self.v == 0]


class Idle(OnePort):
    """Idle (open) branch: i = 0."""

    def equations(self):
        return super().equations() + [self.i == 0]


__all__ = ["IdealDiode", "IdealThyristor", "IdealGTOThyristor", "IdealOpeningSwitch",
           "IdealClosingSwitch", "ControlledIdealOpeningSwitch", "ControlledIdealClosingSwitch",
           "IdealOpAmp", "IdealOpAmp3Pin", "IdealOpAmpLimited", "IdealTransformer", "Short",
           "Idle"]
