"""Modelica.Mechanics.MultiBody.Examples.Elementary.PendulumWithSpringDamper (MSL 4.0.0).

A body (m = 1 kg, I = diag(1, 1, 1) kg.m2) on a prismatic joint that is itself carried by a
revolute joint at the end of a 0.3 m bar; a 3-D spring (c = 20 N/m, unstretched 0.2 m) and a
damper (d = 1 N.s/m) act in parallel between the bar end and the body. The prismatic joint
starts at s = 0.5 m, v = 0 and the revolute joint at phi = 0, w = 0 (all fixed).
"""
from acausal import Experiment, Model, Parameter, connect
from acausal.library.mechanics import multibody as mb


class PendulumWithSpringDamper(Model):
    """Simple spring/damper/mass system."""
    experiment = Experiment(stop_time=10.0, interval=0.002, tolerance=1e-6)
    animation = Parameter(True, description="= true, if animation shall be enabled")

    def build(self):
        self.world = mb.World(axisLength=0.6)
        self.body1 = mb.Body(m=1, animation=self.animation, I_11=1, I_22=1, I_33=1,
                             r_CM=[0, 0, 0], cylinderDiameter=0.05, sphereDiameter=0.2)
        self.bar1 = mb.FixedTranslation(animation=self.animation, r=[0.3, 0, 0])
        self.spring1 = mb.Spring(coilWidth=0.01, numberOfWindings=5, c=20, s_unstretched=0.2)
        self.damper1 = mb.Damper(d=1, length_a=0.1, diameter_a=0.08, animation=False)
        self.revolute = mb.Revolute(phi={"fixed": True}, w={"fixed": True})
        self.prismatic = mb.Prismatic(boxWidth=0.04, boxColor=(255, 65, 65),
                                      s={"fixed": True, "start": 0.5}, v={"fixed": True})
        connect(self.world.frame_b, self.bar1.frame_a)
        connect(self.revolute.frame_a, self.bar1.frame_b)
        connect(self.prismatic.frame_a, self.revolute.frame_b)
        connect(self.damper1.frame_a, self.bar1.frame_b)
        connect(self.damper1.frame_b, self.prismatic.frame_b)
        connect(self.spring1.frame_a, self.bar1.frame_b)
        connect(self.spring1.frame_b, self.prismatic.frame_b)
        connect(self.body1.frame_a, self.prismatic.frame_b)
