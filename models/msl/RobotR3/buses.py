"""The control buses of the r3 robot, as fixed (non-expandable) connectors.

MSL's ``AxisControlBus`` and ``ControlBus`` are *expandable* connectors: a signal exists on
the bus as soon as some component connects to it. acausal has no expandable connectors, so
the buses here are ordinary connectors whose members are all potentials (no flows): every
member is one signal, and connecting two buses equates all their members, exactly as
connecting two expandable connectors equates the signals they share. The member set is
MSL's default set of AxisControlBus (every signal MSL declares), so the names are MSL's
(``axis.axisControlBus.angle_ref``); in a complete model each member must be driven by
exactly one output, which OneAxis does:

==================  ====================================================  ==================
member              driven by                                             read by
==================  ====================================================  ==================
motion_ref          pathPlanning.pathToAxis1.motion_ref_axisUsed.y        (nobody)
angle_ref           pathPlanning.pathToAxis1.q_axisUsed.y                 controller.gain1.u,
                                                                          initializeFlange.phi_start
speed_ref           pathPlanning.pathToAxis1.qd_axisUsed.y                controller.gain2.u,
                                                                          initializeFlange.w_start
acceleration_ref    pathPlanning.pathToAxis1.qdd_axisUsed.y               (nobody)
angle               axis.angleSensor.phi                                  (nobody)
speed               axis.speedSensor.w                                    (nobody)
acceleration        axis.accSensor.a                                      (nobody)
current_ref         axis.controller.PI.y                                  motor.convert2.u
current             axis.motor.hall1.i                                    (nobody)
motorAngle          axis.motor.phi.phi                                    controller.feedback1.u2
motorSpeed          axis.motor.speed.w                                    controller.add3.u3
==================  ====================================================  ==================

``ControlBus`` holds the axis buses; MSL's has six (axisControlBus1..6) for FullRobot. Since
an undriven member would leave the model structurally singular (an expandable connector
simply would not have it), ``ControlBus`` here holds only ``axisControlBus1``, the one
OneAxis uses.
"""
from __future__ import annotations

from acausal import Boolean, Connector, Potential


class AxisControlBus(Connector):
    """Data bus for one robot axis (MSL's default signal set, see the module docstring)."""
    motion_ref = Boolean(False, role="potential",
                         description="= true, if reference motion is not in rest")
    angle_ref = Potential(unit="rad", description="Reference angle of axis flange")
    angle = Potential(unit="rad", description="Angle of axis flange")
    speed_ref = Potential(unit="rad/s", description="Reference speed of axis flange")
    speed = Potential(unit="rad/s", description="Speed of axis flange")
    acceleration_ref = Potential(unit="rad/s2",
                                 description="Reference acceleration of axis flange")
    acceleration = Potential(unit="rad/s2", description="Acceleration of axis flange")
    current_ref = Potential(unit="A", description="Reference current of motor")
    current = Potential(unit="A", description="Current of motor")
    motorAngle = Potential(unit="rad", description="Angle of motor flange")
    motorSpeed = Potential(unit="rad/s", description="Speed of motor flange")


class ControlBus(Connector):
    """Control bus of the robot: here only the bus of axis 1 (see the module docstring)."""
    axisControlBus1 = AxisControlBus()
