"""Modelica.Electrical.Machines (import name acausal.library.electrical.machines): the
permanent magnet DC machine with MSL's structure, parameters and loss models.

Sub-modules as in MSL (lower case): ``interfaces`` (partial machines, power balance),
``basic_machines`` (``components``: air gap, armature inductor; ``dc_machines``:
DC_PermanentMagnet), ``losses`` (loss records, friction; ``losses.dc_machines``: brush, core,
stray load), ``thermal`` (temperature dependence of resistances), ``utilities``
(``parameter_records``: DcPermanentMagnetData). The machines have no thermal port
(useThermalPort=false): they run at their operational temperatures.
"""
from . import basic_machines, interfaces, losses, thermal, utilities  # noqa: F401
from .basic_machines import AirGapDC, DC_PermanentMagnet, InductorDC, PartialAirGapDC
from .interfaces import (FlangeSupport, PartialBasicDCMachine, PartialBasicMachine,
                         PartialPowerBalanceDCMachines, PowerBalanceDCPM)
from .losses import (BrushParameters, CoreParameters, Friction, FrictionParameters,
                     PermanentMagnetLossParameters, StrayLoadParameters)
from .losses.dc_machines import Brush, Core, StrayLoad, brushVoltageDrop
from .thermal import convertAlpha, convertResistance, linearTemperatureDependency
from .utilities import DcPermanentMagnetData

__all__ = ["basic_machines", "interfaces", "losses", "thermal", "utilities", "AirGapDC",
           "DC_PermanentMagnet", "InductorDC", "PartialAirGapDC", "FlangeSupport",
           "PartialBasicDCMachine", "PartialBasicMachine", "PartialPowerBalanceDCMachines",
           "PowerBalanceDCPM", "BrushParameters", "CoreParameters", "Friction",
           "FrictionParameters", "PermanentMagnetLossParameters", "StrayLoadParameters",
           "Brush", "Core", "StrayLoad", "brushVoltageDrop", "convertAlpha",
           "convertResistance", "linearTemperatureDependency", "DcPermanentMagnetData"]
