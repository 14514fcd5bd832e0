"""Modelica.Blocks.Interfaces: signal connectors and the partial blocks the library extends.

Signal connectors are variables: ``RealInput``/``RealOutput`` (and the Boolean and Integer
ones) from the language, re-exported here. Partial blocks declare the MSL connector names
(``u``, ``y``, ``u1``, ``u2``, ``u_s``, ``u_m``) so a block's result columns read as in
Modelica (``PI.y``, ``add.u1``). Blocks whose signals are vectors (``MO``, ``MISO``, ``MIMO``,
...) declare them in ``build()`` from their size parameters; a subclass that overrides
``build()`` calls ``super().build()`` first.
"""
from __future__ import annotations

from acausal import (Boolean, BooleanInput, BooleanOutput, Component, Integer,
                     IntegerParameter, ParameterError, Parameter, RealInput, RealOutput,
                     Variable)

def IntegerInput(start=0, **kw) -> Variable:
    """Blocks.Interfaces.IntegerInput: an Integer signal that is received."""
    return Variable(start, causality="input", vtype=int, **kw)


def IntegerOutput(start=0, **kw) -> Variable:
    """Blocks.Interfaces.IntegerOutput: an Integer signal that is provided."""
    return Variable(start, causality="output", vtype=int, **kw)


class Block(Component):
    """Base of every input/output block (Modelica.Blocks.Icons.Block)."""

    def _check_sizes(self, value, *names):
        for n in names:
            v = value(n)
            if int(v) != v or v < 1:
                raise ParameterError(self, n, "must be an integer >= 1", v)


class SO(Block):
    """Single output: y (RealOutput)."""

    y = RealOutput(description="Connector of Real output signal")


class MO(Block):
    """Multiple outputs: y[nout] (RealOutput vector), nout >= 1."""

    nout = IntegerParameter(1, description="Number of outputs")

    def build(self):
        self.y = RealOutput(shape=self.nout, description="Connector of Real output signals")

    def validate(self, value):
        self._check_sizes(value, "nout")


class SISO(Block):
    """Single input, single output: u -> y."""

    u = RealInput(description="Connector of Real input signal")
    y = RealOutput(description="Connector of Real output signal")


class SI2SO(Block):
    """Two inputs u1, u2, one output y."""

    u1 = RealInput(description="Connector of Real input signal 1")
    u2 = RealInput(description="Connector of Real input signal 2")
    y = RealOutput(description="Connector of Real output signal")


class SIMO(Block):
    """Single input u, output vector y[nout]."""

    nout = IntegerParameter(1, description="Number of outputs")
    u = RealInput(description="Connector of Real input signal")

    def build(self):
        self.y = RealOutput(shape=self.nout, description="Connector of Real output signals")

    def validate(self, value):
        self._check_sizes(value, "nout")


class MISO(Block):
    """Input vector u[nin], single output y."""

    nin = IntegerParameter(1, description="Number of inputs")
    y = RealOutput(description="Connector of Real output signal")

    def build(self):
        self.u = RealInput(shape=self.nin, description="Connector of Real input signals")

    def validate(self, value):
        self._check_sizes(value, "nin")


class MIMO(Block):
    """Input vector u[nin], output vector y[nout] (sizes may differ)."""

    nin = IntegerParameter(1, description="Number of inputs")
    nout = IntegerParameter(1, description="Number of outputs")

    def build(self):
        self.u = RealInput(shape=self.nin, description="Connector of Real input signals")
        self.y = RealOutput(shape=self.nout, description="Connector of Real output signals")

    def validate(self, value):
        self._check_sizes(value, "nin", "nout")


class MIMOs(Block):
    """Input vector u[n] and output vector y[n] of the same size."""

    n = IntegerParameter(1, description="Number of inputs (= number of outputs)")

    def build(self):
        self.u = RealInput(shape=self.n, description="Connector of Real input signals")
        self.y = RealOutput(shape=self.n, description="Connector of Real output signals")

    def validate(self, value):
        self._check_sizes(value, "n")


class MI2MO(Block):
    """Two input vectors u1[n], u2[n], output vector y[n]."""

    n = IntegerParameter(1, description="Dimension of input and output vectors")

    def build(self):
        self.u1 = RealInput(shape=self.n, description="Connector 1 of Real input signals")
        self.u2 = RealInput(shape=self.n, description="Connector 2 of Real input signals")
        self.y = RealOutput(shape=self.n, description="Connector of Real output signals")

    def validate(self, value):
        self._check_sizes(value, "n")


class SignalSource(SO):
    """Base of Real sources: y = offset for time < startTime.

    offset: offset of the output signal; startTime [s]: the signal starts at this time.
    """

    offset = Parameter(0.0, description="Offset of output signal y")
    startTime = Parameter(0.0, unit="s", description="Output y = offset for time < startTime")


class SVcontrol(Block):
    """Single-variable controller: set-point u_s, measurement u_m, actuator output y."""

    u_s = RealInput(description="Connector of setpoint input signal")
    u_m = RealInput(description="Connector of measurement input signal")
    y = RealOutput(description="Connector of actuator output signal")


