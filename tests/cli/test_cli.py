"""The ``acausal`` command line: simulate, check, compare, plot; exit codes and messages.

Most tests call ``acausal.cli.main(argv)`` in-process (fast); the ones about what a user sees
in a terminal (no traceback, the console entry, ``python -m acausal``, a run that fails in the
solver) run the command in a subprocess. The models are written into ``tmp_path`` and use
``acausal.lang`` only.
"""
from __future__ import annotations

import os
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from acausal import cli
from acausal.cli import Progress, main, parse_param, split_signals
from acausal.result import Result

REPO = Path(__file__).resolve().parents[2]

# ---------------------------------------------------------------------------------------------
# model files

COMPONENTS = '''
from acausal.lang import (Model, Component, Connector, Experiment, Parameter, IntegerParameter,
                          Potential, Flow, Variable, connect, der, time, when, terminate)


class Pin(Connector):
    v = Potential(unit="V")
    i = Flow(unit="A")


class OnePort(Component):
    p = Pin()
    n = Pin()
    v = Variable(unit="V")
    i = Variable(unit="A")

    def equations(self):
        return [self.v == self.p.v - self.n.v, 0 == self.p.i + self.n.i, self.i == self.p.i]


class Resistor(OnePort):
    R = Parameter(1.0, unit="Ohm", nonzero=True)

    def equations(self):
        return super().equations() + [self.v == self.R * self.i]


class Capacitor(OnePort):
    C = Parameter(1.0, unit="F", min=0)

    def equations(self):
        return super().equations() + [self.i == self.C * der(self.v)]


class ConstantVoltage(OnePort):
    V = Parameter(1.0, unit="V")

    def equations(self):
        return super().equations() + [self.v == self.V]


class Ground(Component):
    p = Pin()

    def equations(self):
        return [self.p.v == 0]
'''

RC = COMPONENTS + '''

class RC(Model):
    """V = 2 V charges C = 0.5 F through R = 1 Ohm: c.v = 2 (1 - exp(-t / (R C)))."""
    experiment = Experiment(stop_time=3.0, interval=0.01, tolerance=1e-8)

    def build(self):
        self.source = ConstantVoltage(V=2.0)
        self.r = Resistor(R=1.0)
        self.c = Capacitor(C=0.5, v={"start": 0.0, "fixed": True})
        self.ground = Ground()
        connect(self.source.p, self.r.p)
        connect(self.r.n, self.c.p)
        connect(self.c.n, self.source.n)
        connect(self.c.n, self.ground.p)
'''

BLOW_UP = '''
from acausal.lang import Model, Variable, Experiment, der


class BlowUp(Model):
    """der(x) = x^2, x(0) = 1: x = 1 / (1 - t) escapes to infinity at t = 1."""
    experiment = Experiment(stop_time=2.0, interval=0.01)
    x = Variable(start=1.0, fixed=True)

    def equations(self):
        return [der(self.x) == self.x ** 2]
'''

TERMINATE = '''
from acausal.lang import Model, Variable, Experiment, der, time, when, terminate


class Stopper(Model):
    experiment = Experiment(stop_time=5.0, interval=0.1)
    x = Variable(start=0.0, fixed=True)

    def equations(self):
        return [der(self.x) == 1.0, when(time >= 1.5, terminate("enough at 1.5"))]
'''

# structural parameters: n sizes a vector, on the model, on class-level sub-components and on
# one created in build() (b: n = m)
DECAY = '''
from acausal.lang import Model, Component, Experiment, Parameter, IntegerParameter, Variable, der


class Decay(Component):
    n = IntegerParameter(2)
    k = Parameter(1.0)

    def build(self):
        self.x = Variable(shape=(self.n,), start=1.0, fixed=True)

    def equations(self):
        return [der(self.x[i]) == -self.k * (i + 1) * self.x[i] for i in range(self.n)]


class Group(Component):
    inner = Decay(n=3, k=2.0)


class Decays(Model):
    experiment = Experiment(stop_time=1.0, interval=0.1)
    m = IntegerParameter(1)
    a = Decay()
    g = Group(inner={"k": 4.0})

    def build(self):
        self.b = Decay(n=self.m)
'''

