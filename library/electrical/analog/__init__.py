"""Modelica.Electrical.Analog: analog electrical circuits (import name
acausal.library.electrical.analog).

Sub-modules as in MSL: ``interfaces`` (pins, partial models), ``basic`` (ground, R, G, C, L,
EMF, OpAmp, controlled sources), ``ideal`` (diode, thyristors, switches, ideal OpAmps,
transformer), ``sources``, ``sensors``; every class is also available from this package.
"""
from . import basic, ideal, interfaces, sensors, sources  # noqa: F401
from .basic import *  # noqa: F401,F403
from .ideal import *  # noqa: F401,F403
from .interfaces import *  # noqa: F401,F403
from .sensors import *  # noqa: F401,F403
from .sources import *  # noqa: F401,F403

__all__ = (["basic", "ideal", "interfaces", "sensors", "sources"] + basic.__all__ +
           ideal.__all__ + interfaces.__all__ + sensors.__all__ + sources.__all__)
