"""Utilities.Motor: the r3 motor with its analog current controller."""
from __future__ import annotations

from acausal import Parameter, connect, der
from acausal.library.blocks.math import Gain
from acausal.library.electrical.analog.basic import (Capacitor, Ground, Inductor, Resistor,
                                                     RotationalEMF)
from acausal.library.electrical.analog.ideal import IdealOpAmp
from acausal.library.electrical.analog.sensors import CurrentSensor
from acausal.library.electrical.analog.sources import SignalVoltage
from acausal.library.mechanics.rotational.components import Inertia
from acausal.library.mechanics.rotational.interfaces import Flange_b
from acausal.library.mechanics.rotational.sensors import AngleSensor, SpeedSensor
from acausal import Component

from .buses import AxisControlBus


class Motor(Component):
    """Motor model including the current controller of the r3 motors (MSL's circuit and
    instance names).

    The reference current current_ref (bus) is the voltage Vs.v = current_ref*1 V/A
    (convert2) behind Rd2; the measured current hall1.i appears as hall2.v = i*1 V/A
    (convert1) behind Rd3. The ideal op-amp ``diff`` with Rd1..Rd4 (100 Ohm) forms their
    difference, ``OpI`` with Ri = 10 Ohm and C = 0.004*D/w [F] integrates it (PI), and the
    power stage ``power`` (gain set by Rp1 = 200 Ohm, Rp2 = 50 Ohm) drives the armature,
    Ra = 250 Ohm and La = 250/(2*D*w) [H], of the RotationalEMF ``emf`` (k [N.m/A]) on the
    motor inertia Jmotor (J [kg.m2]). Sensors ``phi`` and ``speed`` give motorAngle and
    motorSpeed, ``hall1`` the current. Initial equations: the controller starts in steady
    state, der(C.v) = 0 and der(La.i) = 0. w_max and i_max are MSL's (unused) data.
    """
    J = Parameter(0.0013, unit="kg.m2", min=0, description="Moment of inertia of motor")
    k = Parameter(1.1616, description="Gain of motor")
    w = Parameter(4590.0, description="Time constant of motor")
    D = Parameter(0.6, description="Damping constant of motor")
    w_max = Parameter(315.0, unit="rad/s", description="Maximum speed of motor")
    i_max = Parameter(9.0, unit="A", description="Maximum current of motor")
    flange_motor = Flange_b()
    axisControlBus = AxisControlBus()

    def build(self):
        self.Vs = SignalVoltage()
        self.power = IdealOpAmp()
        self.diff = IdealOpAmp()
        self.emf = RotationalEMF(k=self.k, useSupport=False)
        self.La = Inductor(L=250 / (2 * self.D * self.w))
        self.Ra = Resistor(R=250)
        self.Rd2 = Resistor(R=100)
        self.C = Capacitor(C=0.004 * self.D / self.w)
        self.OpI = IdealOpAmp()
        self.Ri = Resistor(R=10)
        self.Rd1 = Resistor(R=100)
        self.Rp1 = Resistor(R=200)
        self.Rp2 = Resistor(R=50)
        self.Rd4 = Resistor(R=100)
        self.hall2 = SignalVoltage()
        self.Rd3 = Resistor(R=100)
        self.g1 = Ground()
        self.g2 = Ground()
        self.g3 = Ground()
        self.hall1 = CurrentSensor()
        self.g4 = Ground()
        self.g5 = Ground()
        self.phi = AngleSensor()
        self.speed = SpeedSensor()
        self.Jmotor = Inertia(J=self.J)
        self.convert1 = Gain(k=1)
        self.convert2 = Gain(k=1)
        bus = self.axisControlBus
        connect(self.La.n, self.emf.p)
        connect(self.Ra.n, self.La.p)
        connect(self.Rd2.n, self.diff.n1)
        connect(self.C.n, self.OpI.p2)
        connect(self.OpI.p2, self.power.p1)
        connect(self.Vs.p, self.Rd2.p)
        connect(self.diff.n1, self.Rd1.p)
        connect(self.Rd1.n, self.diff.p2)
        connect(self.diff.p2, self.Ri.p)
        connect(self.Ri.n, self.OpI.n1)
        connect(self.OpI.n1, self.C.p)
        connect(self.power.n1, self.Rp1.p)
        connect(self.power.p2, self.Rp1.n)
        connect(self.Rp1.p, self.Rp2.p)
        connect(self.power.p2, self.Ra.p)
        connect(self.Rd3.p, self.hall2.p)
        connect(self.Rd3.n, self.diff.p1)
        connect(self.Rd3.n, self.Rd4.p)
        connect(self.Vs.n, self.g1.p)
        connect(self.g2.p, self.hall2.n)
        connect(self.Rd4.n, self.g3.p)
        connect(self.g3.p, self.OpI.p1)
        connect(self.g5.p, self.Rp2.n)
        connect(self.emf.n, self.hall1.p)
        connect(self.hall1.n, self.g4.p)
        connect(self.emf.flange, self.phi.flange)
        connect(self.emf.flange, self.speed.flange)
        connect(self.OpI.n2, self.power.n2)
        connect(self.OpI.p1, self.OpI.n2)
        connect(self.OpI.p1, self.diff.n2)
        connect(self.Jmotor.flange_b, self.flange_motor)
        connect(self.phi.phi, bus.motorAngle)
        connect(self.speed.w, bus.motorSpeed)
        connect(self.hall1.i, bus.current)
        connect(self.hall1.i, self.convert1.u)
        connect(self.convert1.y, self.hall2.v)
        connect(self.convert2.u, bus.current_ref)
        connect(self.convert2.y, self.Vs.v)
        connect(self.emf.flange, self.Jmotor.flange_a)

    def initial_equations(self):
        # the motor starts in steady state
        return [der(self.C.v) == 0, der(self.La.i) == 0]