# structural parameters of components created in build(), down to depth 3 and in a list:
# plant.rack (build) -> rack.bank (build, size=2) -> bank.cell[1..3] (a list, n = bank.size)
NESTED = '''
from acausal.lang import Model, Component, Experiment, Parameter, IntegerParameter, Variable, der


class Cell(Component):
    """n states x[i] = exp(-rate k i t), rate 2 if fast (else 1), 0 if shape is 'flat'."""
    n = IntegerParameter(2)
    fast = Parameter(False)
    shape = Parameter("exp", choices=("exp", "flat"))
    k = Parameter(1.0)

    def build(self):
        self.x = Variable(shape=(self.n,), start=1.0, fixed=True)

    def equations(self):
        rate = (2.0 if self.fast else 1.0) * (0.0 if self.shape == "flat" else 1.0)
        return [der(self.x[i]) == -rate * self.k * (i + 1) * self.x[i] for i in range(self.n)]


class Bank(Component):
    """Three cells created in build(), each sized by the bank's own size, k = 1, 2, 3."""
    size = IntegerParameter(3)

    def build(self):
        self.cell = [Cell(n=self.size, k=float(i + 1)) for i in range(3)]


class Rack(Component):
    def build(self):
        self.bank = Bank(size=2)
        self.spare = Cell(fast=True)


class Plant(Model):
    experiment = Experiment(stop_time=1.0, interval=0.1)

    def build(self):
        self.rack = Rack()
'''

# y is an algebraic iteration variable: an index-1 DAE, for IDAS only
DAE = '''
import casadi as ca
from acausal.lang import Model, Variable, Experiment, der


class Implicit(Model):
    experiment = Experiment(stop_time=1.0, interval=0.1)
    x = Variable(start=1.0, fixed=True)
    y = Variable(start=0.5)

    def equations(self):
        return [der(self.x) == -self.y, self.y + ca.sin(self.y) == self.x]
'''

TWO_MODELS = '''
from acausal.lang import Model, Variable, der


class First(Model):
    x = Variable(start=1.0, fixed=True)

    def equations(self):
        return [der(self.x) == -self.x]


class Second(First):
    pass
'''

NO_MODEL = '''
from acausal.lang import Component, Variable


class NotAModel(Component):
    x = Variable()
'''

SYNTAX_ERROR = '''
from acausal.lang import Model

class Broken(Model):
    def equations(self):
        return [self.x == = 1]
'''

IMPORT_RAISES = '''
from acausal.lang import Model

LIMITS = {"a": 1}
value = LIMITS["b"]
'''

BUILD_RAISES = COMPONENTS + '''

class BadModifier(Model):
    def build(self):
        self.r = Resistor(Rx=10)
        self.g = Ground()
        connect(self.r.p, self.g.p)
        connect(self.r.n, self.g.p)


class BadEquation(Model):
    x = Variable(start=1.0, fixed=True)

    def equations(self):
        return [der(self.x) == self.y]


class Singular(Model):
    x = Variable(start=1.0, fixed=True)
    y = Variable()

    def equations(self):
        return [der(self.x) == -self.x]
'''


@pytest.fixture
def write(tmp_path):
    def _write(name, text):
        path = tmp_path / name
        path.write_text(textwrap.dedent(text))
        return path
    return _write


@pytest.fixture
def run(tmp_path, monkeypatch, capsys):
    """main(argv) in tmp_path; returns (exit code, stdout, stderr)."""
    monkeypatch.chdir(tmp_path)

    def _run(*args):
        code = main([str(a) for a in args])
        out, err = capsys.readouterr()
        return code, out, err
    return _run


def run_subprocess(cwd, *args, module="acausal.cli", timeout=240):
    env = dict(os.environ)
    env.pop("DISPLAY", None)
    env.pop("WAYLAND_DISPLAY", None)
    env["MPLBACKEND"] = "Agg"
    p = subprocess.run([sys.executable, "-m", module, *map(str, args)], cwd=cwd, env=env,
                       capture_output=True, text=True, timeout=timeout)
    return p.returncode, p.stdout, p.stderr


def rc_voltage(t, R=1.0, C=0.5, V=2.0):
    return V * (1.0 - np.exp(-np.asarray(t) / (R * C)))


def assert_bad_input(code, err, *fragments):
    assert code == 2, err
    assert err.startswith("error:"), err
    assert "Traceback" not in err
    for f in fragments:
        assert f in err, f"{f!r} not in {err!r}"


# ---------------------------------------------------------------------------------------------
# simulate

def test_simulate_rc_writes_csv_matching_the_analytic_solution(write, run, tmp_path):
    write("rc.py", RC)
    code, out, err = run("simulate", "rc.py")
    assert code == 0, err
    res = Result.read(tmp_path / "RC.csv")                   # default: MODELNAME.csv here
    assert len(res) == 301 and res.time[-1] == pytest.approx(3.0)
    np.testing.assert_allclose(res["c.v"], rc_voltage(res.time), atol=1e-5)
    np.testing.assert_allclose(res["r.i"], 2.0 - res["c.v"], atol=1e-9)
    # the summary line: file, rows, columns, status, wall time
    line = out.strip()
    assert len(line.splitlines()) == 1
    assert line.startswith("RC.csv: 301 rows, ") and "status ok" in line and "wall time" in line
    assert f"{1 + len(res.names)} columns" in line
    assert "Traceback" not in err


