"""Modelica.Mechanics.MultiBody.Examples.Elementary.SpringMassSystem (MSL 4.0.0).

Two point-like bodies (m = 1 kg) on prismatic joints along -y in uniform gravity. body1 hangs
on a 1-D Translational spring (c = 30 N/m, unstretched 0.1 m) between the support and axis
flanges of prismatic joint p1; body2 hangs on a 3-D Forces.Spring (same data) between the
end of the fixed bars and the body. Both joints start at s = 0.1 m, v = 0 (fixed). The two
systems are identical, so p1 and p2 move alike.
"""
from acausal import Experiment, Model, connect
from acausal.library.mechanics import multibody as mb
from acausal.library.mechanics import translational as trans


class SpringMassSystem(Model):
    """Mass attached with a spring to the world frame."""
    experiment = Experiment(stop_time=5.0, interval=0.001, tolerance=1e-6)

    def build(self):
        self.world = mb.World()
        self.p1 = mb.Prismatic(useAxisFlange=True, n=[0, -1, 0], boxWidth=0.05,
                               s={"fixed": True, "start": 0.1}, v={"fixed": True})
        self.spring1 = trans.Spring(c=30, s_rel0=0.1)
        self.body1 = mb.Body(m=1, sphereDiameter=0.2, r_CM=[0, 0, 0])
        self.bar1 = mb.FixedTranslation(r=[0.3, 0, 0])
        self.bar2 = mb.FixedTranslation(r=[0.3, 0, 0])
        self.body2 = mb.Body(m=1, sphereDiameter=0.2, r_CM=[0, 0, 0])
        self.p2 = mb.Prismatic(useAxisFlange=True, n=[0, -1, 0], boxWidth=0.05,
                               stateSelect="always", s={"fixed": True, "start": 0.1},
                               v={"fixed": True})
        self.spring2 = mb.Spring(c=30, s_unstretched=0.1, width=0.1)
        connect(self.body1.frame_a, self.p1.frame_b)
        connect(self.world.frame_b, self.bar1.frame_a)
        connect(self.bar1.frame_b, self.p1.frame_a)
        connect(self.spring1.flange_b, self.p1.axis)
        connect(self.bar1.frame_b, self.bar2.frame_a)
        connect(self.bar2.frame_b, self.p2.frame_a)
        connect(self.p2.frame_b, self.body2.frame_a)
        connect(self.bar2.frame_b, self.spring2.frame_a)
        connect(self.body2.frame_a, self.spring2.frame_b)
        connect(self.spring1.flange_a, self.p1.support)
