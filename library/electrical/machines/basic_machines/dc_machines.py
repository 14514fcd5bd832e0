"""Modelica.Electrical.Machines.BasicMachines.DCMachines: the permanent magnet DC machine."""
from __future__ import annotations

from acausal import connect
from acausal.library.electrical.analog.basic import Ground
from acausal.library.electrical.analog.sources import ConstantCurrent

from .._records import final
from ..interfaces import PartialBasicDCMachine, PowerBalanceDCPM
from ..losses.dc_machines import brushVoltageDrop
from ..thermal import convertResistance
from .components import AirGapDC

#: MSL's protected constants of DC_PermanentMagnet: the magnet is an equivalent excitation
#: current IeNominal [A] through the excitation inductance Lme [H].
Lme = 1.0
IeNominal = 1.0


class DC_PermanentMagnet(PartialBasicDCMachine):
    """Permanent magnet DC machine (MSL 4.0.0 Machines.BasicMachines.DCMachines).

    The armature circuit of PartialBasicDCMachine (strayLoad, ra, la, core, brush between
    pin_ap and pin_an) feeds the air gap ``airGapDC`` (AirGapDC, Le = Lme = 1 H); the magnet
    is the constant current source ``ie`` (I = IeNominal = 1 A) with its own ground
    ``eGround``, so psi_e = 1 Wb and
        induced voltage  vai = turnsRatio*psi_e*w,   torque  tauElectrical = turnsRatio*psi_e*ia,
        turnsRatio*psi_e = ViNominal/wNominal  [V.s/rad = N.m/A],
        ViNominal = VaNominal - convertResistance(Ra, TaRef, alpha20a, TaNominal)*IaNominal
                    - brushVoltageDrop(brushParameters, IaNominal)   [V].
    Armature: v = R_actual*ia + La*der(ia) + vai (+ brush drop) with
    R_actual = Ra*(1 + convertAlpha(alpha20a, TaRef)*(TaOperational - TaRef)).
    Mechanics: inertiaRotor (Jr) between air gap and shaft ``flange``, friction and stray
    load torques on it; the stator (inertiaStator, Js) sits on the support (useSupport) or is
    fixed. Defaults are MSL's DcPermanentMagnetData: 100 V, 100 A, 1425 rpm, Ra = 0.05 Ohm,
    La = 1.5 mH, Jr = Js = 0.15 kg.m2, no losses. TpmOperational = 293.15 K (final).
    powerBalance is a PowerBalanceDCPM (lossPowerPermanentMagnet = 0).
    """
    power_balance_class = PowerBalanceDCPM

    def nominal_induced_voltage(self):
        return (self.VaNominal - convertResistance(self.Ra, self.TaRef, self.alpha20a,
                                                   self.TaNominal) * self.IaNominal
                - brushVoltageDrop(self.brushParameters, self.IaNominal))

    def nominal_flux(self):
        return Lme * IeNominal

    def power_balance_extra(self):
        return {"lossPowerPermanentMagnet": 0}

    def build_air_gap(self):
        final(self, "TpmOperational", 293.15, unit="K",
              description="Operational temperature of permanent magnet")
        self.airGapDC = AirGapDC(turnsRatio=self.turnsRatio, Le=Lme, quasiStatic=False)
        self.eGround = Ground()
        self.ie = ConstantCurrent(I=IeNominal)
        connect(self.eGround.p, self.ie.p)
        connect(self.airGapDC.pin_ep, self.ie.n)
        connect(self.airGapDC.pin_en, self.eGround.p)
        connect(self.airGapDC.pin_ap, self.la.n)
        connect(self.airGapDC.support, self.internalSupport)
        connect(self.airGapDC.flange, self.inertiaRotor.flange_a)
        connect(self.airGapDC.pin_an, self.brush.p)

    def equations(self):
        return super().equations() + [self.core.w == self.airGapDC.w]


__all__ = ["DC_PermanentMagnet", "Lme", "IeNominal"]
