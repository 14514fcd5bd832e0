"""What an FMU needs from a compiled model: the functions to generate as C, the tables of
the runtime and the exposed variables of modelDescription.xml.

Everything is built from the public fields of :class:`acausal.compiler.pipeline.CompiledModel`
(the emitted system, the alias model, the instance tree) with the compiler's own
``build_initial_system`` called once more on a copy of the reduced model whose numeric start
values are symbols: then a start value set through the FMU (a state's initial value, a guess
of an iteration variable) reaches the initial system instead of being folded into it.

Sizes and symbols follow :class:`acausal.compiler.emit.EmittedSystem`: x states, z algebraic
iteration variables, p all Real parameters (dependent ones included; the FMU's independent
parameters p_i give p through ``pbind``), d discrete-time values, t time, s start values.
"""
from __future__ import annotations

import dataclasses
import math
import re
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from acausal.compiler.initial_system import build_initial_system
from acausal.lang.expressions import HOMOTOPY_LAMBDA, _INITIAL, active_table, time as TIME

from .guards import trace_parameter_checks

SX = ca.SX

# --- structured variable names -------------------------------------------------------------
_BNAME = r"(?:[A-Za-z_][A-Za-z0-9_]*|'(?:[^'\\]|\\.)+')"
_IDENT = rf"{_BNAME}(?:\[\d+(?:,\d+)*\])?(?:\.{_BNAME}(?:\[\d+(?:,\d+)*\])?)*"
_STRUCTURED = re.compile(rf"^(?:{_IDENT}|der\({_IDENT}(?:,\d+)?\))$")


def fmi_name(name: str) -> str:
    """The FMI structured name of a variable: der(der(x)) is written der(x,2)."""
    n = 0
    inner = name
    while inner.startswith("der(") and inner.endswith(")"):
        inner = inner[4:-1]
        n += 1
    if n >= 2:
        return f"der({inner},{n})"
    return name


def is_structured(name: str) -> bool:
    return bool(_STRUCTURED.match(name))


@dataclass
class Var:
    """One exposed variable of modelDescription.xml and its place in the runtime."""

    name: str
    type: str                       # Real, Boolean, Integer
    causality: str
    variability: str
    initial: str | None
    start: float | None
    kind: int                       # ACM_VK_*
    index: int = 0
    unit: str = ""
    display_unit: str = ""
    description: str = ""
    input_d: int = -1
    start_idx: int = -1
    derivative_of: "Var | None" = None
    nominal: float | None = None
    min: float | None = None
    max: float | None = None
    vr: int = 0
    # dependencies (lists of Var), filled for outputs, derivatives, initial unknowns
    deps: list = field(default_factory=list)
    init_deps: list = field(default_factory=list)


VK_TIME, VK_PARAM, VK_CPARAM, VK_VAR, VK_EVIND, VK_CONST = 0, 1, 2, 3, 4, 5
D_KINDS = {"condition": 0, "discrete": 1, "pre": 2, "input": 3, "special": 4,
           "lookup": 5}

# display units with known conversions (FMI: value_display = factor*value + offset)
DISPLAY_UNITS = {
    ("rad", "deg"): (180.0 / math.pi, 0.0),
    ("rad/s", "rpm"): (30.0 / math.pi, 0.0),
    ("rad/s", "deg/s"): (180.0 / math.pi, 0.0),
    ("K", "degC"): (1.0, -273.15),
    ("m", "mm"): (1000.0, 0.0),
    ("s", "ms"): (1000.0, 0.0),
    ("Pa", "bar"): (1e-5, 0.0),
}


def _vertcat(exprs):
    return ca.vertcat(*exprs) if len(exprs) else SX(0, 1)


def _dense_vec(M):
    """Column-major vector of a (dense) matrix expression."""
    return ca.vec(ca.densify(M))


