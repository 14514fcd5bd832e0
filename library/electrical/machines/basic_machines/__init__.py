"""Modelica.Electrical.Machines.BasicMachines: ``components`` (air gap, armature inductor)
and ``dc_machines`` (DC_PermanentMagnet)."""
from . import components, dc_machines  # noqa: F401
from .components import AirGapDC, InductorDC, PartialAirGapDC  # noqa: F401
from .dc_machines import DC_PermanentMagnet  # noqa: F401

__all__ = ["components", "dc_machines", "AirGapDC", "InductorDC", "PartialAirGapDC",
           "DC_PermanentMagnet"]
