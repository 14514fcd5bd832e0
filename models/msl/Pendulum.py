"""Modelica.Mechanics.MultiBody.Examples.Elementary.Pendulum (MSL 4.0.0).

A body (m = 1 kg, centre of mass 0.5 m from the joint) on a revolute joint about the z axis
in uniform gravity; a rotational damper (d = 0.1 N.m.s/rad) between the joint's support and
axis flanges. The joint starts at phi = 0, w = 0 (fixed). Tree structure, 2 states.
"""
from acausal import Experiment, Model, connect
from acausal.library.mechanics import multibody as mb
from acausal.library.mechanics import rotational as rot


class Pendulum(Model):
    """Simple pendulum with one revolute joint and one body."""
    experiment = Experiment(stop_time=5.0, interval=0.001, tolerance=1e-6)

    def build(self):
        self.world = mb.World(gravityType="UniformGravity")
        self.rev = mb.Revolute(n=[0, 0, 1], useAxisFlange=True, phi={"fixed": True},
                               w={"fixed": True})
        self.damper = rot.Damper(d=0.1)
        self.body = mb.Body(m=1.0, r_CM=[0.5, 0, 0])
        connect(self.world.frame_b, self.rev.frame_a)
        connect(self.damper.flange_b, self.rev.axis)
        connect(self.rev.support, self.damper.flange_a)
        connect(self.body.frame_a, self.rev.frame_b)
