"""Modelica.Electrical.Machines.Losses.DCMachines: brush, core and stray load losses of DC
machines, and the brush voltage drop function.

Each model is loss-free when its record's loss parameter is zero (PRef <= 0, V <= 0), as in
MSL; that condition of MSL's if-equation is evaluated when the model is built (validate()
rejects a simulation whose parameter values would select the other branch). ``lossPower``
[W] is the power dissipated (no heat port).
"""
from __future__ import annotations

import casadi as ca

from acausal import Variable, if_else, noEvent, smooth

from acausal.library.electrical.analog.interfaces import OnePort

from .._records import build_time_value, check_build_time_choice, record
from ..interfaces import FlangeSupport
from . import BrushParameters, CoreParameters, StrayLoadParameters


def _brush_drop(V, ILinear, i):
    return if_else(noEvent(V <= 0), 0,
                   if_else(i > ILinear, V, if_else(i < -ILinear, -V, V * i / ILinear)))


def brushVoltageDrop(brushParameters, i):
    """Voltage drop [V] of carbon brushes at the current i [A]: 0 if V <= 0, else V for
    i > ILinear, -V for i < -ILinear, V*i/ILinear in between (brushParameters: a
    BrushParameters record; works on numbers and parameter expressions, no events)."""
    V, ILinear = brushParameters.V, brushParameters.ILinear
    if isinstance(V, (int, float)) and isinstance(ILinear, (int, float)) and \
            isinstance(i, (int, float)):
        if V <= 0:
            return 0.0
        return V if i > ILinear else -V if i < -ILinear else V * i / ILinear
    return noEvent(_brush_drop(V, ILinear, i))


class Brush(OnePort):
    """Voltage drop of carbon brushes (record ``brushParameters``: V [V], ILinear [A]).

    v = 0 if V <= 0, else v = V for i > ILinear, -V for i < -ILinear, V*i/ILinear in between
    (smooth(0, ..): no events);  lossPower = v*i [W].
    """
    lossPower = Variable(unit="W", description="Loss power leaving component via heatPort "
                                               "(> 0, if heat is flowing out of component)")

    def build(self):
        super().build()
        record(self, "brushParameters", BrushParameters)
        self._lossless = build_time_value(self.brushParameters.V) <= 0

    def validate(self, value):
        check_build_time_choice(self, value, "brushParameters.V", self._lossless, "<= 0")

    def equations(self):
        bp, i = self.brushParameters, self.i
        v = 0 if self._lossless else smooth(0, if_else(i > bp.ILinear, bp.V, if_else(
            i < -bp.ILinear, -bp.V, bp.V * i / bp.ILinear)))
        return super().equations() + [self.v == v, self.lossPower == self.v * self.i]


class Core(OnePort):
    """Core (eddy current) losses of the armature as a conductance in parallel to the induced
    voltage (record ``coreParameters``, m = 1).

    PRef <= 0: Gc = 0, i = 0; otherwise Gc = GcRef [S], i = Gc*v;  lossPower = v*i [W].
    w [rad/s] is the remagnetization angular velocity (bound by the machine);
    wLimit = max(|w|, wMin) [rad/s] is computed as in MSL (hysteresis losses, which would
    use it, are not modelled there either).
    """
    w = Variable(unit="rad/s", description="Remagnetization angular velocity")
    Gc = Variable(unit="S", description="Variable core loss conductance")
    wLimit = Variable(unit="rad/s", description="Limited angular velocity")
    lossPower = Variable(unit="W", description="Loss power leaving component via heatPort "
                                               "(> 0, if heat is flowing out of component)")

    def build(self):
        super().build()
        record(self, "coreParameters", CoreParameters, final_values={"m": 1})
        self._lossless = build_time_value(self.coreParameters.PRef) <= 0

    def validate(self, value):
        check_build_time_choice(self, value, "coreParameters.PRef", self._lossless, "<= 0")

    def equations(self):
        cp = self.coreParameters
        if self._lossless:
            eqs = [self.Gc == 0, self.i == 0]
        else:
            eqs = [self.Gc == cp.GcRef, self.i == self.Gc * self.v]
        return super().equations() + eqs + [
            self.wLimit == noEvent(ca.fmax(ca.fabs(self.w), cp.wMin)),
            self.lossPower == self.v * self.i]


class StrayLoad(OnePort, FlangeSupport):
    """Stray load losses depending on current and speed (record ``strayLoadParameters``).

    v = 0 (no voltage drop);  tau = 0 if PRef <= 0, else
    tau = -tauRef*(i/IRef)^2*sign(w)*(|w|/wRef)^power_w [N.m] (no events);
    lossPower = -tau*w [W]. The torque acts between flange and support.
    """
    lossPower = Variable(unit="W", description="Loss power leaving component via heatPort "
                                               "(> 0, if heat is flowing out of component)")

    def build(self):
        super().build()
        record(self, "strayLoadParameters", StrayLoadParameters)
        self._lossless = build_time_value(self.strayLoadParameters.PRef) <= 0

    def validate(self, value):
        check_build_time_choice(self, value, "strayLoadParameters.PRef", self._lossless,
                                "<= 0")

    def equations(self):
        sp, w = self.strayLoadParameters, self.w
        tau = 0 if self._lossless else -sp.tauRef * (self.i / sp.IRef) ** 2 * ca.sign(w) * (
            ca.fabs(w) / sp.wRef) ** sp.power_w
        return super().equations() + [self.v == 0, self.tau == tau,
                                      self.lossPower == -self.tau * self.w]


__all__ = ["brushVoltageDrop", "Brush", "Core", "StrayLoad"]
