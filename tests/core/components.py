"""Small connectors and components for the core tests, written with acausal.lang only.

They are deliberately independent of acausal.library (which others are writing): the core
tests check the compiler and solver, not the library.
"""
from __future__ import annotations

import casadi as ca

from acausal import (Component, Connector, Flow, Parameter, Potential, Record, Variable, der,
                     rooted)
from acausal.lang import branch, root


# --- electrical ---------------------------------------------------------------------------
class Pin(Connector):
    v = Potential(unit="V")
    i = Flow(unit="A")


class OnePort(Component):
    p = Pin()
    n = Pin()
    v = Variable(unit="V")
    i = Variable(unit="A")

    def equations(self):
        return [self.v == self.p.v - self.n.v,
                0 == self.p.i + self.n.i,
                self.i == self.p.i]


class Resistor(OnePort):
    R = Parameter(1.0, unit="Ohm", min=0, nonzero=True)

    def equations(self):
        return super().equations() + [self.v == self.R * self.i]


class Capacitor(OnePort):
    C = Parameter(1.0, unit="F", min=0)

    def equations(self):
        return super().equations() + [self.i == self.C * der(self.v)]


class Inductor(OnePort):
    L = Parameter(1.0, unit="H", min=0)

    def equations(self):
        return super().equations() + [self.v == self.L * der(self.i)]


class ExpResistor(OnePort):
    """A diode-like nonlinear resistor: i = Is*(exp(v/Vt) - 1)."""
    Is = Parameter(1e-3, unit="A")
    Vt = Parameter(0.5, unit="V")

    def equations(self):
        return super().equations() + [self.i == self.Is * (ca.exp(self.v / self.Vt) - 1)]


class Ground(Component):
    p = Pin()

    def equations(self):
        return [self.p.v == 0]


class ConstantVoltage(OnePort):
    V = Parameter(1.0, unit="V")

    def equations(self):
        return super().equations() + [self.v == self.V]


class SignalVoltage(OnePort):
    """A voltage source whose value is an expression given at construction (e.g. of time)."""

    def __init__(self, value=None, **mods):
        super().__init__(**mods)
        object.__setattr__(self, "_value_fn", value)

    def equations(self):
        return super().equations() + [self.v == self._value_fn(self)]


# --- 1-D translational mechanics ----------------------------------------------------------
class Flange(Connector):
    s = Potential(unit="m")
    f = Flow(unit="N")


class Mass(Component):
    m = Parameter(1.0, unit="kg", min=0)
    flange_a = Flange()
    flange_b = Flange()
    s = Variable(unit="m")
    v = Variable(unit="m/s")

    def equations(self):
        return [self.s == self.flange_a.s, self.s == self.flange_b.s,
                self.v == der(self.s),
                self.m * der(self.v) == self.flange_a.f + self.flange_b.f]


class Compliant(Component):
    flange_a = Flange()
    flange_b = Flange()
    s_rel = Variable(unit="m")
    f = Variable(unit="N")

    def equations(self):
        return [self.s_rel == self.flange_b.s - self.flange_a.s,
                self.flange_b.f == self.f,
                self.flange_a.f == -self.f]


class Spring(Compliant):
    c = Parameter(1.0, unit="N/m", min=0)
    s_rel0 = Parameter(0.0, unit="m")

    def equations(self):
        return super().equations() + [self.f == self.c * (self.s_rel - self.s_rel0)]


class Damper(Compliant):
    d = Parameter(0.0, unit="N.s/m", min=0)

    def equations(self):
        return super().equations() + [self.f == self.d * der(self.s_rel)]


class Fixed(Component):
    s0 = Parameter(0.0, unit="m")
    flange = Flange()

    def equations(self):
        return [self.flange.s == self.s0]


# --- a test-only over-determined connector: a planar rotation (cos, sin) ------------------
class Rot2(Record):
    """A 2-D rotation by an angle, stored as its cosine c and sine s (over-determined: the
    two potentials carry one degree of freedom)."""
    overdetermined = True
    c = Potential()
    s = Potential()

    @staticmethod
    def equality_constraint(a, b):
        # sin(angle_a - angle_b): zero when the two rotations are equal
        return ca.vertcat(a.s * b.c - a.c * b.s)


class Rot2List(Rot2):
    """The same record, with the residue returned as a plain Python list."""

    @staticmethod
    def equality_constraint(a, b):
        return [a.s * b.c - a.c * b.s]


def rotation_components(record=Rot2):
    """Connector and components of a planar-rotation "library" built on `record`.

    Returns a namespace with Frame (connector: record R, flow tau), RotRoot (definite root,
    rotation phi0), Rotate (branch; frame_b = frame_a rotated by the parameter angle),
    Joint (branch; frame_b = frame_a rotated by the unknown angle phi, no torque).
    Rotate and Joint write their equations in the direction rooted() gives and note the
    direction taken in ``_direction`` ('a->b' or 'b->a').
    """

    class Frame(Connector):
        R = record()
        tau = Flow()

    class RotRoot(Component):
        phi0 = Parameter(0.0)
        frame_b = Frame()

        def build(self):
            root(self.frame_b.R)

        def equations(self):
            return [self.frame_b.R.c == ca.cos(self.phi0),
                    self.frame_b.R.s == ca.sin(self.phi0)]

    def rotate(comp, angle):
        a, b = comp.frame_a.R, comp.frame_b.R
        c, s = ca.cos(angle), ca.sin(angle)
        if rooted(a):
            object.__setattr__(comp, "_direction", "a->b")
            return [b.c == a.c * c - a.s * s, b.s == a.s * c + a.c * s]
        object.__setattr__(comp, "_direction", "b->a")
        return [a.c == b.c * c + b.s * s, a.s == b.s * c - b.c * s]

    class Rotate(Component):
        angle = Parameter(0.0)
        frame_a = Frame()
        frame_b = Frame()

        def build(self):
            branch(self.frame_a.R, self.frame_b.R)

        def equations(self):
            return [self.frame_a.tau + self.frame_b.tau == 0] + rotate(self, self.angle)

    class Joint(Component):
        frame_a = Frame()
        frame_b = Frame()
        phi = Variable(start=0.0)

        def build(self):
            branch(self.frame_a.R, self.frame_b.R)

        def equations(self):
            return [self.frame_a.tau + self.frame_b.tau == 0, self.frame_b.tau == 0] + \
                rotate(self, self.phi)

    class NS:
        pass
    ns = NS()
    ns.Frame, ns.RotRoot, ns.Rotate, ns.Joint = Frame, RotRoot, Rotate, Joint
    return ns
