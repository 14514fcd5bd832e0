"""Stage 6, sort and tear: block lower triangular form of the index-1 system.

A perfect matching of equations to unknowns (Hopcroft-Karp) orients the equation graph;
its strongly connected components (networkx), in topological order, are the blocks.
A block of one equation whose unknown enters linearly is solved explicitly,
v = -r(v=0) / (dr/dv). A larger block (an algebraic loop) is torn with Cellier's heuristic:
equations that have a single unknown left which they can be solved for explicitly are
assigned in turn; when none is left, the unknown that occurs in most of the remaining
equations becomes an iteration (tearing) variable. The unassigned equations are the
residuals, one per tearing variable. Whether a torn block is linear in its tearing
variables is decided when it is emitted.

``str(system)`` prints the blocks with their equations, tearing variables and residuals.
"""
from __future__ import annotations

import heapq
from dataclasses import dataclass, field

import casadi as ca
import networkx as nx

from ..lang.component import ModelError
from ..lang.expressions import SX
from .flatten import FlatEquation
from .structure import StructuralError, dulmage_mendelsohn, incidence, max_matching


@dataclass
class Block:
    """Solved unknowns of one strongly connected component.

    explicit: [(unknown, equation index, solution expression)] in evaluation order; for a
    torn block these are the inner assignments, evaluated once the tearing variables are known.
    tear: tearing variables; residuals: [(equation index, residual expression)].
    """

    explicit: list = field(default_factory=list)
    tear: list = field(default_factory=list)
    residuals: list = field(default_factory=list)

    @property
    def size(self):
        return len(self.explicit) + len(self.tear)


@dataclass
class SortedSystem:
    equations: list[FlatEquation]
    unknowns: list[SX]
    blocks: list[Block]
    #: parameter-only coefficients the explicit solutions divide by (coefficient, variable,
    #: equation text): they must stay non-zero when parameters change
    divisors: list = field(default_factory=list)

    @property
    def torn_blocks(self):
        return [b for b in self.blocks if b.tear]

    def __str__(self):
        lines = [f"sorted: {len(self.blocks)} blocks for {len(self.unknowns)} unknowns, "
                 f"{len(self.torn_blocks)} algebraic loops"]
        for k, b in enumerate(self.blocks):
            if not b.tear:
                v, i, _ = b.explicit[0]
                lines.append(f"  block {k}: {v.name()} from {self.equations[i].text}")
            else:
                lines.append(f"  block {k}: algebraic loop of {b.size} equations, tearing "
                             f"variables {', '.join(t.name() for t in b.tear)}")
                for v, i, _ in b.explicit:
                    lines.append(f"      {v.name()} from {self.equations[i].text}")
                for i, _ in b.residuals:
                    lines.append(f"      residual: {self.equations[i].text}")
        return "\n".join(lines)


class ExplicitSolver:
    """Decides whether an equation can be solved explicitly for a variable, and how.

    residual(var) = 0 is solved as var = -residual(0) / (d residual / d var) when var enters
    linearly with a coefficient that cannot vanish during a run: a non-zero constant, or a
    parameter expression that is non-zero for the values the model is compiled with (a
    resistor with R = 0: v = R*i is then used for v, not for i). A coefficient that depends
    on variables (an entry of a rotation matrix, sin(phi), 0 in many start positions) or on
    a mode (``tau = if locked then sa else tau_slide``) could: such a variable is left to
    the algebraic loop it belongs to, which is solved as a whole (a QR solve, exact where
    the loop's matrix is non-singular).
    Parameter-only coefficients are recorded in ``divisors`` so that a run with other
    parameter values can check they are still non-zero.
    """

    def __init__(self, values=None):
        self.values = values or {}
        self.divisors: list[tuple[SX, SX, str]] = []   # (coefficient, variable, equation)

    def __call__(self, residual: SX, var: SX, text: str = ""):
        J = ca.jacobian(residual, var)
        if J.is_zero() or ca.depends_on(J, var):
            return None
        if J.is_constant():
            if float(ca.evalf(J)) == 0.0:
                return None
        else:
            names = [s.name() for s in ca.symvar(J)]
            if not all(n in self.values for n in names):
                return None
            f = ca.Function("J", [ca.vertcat(*ca.symvar(J))], [J])
            if float(f([self.values[n] for n in names])) == 0.0:
                return None
            self.divisors.append((J, var, text))
        r0 = ca.substitute(residual, var, SX(0))
        return -r0 / J


def solve_for(residual: SX, var: SX):
    """Explicit solution of residual(var) = 0 if var enters linearly, else None."""
    return ExplicitSolver()(residual, var)


