"""simulate(..., variable_filter=...): only the matching variables, computed right however the
filters of a reused compiled model alternate; a bad expression is an error every time."""
import re

import casadi as ca
import numpy as np
import pytest

from acausal import Experiment, Model, Variable, der
from acausal.compiler.pipeline import compile_model
from acausal.simulate import simulate


class Signals(Model):
    experiment = Experiment(stop_time=1.0, interval=0.1)
    x = Variable(1.0, fixed=True)
    a = Variable()
    b = Variable()
    c = Variable()

    def equations(self):
        return [der(self.x) == -self.x, self.a == ca.sin(self.x),
                self.b == ca.cos(self.x) + 3, self.c == ca.exp(self.x) * self.x]


def test_alternating_filters_give_the_right_columns():
    compiled = compile_model(Signals)
    full = simulate(compiled)
    x = np.exp(-full.time)
    assert np.allclose(full["c"], np.exp(x) * x, rtol=1e-5)
    filters = ["^a$", "^b$", "^c$", "^(a|c)$", "^x$"]
    for i in range(60):
        f = filters[i % len(filters)]
        res = simulate(compiled, variable_filter=f)
        assert res.names == [n for n in full.names if re.search(f, n)]
        for n in res.names:
            np.testing.assert_array_equal(res[n], full[n])


def test_a_bad_filter_is_an_error_every_time():
    compiled = compile_model(Signals)
    simulate(compiled, variable_filter="^x$")
    for _ in range(2):
        with pytest.raises(re.error):
            simulate(compiled, variable_filter="(unclosed")
    assert simulate(compiled, variable_filter="^a$").names == ["a"]
