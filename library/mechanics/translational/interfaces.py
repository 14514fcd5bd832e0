"""Modelica.Mechanics.Translational.Interfaces: flanges and partial models of 1-D translation.

Sign conventions (as MSL): a flange carries the absolute position ``s`` [m] (potential) and
the cut force ``f`` [N] (flow), positive when it acts *into* the component. Components with
``useSupport=False`` are grounded internally (support position ``s_support = 0``).
"""
from __future__ import annotations

from acausal import Component, Connector, Flow, Parameter, Potential, Variable, der
from acausal.lang.declarations import STATE_SELECT


class Flange(Connector):
    """One-dimensional translational flange: position s [m], cut force f [N] (flow)."""
    s = Potential(unit="m", description="Absolute position of flange")
    f = Flow(unit="N", description="Cut force directed into flange")


class Flange_a(Flange):
    """Left translational flange (flange axis directed into the cut plane)."""


class Flange_b(Flange):
    """Right translational flange (flange axis directed out of the cut plane)."""


class Support(Flange):
    """Support (housing) flange of a one-dimensional translational component."""


class PartialTwoFlanges(Component):
    """A component with two translational flanges, flange_a (left) and flange_b (right)."""
    flange_a = Flange_a()
    flange_b = Flange_b()


class PartialRigid(PartialTwoFlanges):
    """Rigid connection of two flanges of a component of length L [m].

    flange_a.s = s - L/2;  flange_b.s = s + L/2  (s [m]: position of the centre).
    """
    L = Parameter(0.0, unit="m", description="Length of component, from left flange to right "
                                             "flange (= flange_b.s - flange_a.s)")

    def build(self):
        super().build()
        self.s = self.declare_s()

    def declare_s(self) -> Variable:
        """The declaration of s; a subclass adds its start value or state priority."""
        return Variable(unit="m", description="Absolute position of center of component "
                                              "(s = flange_a.s + L/2 = flange_b.s - L/2)")

    def equations(self):
        return super().equations() + [self.flange_a.s == self.s - self.L / 2,
                                      self.flange_b.s == self.s + self.L / 2]


class PartialCompliant(PartialTwoFlanges):
    """Compliant connection of two flanges.

    s_rel = flange_b.s - flange_a.s [m];  flange_b.f = f;  flange_a.f = -f  (f [N]: force
    between the flanges, positive in the direction of the flange axis).
    """
    s_rel = Variable(0.0, unit="m", description="Relative distance (= flange_b.s - flange_a.s)")
    f = Variable(unit="N", description="Force between flanges (positive in direction of "
                                       "flange axis R)")

    def equations(self):
        return super().equations() + [self.s_rel == self.flange_b.s - self.flange_a.s,
                                      self.flange_b.f == self.f,
                                      self.flange_a.f == -self.f]


class PartialCompliantWithRelativeStates(PartialTwoFlanges):
    """Compliant connection whose relative position and velocity are the preferred states.

    s_rel = flange_b.s - flange_a.s [m];  v_rel = der(s_rel) [m/s];  flange_b.f = f;
    flange_a.f = -f [N]. stateSelect (default "prefer") is the state priority of s_rel and
    v_rel; s_nominal [m] the nominal value of s_rel.
    """
    stateSelect = Parameter("prefer", choices=STATE_SELECT,
                            description="Priority to use s_rel and v_rel as states")
    s_nominal = Parameter(1e-4, unit="m", description="Nominal value of s_rel (used for "
                                                      "scaling)")
    f = Variable(unit="N", description="Forces between flanges (= flange_b.f)")

    def build(self):
        super().build()
        self.s_rel = Variable(0.0, unit="m", state_select=self.stateSelect,
                              nominal=self.s_nominal,
                              description="Relative distance (= flange_b.s - flange_a.s)")
        self.v_rel = Variable(0.0, unit="m/s", state_select=self.stateSelect,
                              description="Relative velocity (= der(s_rel))")

    def equations(self):
        return super().equations() + [self.s_rel == self.flange_b.s - self.flange_a.s,
                                      self.v_rel == der(self.s_rel),
                                      self.flange_b.f == self.f,
                                      self.flange_a.f == -self.f]


class PartialElementaryOneFlangeAndSupport2(Component):
    """One flange and a conditional support, for components written with equations.

    s = flange.s - s_support [m] (distance between flange and support). useSupport=True: the
    connector ``support`` exists with support.s = s_support and support.f = -flange.f;
    useSupport=False: s_support = 0 (grounded internally).
    """
    useSupport = Parameter(False, description="= true, if support flange enabled, otherwise "
                                              "implicitly grounded")
    flange = Flange_b()
    s_support = Variable(unit="m", description="Absolute position of support flange")

    def build(self):
        super().build()
        self.s = self.declare_s()
        if self.useSupport:
            self.support = Support(s=self.s_support, f=-self.flange.f)

    def declare_s(self) -> Variable:
        """The declaration of s; a subclass adds its start value or state priority."""
        return Variable(unit="m", description="Distance between flange and support "
                                              "(= flange.s - support.s)")

    def equations(self):
        return super().equations() + [self.s == self.flange.s - self.s_support] + (
            [] if self.useSupport else [self.s_support == 0])


class PartialElementaryTwoFlangesAndSupport2(PartialTwoFlanges):
    """Two flanges and a conditional support, for components written with equations.

    s_a = flange_a.s - s_support, s_b = flange_b.s - s_support [m]. useSupport=True:
    support.s = s_support, support.f = -flange_a.f - flange_b.f; useSupport=False:
    s_support = 0 (grounded internally).
    """
    useSupport = Parameter(False, description="= true, if support flange enabled, otherwise "
                                              "implicitly grounded")
    s_a = Variable(unit="m", description="Distance between left flange and support")
    s_b = Variable(unit="m", description="Distance between right flange and support")
    s_support = Variable(unit="m", description="Absolute position of support flange")

    def build(self):
        super().build()
        if self.useSupport:
            self.support = Support(s=self.s_support, f=-self.flange_a.f - self.flange_b.f)

    def equations(self):
        return super().equations() + [self.s_a == self.flange_a.s - self.s_support,
                                      self.s_b == self.flange_b.s - self.s_support] + (
            [] if self.useSupport else [self.s_support == 0])


class PartialForce(PartialElementaryOneFlangeAndSupport2):
    """A force acting at the flange: f = flange.f [N]."""
    f = Variable(unit="N", description="Accelerating force acting at flange (= flange.f)")

    def equations(self):
        return super().equations() + [self.f == self.flange.f]


class PartialAbsoluteSensor(Component):
    """Measures one absolute flange quantity; the sensor takes no force (0 = flange.f)."""
    flange = Flange_a()

    def equations(self):
        return super().equations() + [0 == self.flange.f]


class PartialRelativeSensor(PartialTwoFlanges):
    """Measures one relative quantity between two flanges: 0 = flange_a.f + flange_b.f."""

    def equations(self):
        return super().equations() + [0 == self.flange_a.f + self.flange_b.f]
