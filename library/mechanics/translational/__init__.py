"""Modelica.Mechanics.Translational: 1-D translational mechanics (import name
acausal.library.mechanics.translational).

Sub-modules as in MSL: ``interfaces`` (flanges, partial models), ``components``,
``sources``, ``sensors``; every class is also available from this package.
"""
from .components import Damper, Fixed, Mass, Rod, Spring, SpringDamper
from .interfaces import (Flange, Flange_a, Flange_b, PartialAbsoluteSensor, PartialCompliant,
                         PartialCompliantWithRelativeStates,
                         PartialElementaryOneFlangeAndSupport2,
                         PartialElementaryTwoFlangesAndSupport2, PartialForce,
                         PartialRelativeSensor, PartialRigid, PartialTwoFlanges, Support)
from .sensors import (AccSensor, ForceSensor, PositionSensor, PowerSensor, RelPositionSensor,
                      RelSpeedSensor, SpeedSensor)
from .sources import Accelerate, ConstantForce, Force, Position, Speed

__all__ = ["Damper", "Fixed", "Mass", "Rod", "Spring", "SpringDamper", "Flange", "Flange_a",
           "Flange_b", "PartialAbsoluteSensor", "PartialCompliant",
           "PartialCompliantWithRelativeStates", "PartialElementaryOneFlangeAndSupport2",
           "PartialElementaryTwoFlangesAndSupport2", "PartialForce", "PartialRelativeSensor",
           "PartialRigid", "PartialTwoFlanges", "Support", "AccSensor", "ForceSensor",
           "PositionSensor", "PowerSensor", "RelPositionSensor", "RelSpeedSensor",
           "SpeedSensor", "Accelerate", "ConstantForce", "Force", "Position", "Speed"]
