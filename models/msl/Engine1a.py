"""Modelica.Mechanics.MultiBody.Examples.Loops.Engine1a (MSL 4.0.0, with
Loops.Utilities.Engine1Base).

A one-cylinder engine without gas force: a crank shaft (crank1..crank4 on the revolute joint
``bearing``, driven through its axis by an inertia J = 1 kg.m2 that starts at w = 10 rad/s),
a connecting rod and a piston in the cylinder (prismatic joint along -y). The planar loop is
closed by a RevolutePlanarLoopConstraint (b2), which states only 2 position constraints, so
no orientation residue is needed and the connection graph has no loop. One degree of freedom:
inertia.phi and inertia.w are the states (stateSelect always).
"""
from acausal import Experiment, Model, connect
from acausal.library.mechanics import multibody as mb
from acausal.library.mechanics import rotational as rot


class Engine1a(Model):
    """Model of one cylinder engine."""
    experiment = Experiment(stop_time=5.0, interval=0.001, tolerance=1e-6)

    def build(self):
        # Engine1Base
        self.world = mb.World()
        self.piston = mb.BodyCylinder(diameter=0.1, r=[0, -0.1, 0])
        self.connectingRod = mb.BodyBox(widthDirection=[1, 0, 0], width=0.02, height=0.06,
                                        color=(0, 0, 200), r=[0, -0.2, 0])
        self.bearing = mb.Revolute(useAxisFlange=True, n=[1, 0, 0], cylinderLength=0.02,
                                   cylinderDiameter=0.05)
        self.inertia = rot.Inertia(stateSelect="always", J=1, w={"fixed": True, "start": 10},
                                   phi={"fixed": True, "start": 0.0})
        self.crank1 = mb.BodyCylinder(diameter=0.05, r=[0.1, 0, 0])
        self.crank2 = mb.BodyBox(height=0.05, widthDirection=[1, 0, 0], width=0.02,
                                 r=[0, 0.1, 0])
        self.crank3 = mb.BodyCylinder(r=[0.1, 0, 0], diameter=0.03)
        self.crank4 = mb.BodyBox(height=0.05, widthDirection=[1, 0, 0], width=0.02,
                                 r=[0, -0.1, 0])
        self.mid = mb.FixedTranslation(r=[0.05, 0, 0])
        self.cylPosition = mb.FixedTranslation(animation=False, r=[0.15, 0.45, 0])
        connect(self.world.frame_b, self.bearing.frame_a)
        connect(self.crank2.frame_a, self.crank1.frame_b)
        connect(self.bearing.frame_b, self.crank1.frame_a)
        connect(self.world.frame_b, self.cylPosition.frame_a)
        connect(self.crank3.frame_b, self.crank4.frame_a)
        connect(self.inertia.flange_b, self.bearing.axis)
        connect(self.crank2.frame_b, self.crank3.frame_a)
        connect(self.crank2.frame_b, self.mid.frame_a)
        # Engine1a
        self.b1 = mb.Revolute(n=[1, 0, 0], cylinderLength=0.02, cylinderDiameter=0.05)
        self.b2 = mb.RevolutePlanarLoopConstraint(n=[1, 0, 0], cylinderLength=0.02,
                                                  cylinderDiameter=0.05)
        self.cylinder = mb.Prismatic(boxWidth=0.02, n=[0, -1, 0], s={"start": 0.15})
        connect(self.cylPosition.frame_b, self.cylinder.frame_a)
        connect(self.b2.frame_a, self.mid.frame_b)
        connect(self.b2.frame_b, self.connectingRod.frame_b)
        connect(self.connectingRod.frame_a, self.b1.frame_b)
        connect(self.b1.frame_a, self.piston.frame_b)
        connect(self.cylinder.frame_b, self.piston.frame_a)
