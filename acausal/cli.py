"""The ``acausal`` command line: simulate, check, compare and plot models and results.

::

    acausal simulate MODEL.py [--model NAME] [--stop-time T] [--param r.R=10] [--output F.csv]
    acausal check    MODEL.py [--model NAME] [--dump STAGE]
    acausal compare  REFERENCE.csv RESULT.csv [--rel 2e-3] [--abs 1e-6] [--signals A,B]
    acausal plot     RESULT.csv VAR [VAR ...] [--output FILE.png]

Exit codes: 0 success; 1 the simulation failed (the partial result is written) or, for
``compare``, some signal is outside its tube; 2 bad input (missing or broken files, unknown
names, malformed values). Errors are one paragraph on stderr starting with ``error:``;
``--debug`` adds the Python traceback.

A model file is imported by path under a unique module name, with its own folder on
``sys.path`` while it is imported (so it can import sibling modules); the
:class:`acausal.Model` subclasses defined in it (not imported into it) are the candidates
for ``--model``.
"""
from __future__ import annotations

import argparse
import ast
import contextlib
import difflib
import importlib.machinery
import importlib.util
import math
import os
import re
import sys
import tempfile
import time as _time
import traceback

from .simulate import SOLVERS

EXIT_OK, EXIT_FAILED, EXIT_INPUT = 0, 1, 2


class CLIError(Exception):
    """A failure reported as ``error: <message>`` with an exit code (no traceback)."""

    def __init__(self, message: str, code: int = EXIT_INPUT, cause: BaseException | None = None):
        super().__init__(message)
        self.code = code
        self.cause = cause


# ---------------------------------------------------------------------------------------------
# argument parsing

class _Parser(argparse.ArgumentParser):
    """argparse with ``error: ...`` messages (exit 2) instead of a usage dump."""

    def error(self, message):
        raise CLIError(f"{message} (see '{self.prog} --help')")


def _positive_float(text):
    v = _float(text)
    if not v > 0:
        raise argparse.ArgumentTypeError(f"must be positive, got {text}")
    return v


def _float(text):
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not math.isfinite(v):
        raise argparse.ArgumentTypeError(f"must be finite, got {text}")
    return v


def _tolerance(text):
    v = _float(text)
    if not 0 < v < 1:
        raise argparse.ArgumentTypeError(f"must be between 0 and 1, got {text}")
    return v


def _nonnegative_float(text):
    v = _float(text)
    if v < 0:
        raise argparse.ArgumentTypeError(f"must not be negative, got {text}")
    return v


def _regex(text):
    try:
        re.compile(text)
    except re.error as e:
        raise argparse.ArgumentTypeError(f"invalid regular expression {text!r}: {e}") from None
    return text


def _solver(text):
    s = text.lower()
    if s not in SOLVERS:
        raise argparse.ArgumentTypeError(f"unknown solver {text!r}; choose one of "
                                         f"{', '.join(SOLVERS)}")
    return s


def _version() -> str:
    try:
        from importlib.metadata import version
        return version("acausal")
    except Exception:  # noqa: BLE001 - not installed: fall back to the source tree's value
        return getattr(sys.modules.get("acausal"), "__version__", "unknown")


