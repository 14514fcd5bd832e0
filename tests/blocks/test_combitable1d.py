"""CombiTable1Ds / CombiTable1Dv (library/blocks/tables): the SX look-up against
Table1D.evaluate (the numerical reference of the table semantics) and np.interp, in
simulations and directly; no events; exact derivatives; range asserts; tables on file."""
import casadi as ca
import numpy as np
import pytest

from acausal import Experiment, Model, ParameterError, RealOutput, connect, der, time
from acausal.lang.expressions import SymbolTable, active_table
from acausal.library.blocks import sources
from acausal.library.blocks.sources import RealExpression
from acausal.library.blocks.tables import (CombiTable1Ds, CombiTable1Dv, CombiTimeTable,
                                           table_expression)
from acausal.library.blocks.tables.interpolation import EXTRAPOLATION, SMOOTHNESS, Table1D
from acausal.library.blocks.tables.table_data import write_modelica_text_table
from acausal.simulate import SimulationError, simulate

TABLE = [[-1.0, 0.0, 1.0], [0.0, 2.0, 0.0], [0.5, 3.0, 5.0], [2.0, 1.0, 1.0],
         [3.0, 1.5, -2.0]]
U = np.concatenate([np.linspace(-4.0, 7.0, 221), [row[0] for row in TABLE],
                    [-1 - 1e-12, 3 + 1e-12, 3 - 1e-12]])


def sx_values(table: Table1D, u):
    """table_expression evaluated numerically through a CasADi Function of u."""
    s = ca.SX.sym("u")
    with active_table(SymbolTable()):
        expr = ca.vertcat(*[table_expression(table, s, j) for j in range(table.ncols)])
    f = ca.Function("f", [s], [expr])
    return np.array(f.map(len(u))(ca.DM(u).T)).T


@pytest.mark.parametrize("smoothness", SMOOTHNESS)
@pytest.mark.parametrize("extrapolation", [e for e in EXTRAPOLATION
                                           if e != "NoExtrapolation"])
def test_expression_equals_table1d(smoothness, extrapolation):
    tab = Table1D(TABLE, smoothness=smoothness, extrapolation=extrapolation)
    np.testing.assert_allclose(sx_values(tab, U), tab.evaluate(U), rtol=1e-13, atol=1e-13)


def test_no_extrapolation_inside_the_table():
    tab = Table1D(TABLE, smoothness="ContinuousDerivative", extrapolation="NoExtrapolation")
    inside = U[(U >= -1) & (U <= 3)]
    np.testing.assert_allclose(sx_values(tab, inside), tab.evaluate(inside), atol=1e-13)


def test_linear_segments_are_np_interp_inside_and_extrapolate_linearly():
    tab = Table1D(TABLE, columns=[3])
    x, y = np.array(TABLE)[:, 0], np.array(TABLE)[:, 2]
    inside = U[(U >= -1) & (U <= 3)]
    np.testing.assert_allclose(sx_values(tab, inside)[:, 0], np.interp(inside, x, y),
                               atol=1e-14)
    # LastTwoPoints: the first/last segment extended
    assert sx_values(tab, [-3.0])[0, 0] == pytest.approx(1 + (0 - 1) / 1 * (-2))
    assert sx_values(tab, [5.0])[0, 0] == pytest.approx(-2 + (-2 - 1) / 1 * 2)
    hold = Table1D(TABLE, columns=[3], extrapolation="HoldLastPoint")
    np.testing.assert_allclose(sx_values(hold, [-3.0, 5.0])[:, 0], [1.0, -2.0])


def test_periodic_repeats_the_table():
    tab = Table1D(TABLE, smoothness="MonotoneContinuousDerivative2", extrapolation="Periodic")
    inside = np.linspace(-1, 3, 57)
    for k in (-2, -1, 1, 3):
        np.testing.assert_allclose(sx_values(tab, inside[1:-1] + 4 * k),
                                   sx_values(tab, inside[1:-1]), atol=1e-12)


def test_single_row_table_is_constant():
    tab = Table1D([[1.0, 2.0, -3.0]])
    np.testing.assert_allclose(sx_values(tab, [-5.0, 1.0, 9.0]), [[2, -3]] * 3)


# --- blocks in models ----------------------------------------------------------------------------
class TimeInput(Model):
    """u = 2*time - 3 sweeps the table (and beyond) in 4 s; y[2] feeds a derivative."""
    experiment = Experiment(stop_time=4.0, interval=0.01)
    smoothness = "ContinuousDerivative"
    extrapolation = "LastTwoPoints"
    u0 = 3.0

    def build(self):
        self.input = RealExpression(y=2 * time - self.u0)
        self.combiTable1Ds = CombiTable1Ds(table=TABLE, smoothness=self.smoothness,
                                           extrapolation=self.extrapolation)
        self.dy = RealOutput()
        connect(self.input.y, self.combiTable1Ds.u)

    def equations(self):
        return [self.dy == der(self.combiTable1Ds.y[1])]


