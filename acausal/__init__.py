"""acausal: acausal, Modelica-style modelling of multi-domain physical systems in Python.

The modelling language (``acausal.lang``) is re-exported here: ``from acausal import Model,
Parameter, Variable, connect, der, time``. Libraries live in ``acausal.library`` (the
repository's ``library/`` folder), FMU export in ``acausal.fmu`` (``fmu/``).
"""
from .lang import *  # noqa: F401,F403
from .lang import __all__  # noqa: F401
