"""Over-determined connectors (Modelica's Connections.*): roots, branches, loop cutting.

The record is a test-only planar rotation (cos c, sin s: two potentials, one degree of
freedom) with equality_constraint(a, b) = sin(angle_a - angle_b); see components.py.
"""
import casadi as ca
import numpy as np
import pytest

from acausal import Component, Model, ModelError, Parameter, Variable, connect
from acausal.lang import is_root, potential_root
from acausal.compiler.pipeline import compile_model
from acausal.simulate import simulate

from .components import Rot2, Rot2List, rotation_components

PHI0, A1, A2 = 0.3, 0.4, 1.1


def ring_model(lib):
    class Ring(Model):
        """world -> rot1 -> rot2 (mounted backwards) -> joint -> back to rot1.frame_a.

        Angles: rot1.frame_b = phi0 + a1, rot2.frame_a = phi0 + a1 - a2; the loop closes
        through the free joint, so joint.phi = a2 - a1."""

        def build(self):
            self.world = lib.RotRoot(phi0=PHI0)
            self.rot1 = lib.Rotate(angle=A1)
            self.rot2 = lib.Rotate(angle=A2)
            self.joint = lib.Joint(phi={"start": 0.5})
            connect(self.world.frame_b, self.rot1.frame_a)
            connect(self.rot1.frame_b, self.rot2.frame_b)
            connect(self.rot2.frame_a, self.joint.frame_a)
            connect(self.joint.frame_b, self.rot1.frame_a)
    return Ring


@pytest.fixture(scope="module")
def ring():
    compiled = compile_model(ring_model(rotation_components(Rot2)))
    return compiled, simulate(compiled, stop_time=0.1)


def test_ring_has_one_root_and_exactly_one_cut(ring):
    compiled, _ = ring
    graph = compiled.flat.graph
    assert len(graph.nodes) == 7
    assert graph.roots == ["world.frame_b.R"]
    assert len(graph.cuts) == 1, [str(c) for c in graph.cuts]
    cut = graph.cuts[0]
    # the cut is one of the three connections of the loop, never a branch or the root edge
    loop = {frozenset(p) for p in [("rot1.frame_b.R", "rot2.frame_b.R"),
                                   ("rot2.frame_a.R", "joint.frame_a.R"),
                                   ("joint.frame_b.R", "rot1.frame_a.R")]}
    assert frozenset((cut.a, cut.b)) in loop, str(cut)
    report = compiled.report()
    assert f"loop cut at connect({cut.a}, {cut.b})" in report, report
    # the cut connection contributes the equality-constraint residue, not two equalities
    residues = [e for e in compiled.flat.equations if e.kind == "loop-residue"]
    assert len(residues) == 1
    assert "equalityConstraint" in residues[0].text


def test_rooted_chooses_the_equation_direction(ring):
    compiled, _ = ring
    root = compiled.tree.root
    graph = compiled.flat.graph
    # rot1 sees the root through frame_a; rot2 is mounted backwards (frame_b towards the
    # root); the joint's frame_b is connected to rot1.frame_a, next to the root
    assert root.rot1._direction == "a->b"
    assert root.rot2._direction == "b->a"
    assert root.joint._direction == "b->a"
    assert graph.depth["rot1.frame_a.R"] < graph.depth["rot1.frame_b.R"]
    assert graph.depth["rot2.frame_b.R"] < graph.depth["rot2.frame_a.R"]


def test_ring_gives_the_right_rotations(ring):
    _, res = ring
    assert res.status == "ok"
    expect = {"world.frame_b.R": PHI0, "rot1.frame_a.R": PHI0,
              "rot1.frame_b.R": PHI0 + A1, "rot2.frame_b.R": PHI0 + A1,
              "rot2.frame_a.R": PHI0 + A1 - A2, "joint.frame_a.R": PHI0 + A1 - A2,
              "joint.frame_b.R": PHI0}
    for name, ang in expect.items():
        np.testing.assert_allclose(res[name + ".c"], np.cos(ang), rtol=0, atol=1e-12,
                                   err_msg=name)
        np.testing.assert_allclose(res[name + ".s"], np.sin(ang), rtol=0, atol=1e-12,
                                   err_msg=name)
    # the loop is closed by the free joint's angle
    np.testing.assert_allclose(res["joint.phi"], A2 - A1, rtol=0, atol=1e-12)
    for name in res.names:
        if name.endswith(".tau"):
            np.testing.assert_allclose(res[name], 0.0, atol=1e-12, err_msg=name)


