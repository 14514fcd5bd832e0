"""Modelica.Mechanics.MultiBody.Examples.Systems.RobotR3.Utilities (MSL 4.0.0): the parts of
the r3 robot example that OneAxis uses, with MSL's class, parameter and instance names.

- :class:`AxisType1` / :class:`AxisType2`: one axis = :class:`Controller` (P position loop,
  PI speed loop) + :class:`Motor` (DC motor with an analog current controller built from
  ideal op-amps) + gearbox (:class:`GearType1` elastic with bearing friction, or
  :class:`GearType2`) + :class:`InitializeFlange` (starts the joint on its reference);
- :class:`PathPlanning1`: the reference motion (KinematicPTP2) of one axis;
- :class:`AxisControlBus` / :class:`ControlBus`: MSL's expandable buses as fixed connectors
  (the signal mapping is documented in ``RobotR3.buses``).

The package is imported by models/msl/RobotR3_OneAxis.py as a sibling package.
"""
from .axes import AxisType1, AxisType2
from .buses import AxisControlBus, ControlBus
from .controller import Controller
from .gears import GearType1, GearType2
from .initialize_flange import InitializeFlange
from .motor import Motor
from .path_planning import PathPlanning1, PathToAxisControlBus

__all__ = ["AxisType1", "AxisType2", "AxisControlBus", "ControlBus", "Controller", "GearType1",
           "GearType2", "InitializeFlange", "Motor", "PathPlanning1", "PathToAxisControlBus"]
