"""CombiTimeTable.timeEvents (MSL 4.0.0 Types.TimeEvents): Always stops at every breakpoint;
AtDiscontinuities only at jumps and NoTimeEvents never, the pieces being evaluated inside the
integrator. The three agree on a dynamic system driven by the table."""
import numpy as np
import pytest

from acausal import Experiment, Model, connect
from acausal.library.blocks.continuous import FirstOrder
from acausal.library.blocks.sources import CombiTimeTable
from acausal.simulate import simulate

# a densely sampled sine (kinks at every row) followed by a jump at t = 2
T = np.linspace(0.0, 2.0, 81)
TABLE = np.vstack([np.column_stack([T, np.sin(3.0 * T)]), [[2.0, 5.0], [3.0, 5.0]]])


def _model(time_events, smoothness="LinearSegments"):
    class Driven(Model):
        experiment = Experiment(stop_time=3.0, interval=0.01, tolerance=1e-8)

        def build(self):
            self.table = CombiTimeTable(table=TABLE, smoothness=smoothness,
                                        extrapolation="HoldLastPoint", timeEvents=time_events)
            self.lag = FirstOrder(T=0.2, k=1.0, initType="InitialOutput", y_start=0.0)
            connect(self.table.y[0], self.lag.u)
    return Driven


@pytest.fixture(scope="module")
def runs():
    return {mode: simulate(_model(mode)) for mode in ("Always", "AtDiscontinuities",
                                                      "NoTimeEvents")}


def test_always_stops_at_every_breakpoint(runs):
    times = [t for t, kind in runs["Always"].events if kind == "time event"]
    assert len(times) >= 80


def test_at_discontinuities_stops_only_at_the_jump(runs):
    times = [t for t, kind in runs["AtDiscontinuities"].events if kind == "time event"]
    assert times == [pytest.approx(2.0, abs=1e-12)]
    assert not [t for t, kind in runs["NoTimeEvents"].events if kind == "time event"]


def test_the_table_output_is_exact_at_output_points(runs):
    """y of the table is the interpolated table at every output point in every mode."""
    for res in runs.values():
        t = res.time
        before = t < 2.0 - 1e-9
        assert np.allclose(res["table.y[1]"][before], np.interp(t[before], T, np.sin(3 * T)),
                           atol=1e-12)
        assert np.allclose(res["table.y[1]"][t > 2.0 + 1e-9], 5.0, atol=1e-12)


def test_modes_agree_on_the_driven_lag(runs):
    """The first-order lag driven by the table: the three modes agree within the
    integration tolerance (NoTimeEvents integrates over the jump under error control)."""
    grid = np.linspace(0.0, 3.0, 301)

    def lag(mode):            # (event instants add rows: compare on the output grid)
        return np.interp(grid, runs[mode].time, runs[mode]["lag.y"])
    assert np.max(np.abs(lag("AtDiscontinuities") - lag("Always"))) < 1e-6
    assert np.max(np.abs(lag("NoTimeEvents") - lag("Always"))) < 1e-4


@pytest.mark.parametrize("options", [
    dict(extrapolation="HoldLastPoint"),
    dict(extrapolation="LastTwoPoints", startTime=0.5, offset=1.0),
    dict(extrapolation="Periodic", smoothness="ConstantSegments"),
    dict(extrapolation="Periodic", smoothness="ContinuousDerivative", timeScale=2.0,
         shiftTime=0.3)], ids=["hold", "start-offset", "periodic-constant", "periodic-akima"])
def test_pieces_are_the_pieces_of_piece(options):
    """TimeTable.pieces (all at once, for the integrator) gives at every time the polynomial
    TimeTable.piece gives there, and flags the jumps."""
    from acausal.library.blocks.tables.interpolation import TimeTable
    table = TimeTable(TABLE, **options)
    starts, origins, coefs, jumps = table.pieces(0.0, 12.0)
    powers = np.arange(4.0)
    times = np.concatenate([np.random.default_rng(1).uniform(0.0, 12.0, 300), starts])
    for t in times:
        k = np.searchsorted(starts, t, side="right") - 1
        origin, coef, _ = table.piece(t)
        assert np.allclose(coefs[k] @ ((t - origins[k]) ** powers),
                           coef @ ((t - origin) ** powers), rtol=0, atol=1e-13)
    value = lambda k, t: coefs[k] @ ((t - origins[k]) ** powers)  # noqa: E731
    for k in range(1, len(starts)):
        stepped = not np.allclose(value(k - 1, starts[k]), value(k, starts[k]), atol=1e-12)
        assert jumps[k] == stepped
