"""Shared by test_rotational.py and test_translational.py: a model made of the components it
is given, and the check that a bad parameter value is reported with its component."""
from __future__ import annotations

import pytest

from acausal import Model, ParameterError
from acausal.simulate import simulate


class Misconfigured(Model):
    """A model of the (unconnected) components ``name=(class, modifiers)`` it is given."""

    def __init__(self, **mods):
        super().__init__()
        object.__setattr__(self, "_mods", mods)

    def build(self):
        for name, (cls, kw) in self._mods.items():
            setattr(self, name, cls(**kw))


def assert_names_the_component(name, cls, kw, parameter):
    """Simulating a model with the component ``name = cls(**kw)`` raises ParameterError for
    the full parameter name `parameter`, and the message names the component and its class."""
    with pytest.raises(ParameterError) as err:
        simulate(Misconfigured(**{name: (cls, kw)}))
    assert err.value.parameter == parameter
    assert f"'{name}'" in str(err.value) and cls.__name__ in str(err.value)
