"""Stage 8a, the initial system: equations that fix a consistent start point.

Unknowns: every unknown of the index-1 system and every state. Equations: the index-1 system
itself (so differentiated constraints hold at the start), the initial equations, and
``v = start`` for every continuous variable with fixed=True. If that leaves states
undetermined, ``x = start`` is added for them (Modelica's rule; listed as a warning); if it
over-determines the start, a StructuralError names the conflicting equations.

The system is sorted and torn like the simulation system; its tearing variables are solved
by Newton from their start values (``acausal.solver.initialize``).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import casadi as ca

from ..lang.component import ModelError
from ..lang.expressions import SX
from .emit import ComposedBlocks, compose_blocks
from .flatten import FlatEquation
from .index_reduction import ReducedModel
from .sort_tear import SortedSystem, sort_and_tear
from .structure import StructuralError, dulmage_mendelsohn, incidence, max_matching


@dataclass
class InitialSystem:
    sorted: SortedSystem
    composed: ComposedBlocks
    unknowns: list[SX]
    guesses: dict[str, float]
    added_start_equations: list[str] = field(default_factory=list)

    def __str__(self):
        lines = [f"initial system: {len(self.unknowns)} unknowns, "
                 f"{len(self.composed.z)} iteration variables"]
        if self.added_start_equations:
            lines.append("states fixed to their start values (no initial condition given): " +
                         ", ".join(self.added_start_equations))
        return "\n".join(lines) + "\n" + str(self.sorted)


def build_initial_system(reduced: ReducedModel) -> InitialSystem:
    am = reduced.alias
    variables = am.variables
    unknowns = list(reduced.unknowns) + list(reduced.states)
    eqs = list(reduced.equations) + list(am.initial_equations)
    for name, v in variables.items():
        if v.variability != "continuous" or name in am.flat.inputs or not v.fixed:
            continue
        if v.start is None and v.start_expr is None:
            raise ModelError(f"{name} (in '{v.owner or 'the model'}') has fixed=True but no "
                             f"start value")
        start = v.start_expr if v.start_expr is not None else SX(v.start)
        eqs.append(FlatEquation(v.sym - start, v.owner, f"{name} = start ({_fmt(start)})",
                                "fixed-start"))
    added = []
    n_u = len(unknowns)
    if len(eqs) < n_u or True:
        inc = incidence([e.residual for e in eqs], unknowns)
        match = max_matching(len(eqs), n_u, inc)
        if len(match) < len(eqs):
            over, _ = dulmage_mendelsohn(len(eqs), n_u, inc, match)
            lines = ["the initial conditions over-determine the model: these equations "
                     "conflict (remove a fixed=True or an initial equation):"]
            lines += [f"  - {eqs[i].describe()}" for i in over[:20]]
            raise StructuralError("\n".join(lines), [eqs[i] for i in over])
        matched_vars = set(match.values())
        state_idx = {s.name(): len(reduced.unknowns) + k for k, s in enumerate(reduced.states)}
        for s in reduced.states:
            j = state_idx[s.name()]
            if j in matched_vars:
                continue
            v = variables.get(s.name())
            start = 0.0 if v is None or v.start is None else v.start
            eqs.append(FlatEquation(s - start, v.owner if v else "", f"{s.name()} = "
                                    f"{start:g} (start value used as initial condition)",
                                    "default-start"))
            added.append(s.name())
        if len(eqs) != n_u:
            inc = incidence([e.residual for e in eqs], unknowns)
            match = max_matching(len(eqs), n_u, inc)
            over, under = dulmage_mendelsohn(len(eqs), n_u, inc, match)
            lines = [f"the initial system has {len(eqs)} equations for {n_u} unknowns"]
            lines += [f"  undetermined at the start: {unknowns[j].name()}" for j in under[:20]]
            lines += [f"  conflicting: {eqs[i].describe()}" for i in over[:20]]
            raise StructuralError("\n".join(lines))
    system = sort_and_tear(eqs, unknowns, "the initial system")
    composed = compose_blocks(system, inline_linear=True)
    guesses = {}
    for t in composed.z:
        v = variables.get(t.name())
        guesses[t.name()] = 0.0 if v is None or v.start is None else v.start
    return InitialSystem(system, composed, unknowns, guesses, added)


def _fmt(e):
    e = SX(e)
    return f"{float(ca.evalf(e)):g}" if e.is_constant() else str(e)
