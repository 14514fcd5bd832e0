"""Parameter checks of a model as expressions, so that the FMU can reject invalid values.

A compiled model checks its parameters in Python (``acausal.compiler.instantiate.
check_parameters``: the declared min/max/nonzero of every parameter and each component's
``validate(value)``). An FMU changes parameters without Python, so the checks are traced
once at export: ``validate`` runs with *traced numbers*, objects that carry the default value
and the CasADi expression of the parameter. Every comparison a check makes, and whose truth
value decides its path (``if value("T") <= 0: raise ...``), is recorded with its outcome at
the defaults. The FMU evaluates the recorded comparisons for the values it is given; if one
of them has another outcome, the check would take another path (typically the one that
raises), and the FMU rejects the values with an error naming the check.

A check that fails on traced numbers (a numpy function without an object implementation,
``np.linalg.eigvalsh``) runs again on plain numbers; if it fails there too, the parameters it
read become constants of the FMU (no unchecked value gets in). A check that converts a parameter to a Python float (``np.asarray(value("r"),
dtype=float)``) goes on with the default value. In both cases what the check then tests is
not part of the FMU, and the export reports those parameters in its warnings.
"""
from __future__ import annotations

import casadi as ca
import numpy as np

SX = ca.SX


class _Opaque(Exception):
    pass


class Traced:
    """A number with the expression it came from; arithmetic keeps both."""

    __array_priority__ = 1000

    def __init__(self, value, expr, recorder):
        self.v = float(value)
        self.e = SX(expr)
        self.rec = recorder

    def _wrap(self, other):
        if isinstance(other, Traced):
            return other
        if isinstance(other, (bool, np.bool_)):
            return Traced(float(other), SX(float(other)), self.rec)
        if isinstance(other, (int, float, np.integer, np.floating)):
            return Traced(float(other), SX(float(other)), self.rec)
        return NotImplemented

    def _bin(self, other, f, fe, reverse=False):
        o = self._wrap(other)
        if o is NotImplemented:
            return NotImplemented
        a, b = (o, self) if reverse else (self, o)
        try:
            v = f(a.v, b.v)
        except ZeroDivisionError:
            v = float("inf")
        return Traced(v, fe(a.e, b.e), self.rec)

    def __add__(self, o): return self._bin(o, lambda a, b: a + b, lambda a, b: a + b)
    def __radd__(self, o): return self._bin(o, lambda a, b: a + b, lambda a, b: a + b, True)
    def __sub__(self, o): return self._bin(o, lambda a, b: a - b, lambda a, b: a - b)
    def __rsub__(self, o): return self._bin(o, lambda a, b: a - b, lambda a, b: a - b, True)
    def __mul__(self, o): return self._bin(o, lambda a, b: a * b, lambda a, b: a * b)
    def __rmul__(self, o): return self._bin(o, lambda a, b: a * b, lambda a, b: a * b, True)
    def __truediv__(self, o): return self._bin(o, lambda a, b: a / b, lambda a, b: a / b)
    def __rtruediv__(self, o): return self._bin(o, lambda a, b: a / b, lambda a, b: a / b, True)
    def __pow__(self, o): return self._bin(o, lambda a, b: a ** b, lambda a, b: a ** b)
    def __rpow__(self, o): return self._bin(o, lambda a, b: a ** b, lambda a, b: a ** b, True)
    def __neg__(self): return Traced(-self.v, -self.e, self.rec)
    def __pos__(self): return self
    def __abs__(self): return Traced(abs(self.v), ca.fabs(self.e), self.rec)

    def sqrt(self): return Traced(np.sqrt(self.v), ca.sqrt(self.e), self.rec)
    def exp(self): return Traced(np.exp(self.v), ca.exp(self.e), self.rec)
    def log(self): return Traced(np.log(self.v), ca.log(self.e), self.rec)
    def sin(self): return Traced(np.sin(self.v), ca.sin(self.e), self.rec)
    def cos(self): return Traced(np.cos(self.v), ca.cos(self.e), self.rec)
    def absolute(self): return abs(self)
    def fabs(self): return abs(self)

    def _cmp(self, other, f, fe, text):
        o = self._wrap(other)
        if o is NotImplemented:
            return NotImplemented
        return TracedBool(f(self.v, o.v), fe(self.e, o.e), self.rec, text)

    def __lt__(self, o): return self._cmp(o, lambda a, b: a < b, ca.lt, "<")
    def __le__(self, o): return self._cmp(o, lambda a, b: a <= b, ca.le, "<=")
    def __gt__(self, o): return self._cmp(o, lambda a, b: a > b, ca.gt, ">")
    def __ge__(self, o): return self._cmp(o, lambda a, b: a >= b, ca.ge, ">=")
    def __eq__(self, o): return self._cmp(o, lambda a, b: a == b, ca.eq, "==")
    def __ne__(self, o): return self._cmp(o, lambda a, b: a != b, ca.ne, "!=")
    __hash__ = None

    def __bool__(self):
        return bool(TracedBool(self.v != 0, ca.ne(self.e, 0), self.rec, "!= 0"))

    def __float__(self):
        # the check continues with plain numbers: what it does with them is not recorded
        self.rec.opaque(self)
        return self.v

    def __int__(self):
        raise _Opaque("int()")

    def __index__(self):
        raise _Opaque("index")

    def __format__(self, spec):
        return format(self.v, spec)

    def __repr__(self):
        return repr(self.v)


