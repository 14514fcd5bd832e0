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
                         IntegerInput, IntegerOutput, SIMO, SISO)


class Replicator(SIMO):
    """y[i] = u for i = 1..nout."""

    def equations(self):
        return [self.y == ca.repmat(self.u, self.nout, 1)]


class BooleanReplicator(BooleanBlock):
    """Boolean y[i] = u for i = 1..nout."""

    nout = IntegerParameter(1, description="Number of outputs")
    u = BooleanInput(description="Connector of Boolean input signal")

    def build(self):
        self.y = BooleanOutput(shape=self.nout, description="Connector of Boolean output "
                                                            "signals")

    def equations(self):
        return [self.y == ca.repmat(self.u, self.nout, 1)]


class IntegerReplicator(Block):
    """Integer y[i] = u for i = 1..nout."""

    nout = IntegerParameter(1, description="Number of outputs")
    u = IntegerInput(description="Connector of Integer input signal")

    def build(self):
        self.y = IntegerOutput(shape=self.nout, description="Connector of Integer output "
                                                            "signals")

    def equations(self):
        return [self.y == ca.repmat(self.u, self.nout, 1)]


class Multiplex(Block):
    """y = u for a vector of n input connectors (n >= 1)."""

    n = IntegerParameter(1, description="Dimension of input signal connector")

    def build(self):
        self.u = RealInput(shape=self.n, description="Connector of Real input signals")
        self.y = RealOutput(shape=self.n, description="Connector of Real output signals")

    def validate(self, value):
        self._check_sizes(value, "n")

    def equations(self):
        return [self.y == self.u]


class DeMultiplex(Block):
    """y = u for a vector of n output connectors (n >= 1)."""

    n = IntegerParameter(1, description="Dimension of output signal connector")

    def build(self):
        self.u = RealInput(shape=self.n, description="Connector of Real input signals")
        self.y = RealOutput(shape=self.n, description="Connector of Real output signals")

    def validate(self, value):
        self._check_sizes(value, "n")

    def equations(self):
        return [self.y == self.u]


def _mux(k):
    """Multiplex<k>: y = [u1; u2; ...; uk], sizes n1..nk (default 1)."""
    names = [f"n{i}" for i in range(1, k + 1)]

    def build(self):
        for i, n in enumerate(names, 1):
            setattr(self, f"u{i}", RealInput(shape=getattr(self, n),
                                             description=f"Connector of Real input signals {i}"))
        self.y = RealOutput(shape=sum(getattr(self, n) for n in names),
                            description="Connector of Real output signals")

    def validate(self, value):
        self._check_sizes(value, *names)

    def equations(self):
        return [self.y == ca.vertcat(*[getattr(self, f"u{i}") for i in range(1, k + 1)])]

    attrs = {n: IntegerParameter(1, description=f"Dimension of input signal connector "
                                                f"{n[1:]}") for n in names}
    attrs.update(build=build, validate=validate, equations=equations, __module__=__name__,
                 __doc__=f"Multiplexer for {k} input connectors: y = [" +
                 "; ".join(f"u{i}" for i in range(1, k + 1)) + "] (sizes " +
                 ", ".join(names) + ").")
    return type(f"Multiplex{k}", (Block,), attrs)


def _demux(k):
    """DeMultiplex<k>: [u] = [y1; y2; ...; yk], sizes n1..nk (default 1)."""
    names = [f"n{i}" for i in range(1, k + 1)]

    def build(self):
        self.u = RealInput(shape=sum(getattr(self, n) for n in names),
                           description="Connector of Real input signals")
        for i, n in enumerate(names, 1):
            setattr(self, f"y{i}", RealOutput(shape=getattr(self, n),
                                              description=f"Connector of Real output "
                                                          f"signals {i}"))

    def validate(self, value):
        self._check_sizes(value, *names)

    def equations(self):
        return [self.u == ca.vertcat(*[getattr(self, f"y{i}") for i in range(1, k + 1)])]

    attrs = {n: IntegerParameter(1, description=f"Dimension of output signal connector "
                                                f"{n[1:]}") for n in names}
    attrs.update(build=build, validate=validate, equations=equations, __module__=__name__,
                 __doc__=f"Demultiplexer for {k} output connectors: [u] = [" +
                 "; ".join(f"y{i}" for i in range(1, k + 1)) + "] (sizes " +
                 ", ".join(names) + ").")
    return type(f"DeMultiplex{k}", (Block,), attrs)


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
