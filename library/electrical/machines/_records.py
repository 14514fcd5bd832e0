"""Parameter records as MSL's machines use them (``frictionParameters=dcpmData.frictionParameters``).

A parameter record is a :class:`ParameterRecord` (an acausal Record holding only parameters).
A component that has a record parameter builds it in ``build()`` with :func:`record`, which
accepts as the user's modifier either

- a dict of the record's parameter values (``{"PRef": 100}``), merged with the defaults the
  component gives (MSL's ``frictionParameters(wRef=wNominal)``), or
- another instantiated record of the same class (``dcpmData.frictionParameters``): every
  non-final parameter is bound to that record's parameter, as a Modelica record binding.

Final parameters (MSL ``final parameter``) are derived in the record's ``build()`` with
:func:`final`; a modifier of one of them is an error.
"""
from __future__ import annotations

from acausal import ModelError, Parameter, Record


class ParameterRecord(Record):
    """A record of parameters (Modelica ``record`` used with ``parameter`` prefix)."""

    #: names of the derived (final) parameters, set by final()
    _final_names: tuple = ()

    def own_parameters(self) -> dict:
        """{local name: symbol or structural value} of the non-final parameters."""
        out = {}
        for p in self._parameters:
            local = p.name.rsplit(".", 1)[-1]
            if local not in self._final_names:
                out[local] = p.sx
        for k, v in self._structural.items():
            if k not in self._final_names:
                out[k] = v
        return out


def final(record, name: str, value, **kw):
    """Declare the final (derived) parameter `name` = `value` of `record` (no modifier)."""
    if name in record._modifiers:
        raise ModelError(f"parameter {record.full_name(name)} is final (derived from the other "
                         f"parameters of {type(record).__name__}) and cannot be modified")
    object.__setattr__(record, "_final_names",
                       tuple(getattr(record, "_final_names", ())) + (name,))
    setattr(record, name, Parameter(value, **kw))
    return getattr(record, name)


def record(component, name: str, cls, final_values: dict | None = None, **defaults):
    """Build the record parameter `name` of `component` as an instance of `cls`.

    defaults: the component's modifier defaults (overridden by the user's modifier);
    final_values: values the component fixes (MSL ``final m=1``), which the user may not
    change.
    """
    mod = component._modifiers.pop(name, None)
    values = dict(defaults)
    if isinstance(mod, ParameterRecord):
        if not isinstance(mod, cls):
            raise ModelError(f"{type(component).__name__} '{component.full_name()}': "
                             f"{name} must be a {cls.__name__}, got a {type(mod).__name__}")
        given = mod.own_parameters()
        for k in (final_values or {}):
            given.pop(k, None)
        values.update(given)
    elif isinstance(mod, dict):
        for k in (final_values or {}):
            if k in mod:
                raise ModelError(f"parameter {component.full_name(name)}.{k} is final in "
                                 f"{type(component).__name__} and cannot be modified")
        values.update(mod)
    elif mod is not None:
        raise ModelError(f"{type(component).__name__} '{component.full_name()}': the modifier of "
                         f"{name} must be a dict of {cls.__name__} parameters or a "
                         f"{cls.__name__} record, got {mod!r}")
    values.update(final_values or {})
    setattr(component, name, cls(**values))
    return getattr(component, name)


def build_time_value(expr) -> float:
    """The number a parameter expression has while the model is built.

    Used for MSL's if-equations whose condition is a parameter expression (``if
    brushParameters.V <= 0 then v = 0; else ...``): Modelica evaluates such conditions when
    the model is translated, and so does acausal; the component's validate() checks that the
    parameter values of a simulation still select the same branch (see
    :func:`check_build_time_choice`). Real overrides given to the compiler are taken into
    account.
    """
    import casadi as ca
    import numpy as np

    from acausal.lang.expressions import current_table

    table = current_table()
    overrides = getattr(table, "overrides", {}) or {}

    def value_of(name, depth=0):
        if depth > 200:
            raise ModelError(f"parameter {name}: cyclic binding")
        if name in overrides:
            return float(overrides[name])
        info = table.get(name)
        if info is None or info.kind != "parameter":
            raise ModelError(f"{name} is not a parameter: a structural choice can only depend "
                             f"on parameters")
        for p in info.owner._parameters:
            for k, (ename, _, _) in enumerate(p.elements):
                if ename != name:
                    continue
                if p.name in overrides:
                    return float(np.ravel(overrides[p.name])[k] if np.ndim(overrides[p.name])
                                 else overrides[p.name])
                v = p.value
                if isinstance(v, ca.SX):
                    return evaluate(v[k] if v.numel() > 1 else v, depth + 1)
                return float(np.asarray(v, dtype=float).ravel()[k])
        raise ModelError(f"parameter {name} has no value yet")

    def evaluate(e, depth=0):
        e = ca.SX(e)
        syms = ca.symvar(e)
        if not syms:
            return float(ca.evalf(e))
        f = ca.Function("f", syms, [e])
        return float(f(*[value_of(s.name(), depth) for s in syms]))

    return evaluate(expr)


def check_build_time_choice(component, value, parameter: str, chosen: bool, condition: str):
    """Raise ParameterError when `parameter` (local name as seen from `component`) no longer
    satisfies `condition` ('<= 0') the way it did when the model was built (`chosen`)."""
    from acausal import ParameterError

    v = value(parameter)
    now = v <= 0
    if now != chosen:
        raise ParameterError(
            component, parameter,
            f"selects the {'loss-free' if now else 'lossy'} equations, but the model was "
            f"compiled with {parameter} {condition if chosen else '> 0'} (Modelica evaluates "
            f"this if-equation when the model is translated); give the value when compiling "
            f"(as a modifier or a compile-time override)", v)