def sort_and_tear(equations: list[FlatEquation], unknowns: list[SX],
                  what: str = "the model", solver: ExplicitSolver | None = None,
                  preferred=frozenset()) -> SortedSystem:
    """BLT-sort and tear; `solver` decides explicit solutions (see ExplicitSolver).

    ``preferred``: names of unknowns to take as tearing variables first (those with a start
    value given by a modifier: the user's guesses are where Newton should start)."""
    solver = solver or ExplicitSolver()
    n = len(unknowns)
    if len(equations) != n:
        raise ModelError(f"{what}: {len(equations)} equations for {n} unknowns")
    residuals = [e.residual for e in equations]
    inc = incidence(residuals, unknowns)
    match = max_matching(n, n, inc)
    if len(match) != n:
        over, under = dulmage_mendelsohn(n, n, inc, match)
        lines = [f"{what} is structurally singular after index reduction"]
        lines += [f"  over-determined: {equations[i].describe()}" for i in over[:15]]
        lines += [f"  under-determined: {unknowns[j].name()}" for j in under[:15]]
        raise StructuralError("\n".join(lines), [equations[i] for i in over],
                              [unknowns[j] for j in under])
    eq_of_var = {j: i for i, j in match.items()}
    g = nx.DiGraph()
    g.add_nodes_from(range(n))
    for i, js in enumerate(inc):
        for j in js:
            src = eq_of_var[j]
            if src != i:
                g.add_edge(src, i)
    cond = nx.condensation(g)
    blocks = []
    for c in nx.lexicographical_topological_sort(cond):
        members = sorted(cond.nodes[c]["members"])
        if len(members) == 1:
            i = members[0]
            j = match[i]
            sol = solver(residuals[i], unknowns[j], equations[i].text)
            if sol is not None:
                blocks.append(Block(explicit=[(unknowns[j], i, sol)]))
            else:
                blocks.append(Block(tear=[unknowns[j]], residuals=[(i, residuals[i])]))
            continue
        blocks.append(_tear(members, [match[i] for i in members], inc, residuals, unknowns,
                            lambda i, j: solver(residuals[i], unknowns[j], equations[i].text),
                            preferred))
    return SortedSystem(equations, unknowns, blocks, solver.divisors)


def _tear(eqs, vars_, inc, residuals, unknowns, solve, preferred=frozenset()) -> Block:
    """Cellier's heuristic: solve what is explicit; otherwise tear the unknown in the most
    open equations, a preferred one (see sort_and_tear) first.

    The assignment passes scan the open equations in order, each pass taking every equation
    left with one unknown that it can be solved for, until a pass assigns nothing. This is
    done with counters instead of re-scanning: ``left[i]`` unknowns of equation i remain,
    and the equations that reach one unknown are queued by their position, in the current
    pass if the scan has not passed them yet, else in the next one (the same order of
    assignments, and of calls of ``solve``, as a full scan of every pass)."""
    vset = set(vars_)
    eq_vars = {i: [j for j in inc[i] if j in vset] for i in eqs}
    var_eqs = {j: [] for j in vars_}
    for i in eqs:
        for j in eq_vars[i]:
            var_eqs[j].append(i)
    pos = {i: k for k, i in enumerate(eqs)}
    unknown = set(vars_)
    is_open = [True] * len(eqs)                 # by position
    left = {i: len(eq_vars[i]) for i in eqs}    # unknowns of i not yet assigned or torn
    n_open = {j: len(var_eqs[j]) for j in vars_}  # open equations that contain j
    pref = {j: unknowns[j].name() in preferred for j in vars_}
    # tearing candidates: max of (preferred, open equations, -j), lazily updated (the
    # count only decreases: an entry whose count is stale is dropped when it comes up)
    heap = [(-pref[j], -n_open[j], j) for j in vars_]
    heapq.heapify(heap)
    block = Block()
    cache = {}

    def solution(i, j):
        if (i, j) not in cache:
            cache[(i, j)] = solve(i, j)
        return cache[(i, j)]

    current = [pos[i] for i in eqs if left[i] == 1]   # already in position order
    upcoming = []
    cursor = -1

    def removed(j):
        # j was assigned or torn: equations that reach one unknown are queued
        for i in var_eqs[j]:
            left[i] -= 1
            if left[i] == 1 and is_open[pos[i]]:
                heapq.heappush(current if pos[i] > cursor else upcoming, pos[i])

    while unknown:
        # the assignment passes
        while current:
            progress = False
            while current:
                k = heapq.heappop(current)
                cursor = k
                i = eqs[k]
                if not is_open[k] or left[i] != 1:
                    continue
                j = next(j for j in eq_vars[i] if j in unknown)
                sol = solution(i, j)
                if sol is None:
                    continue
                block.explicit.append((unknowns[j], i, sol))
                unknown.discard(j)
                is_open[k] = False
                for jj in eq_vars[i]:
                    n_open[jj] -= 1
                    if jj in unknown:
                        heapq.heappush(heap, (-pref[jj], -n_open[jj], jj))
                progress = True
                removed(j)
            cursor = -1
            current, upcoming = upcoming, []
            if not progress:
                break
        if not unknown:
            break
        while True:
            _, neg, best = heapq.heappop(heap)
            if best in unknown and -neg == n_open[best]:
                break
        block.tear.append(unknowns[best])
        unknown.discard(best)
        removed(best)
    block.residuals = [(i, residuals[i]) for k, i in enumerate(eqs) if is_open[k]]
    if len(block.residuals) != len(block.tear):
        raise ModelError("internal: tearing produced "
                         f"{len(block.residuals)} residuals for {len(block.tear)} tearing vars")
    return block
