"""Modelica.Electrical.Machines.BasicMachines.Components (DC part): the air gap of DC machines
and the armature inductor.

Voltages in V, currents in A, flux linkages in Wb (V.s), angular velocities in rad/s, torques
in N.m.
"""
from __future__ import annotations

from acausal import Component, Parameter, ParameterError, Variable, der
from acausal.library.electrical.analog.interfaces import NegativePin, OnePort, PositivePin
from acausal.library.mechanics.rotational.interfaces import Flange_a


class PartialAirGapDC(Component):
    """Air gap of a DC machine: the armature (pin_ap, pin_an) and excitation (pin_ep, pin_en)
    circuits coupled through the excitation flux psi_e, and the shaft.

    vai = pin_ap.v - pin_an.v, ia = pin_ap.i = -pin_an.i (armature);
    vei = pin_ep.v - pin_en.v, ie = pin_ep.i = -pin_en.i (excitation);
    vei = der(psi_e) (0 if quasiStatic);  w = der(flange.phi) - der(support.phi);
    vai = turnsRatio*psi_e*w (induced voltage);  tauElectrical = turnsRatio*psi_e*ia;
    flange.tau = -tauElectrical;  support.tau = tauElectrical.
    A subclass relates psi_e [Wb] to ie. turnsRatio: armature turns over excitation turns.
    """
    quasiStatic = Parameter(False, description="No electrical transients if true")
    turnsRatio = Parameter(description="Ratio of armature turns over number of turns of the "
                                       "excitation winding")
    w = Variable(unit="rad/s", description="Angular velocity")
    vei = Variable(unit="V", description="Voltage drop across field excitation inductance")
    ie = Variable(unit="A", description="Excitation current")
    psi_e = Variable(unit="Wb", description="Excitation flux")
    vai = Variable(unit="V", description="Induced armature voltage")
    ia = Variable(unit="A", description="Armature current")
    tauElectrical = Variable(unit="N.m", description="Electrical torque")
    flange = Flange_a()
    support = Flange_a()
    pin_ap = PositivePin()
    pin_ep = PositivePin()
    pin_an = NegativePin()
    pin_en = NegativePin()

    def equations(self):
        return super().equations() + [
            self.vai == self.pin_ap.v - self.pin_an.v,
            self.ia == self.pin_ap.i,
            self.ia == -self.pin_an.i,
            self.vei == self.pin_ep.v - self.pin_en.v,
            self.ie == self.pin_ep.i,
            self.ie == -self.pin_en.i,
            self.vei == (0 if self.quasiStatic else der(self.psi_e)),
            self.w == der(self.flange.phi) - der(self.support.phi),
            self.vai == self.turnsRatio * self.psi_e * self.w,
            self.tauElectrical == self.turnsRatio * self.psi_e * self.ia,
            self.flange.tau == -self.tauElectrical,
            self.support.tau == self.tauElectrical]


class AirGapDC(PartialAirGapDC):
    """Linear air gap of a DC machine: psi_e = Le*ie (Le [H] the excitation inductance);
    see PartialAirGapDC for the coupling equations."""
    Le = Parameter(unit="H", description="Excitation inductance")

    def equations(self):
        return super().equations() + [self.psi_e == self.Le * self.ie]


class InductorDC(OnePort):
    """Ideal linear inductor of a DC machine's armature: v = L*der(i) (v = 0 if quasiStatic);
    L [H] > 0 (default 1, MSL's start value)."""
    L = Parameter(1.0, unit="H", description="Inductance")
    quasiStatic = Parameter(False, description="No electrical transients if true")

    def validate(self, value):
        if not self.quasiStatic and not value("L") > 0:
            raise ParameterError(self, "L", "must be > 0 (der(i) = v/L)", value("L"))

    def equations(self):
        return super().equations() + [
            self.v == (0 if self.quasiStatic else self.L * der(self.i))]


__all__ = ["PartialAirGapDC", "AirGapDC", "InductorDC"]
