"""Expressions of the modelling language: CasADi SX with Modelica's built-in operators.

Equations are written with CasADi SX expressions. The symbols of a model's variables and
parameters are SX symbols whose names are the variables' full dotted names (``inertia1.phi``,
``frame_a.r_0[1]``). This module adds what SX does not have:

- ``time``: the independent variable, one SX symbol shared by every model.
- ``der(e)``: time derivative. Of a variable it is that variable's derivative symbol
  ``der(x)``; of an expression it is the chain rule, sum_i de/dx_i der(x_i) + de/dtime.
- ``pre(x)``: the value of a discrete variable before the current event (a symbol).
- ``initial()``: 1 during initialisation, 0 afterwards.
- ``noEvent(e)``, ``smooth(p, e)``: relations inside ``e`` are evaluated literally and do not
  generate events (Modelica semantics). Every other relation (``<``, ``<=``, ``>``, ``>=``) in
  an equation becomes a crossing function: the compiler freezes its truth value between events
  and the solver locates the instant it changes.
- ``homotopy(actual, simplified)``: ``lambda*actual + (1-lambda)*simplified`` with the homotopy
  parameter ``lambda`` = 1 in simulation; initialisation may continue from 0 to 1.
- ``if_else(c, a, b)``: Modelica's ``if c then a else b`` expression.

Symbols are created by a :class:`SymbolTable`, one per instantiated model; the table that is
active while a model is built and flattened is the one ``der``/``pre`` use.
"""
from __future__ import annotations

import contextlib
from dataclasses import dataclass, field

import casadi as ca

SX = ca.SX

#: The independent variable (s).
time = SX.sym("time")
#: 1 during initialisation, 0 during simulation.
_INITIAL = SX.sym("initial()")
#: Homotopy parameter: 1 in simulation, swept from 0 to 1 by a homotopy initialisation.
HOMOTOPY_LAMBDA = SX.sym("homotopy_lambda")



@dataclass
class SymbolInfo:
    """What a symbol stands for.

    kind: 'variable', 'parameter', 'der' (a time derivative), 'pre' (value before an event),
    'condition' (a frozen relation), 'lookup' (a piecewise-polynomial coefficient).
    base: for 'der' and 'pre', the name of the symbol it is the derivative or pre-value of.
    """

    name: str
    kind: str
    sym: SX
    base: str | None = None
    owner: object = None


@dataclass
class Relation:
    """An event-generating relation lhs < rhs (strict) or lhs <= rhs, as a frozen symbol."""

    sym: SX
    lhs: SX
    rhs: SX
    strict: bool
    literal: SX      # the relation itself, evaluated continuously (for noEvent)
    origin: str


class SymbolTable:
    """All symbols of one model instance, by full name, and its event relations."""

    def __init__(self):
        self.info: dict[str, SymbolInfo] = {}
        self.relations: dict[str, Relation] = {}
        self.origin = ""          # component whose equations are being collected

    def new(self, name: str, kind: str, owner=None, base=None) -> SX:
        if name in self.info:
            raise NameError(f"two declarations have the full name '{name}'")
        sym = SX.sym(name)
        self.info[name] = SymbolInfo(name, kind, sym, base, owner)
        return sym

    def get(self, name: str) -> SymbolInfo | None:
        return self.info.get(name)

    def derivative(self, sym: SX) -> SX:
        """The symbol der(sym), created on first use (derivatives of derivatives too)."""
        name = sym.name()
        info = self.info.get(name)
        if info is None:
            raise ValueError(f"der() of '{name}', which is not a variable of this model")
        if info.kind == "parameter":
            return SX(0)
        if info.kind not in ("variable", "der"):
            raise ValueError(f"der() of '{name}' ({info.kind}) is not defined")
        dname = f"der({name})"
        if dname not in self.info:
            self.new(dname, "der", owner=info.owner, base=name)
        return self.info[dname].sym

    def pre(self, sym: SX) -> SX:
        name = sym.name()
        info = self.info.get(name)
        if info is None or info.kind != "variable":
            raise ValueError(f"pre() of '{name}', which is not a variable of this model")
        pname = f"pre({name})"
        if pname not in self.info:
            self.new(pname, "pre", owner=info.owner, base=name)
        return self.info[pname].sym

    def relation(self, lhs, rhs, strict: bool) -> SX:
        """The condition symbol standing for lhs < rhs (strict) or lhs <= rhs."""
        lhs, rhs = SX(lhs), SX(rhs)
        if lhs.numel() != 1 or rhs.numel() != 1:
            pairs = zip(*_broadcast(lhs, rhs))
            out = [self.relation(a, b, strict) for a, b in pairs]
            shape = lhs.shape if lhs.numel() > 1 else rhs.shape
            return ca.reshape(ca.vertcat(*out), shape[0], shape[1])
        literal = _ORIG_LT(lhs, rhs) if strict else _ORIG_LE(lhs, rhs)
        if lhs.is_constant() and rhs.is_constant():
            return literal
        name = f"$cond{len(self.relations) + 1}"
        sym = self.new(name, "condition")
        self.relations[name] = Relation(sym, lhs, rhs, strict, literal, self.origin)
        return sym

    def literal(self, expr: SX) -> SX:
        """expr with its condition symbols replaced by the literal relations."""
        expr = SX(expr)
        conds = [s for s in ca.symvar(expr) if s.name() in self.relations]
        if not conds:
            return expr
        lits = [self.relations[s.name()].literal for s in conds]
        return ca.substitute(expr, ca.vertcat(*conds), ca.vertcat(*lits))


