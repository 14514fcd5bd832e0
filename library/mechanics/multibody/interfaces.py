"""Modelica.Mechanics.MultiBody.Interfaces: frame connectors and partial models.

A frame connector is a coordinate system fixed to a component:

- ``r_0[3]`` [m] (potential): position of the frame origin, resolved in the world frame;
- ``R`` (:class:`~.frames.Orientation`, over-determined): orientation of the frame
  relative to the world frame (T[3,3], w[3] [rad/s]);
- ``f[3]`` [N] and ``t[3]`` [N.m] (flow): cut force and cut torque, resolved in the frame,
  positive when they act *on* the component.

Joints drive their axis with the 1-D flanges of the Rotational and Translational libraries
(``acausal.library.mechanics.rotational.Flange_a``/``Flange_b`` and the translational ones);
this package adds no flange types of its own.

The World. MSL components reach the World through ``outer world``. Here a component finds
the World when it needs it (in ``equations()``, at flatten time) with :func:`find_world`:
starting from the component's parent it walks up the instance tree and, at each level, looks
for a sub-component that is a :class:`~.world.World` (the nearest one wins, like the nearest
``inner``). A model needs exactly one World at its top level (or in the sub-model that holds
the multi-body parts); a missing World is a ModelError that says how to add one.

``cardinality(connector)`` (Modelica's built-in) counts the connect() statements that name a
connector, both in the component that owns it and in that component's parent.
"""
from __future__ import annotations

import numpy as np

from acausal import (Component, Connector, Flow, ModelError, Parameter, ParameterError,
                     Potential, branch)

from .frames import Orientation


class Frame(Connector):
    """Coordinate system fixed to a component, with one cut force and one cut torque.

    r_0[3] [m]: position of the origin resolved in the world frame; R: orientation object
    (T, w) of the frame relative to the world frame; f[3] [N], t[3] [N.m] (flow): cut force
    and torque resolved in this frame.
    """
    r_0 = Potential(np.zeros(3), shape=3, unit="m",
                    description="Position vector from world frame to the connector frame "
                                "origin, resolved in world frame")
    R = Orientation()
    f = Flow(shape=3, unit="N", description="Cut-force resolved in connector frame")
    t = Flow(shape=3, unit="N.m", description="Cut-torque resolved in connector frame")


class Frame_a(Frame):
    """Frame connector 'a' (filled rectangle in MSL)."""


class Frame_b(Frame):
    """Frame connector 'b' (non-filled rectangle in MSL)."""


class Frame_resolve(Frame):
    """Frame connector in which a vector is resolved (sensors, forces); its cut force and
    torque are zero."""


class ConditionalFrameResolve:
    """Mixin of the forces and sensors with a structural parameter resolveInFrame: for
    "frame_resolve" the connector ``frame_resolve`` exists, and it takes no force and no
    torque (frame_resolve.f = 0, frame_resolve.t = 0); for other values it is absent."""

    def build(self):
        super().build()
        if self.resolveInFrame == "frame_resolve":
            self.frame_resolve = Frame_resolve()

    def equations(self):
        if self.resolveInFrame != "frame_resolve":
            return super().equations()
        return super().equations() + [self.frame_resolve.f == 0, self.frame_resolve.t == 0]


# --- Types.Axis ------------------------------------------------------------------------------
def AxisParameter(default, description: str = "") -> Parameter:
    """MSL's Types.Axis: a 3-vector with annotation Evaluate=true, here a structural
    parameter (a tuple of 3 numbers). Being constants, axes fold into the equations, so a
    zero component of an axis is a structural zero (no division by it when solving)."""
    return Parameter(tuple(float(x) for x in default), structural=True,
                     description=description)


def axis_value(component: Component, name: str) -> np.ndarray:
    """The structural 3-vector parameter `name` as a numpy array (ParameterError if it is not
    3 finite numbers)."""
    try:
        v = np.asarray(getattr(component, name), dtype=float).ravel()
    except (TypeError, ValueError):
        v = None
    if v is None or v.shape != (3,) or not np.all(np.isfinite(v)):
        raise ParameterError(component, name, "must be a vector of 3 numbers",
                             None if v is None or not v.size else v)
    return v


def unit_axis(component: Component, name: str) -> np.ndarray:
    """normalizeWithAssert of the axis parameter `name`: raises ParameterError naming the
    component for a zero vector."""
    v = axis_value(component, name)
    n = float(np.linalg.norm(v))
    if n <= 1e-15:
        raise ParameterError(component, name, "the axis must not be the zero vector", v)
    return v / n


