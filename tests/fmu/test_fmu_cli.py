"""``acausal export-fmu MODEL.py [--model NAME] --fmi-version 2|3 --fmu-type me|cs -o OUT``:
writes a valid FMU; bad options and bad models are input errors (exit 2) with a message."""
from __future__ import annotations

import subprocess
import sys
import textwrap
from pathlib import Path

import pytest
from fmpy import read_model_description
from fmpy.validation import validate_fmu

from acausal.cli import main

REPO = Path(__file__).resolve().parents[2]
TWO_MODELS = textwrap.dedent('''
    from acausal import Experiment, Model, Parameter, Variable, der

    class Decay(Model):
        """Exponential decay."""
        experiment = Experiment(stop_time=1.0, interval=0.01)
        k = Parameter(2.0)
        x = Variable(start=1.0, fixed=True)

        def equations(self):
            return [der(self.x) == -self.k * self.x]

    class Growth(Decay):
        def equations(self):
            return [der(self.x) == self.k * self.x]
''')


@pytest.mark.parametrize("version,kind", [(2, "me"), (3, "cs")])
def test_export_fmu_command(version, kind, tmp_path, capsys):
    out = tmp_path / "First.fmu"
    code = main(["export-fmu", str(REPO / "models" / "msl" / "First.py"), "--fmi-version",
                 str(version), "--fmu-type", kind, "-o", str(out)])
    assert code == 0, capsys.readouterr().err
    assert "wrote" in capsys.readouterr().out
    assert validate_fmu(str(out)) == []
    md = read_model_description(str(out))
    assert md.fmiVersion.startswith(str(version))
    assert (md.coSimulation is not None) == (kind == "cs")


def test_export_fmu_picks_a_model_and_overrides_parameters(tmp_path, capsys):
    f = tmp_path / "two.py"
    f.write_text(TWO_MODELS)
    out = tmp_path / "g.fmu"
    code = main(["export-fmu", str(f), "--model", "Growth", "--param", "k=3", "-o", str(out)])
    assert code == 0, capsys.readouterr().err
    md = read_model_description(str(out))
    assert md.modelName == "Growth"
    k = next(v for v in md.modelVariables if v.name == "k")
    assert float(k.start) == 3.0
    # without --model the file's two models are ambiguous
    assert main(["export-fmu", str(f), "-o", str(tmp_path / "x.fmu")]) == 2
    assert "Growth" in capsys.readouterr().err


def test_export_fmu_input_errors(tmp_path, capsys):
    model = str(REPO / "models" / "msl" / "First.py")
    assert main(["export-fmu", model, "--fmi-version", "4"]) == 2
    assert "invalid choice" in capsys.readouterr().err
    assert main(["export-fmu", model, "--fmu-type", "xx"]) == 2
    assert main(["export-fmu", model, "-o", str(tmp_path / "a.zip")]) == 2
    assert ".fmu" in capsys.readouterr().err
    assert main(["export-fmu", str(tmp_path / "missing.py")]) == 2


def test_export_fmu_console_entry(tmp_path):
    out = tmp_path / "d.fmu"
    f = tmp_path / "decay.py"
    f.write_text(TWO_MODELS.split("class Growth")[0])
    r = subprocess.run([sys.executable, "-m", "acausal", "export-fmu", str(f), "--fmu-type",
                        "cs", "-o", str(out)], capture_output=True, text=True, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert out.is_file() and validate_fmu(str(out)) == []
