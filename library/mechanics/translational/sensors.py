"""Modelica.Mechanics.Translational.Sensors: ideal sensors with RealOutput signals.

Absolute sensors take no force (flange.f = 0); relative sensors either take no force
(position, speed) or are rigid and pass it through (force, power).
"""
from __future__ import annotations

from acausal import RealOutput, Variable, der

from .interfaces import PartialAbsoluteSensor, PartialRelativeSensor


class PositionSensor(PartialAbsoluteSensor):
    """Absolute position: s = flange.s [m]."""
    s = RealOutput(unit="m", description="Absolute position of flange as output signal")

    def equations(self):
        return super().equations() + [self.s == self.flange.s]


class SpeedSensor(PartialAbsoluteSensor):
    """Absolute velocity: v = der(flange.s) [m/s]."""
    v = RealOutput(unit="m/s", description="Absolute velocity of flange as output signal")

    def equations(self):
        return super().equations() + [self.v == der(self.flange.s)]


class AccSensor(PartialAbsoluteSensor):
    """Absolute acceleration: v = der(flange.s), a = der(v) [m/s2]."""
    v = Variable(unit="m/s", description="Absolute velocity of flange")
    a = RealOutput(unit="m/s2", description="Absolute acceleration of flange as output signal")

    def equations(self):
        return super().equations() + [self.v == der(self.flange.s), self.a == der(self.v)]


class ForceSensor(PartialRelativeSensor):
    """Force between two flanges: flange_a.s = flange_b.s, f = flange_a.f [N]."""
    f = RealOutput(unit="N", description="Force in flange_a and flange_b (f = flange_a.f = "
                                         "-flange_b.f) as output signal")

    def equations(self):
        return super().equations() + [self.flange_a.s == self.flange_b.s,
                                      self.flange_a.f == self.f]


class RelPositionSensor(PartialRelativeSensor):
    """Relative position: s_rel = flange_b.s - flange_a.s [m]; takes no force."""
    s_rel = RealOutput(unit="m", description="Distance between two flanges (= flange_b.s - "
                                             "flange_a.s) as output signal")

    def equations(self):
        return super().equations() + [self.s_rel == self.flange_b.s - self.flange_a.s,
                                      0 == self.flange_a.f]


class RelSpeedSensor(PartialRelativeSensor):
    """Relative velocity: v_rel = der(flange_b.s - flange_a.s) [m/s]; takes no force."""
    s_rel = Variable(unit="m", description="Distance between the two flanges (flange_b.s - "
                                           "flange_a.s)")
    v_rel = RealOutput(unit="m/s", description="Relative velocity between two flanges (= "
                                               "der(flange_b.s) - der(flange_a.s)) as output "
                                               "signal")

    def equations(self):
        return super().equations() + [self.s_rel == self.flange_b.s - self.flange_a.s,
                                      self.v_rel == der(self.s_rel),
                                      0 == self.flange_a.f]


class PowerSensor(PartialRelativeSensor):
    """Power through the flanges: flange_a.s = flange_b.s, power = flange_a.f*der(flange_a.s)
    [W]."""
    power = RealOutput(unit="W", description="Power in flange flange_a as output signal")

    def equations(self):
        return super().equations() + [self.flange_a.s == self.flange_b.s,
                                      self.power == self.flange_a.f * der(self.flange_a.s)]
