"""Stage 4, structure: incidence, maximum matching and structural diagnostics.

The bipartite graph links each equation to the unknowns it contains (a variable and its
derivatives count as one unknown here: the question is whether the model is balanced and
structurally regular, before index reduction decides which derivative is solved where).
A maximum matching (Hopcroft-Karp, networkx) that leaves equations or variables unmatched
means the model is structurally singular; the Dulmage-Mendelsohn decomposition then gives
the over-determined part (equations reachable from an unmatched equation by alternating
paths) and the under-determined part (variables reachable from an unmatched variable), which
:class:`StructuralError` reports with the components that declared them.
"""
from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import networkx as nx

from .alias import AliasModel
from .errors import StructuralError  # noqa: F401  (re-exported: raised by this stage)


def incidence(residuals: list, syms: list) -> list[list[int]]:
    """For each residual, the indices of the symbols in `syms` it depends on (structurally)."""
    if not residuals:
        return []
    if not syms:
        return [[] for _ in residuals]
    f = ca.Function("inc", [ca.vertcat(*syms)], [ca.vertcat(*residuals)], {"allow_free": True})
    sp = f.sparsity_jac(0, 0)
    rows = [[] for _ in residuals]
    colind, row = sp.colind(), sp.row()
    for j in range(len(syms)):
        for k in range(colind[j], colind[j + 1]):
            rows[row[k]].append(j)
    return rows


def max_matching(n_eq: int, n_var: int, inc: list[list[int]]) -> dict[int, int]:
    """Maximum matching equation index -> variable index (Hopcroft-Karp).

    Nodes are integers (equations 0..n_eq-1, variables n_eq..): networkx iterates sets of
    nodes, and integer hashes, unlike string hashes, do not change between runs, so the
    matching (and with it state selection and sorting) is deterministic."""
    g = nx.Graph()
    g.add_nodes_from(range(n_eq + n_var))
    for i, js in enumerate(inc):
        for j in js:
            g.add_edge(i, n_eq + j)
    m = nx.bipartite.hopcroft_karp_matching(g, top_nodes=range(n_eq))
    return {k: v - n_eq for k, v in m.items() if k < n_eq}


def augment_matching(match: dict[int, int], inc: list[list[int]], i: int) -> bool:
    """Try to match equation i by an augmenting path (match is updated in place)."""
    eq_of = {j: e for e, j in match.items()}
    seen = set()

    def visit(e):
        for j in inc[e]:
            if j in seen:
                continue
            seen.add(j)
            if j not in eq_of or visit(eq_of[j]):
                match[e] = j
                eq_of[j] = e
                return True
        return False

    return visit(i)


def dulmage_mendelsohn(n_eq, n_var, inc, match):
    """(over-determined equation indices, under-determined variable indices)."""
    var_of = match
    eq_of = {j: i for i, j in match.items()}
    var_eqs = [[] for _ in range(n_var)]
    for i, js in enumerate(inc):
        for j in js:
            var_eqs[j].append(i)
    over, stack = set(), [i for i in range(n_eq) if i not in var_of]
    while stack:
        i = stack.pop()
        if i in over:
            continue
        over.add(i)
        for j in inc[i]:
            if j in eq_of and eq_of[j] not in over:
                stack.append(eq_of[j])
    under, stack = set(), [j for j in range(n_var) if j not in eq_of]
    while stack:
        j = stack.pop()
        if j in under:
            continue
        under.add(j)
        for i in var_eqs[j]:
            if i in var_of and var_of[i] not in under:
                stack.append(var_of[i])
    return sorted(over), sorted(under)


@dataclass
class StructureReport:
    n_equations: int
    n_unknowns: int
    n_discrete: int

    def __str__(self):
        return (f"structure: {self.n_equations} continuous equations, {self.n_unknowns} "
                f"continuous unknowns, {self.n_discrete} discrete variables: structurally "
                f"regular")