def build_parser() -> argparse.ArgumentParser:
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--debug", action="store_true", default=argparse.SUPPRESS,
                        help="show Python tracebacks and solver messages")
    parser = _Parser(prog="acausal", description="Acausal, Modelica-style modelling: "
                     "simulate and check models, compare and plot results.")
    parser.add_argument("--version", action="version", version=f"acausal {_version()}")
    parser.add_argument("--debug", action="store_true", default=False,
                        help="show Python tracebacks and solver messages")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True

    p = sub.add_parser("simulate", parents=[common], help="simulate a model, write its result",
                       description="Simulate a model defined in a Python file and write the "
                       "result as CSV or MAT. Experiment settings come from the model's "
                       "`experiment`, overridden by the options.")
    _model_args(p)
    p.add_argument("--start-time", type=_float, metavar="T", help="start time [s]")
    p.add_argument("--stop-time", type=_float, metavar="T", help="stop time [s]")
    p.add_argument("--interval", type=_positive_float, metavar="DT",
                   help="output interval [s]")
    p.add_argument("--tolerance", type=_tolerance, metavar="TOL", help="relative tolerance")
    p.add_argument("--solver", type=_solver, metavar="{idas,cvodes,radau}",
                   help="integrator: SUNDIALS IDAS or CVODES (the default: CVODES for an ODE, "
                        "IDAS for a DAE), or radau (Radau IIA of order 5, for accuracy: "
                        "long conservative runs)")
    p.add_argument("--output", "-o", metavar="FILE",
                   help="result file, .csv or .mat (default: MODELNAME.csv here)")
    p.add_argument("--filter", type=_regex, metavar="REGEX",
                   help="write only the variables whose name matches (re.search); default: "
                        "the model's experiment variable_filter, if any ('.' writes all)")
    p.add_argument("--quiet", "-q", action="store_true", help="no progress bar, no summary")
    p.set_defaults(func=cmd_simulate)

    p = sub.add_parser("check", parents=[common], help="compile a model and report on it",
                       description="Compile a model and print a summary (equations, "
                       "variables, states, algebraic loops, diagnostics), or one compiler "
                       "stage's intermediate form.")
    _model_args(p)
    from .compiler.pipeline import STAGES
    p.add_argument("--dump", action="append", metavar="STAGE", choices=STAGES,
                   help=f"print a stage's intermediate form: {', '.join(STAGES)} "
                   f"(repeatable)")
    p.set_defaults(func=cmd_check)

    p = sub.add_parser("compare", parents=[common], help="tube comparison of two results",
                       description="Compare a result with a reference (MSL-style tube). "
                       "Exit 0 when every signal passes, 1 when some fail.")
    p.add_argument("reference", metavar="REFERENCE", help="reference result (.csv or .mat)")
    p.add_argument("result", metavar="RESULT", help="result to check (.csv or .mat)")
    p.add_argument("--rel", type=_nonnegative_float, default=None, metavar="REL",
                   help="relative tolerance (default 2e-3)")
    p.add_argument("--abs", type=_nonnegative_float, default=None, metavar="ABS",
                   dest="abs_tol", help="absolute tolerance (default 1e-6)")
    p.add_argument("--time-tol", type=_nonnegative_float, default=None, metavar="DT",
                   help="time half-width of the tube [s] (default REL times the span)")
    p.add_argument("--signals", metavar="A,B,...",
                   help="signals to compare (default: all of the reference's)")
    p.set_defaults(func=cmd_compare)

    p = sub.add_parser("export-fmu", parents=[common], help="export a model as an FMU",
                       description="Compile a model and write it as an FMU (FMI 2.0 or 3.0, "
                       "Model Exchange or Co-Simulation) with C sources and a binary for "
                       "this platform (needs a C compiler, gcc or $CC).")
    _model_args(p)
    p.add_argument("--fmi-version", type=int, choices=(2, 3), default=2, metavar="{2,3}",
                   help="FMI version (default 2)")
    p.add_argument("--fmu-type", type=str.lower, choices=("me", "cs"), default="me",
                   metavar="{me,cs}",
                   help="me: Model Exchange, cs: Co-Simulation (default me)")
    p.add_argument("--tolerance", type=_tolerance, metavar="TOL",
                   help="relative tolerance of DefaultExperiment and of the Co-Simulation "
                        "integrator (default: the model's)")
    p.add_argument("--output", "-o", metavar="OUT.fmu",
                   help="FMU file to write (default: MODELNAME.fmu here)")
    p.set_defaults(func=cmd_export_fmu)

    p = sub.add_parser("plot", parents=[common], help="plot variables of a result",
                       description="Plot variables of a result file against time.")
    p.add_argument("result", metavar="RESULT", help="result file (.csv or .mat)")
    p.add_argument("variables", nargs="+", metavar="VAR", help="variables to plot")
    p.add_argument("--output", "-o", metavar="FILE",
                   help="image file (.png, .pdf, .svg); default: show the plot, or write "
                        "RESULT.png when there is no display")
    p.set_defaults(func=cmd_plot)
    return parser


def _model_args(p):
    p.add_argument("model_file", metavar="MODEL.py", help="Python file defining the model")
    p.add_argument("--model", "-m", metavar="NAME",
                   help="the Model class to use when the file defines several")
    p.add_argument("--param", "-p", action="append", default=[], metavar="NAME=VALUE",
                   help="override a parameter (full name, e.g. inertia1.J=2; VALUE a number, "
                        "a [a,b,c] list, true/false or a quoted string for structural "
                        "parameters); repeatable")


# ---------------------------------------------------------------------------------------------
# entry point

