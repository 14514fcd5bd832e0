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
        # the algebraic variables the columns need, and so the polishing levels to take
        needed = {k for kind, k, _ in plan if kind == "z"}
        if computed and self.nz:
            needed |= {k for k, dep in enumerate(ca.which_depends(
                ca.vertcat(*computed), ca.vertcat(*em.z), 1, False)) if dep}
        levels = self.polish_levels or []
        self._polish_count = 1 + max((i for i, (_, cols, _) in enumerate(levels)
                                      if needed & set(cols)), default=-1)
        return plan, f


    #: levels are used up to this many iteration variables in a level and this many levels
    #: (each level costs a mapped call and a batched LU per block of points: a long chain of
    #: small blocks is cheaper as one sparse LU per point, f_newton)
    DENSE_POLISH_MAX = 100
    POLISH_LEVELS_MAX = 8

    def polishing_levels(self, Jz):
        """The algebraic equations in levels for the polishing: the block lower triangular
        form of dg/dz (Dulmage-Mendelsohn, casadi's btf) orders them into blocks, each
        solvable once the blocks before it are; a level gathers the blocks that depend only
        on blocks of earlier levels. Per level: (rows, columns, Function of the model
        arguments giving the level's residuals and their dense Jacobian w.r.t. its own
        variables). The Jacobian of a level holds only the diagonal blocks of dg/dz (the
        coupling to earlier levels is taken into account by evaluating the residuals at the
        polished earlier values), which costs a fraction of the full Jacobian (Fourbar1: 4100
        instead of 23700 operations a point). None (one sparse Newton step a point instead)
        where a level is larger than DENSE_POLISH_MAX, there are more than POLISH_LEVELS_MAX
        levels, or a block is not square or depends on a later one (btf gives neither for a
        structurally regular system; the check keeps the prefix of levels sound)."""
        sp = Jz.sparsity()
        nb, rowperm, colperm, rowblock, colblock = sp.btf()[:5]
        owner = np.empty(self.nz, dtype=int)           # block of each variable
        for b in range(nb):
            owner[colperm[colblock[b]:colblock[b + 1]]] = b
        level = np.zeros(nb, dtype=int)
        pattern = [set() for _ in range(self.nz)]        # variables each equation involves
        for r, c in zip(*sp.get_triplet()):
            pattern[r].add(c)
        for b in range(nb):
            deps = {owner[c] for r in rowperm[rowblock[b]:rowblock[b + 1]]
                    for c in pattern[r]} - {b}
            if rowblock[b + 1] - rowblock[b] != colblock[b + 1] - colblock[b] or \
                    any(dep > b for dep in deps):
                return None
            level[b] = 1 + max((level[d] for d in deps), default=-1)
        if nb and level.max() + 1 > self.POLISH_LEVELS_MAX:
            return None
        alg, z, a = self.dae["alg"], self.dae["z"], self.em.args()
        levels = []
        for lv in range(int(level.max()) + 1 if nb else 0):
            blocks = [b for b in range(nb) if level[b] == lv]
            rows = [int(r) for b in blocks for r in rowperm[rowblock[b]:rowblock[b + 1]]]
            cols = [int(c) for b in blocks for c in colperm[colblock[b]:colblock[b + 1]]]
            if len(cols) > self.DENSE_POLISH_MAX:
                return None
            res = alg[rows]
            levels.append((rows, cols, ca.Function(f"alg_level{lv}", a, [
                res, ca.densify(ca.jacobian(res, z[cols]))])))
        return levels

    def polish_algebraic(self, Xm, Zm, Pm, Dm, T):
        """The algebraic variables at the output points after one Newton step on the
        algebraic equations g(x, z) = 0 at each point. IDAS meets them to its own tolerance
        only (and its values between steps are interpolated); the step, quadratic in that
        error, makes them hold to rounding. The step is taken level by level
        (polishing_levels): z_L <- z_L - (dg_L/dz_L)^-1 g_L(z) with the levels before L
        already polished, for a block of MAP_BLOCK points at once through one mapped call and
        numpy's batched LU; only the levels up to the last one whose variables the result
        columns need (a variable filter that asks for positions only skips the accelerations
        and forces). Without levels (a level too large) one sparse Newton step a point.
        A point whose Jacobian is singular (or whose step is not finite) keeps its value."""
        n = len(T)
        if self.polish_levels is None:
            Zn = np.array(self.mapped(self.f_newton, n)(Xm, Zm, Pm, Dm, T[None, :]))
            return np.where(np.isfinite(Zn), Zn, Zm)
        B = self.MAP_BLOCK
        Zn = Zm.copy()
        for rows, cols, f in self.polish_levels[:self._polish_count]:
            m = len(cols)
            for a in range(0, n, B):
                blk = slice(a, min(a + B, n))
                k = blk.stop - a
                R, J = self.mapped(f, k)(Xm[:, blk], Zn[:, blk], Pm, Dm[:, blk], T[None, blk])
                J = J.reshape(m, k, m).transpose(1, 0, 2)       # (point, row, column)
                R = R.T[:, :, None]
                try:
                    step = np.linalg.solve(J, R)[:, :, 0].T
                except np.linalg.LinAlgError:             # a singular point in the block
                    step = np.full((m, k), np.nan)
                    for j in range(k):
                        try:
                            step[:, j] = np.linalg.solve(J[j], R[j, :, 0])
                        except np.linalg.LinAlgError:
                            pass
                new = Zn[cols, blk] - step
                Zn[cols, blk] = np.where(np.isfinite(new), new, Zn[cols, blk])
        return Zn

    def _output_columns(self, Xm, Zm, Pm, Dm, T):
        """The result columns as a C-ordered (points x columns) array, filled kind by kind
        (states, algebraic, discrete, parameters, computed outputs, constants) with one
        indexing operation each; then the signs applied. (The computed outputs come from the
        mapped function point by point already, so their gather runs along rows.)"""
        plan, f = self._plan
        n = len(T)
        if f.numel_out():
            F = self.mapped(f, n)(Xm, Zm, Pm, Dm, np.asarray(T)[None, :])
        else:
            F = np.zeros((0, n))
        sources = {"x": Xm, "z": Zm, "d": Dm, "p": Pm, "f": F}
        data = np.empty((n, len(plan)))
        for kind, source in sources.items():
            cols = [j for j, q in enumerate(plan) if q[0] == kind]
            if cols:
                data[:, cols] = source.T[:, [plan[j][1] for j in cols]]
        consts = [j for j, q in enumerate(plan) if q[0] == "c"]
        if consts:
            data[:, consts] = np.array([plan[j][1] for j in consts])
        negative = [j for j, (_, _, sign) in enumerate(plan) if sign < 0]
        if negative:
            data[:, negative] *= -1.0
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
                Zm = self.polish_algebraic(Xm, Zm, Pm, Dm, np.asarray(T, dtype=float))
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
