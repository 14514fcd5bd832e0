"""Modelica.Electrical.Machines.Utilities.ParameterRecords: machine data records."""
from __future__ import annotations

from acausal import Parameter

from .._records import ParameterRecord, record
from ..interfaces import PartialBasicDCMachine
from ..losses import BrushParameters, CoreParameters, FrictionParameters, StrayLoadParameters
from ..losses.dc_machines import brushVoltageDrop
from ..thermal import convertResistance


class DcPermanentMagnetData(ParameterRecord):
    """Data of a permanent magnet DC machine (MSL's defaults, a 9.5 kW machine):

    Jr = 0.15 kg.m2, Js = Jr, VaNominal = 100 V, IaNominal = 100 A, wNominal = 1425 rpm
    (in rad/s), TaNominal = 293.15 K, Ra = 0.05 Ohm at TaRef = 293.15 K, alpha20a = 0 1/K,
    La = 0.0015 H; loss records frictionParameters (PRef = 0, wRef = wNominal),
    coreParameters (m = 1, PRef = 0, VRef = ViNominal, wRef = wNominal),
    strayLoadParameters (PRef = 0, IRef = IaNominal, wRef = wNominal), brushParameters
    (V = 0, ILinear = 0.01*IaNominal); ViNominal = VaNominal - convertResistance(Ra, TaRef,
    alpha20a, TaNominal)*IaNominal - brushVoltageDrop(brushParameters, IaNominal) [V].
    Sub-records take a dict of modifiers: ``DcPermanentMagnetData(brushParameters={"V": 1})``.
    """
    Jr = Parameter(0.15, unit="kg.m2", min=0.0, description="Rotor's moment of inertia")
    # the machine's nominal and armature data, declared as in PartialBasicDCMachine
    VaNominal = PartialBasicDCMachine.VaNominal
    IaNominal = PartialBasicDCMachine.IaNominal
    wNominal = PartialBasicDCMachine.wNominal
    TaNominal = PartialBasicDCMachine.TaNominal
    Ra = PartialBasicDCMachine.Ra
    TaRef = PartialBasicDCMachine.TaRef
    alpha20a = PartialBasicDCMachine.alpha20a
    La = PartialBasicDCMachine.La

    def build(self):
        super().build()
        self.Js = Parameter(self.Jr, unit="kg.m2", min=0.0,
                            description="Stator's moment of inertia")
        record(self, "frictionParameters", FrictionParameters, PRef=0.0, wRef=self.wNominal)
        record(self, "brushParameters", BrushParameters, V=0.0, ILinear=0.01 * self.IaNominal)
        self.ViNominal = Parameter(
            self.VaNominal - convertResistance(self.Ra, self.TaRef, self.alpha20a,
                                               self.TaNominal) * self.IaNominal
            - brushVoltageDrop(self.brushParameters, self.IaNominal), unit="V",
            description="Induced voltage at nominal operating point")
        record(self, "coreParameters", CoreParameters, final_values={"m": 1}, PRef=0.0,
               VRef=self.ViNominal, wRef=self.wNominal)
        record(self, "strayLoadParameters", StrayLoadParameters, PRef=0.0, IRef=self.IaNominal,
               wRef=self.wNominal)


__all__ = ["DcPermanentMagnetData"]
