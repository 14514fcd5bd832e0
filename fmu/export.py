"""export_fmu: compiled model -> FMU (FMI 2.0 / 3.0, Model Exchange / Co-Simulation).

The FMU holds
- modelDescription.xml (every variable with causality, variability, initial, start, unit,
  description; parameters tunable or fixed; ModelStructure with dependencies);
- sources/: the CasADi-generated C of the model's functions (acm_gen.c), its tables
  (model.c), the hand-written runtime (acm_*.c, acm_*.h from fmu/runtime) and, for FMI 3,
  buildDescription.xml;
- binaries/<platform>/<identifier>.so, compiled from those sources with the system's C
  compiler; it needs nothing beyond libc and libm.
"""
from __future__ import annotations

import hashlib
import os
import platform
import re
import shutil
import subprocess
import tempfile
import time as _time
import uuid
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

from acausal.compiler.pipeline import CompiledModel, compile_model

from .codegen import generate_casadi, generate_model_c
from .description import build_description, model_description
from .model_data import ModelData

RUNTIME = Path(__file__).resolve().parent / "runtime"
RUNTIME_COMMON = ["acm_model.h", "acm_engine.h", "acm_engine.c", "acm_linalg.c",
                  "acm_integrator.c", "acm_fmi_common.h", "acm_fmi_common.c"]
GENERATION_TOOL = "acausal 0.1.0 (acausal.fmu)"


class FMUExportError(Exception):
    """The FMU could not be built (invalid options, no C compiler, a compile error)."""


@dataclass
class ExportInfo:
    path: Path
    identifier: str
    fmi_version: int
    fmu_type: str
    timings: dict = field(default_factory=dict)
    warnings: list = field(default_factory=list)
    model_data: ModelData | None = None


def _identifier(name: str) -> str:
    ident = re.sub(r"[^A-Za-z0-9_]", "_", name) or "model"
    if ident[0].isdigit():
        ident = "m_" + ident
    return ident


def _platform(fmi_version: int) -> str:
    machine = platform.machine().lower()
    system = platform.system().lower()
    if system != "linux":
        raise FMUExportError(f"binaries can only be built on Linux (this is {system})")
    if fmi_version == 2:
        return "linux64" if machine in ("x86_64", "amd64", "aarch64") else "linux32"
    arch = {"amd64": "x86_64"}.get(machine, machine)
    return f"{arch}-linux"


def _compiler(cc: str | None) -> str:
    cc = cc or os.environ.get("CC") or "gcc"
    path = shutil.which(cc)
    if path is None:
        raise FMUExportError(f"no C compiler '{cc}' found: an FMU needs one to build its "
                             f"binary (install gcc or set $CC)")
    return path


CFLAGS = ["-fPIC", "-fvisibility=hidden", "-std=gnu99", "-w"]
LARGE_SOURCE = 3_000_000       # bytes of C above which a file is compiled with -O0


def _cache_dir() -> Path:
    base = os.environ.get("XDG_CACHE_HOME")
    root = Path(base) if base else Path(tempfile.gettempdir())
    return root / f"acausal-fmu-objects-{os.getuid() if hasattr(os, 'getuid') else 0}"


def _run(cmd):
    return subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def _wait(procs):
    errors = []
    for p in procs:
        out, err = p.communicate()
        if p.returncode != 0:
            errors.append((err or out)[-4000:])
    if errors:
        raise FMUExportError("compiling the FMU's C sources failed:\n" + "\n".join(errors))


def _build_binary(cc, optimization, src, sources, objdir, so):
    """Compile the sources (in parallel) and link the shared library.

    An object file depends only on its source, the compiler and the flags, so objects are
    cached by a hash of those: the runtime's files are compiled once, and the model's
    generated functions once for all four kinds of FMU of the same model."""
    objdir.mkdir(exist_ok=True)
    version = subprocess.run([cc, "--version"], capture_output=True, text=True).stdout
    headers = b"".join((src / f).read_bytes() for f in sorted(sources) if f.endswith(".h"))
    cache = _cache_dir()
    objects, procs, fresh = [], [], []
    for f in sources:
        if not f.endswith(".c"):
            continue
        opt = optimization
        if (src / f).stat().st_size > LARGE_SOURCE:
            opt = "-O0"            # gcc -O1 takes minutes on megabytes of generated code
        key = hashlib.sha256((cc + version + opt + " ".join(CFLAGS)).encode() +
                             headers + (src / f).read_bytes()).hexdigest()[:32]
        cached = cache / f"{key}.o"
        if cached.is_file():
            objects.append(cached)
            continue
        obj = objdir / (f + ".o")
        procs.append(_run([cc, opt, *CFLAGS, "-c", str(src / f), "-o", str(obj)]))
        objects.append(obj)
        fresh.append((obj, cached))
    _wait(procs)
    for obj, cached in fresh:
        try:
            cache.mkdir(parents=True, exist_ok=True)
            tmp = cached.with_name(f"{cached.name}.{os.getpid()}.tmp")
            shutil.copy(obj, tmp)
            os.replace(tmp, cached)
        except OSError:
            pass
    _wait([_run([cc, "-shared", "-Wl,-Bsymbolic", "-o", str(so), *map(str, objects),
                 "-lm"])])


