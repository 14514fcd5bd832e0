"""Modelica.Blocks.Routing: combine, split, replicate and pass through signals.

Vector connectors are declared with their sizes (structural Integer parameters); connect a
vector element as ``self.mux.u1[0]`` (Python index 0 is Modelica's ``u1[1]``).
MSL sizes Multiplex/DeMultiplex by connectorSizing (default n = 0, set by the tool when
connections are drawn); here n is given explicitly and defaults to 1.
"""
from __future__ import annotations

import casadi as ca

from acausal import IntegerParameter, RealInput, RealOutput
from .interfaces import (Block, BooleanBlock, BooleanInput, BooleanOutput, BooleanSISO,
                         IntegerInput, IntegerOutput, MIMOs, SIMO, SISO)


class _Replicate:
    """y[i] = u for i = 1..nout (the equation of the Replicators)."""

    def equations(self):
        return [self.y == ca.repmat(self.u, self.nout, 1)]


class Replicator(_Replicate, SIMO):
    """y[i] = u for i = 1..nout."""


def _discrete_replicator(kind, base, Input, Output):
    """<kind>Replicator for the Boolean or Integer signals Input and Output."""

    class Replicator(_Replicate, base):
        __doc__ = f"{kind} y[i] = u for i = 1..nout."

        nout = SIMO.nout
        u = Input(description=f"Connector of {kind} input signal")

        def build(self):
            self.y = Output(shape=self.nout, description=f"Connector of {kind} output signals")

    Replicator.__name__ = Replicator.__qualname__ = f"{kind}Replicator"
    return Replicator


BooleanReplicator = _discrete_replicator("Boolean", BooleanBlock, BooleanInput, BooleanOutput)
IntegerReplicator = _discrete_replicator("Integer", Block, IntegerInput, IntegerOutput)


class Multiplex(MIMOs):
    """y = u for a vector of n input connectors (n >= 1)."""

    n = IntegerParameter(1, description="Dimension of input signal connector")

    def equations(self):
        return [self.y == self.u]


class DeMultiplex(MIMOs):
    """y = u for a vector of n output connectors (n >= 1)."""

    n = IntegerParameter(1, description="Dimension of output signal connector")

    def equations(self):
        return [self.y == self.u]


def _sized_block(name, side, k, build, equations, doc):
    """A Block with k vector connectors on one side (side: "input" or "output") of the
    sizes n1..nk (structural, default 1, each >= 1)."""
    names = [f"n{i}" for i in range(1, k + 1)]

    def validate(self, value):
        self._check_sizes(value, *names)

    attrs = {n: IntegerParameter(1, description=f"Dimension of {side} signal connector "
                                                f"{n[1:]}") for n in names}
    attrs.update(build=build, validate=validate, equations=equations, __module__=__name__,
                 __doc__=doc + " (sizes " + ", ".join(names) + ").")
    return type(name, (Block,), attrs)


def _mux(k):
    """Multiplex<k>: y = [u1; u2; ...; uk], sizes n1..nk (default 1)."""
    parts = [(f"u{i}", f"n{i}") for i in range(1, k + 1)]

    def build(self):
        for i, (u, n) in enumerate(parts, 1):
            setattr(self, u, RealInput(shape=getattr(self, n),
                                       description=f"Connector of Real input signals {i}"))
        self.y = RealOutput(shape=sum(getattr(self, n) for _, n in parts),
                            description="Connector of Real output signals")

    def equations(self):
        return [self.y == ca.vertcat(*[getattr(self, u) for u, _ in parts])]

    return _sized_block(f"Multiplex{k}", "input", k, build, equations,
                        f"Multiplexer for {k} input connectors: y = [" +
                        "; ".join(u for u, _ in parts) + "]")


def _demux(k):
    """DeMultiplex<k>: [u] = [y1; y2; ...; yk], sizes n1..nk (default 1)."""
    parts = [(f"y{i}", f"n{i}") for i in range(1, k + 1)]

    def build(self):
        self.u = RealInput(shape=sum(getattr(self, n) for _, n in parts),
                           description="Connector of Real input signals")
        for i, (y, n) in enumerate(parts, 1):
            setattr(self, y, RealOutput(shape=getattr(self, n),
                                        description=f"Connector of Real output signals {i}"))

    def equations(self):
        return [self.u == ca.vertcat(*[getattr(self, y) for y, _ in parts])]

    return _sized_block(f"DeMultiplex{k}", "output", k, build, equations,
                        f"Demultiplexer for {k} output connectors: [u] = [" +
                        "; ".join(y for y, _ in parts) + "]")


Multiplex2, Multiplex3, Multiplex4, Multiplex5, Multiplex6 = (_mux(k) for k in range(2, 7))
DeMultiplex2, DeMultiplex3, DeMultiplex4, DeMultiplex5, DeMultiplex6 = (_demux(k)
                                                                        for k in range(2, 7))


class RealPassThrough(SISO):
    """y = u."""

    def equations(self):
        return [self.y == self.u]


class BooleanPassThrough(BooleanSISO):
    """Boolean y = u."""

    def equations(self):
        return [self.y == self.u]


class IntegerPassThrough(Block):
    """Integer y = u."""

    u = IntegerInput(description="Input signal")
    y = IntegerOutput(description="Output signal")

    def equations(self):
        return [self.y == self.u]


__all__ = ["Replicator", "BooleanReplicator", "IntegerReplicator", "Multiplex", "DeMultiplex",
           "Multiplex2", "Multiplex3", "Multiplex4", "Multiplex5", "Multiplex6",
           "DeMultiplex2", "DeMultiplex3", "DeMultiplex4", "DeMultiplex5", "DeMultiplex6",
           "RealPassThrough", "BooleanPassThrough", "IntegerPassThrough"]
