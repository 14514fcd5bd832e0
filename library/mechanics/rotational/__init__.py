"""Modelica.Mechanics.Rotational: 1-D rotational mechanics (import name
acausal.library.mechanics.rotational).

Sub-modules as in MSL: ``interfaces`` (flanges, partial models), ``components``,
``sources``, ``sensors``; every class is also available from this package.
"""
from .components import (BearingFriction, Damper, ElastoBacklash, Fixed, IdealGear, Inertia,
                         Spring, SpringDamper)
from .interfaces import (Flange, Flange_a, Flange_b, PartialAbsoluteSensor, PartialCompliant,
                         PartialCompliantWithRelativeStates,
                         PartialElementaryOneFlangeAndSupport2,
                         PartialElementaryTwoFlangesAndSupport2, PartialFriction,
                         PartialRelativeSensor, PartialTorque, PartialTwoFlanges, Support)
from .sensors import (AccSensor, AngleSensor, PowerSensor, RelAngleSensor, RelSpeedSensor,
                      SpeedSensor, TorqueSensor)
from .sources import (Accelerate, ConstantTorque, Position, QuadraticSpeedDependentTorque,
                      Speed, Torque, TorqueStep)

__all__ = ["BearingFriction", "Damper", "ElastoBacklash", "Fixed", "IdealGear", "Inertia",
           "Spring", "SpringDamper", "Flange", "Flange_a", "Flange_b", "PartialAbsoluteSensor",
           "PartialCompliant", "PartialCompliantWithRelativeStates",
           "PartialElementaryOneFlangeAndSupport2", "PartialElementaryTwoFlangesAndSupport2",
           "PartialFriction", "PartialRelativeSensor", "PartialTorque", "PartialTwoFlanges",
           "Support", "AccSensor", "AngleSensor", "PowerSensor", "RelAngleSensor",
           "RelSpeedSensor", "SpeedSensor", "TorqueSensor", "Accelerate", "ConstantTorque",
           "Position", "QuadraticSpeedDependentTorque", "Speed", "Torque", "TorqueStep"]