def export_fmu(model_or_compiled, path, fmi_version: int = 2, fmu_type: str = "me",
               tolerance: float | None = None, *, cc: str | None = None,
               optimization: str = "-O1", info: bool = False):
    """Export a model as an FMU.

    model_or_compiled: a Model class or instance, or a CompiledModel.
    path: the .fmu file to write. fmi_version: 2 or 3. fmu_type: "me" (Model Exchange) or
    "cs" (Co-Simulation, with an embedded stiff integrator). tolerance: the relative
    tolerance written to DefaultExperiment and used by the Co-Simulation integrator when the
    importer gives none (default: the model's experiment tolerance, else 1e-6).
    Returns the path of the FMU (with ``info=True`` an :class:`ExportInfo` with timings).
    """
    if fmi_version not in (2, 3):
        raise FMUExportError(f"fmi_version must be 2 or 3, got {fmi_version!r}")
    fmu_type = str(fmu_type).lower()
    if fmu_type not in ("me", "cs"):
        raise FMUExportError(f"fmu_type must be 'me' or 'cs', got {fmu_type!r}")
    if tolerance is not None and not (0 < float(tolerance) < 1):
        raise FMUExportError(f"tolerance must be between 0 and 1, got {tolerance!r}")
    timings = {}
    t0 = _time.perf_counter()
    compiled = model_or_compiled if isinstance(model_or_compiled, CompiledModel) else \
        compile_model(model_or_compiled)
    timings["compile"] = _time.perf_counter() - t0
    t0 = _time.perf_counter()
    md = ModelData(compiled, fmi_version, fmu_type, tolerance)
    identifier = _identifier(compiled.name)
    plat = _platform(fmi_version)
    cc_path = _compiler(cc)
    path = Path(path)
    work = Path(tempfile.mkdtemp(prefix="acausal-fmu-"))
    try:
        src = work / "sources"
        src.mkdir()
        gen_files = generate_casadi(md, str(src))
        timings["generate"] = _time.perf_counter() - t0
        wrapper = "acm_fmi2.c" if fmi_version == 2 else "acm_fmi3.c"
        runtime_files = RUNTIME_COMMON + [wrapper]
        for f in runtime_files:
            shutil.copy(RUNTIME / f, src / f)
        digest = hashlib.sha256()
        digest.update(f"{compiled.name}|{fmi_version}|{fmu_type}|{md.tolerance!r}".encode())
        for f in gen_files + runtime_files:
            digest.update((src / f).read_bytes())
        digest.update("|".join(v.name + v.causality + v.variability for v in md.vars).encode())
        digest.update(repr(md.pi_default).encode() + repr(md.start_values).encode())
        token = "{" + str(uuid.UUID(bytes=digest.digest()[:16], version=4)) + "}"
        (src / "model.c").write_text(generate_model_c(md, token, identifier))
        sources = sorted(gen_files + runtime_files + ["model.c"])
        t0 = _time.perf_counter()
        bindir = work / "binaries" / plat
        bindir.mkdir(parents=True)
        so = bindir / f"{identifier}.so"
        _build_binary(cc_path, optimization, src, sources, work / "obj", so)
        timings["cc"] = _time.perf_counter() - t0
        (work / "modelDescription.xml").write_bytes(
            model_description(md, identifier, token, sources, GENERATION_TOOL))
        if fmi_version == 3:
            (src / "buildDescription.xml").write_bytes(build_description(identifier, sources))
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp_zip = path.with_name(path.name + ".part")
        with zipfile.ZipFile(tmp_zip, "w", zipfile.ZIP_DEFLATED) as zf:
            zf.write(work / "modelDescription.xml", "modelDescription.xml")
            for f in sorted(os.listdir(src)):
                zf.write(src / f, f"sources/{f}")
            zf.write(so, f"binaries/{plat}/{identifier}.so")
        os.replace(tmp_zip, path)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    if info:
        return ExportInfo(path, identifier, fmi_version, fmu_type, timings, md.warnings, md)
    return path
