"""Stage 8a, the initial system: equations that fix a consistent start point.

Unknowns: every unknown of the index-1 system and every state. Equations: the index-1 system
itself (so differentiated constraints hold at the start), the initial equations, and
``v = start`` for every continuous variable with fixed=True. If that leaves states
undetermined, ``x = start`` is added for them (Modelica's rule; listed as a warning); if it
over-determines the start, a StructuralError names the conflicting equations, except for
initial equations that are only structurally redundant: those are set aside and checked at
the solution (an inconsistent one is named then).

The system is sorted and torn like the simulation system; its tearing variables are solved
by Newton from their start values (``acausal.solver.initialize``).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import casadi as ca

from ..lang.component import ModelError
from ..lang.expressions import SX
from .emit import ComposedBlocks, compose, compose_blocks
from .flatten import FlatEquation
from .index_reduction import ReducedModel
from .sort_tear import SortedSystem, sort_and_tear
from .structure import (StructuralError, augment_matching, dulmage_mendelsohn, incidence,
                        max_matching)


@dataclass
class InitialSystem:
    sorted: SortedSystem
    composed: ComposedBlocks
    unknowns: list[SX]
    guesses: dict[str, SX]          # start values of the iteration variables (of parameters)
    added_start_equations: list[str] = field(default_factory=list)
    #: structurally redundant initial equations, (equation, residual of the iteration
    #: variables), that must hold at the solution
    redundant: list = field(default_factory=list)

    def __str__(self):
        lines = [f"initial system: {len(self.unknowns)} unknowns, "
                 f"{len(self.composed.z)} iteration variables"]
        for e, _ in self.redundant:
            lines.append(f"redundant initial equation (checked at the solution): {e.describe()}")
        if self.added_start_equations:
            lines.append("states fixed to their start values (no initial condition given): " +
                         ", ".join(self.added_start_equations))
        return "\n".join(lines) + "\n" + str(self.sorted)


def build_initial_system(reduced: ReducedModel, solver=None) -> InitialSystem:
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
    inc = incidence([e.residual for e in eqs], unknowns)
    match = max_matching(len(eqs), n_u, inc)
    redundant = []
    if len(match) < len(eqs):
        # an unmatched initial equation may still be consistent (SteadyState of an integrator
        # whose input is zero at the start): set it aside and check it at the solution
        over, _ = dulmage_mendelsohn(len(eqs), n_u, inc, match)
        unmatched = [i for i in range(len(eqs)) if i not in match]
        n_dae = len(reduced.equations)
        if any(i < n_dae for i in unmatched):
            lines = ["the initial conditions over-determine the model: these equations "
                     "conflict (remove a fixed=True or an initial equation):"]
            lines += [f"  - {eqs[i].describe()}" for i in over[:20]]
            raise StructuralError("\n".join(lines), [eqs[i] for i in over])
        redundant = [eqs[i] for i in unmatched]
        keep = [i for i in range(len(eqs)) if i in match]
        eqs = [eqs[i] for i in keep]
        inc = [inc[i] for i in keep]
        match = {k: match[i] for k, i in enumerate(keep)}
    # states left undetermined get x = start: a candidate equation per state, kept when an
    # augmenting path shows it determines something the other equations do not
    first_state = len(reduced.unknowns)
    for k, s in enumerate(reduced.states):
        if len(match) == n_u:
            break
        v = variables.get(s.name())
        start = _start_of(v)
        inc.append([first_state + k])
        if augment_matching(match, inc, len(eqs)):
            eqs.append(FlatEquation(s - start, v.owner if v else "", f"{s.name()} = "
                                    f"{_fmt(start)} (start value used as initial condition)",
                                    "default-start"))
            added.append(s.name())
        else:
            inc.pop()
    if len(eqs) != n_u:
        over, under = dulmage_mendelsohn(len(eqs), n_u, inc, match)
        lines = [f"the initial system has {len(eqs)} equations for {n_u} unknowns"]
        lines += [f"  undetermined at the start: {unknowns[j].name()}" for j in under[:20]]
        raise StructuralError("\n".join(lines))
    system = sort_and_tear(eqs, unknowns, "the initial system", solver,
                           reduced.alias.guessed())
    table = reduced.alias.flat.table
    modes = frozenset(list(reduced.discrete) +
                      [c.sym.name() for c in reduced.alias.flat.conditions]
                      + [i.name for i in table.info.values() if i.kind == "pre"])
    composed = compose_blocks(system, inline_linear=True, modes=modes)
    guesses = {t.name(): _start_of(variables.get(t.name())) for t in composed.z}
    checks = [(e, compose(e.residual, composed.value)) for e in redundant]
    return InitialSystem(system, composed, unknowns, guesses, added, checks)


def _start_of(v) -> SX:
    """The start value of a variable (a number or a parameter expression); 0 if none."""
    if v is None:
        return SX(0)
    if v.start_expr is not None:
        return v.start_expr
    return SX(0.0 if v.start is None else v.start)


def _fmt(e):
    e = SX(e)
    return f"{float(ca.evalf(e)):g}" if e.is_constant() else str(e)
