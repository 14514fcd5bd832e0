"""Modelica.Mechanics.MultiBody: 3-D mechanics of rigid bodies (import name
acausal.library.mechanics.multibody). Work in progress: ``frames``, ``interfaces``, ``world``."""
from . import frames, interfaces, world
from .interfaces import Frame, Frame_a, Frame_b, Frame_resolve, find_world
from .world import World

__all__ = ["frames", "interfaces", "world", "Frame", "Frame_a", "Frame_b", "Frame_resolve",
           "find_world", "World"]