def main(argv=None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    debug = "--debug" in argv
    try:
        args = build_parser().parse_args(argv)
        debug = debug or getattr(args, "debug", False)
        return args.func(args)
    except CLIError as e:
        if debug and e.cause is not None:
            traceback.print_exception(type(e.cause), e.cause, e.cause.__traceback__)
        _error(str(e))
        return e.code
    except SystemExit as e:          # --help, --version
        return e.code if isinstance(e.code, int) else (0 if e.code is None else EXIT_INPUT)
    except KeyboardInterrupt:
        _error("interrupted")
        return 130
    except Exception as e:  # noqa: BLE001 - never a traceback without --debug
        if debug:
            traceback.print_exc()
        _error(f"internal error: {type(e).__name__}: {e}" +
               ("" if debug else " (run with --debug for the traceback)"))
        return EXIT_FAILED


def _error(message: str):
    sys.stdout.flush()
    print(f"error: {message}", file=sys.stderr, flush=True)


def _warn(message: str):
    print(f"warning: {message}", file=sys.stderr, flush=True)


# ---------------------------------------------------------------------------------------------
# loading model files

_loaded = 0          # model files imported so far (for unique module names)

def load_module(path: str):
    """Import a Python file by path under a unique module name; returns the module.

    The file's folder is on ``sys.path`` while it runs, so it can import sibling modules and
    packages. Raises CLIError for a missing file, a syntax error (file:line) and an exception
    raised by the file.
    """
    if not os.path.exists(path):
        raise CLIError(f"{path}: no such file")
    if os.path.isdir(path):
        raise CLIError(f"{path} is a folder; give the Python file that defines the model")
    full = os.path.abspath(path)
    stem = re.sub(r"\W", "_", os.path.splitext(os.path.basename(full))[0]) or "model"
    global _loaded
    _loaded += 1
    name = f"_acausal_model_{stem}_{os.getpid()}_{_loaded}"
    loader = importlib.machinery.SourceFileLoader(name, full)
    spec = importlib.util.spec_from_file_location(name, full, loader=loader)
    module = importlib.util.module_from_spec(spec)
    folder = os.path.dirname(full)
    sys.modules[name] = module
    sys.path.insert(0, folder)
    try:
        spec.loader.exec_module(module)
    except SyntaxError as e:
        del sys.modules[name]
        raise CLIError(_syntax_message(e, path, full), cause=e) from None
    except SystemExit as e:
        del sys.modules[name]
        raise CLIError(f"{path} called sys.exit({e.code!r}) while being imported; a model "
                       f"file should only define models", cause=e) from None
    except Exception as e:  # noqa: BLE001 - anything the user's file raises
        del sys.modules[name]
        raise CLIError(f"importing {path} failed: " + _exception_message(e, path, full),
                       cause=e) from None
    finally:
        try:
            sys.path.remove(folder)
        except ValueError:
            pass
    return module


def _syntax_message(e: SyntaxError, path: str, full: str) -> str:
    where = path if e.filename and os.path.abspath(e.filename) == full else (e.filename or path)
    loc = f"{where}:{e.lineno}" + (f":{e.offset}" if e.offset else "")
    kind = "indentation error" if isinstance(e, IndentationError) else "syntax error"
    msg = f"{loc}: {kind}: {e.msg}"
    if e.text:
        line = e.text.rstrip("\r\n")
        stripped = line.lstrip()
        msg += f"\n    {stripped}"
        if e.offset:
            col = max(0, e.offset - 1 - (len(line) - len(stripped)))
            msg += "\n    " + " " * col + "^"
    return msg


def _framework_dirs() -> list[str]:
    import sysconfig
    here = os.path.dirname(os.path.abspath(__file__))
    dirs = [os.path.join(here, d) for d in ("lang", "compiler", "solver", "result")]
    dirs += [os.path.join(here, f) for f in ("simulate.py", "cli.py")]
    for key in ("stdlib", "platstdlib"):
        with contextlib.suppress(KeyError):
            dirs.append(sysconfig.get_paths()[key])
    for mod in ("casadi", "numpy", "scipy"):
        m = sys.modules.get(mod)
        if m is not None and getattr(m, "__file__", None):
            dirs.append(os.path.dirname(m.__file__))
    return [os.path.normcase(os.path.abspath(d)) for d in dirs]


def _user_frame(tb):
    """The innermost traceback entry outside the framework (the user's file or a library)."""
    skip = _framework_dirs()
    best = None
    for frame, lineno in traceback.walk_tb(tb):
        fn = os.path.normcase(os.path.abspath(frame.f_code.co_filename))
        if frame.f_code.co_filename.startswith("<") or any(fn.startswith(d) for d in skip):
            continue
        best = (frame.f_code.co_filename, lineno, frame.f_code.co_name)
    return best


def _component_of(e: BaseException):
    """The component an exception belongs to: ParameterError.component, else the innermost
    frame whose ``self`` is an attached component."""
    from .lang.component import Component
    comp = getattr(e, "component", None)
    if isinstance(comp, Component):
        return comp
    found = None
    for frame, _ in traceback.walk_tb(e.__traceback__):
        s = frame.f_locals.get("self")
        if isinstance(s, Component) and getattr(s, "_attached", False):
            found = s
    return found


def _describe_component(c) -> str:
    name = c.full_name()
    return f"{type(c).__name__} '{name}'" if name else f"model {type(c).__name__}"


def _exception_message(e: BaseException, path: str | None = None, full: str | None = None,
                       with_component: bool = False) -> str:
    from .lang.component import ModelError
    text = str(e).strip()
    msg = text if isinstance(e, ModelError) else (
        f"{type(e).__name__}: {text}" if text else type(e).__name__)
    extra = []
    if with_component:
        comp = _component_of(e)
        if comp is not None:
            name = comp.full_name()
            if not (name and name in text):
                extra.append("in " + _describe_component(comp))
    where = _user_frame(e.__traceback__)
    if where is not None:
        fn, line, func = where
        if full is not None and os.path.abspath(fn) == full:
            fn = path
        extra.append(f"at {fn}:{line}" + (f" in {func}()" if func != "<module>" else ""))
    if extra:
        msg += "\n  (" + ", ".join(extra) + ")"
    return msg


def find_model(module, name: str | None, path: str):
    """The Model subclass to use: the one defined in ``module``, or the one named."""
    from .lang.component import Model
    defined = list(dict.fromkeys(
        obj for obj in vars(module).values()
        if isinstance(obj, type) and issubclass(obj, Model) and obj is not Model
        and obj.__module__ == module.__name__))
    names = [c.__name__ for c in defined]
    if name is not None:
        obj = getattr(module, name, None)
        if isinstance(obj, type) and issubclass(obj, Model) and obj is not Model:
            return obj
        if not defined:
            raise CLIError(f"{path} defines no acausal.Model subclass, so there is no model "
                           f"'{name}'")
        hint = difflib.get_close_matches(name, names, n=3)
        raise CLIError(f"{path} has no model '{name}'" +
                       (f" (did you mean {', '.join(hint)}?)" if hint else "") +
                       f"; it defines: {', '.join(names)}")
    if not defined:
        extra = ""
        comps = [obj.__name__ for obj in vars(module).values() if isinstance(obj, type)
                 and obj.__module__ == module.__name__ and _is_component(obj)]
        if comps:
            extra = (f" (it defines components {', '.join(comps)}, but a simulated model "
                     f"must derive from acausal.Model)")
        raise CLIError(f"{path} defines no acausal.Model subclass{extra}")
    if len(defined) > 1:
        raise CLIError(f"{path} defines {len(defined)} models: {', '.join(names)}; choose one "
                       f"with --model NAME")
    return defined[0]


def _is_component(cls) -> bool:
    from .lang.component import Component, Connector, Record
    return issubclass(cls, Component) and not issubclass(cls, (Connector, Record))


# ---------------------------------------------------------------------------------------------
# --param

def parse_param(text: str):
    """``NAME=VALUE`` -> (name, value); VALUE a number, a [a,b,c] list (nested for
    matrices), true/false, or a quoted string."""
    if "=" not in text:
        raise CLIError(f"--param {text!r}: expected NAME=VALUE, e.g. --param inertia1.J=2")
    name, raw = (s.strip() for s in text.split("=", 1))
    if not name or not re.fullmatch(r"[A-Za-z_][\w.\[\],]*", name):
        raise CLIError(f"--param {text!r}: {name!r} is not a parameter name "
                       f"(expected a full dotted name such as inertia1.J)")
    low = raw.lower()
    if low in ("true", "false"):
        return name, low == "true"
    if re.fullmatch(r"[+-]?\d+", raw):
        return name, int(raw)
    try:
        v = float(raw)
    except ValueError:
        pass
    else:
        if math.isnan(v):
            raise CLIError(f"--param {text!r}: the value must be a number, not NaN")
        return name, v
    if raw.startswith("["):
        try:
            v = ast.literal_eval(raw)
        except (ValueError, SyntaxError):
            v = None
        if isinstance(v, (list, tuple)) and v and _numeric_nested(v):
            return name, _floats(v)
        raise CLIError(f"--param {text!r}: {raw!r} is not a list of numbers "
                       f"(write it like [1, 2.5, 3] or [[1, 0], [0, 1]])")
    if len(raw) >= 2 and raw[0] == raw[-1] and raw[0] in "\"'":
        return name, raw[1:-1]
    raise CLIError(f"--param {text!r}: {raw!r} is not a number, a [a,b,c] list, true/false "
                   f"or a quoted string")


def _numeric_nested(v) -> bool:
    if all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in v):
        return True
    if all(isinstance(x, (list, tuple)) for x in v):
        lens = {len(x) for x in v}
        return len(lens) == 1 and lens != {0} and all(
            isinstance(y, (int, float)) and not isinstance(y, bool) for x in v for y in x)
    return False


