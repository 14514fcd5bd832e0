"""What an FMU archive holds: a binary for this platform that needs nothing beyond libc and
libm and exports only FMI functions; its C sources (listed in modelDescription.xml for FMI 2,
in sources/buildDescription.xml for FMI 3) build an equivalent binary."""
from __future__ import annotations

import ctypes
import re
import shutil
import subprocess
import zipfile
import xml.etree.ElementTree as ET

import pytest
from fmpy import read_model_description

from fmu_helpers import KIND_IDS, KINDS, load_msl_model

ALLOWED = {"libc.so.6", "libm.so.6"}


@pytest.fixture(scope="module")
def pid():
    return load_msl_model("PID_Controller")


def _extract(fmu, tmp_path):
    with zipfile.ZipFile(fmu) as zf:
        names = zf.namelist()
        zf.extractall(tmp_path)
    return names


@pytest.mark.parametrize("kind", KINDS, ids=KIND_IDS)
def test_binary_depends_only_on_libc_and_libm(kind, pid, build_fmu, tmp_path):
    if shutil.which("readelf") is None:
        pytest.skip("readelf not installed")
    names = _extract(build_fmu("PID_Controller", pid, *kind), tmp_path)
    plat = "linux64" if kind[0] == 2 else "x86_64-linux"
    assert f"binaries/{plat}/PID_Controller.so" in names
    so = tmp_path / "binaries" / plat / "PID_Controller.so"
    dyn = subprocess.run(["readelf", "-d", str(so)], capture_output=True, text=True).stdout
    needed = set(re.findall(r"\(NEEDED\).*\[(.+)\]", dyn))
    assert needed <= ALLOWED, needed
    if shutil.which("nm"):
        syms = subprocess.run(["nm", "-D", "--defined-only", str(so)], capture_output=True,
                              text=True).stdout.split()
        exported = [s for s in syms[2::3]]
        prefix = f"fmi{kind[0]}"
        assert exported and all(s.startswith(prefix) for s in exported), exported


@pytest.mark.parametrize("kind", KINDS, ids=KIND_IDS)
def test_sources_build_the_binary(kind, pid, build_fmu, tmp_path):
    if shutil.which("gcc") is None:
        pytest.skip("gcc not installed")
    fmu = build_fmu("PID_Controller", pid, *kind)
    names = _extract(fmu, tmp_path)
    md = read_model_description(str(fmu))   # FMI 3: also reads and validates buildDescription
    if kind[0] == 2:
        root = ET.parse(tmp_path / "modelDescription.xml").getroot()
        sources = [f.get("name") for f in root.iter("File")]
    else:
        assert "sources/buildDescription.xml" in names
        (config,) = md.buildConfigurations
        sources = [f for s in config.sourceFileSets for f in s.sourceFiles]
    assert sources and all(f"sources/{f}" in names for f in sources)
    so = tmp_path / "rebuilt.so"
    r = subprocess.run(["gcc", "-O0", "-shared", "-fPIC", "-fvisibility=hidden", "-o", str(so)]
                       + [str(tmp_path / "sources" / f) for f in sources] + ["-lm"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr[-2000:]
    lib = ctypes.CDLL(str(so))
    getv = getattr(lib, f"fmi{kind[0]}GetVersion")
    getv.restype = ctypes.c_char_p
    assert getv() == f"{kind[0]}.0".encode()
