"""Modelica.Mechanics.MultiBody.Examples.Elementary.DoublePendulum (MSL 4.0.0).

Two box-shaped bodies (0.5 m long, 0.06 m wide and high, steel) on two revolute joints about
the z axis in uniform gravity; a rotational damper (d = 0.1 N.m.s/rad) acts on the first
joint. Both joints start at phi = 0, w = 0 (fixed). Tree structure, 4 states.
"""
from acausal import Experiment, Model, connect
from acausal.library.mechanics import multibody as mb
from acausal.library.mechanics import rotational as rot


class DoublePendulum(Model):
    """Simple double pendulum with two revolute joints and two bodies."""
    experiment = Experiment(stop_time=3.0, interval=6e-4, tolerance=1e-6)

    def build(self):
        self.world = mb.World()
        self.revolute1 = mb.Revolute(useAxisFlange=True, phi={"fixed": True},
                                     w={"fixed": True})
        self.damper = rot.Damper(d=0.1)
        self.boxBody1 = mb.BodyBox(r=[0.5, 0, 0], width=0.06)
        self.revolute2 = mb.Revolute(phi={"fixed": True}, w={"fixed": True})
        self.boxBody2 = mb.BodyBox(r=[0.5, 0, 0], width=0.06)
        connect(self.damper.flange_b, self.revolute1.axis)
        connect(self.revolute1.support, self.damper.flange_a)
        connect(self.revolute1.frame_b, self.boxBody1.frame_a)
        connect(self.revolute2.frame_b, self.boxBody2.frame_a)
        connect(self.boxBody1.frame_b, self.revolute2.frame_a)
        connect(self.world.frame_b, self.revolute1.frame_a)
