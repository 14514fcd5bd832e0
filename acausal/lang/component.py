"""Components, connectors, records and models: the object tree a user builds.

A component class declares parameters and variables at class level (or in ``build()``),
creates sub-components and connects them in ``build()``, and states its own equations in
``equations()`` (and ``initial_equations()``). A component is instantiated when it is
assigned to an attribute of its parent (``self.r1 = Resistor(R=10)``): only then is its full
dotted name known, its symbols are created with that name and its ``build()`` runs.

After instantiation an attribute holding a Real parameter or a variable is a CasADi SX symbol
(a column vector or matrix for arrays), a structural parameter is its Python value, and a
sub-component or connector is its object.
"""
from __future__ import annotations

import difflib
import numbers
from dataclasses import dataclass

import casadi as ca
import numpy as np

from .declarations import Declaration, Parameter, Variable, VARIABLE_ATTRIBUTES, \
    element_suffixes
from .expressions import SX, SymbolTable, active_table, current_table


class ModelError(Exception):
    """An error in a model the user wrote: names the component and says what to change."""


class ParameterError(ModelError):
    """A parameter value a component cannot accept."""

    def __init__(self, component: "Component", name: str, problem: str, value=None):
        full = component.full_name(name)
        shown = "" if value is None else f" = {_fmt_value(value)}"
        super().__init__(
            f"parameter {full}{shown} of {type(component).__name__} '{component.full_name()}' "
            f"is invalid: {problem}. {_change_hint(component, name, full)}")
        self.component, self.parameter, self.problem = component, full, problem


def _change_hint(component, name: str, full: str) -> str:
    """Where to change a parameter: in the model or with --param (a structural parameter of
    a sub-component too: the CLI gives it to compile_model by its full name); for a
    structural one of a sub-component, also the model's own structural parameter that holds
    the same value, if any, since the model may pass that one down."""
    hint = f"Change it in the model or with --param {full}=VALUE."
    structural = getattr(component, "_structural", None) or {}
    if name not in structural or getattr(component, "_parent", None) is None:
        return hint
    root = component
    while root._parent is not None:
        root = root._parent
    own = structural[name]
    given = [k for k, v in (getattr(root, "_structural", None) or {}).items()
             if type(v) is type(own) and v == own]
    if given:
        return (f"{hint} If the model {type(root).__name__} passes its parameter {given[0]} "
                f"here, change that one instead (--param {given[0]}=VALUE).")
    return hint


_STRUCTURAL_KINDS = {bool: "true or false", int: "an integer", str: "a string"}


def coerce_structural(default, value):
    """``value`` for a structural parameter declared with ``default``, in the type of the
    default: a bool from True/False, 0/1 or the strings true/false/yes/no/1/0, an int from any
    integer or an integral float, a str as it is; ValueError naming the kind wanted
    otherwise. No check where the default is None or of another type (a table, a float)."""
    want = next((k for k in _STRUCTURAL_KINDS if type(default) is k), None)
    if want is bool:
        if isinstance(value, (bool, np.bool_)):
            return bool(value)
        if isinstance(value, numbers.Integral) and value in (0, 1):
            return bool(value)
        if isinstance(value, str) and value.lower() in ("true", "false", "yes", "no", "1", "0"):
            return value.lower() in ("true", "yes", "1")
    elif want is int:
        if isinstance(value, numbers.Integral) and not isinstance(value, (bool, np.bool_)):
            return int(value)
        if isinstance(value, float) and value.is_integer():
            return int(value)
    elif want is None or isinstance(value, want):
        return value
    raise ValueError(_STRUCTURAL_KINDS[want])


def _fmt_value(v):
    if isinstance(v, (str, bool)):
        return repr(v)
    a = np.asarray(v, dtype=float)
    if a.size == 1:
        return f"{float(a.ravel()[0]):g}"
    return f"{float(a):g}" if a.ndim == 0 else "[" + ", ".join(f"{x:g}" for x in a.ravel()) + "]"


@dataclass
class VarInstance:
    """A declared variable of one component instance (scalarised into elements)."""

    name: str                 # full dotted name without index suffix
    owner: "Component"
    decl: Variable
    attrs: dict
    shape: tuple
    elements: list            # [(full element name, SX symbol, index tuple)]
    sx: SX = None
    modified: frozenset = frozenset()   # attributes given by a modifier (not the declaration)

    @property
    def role(self):
        return self.decl.role

    def element_attr(self, key, k):
        """Attribute `key` of element k (vector-valued attributes are indexed)."""
        val = self.attrs.get(key)
        if val is None or self.shape == () or isinstance(val, str):
            return val
        if isinstance(val, SX):
            return val[k] if val.numel() > 1 else val
        arr = np.asarray(val, dtype=object)
        if arr.ndim == 0:
            return arr.item()
        return arr.ravel()[k]