def test_simulate_experiment_flags_override_the_model(write, run, tmp_path):
    write("rc.py", RC)
    code, out, err = run("simulate", "rc.py", "--start-time", "0", "--stop-time", "1.5",
                         "--interval", "0.05", "--tolerance", "1e-7", "--solver", "IDAS",
                         "--output", "short.csv")
    assert code == 0, err
    res = Result.read(tmp_path / "short.csv")
    assert len(res) == 31 and res.time[-1] == pytest.approx(1.5)
    np.testing.assert_allclose(res["c.v"], rc_voltage(res.time), atol=1e-5)
    assert "short.csv: 31 rows" in out


def test_param_changes_the_result(write, run, tmp_path):
    write("rc.py", RC)
    code, _, err = run("simulate", "rc.py", "--param", "r.R=2", "-p", "source.V=3.0",
                       "-o", "p.csv")
    assert code == 0, err
    res = Result.read(tmp_path / "p.csv")
    np.testing.assert_allclose(res["c.v"], rc_voltage(res.time, R=2.0, V=3.0), atol=1e-5)


def test_param_structural_and_list_values(write, run, tmp_path):
    write("decay.py", DECAY)
    code, _, err = run("simulate", "decay.py", "-p", "a.n=3.0", "-p", "a.k=0.5",
                       "-p", "g.inner.n=4", "-p", "m=2", "-o", "d.csv")
    assert code == 0, err
    res = Result.read(tmp_path / "d.csv")
    t = res.time
    for i in range(3):
        np.testing.assert_allclose(res[f"a.x[{i + 1}]"], np.exp(-0.5 * (i + 1) * t), rtol=1e-4)
    assert "a.x[4]" not in res
    # g.inner keeps the modifier declared on g (k = 4) when its n is overridden
    for i in range(4):
        np.testing.assert_allclose(res[f"g.inner.x[{i + 1}]"], np.exp(-4.0 * (i + 1) * t),
                                   rtol=1e-4, atol=1e-6)
    assert "b.x[2]" in res and "b.x[3]" not in res            # m sizes b in build()


def _cell_states(res, cell):
    return [n for n in res.names if n.startswith(f"{cell}.x[")]


def test_param_structural_of_components_created_in_build(write, run, tmp_path):
    """Depth 2 (rack.bank.size, passed on by build() as every cell's n), depth 3 in a list
    (rack.bank.cell[2]: n, a bool, and a Real k in the same command) and rack.spare, whose
    fast=True given by build() is overridden: the outer modifiers win, the other cells keep
    what build() gives them."""
    write("nested.py", NESTED)
    code, _, err = run("simulate", "nested.py", "-o", "default.csv")
    assert code == 0, err
    res = Result.read(tmp_path / "default.csv")
    assert [len(_cell_states(res, f"rack.bank.cell[{i}]")) for i in (1, 2, 3)] == [2, 2, 2]
    code, _, err = run("simulate", "nested.py", "-p", "rack.bank.size=4",
                       "-p", "rack.bank.cell[2].n=1", "-p", "rack.bank.cell[2].fast=true",
                       "-p", "rack.bank.cell[2].k=0.25", "-p", "rack.spare.fast=false",
                       "-o", "n.csv")
    assert code == 0, err
    res = Result.read(tmp_path / "n.csv")
    t = res.time
    assert [len(_cell_states(res, f"rack.bank.cell[{i}]")) for i in (1, 2, 3)] == [4, 1, 4]
    for cell, k in ((1, 1.0), (3, 3.0)):
        for i in range(4):
            np.testing.assert_allclose(res[f"rack.bank.cell[{cell}].x[{i + 1}]"],
                                       np.exp(-k * (i + 1) * t), rtol=1e-4, atol=1e-7)
    np.testing.assert_allclose(res["rack.bank.cell[2].x[1]"], np.exp(-2 * 0.25 * t), rtol=1e-4)
    np.testing.assert_allclose(res["rack.spare.x[2]"], np.exp(-2.0 * t), rtol=1e-4)


def test_param_structural_outer_wins_over_what_build_computes(write, run, tmp_path):
    """build() gives b n = m (Decays) and every cell n = bank.size (Plant): --param for the
    sub-component's own n wins (Modelica's outer modification), whatever the parent's is."""
    write("decay.py", DECAY)
    code, _, err = run("simulate", "decay.py", "-p", "b.n=3", "-o", "b.csv")
    assert code == 0, err
    res = Result.read(tmp_path / "b.csv")
    assert _cell_states(res, "b") == ["b.x[1]", "b.x[2]", "b.x[3]"]          # m = 1
    write("nested.py", NESTED)
    code, _, err = run("simulate", "nested.py", "-p", "rack.bank.cell[3].n=1",
                       "-p", "rack.bank.size=3", "-o", "c.csv")
    assert code == 0, err
    res = Result.read(tmp_path / "c.csv")
    assert [len(_cell_states(res, f"rack.bank.cell[{i}]")) for i in (1, 2, 3)] == [3, 3, 1]