class TracedBool:
    """The outcome of a comparison of traced numbers; asking for its truth records it."""

    def __init__(self, value, expr, recorder, op):
        self.v = bool(value)
        self.e = SX(expr)
        self.rec = recorder
        self.op = op

    def __bool__(self):
        return self.rec.record(self.e, self.v)

    def __invert__(self):
        return TracedBool(not self.v, ca.logic_not(self.e), self.rec, "not")

    def __and__(self, o):
        if isinstance(o, TracedBool):
            return TracedBool(self.v and o.v, ca.logic_and(self.e, o.e), self.rec, "and")
        return TracedBool(self.v and bool(o), self.e if bool(o) else SX(0), self.rec, "and")

    def __or__(self, o):
        if isinstance(o, TracedBool):
            return TracedBool(self.v or o.v, ca.logic_or(self.e, o.e), self.rec, "or")
        return TracedBool(self.v or bool(o), SX(1) if bool(o) else self.e, self.rec, "or")

    __rand__ = __and__
    __ror__ = __or__

    def _other(self, o):
        if isinstance(o, TracedBool):
            return o.v, o.e
        if isinstance(o, (bool, np.bool_, int, float, np.integer, np.floating)):
            return bool(o), SX(float(bool(o)))
        return None

    def __eq__(self, o):
        other = self._other(o)
        if other is None:
            return NotImplemented
        return TracedBool(self.v == other[0], ca.eq(self.e, other[1]), self.rec, "==")

    def __ne__(self, o):
        other = self._other(o)
        if other is None:
            return NotImplemented
        return TracedBool(self.v != other[0], ca.ne(self.e, other[1]), self.rec, "!=")

    __hash__ = None

    def __float__(self):
        return float(self.rec.record(self.e, self.v))

    def __int__(self):
        return int(self.rec.record(self.e, self.v))

    __index__ = __int__


class _Recorder:
    """Collects the comparisons whose truth value a check asks for. With ``forced`` the
    first len(forced) of them take the given outcomes instead of their values at the
    defaults (to explore the other branches of a check)."""

    def __init__(self, forced=()):
        self.guards = []       # (expr, outcome, where)
        self.where = ""
        self.numeric: set[str] = set()    # parameters a check converted to plain numbers
        self.forced = list(forced)

    def opaque(self, traced):
        self.numeric.update(s.name() for s in ca.symvar(traced.e))

    def record(self, expr, outcome):
        e = SX(expr)
        if e.is_constant():
            return bool(outcome)
        k = len(self.guards)
        if k < len(self.forced):
            outcome = self.forced[k]
        self.guards.append((e, bool(outcome), self.where))
        return bool(outcome)


