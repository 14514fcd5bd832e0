"""Modelica.Mechanics.Translational.Sources: forces and prescribed motion of a flange.

Every source acts between its flange and its support (``useSupport=False``: the support is
the fixed ground); s = flange.s - s_support is the flange position relative to the support.
Positions in m, velocities in m/s, accelerations in m/s2, forces in N, frequencies in Hz.
"""
from __future__ import annotations

from acausal import Parameter, RealInput, Variable, der

from ..rotational.sources import _exact_and_f_crit, _position_filter, _speed_filter
from .interfaces import PartialElementaryOneFlangeAndSupport2, PartialForce


class Force(PartialElementaryOneFlangeAndSupport2):
    """External force acting on a drive train element as input signal: flange.f = -f [N]."""
    f = RealInput(unit="N", description="Driving force as input signal")

    def equations(self):
        return super().equations() + [self.flange.f == -self.f]


class ConstantForce(PartialForce):
    """Constant force, independent of speed: f = flange.f = -f_constant [N].

    A negative f_constant acts as a load in the positive direction of motion.
    """
    f_constant = Parameter(unit="N", description="Nominal force (if negative, force is acting "
                                                 "as load in positive direction of motion)")

    def equations(self):
        return super().equations() + [self.f == -self.f_constant]


class Position(PartialElementaryOneFlangeAndSupport2):
    """Forced movement of a flange according to a reference position s_ref [m].

    exact=True: s = s_ref (s_ref must be differentiable twice; v and a are 0 as dummies).
    exact=False: s_ref is filtered by a critically damped 2nd-order Bessel filter with
    cut-off f_crit [Hz] (w_crit = 2*pi*f_crit): v = der(s), a = der(v),
    a = ((s_ref - s)*w_crit - af*v)*(w_crit/bf), af = 1.3617, bf = 0.6180; it starts at
    s = s_ref.
    """
    exact, f_crit = _exact_and_f_crit()
    s_ref = RealInput(unit="m", description="Reference position of flange as input signal")
    a = Variable(0.0, unit="m/s2", description="If exact=false, absolute acceleration of "
                                               "flange else dummy")

    def declare_s(self) -> Variable:
        return super().declare_s().copy_with(
            state_select="default" if self.exact else "prefer")

    def build(self):
        super().build()
        self.v = Variable(0.0, unit="m/s", state_select="default" if self.exact else "prefer",
                          description="If exact=false, absolute velocity of flange else dummy")

    def initial_equations(self):
        return super().initial_equations() + ([] if self.exact else [self.s == self.s_ref])

    def equations(self):
        if self.exact:
            eqs = [self.s == self.s_ref, self.v == 0, self.a == 0]
        else:
            eqs = _position_filter(self.s, self.v, self.a, self.s_ref, self.f_crit)
        return super().equations() + eqs


class Speed(PartialElementaryOneFlangeAndSupport2):
    """Forced movement of a flange according to a reference speed v_ref [m/s].

    s starts at 0 (fixed), v = der(s). exact=True: v = v_ref (a = 0 as dummy).
    exact=False: first-order filter a = der(v), a = (v_ref - v)*w_crit with
    w_crit = 2*pi*f_crit (f_crit [Hz]); it starts at v = v_ref.
    """
    exact, f_crit = _exact_and_f_crit()
    v_ref = RealInput(unit="m/s", description="Reference speed of flange as input signal")
    a = Variable(unit="m/s2", description="If exact=false, absolute acceleration of flange "
                                          "else dummy")

    def declare_s(self) -> Variable:
        return super().declare_s().copy_with(start=0.0, fixed=True, state_select="prefer")

    def build(self):
        super().build()
        self.v = Variable(unit="m/s", state_select="default" if self.exact else "prefer",
                          description="Absolute velocity of flange")

    def initial_equations(self):
        return super().initial_equations() + ([] if self.exact else [self.v == self.v_ref])

    def equations(self):
        eqs = [self.v == der(self.s)]
        if self.exact:
            eqs += [self.v == self.v_ref, self.a == 0]
        else:
            eqs += _speed_filter(self.v, self.a, self.v_ref, self.f_crit)
        return super().equations() + eqs


class Accelerate(PartialElementaryOneFlangeAndSupport2):
    """Forced movement of a flange according to an acceleration a_ref [m/s2].

    v = der(s) [m/s], a = der(v) = a_ref; s and v start at 0 (fixed). MSL's Accelerate has no
    exact/filter option: a_ref is integrated.
    """
    a_ref = RealInput(unit="m/s2", description="Absolute acceleration of flange as input "
                                               "signal")
    v = Variable(0.0, fixed=True, unit="m/s", state_select="prefer",
                 description="Absolute velocity of flange")
    a = Variable(unit="m/s2", description="Absolute acceleration of flange")

    def declare_s(self) -> Variable:
        return super().declare_s().copy_with(start=0.0, fixed=True, state_select="prefer")

    def equations(self):
        return super().equations() + [self.v == der(self.s),
                                      self.a == der(self.v),
                                      self.a == self.a_ref]
