"""Modelica.Mechanics.Rotational.Components: inertias, gears, springs, dampers, friction.

Angles in rad, angular velocities in rad/s, accelerations in rad/s2, torques in N.m, power
in W. Flange torques are positive when they act into the component (see ``interfaces``).
The thermal heat port of MSL's lossy components (useHeatPort) is not available; their
``lossPower`` is computed as in MSL.
"""
from __future__ import annotations

import casadi as ca

from acausal import (Component, Parameter, ParameterError, Variable, der, initial, noEvent,
                     pre, smooth)
from acausal.lang.declarations import STATE_SELECT

from .interfaces import (Flange_b, PartialCompliant, PartialCompliantWithRelativeStates,
                         PartialElementaryTwoFlangesAndSupport2, PartialFriction,
                         PartialTwoFlanges)

#: ElastoBacklash: a backlash smaller than this is treated as none (avoids chattering).
B_EPS = 1e-10


def interpolate(x, y, xi):
    """Modelica.Math.Vectors.interpolate: linear interpolation of the table (x, y) at xi.

    x strictly increasing; outside [x[1], x[n]] the first or last segment is extended
    linearly; a table of one point gives y[1]. Like any Modelica function it generates no
    events (its relations are noEvent).
    """
    n = x.numel()
    if n == 1:
        return y[0]

    def segment(i):
        return y[i] + (y[i + 1] - y[i]) * (xi - x[i]) / (x[i + 1] - x[i])

    yi = segment(0)
    for i in range(1, n - 1):
        yi = ca.if_else(noEvent(xi >= x[i]), segment(i), yi)
    return yi


class Fixed(Component):
    """Flange fixed in the housing at a given angle: flange.phi = phi0 [rad]."""
    phi0 = Parameter(0.0, unit="rad", description="Fixed offset angle of housing")
    flange = Flange_b()

    def equations(self):
        return super().equations() + [self.flange.phi == self.phi0]


class Inertia(PartialTwoFlanges):
    """1-D rotational component with inertia.

    phi = flange_a.phi = flange_b.phi [rad];  w = der(phi) [rad/s];  a = der(w) [rad/s2];
    J*a = flange_a.tau + flange_b.tau  (J [kg.m2] >= 0; MSL's start value 1 is the default).
    stateSelect is the state priority of phi and w.
    """
    J = Parameter(1.0, unit="kg.m2", min=0, description="Moment of inertia")
    stateSelect = Parameter("default", choices=STATE_SELECT,
                            description="Priority to use phi and w as states")
    a = Variable(unit="rad/s2", description="Absolute angular acceleration of component "
                                            "(= der(w))")

    def build(self):
        super().build()
        self.phi = Variable(unit="rad", state_select=self.stateSelect,
                            description="Absolute rotation angle of component")
        self.w = Variable(unit="rad/s", state_select=self.stateSelect,
                          description="Absolute angular velocity of component (= der(phi))")

    def equations(self):
        return super().equations() + [
            self.phi == self.flange_a.phi,
            self.phi == self.flange_b.phi,
            self.w == der(self.phi),
            self.a == der(self.w),
            self.J * self.a == self.flange_a.tau + self.flange_b.tau]


class IdealGear(PartialElementaryTwoFlangesAndSupport2):
    """Ideal gear without inertia.

    phi_a = flange_a.phi - phi_support, phi_b = flange_b.phi - phi_support [rad];
    phi_a = ratio*phi_b;  0 = ratio*flange_a.tau + flange_b.tau  (ratio = flange_a.phi /
    flange_b.phi, nonzero; MSL's start value 1 is the default).
    """
    ratio = Parameter(1.0, nonzero=True,
                      description="Transmission ratio (flange_a.phi/flange_b.phi)")
    phi_a = Variable(unit="rad", description="Angle between left shaft flange and support")
    phi_b = Variable(unit="rad", description="Angle between right shaft flange and support")

    def equations(self):
        return super().equations() + [
            self.phi_a == self.flange_a.phi - self.phi_support,
            self.phi_b == self.flange_b.phi - self.phi_support,
            self.phi_a == self.ratio * self.phi_b,
            0 == self.ratio * self.flange_a.tau + self.flange_b.tau]


class Spring(PartialCompliant):
    """Linear 1-D rotational spring: tau = c*(phi_rel - phi_rel0).

    c [N.m/rad] >= 0 (MSL's start value 1e5 is the default), phi_rel0 [rad] unstretched angle.
    """
    c = Parameter(1.0e5, unit="N.m/rad", min=0, description="Spring constant")
    phi_rel0 = Parameter(0.0, unit="rad", description="Unstretched spring angle")

    def equations(self):
        return super().equations() + [self.tau == self.c * (self.phi_rel - self.phi_rel0)]


