"""Modelica.Mechanics.MultiBody: 3-D mechanics of rigid bodies (import name
acausal.library.mechanics.multibody). Work in progress: frames, interfaces, world, parts,
joints."""
from . import frames, interfaces, joints, parts, world
from .interfaces import Frame, Frame_a, Frame_b, Frame_resolve, find_world
from .joints import (Cylindrical, FreeMotion, Planar, Prismatic, Revolute,
                     RevolutePlanarLoopConstraint, Spherical, SphericalSpherical, Universal,
                     UniversalSpherical)
from .parts import (Body, BodyBox, BodyCylinder, BodyShape, Fixed, FixedRotation,
                    FixedTranslation, Mounting1D, PointMass)
from .world import World

__all__ = ["frames", "interfaces", "joints", "parts", "world", "Frame", "Frame_a", "Frame_b",
           "Frame_resolve", "find_world", "World", "Body", "BodyBox", "BodyCylinder",
           "BodyShape", "Fixed", "FixedRotation", "FixedTranslation", "Mounting1D", "PointMass",
           "Cylindrical", "FreeMotion", "Planar", "Prismatic", "Revolute",
           "RevolutePlanarLoopConstraint", "Spherical", "SphericalSpherical", "Universal",
           "UniversalSpherical"]
