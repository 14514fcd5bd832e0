"""Modelica.Mechanics.Rotational.Sources: torques and prescribed motion of a flange.

Every source acts between its flange and its support (``useSupport=False``: the support is
the fixed ground). Angles in rad, angular velocities in rad/s, accelerations in rad/s2,
torques in N.m, frequencies in Hz.
"""
from __future__ import annotations

import math

from acausal import (Parameter, RealInput, Variable, der, if_else, smooth, time)

from .interfaces import EPS, PartialElementaryOneFlangeAndSupport2, PartialTorque

#: Coefficients of the critically damped 2nd-order Bessel filter of Position (s and s^2).
BESSEL_AF, BESSEL_BF = 1.3617, 0.6180


def _exact_and_f_crit():
    """The parameters exact and f_crit of Position and Speed (here and in Translational)."""
    return (Parameter(False, description="Is true/false for exact treatment/filtering of the "
                                         "input signal, respectively"),
            Parameter(50.0, unit="Hz", description="If exact=false, critical frequency of "
                                                   "filter to filter input signal"))


def _position_filter(q, w, a, q_ref, f_crit):
    """Position with exact=false: the reference q_ref through the critically damped
    2nd-order Bessel filter, w = der(q), a = der(w),
    a = ((q_ref - q)*w_crit - af*w)*(w_crit/bf), w_crit = 2*pi*f_crit [rad/s]."""
    w_crit = 2 * math.pi * f_crit
    return [w == der(q), a == der(w),
            a == ((q_ref - q) * w_crit - BESSEL_AF * w) * (w_crit / BESSEL_BF)]


def _speed_filter(w, a, w_ref, f_crit):
    """Speed with exact=false: the first-order filter a = der(w),
    a = (w_ref - w)*w_crit, w_crit = 2*pi*f_crit [rad/s]."""
    return [a == der(w), a == (w_ref - w) * (2 * math.pi * f_crit)]


class Torque(PartialElementaryOneFlangeAndSupport2):
    """Input signal acting as external torque on a flange: flange.tau = -tau [N.m]."""
    tau = RealInput(unit="N.m", description="Accelerating torque acting at flange "
                                            "(= -flange.tau)")

    def equations(self):
        return super().equations() + [self.flange.tau == -self.tau]


class ConstantTorque(PartialTorque):
    """Constant torque, independent of speed: tau = -flange.tau = tau_constant [N.m].

    w = der(phi) [rad/s]. A negative tau_constant acts as a load in the positive direction.
    """
    tau_constant = Parameter(unit="N.m", description="Constant torque (if negative, torque is "
                                                     "acting as load in positive direction of "
                                                     "rotation)")
    w = Variable(unit="rad/s", description="Angular velocity of flange with respect to support "
                                           "(= der(phi))")
    tau = Variable(unit="N.m", description="Accelerating torque acting at flange "
                                           "(= -flange.tau)")

    def equations(self):
        return super().equations() + [self.w == der(self.phi),
                                      self.tau == -self.flange.tau,
                                      self.tau == self.tau_constant]


class TorqueStep(PartialTorque):
    """Torque step: tau = -flange.tau = offsetTorque + (0 if time < startTime else stepTorque).

    stepTorque, offsetTorque [N.m] (defaults 1 and 0, MSL's start values), startTime [s].
    The step is a time event.
    """
    stepTorque = Parameter(1.0, unit="N.m", description="Height of torque step (if negative, "
                                                        "torque is acting as load)")
    offsetTorque = Parameter(0.0, unit="N.m", description="Offset of torque")
    startTime = Parameter(0.0, unit="s", description="Torque = offset for time < startTime")
    tau = Variable(unit="N.m", description="Accelerating torque acting at flange "
                                           "(= -flange.tau)")

    def equations(self):
        return super().equations() + [
            self.tau == -self.flange.tau,
            self.tau == self.offsetTorque + if_else(time < self.startTime, 0, self.stepTorque)]


class QuadraticSpeedDependentTorque(PartialTorque):
    """Torque quadratic in the speed: tau = -flange.tau = tau_nominal*(w/w_nominal)^2.

    w = der(phi) [rad/s]. TorqueDirection=True: the same torque direction for both directions
    of rotation; False: tau = tau_nominal*sign(w)*(w/w_nominal)^2 (no event, smooth(1)).
    tau_nominal [N.m], w_nominal [rad/s] > 0.
    """
    tau_nominal = Parameter(unit="N.m", description="Nominal torque (if negative, torque is "
                                                    "acting as load in positive direction of "
                                                    "rotation)")
    TorqueDirection = Parameter(True, description="Same direction of torque in both directions "
                                                  "of rotation")
    w_nominal = Parameter(unit="rad/s", min=EPS, description="Nominal speed")
    w = Variable(unit="rad/s", description="Angular velocity of flange with respect to support "
                                           "(= der(phi))")
    tau = Variable(unit="N.m", description="Accelerating torque acting at flange "
                                           "(= -flange.tau)")

    def equations(self):
        q = (self.w / self.w_nominal) ** 2
        law = q if self.TorqueDirection else smooth(1, if_else(self.w >= 0, q, -q))
        return super().equations() + [self.w == der(self.phi),
                                      self.tau == -self.flange.tau,
                                      self.tau == self.tau_nominal * law]


