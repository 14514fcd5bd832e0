"""Stage 1, instantiate: the user's Model becomes an instance tree with numeric parameters.

Input: a Model subclass or instance (and parameter overrides by full name).
Output: :class:`InstanceTree`: the root component (every sub-component built, every variable
and parameter a named SX symbol), the numeric value of every Real parameter, and the results
of each component's parameter checks. ``str(tree)`` lists components, parameters, variables.
"""
from __future__ import annotations

import difflib
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from ..lang.component import Component, Model, ModelError, ParameterError, ParamInstance
from ..lang.expressions import SymbolTable


@dataclass
class InstanceTree:
    root: Model
    table: SymbolTable
    components: list[Component]
    parameters: dict[str, ParamInstance]          # by full (array) name
    values: dict[str, float]                      # every scalar parameter element
    bindings: dict[str, ca.SX] = field(default_factory=dict)  # element -> expression
    free_parameters: list[str] = field(default_factory=list)  # fixed=False elements

    def __str__(self):
        lines = [f"model {type(self.root).__name__}: {len(self.components)} components, "
                 f"{len(self.values)} parameter elements"]
        for c in self.components:
            if c is self.root:
                continue
            depth = c._full.count(".")
            lines.append("  " * (depth + 1) + f"{c._local}: {type(c).__name__}")
            for p in c._parameters:
                for name, _, _ in p.elements:
                    unit = f" [{p.decl.unit}]" if p.decl.unit else ""
                    lines.append("  " * (depth + 2) + f"parameter {name.rsplit('.', 1)[-1]}"
                                 f" = {self.values[name]:.6g}{unit}")
            for k, v in c._structural.items():
                lines.append("  " * (depth + 2) + f"structural {k} = {v!r}")
            for v in c._variables:
                unit = f" [{v.attrs['unit']}]" if v.attrs.get("unit") else ""
                shape = "" if v.shape == () else str(list(v.shape))
                lines.append("  " * (depth + 2) + f"variable {v.name.rsplit('.', 1)[-1]}{shape}"
                             f"{unit}")
        return "\n".join(lines)


def instantiate(model, overrides: dict | None = None) -> InstanceTree:
    """Build the instance tree of `model` and evaluate its parameters.

    overrides: {full parameter name: value}; a whole array (``body.r_CM``) or one element
    (``body.r_CM[1]``). Unknown names raise ModelError with the closest names.
    """
    if isinstance(model, type):
        if not issubclass(model, Model):
            raise ModelError(f"{model.__name__} is not a Model subclass")
        model = model()
    model.instantiate(overrides)
    table = model._table
    overrides = {k: v for k, v in (overrides or {}).items()
                 if k not in table.consumed_overrides}
    components = list(model.walk())
    params = {p.name: p for c in components for p in c._parameters}
    values, bindings = {}, {}
    free = []
    for p in params.values():
        if not p.decl.fixed:
            free += [e[0] for e in p.elements]
        if isinstance(p.value, ca.SX):
            for name, _, idx in p.elements:
                if p.value.numel() == 1:
                    bindings[name] = p.value
                elif len(idx) == 2:
                    bindings[name] = p.value[idx[0], idx[1]]   # (SX indexes column-major)
                else:
                    bindings[name] = p.value[idx[0]]
        else:
            arr = np.broadcast_to(np.asarray(p.value, dtype=float), p.shape) if p.shape else \
                np.asarray(p.value, dtype=float)
            flat = np.asarray(arr, dtype=float).ravel()
            if flat.size != len(p.elements):
                raise ModelError(f"parameter {p.name}: value has {flat.size} elements, "
                                 f"expected {len(p.elements)}")
            for (name, _, _), v in zip(p.elements, flat):
                values[name] = float(v)
    _apply_overrides(params, values, bindings, overrides)
    _evaluate_bindings(values, bindings, table)
    tree = InstanceTree(model, table, components, params, values, bindings, free)
    check_parameters(tree, values)
    return tree


def _apply_overrides(params, values, bindings, overrides):
    elements = set(values) | set(bindings)
    for name, val in overrides.items():
        if name in params:
            p = params[name]
            flat = np.broadcast_to(np.asarray(val, dtype=float), (len(p.elements),)).ravel() \
                if np.ndim(val) == 0 else np.asarray(val, dtype=float).ravel()
            if flat.size != len(p.elements):
                raise ModelError(f"--param {name}: {flat.size} values given, the parameter has "
                                 f"{len(p.elements)} elements")
            for (ename, _, _), v in zip(p.elements, flat):
                values[ename] = float(v)
                bindings.pop(ename, None)
        elif name in elements:
            values[name] = float(val)
            bindings.pop(name, None)
        else:
            hint = difflib.get_close_matches(name, sorted(set(params) | elements), n=4)
            raise ModelError(f"unknown parameter '{name}'" +
                             (f"; did you mean {', '.join(hint)}?" if hint else
                              "; `acausal check MODEL.py --dump instantiate` lists them"))


def _evaluate_bindings(values, bindings, table):
    """Evaluate parameters bound to expressions of other parameters (in dependency order)."""
    pending = dict(bindings)
    while pending:
        progress = False
        for name, expr in list(pending.items()):
            deps = [s.name() for s in ca.symvar(expr)]
            if all(d in values for d in deps):
                if deps:
                    f = ca.Function("f", [ca.vertcat(*[table.info[d].sym for d in deps])], [expr])
                    values[name] = float(f([values[d] for d in deps]))
                else:
                    values[name] = float(ca.evalf(expr))
                del pending[name]
                progress = True
        if not progress:
            unknown = {d for e in pending.values() for d in (s.name() for s in ca.symvar(e))
                       if d not in values and d not in pending}
            raise ModelError("parameters " + ", ".join(sorted(pending)) + " depend on " +
                             (", ".join(sorted(unknown)) if unknown else "each other (a cycle)")
                             + " and cannot be evaluated")


def check_parameters(tree: InstanceTree, values: dict[str, float]):
    """Run min/max/nonzero checks and every component's validate() with these values."""
    for p in tree.parameters.values():
        arr = np.array([values[e[0]] for e in p.elements])
        owner, local = p.owner, p.name.rsplit(".", 1)[-1]
        if p.decl.min is not None and np.any(arr < p.decl.min):
            raise ParameterError(owner, local, f"must be >= {p.decl.min:g}", arr)
        if p.decl.max is not None and np.any(arr > p.decl.max):
            raise ParameterError(owner, local, f"must be <= {p.decl.max:g}", arr)
        if p.decl.nonzero and np.any(arr == 0):
            raise ParameterError(owner, local, "must not be zero", arr)
    for c in tree.components:
        def value(local, c=c):
            full = c.full_name(local)
            if local in c._structural:
                return c._structural[local]
            p = tree.parameters.get(full)
            if p is None:
                raise KeyError(f"{c.full_name()} has no parameter {local}")
            arr = np.array([values[e[0]] for e in p.elements])
            return float(arr[0]) if p.shape == () else arr.reshape(p.shape)
        c.validate(value)
