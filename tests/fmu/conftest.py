"""Fixtures of the FMU tests: FMUs are built once per test session (in a session temporary
folder) and shared by every test that needs the same model, FMI version and kind."""
from __future__ import annotations

import shutil

import pytest

from acausal.compiler.pipeline import CompiledModel, compile_model
from acausal.fmu import export_fmu


@pytest.fixture(scope="session")
def fmu_dir(tmp_path_factory):
    return tmp_path_factory.mktemp("fmus")


@pytest.fixture(scope="session")
def build_fmu(fmu_dir):
    """``build_fmu(key, model, fmi_version, fmu_type)``: the path of the FMU (cached);
    ``model`` a Model class or instance, or a CompiledModel."""
    if shutil.which("gcc") is None and shutil.which("cc") is None:
        pytest.skip("no C compiler (gcc) to build FMU binaries")
    compiled, fmus = {}, {}

    def build(key, model, fmi_version, fmu_type):
        k = (key, fmi_version, fmu_type)
        if k not in fmus:
            if key not in compiled:
                compiled[key] = model if isinstance(model, CompiledModel) else \
                    compile_model(model)
            path = fmu_dir / f"{key}_fmi{fmi_version}{fmu_type}.fmu"
            fmus[k] = export_fmu(compiled[key], path, fmi_version, fmu_type)
        return fmus[k]

    return build
