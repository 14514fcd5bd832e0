"""Stage 5, index reduction: Pantelides' algorithm and dummy derivatives.

Pantelides (1988) matches every equation to the highest derivative of an unknown; when an
equation cannot be matched (its augmenting path fails), the equations visited on that path
are differentiated (chain rule on the CasADi expression) and the visited variables get a
derivative, until every equation is matched. The augmented system is then index 1 in its
highest derivatives, but has more equations than states allow.

Dummy derivatives (Mattsson and Soederlind 1993) restore a square index-1 DAE: starting from
the most differentiated equations, a non-singular square block of their Jacobian with respect
to the highest derivatives is chosen, numerically at the start values; the derivatives of
its columns become "dummy" algebraic variables; one differentiation level lower the same is
done with the next lower derivatives, and so on. Column choice honours state_select (never,
avoid are made dummies first; prefer, always last) and, within a class, the largest pivot.
A variable is a state when it appears differentiated and its derivative is not a dummy.

``str(result)`` lists the differentiated equations, the dummy derivatives and the states.
"""
from __future__ import annotations

import sys
from dataclasses import dataclass, field

import casadi as ca
import numpy as np
from threadpoolctl import threadpool_limits

from ..lang.component import ModelError
from ..lang.expressions import SX, time as TIME
from .alias import AliasModel
from .flatten import FlatEquation
from .structure import incidence

_DUMMY_PREFERENCE = {"never": 0, "avoid": 1, "default": 2, "prefer": 3, "always": 4}


@dataclass
class ReducedModel:
    """The index-1 system: equations over unknowns, given states, parameters and discretes."""

    alias: AliasModel
    equations: list[FlatEquation]          # continuous equations, differentiated ones included
    unknowns: list[SX]                     # algebraic unknowns and derivatives to solve for
    states: list[SX]                       # integrated variables
    state_derivatives: list[SX]            # der(state) symbols (among the unknowns)
    discrete_equations: list[FlatEquation]
    discrete: list[str]                    # discrete variable names
    chains: dict[str, list[SX]]            # variable -> [x, der(x), der(der(x)), ...]
    dummies: list[str] = field(default_factory=list)
    differentiated: list[tuple[str, int]] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)

    def __str__(self):
        lines = [f"index reduction: {len(self.equations)} equations, {len(self.unknowns)} "
                 f"unknowns, {len(self.states)} states"]
        if self.differentiated:
            lines.append("differentiated equations (Pantelides):")
            lines += [f"  {t}  (x{k})" for t, k in self.differentiated]
        if self.dummies:
            lines.append("dummy derivatives: " + ", ".join(self.dummies))
        lines.append("states: " + (", ".join(s.name() for s in self.states) or "none"))
        lines += [f"warning: {w}" for w in self.warnings]
        return "\n".join(lines)


def differentiate(expr: SX, dmap_from: list, dmap_to: list) -> SX:
    """Total time derivative: sum dexpr/ds * der(s) over the unknowns s, plus dexpr/dtime."""
    if dmap_from:
        d = ca.jtimes(expr, ca.vertcat(*dmap_from), ca.vertcat(*dmap_to))
    else:
        d = SX(0)
    if ca.depends_on(expr, TIME):
        d = d + ca.jacobian(expr, TIME)
    return d