@pytest.mark.parametrize("param, fragments", [
    ("rack.bank.cell[2].nn=3", ["no parameter 'rack.bank.cell[2].nn'",
                                "did you mean rack.bank.cell[2].n"]),
    ("rack.bank.cell[4].n=3", ["no parameter 'rack.bank.cell[4].n'",
                               "did you mean rack.bank.cell[3].n"]),
    ("rack.bank.cell[2].fast='PID'", ["rack.bank.cell[2].fast='PID'", "is False now",
                                      "give true or false"]),
    ("rack.bank.size=2.5", ["rack.bank.size", "give an integer"]),
    ("rack.bank.cell[2].shape='round'", ["rack.bank.cell[2].shape", "must be one of 'exp', "
                                         "'flat'", "--param rack.bank.cell[2].shape=VALUE"]),
])
def test_param_structural_in_build_errors(param, fragments, write, run, tmp_path):
    write("nested.py", NESTED)
    code, _, err = run("simulate", "nested.py", "-p", param)
    assert_bad_input(code, err, *fragments)
    assert len(err.strip().split("\n\n")) == 1                 # one paragraph
    assert not (tmp_path / "Plant.csv").exists()


def test_param_structural_of_an_sp7_axis(run, tmp_path, monkeypatch):
    """SP7: controlUnit (created in build() of SP7) creates the list axis of seven
    DCPositionAxis in its build(). controllerType='PID' for axis[1] gives its position
    controller the derivative part (the Derivative block D and its state D.x); axis[2] keeps
    its PI controller (Dzero, no D); a Real override (Td of axis[1]) in the same command."""
    compiled, original = [], cli.compile_with_overrides

    def recording(model_cls, overrides):
        compiled.append(original(model_cls, overrides))
        return compiled[-1]
    monkeypatch.setattr(cli, "compile_with_overrides", recording)
    code, out, err = run("simulate", REPO / "models" / "sp7.py",
                         "--param", "controlUnit.axis[1].controllerType='PID'",
                         "--param", "controlUnit.axis[1].Td=0.05",
                         "--stop-time", "0.05", "-o", "sp7.csv")
    assert code == 0, err
    assert "status ok" in out
    (model,) = compiled
    pc = "controlUnit.axis[{}].positionController"
    assert f"{pc.format(1)}.D.x" in model.emitted.x_names
    assert f"{pc.format(2)}.D.x" not in model.flat.variables
    assert f"{pc.format(2)}.Dzero.y" in model.flat.variables
    axes = model.tree.root.controlUnit.axis
    assert [a.controllerType for a in axes[:3]] == ["PID", "PI", "PI"]
    assert model.tree.values[f"{pc.format(1)}.D.k"] == pytest.approx(0.05)
    assert model.tree.values["controlUnit.axis[2].Td"] == pytest.approx(0.1)
    res = Result.read(tmp_path / "sp7.csv")
    assert res.time[-1] == pytest.approx(0.05)


def test_param_vector_value(write, run, tmp_path):
    write("decay.py", DECAY)
    write("vec.py", '''
        from acausal.lang import Model, Experiment, Parameter, Variable, der


        class Vec(Model):
            experiment = Experiment(stop_time=1.0, interval=0.5)
            k = Parameter([1.0, 1.0, 1.0])
            x = Variable(shape=(3,), start=1.0, fixed=True)

            def equations(self):
                return [der(self.x[i]) == -self.k[i] * self.x[i] for i in range(3)]
        ''')
    code, _, err = run("simulate", "vec.py", "-p", "k=[1, 2, 3.5]", "-o", "v.csv")
    assert code == 0, err
    res = Result.read(tmp_path / "v.csv")
    for i, k in enumerate((1.0, 2.0, 3.5)):
        np.testing.assert_allclose(res[f"x[{i + 1}]"], np.exp(-k * res.time), rtol=1e-4)
    code, _, err = run("simulate", "vec.py", "-p", "k=[1, 2]", "-o", "v.csv")
    assert_bad_input(code, err, "k", "2 values")


def test_mat_output_readable_by_result_read_and_scipy(write, run, tmp_path):
    scipy_io = pytest.importorskip("scipy.io")
    write("rc.py", RC)
    code, out, err = run("simulate", "rc.py", "--output", "rc.mat")
    assert code == 0, err
    assert out.startswith("rc.mat: 301 rows")
    res = Result.read(tmp_path / "rc.mat")
    np.testing.assert_allclose(res["c.v"], rc_voltage(res.time), atol=1e-5)
    assert res.parameters["r.R"] == 1.0 and res.parameters["c.C"] == 0.5
    m = scipy_io.loadmat(str(tmp_path / "rc.mat"))
    assert {"Aclass", "name", "description", "dataInfo", "data_1", "data_2"} <= set(m)
    # a MAT v4 text matrix comes back as one string per row; binTrans stores a name per column
    rows = [str(r) for r in m["name"]]
    width = max(len(r) for r in rows)
    chars = np.array([list(r.ljust(width)) for r in rows])
    names = ["".join(chars[:, j]).rstrip("\x00 ") for j in range(chars.shape[1])]
    assert names[0] == "time" and "c.v" in names
    data_2 = m["data_2"]
    np.testing.assert_allclose(data_2[0], res.time)


