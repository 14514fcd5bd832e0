"""Stage 7, emit: CasADi functions of the sorted index-1 system.

Symbols are grouped as
  x  states (integrated), z  algebraic iteration variables (tearing variables of nonlinear or
  large loops, solved by IDAS), p  Real parameters, d  discrete-time values (frozen between
  events: event conditions, discrete variables, pre() values, homotopy lambda, initial()),
  t  time.
The blocks are composed in order: an explicit block's solution is substituted with the
expressions of what it uses, so every unknown becomes an expression of (x, z, p, d, t).
A torn block that is linear in its tearing variables (up to LINEAR_INLINE tearing variables)
is solved in closed form; other tearing variables become z with their residuals as the
algebraic equations.

:class:`EmittedSystem` holds the expressions; :meth:`EmittedSystem.functions` builds the
CasADi Functions ``ode``, ``alg``, ``outputs``, ``crossings`` once.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import casadi as ca

from ..lang.expressions import HOMOTOPY_LAMBDA, SX, _INITIAL, time as TIME
from .sort_tear import SortedSystem

LINEAR_INLINE = 8


def compose(expr: SX, value: dict[str, SX]) -> SX:
    """Substitute the known expressions of the unknowns that `expr` uses."""
    deps = [s for s in ca.symvar(expr) if s.name() in value]
    if not deps:
        return expr
    return ca.substitute(expr, ca.vertcat(*deps), ca.vertcat(*[value[s.name()] for s in deps]))


@dataclass
class ComposedBlocks:
    """Result of composing sorted blocks: value of every unknown, iteration variables and
    their residuals (with the equation each came from)."""

    value: dict[str, SX]
    z: list[SX] = field(default_factory=list)
    residuals: list[SX] = field(default_factory=list)
    residual_eq: list[int] = field(default_factory=list)
    linear_loops: int = 0
    nonlinear_loops: int = 0


def compose_blocks(system: SortedSystem, known: dict[str, SX] | None = None,
                   inline_linear: bool = True, modes: frozenset = frozenset()) -> ComposedBlocks:
    """Compose the blocks; linear loops of up to LINEAR_INLINE tearing variables are solved
    symbolically (inline_linear), except those whose matrix depends on one of ``modes``
    (names of discrete symbols): where a mode makes it singular (a stuck friction at the
    start) -r0/J is 0/0, while Newton keeps the undetermined variables at their start
    values."""
    value = dict(known or {})
    out = ComposedBlocks(value)
    for b in system.blocks:
        if not b.tear:
            v, i, sol = b.explicit[0]
            value[v.name()] = compose(sol, value)
            continue
        for t in b.tear:
            value[t.name()] = t
        for v, i, sol in b.explicit:
            value[v.name()] = compose(sol, value)
        res = [compose(r, value) for _, r in b.residuals]
        tv = ca.vertcat(*b.tear)
        rv = ca.vertcat(*res)
        # (the Jacobian only where the loop may be inlined: a large loop's is not needed)
        small = inline_linear and len(b.tear) <= LINEAR_INLINE
        J = ca.jacobian(rv, tv) if small else None
        if small and not ca.depends_on(J, tv) \
                and not (modes and any(s.name() in modes for s in ca.symvar(J))):
            r0 = ca.substitute(rv, tv, SX.zeros(tv.shape))
            sol = -ca.solve(J, r0) if len(b.tear) > 1 else -r0 / J
            for v, _, _ in b.explicit:
                value[v.name()] = ca.substitute(value[v.name()], tv, sol)
            for k, t in enumerate(b.tear):
                value[t.name()] = sol[k]
            out.linear_loops += 1
            continue
        out.nonlinear_loops += 1
        out.z += list(b.tear)
        out.residuals += res
        out.residual_eq += [i for i, _ in b.residuals]
    return out


@dataclass
class EmittedSystem:
    """The model as expressions of (x, z, p, d, t), ready for the solver."""

    name: str
    x: list[SX]
    x_names: list[str]
    xdot: list[SX]                       # der(x) expressions
    z: list[SX]
    alg: list[SX]                        # 0 = alg(x, z, ...)
    alg_eq_text: list[str]
    p: list[SX]
    p_names: list[str]
    p_values: list[float]
    d: list[SX]
    d_names: list[str]
    d_kinds: list[str]                   # condition, discrete, pre, special
    out_names: list[str]
    outputs: list[SX]
    crossings: list[SX]                  # zero functions of the conditions
    crossing_strict: list[bool]
    crossing_text: list[str]
    discrete_update: list[tuple[int, SX]]  # (index in d, expression) in evaluation order
    whens: list[dict]                    # condition, reinits [(x index, expr)], assigns, terminate
    asserts: list[tuple[SX, str, str, str]]   # condition, message, origin, level
    #: piecewise-polynomial time signals: (source, index of t0 in d, indices of the
    #: coefficients in d per column); see acausal.lang.lookup
    lookups: list = field(default_factory=list)
    _functions: dict = field(default_factory=dict, repr=False)

    @property
    def is_ode(self) -> bool:
        return not self.z

    def args(self):
        return [ca.vertcat(*self.x) if self.x else SX(0, 1),
                ca.vertcat(*self.z) if self.z else SX(0, 1),
                ca.vertcat(*self.p) if self.p else SX(0, 1),
                ca.vertcat(*self.d) if self.d else SX(0, 1),
                TIME]

    def functions(self) -> dict[str, ca.Function]:
        if self._functions:
            return self._functions
        a = self.args()
        names = ["x", "z", "p", "d", "t"]

        def fn(name, exprs):
            return ca.Function(name, a, [ca.vertcat(*exprs) if exprs else SX(0, 1)], names,
                               [name])

        self._functions = {
            "ode": fn("ode", self.xdot),
            "alg": fn("alg", self.alg),
            "outputs": fn("outputs", self.outputs),
            "crossings": fn("crossings", self.crossings),
        }
        return self._functions

    def __str__(self):
        kind = "ODE" if self.is_ode else "DAE"
        lines = [f"emitted {kind}: {len(self.x)} states, {len(self.z)} algebraic iteration "
                 f"variables, {len(self.p)} parameters, {len(self.d)} discrete values, "
                 f"{len(self.crossings)} crossing functions, {len(self.outputs)} outputs"]
        lines.append("states: " + ", ".join(self.x_names))
        if self.z:
            lines.append("algebraic: " + ", ".join(s.name() for s in self.z))
        return "\n".join(lines)


def special_symbols():
    """Discrete-time symbols every model has: homotopy lambda and initial()."""
    return [(HOMOTOPY_LAMBDA, "special"), (_INITIAL, "special")]


def emit(reduced, system: SortedSystem) -> EmittedSystem:
    """Compose the sorted blocks into the expressions of an :class:`EmittedSystem`."""
    am = reduced.alias
    flat = am.flat
    table = flat.table
    x = list(reduced.states)
    x_names = [s.name() for s in x]
    p_names = list(flat.parameters)
    p = [table.info[n].sym for n in p_names]
    p_values = [flat.parameters[n] for n in p_names]
    d, d_names, d_kinds = [], [], []
    for c in flat.conditions:
        d.append(c.sym), d_names.append(c.sym.name()), d_kinds.append("condition")
    for name in reduced.discrete:
        d.append(am.variables[name].sym), d_names.append(name), d_kinds.append("discrete")
    for info in table.info.values():
        if info.kind == "pre":
            d.append(info.sym), d_names.append(info.name), d_kinds.append("pre")
    for name in flat.inputs:
        d.append(flat.variables[name].sym), d_names.append(name), d_kinds.append("input")
    lookups = []
    for lk in getattr(table, "lookups", []):
        t0_index = len(d)
        d.append(lk.t0), d_names.append(lk.t0.name()), d_kinds.append("lookup")
        coef_index = []
        for row in lk.coef:
            coef_index.append([])
            for c in row:
                coef_index[-1].append(len(d))
                d.append(c), d_names.append(c.name()), d_kinds.append("lookup")
        lookups.append((lk.source, t0_index, coef_index))
    for s, kind in special_symbols():
        d.append(s), d_names.append(s.name()), d_kinds.append(kind)

    composed = compose_blocks(system)
    value = composed.value
    # the derivative of a state is an unknown, or itself a state (x, der(x) both states)
    xdot = [value.get(s.name(), s) for s in reduced.state_derivatives]

    # discrete equations: explicit, in dependency order
    d_index = {n: k for k, n in enumerate(d_names)}
    discrete_update = _sort_discrete(reduced, d_index, value)

    out_names, outputs = [], []
    known = {s.name(): s for s in x}
    known.update(value)
    for name, v in flat.variables.items():
        if name in am.aliases:
            a = am.aliases[name]
            if a.target is None:
                expr = SX(a.value)
            else:
                expr = a.sign * _value_of(a.target, known, am, table)
        else:
            expr = _value_of(name, known, am, table)
        out_names.append(name)
        outputs.append(expr)
    listed = set(out_names)
    for s in list(reduced.state_derivatives) + [u for u in reduced.unknowns
                                                if table.info[u.name()].kind == "der"]:
        if s.name() not in listed:
            listed.add(s.name())
            out_names.append(s.name())
            outputs.append(value.get(s.name(), s))

    crossings = [compose(c.zero, known) for c in flat.conditions]
    whens = []
    x_index = {n: k for k, n in enumerate(x_names)}
    for w in flat.whens:
        reinits = []
        for s, e in w.reinits:
            if s.name() not in x_index:
                from ..lang.component import ModelError
                raise ModelError(f"reinit({s.name()}, ...) in '{w.origin}': {s.name()} is not a "
                                 f"state of the model (states: {', '.join(x_names)})")
            reinits.append((x_index[s.name()], compose(e, known)))
        assigns = [(d_index[s.name()], compose(e, known)) for s, e in w.assignments]
        whens.append(dict(condition=compose(w.condition, known), reinits=reinits,
                          assigns=assigns, terminate=w.terminate, origin=w.origin))
    asserts = [(compose(a.condition, known), a.message, a.origin, a.level)
               for a in flat.asserts]
    alg_text = [system.equations[i].describe() for i in composed.residual_eq]
    return EmittedSystem(flat.name, x, x_names, xdot, composed.z, composed.residuals, alg_text,
                         p, p_names, p_values, d, d_names, d_kinds, out_names, outputs,
                         crossings, [c.strict for c in flat.conditions],
                         [f"{c.text} [{c.origin}]" for c in flat.conditions], discrete_update,
                         whens, asserts, lookups)


def _value_of(name, known, am, table):
    if name in known:
        return known[name]
    v = am.variables.get(name)
    if v is not None:
        return v.sym   # discrete variables and inputs are their own symbols
    return table.info[name].sym


def _sort_discrete(reduced, d_index, value):
    """Order the discrete equations (each explicit in one discrete variable)."""
    from ..lang.component import ModelError
    am = reduced.alias
    when_defined = {s.name() for w in am.flat.whens for s, _ in w.assignments}
    targets = [n for n in reduced.discrete if n not in when_defined]
    eqs = list(reduced.discrete_equations)
    if len(eqs) != len(targets):
        raise ModelError(f"{len(eqs)} discrete equations for {len(targets)} discrete variables "
                         f"({', '.join(targets[:8])}) that no when-clause assigns")
    if not eqs:
        return []
    syms = [am.variables[n].sym for n in targets]
    sys_ = sort_and_tear(eqs, syms, "the discrete-time equations") if eqs else None
    out = []
    for b in sys_.blocks:
        if b.tear:
            raise ModelError("discrete variables " + ", ".join(t.name() for t in b.tear) +
                             " are defined by an algebraic loop of discrete equations; "
                             "break it with pre()")
        v, i, sol = b.explicit[0]
        out.append((d_index[v.name()], compose(sol, value)))
    return out


from .sort_tear import sort_and_tear  # noqa: E402  (used by _sort_discrete)