def reduce_index(am: AliasModel, start_values: dict[str, float] | None = None) -> ReducedModel:
    flat = am.flat
    table = flat.table
    inputs = set(flat.inputs)
    cont = [v for v in am.variables.values()
            if v.variability == "continuous" and v.name not in inputs]
    disc = [v.name for v in am.variables.values() if v.variability == "discrete"]
    disc_set = set(disc)

    # variable chains x, der(x), ... up to the highest derivative the equations use (the
    # table may hold higher ones from an earlier index reduction of the same model)
    # (initial equations count: der(w) = a_start with w = der(phi) makes Pantelides
    # differentiate w's equation, as a Modelica tool does)
    residuals = [e.residual for e in am.equations + am.initial_equations]
    used = {v.name() for v in ca.symvar(ca.vertcat(*residuals))} if residuals else set()
    chains: dict[str, list[SX]] = {v.name: [v.sym] for v in cont}
    base_of = {v.name: v.name for v in cont}
    for name, chain in chains.items():
        while True:
            dname = f"der({chain[-1].name()})"
            if dname not in table.info:
                break
            chain.append(table.info[dname].sym)
        while len(chain) > 1 and chain[-1].name() not in used:
            chain.pop()
        for s in chain[1:]:
            base_of[s.name()] = name
    cont_names = set(base_of)

    eqs, disc_eqs = [], []
    for e in am.equations:
        names = {s.name() for s in ca.symvar(e.residual)}
        if names & disc_set and not names & cont_names:
            disc_eqs.append(e)
        else:
            eqs.append(e)

    # Pantelides ----------------------------------------------------------------------------
    var_syms: list[SX] = []
    var_index: dict[str, int] = {}
    A: list[int | None] = []           # A[j]: index of der(var j)
    var_base: list[str] = []
    for name, chain in chains.items():
        prev = None
        for s in chain:
            j = len(var_syms)
            var_syms.append(s)
            var_index[s.name()] = j
            A.append(None)
            var_base.append(name)
            if prev is not None:
                A[prev] = j
            prev = j

    def add_derivative(j):
        s = var_syms[j]
        ds = table.derivative(s)
        k = len(var_syms)
        var_syms.append(ds)
        var_index[ds.name()] = k
        A.append(None)
        var_base.append(var_base[j])
        A[j] = k
        chains[var_base[j]].append(ds)
        return k

    residuals = [e.residual for e in eqs]
    origin = list(eqs)
    order = [0] * len(eqs)
    parent = [None] * len(eqs)
    B: list[int | None] = [None] * len(eqs)
    inc = [list(r) for r in incidence(residuals, var_syms)]

    def eq_incidence(r):
        return sorted(var_index[v.name()] for v in ca.symvar(r) if v.name() in var_index)

    assign: list[int | None] = [None] * len(var_syms)
    sys.setrecursionlimit(max(10000, 4 * len(var_syms) + 1000))

    def augment(i, ceq, cvar):
        ceq.add(i)
        hi = [j for j in inc[i] if A[j] is None]
        for j in hi:
            if assign[j] is None:
                assign[j] = i
                return True
        for j in hi:
            if j not in cvar:
                cvar.add(j)
                if augment(assign[j], ceq, cvar):
                    assign[j] = i
                    return True
        return False

    differentiated = []
    n_orig = len(eqs)
    for k in range(n_orig):
        i = k
        for _guard in range(50):
            ceq, cvar = set(), set()
            if augment(i, ceq, cvar):
                break
            for j in sorted(cvar):
                add_derivative(j)
            assign.extend([None] * (len(var_syms) - len(assign)))
            for l in sorted(ceq):
                used = [var_index[v.name()] for v in ca.symvar(residuals[l])
                        if v.name() in var_index and A[var_index[v.name()]] is not None]
                r = differentiate(residuals[l], [var_syms[j] for j in used],
                                  [var_syms[A[j]] for j in used])
                n = len(residuals)
                residuals.append(r)
                origin.append(origin[l])
                order.append(order[l] + 1)
                parent.append(l)
                B.append(None)
                B[l] = n
                inc.append(eq_incidence(r))
            for j in sorted(cvar):
                assign[A[j]] = B[assign[j]]
            i = B[i]
        else:
            e = eqs[k]
            raise ModelError(f"index reduction did not converge for the equation "
                             f"{e.describe()}: the model is probably singular (a constraint "
                             f"on parameters only, or a redundant set of constraints)")
    for l in range(n_orig, len(residuals)):
        differentiated.append((f"d/dt {origin[l].text}", order[l]))

    # Dummy derivatives ---------------------------------------------------------------------
    dummies: set[int] = set()
    warnings = []
    generic = False      # (the warning is given once)
    point = _start_point(am, var_syms, start_values or {})
    flatvars = am.variables
    G = [l for l in range(len(residuals)) if order[l] >= 1 and B[l] is None]
    Z = sorted({j for l in G for j in inc[l] if A[j] is None and _order_of(j, var_syms, chains,
                                                                              var_base) >= 1})
    while G:
        if len(Z) < len(G):
            raise ModelError("dummy derivative selection failed: fewer candidate derivatives "
                             "than differentiated equations (" +
                             ", ".join(origin[l].text for l in G[:5]) + ")")
        J = _jacobian_at(table, [residuals[l] for l in G], [var_syms[j] for j in Z], point)
        # state_select first; within a class, a derivative of a derivative is made a dummy
        # before the derivative of a declared variable (so states keep their own names)
        lower_of = {a: k for k, a in enumerate(A) if a is not None}
        pref = [2 * _DUMMY_PREFERENCE.get(flatvars[var_base[j]].state_select, 2) +
                (0 if table.info[var_syms[lower_of[j]].name()].kind == "der" else 1)
                if j in lower_of else 2 * _DUMMY_PREFERENCE.get(
                    flatvars[var_base[j]].state_select, 2) + 1 for j in Z]
        chosen = _select_columns(J, pref, len(G))
        if chosen is None and not start_values:
            # start values of intermediate variables (positions of frames, rod vectors) are
            # usually not consistent, often zero, where the constraint Jacobian loses rank:
            # choose at a generic point (a choice that is structurally sound); where the run
            # meets a point at which it is singular, the simulator chooses again (dynamic
            # state selection, for selections small enough to be watched)
            J = _jacobian_at(table, [residuals[l] for l in G], [var_syms[j] for j in Z],
                             _generic_point(am, point))
            chosen = _select_columns(J, pref, len(G))
            if chosen is not None and not generic:
                generic = True
                warnings.append("the constraint Jacobian is singular at the start values; "
                                "states were chosen at a generic point near them")
        if chosen is None:
            raise ModelError("the constraint equations " + "; ".join(
                origin[l].text for l in G[:6]) + " are singular at the start values: no set "
                "of states can be chosen there (check the start values and the constraints)")
        sel = [Z[c] for c in chosen]
        dummies.update(sel)
        G = [parent[l] for l in G if order[l] >= 2]
        lower = {j: k for k, j in enumerate(A) if j is not None}
        Z = sorted({lower[j] for j in sel if _order_of(lower[j], var_syms, chains, var_base) >= 1})

    states, state_ders, unknowns = [], [], []
    for name, chain in chains.items():
        idx = [var_index[s.name()] for s in chain]
        for pos, j in enumerate(idx):
            is_highest = pos == len(idx) - 1
            if not is_highest and idx[pos + 1] not in dummies:
                states.append(var_syms[j])
                state_ders.append(var_syms[idx[pos + 1]])
                if flatvars[name].state_select == "never":
                    warnings.append(f"{name} has state_select=never but had to be a state")
            else:
                unknowns.append(var_syms[j])
    for name, v in flatvars.items():
        if v.state_select == "always" and v.variability == "continuous" and \
                v.sym.name() not in {s.name() for s in states}:
            warnings.append(f"{name} has state_select=always but is not a state "
                            f"(it is not differentiated, or it is fixed by a constraint)")
    out_eqs = []
    for l, r in enumerate(residuals):
        e = origin[l]
        if order[l] == 0:
            out_eqs.append(FlatEquation(r, e.origin, e.text, e.kind))
        else:
            out_eqs.append(FlatEquation(r, e.origin, f"d{order[l]}/dt{order[l]} [{e.text}]",
                                        e.kind))
    if len(out_eqs) != len(unknowns):
        raise ModelError(f"internal: index-1 system has {len(out_eqs)} equations for "
                         f"{len(unknowns)} unknowns after dummy derivative selection")
    return ReducedModel(am, out_eqs, unknowns, states, state_ders, disc_eqs, disc, chains,
                        sorted(var_syms[j].name() for j in dummies), differentiated, warnings)