class Damper(PartialCompliantWithRelativeStates):
    """Linear 1-D rotational damper: tau = d*w_rel;  lossPower = tau*w_rel [W].

    d [N.m.s/rad] >= 0 (MSL's start value 0 is the default).
    """
    d = Parameter(0.0, unit="N.m.s/rad", min=0, description="Damping constant")
    lossPower = Variable(unit="W", description="Loss power leaving component via heatPort "
                                               "(> 0, if heat is flowing out of component)")

    def equations(self):
        return super().equations() + [self.tau == self.d * self.w_rel,
                                      self.lossPower == self.tau * self.w_rel]


class SpringDamper(PartialCompliantWithRelativeStates):
    """Linear rotational spring and damper in parallel.

    tau_c = c*(phi_rel - phi_rel0), tau_d = d*w_rel, tau = tau_c + tau_d [N.m];
    lossPower = tau_d*w_rel [W];  c [N.m/rad] >= 0 (default 1e5), d [N.m.s/rad] >= 0
    (default 0), as MSL's start values.
    """
    c = Parameter(1.0e5, unit="N.m/rad", min=0, description="Spring constant")
    d = Parameter(0.0, unit="N.m.s/rad", min=0, description="Damping constant")
    phi_rel0 = Parameter(0.0, unit="rad", description="Unstretched spring angle")
    tau_c = Variable(unit="N.m", description="Spring torque")
    tau_d = Variable(unit="N.m", description="Damping torque")
    lossPower = Variable(unit="W", description="Loss power leaving component via heatPort "
                                               "(> 0, if heat is flowing out of component)")

    def equations(self):
        return super().equations() + [
            self.tau_c == self.c * (self.phi_rel - self.phi_rel0),
            self.tau_d == self.d * self.w_rel,
            self.tau == self.tau_c + self.tau_d,
            self.lossPower == self.tau_d * self.w_rel]


class ElastoBacklash(PartialCompliantWithRelativeStates):
    """Backlash in series with a linear spring and damper (backlash with elasticity).

    phi_diff = phi_rel - phi_rel0 [rad]; the backlash is bMin <= phi_diff <= bMax with
    bMax = b/2, bMin = -bMax. After initialisation:

    - tau_c = c*phi_diff if |b| <= 1e-10, else c*(phi_diff - bMax) if phi_diff > bMax,
      c*(phi_diff - bMin) if phi_diff < bMin, else 0;  tau_d = d*w_rel;
    - tau = tau_c + tau_d if |b| <= 1e-10; in contact on the bMax side
      tau = 0 if tau_c + tau_d <= 0 else tau_c + min(tau_c, tau_d) (the damper cannot pull the
      flanges apart), mirrored on the bMin side; 0 inside the backlash;
    - lossPower = the damping part of tau times w_rel [W].

    During initialisation the characteristic is replaced by a strictly increasing one
    (tau_c = c/3*phi_diff in 1.5*bMin <= phi_diff <= 1.5*bMax) so that it can be inverted.
    Entering or leaving contact (phi_diff crossing bMax or bMin) is a state event.
    c [N.m/rad] > 0 (default 1e5, MSL's start value), d [N.m.s/rad] >= 0, b [rad] >= 0.
    """
    c = Parameter(1.0e5, unit="N.m/rad", min=1e-60,
                  description="Spring constant (c > 0 required)")
    d = Parameter(0.0, unit="N.m.s/rad", min=0, description="Damping constant")
    b = Parameter(0.0, unit="rad", min=0, description="Total backlash")
    phi_rel0 = Parameter(0.0, unit="rad", description="Unstretched spring angle")
    tau_c = Variable(unit="N.m", description="Spring torque")
    tau_d = Variable(unit="N.m", description="Damping torque")
    phi_diff = Variable(unit="rad", description="phi_rel - phi_rel0")
    lossPower = Variable(unit="W", description="Loss power leaving component via heatPort "
                                               "(> 0, if heat is flowing out of component)")

    def equations(self):
        c, d, phi_diff = self.c, self.d, self.phi_diff
        tau_c, tau_d, w_rel = self.tau_c, self.tau_d, self.w_rel
        b_max = self.b / 2
        b_min = -b_max
        no_backlash = ca.fabs(self.b) <= B_EPS
        tau_c_init = ca.if_else(phi_diff > 1.5 * b_max, c * (phi_diff - b_max),
                                ca.if_else(phi_diff < 1.5 * b_min, c * (phi_diff - b_min),
                                           (c / 3) * phi_diff))
        tau_c_sim = ca.if_else(no_backlash, c * phi_diff,
                               ca.if_else(phi_diff > b_max, c * (phi_diff - b_max),
                                          ca.if_else(phi_diff < b_min, c * (phi_diff - b_min),
                                                     0)))
        tau_sim = ca.if_else(
            no_backlash, tau_c + tau_d,
            ca.if_else(phi_diff > b_max,
                       smooth(0, ca.if_else(tau_c + tau_d <= 0, 0,
                                            tau_c + ca.fmin(tau_c, tau_d))),
                       ca.if_else(phi_diff < b_min,
                                  smooth(0, ca.if_else(tau_c + tau_d >= 0, 0,
                                                       tau_c + ca.fmax(tau_c, tau_d))),
                                  0)))
        loss_sim = ca.if_else(
            no_backlash, tau_d * w_rel,
            ca.if_else(phi_diff > b_max,
                       smooth(0, ca.if_else(tau_c + tau_d <= 0, 0,
                                            ca.fmin(tau_c, tau_d) * w_rel)),
                       ca.if_else(phi_diff < b_min,
                                  smooth(0, ca.if_else(tau_c + tau_d >= 0, 0,
                                                       ca.fmax(tau_c, tau_d) * w_rel)),
                                  0)))
        return super().equations() + [
            phi_diff == self.phi_rel - self.phi_rel0,
            tau_c == ca.if_else(initial(), tau_c_init, tau_c_sim),
            tau_d == d * w_rel,
            self.tau == ca.if_else(initial(), tau_c + tau_d, tau_sim),
            self.lossPower == ca.if_else(initial(), tau_d * w_rel, loss_sim)]


