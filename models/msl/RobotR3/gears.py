"""Utilities.GearType1 and GearType2: the gearboxes of the r3 joints."""
from __future__ import annotations

import casadi as ca

from acausal import Parameter, Variable, connect, der
from acausal.library.mechanics.rotational.components import (BearingFriction, IdealGear,
                                                             SpringDamper)
from acausal.library.mechanics.rotational.interfaces import PartialTwoFlanges


def _friction_table(Rv0, Rv1):
    """MSL's tau_pos = [0, Rv0; 1, Rv0 + Rv1]: Rv0 [N.m] at rest, slope Rv1 [N.m.s/rad]."""
    return ca.vertcat(ca.horzcat(0, Rv0), ca.horzcat(1, Rv0 + Rv1))


class GearType1(PartialTwoFlanges):
    """Motor inertia and gearbox model for r3 joints 1, 2, 3.

    flange_a (motor side) -- bearingFriction -- spring (SpringDamper c [N.m/rad],
    d [N.m.s/rad], the gear elasticity) -- gear (IdealGear, ratio i) -- flange_b (joint side).
    The bearing friction acts on the motor side: tau_pos = [0, Rv0; 1, Rv0 + Rv1], i.e.
    Rv0 + Rv1*|w| [N.m] while sliding and at most Rv0 when stuck (MSL does not pass ``peak``
    to it here). a_rel = der(spring.w_rel) [rad/s2]. Initially the spring is at rest:
    spring.w_rel = 0 and a_rel = 0.
    """
    i = Parameter(-105.0, description="Gear ratio")
    c = Parameter(43.0, unit="N.m/rad", description="Spring constant")
    d = Parameter(0.005, unit="N.m.s/rad", description="Damper constant")
    Rv0 = Parameter(0.4, unit="N.m", description="Viscous friction torque at zero velocity")
    Rv1 = Parameter(0.13 / 160, unit="N.m.s/rad",
                    description="Viscous friction coefficient (R=Rv0+Rv1*abs(qd))")
    peak = Parameter(1.0, description="Maximum static friction torque is peak*Rv0 (peak >= 1)")
    a_rel = Variable(unit="rad/s2", description="Relative angular acceleration of spring")

    def build(self):
        self.gear = IdealGear(ratio=self.i, useSupport=False)
        self.spring = SpringDamper(c=self.c, d=self.d)
        self.bearingFriction = BearingFriction(tau_pos=_friction_table(self.Rv0, self.Rv1),
                                               useSupport=False)
        connect(self.spring.flange_b, self.gear.flange_a)
        connect(self.bearingFriction.flange_b, self.spring.flange_a)
        connect(self.gear.flange_b, self.flange_b)
        connect(self.bearingFriction.flange_a, self.flange_a)

    def equations(self):
        return [self.a_rel == der(self.spring.w_rel)]

    def initial_equations(self):
        return [self.spring.w_rel == 0, self.a_rel == 0]


class GearType2(PartialTwoFlanges):
    """Motor inertia and gearbox model for r3 joints 4, 5, 6 (elasticity neglected).

    flange_a -- gear (IdealGear, ratio i) -- bearingFriction (tau_pos = [0, Rv0; 1, Rv0 +
    Rv1], breakaway torque peak*Rv0) -- flange_b.
    """
    i = Parameter(-99.0, description="Gear ratio")
    Rv0 = Parameter(21.8, unit="N.m", description="Viscous friction torque at zero velocity")
    Rv1 = Parameter(9.8, unit="N.m.s/rad",
                    description="Viscous friction coefficient (R=Rv0+Rv1*abs(qd))")
    peak = Parameter(26.7 / 21.8,
                     description="Maximum static friction torque is peak*Rv0 (peak >= 1)")

    def build(self):
        self.gear = IdealGear(ratio=self.i, useSupport=False)
        self.bearingFriction = BearingFriction(tau_pos=_friction_table(self.Rv0, self.Rv1),
                                               peak=self.peak, useSupport=False)
        connect(self.gear.flange_b, self.bearingFriction.flange_a)
        connect(self.bearingFriction.flange_b, self.flange_b)
        connect(self.gear.flange_a, self.flange_a)
