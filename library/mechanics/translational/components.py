"""Modelica.Mechanics.Translational.Components: masses, springs, dampers, rods.

Positions in m, velocities in m/s, accelerations in m/s2, forces in N, power in W. Flange
forces are positive when they act into the component (see ``interfaces``). The thermal heat
port of MSL's lossy components (useHeatPort) is not available; their ``lossPower`` is
computed as in MSL.
"""
from __future__ import annotations

from acausal import Component, Parameter, Variable, der
from acausal.lang.declarations import STATE_SELECT

from .interfaces import (Flange_b, PartialCompliant, PartialCompliantWithRelativeStates,
                         PartialRigid)


class Fixed(Component):
    """Flange fixed in the housing at a given position: flange.s = s0 [m]."""
    s0 = Parameter(0.0, unit="m", description="Fixed offset position of housing")
    flange = Flange_b()

    def equations(self):
        return super().equations() + [self.flange.s == self.s0]


class Mass(PartialRigid):
    """Sliding mass with inertia, of length L [m] (default 0).

    flange_a.s = s - L/2, flange_b.s = s + L/2;  v = der(s) [m/s];  a = der(v) [m/s2];
    m*a = flange_a.f + flange_b.f  (m [kg] >= 0; MSL's start value 1 is the default).
    stateSelect is the state priority of s and v.
    """
    m = Parameter(1.0, unit="kg", min=0, description="Mass of the sliding mass")
    stateSelect = Parameter("default", choices=STATE_SELECT,
                            description="Priority to use s and v as states")
    a = Variable(0.0, unit="m/s2", description="Absolute acceleration of component")

    def declare_s(self) -> Variable:
        return super().declare_s().copy_with(start=0.0, state_select=self.stateSelect)

    def build(self):
        super().build()
        self.v = Variable(0.0, unit="m/s", state_select=self.stateSelect,
                          description="Absolute velocity of component")

    def equations(self):
        return super().equations() + [self.v == der(self.s),
                                      self.a == der(self.v),
                                      self.m * self.a == self.flange_a.f + self.flange_b.f]


class Rod(PartialRigid):
    """Rod without inertia, of length L [m]: flange_a.s = s - L/2, flange_b.s = s + L/2,
    0 = flange_a.f + flange_b.f."""

    def equations(self):
        return super().equations() + [0 == self.flange_a.f + self.flange_b.f]


class Spring(PartialCompliant):
    """Linear 1-D translational spring: f = c*(s_rel - s_rel0).

    c [N/m] >= 0 (MSL's start value 1 is the default), s_rel0 [m] unstretched length.
    """
    c = Parameter(1.0, unit="N/m", min=0, description="Spring constant")
    s_rel0 = Parameter(0.0, unit="m", description="Unstretched spring length")

    def equations(self):
        return super().equations() + [self.f == self.c * (self.s_rel - self.s_rel0)]


class Damper(PartialCompliantWithRelativeStates):
    """Linear 1-D translational damper: f = d*v_rel;  lossPower = f*v_rel [W].

    d [N.s/m] >= 0 (MSL's start value 0 is the default).
    """
    d = Parameter(0.0, unit="N.s/m", min=0, description="Damping constant")
    lossPower = Variable(unit="W", description="Loss power leaving component via heatPort "
                                               "(> 0, if heat is flowing out of component)")

    def equations(self):
        return super().equations() + [self.f == self.d * self.v_rel,
                                      self.lossPower == self.f * self.v_rel]


class SpringDamper(PartialCompliantWithRelativeStates):
    """Linear translational spring and damper in parallel.

    f_c = c*(s_rel - s_rel0), f_d = d*v_rel, f = f_c + f_d [N]; lossPower = f_d*v_rel [W].
    c [N/m] >= 0, d [N.s/m] >= 0 (defaults 1 and 1, MSL's start values).
    """
    c = Parameter(1.0, unit="N/m", min=0, description="Spring constant")
    d = Parameter(1.0, unit="N.s/m", min=0, description="Damping constant")
    s_rel0 = Parameter(0.0, unit="m", description="Unstretched spring length")
    f_c = Variable(unit="N", description="Spring force")
    f_d = Variable(unit="N", description="Damping force")
    lossPower = Variable(unit="W", description="Loss power leaving component via heatPort "
                                               "(> 0, if heat is flowing out of component)")

    def equations(self):
        return super().equations() + [self.f_c == self.c * (self.s_rel - self.s_rel0),
                                      self.f_d == self.d * self.v_rel,
                                      self.f == self.f_c + self.f_d,
                                      self.lossPower == self.f_d * self.v_rel]