class BearingFriction(PartialElementaryTwoFlangesAndSupport2, PartialFriction):
    """Coulomb friction in bearings (stick/slip, see :class:`PartialFriction`).

    phi = flange_a.phi - phi_support = flange_b.phi - phi_support [rad]; w = der(phi)
    [rad/s]; a = der(w) [rad/s2]; w_relfric = w, a_relfric = a;
    flange_a.tau + flange_b.tau - tau = 0.  tau_pos: rows [w, tau] of the sliding friction
    torque [N.m] for w [rad/s] >= 0, interpolated linearly (extrapolated beyond the table);
    tau0 = tau_pos(w=0), tau0_max = peak*tau0 (peak >= 1) is the breakaway torque.
    Friction torque: tau = sa when locked, tau_pos(w) when sliding forward, -tau_pos(-w)
    when sliding backward. lossPower = tau*w_relfric [W].
    """
    tau_pos = Parameter([[0.0, 1.0]],
                        description="Positive sliding friction characteristic [N.m] as "
                                    "function of w [rad/s] (w>=0)")
    peak = Parameter(1.0, min=1, description="Peak for maximum friction torque at w==0 "
                                             "(tau0_max = peak*tau_pos[1,2])")
    phi = Variable(unit="rad", description="Angle between shaft flanges (flange_a, flange_b) "
                                           "and support")
    tau = Variable(unit="N.m", description="Friction torque")
    w = Variable(unit="rad/s", description="Absolute angular velocity of flange_a and "
                                           "flange_b")
    a = Variable(unit="rad/s2", description="Absolute angular acceleration of flange_a and "
                                            "flange_b")
    lossPower = Variable(unit="W", description="Loss power leaving component via heatPort "
                                               "(> 0, if heat is flowing out of component)")

    def validate(self, value):
        table = value("tau_pos")
        if table.ndim != 2 or table.shape[1] != 2:
            raise ParameterError(self, "tau_pos", "must be a table with 2 columns [w, tau]",
                                 table)
        if table.shape[0] > 1 and not (table[1:, 0] > table[:-1, 0]).all():
            raise ParameterError(self, "tau_pos", "its first column (w) must be strictly "
                                                  "increasing", table[:, 0])

    def equations(self):
        x, y = self.tau_pos[:, 0], self.tau_pos[:, 1]
        forward = interpolate(x, y, self.w)
        backward = -interpolate(x, y, -self.w)
        tau = ca.if_else(self.locked, self.sa,
                         ca.if_else(self.startForward, forward,
                                    ca.if_else(self.startBackward, backward,
                                               ca.if_else(pre(self.mode) == self.Forward,
                                                          forward, backward))))
        return super().equations() + [
            self.tau0 == interpolate(x, y, 0),
            self.tau0_max == self.peak * self.tau0,
            self.free == 0,
            self.phi == self.flange_a.phi - self.phi_support,
            self.flange_b.phi == self.flange_a.phi,
            self.w == der(self.phi),
            self.a == der(self.w),
            self.w_relfric == self.w,
            self.a_relfric == self.a,
            self.flange_a.tau + self.flange_b.tau - self.tau == 0,
            self.tau == tau,
            self.lossPower == self.tau * self.w_relfric]