class ModelData:
    """The FMU's view of one compiled model."""

    def __init__(self, compiled, fmi_version: int, fmu_type: str, tolerance: float | None):
        self.compiled = compiled
        self.fmi_version = fmi_version
        self.fmu_type = fmu_type
        em = compiled.emitted
        self.em = em
        self.name = compiled.name
        exp = compiled.experiment
        self.experiment = exp
        self.tolerance = float(tolerance if tolerance is not None else
                               (exp.tolerance if exp.tolerance else 1e-6))
        self.warnings: list[str] = []
        x, z, p, d, t = em.args()
        self.x, self.z, self.p, self.d, self.t = x, z, p, d, t
        self.nx, self.nz, self.np, self.nd = len(em.x), len(em.z), len(em.p), len(em.d)
        self.fv = compiled.flat.variables
        self._parameters()
        self._initial_system()
        self._divisor_guards()
        self._events()
        self._lookups()
        self._functions()
        self._tunability()
        self._variables()
        self._dependencies()
        self._directional()

    # --- parameters ---------------------------------------------------------------------
    def _parameters(self):
        em, tree = self.em, self.compiled.tree
        bindings = tree.bindings
        p_index = {n: k for k, n in enumerate(em.p_names)}
        self.pi_idx = [k for k, n in enumerate(em.p_names) if n not in bindings]
        self.pc_idx = [k for k, n in enumerate(em.p_names) if n in bindings]
        self.pi_sym = [em.p[k] for k in self.pi_idx]
        value: dict[str, SX] = {em.p_names[k]: em.p[k] for k in self.pi_idx}
        values = tree.values

        def resolve(name, depth=0):
            if name in value:
                return value[name]
            if name not in bindings:
                # a parameter that is no symbol of the model: its number
                v = SX(float(values[name]))
                value[name] = v
                return v
            if depth > 1000:
                raise RuntimeError(f"parameter binding cycle at {name}")
            expr = SX(bindings[name])
            deps = ca.symvar(expr)
            if deps:
                expr = ca.substitute(expr, ca.vertcat(*deps),
                                     ca.vertcat(*[resolve(s.name(), depth + 1) for s in deps]))
            value[name] = expr
            return expr

        self.p_full = [value[n] if n in value else resolve(n) for n in em.p_names]
        self.p_index = p_index
        # declarations (unit, description, min, max) of every parameter element
        self.p_decl = {}
        for pinst in tree.parameters.values():
            for ename, _, _ in pinst.elements:
                self.p_decl[ename] = pinst.decl
        self.pi_default = [float(em.p_values[k]) for k in self.pi_idx]
        # parameter checks (declared min/max/nonzero and validate()) as expressions of p
        self.guards, self.guard_expect, self.guard_text, self.unchecked, numeric = \
            trace_parameter_checks(self.compiled, dict(zip(em.p_names, em.p)))
        numeric = sorted(n for n in numeric if n in p_index)
        if numeric:
            self.warnings.append("parameter checks that compute with plain numbers hold for "
                                 "the exported values only: " + ", ".join(numeric[:12]) +
                                 (" ..." if len(numeric) > 12 else ""))

    def _divisor_guards(self):
        """Explicit solutions chosen at compile time divide by parameter expressions (the
        compiler's ``divisors``): values that make one zero are refused, as in-process."""
        seen = set()
        for sorted_system in (self.compiled.sorted, self.ini.sorted):
            for J, v, eq in getattr(sorted_system, "divisors", []) or []:
                key = str(J)
                if key in seen:
                    continue
                seen.add(key)
                self.guards.append(ca.ne(SX(J), 0))
                self.guard_expect.append(1.0)
                self.guard_text.append(f"{eq} is solved for {v.name()} by dividing by {J}"
                                       f" (give other values when the model is compiled)")

    # --- initial system with symbolic start values -----------------------------------------
    def _initial_system(self):
        comp = self.compiled
        reduced = comp.reduced
        am = reduced.alias
        inputs = set(am.flat.inputs)
        self.start_names: list[str] = []
        self.start_values: list[float] = []
        self.start_syms: list[SX] = []
        new_vars = {}
        for name, v in am.variables.items():
            if (v.variability == "continuous" and name not in inputs and v.start is not None
                    and v.start_expr is None):
                s = SX.sym(f"start({name})")
                self.start_names.append(name)
                self.start_values.append(float(v.start))
                self.start_syms.append(s)
                new_vars[name] = dataclasses.replace(v, start_expr=s)
            else:
                new_vars[name] = v
        ini = None
        if self.start_syms:
            try:
                am2 = dataclasses.replace(am, variables=new_vars)
                red2 = dataclasses.replace(reduced, alias=am2)
                with active_table(comp.tree.table):
                    ini = build_initial_system(red2, self._explicit_solver())
            except Exception as e:      # keep the compiler's own initial system
                self.warnings.append(f"start values are not settable ({type(e).__name__}: {e})")
                ini = None
        if ini is None:
            ini = comp.initial
            self.start_names, self.start_values, self.start_syms = [], [], []
        self.ini = ini
        self.n_start_cont = len(self.start_syms)
        # discrete variables assigned in when-clauses: their start is the value before the
        # first assignment (settable); discrete variables of discrete equations are computed
        em = self.em
        when_assigned = {em.d_names[k] for w in em.whens for k, _ in w["assigns"]}
        self.when_assigned = when_assigned
        for k, (n, kind) in enumerate(zip(em.d_names, em.d_kinds)):
            if kind == "discrete" and n in when_assigned:
                v = self.fv.get(n)
                self.start_names.append(n)
                self.start_values.append(0.0 if v is None or v.start is None else float(v.start))
                self.start_syms.append(SX.sym(f"start({n})"))
        self.start_index = {n: k for k, n in enumerate(self.start_names)}

    def _explicit_solver(self):
        """The compiler's decision rule for explicit solutions, with the compiled values
        (the same rule compile_model used for its initial system)."""
        reduced = self.compiled.reduced
        try:
            from acausal.compiler.sort_tear import ExplicitSolver
        except ImportError:          # a compiler without it takes the set of modes
            return frozenset(reduced.discrete)
        import inspect
        kwargs = {"values": self.compiled.tree.values}
        if "modes" in inspect.signature(ExplicitSolver).parameters:
            kwargs["modes"] = frozenset(reduced.discrete)
        return ExplicitSolver(**kwargs)

    # --- events -------------------------------------------------------------------------
    def _events(self):
        em = self.em
        x, z, t = self.x, self.z, self.t
        self.affine, self.strict = [], [bool(s) for s in em.crossing_strict]
        for c in em.crossings:
            time_only = (not ca.depends_on(c, x) if self.nx else True) and \
                        (not ca.depends_on(c, z) if self.nz else True) and ca.depends_on(c, TIME)
            aff = bool(time_only) and not ca.depends_on(ca.jacobian(c, TIME), TIME)
            self.affine.append(aff)
        self.ev_cross = [k for k, a in enumerate(self.affine) if not a]
        self.cond_d = [k for k, kind in enumerate(em.d_kinds) if kind == "condition"]
        if len(self.cond_d) != len(em.crossings):
            raise RuntimeError("the emitted system has a different number of conditions "
                               "and crossing functions")

    # --- time tables -----------------------------------------------------------------------
    def _lookups(self):
        """Time tables (``EmittedSystem.lookups``): discrete values t_origin and polynomial
        coefficients that the in-process solver takes from ``source.piece(t)`` at events.
        The FMU gets every piece from the experiment's start to beyond its stop time
        (twice the span), so it needs no Python; a run past the last piece is an error."""
        em = self.em
        exp = self.experiment
        t_start = float(exp.start_time)
        horizon = t_start + 2.0 * max(float(exp.stop_time) - t_start, 1.0)
        self.lookups = []
        for source, i_t0, idx in getattr(em, "lookups", []) or []:
            coef_d = [k for row in idx for k in row]
            ncoef = len(idx[0]) if idx else 0
            pieces = []          # (begin, next, origin, coefficients)
            t = t_start
            end_note = "the end of the exported pieces"
            while len(pieces) < 200000:
                try:
                    t0, coef, tn = source.piece(t)
                except Exception as e:   # noqa: BLE001 - outside the table: an error there
                    end_note = f"{type(e).__name__}: {e}"
                    break
                coef = np.asarray(coef, dtype=float)[:, :ncoef]
                pieces.append((t, float(tn), float(t0), coef.ravel().tolist()))
                if not tn > t:        # holds for this instant only (table end)
                    end_note = "the end of the table"
                    break
                if not math.isfinite(tn) or tn > horizon:
                    break
                t = float(tn)
            self.lookups.append(dict(t0_d=i_t0, coef_d=coef_d, pieces=pieces,
                                     end_note=end_note))

    # --- generated functions --------------------------------------------------------------
    def _functions(self):
        em, ini = self.em, self.ini
        x, z, p, d, t = self.x, self.z, self.p, self.d, self.t
        run = [x, z, p, d, t]
        names = ["x", "z", "p", "d", "t"]
        F = {}

        def fn(key, outs, args=run, argn=names):
            F[key] = ca.Function(f"acm_{key}", args, outs, argn,
                                 [f"o{i}" for i in range(len(outs))])

        ode = _vertcat(em.xdot)
        alg = _vertcat(em.alg)
        cross = _vertcat(em.crossings)
        fn("ode", [ode])
        fn("alg", [alg])
        fn("algz", [_dense_vec(ca.jacobian(alg, z))])
        self.out_expr = _vertcat(em.outputs)
        fn("out", [ca.densify(self.out_expr)])
        # magnitude of the two sides of each relation (zero = rhs - lhs): the event
        # indicators of Model Exchange are offset by a tiny fraction of it (see acm_engine.c)
        scales = []
        for c in em.crossings:
            c = SX(c)
            if c.is_op(ca.OP_SUB):
                scales.append(ca.fabs(c.dep(0)) + ca.fabs(c.dep(1)))
            else:
                scales.append(ca.fabs(c))
        fn("cross", [ca.densify(ca.vertcat(cross, _vertcat(scales)))])
        fn("tcross", [ca.densify(ca.vertcat(cross, ca.jacobian(cross, TIME)
                                            if em.crossings else SX(0, 1)))])
        fn("upd", [ca.densify(_vertcat([e for _, e in em.discrete_update]))])
        fn("whenc", [ca.densify(_vertcat([w["condition"] for w in em.whens]))])
        wv = []
        self.when_off = [0]
        self.when_target, self.when_nreinit = [], []
        for w in em.whens:
            for ix, e in w["reinits"]:
                wv.append(e)
                self.when_target.append(ix)
            for idx, e in w["assigns"]:
                wv.append(e)
                self.when_target.append(idx)
            self.when_nreinit.append(len(w["reinits"]))
            self.when_off.append(len(wv))
        fn("whenv", [ca.densify(_vertcat(wv))])
        self.when_initial = [bool(ca.depends_on(w["condition"], _INITIAL)) for w in em.whens]
        # pre() entries and the variables behind them
        out_index = {n: k for k, n in enumerate(em.out_names)}
        table = self.compiled.flat.table
        self.pre_d, pre_exprs = [], []
        for k, (name, kind) in enumerate(zip(em.d_names, em.d_kinds)):
            if kind == "pre":
                j = out_index.get(table.info[name].base)
                if j is not None:
                    self.pre_d.append(k)
                    pre_exprs.append(em.outputs[j])
        fn("pre", [ca.densify(_vertcat(pre_exprs))])
        jac = ca.vertcat(_dense_vec(ca.jacobian(ode, x)), _dense_vec(ca.jacobian(ode, z)),
                         _dense_vec(ca.jacobian(alg, x)))
        fn("jac", [jac])
        fn("assert", [ca.densify(_vertcat([SX(a[0]) for a in em.asserts]))])
        self.assert_text = [f"{a[1]} [{a[2] or 'the model'}]" for a in em.asserts]
        self.assert_level = [1 if len(a) > 3 and a[3] == "warning" else 0 for a in em.asserts]
        # initial system: (zi, p, d, t, s)
        comp = ini.composed
        zi = _vertcat(comp.z)
        s = _vertcat(self.start_syms)
        self.s_sym = s
        ires = _vertcat(comp.residuals)
        iargs = [zi, p, d, t, s]
        inames = ["zi", "p", "d", "t", "s"]
        fn("inires", [ca.densify(ires)], iargs, inames)
        fn("inijac", [_dense_vec(ca.jacobian(ires, zi))], iargs, inames)
        value = comp.value
        xs = [value.get(n, sym) for n, sym in zip(em.x_names, em.x)]
        zs = [value.get(sym.name(), sym) for sym in em.z]
        self.ini_x, self.ini_z = xs, zs
        fn("inipt", [ca.densify(_vertcat(xs)), ca.densify(_vertcat(zs))], iargs, inames)
        guesses = []
        for sym in comp.z:
            g = ini.guesses[sym.name()]
            guesses.append(SX(g))
        fn("iniguess", [ca.densify(_vertcat(guesses))], [p, s], ["p", "s"])
        fn("inired", [ca.densify(_vertcat([r for _, r in ini.redundant]))], iargs, inames)
        self.uses_homotopy = bool(ca.depends_on(ires, HOMOTOPY_LAMBDA)) if comp.z else False
        self.ini_res_text = [ini.sorted.equations[i].describe() for i in comp.residual_eq]
        self.ini_red_text = [e.describe() for e, _ in ini.redundant]
        self.ini_z_name = [sym.name() for sym in comp.z]
        self.nzi = len(comp.z)
        # parameters
        pis = _vertcat(self.pi_sym)
        F["pbind"] = ca.Function("acm_pbind", [pis], [ca.densify(_vertcat(self.p_full))],
                                 ["pi"], ["p"])
        F["guard"] = ca.Function("acm_guard", [p], [ca.densify(_vertcat(self.guards))],
                                 ["p"], ["g"])
        self.functions = F
        # start-value roles: exact (an initial condition), approx (a guess), unused
        self.start_role = {}
        eqs = ini.sorted.equations
        ic = [e.residual for e in eqs if getattr(e, "kind", "") in ("fixed-start",
                                                                      "default-start")]
        ic += [e.residual for e, _ in ini.redundant]
        ic_v = _vertcat(ic)
        g_v = _vertcat(guesses)
        all_ini = ca.vertcat(ires, _vertcat(xs), _vertcat(zs), g_v,
                             _vertcat([r for _, r in ini.redundant]))
        for k in range(self.n_start_cont):
            sk = self.start_syms[k]
            if not ca.depends_on(all_ini, sk):
                continue
            if ic and ca.depends_on(ic_v, sk):
                self.start_role[self.start_names[k]] = "exact"
            elif guesses and ca.depends_on(g_v, sk):
                self.start_role[self.start_names[k]] = "approx"
            else:
                self.start_role[self.start_names[k]] = "exact"
        for n in self.start_names[self.n_start_cont:]:
            self.start_role[n] = "exact"
        # d start values
        self.d_start, self.d_start_idx = [], []
        for k, (name, kind) in enumerate(zip(em.d_names, em.d_kinds)):
            val, idx = 0.0, -1
            if kind in ("discrete", "input"):
                v = self.fv.get(name)
                val = 0.0 if v is None or v.start is None else float(v.start)
                if kind == "discrete" and name in self.start_index:
                    idx = self.start_index[name]
            elif kind == "pre":
                base = table.info[name].base
                v = self.fv.get(base)
                val = 0.0 if v is None or v.start is None else float(v.start)
                if base in self.start_index and base in self.when_assigned:
                    idx = self.start_index[base]
            elif name == HOMOTOPY_LAMBDA.name():
                val = 1.0
            self.d_start.append(val)
            self.d_start_idx.append(idx)
        self.d_lambda = em.d_names.index(HOMOTOPY_LAMBDA.name())
        self.d_initial = em.d_names.index(_INITIAL.name())
        self.x_nominal = []
        for n in em.x_names:
            v = self.fv.get(n)
            nom = self.number(v.nominal) if v is not None else None
            self.x_nominal.append(abs(nom) if nom else 1.0)

    def number(self, value):
        """A numeric attribute (a number or a parameter expression at the defaults)."""
        if value is None:
            return None
        if isinstance(value, (int, float, np.integer, np.floating, bool)):
            return float(value)
        e = SX(value)
        if not e.is_constant() and self.np:
            e = ca.substitute(e, self.p, ca.DM(self.em.p_values))
        try:
            return float(ca.evalf(e))
        except Exception:
            return None

    # --- which parameters may change when -----------------------------------------------------
    def _tunability(self):
        """Tunable: enters the running system and nothing that only the initialisation uses;
        fixed: enters the initialisation (start values, initial equations, guesses); a
        parameter that enters nothing becomes a constant (setting it would change nothing)."""
        em, am = self.em, self.compiled.alias
        p = self.p
        run_exprs = [_vertcat(em.xdot), _vertcat(em.alg), self.out_expr, _vertcat(em.crossings),
                     _vertcat([e for _, e in em.discrete_update]),
                     _vertcat([w["condition"] for w in em.whens]),
                     _vertcat([e for w in em.whens for _, e in w["reinits"] + w["assigns"]]),
                     _vertcat([a[0] for a in em.asserts])]
        run_v = ca.vertcat(*run_exprs)
        init_only = [e.residual for e in am.initial_equations]
        init_only += [v.start_expr for v in am.variables.values() if v.start_expr is not None]
        init_only += [SX(self.ini.guesses[s.name()]) for s in self.ini.composed.z]
        init_only += [r for _, r in self.ini.redundant]
        init_v = _vertcat(init_only)
        pv = _vertcat([p[k] for k in range(self.np)])

        def uses(expr):
            """Which parameters p[k] enter expr (one structural pass, not one per k)."""
            if expr.numel() == 0 or self.np == 0:
                return [False] * self.np
            return list(ca.which_depends(expr, pv, 1, False))
        used_run = uses(run_v)
        used_init = uses(init_v) if init_only else [False] * self.np
        # also everything the initial system uses (the DAE at t0 included)
        all_init = ca.vertcat(_vertcat(self.ini.composed.residuals), _vertcat(self.ini_x),
                              _vertcat(self.ini_z))
        used_any_init = uses(all_init)
        pf = _vertcat(self.p_full)
        # influence[i, j]: p_full[i] depends on the independent parameter pi_sym[j]
        influence = ca.jacobian_sparsity(pf, _vertcat(self.pi_sym)) \
            if self.pi_idx and pf.numel() else None
        rows_of = {j: [] for j in range(len(self.pi_idx))}
        if influence is not None:
            for i, j in zip(*influence.get_triplet()):
                rows_of[j].append(i)
        self.pi_tunable = []
        self.pc_tunable = {}
        infl = {}
        for j, k in enumerate(self.pi_idx):
            ks = sorted(rows_of[j])
            infl[k] = ks
            if any(used_init[i] for i in ks):
                code = 0
            elif any(used_run[i] for i in ks):
                code = 1
            elif any(used_any_init[i] for i in ks):
                code = 0
            else:
                code = -1
            # a parameter read by a parameter check that could not be compiled is constant
            if em.p_names[k] in self.unchecked:
                code = -1
            self.pi_tunable.append(code)
        for k in self.pc_idx:
            srcs = [j for j, kk in enumerate(self.pi_idx) if k in infl[kk]]
            self.pc_tunable[k] = bool(srcs) and all(self.pi_tunable[j] == 1 for j in srcs)

    # --- exposed variables --------------------------------------------------------------------
    def _variables(self):
        em = self.em
        fv = self.fv
        vars_: list[Var] = []
        self.vars = vars_
        vars_.append(Var("time", "Real", "independent", "continuous", None, None, VK_TIME,
                         unit="s", description="Simulation time"))
        for j, k in enumerate(self.pi_idx):
            name = em.p_names[k]
            decl = self.p_decl.get(name)
            code = self.pi_tunable[j]
            if code < 0:
                causality, variability = "local", "constant"
            else:
                causality, variability = "parameter", "tunable" if code == 1 else "fixed"
            desc = decl.description if decl is not None else ""
            if code < 0:
                reason = ("read by a parameter check that cannot be compiled"
                          if name in self.unchecked else "enters no equation")
                desc = (desc + " " if desc else "") + f"(constant: {reason})"
            vars_.append(Var(name, "Real", causality, variability, "exact", self.pi_default[j],
                             VK_PARAM, j, unit=decl.unit if decl is not None else "",
                             description=desc,
                             min=decl.min if decl is not None and decl.min is not None else None,
                             max=decl.max if decl is not None and decl.max is not None else None))
        for k in self.pc_idx:
            name = em.p_names[k]
            decl = self.p_decl.get(name)
            vars_.append(Var(name, "Real", "calculatedParameter",
                             "tunable" if self.pc_tunable[k] else "fixed", "calculated", None,
                             VK_CPARAM, k, unit=decl.unit if decl is not None else "",
                             description=decl.description if decl is not None else ""))
        # structural parameters (flags, sizes, choices): constants of the FMU; they shaped
        # the equations when the model was compiled
        self.const_values, self.const_strings = [], []
        for comp in self.compiled.tree.components:
            for local, value in getattr(comp, "_structural", {}).items():
                name = comp.full_name(local)
                if isinstance(value, (bool, np.bool_)):
                    typ, num = "Boolean", float(bool(value))
                elif isinstance(value, (int, np.integer)):
                    typ, num = "Integer", float(value)
                elif isinstance(value, (float, np.floating)) and math.isfinite(value):
                    typ, num = "Real", float(value)
                elif isinstance(value, str):
                    typ, num = "String", None
                else:
                    continue          # tables, lists, functions: not a scalar
                if name in {v.name for v in vars_} or not is_structured(name):
                    continue
                if typ == "String":
                    index = len(self.const_strings)
                    self.const_strings.append(value)
                    start = value
                else:
                    index = len(self.const_values)
                    self.const_values.append(num)
                    start = num
                vars_.append(Var(name, typ, "local", "constant", "exact", start, VK_CONST,
                                 index, description="structural parameter (fixed when the "
                                 "model was compiled)"))
        x_index = {n: k for k, n in enumerate(em.x_names)}
        der_of = {s.name(): k for k, s in enumerate(self.compiled.reduced.state_derivatives)}
        d_index = {n: k for k, n in enumerate(em.d_names)}
        inputs = set(self.compiled.flat.inputs)
        disc_kind = {n: kind for n, kind in zip(em.d_names, em.d_kinds)}
        self.state_vars = [None] * self.nx
        self.der_vars = [None] * self.nx
        seen = {v.name for v in vars_}
        for j, name in enumerate(em.out_names):
            v = fv.get(name)
            xname = fmi_name(name)
            if xname in seen:
                self.warnings.append(f"variable {name} appears twice; the second is not exposed")
                continue
            seen.add(xname)
            vtype = v.vtype if v is not None else float
            typ = "Boolean" if vtype is bool else "Integer" if vtype is int else "Real"
            top_output = (v is not None and v.causality == "output" and "." not in name)
            causality = "output" if top_output else "local"
            unit = v.unit if v is not None and typ == "Real" else ""
            desc = v.description if v is not None else ""
            nominal = self.number(v.nominal) if v is not None and typ == "Real" else None
            vmin = self.number(v.min) if v is not None else None
            vmax = self.number(v.max) if v is not None else None
            if name.startswith("der(") and not unit:
                base = fv.get(name[4:-1])
                if base is not None and base.unit:
                    unit = base.unit + "/s"
            var = Var(xname, typ, causality, "continuous", "calculated", None, VK_VAR, j,
                      unit=unit, description=desc, nominal=nominal, min=vmin, max=vmax,
                      display_unit=(getattr(v, "display_unit", "") or "") if v is not None else "")
            if name in inputs:
                var.causality = "input"
                var.initial = None
                var.variability = "continuous" if typ == "Real" else "discrete"
                var.input_d = d_index[name]
                var.start = self.number(v.start) if v is not None and v.start is not None \
                    else 0.0
            elif disc_kind.get(name) == "discrete" or (v is not None and
                                                       v.variability == "discrete"):
                var.variability = "discrete"
                if name in self.when_assigned and name in self.start_index:
                    var.initial = "exact"
                    var.start_idx = self.start_index[name]
                    var.start = self.start_values[var.start_idx]
            else:
                role = self.start_role.get(name)
                if role in ("exact", "approx"):
                    var.initial = role
                    var.start_idx = self.start_index[name]
                    var.start = self.start_values[var.start_idx]
            if typ != "Real" and var.variability == "continuous":
                var.variability = "discrete"
            if name in x_index:
                self.state_vars[x_index[name]] = var
            if name in der_of:
                self.der_vars[der_of[name]] = var
            vars_.append(var)
        missing = [em.x_names[k] for k in range(self.nx) if self.state_vars[k] is None]
        missing += [self.compiled.reduced.state_derivatives[k].name() for k in range(self.nx)
                    if self.der_vars[k] is None]
        if missing:
            raise RuntimeError("states or derivatives without an output value: " +
                               ", ".join(missing))
        for k in range(self.nx):
            self.der_vars[k].derivative_of = self.state_vars[k]
            if self.der_vars[k].initial == "exact" and self.der_vars[k].start_idx < 0:
                self.der_vars[k].initial = "calculated"
        # event indicators (FMI 3 lists them as variables)
        self.ev_vars = []
        if self.fmi_version == 3:
            for i, c in enumerate(self.ev_cross):
                ev = Var(f"_eventIndicator[{i + 1}]", "Real", "local", "continuous",
                         "calculated", None, VK_EVIND, i,
                         description=f"crossing function of {em.crossing_text[c][:200]}")
                vars_.append(ev)
                self.ev_vars.append(ev)
        for k, var in enumerate(vars_):
            var.vr = k
        self.naming = "structured" if all(is_structured(v.name) for v in vars_) else "flat"
        self.outputs = [v for v in vars_ if v.causality == "output"]
        # units used
        self.units = {}
        for var in vars_:
            if var.type == "Real" and var.unit:
                self.units.setdefault(var.unit, {})
                du = var.display_unit
                if du and (var.unit, du) in DISPLAY_UNITS:
                    self.units[var.unit][du] = DISPLAY_UNITS[(var.unit, du)]
                elif du:
                    var.display_unit = ""

    # --- structural dependencies ----------------------------------------------------------------
    def _dependencies(self):
        em = self.em
        x, z = self.x, self.z
        inputs = [k for k, kind in enumerate(em.d_kinds) if kind == "input"]
        u = _vertcat([self.d[k] for k in inputs])
        input_var = {v.input_d: v for v in self.vars if v.input_d >= 0}
        known_ct = list(self.state_vars) + [input_var[k] for k in inputs]
        # continuous time: dependencies on states and inputs, through z as well
        alg = _vertcat(em.alg)
        ku = ca.vertcat(x, u)
        z_deps = set()
        if self.nz and ku.numel():
            sp = ca.jacobian(alg, ku).sparsity()
            z_deps = set(sp.get_col())

        def ct_deps(exprs):
            e = _vertcat(exprs)
            out = []
            if not e.numel():
                return out
            sp_ku = ca.jacobian(e, ku).sparsity() if ku.numel() else None
            sp_z = ca.jacobian(e, z).sparsity() if self.nz else None
            rows_ku = [set() for _ in range(e.numel())]
            if sp_ku is not None:
                for r, c in zip(sp_ku.row(), sp_ku.get_col()):
                    rows_ku[r].add(c)
            if sp_z is not None:
                for r in set(sp_z.row()):
                    rows_ku[r] |= z_deps
            for r in rows_ku:
                out.append([known_ct[c] for c in sorted(r)])
            return out

        out_vars = self.outputs
        for v, deps in zip(out_vars, ct_deps([em.outputs[v.index] for v in out_vars])):
            v.deps = deps
        for k, deps in enumerate(ct_deps(list(em.xdot))):
            self.der_vars[k].deps = deps
        for v, deps in zip(self.ev_vars, ct_deps([em.crossings[c] for c in self.ev_cross])):
            v.deps = deps
        self.der_deps = [self.der_vars[k].deps for k in range(self.nx)]
        # initialisation: dependencies on independent parameters, exact start values, inputs
        pis = _vertcat(self.pi_sym)
        pf = _vertcat(self.p_full)
        s = self.s_sym
        zi = _vertcat(self.ini.composed.z)
        par_vars = [v for v in self.vars if v.kind == VK_PARAM and v.causality == "parameter"]
        par_of_pi = {v.index: v for v in par_vars}
        exact_start = [v for v in self.vars if v.start_idx >= 0 and v.initial == "exact"]
        start_of = {v.start_idx: v for v in exact_start}
        knowns = ca.vertcat(pis, s, u)
        known_vars = ([par_of_pi.get(j) for j in range(len(self.pi_sym))] +
                      [start_of.get(k) for k in range(s.numel())] +
                      [input_var[k] for k in inputs])

        def subst_p(e):
            return ca.substitute(e, self.p, pf) if self.np else e

        ires = subst_p(_vertcat(self.ini.composed.residuals))
        zi_deps = set()
        if self.nzi and knowns.numel():
            zi_deps = set(ca.jacobian(ires, knowns).sparsity().get_col())
        x0 = subst_p(_vertcat(self.ini_x))
        z0 = subst_p(_vertcat(self.ini_z))

        def at_init(e):
            e = subst_p(e)
            if self.nx:
                e = ca.substitute(e, x, x0)
            if self.nz:
                e = ca.substitute(e, z, z0)
            return e

        def init_deps(exprs):
            e = _vertcat(exprs)
            rows = [set() for _ in range(e.numel())]
            if not e.numel():
                return []
            if knowns.numel():
                sp = ca.jacobian(e, knowns).sparsity()
                for r, c in zip(sp.row(), sp.get_col()):
                    rows[r].add(c)
            if self.nzi:
                sp = ca.jacobian(e, zi).sparsity()
                for r in set(sp.row()):
                    rows[r] |= zi_deps
            return [[known_vars[c] for c in sorted(r) if known_vars[c] is not None]
                    for r in rows]

        self.initial_unknowns = []
        for v in self.vars:
            if v.causality == "output" and v.initial in ("approx", "calculated"):
                self.initial_unknowns.append(v)
            elif v.causality == "calculatedParameter":
                self.initial_unknowns.append(v)
        for k in range(self.nx):
            for v in (self.state_vars[k], self.der_vars[k]):
                if v.initial in ("approx", "calculated") and v not in self.initial_unknowns:
                    self.initial_unknowns.append(v)
        self.initial_unknowns.sort(key=lambda v: v.vr)
        exprs = []
        for v in self.initial_unknowns:
            if v.kind == VK_CPARAM:
                exprs.append(pf[v.index])
            else:
                exprs.append(at_init(em.outputs[v.index]))
        for v, deps in zip(self.initial_unknowns, init_deps(exprs)):
            v.init_deps = [dv for dv in deps if dv is not v]

    # --- directional derivatives ------------------------------------------------------------
    def _directional(self):
        """``dd``: forward-mode directional derivatives (CasADi ``jtimes``) of the state
        derivatives and the outputs, and of the loop residuals, in the direction
        (dx, du, dz) of the states, the continuous inputs and the iteration variables:

            dd(x, z, p, d, t, dx, du, dz) -> ([d ode; d outputs], d alg)

        The runtime eliminates z by the implicit function theorem: the first call with
        dz = 0 gives r = g_x dx + g_u du, then dz = -g_z^-1 r (LU of ``algz``), and a
        second call with that dz gives the total derivatives."""
        em = self.em
        x, z = self.x, self.z
        self.u_d = [k for k, kind in enumerate(em.d_kinds) if kind == "input"]
        u = _vertcat([self.d[k] for k in self.u_d])
        sx = SX.sym("dx", self.nx)
        su = SX.sym("du", len(self.u_d))
        sz = SX.sym("dz", self.nz)
        wrt = ca.vertcat(x, u, z)
        seed = ca.vertcat(sx, su, sz)
        ode = _vertcat(em.xdot)
        outs = _vertcat([em.outputs[v.index] for v in self.outputs])
        alg = _vertcat(em.alg)

        def fwd(e):
            if not e.numel() or not wrt.numel():
                return SX.zeros(e.numel(), 1)
            return ca.densify(ca.jtimes(e, wrt, seed))

        self.functions["dd"] = ca.Function(
            "acm_dd", [x, z, self.p, self.d, self.t, sx, su, sz],
            [ca.vertcat(fwd(ode), fwd(outs)), fwd(alg)],
            ["x", "z", "p", "d", "t", "dx", "du", "dz"], ["o0", "o1"])
        u_pos = {k: i for i, k in enumerate(self.u_d)}
        out_pos = {v.vr: i for i, v in enumerate(self.outputs)}
        x_of = {v.vr: k for k, v in enumerate(self.state_vars)}
        der_of = {v.vr: k for k, v in enumerate(self.der_vars)}
        self.vr_state = [x_of.get(v.vr, -1) for v in self.vars]
        self.vr_der = [der_of.get(v.vr, -1) for v in self.vars]
        self.vr_output = [out_pos.get(v.vr, -1) for v in self.vars]
        self.vr_u = [u_pos.get(v.input_d, -1) if v.input_d >= 0 and v.type == "Real" else -1
                     for v in self.vars]

    # --- tables for model.c ---------------------------------------------------------------------
    def sizes(self):
        em = self.em
        return dict(nx=self.nx, nz=self.nz, np=self.np, npi=len(self.pi_idx), nd=self.nd,
                    nlookup=len(self.lookups), nconst=len(self.const_values),
                    nconststr=len(self.const_strings),
                    nout=len(em.out_names), ncross=len(em.crossings),
                    nupd=len(em.discrete_update), nwhen=len(em.whens),
                    nwhenv=self.when_off[-1], npre=len(self.pre_d), nzi=self.nzi,
                    nred=len(self.ini.redundant), nguard=len(self.guards),
                    nassert=len(em.asserts), nstart=len(self.start_names), nvr=len(self.vars),
                    nev=len(self.ev_cross), ncond=len(self.cond_d), nu=len(self.u_d),
                    ny=len(self.outputs))

    def default_values(self):
        """Numeric check of the functions at the defaults (used by the tests)."""
        return np.array(self.pi_default)