def _floats(v):
    return [_floats(x) if isinstance(x, (list, tuple)) else float(x) for x in v]


def parse_params(items) -> dict:
    out = {}
    for text in items:
        name, value = parse_param(text)
        out[name] = value
    return out


# ---------------------------------------------------------------------------------------------
# compiling (with structural overrides)

def _structural_parameters(tree) -> dict:
    """{full name: (component, local name)} of the structural parameters of an instance tree."""
    out = {}
    for c in tree.components:
        for local in getattr(c, "_structural", {}):
            out[c.full_name(local)] = (c, local)
    return out


def _coerce_structural(name: str, current, value):
    """A --param value for a structural parameter, in the type of its current value
    (acausal.lang.coerce_structural); CLIError saying what to give otherwise."""
    from .lang.component import coerce_structural
    if isinstance(value, list):
        raise CLIError(f"--param {name}: a structural parameter takes one value, not a list")
    try:
        return coerce_structural(current, value)
    except ValueError as kind:
        raise CLIError(f"--param {name}={value!r}: the structural parameter {name} is "
                       f"{current!r} now; give {kind}") from None


def compile_with_overrides(model_cls, overrides: dict):
    """compile_model with --param overrides, by full name: compile_model applies a
    structural one (of any component, however it was created) while the component is built,
    over what its parent passes it (outer wins, as in Modelica), and a Real one to the
    parameter values.

    Names are checked against the instance tree of the model as it is: a misspelt one gets
    the closest names, a value of the wrong type or a variable a one-paragraph CLIError
    (a name that exists only after a structural change is left to compile_model)."""
    from .compiler.instantiate import instantiate
    from .compiler.pipeline import compile_model
    if not overrides:
        return compile_model(model_cls)
    tree = instantiate(model_cls)
    structural = _structural_parameters(tree)
    real_names = set(tree.parameters) | set(tree.values) | set(tree.bindings)
    variables = {n for c in tree.components for v in getattr(c, "_variables", [])
                 for n in [v.name] + [e[0] for e in v.elements]}
    values = {}
    for name, value in overrides.items():
        if name in structural:
            comp, local = structural[name]
            values[name] = _coerce_structural(name, comp._structural[local], value)
        elif name in real_names:
            if isinstance(value, str):
                raise CLIError(f"--param {name}={value!r}: {name} is a Real parameter; give "
                               f"a number")
            values[name] = value
        elif name in variables:
            raise CLIError(f"--param {name}: {name} is a variable of the model, not a "
                           f"parameter; its start value is set in the model "
                           f"({name.rsplit('.', 1)[-1]}={{\"start\": ...}})")
        elif not any(n in structural for n in overrides):
            # names that only exist after a structural change are checked by compile_model
            candidates = sorted(set(tree.parameters) | set(structural) |
                                {n for n in tree.values if "[" in n})
            hint = difflib.get_close_matches(name, candidates, n=4)
            if not hint:
                last = name.rsplit(".", 1)[-1]
                hint = [c for c in candidates if c.rsplit(".", 1)[-1] == last][:4]
            raise CLIError(f"--param {name}: the model {type(tree.root).__name__} has no "
                           f"parameter '{name}'" +
                           (f"; did you mean {', '.join(hint)}?" if hint else
                            "; `acausal check MODEL.py --dump instantiate` lists them"))
        else:
            values[name] = value
    return compile_model(model_cls, values)