def check_structure(am: AliasModel) -> StructureReport:
    """Raise StructuralError when the continuous part is not balanced and regular."""
    table = am.flat.table
    inputs = set(am.flat.inputs)
    cont = [v for v in am.variables.values()
            if v.variability == "continuous" and v.name not in inputs]
    index = {v.name: k for k, v in enumerate(cont)}
    syms, owner = [], []
    for v in cont:
        syms.append(v.sym)
        owner.append(index[v.name])
    # derivatives count as their base variable
    for info in table.info.values():
        if info.kind == "der":
            base = info.base
            while table.info[base].kind == "der":
                base = table.info[base].base
            if base in index:
                syms.append(info.sym)
                owner.append(index[base])
    disc = {v.name for v in am.variables.values() if v.variability == "discrete"}
    cont_names = {s.name() for s in syms}
    eqs = [e for e in am.equations if not _is_discrete_equation(e, cont_names, disc)]
    raw = incidence([e.residual for e in eqs], syms)
    inc = [sorted({owner[j] for j in js}) for js in raw]
    n_eq, n_var = len(eqs), len(cont)
    for i, js in enumerate(inc):
        if not js:
            fixed = [am.fixed_by[v] for v in eqs[i].eliminated if v in am.fixed_by]
            lines = [f"the model is over-determined: the equation {eqs[i].describe()} contains "
                     f"no unknown (it is redundant or contradicts the others)"]
            if fixed:
                lines.append("its variables are already fixed by:")
                lines += [f"  - {v}: {e.describe()}" for v, e in
                          zip([v for v in eqs[i].eliminated if v in am.fixed_by], fixed)]
            raise StructuralError("\n".join(lines), [eqs[i]] + fixed)
    match = max_matching(n_eq, n_var, inc)
    if len(match) == n_eq == n_var:
        return StructureReport(n_eq, n_var, len(disc))
    over, under = dulmage_mendelsohn(n_eq, n_var, inc, match)
    lines = [f"the model is structurally singular: {n_eq} equations for {n_var} unknowns"]
    if over:
        lines.append(f"over-determined: these {len(over)} equations determine only "
                     f"{len({j for i in over for j in inc[i]})} unknowns; remove one or turn "
                     f"it into something else:")
        lines += [f"  - {eqs[i].describe()}" for i in over[:20]]
        if len(over) > 20:
            lines.append(f"  ... and {len(over) - 20} more")
    if under:
        lines.append(f"under-determined: no equation is left to determine these "
                     f"{len(under)} variables; add an equation, connect them, or give a value:")
        lines += [f"  - {cont[j].name} (declared in "
                  f"'{cont[j].owner or 'the model'}')" for j in under[:20]]
        if len(under) > 20:
            lines.append(f"  ... and {len(under) - 20} more")
    lines[1:1] = _loop_hints(am.flat.graph, [eqs[i] for i in over])
    raise StructuralError("\n".join(lines), [eqs[i] for i in over], [cont[j] for j in under])


def _loop_hints(graph, over) -> list[str]:
    """What to do where equality-constraint residues of a kinematic loop are among the
    over-determined equations: the loop named by its components. A loop of revolute joints
    with parallel axes (a planar loop) closes with 3 of the 6 cut conditions only, so the
    orientation residue over-determines it (and its cut forces along the axes are not
    unique); MSL's answer is to close it with a RevolutePlanarLoopConstraint."""
    lines = []
    for cut in graph.cuts:
        tag = f"equalityConstraint({cut.a}, {cut.b})"
        if not any(e.kind == "loop-residue" and e.text.startswith(tag) for e in over):
            continue
        loop = graph.loop_components(cut)
        names = ", ".join(f"{c._full} ({type(c).__name__})" for c in loop)
        revolutes = [c._full for c in loop if type(c).__name__ == "Revolute"]
        lines.append(
            f"the kinematic loop closed at {cut.origin or cut} runs through {names}; its "
            f"orientation residue is among the over-determined equations. If the loop is planar (its revolute joints have "
            f"parallel axes), only 3 of the 6 loop-closure conditions are independent and the "
            f"cut forces along the axes are not unique: replace one of its revolute joints"
            + (f" ({', '.join(revolutes)})" if revolutes else "")
            + " by RevolutePlanarLoopConstraint, which closes the loop with the conditions in "
              "the plane only (not the joint that carries the states)")
    return lines


def _is_discrete_equation(eq, cont_names, disc):
    """An equation with no continuous unknown (names in cont_names) that contains a
    discrete variable."""
    names = {s.name() for s in ca.symvar(eq.residual)}
    if not names & disc:
        return False
    return not (names & cont_names)
