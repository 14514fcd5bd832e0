"""Modelica.Mechanics.Rotational.Examples.First (MSL 4.0.0): a simple drive train.

A sinusoidal torque (amplitude 10 N.m, 5 Hz) acts through a Torque source on the motor
inertia (0.1 kg.m2), an ideal gear (ratio 10), the gear-side inertia (2 kg.m2), a spring
(c = 1e4 N.m/rad) and the load inertia (2 kg.m2). A damper (d = 10 N.m.s/rad) in the gear
bearing ties the gear-side flange to the housing; source and gear are mounted on the same
fixed housing. Linear, no events; the gear couples inertia1 and inertia2 rigidly, so four
states remain.
"""
from acausal import Experiment, Model, Parameter, connect
from acausal.library.blocks.sources import Sine
from acausal.library.mechanics.rotational.components import (Damper, Fixed, IdealGear,
                                                             Inertia, Spring)
from acausal.library.mechanics.rotational.sources import Torque


class First(Model):
    """First example of MSL's Rotational library: simple drive train."""
    experiment = Experiment(stop_time=1.0, interval=0.001)

    amplitude = Parameter(10.0, unit="N.m", description="Amplitude of driving torque")
    f = Parameter(5.0, unit="Hz", description="Frequency of driving torque")
    Jmotor = Parameter(0.1, unit="kg.m2", min=0, description="Motor inertia")
    Jload = Parameter(2.0, unit="kg.m2", min=0, description="Load inertia")
    ratio = Parameter(10.0, description="Gear ratio")
    damping = Parameter(10.0, description="Damping in bearing of gear")

    def build(self):
        self.fixed = Fixed()
        self.torque = Torque(useSupport=True)
        self.inertia1 = Inertia(J=self.Jmotor)
        self.idealGear = IdealGear(ratio=self.ratio, useSupport=True)
        self.inertia2 = Inertia(J=2, phi={"fixed": True, "start": 0},
                                w={"fixed": True, "start": 0})
        self.spring = Spring(c=1.e4, phi_rel={"fixed": True})
        self.inertia3 = Inertia(J=self.Jload, w={"fixed": True, "start": 0})
        self.damper = Damper(d=self.damping)
        self.sine = Sine(amplitude=self.amplitude, f=self.f)
        connect(self.inertia1.flange_b, self.idealGear.flange_a)
        connect(self.idealGear.flange_b, self.inertia2.flange_a)
        connect(self.inertia2.flange_b, self.spring.flange_a)
        connect(self.spring.flange_b, self.inertia3.flange_a)
        connect(self.damper.flange_a, self.inertia2.flange_b)
        connect(self.damper.flange_b, self.fixed.flange)
        connect(self.sine.y, self.torque.tau)
        connect(self.torque.support, self.fixed.flange)
        connect(self.idealGear.support, self.fixed.flange)
        connect(self.torque.flange, self.inertia1.flange_a)