def test_filter_keeps_matching_columns(write, run, tmp_path):
    write("rc.py", RC)
    code, out, err = run("simulate", "rc.py", "--filter", r"^c\.(v|i)$", "-o", "f.csv")
    assert code == 0, err
    header = (tmp_path / "f.csv").read_text().splitlines()[0]
    assert header == '"time","c.v","c.i"'
    assert "3 columns" in out
    code, out, err = run("simulate", "rc.py", "--filter", "nothing_matches", "-o", "g.csv")
    assert code == 0 and "warning:" in err and "matches no variable" in err


def test_quiet_prints_nothing(write, run):
    write("rc.py", RC)
    code, out, err = run("simulate", "rc.py", "--quiet")
    assert code == 0 and out == "" and err == ""


def test_dae_runs_with_idas(write, run, tmp_path):
    write("dae.py", DAE)
    code, out, err = run("simulate", "dae.py")
    assert code == 0, err
    res = Result.read(tmp_path / "Implicit.csv")
    np.testing.assert_allclose(res["y"] + np.sin(res["y"]), res["x"], atol=1e-5)


def test_terminated_run_reports_the_message(write, run, tmp_path):
    write("stop.py", TERMINATE)
    code, out, err = run("simulate", "stop.py")
    assert code == 0, err
    assert "status terminated: enough at 1.5" in out
    res = Result.read(tmp_path / "Stopper.csv")
    assert res.time[-1] == pytest.approx(1.5)


def test_failed_run_writes_the_partial_result_and_exits_1(write, tmp_path):
    write("blow.py", BLOW_UP)
    code, out, err = run_subprocess(tmp_path, "simulate", "blow.py", "-o", "blow.csv")
    assert code == 1, err
    assert err.startswith("note: the solver printed") or err.startswith("error:")
    assert "error: simulation of BlowUp failed" in err
    assert "partial result" in err and "blow.csv" in err
    assert "Traceback" not in err
    assert len(err.splitlines()) < 20                       # SUNDIALS chatter is kept back
    res = Result.read(tmp_path / "blow.csv")
    assert 0.9 <= res.time[-1] < 1.0
    np.testing.assert_allclose(res["x"], 1.0 / (1.0 - res.time), rtol=1e-2)


def test_progress_bar_on_a_terminal_after_a_second():
    class Tty:
        def __init__(self):
            self.text = ""

        def isatty(self):
            return True

        def write(self, s):
            self.text += s

        def flush(self):
            pass

    now = [0.0]
    stream = Tty()
    bar = Progress(0.0, 10.0, stream=stream, clock=lambda: now[0])
    assert bar.enabled
    bar(2.0)
    assert stream.text == ""                                 # quick runs show nothing
    now[0] = 1.5
    bar(5.0)
    assert "50.0%" in stream.text and "t = 5 / 10 s" in stream.text
    now[0] = 1.55
    bar(6.0)
    assert "60.0%" not in stream.text                        # redraws are throttled
    now[0] = 1.56
    bar(10.0)
    assert "100.0%" in stream.text                           # the end is always drawn
    bar.close()
    assert stream.text.endswith("\r\x1b[K")
    silent = Progress(0.0, 1.0, stream=Tty(), enabled=False, clock=lambda: 5.0)
    silent(0.5)
    assert silent.stream.text == ""


def test_no_progress_bar_when_stderr_is_not_a_terminal():
    import io
    bar = Progress(0.0, 1.0, stream=io.StringIO(), clock=lambda: 100.0)
    assert not bar.enabled


# ---------------------------------------------------------------------------------------------
# loading model files

def test_model_file_may_import_its_siblings(write, run, tmp_path):
    write("circuit_parts.py", COMPONENTS)
    write("uses_parts.py", '''
        from circuit_parts import ConstantVoltage, Resistor, Capacitor, Ground
        from acausal.lang import Model, Experiment, connect


        class Charge(Model):
            experiment = Experiment(stop_time=1.0, interval=0.1)

            def build(self):
                self.source = ConstantVoltage(V=2.0)
                self.r = Resistor(R=1.0)
                self.c = Capacitor(C=0.5, v={"start": 0.0, "fixed": True})
                self.ground = Ground()
                connect(self.source.p, self.r.p)
                connect(self.r.n, self.c.p)
                connect(self.c.n, self.source.n)
                connect(self.c.n, self.ground.p)
        ''')
    before = list(sys.path)
    code, out, err = run("simulate", "uses_parts.py")
    assert code == 0, err
    assert sys.path == before                                # the folder is removed again
    res = Result.read(tmp_path / "Charge.csv")
    np.testing.assert_allclose(res["c.v"], rc_voltage(res.time), atol=1e-5)


