"""SP7 drives: one DCPositionAxis per joint, and the control unit of seven axes.

Modelled after MSL's DCPM_CurrentControlled example (Modelica.Electrical.Machines), as the
published model: position set-point -> LimPID (position) -> current set-point, limited to
+-I_max -> current controller -> SignalVoltage -> DC_PermanentMagnet -> IdealGear -> joint
flange; a CurrentSensor and an AngleSensor close the two loops. The current controller is
proportional (see sp7.parameters for why).
"""
from __future__ import annotations

from acausal import Component, Parameter, RealInput, Variable, connect, der
from acausal.library.blocks.continuous import LimPID
from acausal.library.blocks.math import Gain
from acausal.library.electrical.analog.basic import Ground
from acausal.library.electrical.analog.sensors import CurrentSensor
from acausal.library.electrical.analog.sources import SignalVoltage
from acausal.library.electrical.machines import DC_PermanentMagnet
from acausal.library.mechanics.rotational.components import IdealGear
from acausal.library.mechanics.rotational.interfaces import Flange_b
from acausal.library.mechanics.rotational.sensors import AngleSensor

from .parameters import LEG_AXIS, LEG_MOTOR, VERTICAL_AXIS, VERTICAL_MOTOR


class DCPositionAxis(Component):
    """Position-controlled DC drive of one joint.

    positionController (LimPID, u_s = ``phi_ref`` [rad], u_m = joint angle, y = current
    set-point [A] within +-I_max); currentController (LimPID, P: v = kCurrent*(i_ref - i)
    [V] within +-VaNominal); signalVoltage -> currentSensor -> dcpm (DC_PermanentMagnet,
    TaOperational = TaRef: no temperature correction of Ra) -> idealGear (ratio = motor
    angle / joint angle) -> ``flange_b`` (the joint's axis flange); angleSensor on flange_b.
    Outputs (variables): current = ia [A], voltage = va [V], torque = tauElectrical [N.m]
    (air-gap torque of the motor), power = va*ia [W] (electrical input power).

    With ``steadyStateInit`` the axis starts at rest in its steady state: the position
    controller initialises in SteadyState, the joint speed and acceleration are zero and
    der(ia) = 0.
    """
    VaNominal = Parameter(48.0, unit="V", description="Nominal armature voltage")
    IaNominal = Parameter(14.4, unit="A", description="Nominal armature current")
    wNominal = Parameter(261.8, unit="rad/s", description="Nominal speed")
    Ra = Parameter(0.12, unit="Ohm", description="Armature resistance")
    La = Parameter(0.00031, unit="H", description="Armature inductance")
    Jr = Parameter(1.5e-4, unit="kg.m2", min=0, description="Rotor's moment of inertia")
    ratio = Parameter(150.0, nonzero=True, description="Gear ratio (motor angle / joint "
                                                      "angle)")
    controllerType = Parameter("PI", choices=("P", "PI", "PD", "PID"),
                               description="Type of the position controller")
    k = Parameter(500.0, unit="A/rad", min=0, description="Gain of the position controller")
    Ti = Parameter(0.1, unit="s", description="Integral time of the position controller")
    Td = Parameter(0.1, unit="s", description="Derivative time of the position controller")
    I_max = Parameter(39.8, unit="A", description="Limit of the current set-point")
    kCurrent = Parameter(0.5, unit="Ohm", min=0, description="Gain of the current controller")
    steadyStateInit = Parameter(True, description="= true, start at rest in steady state")

    phi_ref = RealInput(unit="rad", description="Joint angle set-point")
    flange_b = Flange_b()
    current = Variable(unit="A", description="Motor armature current")
    voltage = Variable(unit="V", description="Motor armature voltage")
    torque = Variable(unit="N.m", description="Motor air-gap torque")
    power = Variable(unit="W", description="Electrical input power of the motor")

    def build(self):
        init = "SteadyState" if self.steadyStateInit else "InitialState"
        self.positionController = LimPID(controllerType=self.controllerType, k=self.k,
                                         Ti=self.Ti, Td=self.Td, yMax=self.I_max,
                                         initType=init)
        self.currentController = LimPID(controllerType="P", k=self.kCurrent,
                                        yMax=self.VaNominal, initType="NoInit")
        self.signalVoltage = SignalVoltage()
        self.ground = Ground()
        self.currentSensor = CurrentSensor()
        self.dcpm = DC_PermanentMagnet(VaNominal=self.VaNominal, IaNominal=self.IaNominal,
                                       wNominal=self.wNominal, Ra=self.Ra, La=self.La,
                                       Jr=self.Jr, useSupport=False,
                                       # the armature current's scale: its absolute
                                       # tolerance (see sp7.parameters)
                                       la={"i": {"nominal": self.IaNominal}})
        self.idealGear = IdealGear(ratio=self.ratio)
        self.angleSensor = AngleSensor()
        connect(self.phi_ref, self.positionController.u_s)
        connect(self.angleSensor.phi, self.positionController.u_m)
        connect(self.positionController.y, self.currentController.u_s)
        connect(self.currentSensor.i, self.currentController.u_m)
        connect(self.currentController.y, self.signalVoltage.v)
        connect(self.signalVoltage.p, self.currentSensor.p)
        connect(self.currentSensor.n, self.dcpm.pin_ap)
        connect(self.dcpm.pin_an, self.signalVoltage.n)
        connect(self.signalVoltage.n, self.ground.p)
        connect(self.dcpm.flange, self.idealGear.flange_a)
        connect(self.idealGear.flange_b, self.flange_b)
        connect(self.flange_b, self.angleSensor.flange)

    def equations(self):
        d = self.dcpm
        return [self.current == d.ia, self.voltage == d.va, self.torque == d.tauElectrical,
                self.power == d.va * d.ia]

    def initial_equations(self):
        if not self.steadyStateInit:
            return []
        phi = self.flange_b.phi
        return [der(phi) == 0, der(der(phi)) == 0, der(self.dcpm.ia) == 0]


def _axis(motor: dict, axis: dict) -> DCPositionAxis:
    return DCPositionAxis(**motor, **axis)


class ControlUnit(Component):
    """Seven DCPositionAxis: ``axis[1..6]`` for the legs (LEG_MOTOR, LEG_AXIS) and
    ``axis[7]`` for j_vertical (VERTICAL_MOTOR, VERTICAL_AXIS). ``u[1..7]``: the table's
    columns; legs 1..6 go through ``gain[i]`` (k = g_i = +1/-1) to their axis, j_vertical
    directly. ``flange_b[1..7]``: the joint axis flanges."""

    def __init__(self, gains=(1.0, -1.0, 1.0, -1.0, 1.0, -1.0), **modifiers):
        super().__init__(**modifiers)
        self.gains = [float(g) for g in gains]

    def build(self):
        self.u = RealInput(shape=7, unit="rad", description="Joint set-points from the table "
                                                            "(legs as g_i*q_i)")
        self.gain = [Gain(k=g) for g in self.gains]
        self.axis = [_axis(LEG_MOTOR, LEG_AXIS) for _ in range(6)] + \
            [_axis(VERTICAL_MOTOR, VERTICAL_AXIS)]
        self.flange_b = [Flange_b() for _ in range(7)]
        for i in range(6):
            connect(self.u[i], self.gain[i].u)
            connect(self.gain[i].y, self.axis[i].phi_ref)
        connect(self.u[6], self.axis[6].phi_ref)
        for i in range(7):
            connect(self.axis[i].flange_b, self.flange_b[i])
