"""Modelica.Mechanics.MultiBody: 3-D mechanics of rigid bodies (import name
acausal.library.mechanics.multibody).

Sub-modules as in MSL: ``frames`` (orientation objects and their functions), ``interfaces``
(frame connectors, partial models, the World lookup), ``world`` (World), ``parts`` (Fixed,
FixedTranslation, FixedRotation, Body, BodyShape, BodyBox, BodyCylinder, PointMass,
Mounting1D), ``joints`` (Revolute, Prismatic, Spherical, Universal, Cylindrical, Planar,
FreeMotion, SphericalSpherical, UniversalSpherical, RevolutePlanarLoopConstraint),
``forces`` and ``sensors``. Every class is also available from this package.

The frame connector carries an over-determined orientation object (see ``frames``); the
compiler's connection graph decides which side of each joint computes the orientation of the
other (``rooted``), which body is the root of a free-floating system (``potential_root``) and
where a kinematic loop is cut (three equality-constraint residues instead of equating T and
w). Parameter and variable names are MSL's, so result columns read as in Modelica
(``body.frame_a.r_0[1]``, ``revolute1.phi``).

Components find the World (gravity, MSL's ``outer world``) through the instance tree: the
nearest World among the sub-components of the component's ancestors
(:func:`interfaces.find_world`).
"""
from . import forces, frames, interfaces, joints, parts, sensors, world
from .forces import (Damper, Force, ForceAndTorque, LineForceWithMass, Spring,
                     SpringDamperParallel, Torque, WorldForce, WorldForceAndTorque, WorldTorque)
from .interfaces import (Frame, Frame_a, Frame_b, Frame_resolve, PartialElementaryJoint,
                         PartialOneFrame_a, PartialOneFrame_b, PartialTwoFrames, find_world)
from .joints import (Cylindrical, FreeMotion, Planar, Prismatic, Revolute,
                     RevolutePlanarLoopConstraint, Spherical, SphericalSpherical, Universal,
                     UniversalSpherical)
from .parts import (Body, BodyBox, BodyCylinder, BodyShape, Fixed, FixedRotation,
                    FixedTranslation, Mounting1D, PointMass)
from .sensors import (AbsoluteAngles, AbsolutePosition, AbsoluteVelocity, CutForce,
                      CutForceAndTorque, CutTorque, Distance, RelativePosition,
                      RelativeVelocity)
from .world import World

__all__ = ["forces", "frames", "interfaces", "joints", "parts", "sensors", "world",
           "Damper", "Force", "ForceAndTorque", "LineForceWithMass", "Spring",
           "SpringDamperParallel", "Torque", "WorldForce", "WorldForceAndTorque", "WorldTorque",
           "Frame", "Frame_a", "Frame_b", "Frame_resolve", "PartialElementaryJoint",
           "PartialOneFrame_a", "PartialOneFrame_b", "PartialTwoFrames", "find_world",
           "Cylindrical", "FreeMotion", "Planar", "Prismatic", "Revolute",
           "RevolutePlanarLoopConstraint", "Spherical", "SphericalSpherical", "Universal",
           "UniversalSpherical", "Body", "BodyBox", "BodyCylinder", "BodyShape", "Fixed",
           "FixedRotation", "FixedTranslation", "Mounting1D", "PointMass", "AbsoluteAngles",
           "AbsolutePosition", "AbsoluteVelocity", "CutForce", "CutForceAndTorque", "CutTorque",
           "Distance", "RelativePosition", "RelativeVelocity", "World"]
