"""The result of a run: which columns, how each is obtained, polishing, assembly.

Rows are recorded as blocks of (time, states, algebraic, discrete values); at the end the
algebraic variables are polished by a Newton step at every output point and the requested
columns (a variable filter) are computed: most are a state, an algebraic variable, a discrete
value or a parameter (up to sign), the rest one mapped CasADi function.

:class:`ResultAssembly` is a part of :class:`~.simulate.Simulator`.
"""
from __future__ import annotations

import re

import casadi as ca
import numpy as np

from ..result import Result


class ResultAssembly:
    """Result columns and their assembly for a Simulator."""

    def select_outputs(self, variable_filter):
        """Result columns: the variables whose name matches the regular expression (all for
        None). Only those are computed."""
        if getattr(self, "_filter", None) == variable_filter and hasattr(self, "_plan"):
            return
        pattern = None if variable_filter is None else re.compile(variable_filter)
        names = self.em.out_names
        keep = range(len(names)) if pattern is None else \
            [k for k, n in enumerate(names) if pattern.search(n)]
        old = getattr(self, "_plan", None)
        self._out_index = list(keep)
        self.result_names = [names[k] for k in keep]
        self._plan = self._output_plan(self._out_index)
        self._filter = variable_filter
        if old is not None:                 # the previous filter's mapped function
            self._maps.pop(id(old[1]), None)


    def _output_plan(self, index):
        """How each result column (outputs ``index``) is obtained: most are a state, an
        algebraic variable, a discrete value or a parameter (up to sign), or a copy of
        another column; only the rest is computed by one CasADi function mapped over the
        grid."""
        em = self.em
        where = {}
        for k, s in enumerate(em.x):
            where[s.element_hash()] = ("x", k)
        for k, s in enumerate(em.z):
            where[s.element_hash()] = ("z", k)
        for k, s in enumerate(em.d):
            where[s.element_hash()] = ("d", k)
        for k, s in enumerate(em.p):
            where[s.element_hash()] = ("p", k)
        plan, computed, seen = [], [], {}
        for e in (em.outputs[k] for k in index):
            e = ca.SX(e)
            sign, base = 1.0, e
            if e.is_op(ca.OP_NEG):
                sign, base = -1.0, e.dep(0)
            if base.is_constant():
                plan.append(("c", float(ca.evalf(base)) * sign, 1.0))
                continue
            h = base.element_hash()
            if h in where:
                plan.append((*where[h], sign))
            else:
                if h not in seen:
                    seen[h] = len(computed)
                    computed.append(base)
                plan.append(("f", seen[h], sign))
        f = ca.Function("computed_outputs", em.args(),
                        [ca.vertcat(*computed) if computed else ca.SX(0, 1)])
        return plan, f


    def _output_columns(self, Xm, Zm, Pm, Dm, T):
        plan, f = self._plan
        n = len(T)
        if f.numel_out():
            F = np.array(self.mapped(f, n)(Xm, Zm, Pm, Dm, np.asarray(T)[None, :]))
        else:
            F = np.zeros((0, n))
        sources = {"x": Xm, "z": Zm, "d": Dm, "p": Pm, "f": F}
        data = np.empty((n, len(plan)))
        for j, (kind, k, sign) in enumerate(plan):
            data[:, j] = k if kind == "c" else sign * sources[kind][k]
        return data


    def _result(self, rows, p, status, message, events):
        T = np.concatenate(rows.t) if rows.t else np.zeros(0)
        n = len(T)
        if n == 0:
            data = np.zeros((0, len(self.result_names)))
        else:
            Xm = np.hstack(rows.x)
            Zm = np.hstack(rows.z)
            Dm = np.hstack(rows.d)
            Pm = p[:, None]
            if self.nz:
                # IDAS meets the algebraic equations to its own tolerance; a Newton step at
                # each output point (quadratic convergence) makes them hold to machine
                # precision
                Zn = np.array(self.mapped(self.f_newton, n)(Xm, Zm, Pm, Dm, np.asarray(T)[None, :]))
                Zm = np.where(np.isfinite(Zn), Zn, Zm)
            data = self._output_columns(Xm, Zm, Pm, Dm, T)
        fv = self.compiled.flat.variables
        names = list(self.result_names)
        units = {k: fv[k].unit for k in names if k in fv and fv[k].unit}
        desc = {k: fv[k].description for k in names if k in fv and fv[k].description}
        params = dict(zip(self.em.p_names, map(float, p)))
        return Result(np.asarray(T, dtype=float), names, data, units=units, descriptions=desc,
                      parameters=params, model_name=self.compiled.name, status=status,
                      message=message, events=events)


class Rows:
    """Result rows as blocks of columns (time, states, algebraic, discrete values);
    ``columns_d(d, T)`` gives the discrete values at each time (Simulator.columns_d)."""

    def __init__(self, columns_d):
        self.t, self.x, self.z, self.d = [], [], [], []
        self.columns_d = columns_d

    def record_many(self, T, X, Z, d):
        self.t.append(np.asarray(T, dtype=float))
        self.x.append(X), self.z.append(Z)
        self.d.append(self.columns_d(d, T))

    def record(self, t, x, z, d):
        self.record_many([t], x[:, None], z[:, None], d)

    def last_time(self):
        return self.t[-1][-1] if self.t else None


def merge_parts(parts: list, status, message, events) -> Result:
    """One Result from the parts of a run with several state selections (columns by the
    names of the first part; a name a later part lacks is NaN there)."""
    if len(parts) == 1:
        r = parts[0]
        r.status, r.message, r.events = status, message, events
        return r
    names = parts[0].names
    blocks = []
    for r in parts:
        index = {n: k for k, n in enumerate(r.names)}
        block = np.full((len(r.time), len(names)), np.nan)
        for j, n in enumerate(names):
            if n in index:
                block[:, j] = r.data[:, index[n]]
        blocks.append(block)
    first = parts[0]
    return Result(np.concatenate([r.time for r in parts]), names, np.vstack(blocks),
                  units=first.units, descriptions=first.descriptions,
                  parameters=first.parameters, model_name=first.model_name, status=status,
                  message=message, events=events)