def test_imported_models_are_not_candidates(write, run, tmp_path):
    write("rc_model.py", RC)
    write("wrapper.py", '''
        from rc_model import RC
        from acausal.lang import Model, Variable, der


        class Own(Model):
            x = Variable(start=1.0, fixed=True)

            def equations(self):
                return [der(self.x) == -self.x]
        ''')
    code, out, err = run("simulate", "wrapper.py", "-q")
    assert code == 0, err
    assert (tmp_path / "Own.csv").exists()
    code, out, err = run("simulate", "wrapper.py", "--model", "RC", "-q")  # by name: allowed
    assert code == 0, err
    assert (tmp_path / "RC.csv").exists()


def test_two_models_need_model_flag(write, run, tmp_path):
    write("two.py", TWO_MODELS)
    code, _, err = run("simulate", "two.py")
    assert_bad_input(code, err, "First", "Second", "--model")
    code, _, err = run("simulate", "two.py", "--model", "Secnd")
    assert_bad_input(code, err, "no model 'Secnd'", "Second", "First")
    code, out, err = run("simulate", "two.py", "--model", "Second", "-q")
    assert code == 0, err
    assert (tmp_path / "Second.csv").exists()


@pytest.mark.parametrize("case", [
    "missing_file", "folder", "no_model", "syntax_error", "import_raises", "unknown_parameter",
    "malformed_parameter", "parameter_without_value", "variable_as_parameter",
    "invalid_parameter_value", "unknown_solver", "negative_interval", "bad_tolerance",
    "stop_before_start", "unwritable_output", "output_folder", "unknown_output_type",
    "bad_filter", "bad_modifier", "bad_equation", "cvodes_for_dae", "structural_type",
    "unknown_option"])
def test_bad_input_gives_one_error_and_exit_2(case, write, run, tmp_path):
    write("rc.py", RC)
    write("none.py", NO_MODEL)
    write("syntax.py", SYNTAX_ERROR)
    write("raises.py", IMPORT_RAISES)
    write("build.py", BUILD_RAISES)
    write("decay.py", DECAY)
    write("dae.py", DAE)
    (tmp_path / "folder").mkdir()
    args, fragments = {
        "missing_file": (["simulate", "nope.py"], ["nope.py", "no such file"]),
        "folder": (["simulate", "folder"], ["folder", "is a folder"]),
        "no_model": (["simulate", "none.py"], ["none.py defines no acausal.Model", "NotAModel"]),
        "syntax_error": (["simulate", "syntax.py"], ["syntax.py:6", "syntax error",
                                                     "self.x == = 1"]),
        "import_raises": (["check", "raises.py"], ["importing raises.py failed", "KeyError",
                                                   "'b'", "raises.py:5"]),
        "unknown_parameter": (["simulate", "rc.py", "--param", "r.Rx=3"],
                              ["no parameter 'r.Rx'", "did you mean r.R"]),
        "malformed_parameter": (["simulate", "rc.py", "--param", "r.R=ten"],
                                ["r.R=ten", "not a number"]),
        "parameter_without_value": (["simulate", "rc.py", "--param", "r.R"],
                                    ["expected NAME=VALUE"]),
        "variable_as_parameter": (["simulate", "rc.py", "--param", "c.v=1"],
                                  ["c.v is a variable"]),
        "invalid_parameter_value": (["simulate", "rc.py", "--param", "c.C=-1"],
                                    ["c.C", "must be >= 0"]),
        "unknown_solver": (["simulate", "rc.py", "--solver", "euler"],
                           ["unknown solver 'euler'", "idas", "cvodes"]),
        "negative_interval": (["simulate", "rc.py", "--interval", "-0.1"],
                              ["--interval", "must be positive"]),
        "bad_tolerance": (["simulate", "rc.py", "--tolerance", "2"], ["--tolerance"]),
        "stop_before_start": (["simulate", "rc.py", "--start-time", "2", "--stop-time", "1"],
                              ["stop time 1 must be after the start time 2"]),
        "unwritable_output": (["simulate", "rc.py", "-o", "no/such/dir/out.csv"],
                              ["cannot write", "does not exist"]),
        "output_folder": (["simulate", "rc.py", "-o", "folder"], ["folder"]),
        "unknown_output_type": (["simulate", "rc.py", "-o", "out.txt"],
                                ["unknown file type '.txt'", ".csv", ".mat"]),
        "bad_filter": (["simulate", "rc.py", "--filter", "c.(v"],
                       ["invalid regular expression"]),
        "bad_modifier": (["simulate", "build.py", "-m", "BadModifier"],
                         ["Resistor 'r'", "Rx", "did you mean R", "build.py:"]),
        "bad_equation": (["check", "build.py", "-m", "BadEquation"],
                         ["AttributeError", "'y'", "model BadEquation", "build.py:"]),
        "cvodes_for_dae": (["simulate", "dae.py", "--solver", "cvodes"],
                           ["CVODES needs an ODE", "--solver idas"]),
        "structural_type": (["simulate", "decay.py", "-p", "a.n=2.5"],
                            ["a.n", "give an integer"]),
        "unknown_option": (["simulate", "rc.py", "--stoptime", "1"], ["--stoptime"]),
    }[case]
    code, out, err = run(*args)
    assert_bad_input(code, err, *fragments)
    assert len(err.strip().split("\n\n")) == 1                 # one paragraph
    assert not (tmp_path / "RC.csv").exists()