def test_a_tree_without_loop_has_no_cut():
    lib = rotation_components(Rot2)

    class Chain(Model):
        def build(self):
            self.world = lib.RotRoot(phi0=PHI0)
            self.rot1 = lib.Rotate(angle=A1)
            self.rot2 = lib.Rotate(angle=A2)
            connect(self.world.frame_b, self.rot1.frame_a)
            connect(self.rot2.frame_b, self.rot1.frame_b)

    compiled = compile_model(Chain)
    assert compiled.flat.graph.cuts == []
    assert "loop cut" not in compiled.report()
    assert compiled.tree.root.rot2._direction == "b->a"
    res = simulate(compiled, stop_time=0.1)
    np.testing.assert_allclose(res["rot2.frame_a.R.s"], np.sin(PHI0 + A1 - A2), atol=1e-12)


def test_equality_constraint_may_return_a_list():
    compiled = compile_model(ring_model(rotation_components(Rot2List)))
    assert len(compiled.flat.graph.cuts) == 1
    res = simulate(compiled, stop_time=0.1)
    np.testing.assert_allclose(res["joint.phi"], A2 - A1, atol=1e-12)


def anchor_class(lib):
    class Anchor(Component):
        """May become the root (potential_root with a priority). As root it fixes its frame
        at the angle phi0 and takes the reaction torque; otherwise it reads the angle from
        its frame and transmits no torque."""
        phi0 = Parameter(0.0)
        prio = Parameter(0, structural=True)
        frame = lib.Frame()
        ang = Variable()

        def build(self):
            potential_root(self.frame.R, self.prio)

        def equations(self):
            R = self.frame.R
            if is_root(R):
                object.__setattr__(self, "_root", True)
                return [R.c == ca.cos(self.phi0), R.s == ca.sin(self.phi0),
                        self.ang == self.phi0]
            object.__setattr__(self, "_root", False)
            return [self.ang == ca.atan2(R.s, R.c), self.frame.tau == 0]
    return Anchor


@pytest.mark.parametrize("prio_a, prio_b", [(2, 1), (1, 2)])
def test_potential_root_with_the_lowest_priority_becomes_the_root(prio_a, prio_b):
    lib = rotation_components(Rot2)
    Anchor = anchor_class(lib)

    class TwoAnchors(Model):
        def build(self):
            self.a = Anchor(phi0=0.1, prio=prio_a)
            self.rot = lib.Rotate(angle=0.5)
            self.b = Anchor(phi0=0.7, prio=prio_b)
            connect(self.a.frame, self.rot.frame_a)
            connect(self.rot.frame_b, self.b.frame)

    compiled = compile_model(TwoAnchors)
    root = compiled.tree.root
    res = simulate(compiled, stop_time=0.1)
    if prio_b < prio_a:
        assert compiled.flat.graph.roots == ["b.frame.R"]
        assert root.b._root and not root.a._root
        assert root.rot._direction == "b->a"
        np.testing.assert_allclose(res["a.ang"], 0.7 - 0.5, atol=1e-12)
        np.testing.assert_allclose(res["b.ang"], 0.7, atol=1e-12)
    else:
        assert compiled.flat.graph.roots == ["a.frame.R"]
        assert root.a._root and not root.b._root
        assert root.rot._direction == "a->b"
        np.testing.assert_allclose(res["b.ang"], 0.1 + 0.5, atol=1e-12)
    assert compiled.flat.graph.cuts == []


def test_records_without_a_root_are_an_error():
    lib = rotation_components(Rot2)

    class Rootless(Model):
        def build(self):
            self.r1 = lib.Rotate(angle=0.5)
            self.r2 = lib.Rotate(angle=0.5)
            connect(self.r1.frame_b, self.r2.frame_a)

    with pytest.raises(ModelError, match=r"without a root.*r1\.frame_b\.R"):
        compile_model(Rootless)