def _broadcast(a, b):
    if a.numel() == 1:
        a = SX.ones(b.shape) * a
    if b.numel() == 1:
        b = SX.ones(a.shape) * b
    return [a[k] for k in range(a.numel())], [b[k] for k in range(b.numel())]


_ORIG_LT = SX.__lt__
_ORIG_LE = SX.__le__
_ORIG_GT = SX.__gt__
_ORIG_GE = SX.__ge__
_active: list[SymbolTable] = []


def _lt(a, b):
    return _active[-1].relation(a, b, True) if _active else _ORIG_LT(a, b)


def _le(a, b):
    return _active[-1].relation(a, b, False) if _active else _ORIG_LE(a, b)


def _gt(a, b):
    return _active[-1].relation(b, a, True) if _active else _ORIG_GT(a, b)


def _ge(a, b):
    return _active[-1].relation(b, a, False) if _active else _ORIG_GE(a, b)


# While a model is built (a SymbolTable is active), SX relations become condition symbols.
SX.__lt__, SX.__le__, SX.__gt__, SX.__ge__ = _lt, _le, _gt, _ge


@contextlib.contextmanager
def active_table(table: SymbolTable):
    """Make ``table`` the one that der(), pre(), relations and noEvent() use."""
    _active.append(table)
    try:
        yield table
    finally:
        _active.pop()


def current_table() -> SymbolTable:
    if not _active:
        raise RuntimeError("der(), pre() and noEvent() can only be used in a component's "
                           "build(), equations() or initial_equations()")
    return _active[-1]


def der(expr):
    """Time derivative of a variable or an expression (chain rule)."""
    table = current_table()
    expr = SX(expr)
    if expr.is_symbolic() and expr.numel() == 1:
        if ca.is_equal(expr, time):
            return SX(1)
        return table.derivative(expr)
    out = SX.zeros(expr.shape)
    syms = [s for s in ca.symvar(expr)]
    if not syms:
        return out
    dsyms = []
    for s in syms:
        if ca.is_equal(s, time):
            dsyms.append(SX(1))
        elif ca.is_equal(s, _INITIAL) or ca.is_equal(s, HOMOTOPY_LAMBDA):
            dsyms.append(SX(0))
        else:
            info = table.get(s.name())
            if info is not None and info.kind in ("variable", "der"):
                dsyms.append(table.derivative(s))
            else:
                dsyms.append(SX(0))
    flat = ca.vec(expr)
    d = ca.jtimes(flat, ca.vertcat(*syms), ca.vertcat(*dsyms))
    return ca.reshape(d, expr.shape[0], expr.shape[1])


def pre(x):
    """Value of the discrete variable x before the current event."""
    x = SX(x)
    table = current_table()
    if x.numel() == 1:
        return table.pre(x)
    return ca.reshape(ca.vertcat(*[table.pre(x[i]) for i in range(x.numel())]),
                      x.shape[0], x.shape[1])


def initial():
    """True (1) during initialisation, false (0) afterwards."""
    return _INITIAL


def noEvent(expr):
    """Evaluate the relations in expr literally, without generating events."""
    return current_table().literal(expr)


def smooth(order, expr):
    """expr is `order` times continuously differentiable: its relations generate no events."""
    if order < 0:
        return SX(expr)
    return noEvent(expr)


def homotopy(actual, simplified):
    """Modelica's homotopy(actual, simplified): `actual` in simulation."""
    return HOMOTOPY_LAMBDA * actual + (1 - HOMOTOPY_LAMBDA) * simplified


def if_else(cond, a, b):
    """Modelica's `if cond then a else b` expression (elementwise for vectors)."""
    return ca.if_else(cond, a, b)


def logical_and(*args):
    return ca.logic_and(*args) if len(args) == 2 else _fold(ca.logic_and, args)


def logical_or(*args):
    return ca.logic_or(*args) if len(args) == 2 else _fold(ca.logic_or, args)


def logical_not(a):
    return ca.logic_not(a)


def _fold(op, args):
    acc = args[0]
    for a in args[1:]:
        acc = op(acc, a)
    return acc


def edge(b):
    """True at the event where the Boolean b becomes true."""
    return ca.logic_and(b, ca.logic_not(pre(b)))


def change(v):
    """True at an event where the discrete variable v changes."""
    return ca.ne(v, pre(v))


@dataclass
class Equation:
    """A scalar or array equation lhs = rhs, stored as its residual lhs - rhs."""

    residual: SX
    text: str = ""
    origin: str = ""
    meta: dict = field(default_factory=dict)


def equation(lhs, rhs, text: str = "") -> Equation:
    """lhs = rhs (scalars, vectors or matrices of equal shape)."""
    lhs, rhs = SX(lhs), SX(rhs)
    if lhs.shape != rhs.shape and rhs.numel() != 1 and lhs.numel() != 1:
        raise ValueError(f"equation sides have shapes {lhs.shape} and {rhs.shape}")
    return Equation(lhs - rhs, text)