class Position(PartialElementaryOneFlangeAndSupport2):
    """Forced movement of a flange according to a reference angle phi_ref [rad].

    phi = flange.phi - phi_support. exact=True: phi = phi_ref (phi_ref must be differentiable
    twice; w and a are 0 as dummies). exact=False: phi_ref is filtered by a critically damped
    2nd-order Bessel filter with cut-off f_crit [Hz] (w_crit = 2*pi*f_crit):
    w = der(phi), a = der(w), a = ((phi_ref - phi)*w_crit - af*w)*(w_crit/bf), af = 1.3617,
    bf = 0.6180; it starts at phi = phi_ref.
    """
    exact, f_crit = _exact_and_f_crit()
    phi_ref = RealInput(unit="rad", description="Reference angle of flange with respect to "
                                                "support as input signal")
    a = Variable(0.0, unit="rad/s2", description="If exact=false, Angular acceleration of "
                                                 "flange with respect to support else dummy")

    def build(self):
        super().build()
        select = "default" if self.exact else "prefer"
        self.phi = Variable(unit="rad", state_select=select,
                            description="Rotation angle of flange with respect to support")
        self.w = Variable(0.0, unit="rad/s", state_select=select,
                          description="If exact=false, Angular velocity of flange with "
                                      "respect to support else dummy")

    def initial_equations(self):
        return super().initial_equations() + ([] if self.exact else
                                              [self.phi == self.phi_ref])

    def equations(self):
        eqs = [self.phi == self.flange.phi - self.phi_support]
        if self.exact:
            eqs += [self.phi == self.phi_ref, self.w == 0, self.a == 0]
        else:
            eqs += _position_filter(self.phi, self.w, self.a, self.phi_ref, self.f_crit)
        return super().equations() + eqs


class Speed(PartialElementaryOneFlangeAndSupport2):
    """Forced movement of a flange according to a reference angular velocity w_ref [rad/s].

    phi = flange.phi - phi_support [rad] (start 0, fixed), w = der(phi). exact=True:
    w = w_ref (a = 0 as dummy). exact=False: first-order filter a = der(w),
    a = (w_ref - w)*w_crit with w_crit = 2*pi*f_crit (f_crit [Hz]); it starts at w = w_ref.
    """
    exact, f_crit = _exact_and_f_crit()
    w_ref = RealInput(unit="rad/s", description="Reference angular velocity of flange with "
                                                "respect to support as input signal")
    phi = Variable(0.0, fixed=True, unit="rad", state_select="prefer",
                   description="Rotation angle of flange with respect to support")
    a = Variable(unit="rad/s2", description="If exact=false, angular acceleration of flange "
                                            "with respect to support else dummy")

    def build(self):
        super().build()
        self.w = Variable(unit="rad/s", state_select="default" if self.exact else "prefer",
                          description="Angular velocity of flange with respect to support")

    def initial_equations(self):
        return super().initial_equations() + ([] if self.exact else [self.w == self.w_ref])

    def equations(self):
        eqs = [self.phi == self.flange.phi - self.phi_support, self.w == der(self.phi)]
        if self.exact:
            eqs += [self.w == self.w_ref, self.a == 0]
        else:
            eqs += _speed_filter(self.w, self.a, self.w_ref, self.f_crit)
        return super().equations() + eqs


class Accelerate(PartialElementaryOneFlangeAndSupport2):
    """Forced movement of a flange according to an angular acceleration a_ref [rad/s2].

    phi = flange.phi - phi_support [rad], w = der(phi) [rad/s], a = der(w) = a_ref; phi and w
    start at 0 (fixed). MSL's Accelerate has no exact/filter option: a_ref is integrated.
    """
    a_ref = RealInput(unit="rad/s2", description="Absolute angular acceleration of flange with "
                                                 "respect to support as input signal")
    phi = Variable(0.0, fixed=True, unit="rad", state_select="prefer",
                   description="Rotation angle of flange with respect to support")
    w = Variable(0.0, fixed=True, unit="rad/s", state_select="prefer",
                 description="Angular velocity of flange with respect to support")
    a = Variable(unit="rad/s2", description="Angular acceleration of flange with respect to "
                                            "support")

    def equations(self):
        return super().equations() + [self.phi == self.flange.phi - self.phi_support,
                                      self.w == der(self.phi),
                                      self.a == der(self.w),
                                      self.a == self.a_ref]
