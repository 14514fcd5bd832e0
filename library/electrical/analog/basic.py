"""Modelica.Electrical.Analog.Basic: ground, linear passive elements, controlled sources, EMF
and the simple OpAmp.

Voltages in V, currents in A, resistances in Ohm, conductances in S, capacitances in F,
inductances in H, temperatures in K, power in W. ``v = p.v - n.v`` and ``i`` (from p to n)
as in ``interfaces.OnePort``. Components with MSL's conditional heat port compute
``LossPower`` and use the fixed device temperature ``T`` (``useHeatPort`` must be false).
"""
from __future__ import annotations

import casadi as ca

from acausal import Component, Parameter, ParameterError, Variable, der, smooth
from acausal.library.mechanics.rotational.interfaces import Flange_b, Support

from .interfaces import (EPS, ConditionalHeatPort, NegativePin, OnePort, Pin, PositivePin,
                         TwoPort, _OpAmpWithSupply)


def _temperature_factor(component, value, coefficient="alpha"):
    """MSL's assert 1 + alpha*(T_heatPort - T_ref) >= eps, checked on the parameters."""
    factor = 1 + value(coefficient) * (value("T") - value("T_ref"))
    if factor < EPS:
        raise ParameterError(component, coefficient,
                             f"1 + alpha*(T - T_ref) = {factor:g} with T = {value('T'):g} K "
                             f"and T_ref = {value('T_ref'):g} K must be positive "
                             f"(temperature outside scope of model)", value(coefficient))


def _check_linear(component, value, name, hint):
    """The coefficient `name` (R or G) must not be zero (hint: why, and what to use instead);
    1 + alpha*(T - T_ref) must be positive."""
    if value(name) == 0:
        raise ParameterError(component, name, f"must not be zero: {hint}", value(name))
    _temperature_factor(component, value)


def _positive(component, value, name, why):
    if not value(name) > 0:
        raise ParameterError(component, name, f"must be > 0 ({why})", value(name))


class Ground(Component):
    """Ground node: p.v = 0 [V]. Every circuit needs one to fix its potentials."""
    p = Pin()

    def equations(self):
        return [self.p.v == 0]


class Resistor(OnePort, ConditionalHeatPort):
    """Ideal linear resistor with temperature dependence.

    R_actual = R*(1 + alpha*(T_heatPort - T_ref)) [Ohm];  v = R_actual*i;  LossPower = v*i [W].
    R [Ohm] at the reference temperature T_ref [K] (default 300.15), alpha [1/K] linear
    temperature coefficient (default 0), T [K] the device temperature (default T_ref).
    R may be negative, as in MSL, but not zero: the sorted equations may compute the current
    as i = v/R_actual (use Ideal.Short for a short circuit); 1 + alpha*(T - T_ref) must be
    positive.
    """
    R = Parameter(1.0, unit="Ohm", description="Resistance at temperature T_ref")
    T_ref = Parameter(300.15, unit="K", description="Reference temperature")
    alpha = Parameter(0.0, unit="1/K", description="Temperature coefficient of resistance "
                                                   "(R_actual = R*(1 + alpha*(T_heatPort - "
                                                   "T_ref))")
    R_actual = Variable(unit="Ohm", description="Actual resistance = R*(1 + alpha*(T_heatPort "
                                                "- T_ref))")
    T_default = "T_ref"

    def validate(self, value):
        _check_linear(self, value, "R", "the current may be computed as i = v/R_actual; use "
                                        "Ideal.Short for a short circuit")

    def equations(self):
        return super().equations() + [
            self.R_actual == self.R * (1 + self.alpha * (self.T_heatPort - self.T_ref)),
            self.v == self.R_actual * self.i,
            self.LossPower == self.v * self.i]


class Conductor(OnePort, ConditionalHeatPort):
    """Ideal linear conductor with temperature dependence.

    G_actual = G/(1 + alpha*(T_heatPort - T_ref)) [S];  i = G_actual*v;  LossPower = v*i [W].
    G [S] at T_ref [K] (default 300.15), alpha [1/K] (default 0), T [K] (default T_ref).
    G must not be zero (the sorted equations may compute v = i/G_actual; use Ideal.Idle for an
    open circuit); 1 + alpha*(T - T_ref) must be positive.
    """
    G = Parameter(1.0, unit="S", description="Conductance at temperature T_ref")
    T_ref = Parameter(300.15, unit="K", description="Reference temperature")
    alpha = Parameter(0.0, unit="1/K", description="Temperature coefficient of conductance "
                                                   "(G_actual = G_ref/(1 + alpha*(T_heatPort "
                                                   "- T_ref))")
    G_actual = Variable(unit="S", description="Actual conductance = G_ref/(1 + alpha*"
                                              "(T_heatPort - T_ref))")
    T_default = "T_ref"

    def validate(self, value):
        _check_linear(self, value, "G", "the voltage may be computed as v = i/G_actual; use "
                                        "Ideal.Idle for an open circuit")

    def equations(self):
        return super().equations() + [
            self.G_actual == self.G / (1 + self.alpha * (self.T_heatPort - self.T_ref)),
            self.i == self.G_actual * self.v,
            self.LossPower == self.v * self.i]


class Capacitor(OnePort):
    """Ideal linear capacitor: i = C*der(v);  C [F] > 0; v starts at 0 V (a guess unless
    fixed, e.g. ``Capacitor(C=1e-3, v={"fixed": True})``)."""
    C = Parameter(1.0, unit="F", description="Capacitance")
    v = Variable(0.0, unit="V", description="Voltage drop of the two pins (= p.v - n.v)")

    def validate(self, value):
        _positive(self, value, "C", "der(v) = i/C; a zero capacitance is an open circuit, "
                                    "use Ideal.Idle")

    def equations(self):
        return super().equations() + [self.i == self.C * der(self.v)]