@dataclass
class ParamInstance:
    """A declared Real parameter of one component instance."""

    name: str
    owner: "Component"
    decl: Parameter
    shape: tuple
    elements: list            # [(full element name, SX symbol, index tuple)]
    value: object             # number/array, or an SX expression of other parameters
    sx: SX = None


@dataclass
class When:
    """Modelica's when-clause: statements executed at the event where `condition` becomes true.

    statements: ``reinit(x, expr)``, discrete assignments ``v == expr`` (v a discrete
    variable), ``terminate(message)``.
    """

    condition: SX
    statements: list
    origin: str = ""


@dataclass
class Reinit:
    var: SX
    value: SX


@dataclass
class Terminate:
    message: str


@dataclass
class Assert:
    """Modelica's assert(condition, message): checked at every output point and event."""

    condition: SX
    message: str
    level: str = "error"


def reinit(var, value) -> Reinit:
    """Reinitialise the state `var` to `value` at the event of the enclosing when-clause."""
    return Reinit(SX(var), SX(value))


def terminate(message: str = "terminate() called") -> Terminate:
    """End the simulation successfully at the event of the enclosing when-clause."""
    return Terminate(message)


def when(condition, *statements) -> When:
    return When(SX(condition), list(statements))


# ---------------------------------------------------------------------------------------------
_builders: list["Component"] = []


def _current_builder() -> "Component":
    if not _builders:
        raise ModelError("connect(), root(), branch() and potential_root() must be called "
                         "inside a component's build()")
    return _builders[-1]


def connect(a, b):
    """Connect two connectors (or two signal variables) of this component or its children."""
    _current_builder()._connections.append((a, b))


def root(record):
    """Connections.root: `record` (an over-determined record) is a definite root."""
    _current_builder()._graph_decls.append(("root", record))


def potential_root(record, priority: int = 0):
    """Connections.potentialRoot: `record` may become a root (lowest priority first)."""
    _current_builder()._graph_decls.append(("potential_root", record, priority))


def branch(record_a, record_b):
    """Connections.branch: record_b is computed from record_a inside this component."""
    _current_builder()._graph_decls.append(("branch", record_a, record_b))


def is_root(record) -> bool:
    """Connections.isRoot: was `record` selected as a root of its part of the graph?"""
    return current_table().connection_graph.is_root(record)


def rooted(record) -> bool:
    """Connections.rooted: is `record` closer to the root than the other end of its branch?"""
    return current_table().connection_graph.rooted(record)


