"""Utilities.Controller: the P-PI cascade controller of one axis."""
from __future__ import annotations

from acausal import Parameter, connect
from acausal.library.blocks.continuous import PI
from acausal.library.blocks.interfaces import Block
from acausal.library.blocks.math import Add3, Feedback, Gain

from .buses import AxisControlBus


class Controller(Block):
    """P-PI cascade controller for one axis.

    The references on the bus are those of the gear output; ``ratio`` turns them into motor
    references. Outer position loop: P.y = kp*(ratio*angle_ref - motorAngle); inner speed
    loop: add3.y = ratio*speed_ref + P.y - motorSpeed, and the PI controller
    current_ref = PI.y = ks*(PI.x + add3.y), der(PI.x) = add3.y/Ts (Ts [s]).
    """
    kp = Parameter(10.0, description="Gain of position controller")
    ks = Parameter(1.0, description="Gain of speed controller")
    Ts = Parameter(0.01, unit="s", description="Time constant of integrator of speed "
                                               "controller")
    ratio = Parameter(1.0, description="Gear ratio of gearbox")
    axisControlBus = AxisControlBus()

    def build(self):
        self.gain1 = Gain(k=self.ratio)
        self.PI = PI(k=self.ks, T=self.Ts)
        self.feedback1 = Feedback()
        self.P = Gain(k=self.kp)
        self.add3 = Add3(k3=-1)
        self.gain2 = Gain(k=self.ratio)
        bus = self.axisControlBus
        connect(self.gain1.y, self.feedback1.u1)
        connect(self.feedback1.y, self.P.u)
        connect(self.P.y, self.add3.u2)
        connect(self.gain2.y, self.add3.u1)
        connect(self.add3.y, self.PI.u)
        connect(self.gain2.u, bus.speed_ref)
        connect(self.gain1.u, bus.angle_ref)
        connect(self.feedback1.u2, bus.motorAngle)
        connect(self.add3.u3, bus.motorSpeed)
        connect(self.PI.y, bus.current_ref)