class Inductor(OnePort):
    """Ideal linear inductor: L*der(i) = v;  L [H] > 0; i starts at 0 A (a guess unless
    fixed)."""
    L = Parameter(1.0, unit="H", description="Inductance")
    i = Variable(0.0, unit="A", description="Current flowing from pin p to pin n")

    def validate(self, value):
        _positive(self, value, "L", "der(i) = v/L; a zero inductance is a short circuit, use "
                                    "Ideal.Short")

    def equations(self):
        return super().equations() + [self.L * der(self.i) == self.v]


class RotationalEMF(Component):
    """Electromotive force: ideal transformer between electrical and rotational energy.

    v = p.v - n.v [V];  0 = p.i + n.i;  i = p.i [A];
    phi = flange.phi - phi_support [rad];  w = der(phi) [rad/s];
    k*w = v;  tau = -k*i;  tauElectrical = -tau;  tau = flange.tau [N.m]
    (k [N.m/A] = [V.s/rad], the transformation coefficient). The power balance is
    v*i + w*flange.tau = 0: the electrical power taken in leaves at the flange.
    useSupport=True: the connector ``support`` exists, phi_support = support.phi and the
    reaction torque support.tau = -tau acts on it; False: the housing is fixed (phi_support = 0).
    """
    useSupport = Parameter(False, description="= true, if support flange enabled, otherwise "
                                              "implicitly grounded")
    k = Parameter(1.0, unit="N.m/A", description="Transformation coefficient")
    v = Variable(unit="V", description="Voltage drop between the two pins")
    i = Variable(unit="A", description="Current flowing from positive to negative pin")
    phi = Variable(unit="rad", description="Angle of shaft flange with respect to support "
                                           "(= flange.phi - support.phi)")
    w = Variable(unit="rad/s", description="Angular velocity of flange relative to support")
    tau = Variable(unit="N.m", description="Torque of flange")
    tauElectrical = Variable(unit="N.m", description="Electrical torque")
    p = PositivePin()
    n = NegativePin()
    flange = Flange_b()

    def build(self):
        super().build()
        if self.useSupport:
            self.support = Support()

    def equations(self):
        phi_support = self.support.phi if self.useSupport else 0
        eqs = [self.v == self.p.v - self.n.v,
               0 == self.p.i + self.n.i,
               self.i == self.p.i,
               self.phi == self.flange.phi - phi_support,
               self.w == der(self.phi),
               self.k * self.w == self.v,
               self.tau == -self.k * self.i,
               self.tauElectrical == -self.tau,
               self.tau == self.flange.tau]
        if self.useSupport:
            eqs.append(self.support.tau == -self.tau)
        return super().equations() + eqs


class EMF(RotationalEMF):
    """MSL 3.x name of RotationalEMF (MSL 4.0.0 renamed Basic.EMF to Basic.RotationalEMF);
    identical equations."""


class OpAmp(_OpAmpWithSupply):
    """Simple non-ideal OpAmp with smooth output limitation between the supply pins.

    in_p.i = in_n.i = VMax.i = VMin.i = 0;  vin = in_p.v - in_n.v [V];
    f = 2/(VMax.v - VMin.v) [1/V];  absSlope = |Slope|;
    out.v = (VMax.v + VMin.v)/2 + absSlope*vin/(1 + absSlope*|f*vin|)
    (the output tends to VMax.v / VMin.v for large |vin|; Slope is dV(out)/dV(in) at vin = 0;
    no events). The output pin supplies whatever current the circuit draws.
    """
    Slope = Parameter(10000.0, description="Slope of the out.v/vin characteristic at vin=0")
    f = Variable(unit="1/V", description="Auxiliary variable")
    absSlope = Variable(description="Absolute value of Slope")

    def equations(self):
        return super().equations() + [
            self.f == 2 / (self.VMax.v - self.VMin.v),
            self.absSlope == ca.fabs(self.Slope),
            self.out.v == (self.VMax.v + self.VMin.v) / 2 + self.absSlope * self.vin / (
                1 + self.absSlope * smooth(0, ca.fabs(self.f * self.vin)))]


class VCV(TwoPort):
    """Linear voltage-controlled voltage source: v2 = v1*gain;  i1 = 0."""
    gain = Parameter(1.0, description="Voltage gain")

    def equations(self):
        return super().equations() + [self.v2 == self.v1 * self.gain, self.i1 == 0]


class VCC(TwoPort):
    """Linear voltage-controlled current source: i2 = v1*transConductance [S];  i1 = 0."""
    transConductance = Parameter(1.0, unit="S", description="Transconductance")

    def equations(self):
        return super().equations() + [self.i2 == self.v1 * self.transConductance,
                                      self.i1 == 0]


class CCV(TwoPort):
    """Linear current-controlled voltage source: v2 = i1*transResistance [Ohm];  v1 = 0."""
    transResistance = Parameter(1.0, unit="Ohm", description="Transresistance")

    def equations(self):
        return super().equations() + [self.v2 == self.i1 * self.transResistance,
                                      self.v1 == 0]


class CCC(TwoPort):
    """Linear current-controlled current source: i2 = i1*gain;  v1 = 0."""
    gain = Parameter(1.0, description="Current gain")

    def equations(self):
        return super().equations() + [self.i2 == self.i1 * self.gain, self.v1 == 0]


__all__ = ["Ground", "Resistor", "Conductor", "Capacitor", "Inductor", "RotationalEMF", "EMF",
           "OpAmp", "VCV", "VCC", "CCV", "CCC"]
