"""Stage 3, alias elimination: remove a = b, a = -b, a = constant and a = parameter.

Connection equations make most of a flat model aliases. Each alias class gets one
representative (the variable whose attributes matter most: a fixed start value, a stronger
state_select, then the shorter name); the others are replaced by +-representative in every
equation, and kept in :attr:`AliasModel.aliases` so every original name is in the result.
``str(model)`` lists the alias classes and the remaining equations.
"""
from __future__ import annotations

from dataclasses import dataclass

import casadi as ca

from ..lang.component import ModelError
from ..lang.expressions import SX
from .errors import StructuralError
from .flatten import FlatEquation, FlatModel, FlatVariable

_SELECT_RANK = {"never": 0, "avoid": 1, "default": 2, "prefer": 3, "always": 4}


@dataclass
class Alias:
    """name = sign * target (a variable name), or name = value (target None; value a float
    or a parameter symbol)."""

    name: str
    sign: float
    target: str | None
    value: object = None

    def __str__(self):
        if self.target is None:
            return f"{self.name} = {self.value}"
        return f"{self.name} = {'-' if self.sign < 0 else ''}{self.target}"


@dataclass
class AliasModel:
    flat: FlatModel
    variables: dict[str, FlatVariable]        # remaining unknowns
    equations: list[FlatEquation]
    initial_equations: list[FlatEquation]
    aliases: dict[str, Alias]
    #: variable -> the equation that fixed its alias class to a constant
    fixed_by: dict = None

    def guessed(self) -> frozenset:
        """Names of the variables whose start value a modifier gave (the user's guesses):
        the preferred tearing variables."""
        return frozenset(n for n, v in self.variables.items() if v.start_modified)

    def __str__(self):
        lines = [f"after alias elimination: {len(self.variables)} variables, "
                 f"{len(self.equations)} equations, {len(self.aliases)} aliases removed"]
        lines += [f"  alias {a}" for a in self.aliases.values()]
        lines.append("equations:")
        lines += [f"  {i}: {e.describe()}" for i, e in enumerate(self.equations)]
        return "\n".join(lines)


def _match_alias(res: SX, is_var, is_param):
    """(a, b, sign) for res = a - sign*b, (a, None, value) for res = a - value, or None."""
    def term(e):
        if e.is_symbolic() and is_var(e.name()):
            return e.name(), 1.0
        if e.is_op(ca.OP_NEG) and e.dep(0).is_symbolic() and is_var(e.dep(0).name()):
            return e.dep(0).name(), -1.0
        return None

    def const(e):
        if e.is_constant():
            return float(ca.evalf(e))
        if e.is_symbolic() and is_param(e.name()):
            return e
        return None

    t = term(res)
    if t is not None:
        return t[0], None, 0.0, t[1]
    if res.is_op(ca.OP_SUB) or res.is_op(ca.OP_ADD):
        sgn = -1.0 if res.is_op(ca.OP_SUB) else 1.0
        l, r = res.dep(0), res.dep(1)
        tl, tr = term(l), term(r)
        if tl and tr and tl[0] != tr[0]:
            # tl + sgn*tr = 0  ->  a = -sgn*(sign_r/sign_l) b
            return tl[0], tr[0], -sgn * tr[1] * tl[1], 1.0
        if tl and not tr:
            c = const(r)
            if c is not None:
                return tl[0], None, (-sgn * c) * tl[1] if not isinstance(c, SX) else \
                    (-sgn * tl[1]) * c, 1.0
        if tr and not tl:
            c = const(l)
            if c is not None:
                # c + sgn*(s_r * b) = 0 -> b = -c/(sgn*s_r)
                return tr[0], None, (-c / (sgn * tr[1])) if not isinstance(c, SX) else \
                    (-1.0 / (sgn * tr[1])) * c, 1.0
    return None