def _order_of(j, var_syms, chains, var_base):
    chain = chains[var_base[j]]
    name = var_syms[j].name()
    for k, s in enumerate(chain):
        if s.name() == name:
            return k
    return 0


def _start_point(am: AliasModel, syms, start_values):
    """Numeric values of every symbol at the start values (guesses), or at the given values
    (a point of a run, for a new state selection), for the Jacobian of the selection."""
    vals = {}
    for name, v in am.variables.items():
        s = start_values.get(name, v.start)
        vals[name] = 0.0 if s is None else float(s)
    for s in syms:
        if s.name() in start_values and s.name() not in vals:
            vals[s.name()] = float(start_values[s.name()])
    vals.update(am.flat.parameters)
    return vals


def _generic_point(am: AliasModel, point):
    """``point`` with every variable moved to a reproducible pseudo-random value near its
    start value (parameters kept): a point where the constraint Jacobian has its generic
    rank."""
    rng = np.random.default_rng(20261212)
    out = dict(point)
    for name in sorted(point):
        if name not in am.flat.parameters:
            out[name] = point[name] + rng.uniform(0.5, 1.5) * rng.choice((-1.0, 1.0)) * \
                max(0.1, abs(point[name]))
    return out


def _jacobian_at(table, rows, cols, point):
    """The Jacobian of rows by cols at point, as a sparse matrix (CSC) of its structural
    non-zeros (their values may still be 0 or NaN there)."""
    import scipy.sparse
    x = ca.vertcat(*cols)
    J = ca.jacobian(ca.vertcat(*rows), x)
    free = [s for s in ca.symvar(J)]
    f = ca.Function("J", [ca.vertcat(*free)] if free else [SX.sym("_", 0)], [J])
    vals = []
    for s in free:
        name = s.name()
        info = table.info.get(name)
        if name in point:
            vals.append(point[name])
        elif info is not None and info.kind == "condition":
            vals.append(0.0)
        elif name == "homotopy_lambda":
            vals.append(1.0)
        else:
            vals.append(0.0)
    out = f(vals) if free else f([])
    sp = out.sparsity()
    data = np.array(out.nonzeros(), dtype=float)
    return scipy.sparse.csc_matrix((data, np.array(sp.row(), dtype=np.int64),
                                    np.array(sp.colind(), dtype=np.int64)),
                                   shape=(sp.size1(), sp.size2()))