def test_errors_show_no_traceback_in_a_real_terminal_run(write, tmp_path):
    write("syntax.py", SYNTAX_ERROR)
    write("build.py", BUILD_RAISES)
    code, out, err = run_subprocess(tmp_path, "simulate", "syntax.py")
    assert_bad_input(code, err, "syntax.py:6")
    code, out, err = run_subprocess(tmp_path, "check", "build.py", "--model", "BadEquation")
    assert_bad_input(code, err, "'y'")


def test_debug_shows_the_traceback(write, run):
    write("build.py", BUILD_RAISES)
    code, out, err = run("check", "build.py", "--model", "BadEquation", "--debug")
    assert code == 2
    assert "Traceback (most recent call last)" in err
    assert err.rstrip().splitlines()[-2].startswith("error:")
    code, out, err = run("--debug", "check", "build.py", "--model", "BadEquation")
    assert code == 2 and "Traceback" in err


# ---------------------------------------------------------------------------------------------
# check

def test_check_prints_the_report(write, run):
    write("rc.py", RC)
    code, out, err = run("check", "rc.py")
    assert code == 0, err
    assert out.startswith("model RC")
    assert "states (1): c.v" in out
    assert "equations:" in out and "variables:" in out
    assert "experiment: start 0 s, stop 3 s, interval 0.01 s" in out


def test_check_dump_every_stage(write, run):
    from acausal.compiler.pipeline import STAGES
    write("rc.py", RC)
    for stage in STAGES:
        code, out, err = run("check", "rc.py", "--dump", stage)
        assert code == 0, (stage, err)
        assert out.strip(), stage
    code, out, err = run("check", "rc.py", "--dump", "nonsense")
    assert_bad_input(code, err, "--dump", "nonsense")


def test_check_structurally_singular_model(write, run):
    write("build.py", BUILD_RAISES)
    code, out, err = run("check", "build.py", "--model", "Singular")
    assert_bad_input(code, err, "singular")
    assert out == ""


def test_check_with_structural_param(write, run):
    write("decay.py", DECAY)
    code, out, err = run("check", "decay.py", "-p", "a.n=4")
    assert code == 0, err
    assert "a.x[4]" in out


# ---------------------------------------------------------------------------------------------
# compare

def _result_file(path, t, columns):
    Result(t, list(columns), np.column_stack(list(columns.values()))).write(path)


def test_compare_exit_codes(tmp_path, run):
    t = np.linspace(0, 1, 101)
    _result_file(tmp_path / "ref.csv", t, {"x": np.sin(t), "R.T[1,1]": np.cos(t)})
    _result_file(tmp_path / "same.mat", t, {"x": np.sin(t) * (1 + 1e-5),
                                            "R.T[1,1]": np.cos(t)})
    _result_file(tmp_path / "off.csv", t, {"x": np.sin(t) + 0.1, "R.T[1,1]": np.cos(t)})
    code, out, err = run("compare", "ref.csv", "same.mat")
    assert code == 0, err
    assert "PASS" in out and "overall: PASS" in out
    code, out, err = run("compare", "ref.csv", "off.csv")
    assert code == 1
    x_line = next(ln for ln in out.splitlines() if ln.startswith("x "))
    assert "FAIL" in x_line
    code, out, err = run("compare", "ref.csv", "off.csv", "--signals", "R.T[1,1]")
    assert code == 0, err
    code, out, err = run("compare", "ref.csv", "off.csv", "--signals", "R.T[1,1],x")
    assert code == 1 and "R.T[1,1]" in out
    code, out, err = run("compare", "ref.csv", "off.csv", "--abs", "0.2")
    assert code == 0, out
    code, out, err = run("compare", "ref.csv", "off.csv", "--rel", "0.2")
    assert code == 0, out


def test_compare_bad_input(tmp_path, run):
    t = np.linspace(0, 1, 11)
    _result_file(tmp_path / "ref.csv", t, {"x": t})
    (tmp_path / "broken.csv").write_text('"time","x"\n0,1\n0.5,abc\n')
    code, _, err = run("compare", "ref.csv", "missing.csv")
    assert_bad_input(code, err, "missing.csv", "no such file")
    code, _, err = run("compare", "ref.csv", "broken.csv")
    assert_bad_input(code, err, "broken.csv", "line 3")
    code, _, err = run("compare", "ref.csv", "ref.csv", "--signals", "y")
    assert_bad_input(code, err, "'y'")
    code, _, err = run("compare", "ref.csv", "ref.csv", "--rel", "-1")
    assert_bad_input(code, err, "--rel")


