"""Modelica.Mechanics.MultiBody.Examples.Elementary.FreeBody (MSL 4.0.0).

A free-flying body (BodyShape, m = 1 kg, I = diag(1, 1, 1) kg.m2, 0.4 m long, centre of mass
at 0.2 m) hangs in uniform gravity on two springs (c = 20 N/m, unstretched length 0): spring1
from the world origin to the body's frame_a, spring2 from a point 0.8 m along the world x axis
to its frame_b. The body starts at r_0 = {0.2, -0.5, 0.1} m at rest, rotated by 10 degrees
about each Cardan axis. The body is the root of the connection graph and carries the 12
free-motion states.
"""
from acausal import Experiment, Model, connect
from acausal.library.mechanics import multibody as mb


class FreeBody(Model):
    """Free flying body attached by two springs to environment."""
    experiment = Experiment(stop_time=10.0, interval=0.002, tolerance=1e-6)

    def build(self):
        self.world = mb.World()
        self.bar2 = mb.FixedTranslation(r=[0.8, 0, 0], animation=False)
        self.spring1 = mb.Spring(width=0.1, coilWidth=0.005, numberOfWindings=5, c=20,
                                 s_unstretched=0)
        self.body = mb.BodyShape(m=1, I_11=1, I_22=1, I_33=1, r=[0.4, 0, 0],
                                 r_CM=[0.2, 0, 0], width=0.05,
                                 r_0={"start": [0.2, -0.5, 0.1], "fixed": True},
                                 v_0={"fixed": True}, angles_fixed=True, w_0_fixed=True,
                                 angles_start=[0.174532925199433] * 3)
        self.spring2 = mb.Spring(c=20, s_unstretched=0, width=0.1, coilWidth=0.005,
                                 numberOfWindings=5)
        connect(self.bar2.frame_a, self.world.frame_b)
        connect(self.spring1.frame_b, self.body.frame_a)
        connect(self.bar2.frame_b, self.spring2.frame_a)
        connect(self.spring1.frame_a, self.world.frame_b)
        connect(self.body.frame_b, self.spring2.frame_b)
