"""Modelica.Mechanics.MultiBody.Examples.Loops.Fourbar1 (MSL 4.0.0).

A spatial four-bar mechanism: revolute joint j1 (about x, driven only by its initial speed
w = 300 deg/s) carries the crank b1; a prismatic joint j2 (along x, 1.2 m from the world
origin) carries b2; the loop is closed through the revolute joints rev, rev1 (on b2's end),
the rod b3 and the revolute joints j3, j4, j5 (x, y and z axes) at the end of b1. The kinematic
loop is cut at one connection (3 equality-constraint residues of the orientation, 3 position
equations); one degree of freedom remains: j1.phi and j1.w are the states (stateSelect always),
the other joint coordinates follow from 5 non-linear loop-closure equations.
"""
from acausal import Experiment, Model, Variable, connect
from acausal.library.mechanics import multibody as mb


class Fourbar1(Model):
    """One kinematic loop with four bars (with only revolute joints; 5 non-linear equations)."""
    experiment = Experiment(stop_time=5.0, interval=0.001, tolerance=1e-6)

    j1_phi = Variable(unit="rad", causality="output", description="Angle of revolute joint j1")
    j2_s = Variable(unit="m", causality="output", description="Distance of prismatic joint j2")
    j1_w = Variable(unit="rad/s", causality="output",
                    description="Axis speed of revolute joint j1")
    j2_v = Variable(unit="m/s", causality="output",
                    description="Axis velocity of prismatic joint j2")

    def build(self):
        self.world = mb.World()
        self.j1 = mb.Revolute(n=[1, 0, 0], stateSelect="always", phi={"fixed": True},
                              w={"start": 5.235987755982989, "fixed": True})
        self.j2 = mb.Prismatic(n=[1, 0, 0], s={"start": -0.2}, boxWidth=0.05)
        self.b1 = mb.BodyCylinder(r=[0, 0.5, 0.1], diameter=0.05)
        self.b2 = mb.BodyCylinder(r=[0, 0.2, 0], diameter=0.05)
        self.b3 = mb.BodyCylinder(r=[-1, 0.3, 0.1], diameter=0.05)
        self.rev = mb.Revolute(n=[0, 1, 0])
        self.rev1 = mb.Revolute()
        self.j3 = mb.Revolute(n=[1, 0, 0])
        self.j4 = mb.Revolute(n=[0, 1, 0])
        self.j5 = mb.Revolute(n=[0, 0, 1])
        self.b0 = mb.FixedTranslation(animation=False, r=[1.2, 0, 0])
        connect(self.j2.frame_b, self.b2.frame_a)
        connect(self.j1.frame_b, self.b1.frame_a)
        connect(self.rev.frame_a, self.b2.frame_b)
        connect(self.rev.frame_b, self.rev1.frame_a)
        connect(self.rev1.frame_b, self.b3.frame_a)
        connect(self.world.frame_b, self.j1.frame_a)
        connect(self.b1.frame_b, self.j3.frame_a)
        connect(self.j3.frame_b, self.j4.frame_a)
        connect(self.j4.frame_b, self.j5.frame_a)
        connect(self.j5.frame_b, self.b3.frame_b)
        connect(self.b0.frame_a, self.world.frame_b)
        connect(self.b0.frame_b, self.j2.frame_a)

    def equations(self):
        return [self.j1_phi == self.j1.phi, self.j2_s == self.j2.s, self.j1_w == self.j1.w,
                self.j2_v == self.j2.v]
