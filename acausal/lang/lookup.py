"""Piecewise-polynomial signals of time whose active piece changes only at known instants.

A table of time (CombiTimeTable) is a polynomial of time on each interval between its
breakpoints. ``time_lookup(source, ncols)`` returns the SX expressions

    y_i = sum_k c[i, k] * (time - t0)**k        (k = 0..3)

where t0 and c are discrete-time values (symbols of kind 'lookup'): the solver sets them from
``source.piece(t)`` at the start and at every breakpoint (a time event), and keeps them
constant in between, so the integrator sees a smooth polynomial and derivatives of y (a Der
block, index reduction) are exact.

The source object implements ``piece(t) -> (t0, coefficients (ncols, 4), t_next)``: the
polynomial valid on [t, t_next) (the right limit at a breakpoint) and the next instant where
the polynomial changes (inf if none). ``acausal.library.blocks.tables.interpolation.TimeTable``
is such a source.
"""
from __future__ import annotations

from dataclasses import dataclass

import casadi as ca

from .expressions import SX, current_table, time

ORDER = 3


@dataclass
class Lookup:
    name: str
    source: object
    t0: SX
    coef: list          # [[SX] * (ORDER + 1)] * ncols


def time_lookup(source, ncols: int, name: str | None = None) -> SX:
    """The column vector of `ncols` signals of time given by `source` (see module doc)."""
    table = current_table()
    if not hasattr(table, "lookups"):
        table.lookups = []
    base = name or f"{table.origin or 'model'}.$lookup{len(table.lookups) + 1}"
    t0 = table.new(f"{base}.t0", "lookup")
    coef = [[table.new(f"{base}.c[{i + 1},{k}]", "lookup") for k in range(ORDER + 1)]
            for i in range(ncols)]
    table.lookups.append(Lookup(base, source, t0, coef))
    tau = time - t0
    out = []
    for row in coef:
        acc = row[ORDER]
        for k in range(ORDER - 1, -1, -1):
            acc = acc * tau + row[k]
        out.append(acc)
    return ca.vertcat(*out)
