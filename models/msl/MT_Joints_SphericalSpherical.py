"""ModelicaTest.MultiBody.Joints.SphericalSpherical (MSL 4.0.0).

A SphericalSpherical rod (rodLength = {1,0.2,0}*{1,0.2,0} = 1.04 m, point mass m = 1 kg in
its middle) from the world origin to a prismatic joint (along x) whose frame_b is fixed at
{1, 0.2, 0}. The rod length and the fixed point leave no degree of freedom: positions are
constant, and the frames carry the constant reaction forces of the point mass's weight.
"""
from acausal import Experiment, Model, connect
from acausal.library.mechanics import multibody as mb


class MT_Joints_SphericalSpherical(Model):
    """SphericalSpherical joint with point mass in a closed chain without degrees of freedom."""
    experiment = Experiment(stop_time=1.1, interval=0.00022, tolerance=1e-6)

    def build(self):
        self.world = mb.World(animateWorld=False, animateGravity=False)
        self.sphericalSpherical = mb.SphericalSpherical(rodLength=1.0 * 1 + 0.2 * 0.2, m=1,
                                                        rRod_0={"start": [1, 0.2, 0]})
        self.Prismatic1 = mb.Prismatic(animation=False)
        self.Fixed1 = mb.Fixed(r=[1, 0.2, 0], animation=False)
        connect(self.world.frame_b, self.sphericalSpherical.frame_a)
        connect(self.sphericalSpherical.frame_b, self.Prismatic1.frame_a)
        connect(self.Prismatic1.frame_b, self.Fixed1.frame_b)
