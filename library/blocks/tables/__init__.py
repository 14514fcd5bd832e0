"""Modelica.Blocks.Tables: one-dimensional table look-up (CombiTable1Ds, CombiTable1Dv).

A table ``[u_i, y_i1, y_i2, ...]`` (first column strictly increasing) is interpolated in u
with MSL 4.0.0's smoothness (LinearSegments, ContinuousDerivative (Akima), ConstantSegments,
MonotoneContinuousDerivative1/2, ModifiedContinuousDerivative) and extrapolation
(HoldLastPoint, LastTwoPoints, Periodic, NoExtrapolation); the numbers come from
:class:`~.interpolation.Table1D`. The block's output is an SX expression of u: the
polynomial pieces of the table selected by ``noEvent`` if-expressions, so a look-up never
generates events (as MSL's external table functions, which are not event-generating) and
der(y) is the exact derivative of the piece (index reduction may differentiate it).
NoExtrapolation is an assert (an error when u leaves [u_min, u_max]); verboseExtrapolation
a warning assert. The table comes from ``table`` or, with ``tableOnFile=True``, from
``fileName``/``tableName`` (Modelica text format, CSV, MAT v4). Table, columns, smoothness
and extrapolation are structural (fixed when the model is compiled).

CombiTimeTable (Modelica.Blocks.Sources) is re-exported here for convenience.
"""
from __future__ import annotations

import casadi as ca

from acausal import Assert, Parameter, ParameterError, RealInput, RealOutput, if_else, noEvent
from acausal.library.blocks.interfaces import Block

from ..sources import CombiTimeTable
from .interpolation import Table1D
from .table_data import TableFileError, load_table

__all__ = ["CombiTable1Ds", "CombiTable1Dv", "CombiTimeTable", "table_expression"]


def _mod(a, T):
    """a - T*floor(a/T), in [0, T) (numpy's mod, which MSL's periodic mapping uses)."""
    return a - T * ca.floor(a / T)


def _horner(c, v):
    """sum_k c[k] v**k for the coefficients c (4,) of one piece and one column."""
    acc = ca.SX(float(c[3]))
    for k in (2, 1, 0):
        acc = acc * v + float(c[k])
    return acc


def table_expression(table: Table1D, u, column: int = 0):
    """The SX expression of column ``column`` (0-based, among ``table.columns``) of a
    Table1D at u, equal to ``table.evaluate(u)[column]`` wherever that is defined.

    Periodic extrapolation maps u into [u_min, u_max] first; NoExtrapolation is not
    checked here (the blocks add an assert). The pieces are selected by nested if-
    expressions, each relation wrapped in noEvent (no events)."""
    bp, org, coef = table.polynomial()
    u = ca.SX(u)
    K = len(bp) - 1
    if table.extrapolation == "Periodic" and K > 0:
        lo, hi = float(bp[0]), float(bp[-1])
        T = hi - lo
        u = if_else(noEvent(u < lo), lo + _mod(u - lo, T),
                    if_else(noEvent(u > hi), hi - _mod(hi - u, T), u))

    def piece(j):
        return _horner(coef[j, column], u - float(org[j]))

    expr = if_else(noEvent(u <= float(bp[K])), piece(K + 2), piece(K + 1))
    for k in range(K - 1, -1, -1):
        expr = if_else(noEvent(u < float(bp[k + 1])), piece(k + 1), expr)
    return if_else(noEvent(u < float(bp[0])), piece(0), expr)