# ---------------------------------------------------------------------------------------------
# shared steps

def _load_and_compile(args):
    """Returns (model class, compiled model, compile seconds)."""
    from .lang.component import ModelError
    module = load_module(args.model_file)
    model_cls = find_model(module, args.model, args.model_file)
    overrides = parse_params(args.param)
    full = os.path.abspath(args.model_file)
    t0 = _time.perf_counter()
    try:
        compiled = compile_with_overrides(model_cls, overrides)
    except CLIError:
        raise
    except ModelError as e:
        raise CLIError(f"model {model_cls.__name__}: " +
                       _exception_message(e, args.model_file, full, with_component=True),
                       cause=e) from None
    except Exception as e:  # noqa: BLE001 - an exception raised by model code
        raise CLIError(f"building model {model_cls.__name__} failed: " +
                       _exception_message(e, args.model_file, full, with_component=True),
                       cause=e) from None
    return model_cls, compiled, _time.perf_counter() - t0


def _check_output_path(path: str, suffixes: tuple[str, ...]):
    suffix = os.path.splitext(path)[1].lower()
    if suffix not in suffixes:
        raise CLIError(f"--output {path}: unknown file type {suffix or '(none)'!r}; use "
                       + (" or ".join(suffixes) if len(suffixes) < 4 else ", ".join(suffixes)))
    if os.path.isdir(path):
        raise CLIError(f"--output {path} is a folder")
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise CLIError(f"cannot write {path}: the folder {folder} does not exist")
    if os.path.exists(path):
        if not os.access(path, os.W_OK):
            raise CLIError(f"cannot write {path}: permission denied")
    elif not os.access(folder, os.W_OK | os.X_OK):
        raise CLIError(f"cannot write {path}: the folder {folder} is not writable")


