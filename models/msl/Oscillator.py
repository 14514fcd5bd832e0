"""Modelica.Mechanics.Translational.Examples.Oscillator (MSL 4.0.0): initial conditions.

Two sine-forced (1 N, f = 15.9155 Hz, i.e. 100 rad/s) mass-spring systems: a mass (m = 1 kg,
L = 1 m, starting at s = -0.5 m at rest) on a spring (c = 1e4 N/m, s_rel0 = 1 m) to a fixed
point at s0 = 1 m. The forcing is at the undamped natural frequency sqrt(c/m) = 100 rad/s, so
the amplitude of mass1 grows linearly; the second system has a damper (d = 10 N.s/m) in
parallel with its spring and settles to a steady oscillation.
"""
from acausal import Experiment, Model, connect
from acausal.library.blocks.sources import Sine
from acausal.library.mechanics.translational.components import Damper, Fixed, Mass, Spring
from acausal.library.mechanics.translational.sources import Force


class Oscillator(Model):
    """Oscillator of MSL's Translational library: use of initial conditions."""
    experiment = Experiment(stop_time=1.0, interval=0.001)

    def build(self):
        self.mass1 = Mass(L=1, s={"start": -0.5, "fixed": True},
                          v={"start": 0, "fixed": True}, m=1)
        self.spring1 = Spring(s_rel0=1, c=10000)
        self.fixed1 = Fixed(s0=1)
        self.force1 = Force()
        self.sine1 = Sine(f=15.9155)
        self.mass2 = Mass(L=1, s={"start": -0.5, "fixed": True},
                          v={"start": 0, "fixed": True}, m=1)
        self.spring2 = Spring(s_rel0=1, c=10000)
        self.fixed2 = Fixed(s0=1)
        self.force2 = Force()
        self.sine2 = Sine(f=15.9155)
        self.damper1 = Damper(d=10)
        connect(self.mass1.flange_b, self.spring1.flange_a)
        connect(self.spring2.flange_a, self.damper1.flange_a)
        connect(self.mass2.flange_b, self.spring2.flange_a)
        connect(self.damper1.flange_b, self.spring2.flange_b)
        connect(self.sine1.y, self.force1.f)
        connect(self.sine2.y, self.force2.f)
        connect(self.spring1.flange_b, self.fixed1.flange)
        connect(self.force2.flange, self.mass2.flange_a)
        connect(self.force1.flange, self.mass1.flange_a)
        connect(self.spring2.flange_b, self.fixed2.flange)