# ---------------------------------------------------------------------------------------------
class Component:
    """Base class of every component, connector, record and model."""

    def __init__(self, **modifiers):
        object.__setattr__(self, "_modifiers", dict(modifiers))
        object.__setattr__(self, "_attached", False)

    # --- to be overridden ---------------------------------------------------------------
    def build(self):
        """Create sub-components and connections (runs once, at instantiation)."""

    def equations(self) -> list:
        """The component's equations: ``lhs == rhs`` SX relations, When clauses, Asserts."""
        return []

    def initial_equations(self) -> list:
        """Equations that hold at the initial time only."""
        return []

    def validate(self, value):
        """Check parameter values; `value(name)` gives a parameter's number (or array).

        Raise ParameterError for a value the component cannot accept. Runs after
        instantiation and whenever parameter values are changed for a simulation."""

    # --- naming -------------------------------------------------------------------------
    def full_name(self, local: str | None = None) -> str:
        base = self._full if self._attached else type(self).__name__
        if local is None:
            return base
        return f"{base}.{local}" if base else local

    def __repr__(self):
        return f"<{type(self).__name__} '{self.full_name()}'>"

    # --- instantiation ------------------------------------------------------------------
    def __setattr__(self, name, value):
        if name.startswith("_") or not self._attached:
            object.__setattr__(self, name, value)
            return
        if isinstance(value, Component) and not value._attached:
            self._pass_modifiers(name, value)
            value._attach(self, name, self._table)
        elif isinstance(value, (list, tuple)) and value and all(
                isinstance(v, Component) and not v._attached for v in value):
            if name in self._modifiers:
                raise ModelError(f"{type(self).__name__} '{self.full_name()}': the modifier "
                                 f"{name}={self._modifiers[name]!r} is for the list {name} of "
                                 f"{len(value)} components; give each element its own, "
                                 f"e.g. **{{'{name}[1]': {{'x': {{'start': 1}}}}}}")
            for i, v in enumerate(value):
                self._pass_modifiers(f"{name}[{i + 1}]", v)
                v._attach(self, f"{name}[{i + 1}]", self._table)
            value = list(value)
        elif isinstance(value, Variable):
            value = self._declare_variable(name, value, self._modifiers.pop(name, None))
        elif isinstance(value, Parameter):
            value = self._declare_parameter(name, value, self._modifiers.pop(name, None))
        object.__setattr__(self, name, value)

    def _attach(self, parent, name, table: SymbolTable):
        object.__setattr__(self, "_parent", parent)
        object.__setattr__(self, "_local", name)
        full = name if parent is None or not parent._full else f"{parent._full}.{name}"
        object.__setattr__(self, "_full", full)
        object.__setattr__(self, "_table", table)
        object.__setattr__(self, "_children", {})
        object.__setattr__(self, "_variables", [])
        object.__setattr__(self, "_parameters", [])
        object.__setattr__(self, "_structural", {})
        object.__setattr__(self, "_connections", [])
        object.__setattr__(self, "_graph_decls", [])
        object.__setattr__(self, "_bindings", [])
        object.__setattr__(self, "_attached", True)
        if parent is not None:
            parent._children[name] = self
        mods = self._modifiers
        decls = []
        for cls in reversed(type(self).__mro__):
            for attr, decl in vars(cls).items():
                if isinstance(decl, (Declaration, Component)):
                    decls.append((attr, decl))
        # parameters first (build() and variable declarations may use them), then the rest
        # in declaration order
        seen = {}
        for attr, decl in decls:
            seen[attr] = decl
        ordered = [(a, d) for a, d in seen.items() if isinstance(d, Parameter)] + \
                  [(a, d) for a, d in seen.items() if not isinstance(d, Parameter)]
        for attr, decl in ordered:
            if isinstance(decl, Parameter):
                val = self._declare_parameter(attr, decl, mods.pop(attr, None))
            elif isinstance(decl, Variable):
                val = self._declare_variable(attr, decl, mods.pop(attr, None))
            else:
                val = type(decl)(**decl._modifiers)
                self._pass_modifiers(attr, val)
                val._attach(self, attr, table)
            object.__setattr__(self, attr, val)
        _builders.append(self)
        try:
            self.build()
        finally:
            _builders.pop()
        if mods:
            names = sorted(seen) + [n for n in vars(self) if not n.startswith("_")]
            bad = []
            for k in mods:
                hint = difflib.get_close_matches(k, sorted(set(names)), n=3)
                bad.append(f"'{k}'" + (f" (did you mean {', '.join(hint)}?)" if hint else ""))
            raise ModelError(f"{type(self).__name__} '{self.full_name()}' has no parameter or "
                             f"variable {', '.join(bad)}; its parameters are: "
                             f"{', '.join(self.parameter_names()) or 'none'}")

    def _pass_modifiers(self, name: str, sub: "Component"):
        """Merge the modifier this component was given for its sub-component ``name`` (a
        class-level declaration, one created in build(), or an element ``axis[1]`` of a list
        created in build()) into the modifiers ``sub`` was created with: outer ones win,
        attribute by attribute, as in Modelica."""
        outer = self._modifiers.pop(name, None)
        if outer is None:
            return
        if not isinstance(outer, dict):
            example = (f"{name}=" if name.isidentifier() else f"**{{'{name}': ") + \
                "{'x': {'start': 1}}" + ("" if name.isidentifier() else "}")
            raise ModelError(f"{type(self).__name__} '{self.full_name()}': the modifier "
                             f"{name}={outer!r} is for the sub-component {name} "
                             f"({type(sub).__name__}); give a dict of its parameters and "
                             f"variables, e.g. {example}")
        object.__setattr__(sub, "_modifiers", _merge_modifiers(sub._modifiers, outer))

    def parameter_names(self):
        return [p.name.rsplit(".", 1)[-1] for p in self._parameters] + list(self._structural)

    def _elements(self, full, shape, kind):
        elems = []
        for suffix, idx in element_suffixes(shape):
            elems.append((full + suffix, self._table.new(full + suffix, kind, owner=self), idx))
        return elems

    @staticmethod
    def _assemble(elems, shape):
        syms = [e[1] for e in elems]
        if shape == ():
            return syms[0]
        if len(shape) == 1:
            return ca.vertcat(*syms)
        rows = [ca.horzcat(*syms[i * shape[1]:(i + 1) * shape[1]]) for i in range(shape[0])]
        return ca.vertcat(*rows)

    def _declare_parameter(self, attr, decl: Parameter, modifier):
        value = decl.default if modifier is None else modifier
        overrides = getattr(self._table, "overrides", None)
        if overrides and decl.structural and self.full_name(attr) in overrides:
            value = overrides[self.full_name(attr)]
            self._table.consumed_overrides.add(self.full_name(attr))
        if decl.structural:
            try:
                value = coerce_structural(decl.default, value)
            except ValueError as kind:
                raise ParameterError(self, attr, f"a structural parameter declared as "
                                                 f"{decl.default!r}; give {kind}", value) from None
            if decl.choices is not None and value not in decl.choices:
                raise ParameterError(self, attr, f"must be one of {', '.join(map(repr, decl.choices))}",
                                     None)
            self._structural[attr] = value
            return value
        full = self.full_name(attr)
        if value is None:
            raise ModelError(f"parameter {full} of {type(self).__name__} has no value; "
                             f"give it one, e.g. {type(self).__name__}({attr}=...)")
        if isinstance(value, (SX, ca.MX)):
            shape = () if value.numel() == 1 else (
                (value.shape[0],) if value.shape[1] == 1 else tuple(value.shape))
        else:
            arr = np.asarray(value, dtype=float)
            shape = arr.shape if decl.shape is None else decl.shape
            value = arr
        elems = self._elements(full, shape, "parameter")
        inst = ParamInstance(full, self, decl, shape, elems, value)
        inst.sx = self._assemble(elems, shape)
        self._parameters.append(inst)
        return inst.sx

    def _declare_variable(self, attr, decl: Variable, modifier):
        full = self.full_name(attr)
        attrs = dict(decl.attrs)
        binding = None
        if isinstance(modifier, dict):
            for k, v in modifier.items():
                if k not in VARIABLE_ATTRIBUTES:
                    raise ModelError(f"variable {full}: unknown attribute '{k}' (allowed: "
                                     f"{', '.join(VARIABLE_ATTRIBUTES)})")
                attrs[k] = v
        elif modifier is not None:
            binding = modifier
        elems = self._elements(full, decl.shape, "variable")
        inst = VarInstance(full, self, decl, attrs, decl.shape, elems,
                           modified=frozenset(modifier) if isinstance(modifier, dict)
                           else frozenset())
        inst.sx = self._assemble(elems, decl.shape)
        self._variables.append(inst)
        if binding is not None:
            self._bindings.append((inst.sx, binding))
        return inst.sx

    # --- traversal ----------------------------------------------------------------------
    def walk(self):
        """This component and all below it, depth first, in declaration order."""
        yield self
        for c in self._children.values():
            yield from c.walk()


