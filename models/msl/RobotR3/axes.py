"""Utilities.AxisType1 and AxisType2: one robot axis (controller, motor, gearbox)."""
from __future__ import annotations

from acausal import Component, Parameter, connect
from acausal.library.blocks.sources import Constant
from acausal.library.mechanics.rotational.interfaces import Flange_b
from acausal.library.mechanics.rotational.sensors import AccSensor, AngleSensor, SpeedSensor

from .buses import AxisControlBus
from .controller import Controller
from .gears import GearType1, GearType2
from .initialize_flange import InitializeFlange
from .motor import Motor


class AxisType2(Component):
    """Axis model of the r3 joints 4, 5, 6: controller, motor (with current controller) and
    gearbox (GearType2: no elasticity).

    The axis takes the reference angle, speed and acceleration of its joint from
    axisControlBus (angle_ref, speed_ref) and puts its measurements on it (angle, speed,
    acceleration of ``flange``; the motor adds motorAngle, motorSpeed and current, the
    controller current_ref). ``initializeFlange`` (stateSelect = prefer) starts the joint at
    angle_ref and speed_ref with zero acceleration, so the joint angle and speed are the
    preferred states.
    """
    kp = Parameter(10.0, description="Gain of position controller")
    ks = Parameter(1.0, description="Gain of speed controller")
    Ts = Parameter(0.01, unit="s", description="Time constant of integrator of speed "
                                               "controller")
    k = Parameter(1.1616, description="Gain of motor")
    w = Parameter(4590.0, description="Time constant of motor")
    D = Parameter(0.6, description="Damping constant of motor")
    J = Parameter(0.0013, unit="kg.m2", min=0, description="Moment of inertia of motor")
    ratio = Parameter(-105.0, description="Gear ratio")
    Rv0 = Parameter(0.4, unit="N.m", description="Viscous friction torque at zero velocity")
    Rv1 = Parameter(0.13 / 160, unit="N.m.s/rad", description="Viscous friction coefficient")
    peak = Parameter(1.0, description="Maximum static friction torque is peak*Rv0 (peak >= 1)")
    flange = Flange_b()
    axisControlBus = AxisControlBus()

    def _gear(self):
        """MSL's replaceable ``gear`` (AxisType1 redeclares it)."""
        return GearType2(Rv0=self.Rv0, Rv1=self.Rv1, peak=self.peak, i=self.ratio)

    def build(self):
        self.gear = self._gear()
        self.motor = Motor(J=self.J, k=self.k, w=self.w, D=self.D)
        self.controller = Controller(kp=self.kp, ks=self.ks, Ts=self.Ts, ratio=self.ratio)
        self.angleSensor = AngleSensor()
        self.speedSensor = SpeedSensor()
        self.accSensor = AccSensor()
        self.initializeFlange = InitializeFlange(stateSelect="prefer")
        self.const = Constant(k=0)
        bus = self.axisControlBus
        connect(self.gear.flange_b, self.flange)
        connect(self.gear.flange_b, self.angleSensor.flange)
        connect(self.gear.flange_b, self.speedSensor.flange)
        connect(self.motor.flange_motor, self.gear.flange_a)
        connect(self.gear.flange_b, self.accSensor.flange)
        connect(self.motor.axisControlBus, bus)
        connect(self.angleSensor.phi, bus.angle)
        connect(self.speedSensor.w, bus.speed)
        connect(self.accSensor.a, bus.acceleration)
        connect(bus.angle_ref, self.initializeFlange.phi_start)
        connect(bus.speed_ref, self.initializeFlange.w_start)
        connect(self.initializeFlange.flange, self.flange)
        connect(self.const.y, self.initializeFlange.a_start)
        connect(self.controller.axisControlBus, bus)


class AxisType1(AxisType2):
    """Axis model of the r3 joints 1, 2, 3: AxisType2 with the elastic gearbox GearType1
    (spring constant c [N.m/rad], damper constant cd [N.m.s/rad]).

    Note that, as in MSL, ``peak`` reaches GearType1 but GearType1 does not use it.
    """
    c = Parameter(43.0, unit="N.m/rad", description="Spring constant")
    cd = Parameter(0.005, unit="N.m.s/rad", description="Damper constant")

    def _gear(self):
        return GearType1(Rv0=self.Rv0, Rv1=self.Rv1, peak=self.peak, i=self.ratio, c=self.c,
                         d=self.cd)
