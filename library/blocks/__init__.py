"""Modelica.Blocks: input/output blocks (import name acausal.library.blocks).

Sub-packages mirror MSL's, in lower case: ``interfaces``, ``sources``, ``math``,
``continuous``, ``nonlinear``, ``logical``, ``routing``, ``types`` (``tables`` is separate).
``from acausal.library.blocks import sources; sources.Sine(f=2)``.
"""
from . import types, interfaces, sources, math, nonlinear, continuous, logical, routing  # noqa: F401

__all__ = ["types", "interfaces", "sources", "math", "nonlinear", "continuous", "logical",
           "routing"]
