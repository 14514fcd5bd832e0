"""Modelica.Mechanics.MultiBody.Examples.Systems.RobotR3.OneAxis (MSL 4.0.0): one axis of the
r3 robot (controller, motor, gearbox) with a simple load.

``axis`` (Utilities.AxisType1: P-PI cascade controller, current-controlled DC motor, elastic
gearbox with bearing friction, ratio 210) drives the load inertia ``load`` (J = 1.3*mLoad =
19.5 kg.m2). ``pathPlanning`` (Utilities.PathPlanning1) moves the joint from startAngle = 0
to endAngle = 120 deg within refSpeedMax = 3 rad/s and refAccMax = 10 rad/s2 and ends the
simulation swingTime = 0.5 s after the reference has come to rest (at about 1.498 s, before
the stop time 1.6 s). The reference reaches the axis through the control bus
(``controlBus.axisControlBus1`` = ``axis.axisControlBus``; fixed connectors in place of MSL's
expandable ones, see RobotR3/buses.py). The bearing friction sticks at the start, slides
forward during the motion and sticks again near the end.

The components live in the sibling package RobotR3 (MSL's RobotR3.Utilities).
Experiment: the model annotation (StopTime 1.6 s) with the reference run's Interval
(0.00032 s = StopTime/5000) and Modelica's default Tolerance 1e-6.
"""
import os
import sys

from acausal import Experiment, Model, Parameter, connect
from acausal.library.mechanics.rotational.components import Inertia

try:
    from RobotR3 import AxisType1, ControlBus, PathPlanning1
except ImportError:           # imported by path without its folder on sys.path
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    try:
        from RobotR3 import AxisType1, ControlBus, PathPlanning1
    finally:
        sys.path.pop(0)


class RobotR3_OneAxis(Model):
    """Model of one axis of robot (controller, motor, gearbox) with simple load."""
    experiment = Experiment(stop_time=1.6, interval=0.00032, tolerance=1e-6)

    mLoad = Parameter(15.0, unit="kg", min=0, description="Mass of load")
    kp = Parameter(5.0, description="Gain of position controller of axis")
    ks = Parameter(0.5, description="Gain of speed controller of axis")
    Ts = Parameter(0.05, unit="s", description="Time constant of integrator of speed "
                                               "controller of axis")
    startAngle = Parameter(0.0, unit="deg", description="Start angle of axis")
    endAngle = Parameter(120.0, unit="deg", description="End angle of axis")
    swingTime = Parameter(0.5, unit="s", description="Additional time after reference motion "
                                                     "is in rest before simulation is stopped")
    refSpeedMax = Parameter(3.0, unit="rad/s", description="Maximum reference speed")
    refAccMax = Parameter(10.0, unit="rad/s2", description="Maximum reference acceleration")

    def build(self):
        self.axis = AxisType1(w=5500, ratio=210, c=8, cd=0.01, Rv0=0.5, Rv1=0.1 / 130,
                              kp=self.kp, ks=self.ks, Ts=self.Ts)
        self.load = Inertia(J=1.3 * self.mLoad)
        self.pathPlanning = PathPlanning1(swingTime=self.swingTime,
                                          angleBegDeg=self.startAngle,
                                          angleEndDeg=self.endAngle, speedMax=self.refSpeedMax,
                                          accMax=self.refAccMax)
        self.controlBus = ControlBus()
        connect(self.axis.flange, self.load.flange_a)
        connect(self.pathPlanning.controlBus, self.controlBus)
        connect(self.controlBus.axisControlBus1, self.axis.axisControlBus)