def _write_result(result, path: str, regex: str | None):
    try:
        result.write(path, filter=regex)
    except OSError as e:
        raise CLIError(f"cannot write {path}: {e.strerror or e}", cause=e) from None


# ---------------------------------------------------------------------------------------------
# progress bar and solver output

class Progress:
    """A one-line progress bar on a terminal, shown once a run has taken ``delay`` seconds."""

    def __init__(self, t0: float, tf: float, stream=None, enabled: bool | None = None,
                 delay: float = 1.0, clock=_time.monotonic, width: int = 30):
        self.t0, self.tf = float(t0), float(tf)
        self.stream = stream if stream is not None else sys.stderr
        if enabled is None:
            enabled = bool(getattr(self.stream, "isatty", lambda: False)())
        self.enabled = enabled
        self.delay, self.clock, self.width = delay, clock, width
        self.start = clock()
        self.shown = False
        self._last = -math.inf

    def __call__(self, t: float):
        if not self.enabled:
            return
        now = self.clock()
        elapsed = now - self.start
        span = self.tf - self.t0
        frac = min(1.0, max(0.0, (t - self.t0) / span)) if span > 0 else 1.0
        done = frac >= 1.0 - 1e-12
        if elapsed < self.delay or (now - self._last < 0.1 and not done):
            return
        self._last = now
        filled = int(round(frac * self.width))
        bar = "#" * filled + "-" * (self.width - filled)
        if done:
            tail = f"({elapsed:.0f} s, collecting the result)"
        else:
            eta = f", {elapsed * (1 - frac) / frac:.0f} s left" if frac > 0.02 else ""
            tail = f"({elapsed:.0f} s{eta})"
        self.stream.write(f"\r[{bar}] {frac * 100:5.1f}%  t = {t:.6g} / {self.tf:g} s  "
                          f"{tail}\x1b[K")
        self.stream.flush()
        self.shown = True

    def close(self):
        if self.shown:
            self.stream.write("\r\x1b[K")
            self.stream.flush()
            self.shown = False


@contextlib.contextmanager
def _captured_stderr():
    """Keep back what the solver prints during a run: SUNDIALS and CasADi messages reach
    Python's ``sys.stderr`` (CasADi routes its output there) or file descriptor 2 (C code).

    Yields (terminal, chatter): ``terminal`` a text stream on the original stderr (for the
    progress bar), and a one-element list that receives the captured text when the block ends.
    """
    import io
    original = sys.stderr
    with contextlib.suppress(Exception):
        original.flush()
    chatter = [""]
    collector = io.StringIO()
    try:
        on_fd2 = original.fileno() == 2
    except (AttributeError, OSError, ValueError):
        on_fd2 = False
    try:
        saved = os.dup(2)
    except OSError:
        saved = None
    tmp = tempfile.TemporaryFile(mode="w+b") if saved is not None else None
    terminal = original
    if tmp is not None:
        os.dup2(tmp.fileno(), 2)
        if on_fd2:
            terminal = os.fdopen(os.dup(saved), "w", encoding="utf-8", errors="replace")
    sys.stderr = collector
    try:
        yield terminal, chatter
    finally:
        sys.stderr = original
        text = collector.getvalue()
        if tmp is not None:
            if terminal is not original:
                with contextlib.suppress(Exception):
                    terminal.close()
            os.dup2(saved, 2)
            os.close(saved)
            tmp.seek(0)
            text += tmp.read().decode("utf-8", errors="replace")
            tmp.close()
        chatter[0] = text


def _report_chatter(text: str, debug: bool, quiet: bool):
    if not text.strip():
        return
    if debug:
        sys.stderr.write(text if text.endswith("\n") else text + "\n")
        sys.stderr.flush()
    elif not quiet:
        n = text.count("\n") + (not text.endswith("\n"))
        print(f"note: the solver printed {n} line{'s' * (n != 1)} of diagnostics "
              f"(shown with --debug)", file=sys.stderr, flush=True)


# ---------------------------------------------------------------------------------------------
# commands