def test_block_output_dimensions_and_values():
    res = simulate(TimeInput)
    tab = Table1D(TABLE, smoothness="ContinuousDerivative")
    u = 2 * res.time - 3
    np.testing.assert_allclose(res["combiTable1Ds.u"], u, atol=1e-12)
    for j in (1, 2):
        np.testing.assert_allclose(res[f"combiTable1Ds.y[{j}]"], tab.evaluate(u)[:, j - 1],
                                   atol=1e-10)
    assert res["combiTable1Ds.u_min"][0] == -1 and res["combiTable1Ds.u_max"][0] == 3


def test_a_look_up_generates_no_events():
    res = simulate(TimeInput)
    assert res.events == []


def test_derivative_of_the_output_is_the_table_slope():
    res = simulate(TimeInput)
    tab = Table1D(TABLE, smoothness="ContinuousDerivative")
    u = 2 * res.time - 3
    off = np.all(np.abs(u[:, None] - np.array(TABLE)[:, 0][None, :]) > 1e-6, axis=1)
    np.testing.assert_allclose(res["dy"][off], 2 * tab.evaluate(u[off], derivative=1)[:, 1],
                               rtol=1e-9, atol=1e-9)


def test_no_extrapolation_stops_the_run_when_u_leaves_the_table():
    model = type("Outside", (TimeInput,), {"extrapolation": "NoExtrapolation", "u0": 1.0})
    with pytest.raises(SimulationError, match="Extrapolation error") as err:
        simulate(model)
    # u = 2 t - 1 starts at u_min = -1 and passes u_max = 3 at t = 2: the run ends there
    res = err.value.result
    assert 2.0 <= res.time[-1] <= 2.02
    assert np.all(res["combiTable1Ds.u"][:-1] <= 3.0)


def test_verbose_extrapolation_warns_and_goes_on():
    class Warned(TimeInput):
        def build(self):
            self.input = RealExpression(y=2 * time - 3)
            self.combiTable1Ds = CombiTable1Ds(table=TABLE, verboseExtrapolation=True)
            self.dy = RealOutput()
            connect(self.input.y, self.combiTable1Ds.u)

    res = simulate(Warned)
    assert res.status == "ok" and "Extrapolation warning" in res.message


class Vector(Model):
    """CombiTable1Dv: y[i] = f_i(u[i]) with different inputs per column."""
    experiment = Experiment(stop_time=1.0, interval=0.05)

    def build(self):
        self.u1 = RealExpression(y=4 * time - 1)
        self.u2 = RealExpression(y=3 - 4 * time)
        self.table = CombiTable1Dv(table=TABLE, columns=[3, 2],
                                   smoothness="MonotoneContinuousDerivative1")
        connect(self.u1.y, self.table.u[0])
        connect(self.u2.y, self.table.u[1])


def test_combitable1dv_maps_each_input_through_its_column():
    res = simulate(Vector)
    tab = Table1D(TABLE, columns=[3, 2], smoothness="MonotoneContinuousDerivative1")
    np.testing.assert_allclose(res["table.y[1]"], tab.evaluate(4 * res.time - 1)[:, 0],
                               atol=1e-10)
    np.testing.assert_allclose(res["table.y[2]"], tab.evaluate(3 - 4 * res.time)[:, 1],
                               atol=1e-10)


def test_table_on_file(tmp_path):
    path = tmp_path / "tab.txt"
    write_modelica_text_table(path, {"tab1": np.array(TABLE)})

    class OnFile(Model):
        experiment = TimeInput.experiment

        def build(self):
            self.input = RealExpression(y=2 * time - 3)
            self.combiTable1Ds = CombiTable1Ds(tableOnFile=True, fileName=str(path),
                                               tableName="tab1", columns=[2])
            connect(self.input.y, self.combiTable1Ds.u)

    res = simulate(OnFile)
    u = 2 * res.time - 3
    y = res["combiTable1Ds.y[1]"]
    np.testing.assert_allclose(y, Table1D(TABLE, columns=[2]).evaluate(u)[:, 0], atol=1e-12)
    inside = (u >= -1) & (u <= 3)
    np.testing.assert_allclose(y[inside], np.interp(u[inside], np.array(TABLE)[:, 0],
                                                    np.array(TABLE)[:, 1]), atol=1e-12)


@pytest.mark.parametrize("kwargs, problem", [
    (dict(table=[[0, 1], [0, 2]]), "strictly increasing"),
    (dict(table=[[0, 1], [1, 2]], columns=[3]), "out of range"),
    (dict(table=[[0, 1], [1, 2]], smoothness="Wiggly"), "smoothness"),
    (dict(table=None), "table"),
])
def test_bad_tables_are_parameter_errors(kwargs, problem):
    class Bad(Model):
        experiment = Experiment(stop_time=1.0)

        def build(self):
            self.t = CombiTable1Ds(**kwargs)
            self.c = sources.Constant(k=0.5)
            connect(self.c.y, self.t.u)

    with pytest.raises(ParameterError, match=problem):
        simulate(Bad)


def test_combitimetable_is_re_exported():
    assert CombiTimeTable is sources.CombiTimeTable