def trace_parameter_checks(compiled, psym: dict):
    """Guards of a compiled model's parameter checks.

    psym: {parameter element name: SX symbol of p}. Returns (guard expressions, outcomes at
    the defaults as 1.0/0.0, texts, names of parameters whose checks could not be traced,
    names of parameters that a check converted to plain numbers: what it checked with those
    numbers holds for the exported values only).
    """
    tree = compiled.tree
    values = tree.values
    rec = _Recorder()
    unchecked: set[str] = set()

    def expr_of(name):
        s = psym.get(name)
        return s if s is not None else SX(float(values[name]))

    # declared min / max / nonzero
    for p in tree.parameters.values():
        d = p.decl
        for ename, _, _ in p.elements:
            if ename not in psym:
                continue
            e = psym[ename]
            v = values[ename]
            rec.where = f"{ename}"
            if d.min is not None:
                rec.where = f"{ename} >= {d.min:g}"
                rec.record(ca.ge(e, d.min), v >= d.min)
            if d.max is not None:
                rec.where = f"{ename} <= {d.max:g}"
                rec.record(ca.le(e, d.max), v <= d.max)
            if d.nonzero:
                rec.where = f"{ename} != 0"
                rec.record(ca.ne(e, 0), v != 0)
    # validate() of every component: the paths through it that end without an error
    numeric: set[str] = set()
    checks = []          # (validity expression, [(expression of a raising path, message)])
    for c in tree.components:
        if "validate" not in _own_methods(type(c)):
            continue
        where = f"{c.full_name() or type(c).__name__}.validate()"
        explored = _explore(c, tree, values, expr_of, where)
        if explored is None:
            read: list[str] = []
            try:                   # on plain numbers: settable, this check not compiled
                c.validate(lambda local, c=c: _plain_value(tree, c, local, read))
                numeric.update(n for n in read if n in psym)
            except Exception:      # noqa: BLE001
                unchecked.update(read)
            continue
        valid, raising, names = explored
        numeric.update(names)
        if valid is not None:
            checks.append((where, valid, raising))
    guards, expect, texts = [], [], []
    for e, outcome, where in rec.guards:
        guards.append(e)
        expect.append(1.0 if outcome else 0.0)
        texts.append(where)
    for where, valid, raising in checks:
        j = len(guards)
        guards.append(valid)
        expect.append(1.0)
        texts.append(where)
        for e, message in raising:
            guards.append(e)
            expect.append(-1.0 - j)          # explains check j when it fails
            texts.append(f"{where}: {message}")
    return guards, expect, texts, unchecked, (rec.numeric | numeric) - unchecked


MAX_PATHS = 64


def _explore(c, tree, values, expr_of, where):
    """All paths through c.validate(): branch outcomes of the traced comparisons, forced one
    by one to the other side. Returns (expression true where some path ends without an
    error, [(expression of a path that raises, its message)], parameters converted to
    numbers on the valid paths), (None, ...) when every path is valid, or None when the
    default path cannot be traced."""
    from acausal.lang.component import ModelError
    valid_paths, raising, numeric = [], [], set()
    stack = [[]]
    runs = 0
    while stack:
        forced = stack.pop()
        runs += 1
        if runs > MAX_PATHS:
            return None
        rec = _Recorder(forced)
        rec.where = where

        def value(local, c=c, rec=rec):
            if local in c._structural:
                return c._structural[local]
            p = tree.parameters.get(c.full_name(local))
            if p is None:
                raise KeyError(f"{c.full_name()} has no parameter {local}")
            arr = [Traced(values[e[0]], expr_of(e[0]), rec) for e in p.elements]
            if p.shape == ():
                return arr[0]
            out = np.empty(len(arr), dtype=object)
            out[:] = arr
            return out.reshape(p.shape)

        try:
            c.validate(value)
            outcome, message = True, ""
        except ModelError as e:
            outcome = False
            message = getattr(e, "problem", None) or str(e)
            if getattr(e, "parameter", None):
                message = f"{e.parameter} {message}"
        except Exception as e:  # noqa: BLE001
            if not forced:
                return None        # the default path itself cannot be traced
            outcome, message = False, f"{type(e).__name__} in the check"
        path = rec.guards
        if outcome:
            valid_paths.append(path)
            numeric |= rec.numeric
        else:
            raising.append((path, message))
        for i in range(len(forced), len(path)):
            stack.append([o for _, o, _ in path[:i]] + [not path[i][1]])
    if not raising:
        return (None, [], numeric)

    def conj(path):
        e = SX(1)
        for g, o, _ in path:
            e = ca.logic_and(e, g if o else ca.logic_not(g))
        return e

    valid = SX(0)
    for path in valid_paths:
        valid = ca.logic_or(valid, conj(path))
    return (valid, [(conj(p), m) for p, m in raising], numeric)


def _plain_value(tree, c, local, read):
    if local in c._structural:
        return c._structural[local]
    p = tree.parameters[c.full_name(local)]
    read.extend(e[0] for e in p.elements)
    arr = np.array([tree.values[e[0]] for e in p.elements])
    return float(arr[0]) if p.shape == () else arr.reshape(p.shape)


def _own_methods(cls):
    """Names of methods that a class or a base below Component defines."""
    names = set()
    for k in cls.__mro__:
        if k.__name__ in ("Component", "Model", "object"):
            continue
        names.update(vars(k))
    return names
