"""Modelica.Mechanics.Rotational.Interfaces: flanges and partial models of 1-D rotation.

Sign conventions (as MSL): a flange carries the absolute angle ``phi`` [rad] (potential) and
the cut torque ``tau`` [N.m] (flow), positive when it acts *into* the component. A support
flange is the housing the component is mounted on; components with ``useSupport=False`` are
grounded internally (support angle ``phi_support = 0`` and the reaction torque goes to the
ground).
"""
from __future__ import annotations

import casadi as ca

from acausal import (Boolean, Component, Connector, Flow, Integer, Parameter, Potential,
                     Variable, der, initial, logical_and, logical_not, logical_or, pre)
from acausal.lang.declarations import STATE_SELECT

#: Modelica.Constants.eps: the smallest relative difference that is significant.
EPS = 1e-15


class Flange(Connector):
    """One-dimensional rotational flange: angle phi [rad], cut torque tau [N.m] (flow)."""
    phi = Potential(unit="rad", description="Absolute rotation angle of flange")
    tau = Flow(unit="N.m", description="Cut torque in the flange")


class Flange_a(Flange):
    """Rotational flange of a shaft (filled circle icon in MSL)."""


class Flange_b(Flange):
    """Rotational flange of a shaft (non-filled circle icon in MSL)."""


class Support(Flange):
    """Support (housing) flange of a one-dimensional rotational shaft."""


class PartialTwoFlanges(Component):
    """A component with two rotational flanges, flange_a (left) and flange_b (right)."""
    flange_a = Flange_a()
    flange_b = Flange_b()


class PartialCompliant(PartialTwoFlanges):
    """Compliant connection of two flanges.

    phi_rel = flange_b.phi - flange_a.phi [rad];  flange_b.tau = tau;  flange_a.tau = -tau
    (tau [N.m]: torque between the flanges).
    """
    phi_rel = Variable(0.0, unit="rad",
                       description="Relative rotation angle (= flange_b.phi - flange_a.phi)")
    tau = Variable(unit="N.m", description="Torque between flanges (= flange_b.tau)")

    def equations(self):
        return super().equations() + [self.phi_rel == self.flange_b.phi - self.flange_a.phi,
                                      self.flange_b.tau == self.tau,
                                      self.flange_a.tau == -self.tau]


class PartialCompliantWithRelativeStates(PartialTwoFlanges):
    """Compliant connection whose relative angle and speed are the preferred states.

    phi_rel = flange_b.phi - flange_a.phi [rad];  w_rel = der(phi_rel) [rad/s];
    a_rel = der(w_rel) [rad/s2];  flange_b.tau = tau;  flange_a.tau = -tau [N.m].
    stateSelect (default "prefer") is the state priority of phi_rel and w_rel; phi_nominal
    [rad] is the nominal value of phi_rel (1 if phi_nominal < eps).
    """
    phi_nominal = Parameter(1e-4, unit="rad", min=0.0,
                            description="Nominal value of phi_rel (used for scaling)")
    stateSelect = Parameter("prefer", choices=STATE_SELECT,
                            description="Priority to use phi_rel and w_rel as states")
    a_rel = Variable(0.0, unit="rad/s2",
                     description="Relative angular acceleration (= der(w_rel))")
    tau = Variable(unit="N.m", description="Torque between flanges (= flange_b.tau)")

    def build(self):
        super().build()
        self.phi_rel = Variable(
            0.0, unit="rad", state_select=self.stateSelect,
            nominal=ca.if_else(self.phi_nominal >= EPS, self.phi_nominal, 1.0),
            description="Relative rotation angle (= flange_b.phi - flange_a.phi)")
        self.w_rel = Variable(0.0, unit="rad/s", state_select=self.stateSelect,
                              description="Relative angular velocity (= der(phi_rel))")

    def equations(self):
        return super().equations() + [self.phi_rel == self.flange_b.phi - self.flange_a.phi,
                                      self.w_rel == der(self.phi_rel),
                                      self.a_rel == der(self.w_rel),
                                      self.flange_b.tau == self.tau,
                                      self.flange_a.tau == -self.tau]


class PartialElementaryOneFlangeAndSupport2(Component):
    """One flange and a conditional support, for components written with equations.

    useSupport=True: the connector ``support`` exists, support.phi = phi_support and
    support.tau = -flange.tau (the reaction torque). useSupport=False: no support connector,
    phi_support = 0 (grounded internally). phi_support [rad] is the absolute support angle.
    """
    useSupport = Parameter(False, description="= true, if support flange enabled, otherwise "
                                              "implicitly grounded")
    flange = Flange_b()
    phi_support = Variable(unit="rad", description="Absolute angle of support flange")

    def build(self):
        super().build()
        if self.useSupport:
            self.support = Support(phi=self.phi_support, tau=-self.flange.tau)

    def equations(self):
        return super().equations() + ([] if self.useSupport else [self.phi_support == 0])


class PartialElementaryTwoFlangesAndSupport2(PartialTwoFlanges):
    """Two flanges and a conditional support, for components written with equations.

    useSupport=True: support.phi = phi_support, support.tau = -flange_a.tau - flange_b.tau.
    useSupport=False: phi_support = 0 [rad] (grounded internally).
    """
    useSupport = Parameter(False, description="= true, if support flange enabled, otherwise "
                                              "implicitly grounded")
    phi_support = Variable(unit="rad", description="Absolute angle of support flange")

    def build(self):
        super().build()
        if self.useSupport:
            self.support = Support(phi=self.phi_support,
                                   tau=-self.flange_a.tau - self.flange_b.tau)

    def equations(self):
        return super().equations() + ([] if self.useSupport else [self.phi_support == 0])