def eliminate_aliases(flat: FlatModel) -> AliasModel:
    table = flat.table
    variables = flat.variables

    def is_var(name):
        return name in variables

    def is_param(name):
        info = table.info.get(name)
        return info is not None and info.kind == "parameter"

    # union-find with signs: parent[x] = (p, s) meaning x = s * p
    parent: dict[str, tuple[str, float]] = {}
    constant: dict[str, object] = {}   # representative -> constant value (float or SX)

    def find(x):
        s = 1.0
        path = []
        while x in parent:
            path.append((x, s))
            p, ps = parent[x]
            s *= ps
            x = p
        return x, s

    top_inputs = set(flat.inputs)
    fixed_eq: dict[str, FlatEquation] = {}   # representative -> equation that fixed it
    keep = []
    for eq in flat.equations:
        m = _match_alias(eq.residual, is_var, is_param)
        if m is None:
            keep.append(eq)
            continue
        a, b, value, _ = m
        va = variables[a]
        if b is not None and variables[b].variability != va.variability:
            keep.append(eq)
            continue
        if b is None:
            ra, sa = find(a)
            val = value / sa if not isinstance(value, SX) else value * (1.0 / sa)
            if ra in constant:
                old = constant[ra]
                first = fixed_eq[ra]
                if not isinstance(old, SX) and not isinstance(val, SX) and abs(old - val) > \
                        1e-12 * max(1.0, abs(old)):
                    raise StructuralError(
                        f"the model is over-determined: {eq.describe()} sets {a} to {value:g}, "
                        f"but {first.describe()} already makes it {old * sa:g}", [eq, first])
                keep.append(eq)   # redundant: let the structural check report it
                continue
            constant[ra] = val
            fixed_eq[ra] = eq
            continue
        ra, sa = find(a)
        rb, sb = find(b)
        if ra == rb:
            keep.append(eq)   # a loop of aliases: keep it, the structure stage judges it
            continue
        # a = value*b -> sa*ra = value*sb*rb -> ra = (value*sb/sa) rb
        parent[ra] = (rb, value * sb / sa)
        if ra in constant:
            if rb not in constant:
                fixed_eq[rb] = fixed_eq[ra]
            c = constant.pop(ra)
            f = value * sb / sa
            cb = c * (1.0 / f) if isinstance(c, SX) else c / f
            if rb in constant:
                keep.append(eq)
                constant[ra] = c
                del parent[ra]
                continue
            constant[rb] = cb

    # choose representatives: rebuild classes and pick the best member
    classes: dict[str, list[tuple[str, float]]] = {}
    names = set(parent) | {p for p, _ in parent.values()} | set(constant)
    for x in sorted(names):
        r, s = find(x)
        classes.setdefault(r, []).append((x, s))
    for r in classes:
        if (r, 1.0) not in classes[r]:
            classes[r].append((r, 1.0))

    aliases: dict[str, Alias] = {}
    new_vars = dict(variables)
    subst_from, subst_to = [], []
    for r, members in classes.items():
        members = sorted(set(members), key=lambda m: m[0])
        if r in constant:
            c = constant[r]
            for x, s in members:
                val = c * s if isinstance(c, SX) else s * c
                aliases[x] = Alias(x, 1.0, None, val)
                subst_from.append(variables[x].sym)
                subst_to.append(SX(val))
                new_vars.pop(x, None)
            continue
        best = min(members, key=lambda m: _rank(variables[m[0]], m[0], top_inputs))
        rep, srep = best
        merged = _merge_attributes([(variables[x], s / srep) for x, s in members], rep)
        new_vars[rep] = merged
        for x, s in members:
            if x == rep:
                continue
            sign = s / srep
            aliases[x] = Alias(x, sign, rep)
            subst_from.append(variables[x].sym)
            subst_to.append(sign * variables[rep].sym)
            new_vars.pop(x, None)

    # derivatives (of any order) and pre-values of aliases follow their representatives
    for info in list(table.info.values()):
        if info.kind not in ("der", "pre"):
            continue
        base, order = info.base, 1
        while info.kind == "der" and table.info[base].kind == "der":
            base, order = table.info[base].base, order + 1
        if base not in aliases:
            continue
        a = aliases[base]
        if a.target is None:
            val = SX(0) if info.kind == "der" else SX(a.value)
        elif info.kind == "pre":
            val = a.sign * table.pre(table.info[a.target].sym)
        else:
            val = table.info[a.target].sym
            for _ in range(order):
                val = table.derivative(val)
            val = a.sign * val
        subst_from.append(info.sym)
        subst_to.append(val)

    def subst(exprs):
        if not subst_from or not exprs:
            return exprs
        return ca.substitute(exprs, subst_from, subst_to)

    fixed_by = {}
    for r, members in classes.items():
        if r in constant and r in fixed_eq:
            for x, _ in members:
                fixed_by[x] = fixed_eq[r]
    kept_res = subst([e.residual for e in keep])
    init_res = subst([e.residual for e in flat.initial_equations])
    equations = []
    for e, r in zip(keep, kept_res):
        r = ca.simplify(r) if r.is_constant() else r
        if r.is_zero():
            continue
        if r.is_constant():
            culprits = [fixed_by[v.name()] for v in ca.symvar(e.residual)
                        if v.name() in fixed_by]
            raise StructuralError(
                f"the model is over-determined: the equation {e.describe()} reduces to "
                f"{float(ca.evalf(r)):g} = 0 once connections and aliases are resolved; it "
                f"contradicts:\n" + "\n".join(f"  - {c.describe()}" for c in culprits),
                [e] + culprits)
        gone = tuple(v.name() for v in ca.symvar(e.residual) if v.name() in fixed_by)
        equations.append(FlatEquation(r, e.origin, e.text, e.kind, gone))
    initial_equations = [FlatEquation(r, e.origin, e.text, e.kind)
                         for e, r in zip(flat.initial_equations, init_res) if not r.is_zero()]
    # conditions, when-clauses and asserts refer to the representatives too
    for c in flat.conditions:
        c.zero = subst([c.zero])[0]
    for w in flat.whens:
        w.condition = subst([w.condition])[0]
        w.reinits = [(_resolve_target(s, aliases, table), subst([v])[0]) for s, v in w.reinits]
        w.assignments = [(s, subst([v])[0]) for s, v in w.assignments]
    for a in flat.asserts:
        a.condition = subst([a.condition])[0]
    return AliasModel(flat, new_vars, equations, initial_equations, aliases, fixed_by)


