"""The compiler driver: runs the stages in order and keeps every intermediate form.

``compile_model(Model)`` returns a :class:`CompiledModel`; ``compiled.dump(stage)`` prints one
stage's intermediate form (instantiate, flatten, alias, structure, index, sort, emit,
initial), ``compiled.report()`` the summary that ``acausal check`` shows.
"""
from __future__ import annotations

import time as _time
from dataclasses import dataclass, field

from ..lang.component import Experiment, Model
from ..lang.expressions import active_table
from .alias import AliasModel, eliminate_aliases
from .emit import EmittedSystem, emit
from .flatten import FlatModel, flatten
from .index_reduction import ReducedModel, reduce_index
from .initial_system import InitialSystem, build_initial_system
from .instantiate import InstanceTree, instantiate
from .sort_tear import ExplicitSolver, SortedSystem, sort_and_tear
from .structure import StructureReport, check_structure

STAGES = ("instantiate", "flatten", "alias", "structure", "index", "sort", "emit", "initial")


@dataclass
class CompiledModel:
    name: str
    experiment: Experiment
    tree: InstanceTree
    flat: FlatModel
    alias: AliasModel
    structure: StructureReport
    reduced: ReducedModel
    sorted: SortedSystem
    emitted: EmittedSystem
    initial: InitialSystem
    timings: dict[str, float] = field(default_factory=dict)

    def dump(self, stage: str) -> str:
        obj = {"instantiate": self.tree, "flatten": self.flat, "alias": self.alias,
               "structure": self.structure, "index": self.reduced, "sort": self.sorted,
               "emit": self.emitted, "initial": self.initial}[stage]
        return str(obj)

    def report(self) -> str:
        e, r, f = self.emitted, self.reduced, self.flat
        n_vars = len(f.variables)
        lines = [f"model {self.name}",
                 f"  variables: {n_vars} ({len(self.alias.aliases)} aliases eliminated), "
                 f"equations: {len(f.equations)} (after alias elimination "
                 f"{len(self.alias.equations)}, after index reduction {len(r.equations)})",
                 f"  parameters: {len(e.p)}, discrete variables: {len(r.discrete)}, "
                 f"event conditions: {len(e.crossings)}, when-clauses: {len(e.whens)}",
                 f"  states ({len(e.x)}): {', '.join(e.x_names) or 'none'}",
                 f"  system: {'ODE (CVODES)' if e.is_ode else 'index-1 DAE (IDAS)'}, "
                 f"{len(e.z)} algebraic iteration variables"]
        if r.dummies:
            lines.append(f"  index reduction: {len(r.differentiated)} equations differentiated,"
                         f" dummy derivatives: {', '.join(r.dummies)}")
        loops = self.sorted.torn_blocks
        if loops:
            lines.append(f"  algebraic loops ({len(loops)}):")
            for b in loops:
                lines.append(f"    {b.size} equations torn to {len(b.tear)}: "
                             f"{', '.join(t.name() for t in b.tear)}")
        if f.graph.nodes:
            lines.append(f"  over-determined connectors: {len(f.graph.nodes)} records, roots: "
                         f"{', '.join(f.graph.roots)}")
            for c in f.graph.cuts:
                lines.append(f"    loop cut at {c}")
        if self.initial.added_start_equations:
            lines.append("  initial values taken from start (no initial condition given): " +
                         ", ".join(self.initial.added_start_equations))
        for w in r.warnings:
            lines.append(f"  warning: {w}")
        lines.append("  compile time: " + ", ".join(f"{k} {v * 1e3:.0f} ms"
                                                   for k, v in self.timings.items()))
        return "\n".join(lines)


def compile_model(model, overrides: dict | None = None) -> CompiledModel:
    """Run every compiler stage on a Model class or instance."""
    timings = {}
    t0 = _time.perf_counter()

    def lap(name):
        nonlocal t0
        t1 = _time.perf_counter()
        timings[name] = t1 - t0
        t0 = t1

    tree = instantiate(model, overrides)
    lap("instantiate")
    flat = flatten(tree)
    lap("flatten")
    with active_table(tree.table):
        am = eliminate_aliases(flat)
        lap("alias")
        structure = check_structure(am)
        lap("structure")
        reduced = reduce_index(am)
        lap("index")
        solver = ExplicitSolver(tree.values)
        system = sort_and_tear(reduced.equations, reduced.unknowns, "the model", solver,
                               am.guessed())
        lap("sort")
        emitted = emit(reduced, system)
        lap("emit")
        initial = build_initial_system(reduced, ExplicitSolver(tree.values))
        lap("initial")
    root = tree.root
    exp = getattr(type(root), "experiment", None) or Experiment()
    return CompiledModel(type(root).__name__, exp, tree, flat, am, structure, reduced, system,
                         emitted, initial, timings)


def reselect_states(compiled: CompiledModel, values: dict[str, float],
                    known: dict | None = None):
    """The same model with states chosen again, at the point `values` (variable name ->
    value, derivatives included) of a run: index reduction, sorting, emission and the initial
    system are redone; instantiation, flattening and alias elimination are kept.

    Returns (state names, CompiledModel); when `known` (state names -> object) already has
    the selection, only the state names are computed and (names, None) is returned."""
    tree, am = compiled.tree, compiled.alias
    t0 = _time.perf_counter()
    with active_table(tree.table):
        reduced = reduce_index(am, values)
        key = tuple(s.name() for s in reduced.states)
        if known is not None and key in known:
            return key, None
        solver = ExplicitSolver(tree.values)
        system = sort_and_tear(reduced.equations, reduced.unknowns, "the model", solver,
                               am.guessed())
        emitted = emit(reduced, system)
        initial = build_initial_system(reduced, ExplicitSolver(tree.values))
    timings = {"reselect": _time.perf_counter() - t0}
    return key, CompiledModel(compiled.name, compiled.experiment, tree, compiled.flat, am,
                              compiled.structure, reduced, system, emitted, initial, timings)


__all__ = ["CompiledModel", "compile_model", "reselect_states", "STAGES", "Model"]
