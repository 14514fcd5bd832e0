"""Modelica.Blocks.Logical: Boolean logic, comparisons, switches, timers, termination.

Comparisons of Real signals (``u > threshold``, ``u1 < u2``) generate events: the Boolean
output changes exactly where the solver locates the crossing. Boolean values are 0/1.
"""
from __future__ import annotations

import casadi as ca

from acausal import (Parameter, ParameterError, RealInput, RealOutput, Variable, change,
                     edge, if_else, logical_and, logical_not, logical_or, pre, terminate,
                     time, when)
from .interfaces import (BooleanBlock, BooleanInput, BooleanOutput, BooleanSISO,
                         SI2BooleanSO, partialBooleanComparison,
                         partialBooleanThresholdComparison, set_default_start)


class And(SI2BooleanSO):
    """y = u1 and u2."""

    def equations(self):
        return [self.y == logical_and(self.u1, self.u2)]


class Or(SI2BooleanSO):
    """y = u1 or u2."""

    def equations(self):
        return [self.y == logical_or(self.u1, self.u2)]


class Xor(SI2BooleanSO):
    """y = u1 xor u2."""

    def equations(self):
        return [self.y == ca.ne(self.u1, self.u2)]


class Nor(SI2BooleanSO):
    """y = not (u1 or u2)."""

    def equations(self):
        return [self.y == logical_not(logical_or(self.u1, self.u2))]


class Nand(SI2BooleanSO):
    """y = not (u1 and u2)."""

    def equations(self):
        return [self.y == logical_not(logical_and(self.u1, self.u2))]


class Not(BooleanSISO):
    """y = not u."""

    def equations(self):
        return [self.y == logical_not(self.u)]


class _PreStart(BooleanSISO):
    """The value of pre(u) at the initial time is the start value of u: pre_u_start."""

    pre_u_start = Parameter(False, description="Start value of pre(u) at initial time")

    def build(self):
        set_default_start(self, "u", 1 if self.pre_u_start else 0)


class Pre(_PreStart):
    """y = pre(u): u delayed by one event iteration (breaks algebraic loops of Booleans)."""

    def equations(self):
        return [self.y == pre(self.u)]


class Edge(_PreStart):
    """y = edge(u): true at the event where u becomes true."""

    def equations(self):
        return [self.y == edge(self.u)]


class FallingEdge(_PreStart):
    """y = edge(not u): true at the event where u becomes false."""

    def equations(self):
        return [self.y == logical_and(logical_not(self.u), pre(self.u))]


class Change(_PreStart):
    """y = change(u): true at an event where u changes."""

    def equations(self):
        return [self.y == change(self.u)]


class GreaterThreshold(partialBooleanThresholdComparison):
    """y = u > threshold."""

    def equations(self):
        return [self.y == (self.u > self.threshold)]


class GreaterEqualThreshold(partialBooleanThresholdComparison):
    """y = u >= threshold."""

    def equations(self):
        return [self.y == (self.u >= self.threshold)]


class LessThreshold(partialBooleanThresholdComparison):
    """y = u < threshold."""

    def equations(self):
        return [self.y == (self.u < self.threshold)]


class LessEqualThreshold(partialBooleanThresholdComparison):
    """y = u <= threshold."""

    def equations(self):
        return [self.y == (self.u <= self.threshold)]


class Greater(partialBooleanComparison):
    """y = u1 > u2."""

    def equations(self):
        return [self.y == (self.u1 > self.u2)]


class GreaterEqual(partialBooleanComparison):
    """y = u1 >= u2."""

    def equations(self):
        return [self.y == (self.u1 >= self.u2)]


class Less(partialBooleanComparison):
    """y = u1 < u2."""

    def equations(self):
        return [self.y == (self.u1 < self.u2)]


class LessEqual(partialBooleanComparison):
    """y = u1 <= u2."""

    def equations(self):
        return [self.y == (self.u1 <= self.u2)]


class LogicalSwitch(BooleanBlock):
    """y = u1 if u2 else u3 (Boolean signals)."""

    u1 = BooleanInput(description="Connector of first Boolean input signal")
    u2 = BooleanInput(description="Connector of second Boolean input signal")
    u3 = BooleanInput(description="Connector of third Boolean input signal")
    y = BooleanOutput(description="Connector of Boolean output signal")

    def equations(self):
        return [self.y == if_else(self.u2, self.u1, self.u3)]


