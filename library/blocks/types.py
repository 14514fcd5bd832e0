"""Modelica.Blocks.Types: the enumerations of the Blocks library as string choices.

An enumeration parameter holds the literal's name as a string, e.g.
``LimPID(controllerType="PI", initType="InitialOutput")``. MSL's qualified spellings are
accepted as well and mean the same literal: ``"Modelica.Blocks.Types.SimpleController.PI"``,
``"SimpleController.PI"``, ``"Types.SimpleController.PI"``. Inside a block the value is always
the short name (``Enumeration.short`` turns any accepted spelling into it).
"""
from __future__ import annotations

from acausal import Parameter


class Enumeration:
    """A Modelica enumeration type: its name, literals (in order) and their meaning."""

    prefix = "Modelica.Blocks.Types"

    def __init__(self, name: str, literals: dict[str, str], description: str = "",
                 prefix: str | None = None):
        self.name = name
        self.literals = tuple(literals)
        self.meaning = dict(literals)
        self.description = description
        if prefix is not None:
            self.prefix = prefix
        for lit in self.literals:
            setattr(self, lit, lit)

    def spellings(self) -> tuple[str, ...]:
        """Every accepted spelling: short names first, then the qualified ones."""
        out = list(self.literals)
        parts = self.prefix.split(".")
        for k in range(len(parts), -1, -1):
            head = ".".join(parts[len(parts) - k:] + [self.name])
            out += [f"{head}.{lit}" for lit in self.literals]
        return tuple(dict.fromkeys(out))

    def short(self, value: str) -> str:
        """The literal's short name of any accepted spelling (ValueError otherwise)."""
        lit = str(value).rsplit(".", 1)[-1]
        if lit not in self.literals or str(value) not in self.spellings():
            raise ValueError(f"{value!r} is not a literal of {self.prefix}.{self.name} "
                             f"({', '.join(self.literals)})")
        return lit

    def parameter(self, default: str, description: str = "") -> Parameter:
        """A structural parameter of this enumeration type."""
        return Parameter(default, choices=self.spellings(), description=description or
                         self.description)

    def __contains__(self, value):
        return str(value) in self.spellings()

    def __iter__(self):
        return iter(self.literals)

    def __repr__(self):
        return f"<enumeration {self.prefix}.{self.name} {self.literals}>"


def normalise_enums(component, *names):
    """Replace the enumeration parameters `names` of an instantiated component by their
    short literal names (the block's own code then compares against short names only)."""
    for name in names:
        decl = _find_decl(type(component), name)
        enum = getattr(decl, "enumeration", None)
        value = getattr(component, name)
        short = enum.short(value) if enum is not None else str(value).rsplit(".", 1)[-1]
        object.__setattr__(component, name, short)
        if name in component._structural:
            component._structural[name] = short


def _find_decl(cls, name):
    for c in cls.__mro__:
        if name in vars(c):
            return vars(c)[name]
    return None


def enum_parameter(enum: Enumeration, default: str, description: str = "") -> Parameter:
    """``Parameter(default, choices=<all spellings>)`` that remembers its enumeration."""
    p = enum.parameter(default, description)
    p.enumeration = enum
    return p


Init = Enumeration("Init", {
    "NoInit": "no initialisation (start values are guesses, fixed=false)",
    "SteadyState": "steady state initialisation (derivatives of the states are zero)",
    "InitialState": "initialisation with the initial states",
    "InitialOutput": "initialisation with the initial outputs (and steady state of the "
                     "states if possible)"}, "Type of initialisation")

SimpleController = Enumeration("SimpleController", {
    "P": "P controller", "PI": "PI controller", "PD": "PD controller",
    "PID": "PID controller"}, "Type of controller")

Smoothness = Enumeration("Smoothness", {
    "LinearSegments": "linear interpolation of table points",
    "ContinuousDerivative": "Akima spline interpolation (continuous first derivative)",
    "ConstantSegments": "piecewise constant (the value of the previous abscissa point)",
    "MonotoneContinuousDerivative1": "Fritsch-Butland spline (monotone, C1)",
    "MonotoneContinuousDerivative2": "Steffen spline (monotone, C1)",
    "ModifiedContinuousDerivative": "modified Akima spline (C1)"},
    "Smoothness of table interpolation")

Extrapolation = Enumeration("Extrapolation", {
    "HoldLastPoint": "hold the first/last table point outside the table range",
    "LastTwoPoints": "extrapolate with the slope at the first/last table points",
    "Periodic": "repeat the table range periodically",
    "NoExtrapolation": "extrapolation is an error"}, "Extrapolation of table interpolation")

TimeEvents = Enumeration("TimeEvents", {
    "Always": "always generate time events at interval boundaries",
    "AtDiscontinuities": "time events only at discontinuities (duplicated sample points)",
    "NoTimeEvents": "no time events at interval boundaries"},
    "Time event handling of time table interpolation")

AnalogFilter = Enumeration("AnalogFilter", {
    "CriticalDamping": "filter with critical damping", "Bessel": "Bessel filter",
    "Butterworth": "Butterworth filter", "ChebyshevI": "Chebyshev I filter"},
    "Method of filtering")

FilterType = Enumeration("FilterType", {
    "LowPass": "low pass filter", "HighPass": "high pass filter",
    "BandPass": "band pass filter", "BandStop": "band stop / notch filter"},
    "Type of analog filter")

Regularization = Enumeration("Regularization", {
    "Exp": "exponential regularization (smooth)",
    "Sine": "sinusoidal regularization (smooth first derivative)",
    "Linear": "linear regularization", "Cosine": "cosine regularization"},
    "Regularization around zero")

LimiterHomotopy = Enumeration("LimiterHomotopy", {
    "NoHomotopy": "homotopy is not used",
    "Linear": "simplified model without limits (y = u)",
    "UpperLimit": "simplified model fixed at the upper limit",
    "LowerLimit": "simplified model fixed at the lower limit"},
    "Use of homotopy in limiter components")

VariableLimiterHomotopy = Enumeration("VariableLimiterHomotopy", {
    "NoHomotopy": "simplified model = actual model",
    "Linear": "simplified model: y = u",
    "Fixed": "simplified model: y = ySimplified"},
    "Use of homotopy in variable limiter components")

__all__ = ["Enumeration", "enum_parameter", "normalise_enums", "Init", "SimpleController",
           "Smoothness", "Extrapolation", "TimeEvents", "AnalogFilter", "FilterType",
           "Regularization", "LimiterHomotopy", "VariableLimiterHomotopy"]
