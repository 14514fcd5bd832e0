"""Modelica's nominal attribute sets a variable's absolute tolerance (rtol * |nominal|), and
a modifier reaches a sub-component that the enclosing component creates in build()."""
import math

import numpy as np
import pytest

from acausal import (Component, Experiment, IntegerParameter, Model, ModelError, Parameter,
                     Variable, der)
from acausal.compiler.pipeline import compile_model
from acausal.simulate import simulate
from acausal.solver.simulate import Simulator


class Decay(Component):
    k = Parameter(1.0)
    x = Variable(1.0, fixed=True)

    def equations(self):
        return [der(self.x) == -self.k * self.x]


class Holder(Component):
    """Creates its Decay in build(): modifiers for 'inner' come from outside."""

    def build(self):
        self.inner = Decay()


class Big(Model):
    """(IDAS takes per-variable absolute tolerances; CasADi's CVODES a scalar only.)"""
    experiment = Experiment(stop_time=1.0, interval=0.01, tolerance=1e-6, solver="idas")

    def build(self):
        self.holder = Holder(inner={"x": {"start": 1e6, "nominal": 1e6}, "k": 2.0})
        self.plain = Decay(x={"start": 1e6})


def test_modifier_reaches_a_component_created_in_build():
    res = simulate(Big)
    assert res["holder.inner.x"][-1] == pytest.approx(1e6 * math.exp(-2.0), rel=1e-5)


def test_unknown_nested_modifier_names_the_component():
    class Bad(Model):
        def build(self):
            self.holder = Holder(inner={"y": {"start": 1.0}})
    with pytest.raises(ModelError, match=r"Decay 'holder.inner' has no parameter or variable 'y'"):
        compile_model(Bad)


def test_nominal_scales_the_absolute_tolerance():
    """tol * |nominal| for the variable with a nominal value, tol * 1e-2 for the others."""
    compiled = compile_model(Big)
    sim = Simulator(compiled)
    atol = dict(zip(compiled.emitted.x_names, sim._absolute_tolerances(1e-6)))
    assert atol["holder.inner.x"] == pytest.approx(1.0)
    assert atol["plain.x"] == pytest.approx(1e-8)
    res = simulate(compiled)
    assert np.max(np.abs(res["plain.x"] - 1e6 * np.exp(-res.time))) < 1.0


class HolderWithStart(Component):
    """Creates its Decay in build() with a start value of its own."""

    def build(self):
        self.inner = Decay(x={"start": 5.0})


def test_outer_modifiers_merge_attribute_by_attribute():
    class Merged(Model):
        experiment = Experiment(stop_time=0.1, interval=0.01, solver="idas")

        def build(self):
            self.holder = HolderWithStart(inner={"x": {"nominal": 10.0}})
    compiled = compile_model(Merged)
    x = compiled.flat.variables["holder.inner.x"]
    assert x.start == 5.0 and x.nominal == 10.0


def test_a_plain_value_for_a_sub_component_is_an_error():
    class Wrong(Model):
        def build(self):
            self.holder = Holder(inner=3.0)
    with pytest.raises(ModelError, match=r"the modifier inner=3.0 is for the sub-component "
                                         r"inner \(Decay\)"):
        compile_model(Wrong)


class Sized(Component):
    """n states x[i] (a structural n), der(x[i]) = -k x[i]."""
    n = IntegerParameter(2)
    k = Parameter(1.0)

    def build(self):
        self.x = Variable(shape=(self.n,), start=1.0, fixed=True)

    def equations(self):
        return [der(self.x[i]) == -self.k * self.x[i] for i in range(self.n)]


class Row(Component):
    """A list of three Sized created in build(), each sized by the row's own width."""
    width = IntegerParameter(3)

    def build(self):
        self.cells = [Sized(n=self.width, k=float(i + 1), x={"start": 2.0}) for i in range(3)]


class Shelf(Component):
    """A Row created in build() with a width of its own."""

    def build(self):
        self.row = Row(width=2)


def _compiled(**modifiers):
    class Store(Model):
        def build(self):
            self.shelf = Shelf(**modifiers)
    return compile_model(Store)


def _states(compiled, cell):
    return [n for n in compiled.flat.variables if n.startswith(f"shelf.row.cells[{cell}].x[")]


def test_modifiers_reach_elements_of_a_list_created_in_build():
    """An element is named cells[i] (1-based), as in its full name: its modifier is merged
    attribute by attribute with what build() gives it; the other elements are unchanged."""
    compiled = _compiled(row={"cells[2]": {"n": 4, "x": {"nominal": 10.0}, "k": 0.5}})
    assert len(_states(compiled, 1)) == 2 and len(_states(compiled, 3)) == 2
    assert len(_states(compiled, 2)) == 4
    x = compiled.flat.variables["shelf.row.cells[2].x[4]"]
    assert x.start == 2.0 and x.nominal == 10.0
    assert compiled.tree.values["shelf.row.cells[2].k"] == 0.5
    assert compiled.tree.values["shelf.row.cells[3].k"] == 3.0


def test_outer_modifier_wins_over_a_value_build_computes_from_the_parent():
    """build() gives every cell n = width; a modifier of the enclosing component for one cell
    wins over it (Modelica: the outer modification overrides the declaration's), while the
    parent's own parameter still sizes the others."""
    compiled = _compiled(row={"width": 4, "cells[1]": {"n": 1}})
    assert [len(_states(compiled, i)) for i in (1, 2, 3)] == [1, 4, 4]
    assert compiled.tree.root.shelf.row.width == 4


def test_a_modifier_for_a_whole_list_is_an_error():
    with pytest.raises(ModelError, match=r"Row 'shelf.row': the modifier cells=\{'k': 2.0\} is "
                                         r"for the list cells of 3 components; give each "
                                         r"element its own, e.g. \*\*\{'cells\[1\]'"):
        _compiled(row={"cells": {"k": 2.0}})


def test_a_misspelt_element_names_the_component():
    with pytest.raises(ModelError, match=r"Row 'shelf.row' has no parameter or variable "
                                         r"'cells\[4\]'"):
        _compiled(row={"cells[4]": {"n": 1}})


class Cupboard(Model):
    """A class-level Shelf declared with a modifier for a cell of its row."""
    shelf = Shelf(row={"cells[1]": {"x": {"nominal": 3.0}}})


def test_class_level_declaration_merges_outer_modifiers_attribute_by_attribute():
    """The model's modifier for the class-level shelf adds to what the declaration says
    about the same cell (it does not replace the declaration's dict)."""
    compiled = compile_model(Cupboard(shelf={"row": {"cells[1]": {"n": 3}}}))
    x = compiled.flat.variables["shelf.row.cells[1].x[3]"]
    assert x.nominal == 3.0 and x.start == 2.0


def test_a_plain_value_for_a_class_level_sub_component_is_an_error():
    with pytest.raises(ModelError, match=r"the modifier shelf=2 is for the sub-component shelf "
                                         r"\(Shelf\)"):
        compile_model(Cupboard(shelf=2))
