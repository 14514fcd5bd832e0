"""Modelica.Mechanics.MultiBody: 3-D mechanics of rigid bodies (import name
acausal.library.mechanics.multibody). Work in progress: ``frames`` (orientation objects)."""
from . import frames

__all__ = ["frames"]
