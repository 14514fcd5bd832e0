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

A check that does something the tracer cannot follow (converting a parameter to a Python
float, a numpy function without an object implementation) makes the parameters it read
constants of the FMU: they cannot be changed, so no unchecked value gets in.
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
        raise _Opaque("float()")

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
        self.rec.record(self.e, self.v)
        return self.v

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


class _Recorder:
    def __init__(self):
        self.guards = []       # (expr, outcome, where)
        self.where = ""

    def record(self, expr, outcome):
        e = SX(expr)
        if e.is_constant():
            return
        self.guards.append((e, bool(outcome), self.where))


def trace_parameter_checks(compiled, psym: dict):
    """Guards of a compiled model's parameter checks.

    psym: {parameter element name: SX symbol of p}. Returns (guard expressions, outcomes at
    the defaults as 1.0/0.0, texts, names of parameters whose checks could not be traced).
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
    # validate() of every component, traced
    for c in tree.components:
        if "validate" not in _own_methods(type(c)):
            continue
        read: list[str] = []

        def value(local, c=c, read=read):
            if local in c._structural:
                return c._structural[local]
            full = c.full_name(local)
            p = tree.parameters.get(full)
            if p is None:
                raise KeyError(f"{c.full_name()} has no parameter {local}")
            names = [e[0] for e in p.elements]
            read.extend(names)
            arr = [Traced(values[n], expr_of(n), rec) for n in names]
            if p.shape == ():
                return arr[0]
            out = np.empty(len(arr), dtype=object)
            out[:] = arr
            return out.reshape(p.shape)

        n_before = len(rec.guards)
        rec.where = f"{c.full_name() or type(c).__name__}.validate()"
        try:
            c.validate(value)
        except Exception:          # noqa: BLE001 - anything the tracer cannot follow
            del rec.guards[n_before:]
            unchecked.update(read)
    guards, expect, texts = [], [], []
    for e, outcome, where in rec.guards:
        guards.append(e)
        expect.append(1.0 if outcome else 0.0)
        if where.endswith(".validate()"):
            where = f"{where}: {str(e)[:160]}"
        texts.append(where)
    return guards, expect, texts, unchecked


def _own_methods(cls):
    """Names of methods that a class or a base below Component defines."""
    names = set()
    for k in cls.__mro__:
        if k.__name__ in ("Component", "Model", "object"):
            continue
        names.update(vars(k))
    return names