class _CombiTable1D(Block):
    """Parameters and table set-up shared by CombiTable1Ds and CombiTable1Dv."""

    tableOnFile = Parameter(False, description="= true, if table is defined on file or in "
                                               "function usertab")
    table = Parameter(None, structural=True,
                      description="Table matrix (grid = first column; e.g., table=[0, 0; "
                                  "1, 1])")
    tableName = Parameter("NoName", description="Table name on file or in function usertab")
    fileName = Parameter("NoName", description="File where matrix is stored")
    verboseRead = Parameter(True, description="= true, if info message that file is loading "
                                              "is to be printed")
    columns = Parameter(None, structural=True,
                        description="Columns of table to be interpolated (1-based; default "
                                    "2..size(table, 2))")
    smoothness = Parameter("LinearSegments", structural=True,
                           description="Smoothness of table interpolation")
    extrapolation = Parameter("LastTwoPoints", structural=True,
                              description="Extrapolation of data outside the definition range")
    verboseExtrapolation = Parameter(False, description="= true, if warning messages are to "
                                                        "be printed if table input is outside "
                                                        "the definition range")

    def _setup(self):
        try:
            data = load_table(table=None if self.tableOnFile else self.table,
                              fileName=self.fileName if self.tableOnFile else None,
                              tableName=self.tableName if self.tableOnFile else None,
                              tableOnFile=self.tableOnFile)
            interp = Table1D(data, columns=self.columns, smoothness=self.smoothness,
                             extrapolation=self.extrapolation,
                             source=str(self.fileName) if self.tableOnFile else None)
        except (TableFileError, ValueError) as err:
            raise ParameterError(self, "fileName" if self.tableOnFile else "table",
                                 str(err)) from None
        object.__setattr__(self, "_interp", interp)
        self.u_min = Parameter(interp.u_min, description="Minimum abscissa value defined in "
                                                         "table")
        self.u_max = Parameter(interp.u_max, description="Maximum abscissa value defined in "
                                                         "table")
        return interp

    def _range_checks(self, u, what):
        """Asserts on the input range: NoExtrapolation (error), verboseExtrapolation (warning)."""
        it = self._interp
        if it.table.shape[0] == 1:
            return []
        inside = noEvent(ca.logic_and(u >= it.u_min, u <= it.u_max))
        out = []
        msg = (f"Extrapolation error: the input {what} of {self.full_name()} must be inside "
               f"the table range [{it.u_min:g}, {it.u_max:g}] (extrapolation = "
               f"NoExtrapolation)")
        if it.extrapolation == "NoExtrapolation":
            out.append(Assert(inside, msg))
        elif self.verboseExtrapolation:
            out.append(Assert(inside, f"Extrapolation warning: the input {what} of "
                                      f"{self.full_name()} is outside the table range "
                                      f"[{it.u_min:g}, {it.u_max:g}] (extrapolation = "
                                      f"{it.extrapolation})", level="warning"))
        return out


class CombiTable1Ds(_CombiTable1D):
    """Table look-up in one dimension with one input and n outputs (MSL
    Blocks.Tables.CombiTable1Ds): y[i] = f_i(u), f_i the interpolation of column
    columns[i] of the table against its first column (see the module docstring);
    nout = size(columns); u_min, u_max are the first and last abscissa of the table.

    ``CombiTable1Ds(table=[[0, 0], [1, 2], [2, 3]], smoothness="ContinuousDerivative")``.
    """

    u = RealInput(description="Connector of Real input signal")

    def build(self):
        it = self._setup()
        self._structural["nout"] = it.ncols
        object.__setattr__(self, "nout", it.ncols)
        self.y = RealOutput(shape=it.ncols, description="Connector of Real output signals")

    def equations(self):
        it = self._interp
        ys = [table_expression(it, self.u, j) for j in range(it.ncols)]
        return [self.y == ca.vertcat(*ys)] + self._range_checks(self.u, "u")


class CombiTable1Dv(_CombiTable1D):
    """Table look-up in one dimension with n inputs and n outputs (MSL
    Blocks.Tables.CombiTable1Dv): y[i] = f_i(u[i]), f_i the interpolation of column
    columns[i] (see the module docstring); n = size(columns)."""

    def build(self):
        it = self._setup()
        self._structural["n"] = it.ncols
        object.__setattr__(self, "n", it.ncols)
        self.u = RealInput(shape=it.ncols, description="Connector of Real input signals")
        self.y = RealOutput(shape=it.ncols, description="Connector of Real output signals")

    def equations(self):
        it = self._interp
        ys = [table_expression(it, self.u[j], j) for j in range(it.ncols)]
        checks = [self._range_checks(self.u[j], f"u[{j + 1}]") for j in range(it.ncols)]
        return [self.y == ca.vertcat(*ys)] + checks

