"""Modelica.Electrical.Analog.Sensors: ideal sensors with Real output signals.

A sensor does not disturb the circuit: a voltage or potential sensor takes no current, a
current sensor has no voltage drop. Outputs keep MSL's names (``v``, ``i``, ``phi``,
``power``).
"""
from __future__ import annotations

from acausal import Component, RealOutput, connect
from acausal.library.blocks.math import Product

from .interfaces import NegativePin, Pin, PositivePin


class PotentialSensor(Component):
    """Absolute potential of a pin: phi = p.v [V];  p.i = 0."""
    p = PositivePin()
    phi = RealOutput(unit="V", description="Absolute voltage potential as output signal")

    def equations(self):
        return [self.p.i == 0, self.phi == self.p.v]


class VoltageSensor(Component):
    """Voltage between two pins: v = p.v - n.v [V];  p.i = n.i = 0."""
    p = PositivePin()
    n = NegativePin()
    v = RealOutput(unit="V", description="Voltage between pin p and n (= p.v - n.v) as output "
                                         "signal")

    def equations(self):
        return [self.p.i == 0, self.n.i == 0, self.v == self.p.v - self.n.v]


class CurrentSensor(Component):
    """Current in a branch, from p to n: i = p.i = -n.i [A];  p.v = n.v."""
    p = PositivePin()
    n = NegativePin()
    i = RealOutput(unit="A", description="Current in the branch from p to n as output signal")

    def equations(self):
        return [self.p.v == self.n.v, self.p.i == self.i, self.n.i == -self.i]


class PowerSensor(Component):
    """Instantaneous power: power = (pv.v - nv.v)*(current from pc to nc) [W].

    The current path pc -> nc goes through the sub-component ``currentSensor``, the voltage
    path pv, nv through ``voltageSensor``; ``product`` multiplies them (MSL's structure).
    """
    pc = PositivePin()
    nc = NegativePin()
    pv = PositivePin()
    nv = NegativePin()
    power = RealOutput(unit="W", description="Instantaneous power as output signal")

    def build(self):
        super().build()
        self.voltageSensor = VoltageSensor()
        self.currentSensor = CurrentSensor()
        self.product = Product()
        connect(self.pv, self.voltageSensor.p)
        connect(self.voltageSensor.n, self.nv)
        connect(self.pc, self.currentSensor.p)
        connect(self.currentSensor.n, self.nc)
        connect(self.currentSensor.i, self.product.u2)
        connect(self.voltageSensor.v, self.product.u1)
        connect(self.product.y, self.power)


class MultiSensor(Component):
    """Current, voltage and power at once: pc.i + nc.i = 0, pc.v = nc.v, pv.i = nv.i = 0;
    i = pc.i [A], v = pv.v - nv.v [V], power = v*i [W]."""
    pc = PositivePin()
    nc = NegativePin()
    pv = PositivePin()
    nv = NegativePin()
    i = RealOutput(unit="A", description="Current as output signal")
    v = RealOutput(unit="V", description="Voltage as output signal")
    power = RealOutput(unit="W", description="Instantaneous power as output signal")

    def equations(self):
        return [self.pc.i + self.nc.i == 0, self.pc.v - self.nc.v == 0, self.pv.i == 0,
                self.nv.i == 0, self.i == self.pc.i, self.v == self.pv.v - self.nv.v,
                self.power == self.v * self.i]


__all__ = ["PotentialSensor", "VoltageSensor", "CurrentSensor", "PowerSensor", "MultiSensor"]
