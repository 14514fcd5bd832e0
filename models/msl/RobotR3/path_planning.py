"""Utilities.PathPlanning1 and PathToAxisControlBus: the reference motion of the axes."""
from __future__ import annotations

import math

from acausal import IntegerParameter, Parameter, ParameterError, RealInput, connect, time
from acausal.library.blocks.interfaces import Block, BooleanInput
from acausal.library.blocks.logical import TerminateSimulation
from acausal.library.blocks.routing import BooleanPassThrough, RealPassThrough
from acausal.library.blocks.sources import KinematicPTP2

from .buses import AxisControlBus, ControlBus


class PathToAxisControlBus(Block):
    """Puts the path planning of axis ``axisUsed`` (1-based, of nAxis) on an axis bus:
    angle_ref = q[axisUsed], speed_ref = qd[axisUsed], acceleration_ref = qdd[axisUsed],
    motion_ref = moving[axisUsed]."""
    nAxis = IntegerParameter(6, description="Number of driven axis")
    axisUsed = IntegerParameter(1, description="Map path planning of axisUsed to "
                                               "axisControlBus")
    axisControlBus = AxisControlBus()

    def build(self):
        if not 1 <= self.axisUsed <= self.nAxis:
            raise ParameterError(self, "axisUsed", f"must be in 1..nAxis = {self.nAxis}",
                                 self.axisUsed)
        n = self.nAxis
        self.q = RealInput(shape=n)
        self.qd = RealInput(shape=n)
        self.qdd = RealInput(shape=n)
        self.moving = BooleanInput(shape=n)
        self.q_axisUsed = RealPassThrough()
        self.qd_axisUsed = RealPassThrough()
        self.qdd_axisUsed = RealPassThrough()
        self.motion_ref_axisUsed = BooleanPassThrough()
        k = self.axisUsed - 1
        bus = self.axisControlBus
        connect(self.q_axisUsed.u, self.q[k])
        connect(self.qd_axisUsed.u, self.qd[k])
        connect(self.qdd_axisUsed.u, self.qdd[k])
        connect(self.motion_ref_axisUsed.u, self.moving[k])
        connect(self.motion_ref_axisUsed.y, bus.motion_ref)
        connect(self.qdd_axisUsed.y, bus.acceleration_ref)
        connect(self.qd_axisUsed.y, bus.speed_ref)
        connect(self.q_axisUsed.y, bus.angle_ref)


class PathPlanning1(Block):
    """Reference angles of one axis for the fastest kinematic movement (KinematicPTP2 from
    angleBegDeg to angleEndDeg [deg] within speedMax [rad/s] and accMax [rad/s2], starting
    at startTime [s]), put on controlBus.axisControlBus1; the simulation terminates
    swingTime [s] after the reference motion has come to rest (time >= path.endTime +
    swingTime)."""
    angleBegDeg = Parameter(0.0, unit="deg", description="Start angle")
    angleEndDeg = Parameter(1.0, unit="deg", description="End angle")
    speedMax = Parameter(3.0, unit="rad/s", description="Maximum axis speed")
    accMax = Parameter(2.5, unit="rad/s2", description="Maximum axis acceleration")
    startTime = Parameter(0.0, unit="s", description="Start time of movement")
    swingTime = Parameter(0.5, unit="s", description="Additional time after reference motion "
                                                     "is in rest before simulation is stopped")
    controlBus = ControlBus()

    def build(self):
        self.angleBeg = Parameter(self.angleBegDeg * (math.pi / 180), unit="rad",
                                  description="Start angles")
        self.angleEnd = Parameter(self.angleEndDeg * (math.pi / 180), unit="rad",
                                  description="End angles")
        self.path = KinematicPTP2(q_end=self.angleEnd, qd_max=self.speedMax,
                                  qdd_max=self.accMax, startTime=self.startTime,
                                  q_begin=self.angleBeg)
        self.pathToAxis1 = PathToAxisControlBus(nAxis=1, axisUsed=1)
        self.terminateSimulation = TerminateSimulation(
            condition=time >= self.path.endTime + self.swingTime)
        connect(self.path.q, self.pathToAxis1.q)
        connect(self.path.qd, self.pathToAxis1.qd)
        connect(self.path.qdd, self.pathToAxis1.qdd)
        connect(self.path.moving, self.pathToAxis1.moving)
        connect(self.pathToAxis1.axisControlBus, self.controlBus.axisControlBus1)