class MVcontrol(Block):
    """Multi-variable controller: u_s[nu_s], u_m[nu_m] -> y[ny]."""

    nu_s = IntegerParameter(1, description="Number of setpoint inputs")
    nu_m = IntegerParameter(1, description="Number of measurement inputs")
    ny = IntegerParameter(1, description="Number of actuator outputs")

    def build(self):
        self.u_s = RealInput(shape=self.nu_s, description="Connector of setpoint input signals")
        self.u_m = RealInput(shape=self.nu_m,
                             description="Connector of measurement input signals")
        self.y = RealOutput(shape=self.ny, description="Connector of actuator output signals")

    def validate(self, value):
        self._check_sizes(value, "nu_s", "nu_m", "ny")


# --- Boolean blocks --------------------------------------------------------------------------
class BooleanBlock(Block):
    """Base of blocks with Boolean signals (Modelica.Blocks.Icons.BooleanBlock)."""


class BooleanSISO(BooleanBlock):
    """Boolean input u, Boolean output y."""

    u = BooleanInput(description="Connector of Boolean input signal")
    y = BooleanOutput(description="Connector of Boolean output signal")


class BooleanMIMOs(BooleanBlock):
    """Boolean input vector u[n], Boolean output vector y[n]."""

    n = IntegerParameter(1, description="Number of inputs (= number of outputs)")

    def build(self):
        self.u = BooleanInput(shape=self.n, description="Connector of Boolean input signals")
        self.y = BooleanOutput(shape=self.n, description="Connector of Boolean output signals")

    def validate(self, value):
        self._check_sizes(value, "n")


class SI2BooleanSO(BooleanBlock):
    """Two Boolean inputs u1, u2, Boolean output y."""

    u1 = BooleanInput(description="Connector 1 of Boolean input signals")
    u2 = BooleanInput(description="Connector 2 of Boolean input signals")
    y = BooleanOutput(description="Connector of Boolean output signal")


class MI2BooleanMOs(BooleanBlock):
    """Two Real input vectors u1[n], u2[n], Boolean output vector y[n]."""

    n = IntegerParameter(1, description="Dimension of input and output vectors")

    def build(self):
        self.u1 = RealInput(shape=self.n, description="Connector 1 of Real input signals")
        self.u2 = RealInput(shape=self.n, description="Connector 2 of Real input signals")
        self.y = BooleanOutput(shape=self.n, description="Connector of Boolean output signals")

    def validate(self, value):
        self._check_sizes(value, "n")


class BooleanSignalSource(BooleanBlock):
    """Base of Boolean sources: Boolean output y."""

    y = BooleanOutput(description="Connector of Boolean output signal")


class partialBooleanSISO(BooleanSISO):
    """Modelica.Blocks.Interfaces.Partials.BooleanSISO (same connectors as BooleanSISO)."""


class partialBooleanSI2SO(SI2BooleanSO):
    """Modelica.Blocks.Interfaces.Partials.BooleanSI2SO."""


class partialBooleanThresholdComparison(BooleanBlock):
    """Real input u compared with a threshold parameter; Boolean output y."""

    threshold = Parameter(0.0, description="Comparison with respect to threshold")
    u = RealInput(description="Connector of Real input signal")
    y = BooleanOutput(description="Connector of Boolean output signal")


class partialBooleanComparison(BooleanBlock):
    """Two Real inputs u1, u2 compared; Boolean output y."""

    u1 = RealInput(description="Connector of first Real input signal")
    u2 = RealInput(description="Connector of second Real input signal")
    y = BooleanOutput(description="Connector of Boolean output signal")


class IntegerSO(Block):
    """Single Integer output y."""

    y = IntegerOutput(description="Connector of Integer output signal")


class IntegerSignalSource(IntegerSO):
    """Base of Integer sources (Integer offset, startTime [s])."""

    offset = IntegerParameter(0, description="Offset of output signal y")
    startTime = Parameter(0.0, unit="s", description="Output y = offset for time < startTime")


__all__ = ["RealInput", "RealOutput", "BooleanInput", "BooleanOutput", "IntegerInput",
           "IntegerOutput", "Boolean", "Integer", "Block", "SO", "MO", "SISO", "SI2SO", "SIMO",
           "MISO", "MIMO", "MIMOs", "MI2MO", "SignalSource", "SVcontrol", "MVcontrol",
           "BooleanBlock", "BooleanSISO", "BooleanMIMOs", "SI2BooleanSO", "MI2BooleanMOs",
           "BooleanSignalSource", "partialBooleanSISO", "partialBooleanSI2SO",
           "partialBooleanThresholdComparison", "partialBooleanComparison", "IntegerSO",
           "IntegerSignalSource"]


# --- helpers shared by the library's blocks ------------------------------------------------
def set_default_start(component, local: str, value):
    """Give the variable `local` of `component` the start value `value` (a number or a
    parameter expression) unless the user set one with a modifier; MSL's ``y(start=y_start)``.
    """
    full = component.full_name(local)
    for v in component._variables:
        if v.name == full:
            if v.attrs.get("start") is None:
                v.attrs["start"] = value
            return
    raise KeyError(f"{component.full_name()} has no variable {local}")


def sub_modifiers(component, name: str, **defaults) -> dict:
    """Keyword arguments for a sub-component built in ``build()``: `defaults` updated with a
    nested modifier the user gave the parent (``LimPID(limiter={"u": {"start": 0}})``)."""
    extra = component._modifiers.pop(name, None)
    if extra is None:
        return defaults
    if not isinstance(extra, dict):
        raise ParameterError(component, name, "a modifier of a sub-component must be a dict "
                                              "of its parameters and variables", None)
    out = dict(defaults)
    out.update(extra)
    return out
