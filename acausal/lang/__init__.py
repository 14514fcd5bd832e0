"""The modelling language: declarations, components, connectors, expressions."""
from .component import (Assert, Component, Connector, Experiment, Model, ModelError,
                        ParameterError, Record, When, branch, connect, is_root, potential_root,
                        reinit, root, rooted, terminate, when)
from .declarations import (Boolean, BooleanInput, BooleanOutput, Flow, Integer,
                           IntegerParameter, Parameter, Potential, RealInput, RealOutput,
                           Variable)
from .lookup import time_lookup
from .expressions import (SX, der, edge, change, equation, homotopy, if_else, initial,
                          logical_and, logical_not, logical_or, noEvent, pre, smooth, time)

__all__ = ['Assert', 'Component', 'Connector', 'Experiment', 'Model', 'ModelError', 'ParameterError', 'Record', 'When', 'branch', 'connect', 'is_root', 'potential_root', 'reinit', 'root', 'rooted', 'terminate', 'when', 'Boolean', 'BooleanInput', 'BooleanOutput', 'Flow', 'Integer', 'IntegerParameter', 'Parameter', 'Potential', 'RealInput', 'RealOutput', 'Variable', 'SX', 'der', 'edge', 'change', 'equation', 'homotopy', 'if_else', 'initial', 'logical_and', 'logical_not', 'logical_or', 'noEvent', 'pre', 'smooth', 'time', 'time_lookup']