def cmd_simulate(args) -> int:
    from .lang.component import ModelError
    from .simulate import SimulationError, options_for, simulate
    debug = getattr(args, "debug", False)
    wall0 = _time.perf_counter()
    if args.output is not None:
        _check_output_path(args.output, (".csv", ".mat"))
    model_cls, compiled, t_compile = _load_and_compile(args)
    output = args.output if args.output is not None else f"{compiled.name}.csv"
    if args.output is None:
        _check_output_path(output, (".csv",))
    try:
        opts = options_for(compiled, args.start_time, args.stop_time, args.interval,
                           args.tolerance, args.solver)
    except ModelError as e:
        raise CLIError(str(e), cause=e) from None
    if args.filter is None:
        args.filter = compiled.experiment.variable_filter
    interactive = (not args.quiet) and _isatty(sys.stderr)
    t_sim0 = _time.perf_counter()
    failure = None
    with _captured_stderr() as (terminal, chatter):
        bar = Progress(opts.start_time, opts.stop_time, stream=terminal, enabled=interactive)
        try:
            result = simulate(compiled, start_time=opts.start_time, stop_time=opts.stop_time,
                              interval=opts.interval, tolerance=opts.tolerance,
                              solver=opts.solver, progress=bar,
                              variable_filter=args.filter)
        except SimulationError as e:
            failure, result = e, e.result
        except ModelError as e:
            failure, result = e, None
        except Exception as e:  # noqa: BLE001 - a solver problem without a result
            failure, result = e, None
        finally:
            bar.close()
    t_sim = _time.perf_counter() - t_sim0
    _report_chatter(chatter[0], debug, args.quiet)

    if failure is not None and not isinstance(failure, SimulationError):
        if isinstance(failure, ModelError):
            raise CLIError(f"model {compiled.name}: " + _exception_message(
                failure, args.model_file, os.path.abspath(args.model_file),
                with_component=True), cause=failure)
        raise CLIError(f"simulation of {compiled.name} failed: {type(failure).__name__}: "
                       f"{failure}", code=EXIT_FAILED, cause=failure)
    if failure is not None:
        msg = f"simulation of {compiled.name} failed: {str(failure).strip()}"
        if result is not None and len(result):
            try:
                _write_result(result, output, args.filter)
            except CLIError as e:
                msg += f"\nthe partial result could not be written: {e}"
            else:
                msg += (f"\npartial result ({len(result)} rows, t = {result.time[0]:g} .. "
                        f"{result.time[-1]:g}) written to {output}")
        else:
            msg += "\nno result was computed, nothing written"
        raise CLIError(msg, code=EXIT_FAILED, cause=failure)

    if args.filter is not None and not result.filter(args.filter).names:
        _warn(f"--filter {args.filter!r} matches no variable; {output} holds time only")
    _write_result(result, output, args.filter)
    if not args.quiet:
        written = result.filter(args.filter) if args.filter is not None else result
        cols = 1 + len(written.names)
        status = result.status + (f": {result.message}" if result.status != "ok" and
                                  result.message else "")
        wall = _time.perf_counter() - wall0
        print(f"{output}: {len(result)} rows, {cols} columns, status {status}, wall time "
              f"{wall:.3g} s (compile {t_compile:.3g} s, simulation {t_sim:.3g} s)")
    return EXIT_OK


def _isatty(stream) -> bool:
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError):
        return False


def cmd_check(args) -> int:
    _, compiled, _ = _load_and_compile(args)
    if args.dump:
        parts = []
        for stage in args.dump:
            try:
                text = compiled.dump(stage)
            except Exception as e:  # noqa: BLE001 - a stage that cannot print itself
                raise CLIError(f"cannot print stage {stage!r}: {type(e).__name__}: {e}",
                               code=EXIT_FAILED, cause=e) from None
            parts.append(text if len(args.dump) == 1 else f"== {stage} ==\n{text}")
        print("\n\n".join(parts))
        return EXIT_OK
    print(compiled.report())
    exp = compiled.experiment
    interval = exp.interval if exp.interval else (exp.stop_time - exp.start_time) / 500.0
    solver = exp.solver or ("cvodes" if compiled.emitted.is_ode else "idas")
    print(f"  experiment: start {exp.start_time:g} s, stop {exp.stop_time:g} s, interval "
          f"{interval:g} s, tolerance {exp.tolerance:g}, solver {solver}")
    return EXIT_OK