# --- zero folding -----------------------------------------------------------------------------
class ZeroFolding:
    """Mixin: parameters in ``FOLD_ZEROS`` whose value is exactly zero enter the equations as
    the constant 0 (other elements stay symbols, changeable without recompiling).

    Geometry and mass data of multi-body parts are full of zeros (r_CM = {0.5, 0, 0},
    I_21 = 0); as symbols they are structurally non-zero coefficients, and the compiler's
    tearing may then solve an equation for a variable whose coefficient is numerically zero
    (a division by zero, see tests/multibody/test_physics.py::test_repro_zero_parameter_pivot).
    Folding the zeros gives the equations their true structure, as MSL's Evaluate=true does for
    geometry in Dymola. The values are recorded when the model is compiled (validate); a later
    change of a folded element (simulate(..., parameters=...)) raises ParameterError, because
    it needs a recompilation.
    """
    FOLD_ZEROS: tuple = ()

    def record_fold_values(self, value):
        vals = {n: np.asarray(value(n), dtype=float).ravel() for n in self.FOLD_ZEROS}
        folded = self.__dict__.get("_folded")
        if folded is None:
            object.__setattr__(self, "_fold_values", vals)
            return
        for name, mask in folded.items():
            if np.any(mask & (vals[name] != 0)):
                raise ParameterError(self, name, "an element that was 0 when the model was "
                                                 "compiled is folded into the equations as a "
                                                 "constant; compile the model again with the "
                                                 "new value (e.g. as a modifier)", vals[name])

    def validate(self, value):
        super().validate(value)
        self.record_fold_values(value)

    def folded(self, name: str):
        """Parameter `name` with its zero elements replaced by the constant 0."""
        import casadi as ca
        sym = getattr(self, name)
        vals = self.__dict__.get("_fold_values", {}).get(name)
        if vals is None:
            return sym
        mask = vals == 0
        folded = self.__dict__.setdefault("_folded", {})
        folded[name] = mask
        sx = ca.SX(sym)
        if sx.numel() == 1:
            return ca.SX(0) if mask[0] else sx
        elems = [ca.SX(0) if mask[k] else sx[k] for k in range(sx.numel())]
        return ca.reshape(ca.vertcat(*elems), sx.shape[0], sx.shape[1])


# --- world lookup and cardinality -----------------------------------------------------------
def find_world(component: Component, required: bool = True):
    """The World that `component` uses (Modelica's ``outer world``).

    Walks from the component's parent up to the model; at each level the sub-components are
    searched for a World instance; the nearest level wins. required=False returns None when
    there is none (used at build time, when later siblings do not exist yet).
    """
    from .world import World
    level = getattr(component, "_parent", None)
    while level is not None:
        found = [c for c in level._children.values() if isinstance(c, World)]
        if len(found) > 1:
            raise ModelError(f"'{level.full_name() or 'the model'}' holds several World "
                             f"components ({', '.join(w.full_name() for w in found)}); a "
                             f"multi-body model needs exactly one")
        if found:
            return found[0]
        level = level._parent
    if required:
        raise ModelError(f"{type(component).__name__} '{component.full_name()}' needs a World "
                         f"(gravity and the inertial frame); add one to the model, e.g. "
                         f"self.world = World() in build()")
    return None


def cardinality(connector: Component) -> int:
    """Number of connect() statements naming `connector` (in its owner and the owner's
    parent), as Modelica's cardinality()."""
    n = 0
    owner = connector._parent
    places = [owner] + ([owner._parent] if owner is not None and owner._parent is not None
                        else [])
    for comp in places:
        for a, b in comp._connections:
            n += (a is connector) + (b is connector)
    return n


def frame_equations(frame, R) -> list:
    """Equations frame.R = R (T and w) for an orientation object R."""
    return [frame.R.T == R.T, frame.R.w == R.w]


def assert_connected(component: Component, *frames):
    """MSL's ``assert(cardinality(frame) > 0, ...)``: a ModelError naming the frame."""
    for fr in frames:
        if cardinality(fr) == 0:
            raise ModelError(f"connector {fr.full_name()} of {type(component).__name__} "
                             f"'{component.full_name()}' is not connected")


# --- partial models -----------------------------------------------------------------------------
class PartialOneFrame_a(Component):
    """A component with one frame connector frame_a (and the World, see find_world)."""
    frame_a = Frame_a()

    @property
    def world(self):
        return find_world(self)


class PartialOneFrame_b(Component):
    """A component with one frame connector frame_b (and the World, see find_world)."""
    frame_b = Frame_b()

    @property
    def world(self):
        return find_world(self)


class PartialTwoFrames(Component):
    """A component with two frame connectors frame_a and frame_b (and the World)."""
    frame_a = Frame_a()
    frame_b = Frame_b()

    @property
    def world(self):
        return find_world(self)


class PartialElementaryJoint(PartialTwoFrames):
    """Base of elementary joints: two frames and Connections.branch(frame_a.R, frame_b.R)
    (the joint computes one orientation from the other)."""

    def build(self):
        super().build()
        branch(self.frame_a.R, self.frame_b.R)


class PartialCutForceBaseSensor(PartialTwoFrames):
    """Two rigidly connected frames: frame_a.r_0 = frame_b.r_0, frame_a.R = frame_b.R,
    0 = frame_a.f + frame_b.f, 0 = frame_a.t + frame_b.t."""

    def build(self):
        super().build()
        branch(self.frame_a.R, self.frame_b.R)

    def equations(self):
        return super().equations() + [
            self.frame_a.r_0 == self.frame_b.r_0,
            frame_equations(self.frame_b, self.frame_a.R),
            0 == self.frame_a.f + self.frame_b.f,
            0 == self.frame_a.t + self.frame_b.t]


__all__ = ["AxisParameter", "axis_value", "unit_axis", "ZeroFolding", "Frame", "Frame_a",
           "Frame_b", "Frame_resolve", "ConditionalFrameResolve", "find_world", "cardinality",
           "frame_equations", "assert_connected", "PartialOneFrame_a", "PartialOneFrame_b",
           "PartialTwoFrames", "PartialElementaryJoint", "PartialCutForceBaseSensor"]