class Switch(BooleanBlock):
    """y = u1 if u2 else u3 (u1, u3 Real, u2 Boolean)."""

    u1 = RealInput(description="Connector of first Real input signal")
    u2 = BooleanInput(description="Connector of Boolean input signal")
    u3 = RealInput(description="Connector of second Real input signal")
    y = RealOutput(description="Connector of Real output signal")

    def equations(self):
        return [self.y == if_else(self.u2, self.u1, self.u3)]


class Hysteresis(BooleanBlock):
    """Real to Boolean with hysteresis: y switches to true when u > uHigh and back to false
    when u < uLow (uHigh > uLow); pre(y) starts at pre_y_start."""

    uLow = Parameter(0.0, description="If y=true and u<uLow, switch to y=false")
    uHigh = Parameter(1.0, description="If y=false and u>uHigh, switch to y=true")
    pre_y_start = Parameter(False, description="Value of pre(y) at initial time")
    u = RealInput()
    y = BooleanOutput()

    def build(self):
        set_default_start(self, "y", 1 if self.pre_y_start else 0)

    def validate(self, value):
        if not value("uHigh") > value("uLow"):
            raise ParameterError(self, "uHigh", f"must be > uLow = {value('uLow'):g}",
                                 value("uHigh"))

    def equations(self):
        py = pre(self.y)
        return [self.y == logical_or(logical_and(logical_not(py), self.u > self.uHigh),
                                     logical_and(py, self.u >= self.uLow))]


class OnOffController(BooleanBlock):
    """On-off controller: y = pre(y) and u < reference + bandwidth/2 or
    u < reference - bandwidth/2."""

    bandwidth = Parameter(0.1, description="Bandwidth around reference signal")
    pre_y_start = Parameter(False, description="Value of pre(y) at initial time")
    reference = RealInput(description="Connector of Real input signal used as reference "
                                      "signal")
    u = RealInput(description="Connector of Real input signal used as measurement signal")
    y = BooleanOutput(description="Connector of Real output signal used as actuator signal")

    def build(self):
        set_default_start(self, "y", 1 if self.pre_y_start else 0)

    def equations(self):
        half = self.bandwidth / 2
        return [self.y == logical_or(logical_and(pre(self.y), self.u < self.reference + half),
                                     self.u < self.reference - half)]


class Timer(BooleanBlock):
    """y = time - entryTime while u is true (entryTime: the instant u became true), else
    0 [s]."""

    u = BooleanInput(description="Connector of Boolean input signal")
    y = RealOutput(unit="s", description="Connector of Real output signal")
    entryTime = Variable(0.0, variability="discrete", unit="s",
                         description="Time instant when u became true")

    def equations(self):
        return [when(self.u, self.entryTime == time),
                self.y == if_else(self.u, time - self.entryTime, 0)]


class TerminateSimulation(BooleanBlock):
    """End the simulation (successfully) when ``condition`` becomes true:
    ``TerminateSimulation(condition=self.mass.s > 1, terminationText="...")``.

    condition is a Boolean output bound to an expression (false if none is given), as in
    MSL; the result's status is 'terminated' and its message terminationText.
    """

    condition = BooleanOutput(description="Terminate simulation when condition becomes true")
    terminationText = Parameter("... End condition reached",
                                description="Text that will be displayed when simulation "
                                            "is terminated")

    def equations(self):
        bound = any(ca.is_equal(s, self.condition) for s, _ in self._bindings)
        eqs = [] if bound else [self.condition == 0]
        return eqs + [when(self.condition, terminate(self.terminationText))]


__all__ = ["And", "Or", "Xor", "Nor", "Nand", "Not", "Pre", "Edge", "FallingEdge", "Change",
           "GreaterThreshold", "GreaterEqualThreshold", "LessThreshold", "LessEqualThreshold",
           "Greater", "GreaterEqual", "Less", "LessEqual", "LogicalSwitch", "Switch",
           "Hysteresis", "OnOffController", "Timer", "TerminateSimulation"]