def test_split_signals_keeps_brackets():
    assert split_signals("a,R.T[1,1],b.c[2]") == ["a", "R.T[1,1]", "b.c[2]"]
    assert split_signals(" x , y ") == ["x", "y"]
    assert split_signals("m[1,2,3]") == ["m[1,2,3]"]


# ---------------------------------------------------------------------------------------------
# plot

def test_plot_writes_png(tmp_path, run):
    t = np.linspace(0, 1, 11)
    _result_file(tmp_path / "res.csv", t, {"x": t, "y": t ** 2})
    code, out, err = run("plot", "res.csv", "x", "y", "--output", "fig.png")
    assert code == 0, err
    assert (tmp_path / "fig.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "fig.png" in out


def test_plot_without_display_writes_beside_the_result(tmp_path, run, monkeypatch):
    monkeypatch.setattr(cli, "_has_display", lambda: False)
    (tmp_path / "runs").mkdir()
    t = np.linspace(0, 1, 11)
    _result_file(tmp_path / "runs" / "res.mat", t, {"x": t})
    code, out, err = run("plot", os.path.join("runs", "res.mat"), "x")
    assert code == 0, err
    assert (tmp_path / "runs" / "res.png").exists()
    assert "no display" in out and "res.png" in out


def test_plot_unknown_variable(tmp_path, run):
    t = np.linspace(0, 1, 11)
    _result_file(tmp_path / "res.csv", t, {"inertia.phi": t})
    code, _, err = run("plot", "res.csv", "inertia.ph", "--output", "f.png")
    assert_bad_input(code, err, "inertia.ph", "inertia.phi")
    assert not (tmp_path / "f.png").exists()
    code, _, err = run("plot", "nothing.csv", "x")
    assert_bad_input(code, err, "nothing.csv")


# ---------------------------------------------------------------------------------------------
# --param parsing, version, entry points

@pytest.mark.parametrize("text, expected", [
    ("J=2", ("J", 2)), ("a.b.J=-1.5e-3", ("a.b.J", -1.5e-3)), ("x=[1, 2,3]", ("x", [1., 2., 3.])),
    ("m=[[1,0],[0,1]]", ("m", [[1., 0.], [0., 1.]])), ("use=true", ("use", True)),
    ("use=False", ("use", False)), ("mode='fast'", ("mode", "fast")),
    ("body.r[2]=0.5", ("body.r[2]", 0.5)), (" k = 3 ", ("k", 3))])
def test_parse_param(text, expected):
    assert parse_param(text) == expected


@pytest.mark.parametrize("text", ["J", "J=", "J=abc", "J=[1,a]", "J=[]", "J=nan", "=3",
                                  "J=[[1,2],[3]]", "1x=2"])
def test_parse_param_rejects(text):
    with pytest.raises(cli.CLIError):
        parse_param(text)


def test_version(run):
    code, out, err = run("--version")
    assert code == 0 and out.startswith("acausal ")


def test_no_command(run):
    code, out, err = run()
    assert_bad_input(code, err, "COMMAND")


def test_python_dash_m_acausal(write, tmp_path):
    write("rc.py", RC)
    code, out, err = run_subprocess(tmp_path, "--version", module="acausal")
    assert code == 0 and out.startswith("acausal ")
    code, out, err = run_subprocess(tmp_path, "simulate", "rc.py", "-o", "m.csv",
                                    module="acausal")
    assert code == 0, err
    assert out.startswith("m.csv: 301 rows")


def test_experiment_variable_filter_is_the_default_filter(write, run, tmp_path):
    """Experiment(variable_filter=...) chooses the written columns unless --filter is given;
    '--filter .' writes every variable."""
    write("rcf.py", RC.replace('experiment = Experiment(stop_time=3.0, interval=0.01, '
                               'tolerance=1e-8)',
                               'experiment = Experiment(stop_time=3.0, interval=0.01, '
                               'tolerance=1e-8, variable_filter=r"^c\\.v$")'))
    code, out, err = run("simulate", "rcf.py", "-o", "d.csv")
    assert code == 0, err
    lines = (tmp_path / "d.csv").read_text().splitlines()
    assert lines[0] == '"time","c.v"'
    t, v = (float(s) for s in lines[-1].split(","))
    assert v == pytest.approx(float(rc_voltage(t)), abs=1e-6)
    code, out, err = run("simulate", "rcf.py", "--filter", ".", "-o", "a.csv")
    assert code == 0, err
    header = (tmp_path / "a.csv").read_text().splitlines()[0]
    assert '"r.i"' in header and '"c.v"' in header
