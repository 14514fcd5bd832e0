"""Modelica.Mechanics.Rotational.Sensors: ideal sensors with RealOutput signals.

Absolute sensors take no torque (flange.tau = 0); relative sensors either take no torque
(angle, speed) or are rigid and pass it through (torque, power).
"""
from __future__ import annotations

from acausal import RealOutput, Variable, der

from .interfaces import PartialAbsoluteSensor, PartialRelativeSensor


class AngleSensor(PartialAbsoluteSensor):
    """Absolute flange angle: phi = flange.phi [rad]."""
    phi = RealOutput(unit="rad", display_unit="deg",
                     description="Absolute angle of flange as output signal")

    def equations(self):
        return super().equations() + [self.phi == self.flange.phi]


class SpeedSensor(PartialAbsoluteSensor):
    """Absolute flange angular velocity: w = der(flange.phi) [rad/s]."""
    w = RealOutput(unit="rad/s", description="Absolute angular velocity of flange as output "
                                             "signal")

    def equations(self):
        return super().equations() + [self.w == der(self.flange.phi)]


class AccSensor(PartialAbsoluteSensor):
    """Absolute flange angular acceleration: w = der(flange.phi), a = der(w) [rad/s2]."""
    w = Variable(unit="rad/s", description="Absolute angular velocity of flange")
    a = RealOutput(unit="rad/s2", description="Absolute angular acceleration of flange as "
                                              "output signal")

    def equations(self):
        return super().equations() + [self.w == der(self.flange.phi), self.a == der(self.w)]


class TorqueSensor(PartialRelativeSensor):
    """Torque between two flanges: flange_a.phi = flange_b.phi, tau = flange_a.tau [N.m]."""
    tau = RealOutput(unit="N.m", description="Torque in flange flange_a and flange_b "
                                             "(tau = flange_a.tau = -flange_b.tau) as output "
                                             "signal")

    def equations(self):
        return super().equations() + [self.flange_a.phi == self.flange_b.phi,
                                      self.flange_a.tau == self.tau]


class RelAngleSensor(PartialRelativeSensor):
    """Relative angle: phi_rel = flange_b.phi - flange_a.phi [rad]; takes no torque."""
    phi_rel = RealOutput(unit="rad", display_unit="deg",
                         description="Relative angle between two flanges (= flange_b.phi - "
                                     "flange_a.phi) as output signal")

    def equations(self):
        return super().equations() + [self.phi_rel == self.flange_b.phi - self.flange_a.phi,
                                      0 == self.flange_a.tau]


class RelSpeedSensor(PartialRelativeSensor):
    """Relative angular velocity: w_rel = der(flange_b.phi - flange_a.phi) [rad/s]."""
    phi_rel = Variable(unit="rad", description="Relative angle between two flanges "
                                               "(flange_b.phi - flange_a.phi)")
    w_rel = RealOutput(unit="rad/s", description="Relative angular velocity between two "
                                                 "flanges (= der(flange_b.phi) - "
                                                 "der(flange_a.phi)) as output signal")

    def equations(self):
        return super().equations() + [self.phi_rel == self.flange_b.phi - self.flange_a.phi,
                                      self.w_rel == der(self.phi_rel),
                                      0 == self.flange_a.tau]


class PowerSensor(PartialRelativeSensor):
    """Power through the flanges: flange_a.phi = flange_b.phi,
    power = flange_a.tau*der(flange_a.phi) [W]."""
    power = RealOutput(unit="W", description="Power in flange flange_a as output signal")

    def equations(self):
        return super().equations() + [self.flange_a.phi == self.flange_b.phi,
                                      self.power == self.flange_a.tau * der(self.flange_a.phi)]
