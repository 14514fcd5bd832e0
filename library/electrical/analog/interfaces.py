"""Modelica.Electrical.Analog.Interfaces: pins and the partial models of analog circuits.

Sign conventions (as MSL): a pin carries the electric potential ``v`` [V] (potential) and the
current ``i`` [A] (flow), positive when it flows *into* the component through that pin. A
one-port has the voltage drop ``v = p.v - n.v`` and the current ``i`` flowing from ``p``
through the component to ``n``; ``v*i`` [W] is the power it takes from the circuit.

The thermal heat port of MSL's ``ConditionalHeatPort`` is not available: ``useHeatPort``
must be false and the device temperature ``T_heatPort`` [K] is the parameter ``T``.
"""
from __future__ import annotations

import casadi as ca

from acausal import (Boolean, Component, Connector, Flow, ModelError, Parameter, Potential,
                     Variable)

#: Modelica.Constants.eps and Modelica.Constants.small.
EPS = 2.220446049250313e-16
SMALL = 1e-60


class Pin(Connector):
    """Pin of an electrical component: potential v [V], current i [A] into the component."""
    v = Potential(unit="V", description="Potential at the pin")
    i = Flow(unit="A", description="Current flowing into the pin")


class PositivePin(Pin):
    """Positive pin of an electrical component (filled square icon in MSL)."""


class NegativePin(Pin):
    """Negative pin of an electrical component (non-filled square icon in MSL)."""


class TwoPin(Component):
    """Component with two pins p and n: v = p.v - n.v [V] (no current relation; for
    components built from others)."""
    v = Variable(unit="V", description="Voltage drop of the two pins (= p.v - n.v)")
    p = PositivePin()
    n = NegativePin()

    def equations(self):
        return super().equations() + [self.v == self.p.v - self.n.v]


class OnePort(TwoPin):
    """Two pins with the same current through both: v = p.v - n.v [V];
    0 = p.i + n.i;  i = p.i [A] (current from p to n through the component)."""
    i = Variable(unit="A", description="Current flowing from pin p to pin n")

    def equations(self):
        return super().equations() + [0 == self.p.i + self.n.i, self.i == self.p.i]


class FourPin(Component):
    """Two pairs of pins (p1, n1) and (p2, n2): v1 = p1.v - n1.v, v2 = p2.v - n2.v [V],
    i1 = p1.i, i2 = p2.i [A]."""
    v1 = Variable(unit="V", description="Voltage drop of port 1 (= p1.v - n1.v)")
    v2 = Variable(unit="V", description="Voltage drop of port 2 (= p2.v - n2.v)")
    i1 = Variable(unit="A", description="Current flowing from pos. to neg. pin of port 1")
    i2 = Variable(unit="A", description="Current flowing from pos. to neg. pin of port 2")
    p1 = PositivePin()
    n1 = NegativePin()
    p2 = PositivePin()
    n2 = NegativePin()

    def equations(self):
        return super().equations() + [self.v1 == self.p1.v - self.n1.v,
                                      self.v2 == self.p2.v - self.n2.v,
                                      self.i1 == self.p1.i,
                                      self.i2 == self.p2.i]


class TwoPort(FourPin):
    """Two ports, each a one-port: FourPin with 0 = p1.i + n1.i and 0 = p2.i + n2.i."""

    def equations(self):
        return super().equations() + [0 == self.p1.i + self.n1.i, 0 == self.p2.i + self.n2.i]


class _OpAmpWithSupply(Component):
    """The pins of an OpAmp limited by its supply (Basic.OpAmp, Ideal.IdealOpAmpLimited):
    inputs in_p, in_n, output out, supply VMax, VMin; in_p.i = in_n.i = VMax.i = VMin.i = 0
    and the input voltage vin = in_p.v - in_n.v [V]."""
    in_p = PositivePin()
    in_n = NegativePin()
    out = PositivePin()
    VMax = PositivePin()
    VMin = NegativePin()
    vin = Variable(unit="V", description="Input voltage")

    def equations(self):
        return super().equations() + [
            self.in_p.i == 0, self.in_n.i == 0, self.VMax.i == 0, self.VMin.i == 0,
            self.vin == self.in_p.v - self.in_n.v]