def _resolve_target(sym, aliases, table):
    a = aliases.get(sym.name())
    if a is None:
        return sym
    if a.target is None or a.sign != 1.0:
        raise ModelError(f"reinit({sym.name()}, ...): {sym.name()} is an alias of "
                         f"{a} and cannot be reinitialised on its own")
    return table.info[a.target].sym


def _rank(v: FlatVariable, name: str, top_inputs=()):
    started = v.start is not None or v.start_expr is not None
    return (0 if name in top_inputs else 1,
            -_SELECT_RANK.get(v.state_select, 2),
            0 if v.fixed and started else 1,
            0 if started else 1,
            name.count("."), len(name), name)


def _merge_attributes(members, rep_name) -> FlatVariable:
    """The representative keeps the strongest attributes of its class (signs applied): a
    fixed start value first, then a start value given by a modifier, then any start value
    (in the order of _rank)."""
    rep = next(v for v, _ in members if v.name == rep_name)
    out = FlatVariable(**rep.__dict__)
    def has_start(var):
        return var.start is not None or var.start_expr is not None

    for v, sign in sorted(members, key=lambda m: _rank(m[0], m[0].name)):
        if has_start(v) and (not has_start(out) or
                             (v.start_modified and not out.start_modified and not out.fixed)):
            # a start value given by a modifier beats one from a declaration
            out.start = None if v.start is None else sign * v.start
            out.start_expr = None if v.start_expr is None else sign * v.start_expr
            out.start_modified = v.start_modified
        if v.fixed and has_start(v) and not out.fixed:
            out.start = None if v.start is None else sign * v.start
            out.start_expr = None if v.start_expr is None else sign * v.start_expr
            out.fixed = True
        if _SELECT_RANK.get(v.state_select, 2) > _SELECT_RANK.get(out.state_select, 2):
            out.state_select = v.state_select
        if out.nominal is None and v.nominal is not None:
            out.nominal = abs(v.nominal)
        if not out.unit and v.unit:
            out.unit = v.unit
    return out
