"""Declarations a component makes at class level (or in build()): parameters and variables.

Naming convention of the project: component parameters and variables keep MSL's spelling
(``useAxisFlange``, ``VaNominal``, ``phi_rel``) so result columns and modifiers read as in
Modelica; the framework's own keywords (attributes, options) are Python style
(``state_select``, ``stop_time``).
"""
from __future__ import annotations

import itertools

import numpy as np

_order = itertools.count()

STATE_SELECT = ("never", "avoid", "default", "prefer", "always")

VARIABLE_ATTRIBUTES = ("start", "fixed", "nominal", "min", "max", "unit", "state_select",
                       "description", "display_unit")


def normalise_shape(shape) -> tuple:
    if shape is None or shape == ():
        return ()
    if isinstance(shape, (int, np.integer)):
        return (int(shape),)
    return tuple(int(s) for s in shape)


def element_suffixes(shape: tuple) -> list[tuple[str, tuple]]:
    """Modelica-style (1-based) index suffixes of an array, row-major: [1], [2] / [1,1], [1,2]."""
    if shape == ():
        return [("", ())]
    out = []
    for idx in itertools.product(*[range(n) for n in shape]):
        out.append(("[" + ",".join(str(i + 1) for i in idx) + "]", idx))
    return out


class Declaration:
    """Base of class-level declarations; remembers declaration order."""

    def __init__(self):
        self._order = next(_order)


class Variable(Declaration):
    """A time-varying quantity.

    start: initial value or guess; fixed: start is an initial condition (default False, True
    for discrete variables); nominal, min, max, unit as in Modelica; state_select one of
    never/avoid/default/prefer/always; shape () scalar, n vector, (n, m) matrix;
    variability 'continuous' or 'discrete' (changes only at events); vtype float, bool or int;
    causality 'local', 'input' or 'output' (inputs and outputs are signal connectors);
    role None, 'potential' or 'flow' (connector members).
    """

    def __init__(self, start=None, *, fixed=None, nominal=None, min=None, max=None, unit="",
                 description="", state_select="default", shape=None, variability="continuous",
                 vtype=float, causality="local", role=None, display_unit=None):
        super().__init__()
        if state_select not in STATE_SELECT:
            raise ValueError(f"state_select must be one of {STATE_SELECT}, got {state_select!r}")
        self.attrs = dict(start=start, fixed=fixed, nominal=nominal, min=min, max=max, unit=unit,
                          description=description, state_select=state_select,
                          display_unit=display_unit)
        self.shape = normalise_shape(shape)
        self.variability = "discrete" if vtype in (bool, int) else variability
        self.vtype = vtype
        self.causality = causality
        self.role = role

    def copy_with(self, **changes) -> "Variable":
        v = Variable.__new__(Variable)
        v.__dict__.update(self.__dict__)
        v.attrs = dict(self.attrs)
        v._order = next(_order)
        for k, val in changes.items():
            if k == "shape":
                v.shape = normalise_shape(val)
            elif k in v.attrs:
                v.attrs[k] = val
            else:
                setattr(v, k, val)
        return v


def Potential(start=None, **kw) -> Variable:
    """A connector's potential (across) variable: equal in a connection set."""
    return Variable(start, role="potential", **kw)


def Flow(start=None, **kw) -> Variable:
    """A connector's flow (through) variable: sums to zero in a connection set."""
    return Variable(start, role="flow", **kw)


def Boolean(start=False, **kw) -> Variable:
    """A discrete Boolean variable (0/1), changed only at events."""
    return Variable(start, vtype=bool, **kw)


def Integer(start=0, **kw) -> Variable:
    """A discrete Integer variable, changed only at events."""
    return Variable(start, vtype=int, **kw)


def RealInput(start=None, **kw) -> Variable:
    """Blocks.Interfaces.RealInput: a signal connector that receives a value."""
    return Variable(start, causality="input", **kw)


def RealOutput(start=None, **kw) -> Variable:
    """Blocks.Interfaces.RealOutput: a signal connector that provides a value."""
    return Variable(start, causality="output", **kw)


def BooleanInput(start=False, **kw) -> Variable:
    return Variable(start, causality="input", vtype=bool, **kw)


def BooleanOutput(start=False, **kw) -> Variable:
    return Variable(start, causality="output", vtype=bool, **kw)


class Parameter(Declaration):
    """A quantity constant during a simulation.

    Real-valued parameters (float, or a list/array of floats) become symbols: equations use
    them symbolically, and a simulation or an FMU can change them without recompiling.
    Parameters of type bool or str, with ``choices``, or declared ``structural=True``
    are plain Python values: they shape the model (a flag, an array size, a table).
    min/max bound the value (inclusive, as Modelica); ``nonzero`` forbids zero;
    ``choices`` lists the allowed values of a structural parameter.
    ``fixed=False`` (Modelica's parameter fixed=false) makes the parameter an unknown of the
    initialisation, computed from initial equations and constant afterwards.
    """

    def __init__(self, default=None, *, unit="", description="", min=None, max=None,
                 nonzero=False, structural=None, choices=None, shape=None, fixed=True):
        super().__init__()
        self.default = default
        self.unit = unit
        self.description = description
        self.min, self.max, self.nonzero = min, max, nonzero
        self.choices = tuple(choices) if choices is not None else None
        if structural is None:
            structural = (isinstance(default, (bool, str, np.bool_)) or choices is not None
                          or callable(default))
        self.structural = bool(structural)
        self.shape = normalise_shape(shape) if shape is not None else None
        self.fixed = fixed


def IntegerParameter(default: int, **kw) -> Parameter:
    """A structural Integer parameter (an array size, a number of elements)."""
    return Parameter(default, structural=True, **kw)