class ConditionalHeatPort(Component):
    """The loss power and temperature of a component whose heat port is disabled.

    useHeatPort must be False (there is no thermal library): the device temperature is the
    parameter T [K] (subclasses choose its default, 293.15 K here), T_heatPort = T, and the
    subclass states LossPower [W], the power dissipated as heat.
    """
    useHeatPort = Parameter(False, description="= true, if heatPort is enabled")
    LossPower = Variable(unit="W", description="Loss power leaving component via heatPort")
    T_heatPort = Variable(unit="K", description="Temperature of heatPort")

    #: default of the parameter T (a number or the name of another parameter)
    T_default: float | str = 293.15

    def build(self):
        super().build()
        if self.useHeatPort:
            raise ModelError(
                f"{type(self).__name__} '{self.full_name()}': useHeatPort=true is not "
                f"available (acausal has no thermal library); leave useHeatPort=false and set "
                f"the device temperature with the parameter T")
        default = self.T_default
        if isinstance(default, str):
            default = getattr(self, default)
        self.T = Parameter(default, unit="K", min=0.0,
                           description="Fixed device temperature if useHeatPort = false")

    def equations(self):
        return super().equations() + [self.T_heatPort == self.T]


class _SignalSourceOnePort(OnePort):
    """A one-port driven by a signal source block ``signalSource``, built by the subclass in
    ``signal_source()`` (as MSL's replaceable signalSource); VoltageSource and CurrentSource
    state the quantity it drives."""

    def signal_source(self):  # pragma: no cover - abstract
        raise NotImplementedError

    def build(self):
        super().build()
        self.signalSource = self.signal_source()


class VoltageSource(_SignalSourceOnePort):
    """A voltage source driven by a signal source block: v = signalSource.y [V].

    offset [V] and startTime [s] are passed to the block ``signalSource`` (built by the
    subclass in ``signal_source()``), as MSL's replaceable signalSource.
    """
    offset = Parameter(0.0, unit="V", description="Voltage offset")
    startTime = Parameter(0.0, unit="s", description="Time offset")

    def equations(self):
        return super().equations() + [self.v == self.signalSource.y]


class CurrentSource(_SignalSourceOnePort):
    """A current source driven by a signal source block: i = signalSource.y [A].

    offset [A] and startTime [s] are passed to the block ``signalSource``.
    """
    offset = Parameter(0.0, unit="A", description="Current offset")
    startTime = Parameter(0.0, unit="s", description="Time offset")

    def equations(self):
        return super().equations() + [self.i == self.signalSource.y]


class IdealSwitch(OnePort, ConditionalHeatPort):
    """Ideal electrical switch: a resistance Ron when closed, a conductance Goff when open.

    v = s*(1 if off else Ron);  i = s*(Goff if off else 1);  LossPower = v*i [W]
    (s [1] is the position on the piecewise linear characteristic; Ron [Ohm] >= 0 closed
    resistance, Goff [S] >= 0 open conductance, both 1e-5 by default). Subclasses define the
    Boolean ``off``; the device temperature T is 293.15 K.
    """
    Ron = Parameter(1e-5, unit="Ohm", min=0.0, description="Closed switch resistance")
    Goff = Parameter(1e-5, unit="S", min=0.0, description="Opened switch conductance")
    off = Boolean(description="Indicates off-state")
    s = Variable(unit="1", description="Auxiliary variable")

    def equations(self):
        return super().equations() + [
            self.v == self.s * ca.if_else(self.off, 1, self.Ron),
            self.i == self.s * ca.if_else(self.off, self.Goff, 1),
            self.LossPower == self.v * self.i]


class IdealSemiconductor(OnePort, ConditionalHeatPort):
    """Ideal semiconductor characteristic with a knee voltage.

    v = s*(1 if off else Ron) + Vknee;  i = s*(Goff if off else 1) + Goff*Vknee;
    LossPower = v*i [W].  s [1] is the position on the characteristic (s = 0 at the knee,
    s < 0 blocking, s > 0 conducting). Ron [Ohm] >= 0 forward resistance, Goff [S] >= 0
    backward conductance (both 1e-5 by default), Vknee [V] >= 0 forward threshold voltage
    (default 0). Subclasses define the Boolean ``off`` (start true); the device temperature T
    defaults to 293.15 K.
    """
    Ron = Parameter(1e-5, unit="Ohm", min=0.0,
                    description="Forward state-on differential resistance (closed resistance)")
    Goff = Parameter(1e-5, unit="S", min=0.0,
                     description="Backward state-off conductance (opened conductance)")
    Vknee = Parameter(0.0, unit="V", min=0.0, description="Forward threshold voltage")
    off = Boolean(True, description="Switching state")
    s = Variable(0.0, unit="1", description="Auxiliary variable for actual position on the "
                                            "ideal diode characteristic")

    def equations(self):
        return super().equations() + [
            self.v == self.s * ca.if_else(self.off, 1, self.Ron) + self.Vknee,
            self.i == self.s * ca.if_else(self.off, self.Goff, 1) + self.Goff * self.Vknee,
            self.LossPower == self.v * self.i]


__all__ = ["EPS", "SMALL", "Pin", "PositivePin", "NegativePin", "TwoPin", "OnePort", "FourPin",
           "TwoPort", "ConditionalHeatPort", "VoltageSource", "CurrentSource", "IdealSwitch",
           "IdealSemiconductor"]