def cmd_export_fmu(args) -> int:
    from .lang.component import ModelError
    from .fmu import FMUExportError, export_fmu
    if args.output:
        _check_output_path(args.output, (".fmu",))
    _, compiled, t_compile = _load_and_compile(args)
    path = args.output or f"{compiled.name}.fmu"
    if not args.output:
        _check_output_path(path, (".fmu",))
    t0 = _time.perf_counter()
    try:
        info = export_fmu(compiled, path, fmi_version=args.fmi_version,
                          fmu_type=args.fmu_type, tolerance=args.tolerance, info=True)
    except FMUExportError as e:
        raise CLIError(f"FMU export of {compiled.name} failed: {e}", code=EXIT_FAILED,
                       cause=e) from None
    except ModelError as e:
        raise CLIError(f"model {compiled.name}: {e}", cause=e) from None
    except OSError as e:
        raise CLIError(f"cannot write {path}: {e.strerror or e}", cause=e) from None
    for w in info.warnings:
        _warn(w)
    md = info.model_data
    kind = "Model Exchange" if args.fmu_type == "me" else "Co-Simulation"
    print(f"wrote {path}: FMI {args.fmi_version}.0 {kind}, {len(md.vars)} variables, "
          f"{md.nx} states, {len(md.ev_cross)} event indicators, "
          f"{sum(v.causality == 'parameter' for v in md.vars)} parameters "
          f"(compile {t_compile:.2f} s, export {_time.perf_counter() - t0:.2f} s)")
    return EXIT_OK


def split_signals(text: str) -> list[str]:
    """Split ``A,B[1,2],C`` on commas outside brackets."""
    out, cur, depth = [], [], 0
    for ch in text:
        if ch in "[(":
            depth += 1
        elif ch in "])":
            depth = max(0, depth - 1)
        if ch == "," and depth == 0:
            out.append("".join(cur).strip())
            cur = []
            continue
        cur.append(ch)
    out.append("".join(cur).strip())
    return [s for s in out if s]


def _read_result(path: str, label: str = ""):
    from .result import Result
    from .result.mat4 import Mat4Error
    from .result.result import ResultFileError
    what = f"{label} " if label else ""
    if not os.path.exists(path):
        raise CLIError(f"{what}{path}: no such file")
    if os.path.isdir(path):
        raise CLIError(f"{what}{path} is a folder, not a result file")
    try:
        return Result.read(path)
    except (ResultFileError, Mat4Error) as e:
        raise CLIError(str(e), cause=e) from None
    except (ValueError, OSError, UnicodeDecodeError) as e:
        raise CLIError(f"cannot read {what}{path}: {e}", cause=e) from None


def cmd_compare(args) -> int:
    from .result import compare
    from .result.compare import DEFAULT_ABS, DEFAULT_REL
    ref = _read_result(args.reference, "reference")
    res = _read_result(args.result, "result")
    signals = None
    if args.signals is not None:
        signals = split_signals(args.signals)
        if not signals:
            raise CLIError("--signals: no signal names given")
    rel = DEFAULT_REL if args.rel is None else args.rel
    abs_tol = DEFAULT_ABS if args.abs_tol is None else args.abs_tol
    try:
        report = compare(ref, res, rel=rel, abs_tol=abs_tol, signals=signals,
                         time_tol=args.time_tol)
    except KeyError as e:          # MissingSignalError
        raise CLIError(str(e), cause=e) from None
    except ValueError as e:
        raise CLIError(str(e), cause=e) from None
    print(report)
    return EXIT_OK if report.passed else EXIT_FAILED


def _has_display() -> bool:
    import matplotlib
    backend = matplotlib.get_backend().lower()
    if backend in ("agg", "pdf", "ps", "svg", "cairo", "pgf", "template") or \
            "inline" in backend:
        return False
    if sys.platform.startswith(("linux", "freebsd", "openbsd", "netbsd")):
        return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))
    return True


def cmd_plot(args) -> int:
    from .result import plot
    res = _read_result(args.result)
    missing = [v for v in args.variables if v not in res]
    if missing:
        lines = []
        for v in missing:
            hint = difflib.get_close_matches(v, res.names + list(res.parameters), n=4)
            lines.append(f"'{v}'" + (f" (did you mean {', '.join(hint)}?)" if hint else ""))
        raise CLIError(f"{args.result} has no variable {', '.join(lines)}")
    output = args.output
    said = None
    if output is None and not _has_display():
        output = os.path.splitext(args.result)[0] + ".png"
        said = f"no display: plot written to {output}"
    if output is not None:
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        formats = tuple("." + f for f in sorted(FigureCanvasAgg.get_supported_filetypes()))
        _check_output_path(output, formats)
    try:
        plot(res, args.variables, output=output)
    except KeyError as e:
        raise CLIError(str(e), cause=e) from None
    except OSError as e:
        raise CLIError(f"cannot write {output}: {e.strerror or e}", cause=e) from None
    except ValueError as e:
        raise CLIError(str(e), cause=e) from None
    if output is None:
        from matplotlib import pyplot
        pyplot.show()
    else:
        print(said or f"plot written to {output}")
    return EXIT_OK


if __name__ == "__main__":
    sys.exit(main())