def _merge_modifiers(inner: dict, outer: dict) -> dict:
    """Outer modifiers over inner ones, attribute by attribute (as Modelica merges them):
    {"x": {"start": 5}} and {"x": {"nominal": 10}} give {"x": {"start": 5, "nominal": 10}}."""
    merged = dict(inner)
    for key, value in outer.items():
        if isinstance(value, dict) and isinstance(merged.get(key), dict):
            merged[key] = _merge_modifiers(merged[key], value)
        else:
            merged[key] = value
    return merged


class Connector(Component):
    """A connector: potential and flow variables (and records) shared through connect()."""


class Record(Component):
    """A group of variables used as one member (e.g. an orientation object R with T and w)."""

    #: An over-determined record (Modelica's equalityConstraint) defines this as True and
    #: implements equality_constraint(a, b) returning the residue vector.
    overdetermined = False

    @staticmethod
    def equality_constraint(a: "Record", b: "Record"):
        raise NotImplementedError


@dataclass
class Experiment:
    """Simulation settings declared on a model (Modelica's experiment annotation).

    interval None means (stop_time - start_time)/500; solver None chooses CVODES for an ODE
    and IDAS for a DAE ('radau': Radau IIA of order 5, for either). variable_filter (OpenModelica's variableFilter) is a regular
    expression: the variables whose full name it matches (re.search) are written to result
    files by default (the CLI's --filter overrides it); None writes every variable.
    """

    start_time: float = 0.0
    stop_time: float = 1.0
    interval: float | None = None
    tolerance: float = 1e-6
    solver: str | None = None
    variable_filter: str | None = None

    def output_interval(self) -> float:
        if self.interval:
            return float(self.interval)
        return (self.stop_time - self.start_time) / 500.0


class Model(Component):
    """A top-level component that can be simulated: declares an ``experiment``."""

    experiment = Experiment()

    def instantiate(self, overrides: dict | None = None):
        """Build the instance tree (names, symbols, sub-components) once.

        overrides: {full parameter name: value}; structural ones are applied while components
        are declared (Real ones are applied by the compiler's instantiate stage)."""
        if self._attached:
            return self
        table = SymbolTable()
        table.overrides = dict(overrides or {})
        table.consumed_overrides = set()
        with active_table(table):
            self._attach(None, "", table)
        return self