def _select_columns(J, pref, m):
    """Choose m columns of J (m rows; a sparse matrix) forming a non-singular block.

    The rows and columns split into independent groups (connected components of the
    non-zero pattern: one per mechanism or drive train, typically); in each group, columns
    are taken by preference class (lowest first) and within a class by QR with column
    pivoting (largest pivots first), on the group's dense block."""
    import scipy.sparse
    import scipy.sparse.csgraph
    J = scipy.sparse.csr_matrix(J)
    J.sort_indices()
    rows, cols = J.shape
    nz = J.copy()
    nz.data = np.abs(nz.data) > 0
    nz.eliminate_zeros()
    nz = scipy.sparse.csr_matrix(nz, dtype=bool)
    graph = scipy.sparse.bmat([[None, nz], [scipy.sparse.csr_matrix(nz.T), None]])
    n_comp, label = scipy.sparse.csgraph.connected_components(graph, directed=False)
    chosen = []
    with _single_threaded_blas():
        for c in range(n_comp):
            r_idx = np.nonzero(label[:rows] == c)[0]
            c_idx = np.nonzero(label[rows:] == c)[0]
            if not len(r_idx):
                continue
            block = J[r_idx][:, c_idx].toarray()
            sub = _select_in_group(block, [pref[k] for k in c_idx], len(r_idx))
            if sub is None:
                return None
            chosen += [int(c_idx[k]) for k in sub]
    return chosen if len(chosen) == m else None


def _single_threaded_blas():
    """Run the selection's QR factorizations on one BLAS thread: the matrices are small
    (a few hundred rows), where OpenBLAS's threads only add synchronisation, which on a
    loaded machine made them 10-100 times slower. (The results do not depend on it.)"""
    return threadpool_limits(limits=1, user_api="blas")


def _select_in_group(J, pref, m):
    import scipy.linalg
    chosen = []
    basis = np.zeros((J.shape[0], 0))
    scale = max(1.0, float(np.max(np.abs(J)))) if J.size else 1.0
    for level in sorted(set(pref)):
        if len(chosen) == m:
            break
        cand = [c for c in range(J.shape[1]) if pref[c] == level]
        M = J[:, cand]
        if basis.shape[1]:
            M = M - basis @ (basis.T @ M)
        Q, R, piv = scipy.linalg.qr(M, mode="economic", pivoting=True)
        diag = np.abs(np.diag(R)) if R.size else np.zeros(0)
        rank = int(np.sum(diag > 1e-10 * scale))
        take = min(rank, m - len(chosen))
        chosen += [cand[k] for k in piv[:take]]
        basis = np.hstack([basis, Q[:, :take]])
    return chosen if len(chosen) == m else None