class PartialTorque(PartialElementaryOneFlangeAndSupport2):
    """A torque acting at the flange: phi = flange.phi - phi_support [rad]."""
    phi = Variable(unit="rad",
                   description="Angle of flange with respect to support (= flange.phi - "
                               "support.phi)")

    def equations(self):
        return super().equations() + [self.phi == self.flange.phi - self.phi_support]


class PartialAbsoluteSensor(Component):
    """Measures one absolute flange quantity; the sensor takes no torque (0 = flange.tau)."""
    flange = Flange_a()

    def equations(self):
        return super().equations() + [0 == self.flange.tau]


class PartialRelativeSensor(PartialTwoFlanges):
    """Measures one relative quantity between two flanges: 0 = flange_a.tau + flange_b.tau."""

    def equations(self):
        return super().equations() + [0 == self.flange_a.tau + self.flange_b.tau]


class PartialFriction(Component):
    """Coulomb friction: MSL's stick/slip state machine (subclasses define the kinematics).

    A subclass defines w_relfric [rad/s] and a_relfric [rad/s2] (relative speed and
    acceleration of the friction surfaces), tau0 [N.m] (friction torque at w_relfric = 0 when
    sliding), tau0_max [N.m] (maximum torque when stuck), ``free`` (element inactive) and the
    friction torque from the path parameter ``sa``. This class states, with pre() the values
    before the current event:

    - startForward = pre(mode) == Stuck and (sa > tau0_max or pre(startForward) and
      sa > tau0) or pre(mode) == Backward and w_relfric > w_small or initial() and
      w_relfric > 0; startBackward mirrored;
    - locked = not free and not (pre(mode) == Forward or startForward or
      pre(mode) == Backward or startBackward);
    - a_relfric = 0 if locked, sa if free, sa -/+ tau0_max when starting forward/backward,
      otherwise sa - tau0_max if pre(mode) == Forward else sa + tau0_max
      (sa is the friction torque [N.m] while locked, the acceleration [rad/s2] plus or minus
      tau0_max while sliding);
    - mode = Free if free, else Forward if (pre(mode) in (Forward, Free) or startForward) and
      w_relfric > 0, else Backward if (pre(mode) in (Backward, Free) or startBackward) and
      w_relfric < 0, else Stuck.

    w_small [rad/s] is the relative speed treated as near zero after a reinit of the speed.
    """
    Unknown, Free, Forward, Stuck, Backward = 3, 2, 1, 0, -1

    w_small = Parameter(1.0e10, unit="rad/s",
                        description="Relative angular velocity near to zero if jumps due to a "
                                    "reinit(..) of the velocity can occur (set to low value "
                                    "only if such impulses can occur)")
    w_relfric = Variable(unit="rad/s",
                         description="Relative angular velocity between frictional surfaces")
    a_relfric = Variable(unit="rad/s2",
                         description="Relative angular acceleration between frictional "
                                     "surfaces")
    tau0 = Variable(unit="N.m", description="Friction torque for w_relfric=0 and forward "
                                            "sliding")
    tau0_max = Variable(unit="N.m", description="Maximum friction torque for w_relfric=0 and "
                                                "locked")
    free = Boolean(description="= true, if frictional element is not active")
    sa = Variable(unit="1", description="Path parameter of friction characteristic "
                                        "tau = f(a_relfric)")
    startForward = Boolean(False, fixed=True,
                           description="= true, if w_relfric=0 and start of forward sliding")
    startBackward = Boolean(False, fixed=True,
                            description="= true, if w_relfric=0 and start of backward sliding")
    locked = Boolean(False, description="= true, if w_rel=0 and not sliding")
    mode = Integer(3, fixed=True, min=-1, max=3,
                   description="Mode of friction (-1: backward sliding, 0: stuck, 1: forward "
                               "sliding, 2: inactive, 3: unknown)")

    def equations(self):
        pm = pre(self.mode)
        sa, w = self.sa, self.w_relfric
        start_fwd = logical_or(
            logical_and(pm == self.Stuck,
                        logical_or(sa > self.tau0_max,
                                   logical_and(pre(self.startForward), sa > self.tau0))),
            logical_and(pm == self.Backward, w > self.w_small),
            logical_and(initial(), w > 0))
        start_bwd = logical_or(
            logical_and(pm == self.Stuck,
                        logical_or(sa < -self.tau0_max,
                                   logical_and(pre(self.startBackward), sa < -self.tau0))),
            logical_and(pm == self.Forward, w < -self.w_small),
            logical_and(initial(), w < 0))
        locked = logical_and(logical_not(self.free), logical_not(logical_or(
            pm == self.Forward, self.startForward, pm == self.Backward, self.startBackward)))
        a_relfric = ca.if_else(
            self.locked, 0,
            ca.if_else(self.free, sa,
                       ca.if_else(self.startForward, sa - self.tau0_max,
                                  ca.if_else(self.startBackward, sa + self.tau0_max,
                                             ca.if_else(pm == self.Forward, sa - self.tau0_max,
                                                        sa + self.tau0_max)))))
        mode = ca.if_else(
            self.free, self.Free,
            ca.if_else(logical_and(logical_or(pm == self.Forward, pm == self.Free,
                                              self.startForward), w > 0), self.Forward,
                       ca.if_else(logical_and(logical_or(pm == self.Backward, pm == self.Free,
                                                         self.startBackward), w < 0),
                                  self.Backward, self.Stuck)))
        return super().equations() + [self.startForward == start_fwd,
                                      self.startBackward == start_bwd,
                                      self.locked == locked,
                                      self.a_relfric == a_relfric,
                                      self.mode == mode]
