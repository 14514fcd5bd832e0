"""Stage 9, simulation: the run of a compiled model.

The run is split into segments at time events (instants known in advance: relations of
time and parameters, such as a Step's startTime, and time-table breakpoints). Each segment is
integrated by SUNDIALS through ``casadi.integrator`` (CVODES for an ODE, IDAS for an index-1
DAE), or on request by the Radau IIA integrator of :mod:`.radau`, on the output grid in
chunks; between events every condition is frozen, so the integrator sees a smooth model. A
Simulator holds function buffers bound to its work arrays: one thread at a time may run it.
After each chunk the crossings are checked and located, and
at an event the result gets the left limit, the event iteration runs and the result gets the
right limit (:mod:`.events`); ``terminate`` ends the run with status 'terminated'. Where the
states chosen at compile time stop determining the algebraic variables, states are chosen
again (dynamic state selection). A solver failure raises :class:`SimulationError` carrying the
result computed up to the failure. Time tables: :mod:`.tables`; result columns: :mod:`.output`.
"""
from __future__ import annotations

import time as _time
from dataclasses import dataclass

import casadi as ca
import numpy as np

from ..lang.component import ModelError
from ..lang.expressions import HOMOTOPY_LAMBDA, _INITIAL, time as TIME
from ..result import Result
from .errors import IntegrationFailure, SimulationError
from .events import MAX_EVENT_ITERATIONS, EventHandling
from .initialize import Initializer
from .output import ResultAssembly, Rows, merge_parts
from .radau import RadauIntegrator
from .tables import TimeTables

CHUNK = 100000          # output points per integrator call (a restart costs accuracy and time)
MAX_DET_SIZE = 8
CHUNK_WITH_CROSSINGS = 500   # with state events: look for crossings at least this often


@dataclass
class SimulationOptions:
    start_time: float
    stop_time: float
    interval: float
    tolerance: float
    solver: str          # 'cvodes', 'idas' or 'radau'
    event_tolerance: float = 1e-12


class Simulator(EventHandling, TimeTables, ResultAssembly):
    """Compiled numeric functions of one model, reusable for many runs.

    This module holds the run (integration between events, chunks, failures, dynamic state
    selection); the event handling (crossings, location, event iteration) is in
    :mod:`.events`, the time tables evaluated inside the integrator in :mod:`.tables`, the
    result assembly in :mod:`.output`."""

    def __init__(self, compiled):
        self.compiled = compiled
        em = compiled.emitted
        self.em = em
        a = em.args()
        self.nx, self.nz = len(em.x), len(em.z)
        x, z, p, d, t = a
        self.dae = {"x": x, "z": z, "p": ca.vertcat(p, d), "t": t,
                    "ode": ca.vertcat(*em.xdot) if em.xdot else ca.SX(0, 1)}
        if self.nz:
            self.dae["alg"] = ca.vertcat(*em.alg)
        # time tables with timeEvents other than Always: the integrator evaluates their
        # pieces as a function of time (see prepare_lookups)
        self.timed_lookups = [lk for lk in em.lookups
                              if getattr(lk[0], "timeEvents", "Always") != "Always"]
        self._pieces = {}
        self._lookup_range = None
        self.dae_integrated = self.dae
        fn = em.functions()
        self.f_out = fn["outputs"]
        self.f_ode = fn["ode"]
        cross = ca.vertcat(*em.crossings) if em.crossings else ca.SX(0, 1)
        self.f_cross = fn["crossings"]
        self.strict = np.array(em.crossing_strict, dtype=bool)
        self.cond_idx = np.array([k for k, kind in enumerate(em.d_kinds) if kind == "condition"],
                                 dtype=int)
        # time events: crossings that depend on time and parameters/discretes only
        self.time_only = np.array([not (ca.depends_on(c, x) or ca.depends_on(c, z))
                                   and ca.depends_on(c, TIME) for c in em.crossings], dtype=bool)
        self.affine = np.array([bool(to) and not ca.depends_on(ca.jacobian(c, TIME), TIME)
                                for c, to in zip(em.crossings, self.time_only)], dtype=bool)
        self.state_cross = ~self.affine
        self.f_time = ca.Function("time_cross", a, [cross, ca.jacobian(cross, TIME)])
        # d/dt of the crossing functions along the trajectory (z held), for the dip check
        xdot = ca.vertcat(*em.xdot) if em.xdot else ca.SX(0, 1)
        dcross = ca.jtimes(cross, x, xdot) + ca.jacobian(cross, TIME) if self.nx else \
            ca.jacobian(cross, TIME)
        self.f_cross_slope = ca.Function("cross_slope", a, [cross, dcross])
        # discrete updates, when-clauses
        self.upd_idx = np.array([k for k, _ in em.discrete_update], dtype=int)
        self.f_upd = ca.Function("discrete", a, [ca.vertcat(*[e for _, e in em.discrete_update])
                                                 if em.discrete_update else ca.SX(0, 1)])
        self.whens = em.whens
        if em.whens:
            self.f_whencond = ca.Function("when_cond", a, [ca.vertcat(*[w["condition"]
                                                                        for w in em.whens])])
            self.f_when = []
            for w in em.whens:
                outs = [e for _, e in w["reinits"]] + [e for _, e in w["assigns"]]
                self.f_when.append(ca.Function("when", a, [ca.vertcat(*outs) if outs
                                                           else ca.SX(0, 1)]))
            self.when_initial = [ca.depends_on(w["condition"], _INITIAL) for w in em.whens]
        # pre() values: where their base value comes from
        out_index = {n: k for k, n in enumerate(em.out_names)}
        table = compiled.flat.table
        self.pre_map = []
        for k, (name, kind) in enumerate(zip(em.d_names, em.d_kinds)):
            if kind == "pre":
                base = table.info[name].base
                self.pre_map.append((k, out_index.get(base)))
        self.i_lambda = em.d_names.index(HOMOTOPY_LAMBDA.name())
        self.i_initial = em.d_names.index(_INITIAL.name())
        self.polish_levels = []
        if self.nz:
            # the Jacobian of the algebraic equations w.r.t. the iteration variables changes
            # sign where the chosen states stop determining the rest (the selection made at
            # the start values is singular there)
            Jz = ca.jacobian(self.dae["alg"], z)
            #: the determinant is formed symbolically up to MAX_DET_SIZE iteration variables;
            #: larger selections are not watched (f_alg_det is 1)
            self.watch_selection = self.nz <= MAX_DET_SIZE
            self.f_alg_det = ca.Function("alg_det", a, [ca.det(Jz) if self.watch_selection
                                                         else ca.SX(1)])
            # one Newton step on the algebraic equations (for polishing output points), with
            # a numeric sparse LU (a symbolic solve grows with the cube of the loop size)
            f_jac = ca.Function("alg_jac", a, [Jz])
            f_res = ca.Function("alg_res", a, [self.dae["alg"]])
            self.polish_levels = self.polishing_levels(Jz)
            mx = [ca.MX.sym(f"a{k}", s.sparsity()) for k, s in enumerate(a)]
            self.f_newton = ca.Function("alg_newton", mx, [mx[1] - ca.solve(
                f_jac(*mx), f_res(*mx), "csparse")])
            g = ca.Function("g", [z, x, p, d, t], [self.dae["alg"]])
            self.alg_solver = ca.rootfinder("alg_solve", "newton", g,
                                            {"abstol": 1e-12, "max_iter": 50,
                                             "error_on_fail": True})
        self.f_assert = ca.Function("asserts", a, [ca.vertcat(*[c for c, *_ in em.asserts])
                                                   if em.asserts else ca.SX(0, 1)])
        divisors = compiled.sorted.divisors + compiled.initial.sorted.divisors
        self.divisor_text = [f"{eq} is solved for {v.name()} by dividing by {J}"
                             for J, v, eq in divisors]
        self.f_divisors = ca.Function("divisors", [p], [ca.vertcat(*[J for J, _, _ in divisors])
                                                        if divisors else ca.SX(0, 1)])
        self.initializer = Initializer(compiled)
        self.out_names = em.out_names
        self._maps = {}

    # --- helpers --------------------------------------------------------------------------
    MAP_BLOCK = 128

    def mapped(self, f, n):
        """f evaluated column by column over n columns: blocks of MAP_BLOCK columns through
        one f.map(MAP_BLOCK) built once per function (building a map costs tens of ms; the
        last block is padded with copies of its last column), called through a casadi
        FunctionBuffer on numpy memory (half the time of a call with DM conversions). Returns
        a callable of the column arrays (an argument of one column is the same for every
        point); one array per output of f (a tuple when f has several), the columns of a
        matrix output side by side point after point."""
        # keyed by the function object itself (kept alive by the cache, so that its id is
        # never reused by another function); a result filter's function is replaced when
        # the filter changes, and its map with it
        key = id(f)
        cached = self._maps.get(key)
        if cached is None or cached[0] is not f:
            dense = f
            if not all(f.sparsity_out(k).is_dense() for k in range(f.n_out())):
                args = f.mx_in()
                dense = ca.Function(f.name() + "_dense", args,
                                    [ca.densify(o) for o in f.call(args)])
            fm = dense.map(self.MAP_BLOCK)
            cached = self._maps[key] = (f, fm, *fm.buffer())
        _, fm, buf, run = cached
        B = self.MAP_BLOCK
        blocks = -(-n // B)

        def call(*args):
            # column-major memory of a (rows x B) block = a C-ordered (B x rows) array; an
            # argument the same for every point is one such block, bound once
            per_point, fixed = [], []
            for k, x in enumerate(args):
                x = np.asarray(x, dtype=float)
                if x.ndim != 2 or x.shape[0] != f.nnz_in(k) or x.shape[0] != f.numel_in(k) \
                        or x.shape[1] not in (1, n):
                    raise ValueError(f"mapped {f.name()}: argument {k} has shape {x.shape}; "
                                     f"expected ({f.numel_in(k)}, 1 or {n}), dense")
                if x.shape[1] == n and n != 1:
                    xt = np.empty((blocks * B, x.shape[0]))
                    xt[:n] = x.T
                    xt[n:] = x[:, -1] if n else 0.0
                    per_point.append((k, xt))
                else:
                    xt = np.ascontiguousarray(np.broadcast_to(x.T, (B, x.shape[0])))
                    fixed.append(xt)
                    if xt.shape[1]:
                        buf.set_arg(k, memoryview(xt))
            outs = [np.empty((blocks * B * f.size2_out(k), f.size1_out(k)))
                    for k in range(f.n_out())]
            for b in range(blocks):
                for k, xt in per_point:
                    if xt.shape[1]:
                        buf.set_arg(k, memoryview(xt[b * B:(b + 1) * B]))
                for k, o in enumerate(outs):
                    w = B * f.size2_out(k)
                    buf.set_res(k, memoryview(o[b * w:(b + 1) * w]))
                run()
            arrays = tuple(o[:n * f.size2_out(k)].T for k, o in enumerate(outs))
            return arrays if len(arrays) > 1 else arrays[0]
        return call

    def solve_alg(self, x, z, p, d, t):
        """The algebraic variables at (x, p, d, t), by Newton from z. The rootfinder asks for
        residuals below 1e-12; where rounding keeps them above (large forces, many terms),
        plain Newton steps are taken until the step itself is at rounding level."""
        if not self.nz:
            return z
        try:
            return np.array(self.alg_solver(z, x, p, d, t)).ravel()
        except RuntimeError:
            pass
        zk = np.asarray(z, dtype=float)
        for _ in range(20):
            zn = np.array(self.f_newton(x, zk, p, d, t)).ravel()
            step = np.max(np.abs(zn - zk))
            zk = zn
            if step <= 1e-10 * (1.0 + np.max(np.abs(zk))):
                return zk
        raise SimulationError(f"the algebraic equations have no solution near the current "
                              f"point at t = {t:.10g} (Newton on {self.nz} iteration "
                              f"variables did not converge)")

    def integrate(self, t0, x, z, p, d, times, opts):
        if self.nx == 0:
            Z = np.column_stack([self.solve_alg(x, z, p, d, t) for t in times]) if self.nz \
                else np.zeros((0, len(times)))
            return np.zeros((0, len(times))), Z
        if opts.solver == "radau":
            return self._radau(opts.tolerance).integrate(float(t0), times, x, z,
                                                          np.concatenate([p, d]))
        options = self._integrator_options(opts)
        pd = np.concatenate([p, d])
        try:
            return self._run_integrator(self._integrator(opts.solver, t0, times, options),
                                        x, z, pd, len(times))
        except RuntimeError as err:
            if "IDACalcIC" not in str(err):
                raise
            # IDAS' own consistent-initial-value search can fail where (x, z) is already
            # consistent (a restart between output points): start from it as it is
            options["calc_ic"] = False
            return self._run_integrator(self._integrator(opts.solver, t0, times, options),
                                        x, z, pd, len(times))

    #: integrators kept for reuse (a run with the same grid and options, e.g. a parameter
    #: study, skips building them again: SP7 0.2 s of its 1.5 s)
    INTEGRATOR_CACHE = 4

    def _integrator(self, solver, t0, times, options):
        """casadi.integrator of the integrated DAE from t0 over the output times, built once
        per (DAE, solver, grid, options) among the last INTEGRATOR_CACHE ones."""
        grid = tuple(map(float, times))
        key = (id(self.dae_integrated), solver, float(t0), grid,
               tuple(sorted((k, tuple(v) if isinstance(v, list) else v)
                            for k, v in options.items())))
        cache = self.__dict__.setdefault("_integrators", {})
        hit = cache.get(key)
        if hit is not None and hit[0] is self.dae_integrated:
            cache[key] = cache.pop(key)             # most recently used last
            return hit[1]
        F = ca.integrator("F", solver, self.dae_integrated, float(t0), list(grid), options)
        cache[key] = (self.dae_integrated, F)
        while len(cache) > self.INTEGRATOR_CACHE:
            cache.pop(next(iter(cache)))
        return F

    def _run_integrator(self, F, x, z, pd, n):
        """(X, Z) at the n output points of integrator F from (x, z) with parameters pd,
        evaluated through a FunctionBuffer on numpy memory (no DM conversions of the
        results; column-major (nx x n) = C-ordered (n x nx))."""
        buf, run = F.buffer()
        x0, z0, pd = (np.ascontiguousarray(v, dtype=float) for v in (x, z, pd))
        X, Z = np.full((n, self.nx), np.nan), np.full((n, self.nz), np.nan)
        for name, v in (("x0", x0), ("z0", z0), ("p", pd)):
            if v.size:
                buf.set_arg(F.index_in(name), memoryview(v))
        buf.set_res(F.index_out("xf"), memoryview(X))
        if self.nz:
            buf.set_res(F.index_out("zf"), memoryview(Z))
        try:
            run()
        except RuntimeError as err:     # SUNDIALS wrote the output points it reached
            raise IntegrationFailure.from_outputs(str(err), X, Z) from err
        return X.T, Z.T

    #: integrator steps from one output point to the next at the most (then the run fails
    #: with the result kept)
    MAX_STEPS = 100000

    def _radau(self, tol):
        """The Radau IIA integrator of the integrated DAE at relative tolerance tol (the
        absolute tolerances as for IDAS); the last one is kept for the next call with the
        same DAE, tolerance and step limit."""
        key = (self.dae_integrated, tol, self.MAX_STEPS)
        cached = getattr(self, "_radau_integrator", None)
        if cached is None or cached[0][0] is not key[0] or cached[0][1:] != key[1:]:
            atol = self._absolute_tolerances(tol)
            cached = self._radau_integrator = (key, RadauIntegrator(
                self.dae_integrated, tol, tol * 1e-2 if atol is None else atol,
                max_steps=self.MAX_STEPS))
        return cached[1]

    #: absolute tolerance (times the nominal value where there is one) of the accelerations
    #: of an index-reduced system: far above their size, so out of IDAS' error test in effect
    ACCELERATION_ATOL = 1e3

    def _absolute_tolerances(self, tol):
        """Per variable (states, then algebraic): tol * |nominal| where the variable has a
        nominal value (Modelica's convention), else tol * 1e-2; the accelerations
        (_accelerations) ACCELERATION_ATOL * (|nominal| or 1). None when no variable has a
        nominal value and there are no accelerations (then the scalar tol * 1e-2 applies).
        Used with IDAS and Radau (CasADi's CVODES takes a scalar)."""
        if not hasattr(self, "_nominals"):
            variables = self.compiled.alias.variables
            nominal = [self._nominal_value(getattr(variables.get(s.name()), "nominal", None))
                       for s in list(self.em.x) + list(self.em.z)]
            self._nominals = None if all(n is None for n in nominal) else \
                np.array([abs(n) if n else np.nan for n in nominal])
            self._acceleration_mask = np.zeros(self.nx + self.nz, dtype=bool)
            self._acceleration_mask[self.nx + self._accelerations()] = True
        if self._nominals is None and not self._acceleration_mask.any():
            return None
        nominal = np.full(self.nx + self.nz, np.nan) if self._nominals is None \
            else self._nominals
        atol = np.where(np.isnan(nominal), tol * 1e-2, tol * nominal)
        return np.where(self._acceleration_mask,
                        self.ACCELERATION_ATOL * np.where(np.isnan(nominal), 1.0, nominal),
                        atol)

    def _accelerations(self) -> np.ndarray:
        """Indices (into z) of the algebraic variables that are derivatives of order two or
        more after index reduction (dummy derivatives der(der(q)) of positions): the
        accelerations. IDAS' error estimate of them is noisy where they come from a badly
        conditioned linear system (SP7's light rods: 60 times the run time with them in the
        test), yet leaving every algebraic variable out (IDAS' suppressalg) costs the states
        their accuracy (Fourbar1 at rtol 1e-6: j1.w off by 1e-2 against 2e-5 with all in,
        1e-4 with only these out). Positions, velocities, forces and the other algebraic
        variables (a body's angular acceleration z_a, which is not a dummy derivative) stay
        in."""
        dummies = set(self.compiled.reduced.dummies)
        return np.array([k for k, s in enumerate(self.em.z)
                         if s.name() in dummies and s.name().startswith("der(der(")],
                        dtype=int)

    def _nominal_value(self, nominal):
        """A nominal attribute as a number: plain, or a parameter expression evaluated at the
        compiled parameter values (None if it cannot be)."""
        if nominal is None or isinstance(nominal, (int, float)):
            return None if nominal is None else float(nominal)
        expr = ca.SX(nominal)
        values = self.compiled.flat.parameters
        syms = ca.symvar(expr)
        if any(v.name() not in values for v in syms):
            return None
        return float(ca.evalf(ca.substitute(expr, ca.vertcat(*syms),
                                            ca.DM([values[v.name()] for v in syms])))
                     if syms else ca.evalf(expr))

    def _integrator_options(self, opts):
        o = {"reltol": opts.tolerance, "abstol": opts.tolerance * 1e-2,
             "max_num_steps": self.MAX_STEPS, "print_stats": False,
             "show_eval_warnings": False}
        atol = self._absolute_tolerances(opts.tolerance)
        if atol is not None and opts.solver == "idas":
            o["abstolv"] = list(atol)      # (CasADi's CVODES takes a scalar abstol only)
        if opts.solver == "idas":
            o["calc_ic"] = True   # consistent z and derivatives at every (re)start
        return o

    def _singular_selection(self, t0, x0, z0, X, Z, p, d, T):
        """(index of the first output point past a singular state selection, message), or
        None while the chosen states determine the algebraic variables."""
        n = len(T)
        dets = np.array(self.mapped(self.f_alg_det, n + 1)(
            np.column_stack([x0, X]), np.column_stack([z0, Z]), p[:, None],
            self.columns_d(d, np.concatenate([[t0], T])),
            np.concatenate([[t0], T])[None, :])).ravel()
        self._det_scale = max(self._det_scale, float(np.max(np.abs(dets))))
        limit = self.RESELECT_RATIO if self.dynamic_state_selection else 1e-5
        if getattr(self, "_sign_only", False):
            limit, self._sign_only = 0.0, False
        singular = (np.sign(dets[1:]) != np.sign(dets[:-1])) | \
            (np.abs(dets[1:]) < limit * self._det_scale)
        flips = np.nonzero(singular)[0]
        if len(flips):
            k = int(flips[0])
            t_a = t0 if k == 0 else T[k - 1]
            return k, (
                f"the states chosen at the start ({', '.join(self.em.x_names)}) stop "
                f"determining the algebraic variables ({', '.join(s.name() for s in self.em.z)}) "
                f"between t = {t_a:.10g} and t = {T[k]:.10g}: the Jacobian of the constraints "
                f"is singular there. Give other variables state_select='prefer' or 'always' "
                f"(states that stay independent along the whole motion); dynamic state "
                f"selection is not implemented yet")
        return None

    def _failed_assert(self, X, Z, p, d, T):
        """(index of the first output point where an assert(level='error') fails, message);
        asserts with level 'warning' are reported once in the result's message."""
        n = len(T)
        ok = np.array(self.mapped(self.f_assert, n)(X, Z, p[:, None],
                                           self.columns_d(d, T),
                                           np.asarray(T)[None, :])) > 0.5
        for j, (_, msg, origin, level) in enumerate(self.em.asserts):
            bad = np.nonzero(~ok[j])[0]
            if not len(bad):
                continue
            k = int(bad[0])
            text = f"assertion in '{origin or 'the model'}' failed at t = {T[k]:.10g}: {msg}"
            if level == "error":
                return k, text
            if text not in self._warnings:
                self._warnings.append(text)
        return None

    # --- the run --------------------------------------------------------------------------
    def initial_d(self, p):
        em = self.em
        fv = self.compiled.flat.variables
        d = np.zeros(len(em.d))
        table = self.compiled.flat.table
        for k, (name, kind) in enumerate(zip(em.d_names, em.d_kinds)):
            if kind in ("discrete", "input"):
                s = fv[name].start
                d[k] = 0.0 if s is None else float(s)
            elif kind == "pre":
                v = fv.get(table.info[name].base)
                d[k] = 0.0 if v is None or v.start is None else float(v.start)
        d[self.i_lambda] = 1.0
        return d

    def check_divisors(self, p):
        """The explicit solutions chosen at compile time divide by these parameter
        expressions: refuse parameter values that make one zero."""
        vals = np.array(self.f_divisors(p)).ravel()
        bad = [self.divisor_text[k] for k in np.nonzero(vals == 0)[0]]
        if bad:
            raise ModelError("with these parameter values the model divides by zero: " +
                             "; ".join(bad) + ". Give the value when the model is compiled "
                             "(compile_model(model, overrides) or acausal simulate --param), "
                             "so the equations are solved another way")

    def run(self, opts: SimulationOptions, p: np.ndarray, progress=None,
            variable_filter: str | None = None) -> Result:
        """Simulate with parameter values p; the result holds the variables whose name
        matches ``variable_filter`` (re.search; None: all)."""
        for sim in getattr(self, "_family", {self: self}).values():   # a fresh run
            sim._same_at, sim._sign_only, sim._reselections = None, False, 0
        self.select_outputs(variable_filter)
        self.check_divisors(p)
        t0, tf = opts.start_time, opts.stop_time
        n_grid = int(np.floor((tf - t0) / opts.interval + 1e-9))
        grid = t0 + opts.interval * np.arange(1, n_grid + 1)
        if len(grid) == 0 or grid[-1] < tf - 1e-12 * max(1, abs(tf)):
            grid = np.append(grid, tf)
        grid[-1] = min(grid[-1], tf)
        self._det_scale = 0.0
        self._warnings = []
        self.prepare_lookups(t0, tf)
        t = t0
        # initialisation: fixed point of discrete values around the continuous solution
        d = self.initial_d(p)
        self.update_lookups(d, t)
        d[self.i_initial] = 1.0
        x = np.zeros(self.nx)
        z = np.zeros(self.nz)
        prev = None
        for _ in range(MAX_EVENT_ITERATIONS):
            x, z = self.initializer.solve(p, d, t, check_redundant=False)
            x, z, d_new, term = self.event_iteration(t, x, z, p, d, at_init=True)
            if prev is not None and np.array_equal(d_new, prev):
                d = d_new
                break
            prev, d = d_new, d_new
        d[self.i_initial] = 0.0
        x, z = self.initializer.solve(p, d, t)
        wall0 = _time.perf_counter()
        sim, parts, events = self, [], []
        rows = Rows(self.columns_d)
        rows.record(t, x, z, d.copy())
        while True:
            try:
                status, message = sim._march(t, x, z, d, p, opts, grid, progress, rows,
                                             events)
            except _Reselect as r:
                # the states chosen at the start stop determining the others: choose again
                # at this point and go on with the new selection
                values = dict(zip(sim.out_names, sim.output_vector(r.x, r.z, p, r.d, r.t)))
                new = sim.reselected(values)
                t = r.t
                if new is sim:
                    if getattr(sim, "_same_at", None) == t:
                        parts.append(sim._result(rows, p, "failed", "", []))
                        message = (f"at t = {t:.10g} the algebraic equations become singular "
                                   f"for every choice of states "
                                   f"({', '.join(s.name() for s in sim.em.z)} undetermined)")
                        raise SimulationError(message, merge_parts(parts, "failed", message,
                                                              events))
                    sim._same_at = t
                    # the same states are still the best choice (the Jacobian is small for
                    # another reason, e.g. a saturation): go on, judging from here
                    sim._det_scale = abs(float(sim.f_alg_det(r.x, r.z, p, r.d, t)))
                    sim._sign_only = True       # progress by a chunk before judging again
                    x, z, d = r.x, r.z, r.d
                    continue
                parts.append(sim._result(rows, p, "ok", "", []))
                x, z, d = new.state_from(values, sim, r.d, p, t)
                events.append((t, "states re-selected: " + ", ".join(new.em.x_names)))
                new._det_scale, new._warnings = 0.0, sim._warnings
                sim, rows = new, Rows(new.columns_d)   # (the row at t is the previous
                #                                          part's last)
                continue
            except SimulationError as e:
                parts.append(sim._result(rows, p, "failed", str(e), []))
                result = merge_parts(parts, "failed", str(e), events)
                raise SimulationError(str(e), result) from None
            break
        wall = _time.perf_counter() - wall0
        if sim._warnings:
            message = "; ".join(([message] if message else []) + sim._warnings)
        parts.append(sim._result(rows, p, status, message, []))
        res = merge_parts(parts, status, message, events)
        res.wall_time = wall
        return res

    def _march(self, t, x, z, d, p, opts, grid, progress, rows, events):
        """Integrate from (t, x, z, d) to the stop time, handling events; returns (status,
        message). Raises _Reselect where the state selection turns singular."""
        tf = opts.stop_time
        while t < tf - 1e-14 * max(1.0, abs(tf)):
            te = self.next_time_event(p, d, t, tf)
            seg_end = min(te, tf)
            pts = grid[(grid > t + 1e-14 * max(1, abs(t))) & (grid < seg_end - 1e-14 *
                                                               max(1, abs(seg_end)))]
            pts = np.append(pts, seg_end)
            state_event = None
            # with state events or a watched state selection look at the trajectory at
            # least every CHUNK_WITH_CROSSINGS points
            size = CHUNK_WITH_CROSSINGS if np.any(self.state_cross) or \
                (self.nz and self.watch_selection) else CHUNK
            for c0 in range(0, len(pts), size):
                chunk = pts[c0:c0 + size]
                X, Z, failure = self._integrate_safely(t, x, z, p, d, chunk, opts)
                chunk = chunk[:X.shape[1]]
                D = self.columns_d(d, chunk)
                bad = self.changed_between(t, x, z, X, Z, p, D, chunk, d) \
                    if np.any(self.state_cross) and len(chunk) else \
                    np.zeros(len(chunk), dtype=bool)
                if failure is not None and not np.any(bad):
                    if self.nz and self.watch_selection and self.dynamic_state_selection \
                            and len(chunk):
                        singular = self._singular_selection(t, x, z, X, Z, p, d, chunk)
                        k = singular[0] if singular is not None else len(chunk)
                        rows.record_many(chunk[:k], X[:, :k], Z[:, :k], d)
                        if k:
                            t, x, z = chunk[k - 1], X[:, k - 1], Z[:, k - 1]
                        if singular is not None or self._selection_degraded(t, x, z, p, d):
                            raise _Reselect(t, x, z, d)
                    else:
                        rows.record_many(chunk, X, Z, d)
                    # no relation changed before the failure, the states are fine: it is a
                    # real failure
                    raise SimulationError(failure)
                if np.any(bad):
                    k = int(np.argmax(bad))
                    if k > 0:
                        rows.record_many(chunk[:k], X[:, :k], Z[:, :k], d)
                        t, x, z = chunk[k - 1], X[:, k - 1], Z[:, k - 1]
                    state_event = self._locate(t, x, z, p, d, chunk[k], X[:, k],
                                               Z[:, k], opts)
                    break
                singular = self._singular_selection(t, x, z, X, Z, p, d, chunk) \
                    if self.nz and self.watch_selection else None
                if singular is not None and self.dynamic_state_selection:
                    k = singular[0]
                    if k > 0:
                        rows.record_many(chunk[:k], X[:, :k], Z[:, :k], d)
                        t, x, z = chunk[k - 1], X[:, k - 1], Z[:, k - 1]
                    raise _Reselect(t, x, z, d)
                if singular is None and self.em.asserts:
                    singular = self._failed_assert(X, Z, p, d, chunk)
                if singular is not None:
                    k, message = singular
                    rows.record_many(chunk[:k], X[:, :k], Z[:, :k], d)
                    raise SimulationError(message)
                rows.record_many(chunk, X, Z, d)
                t, x, z = chunk[-1], X[:, -1], Z[:, -1]
                if progress:
                    progress(t)
            if state_event is not None:
                t, x, z = state_event
                kind = "state event"
            elif seg_end == te and te <= tf:
                kind = "time event"
            else:
                continue
            # the left limit is already recorded at t (last integration point)
            if rows.last_time() != t:
                rows.record(t, x, z, d.copy())
            x, z, d, term = self.event_iteration(t, x, z, p, d)
            events.append((t, kind))
            rows.record(t, x, z, d.copy())
            if term:
                return "terminated", term
        return "ok", ""

    # --- dynamic state selection ----------------------------------------------------------
    #: re-select states where the chosen ones turn singular (else stop with an error)
    dynamic_state_selection = True
    MAX_RESELECTIONS = 1000
    #: re-select when the determinant of the algebraic Jacobian falls below this fraction of
    #: the largest value seen with the current states
    RESELECT_RATIO = 0.2

    def _selection_degraded(self, t, x, z, p, d):
        det = abs(float(self.f_alg_det(x, z, p, d, t)))
        return det < 0.5 * self._det_scale

    def output_vector(self, x, z, p, d, t):
        return np.array(self.f_out(x, z, p, d, t)).ravel()

    def reselected(self, values):
        """A Simulator of the same model with states chosen at these variable values."""
        from ..compiler.pipeline import reselect_states
        count = getattr(self, "_reselections", 0) + 1
        if count > self.MAX_RESELECTIONS:
            raise SimulationError(f"the states had to be re-selected {count} times; the "
                                  f"motion keeps passing singular configurations of the "
                                  f"chosen states")
        # simulators of every selection met so far, shared by the family (switching back
        # and forth between two selections compiles each once)
        family = self.__dict__.setdefault("_family", {tuple(self.em.x_names): self})
        key, compiled = reselect_states(self.compiled, values, family)
        if key == tuple(self.em.x_names):
            return self
        new = family.get(key) or Simulator(compiled)
        if self._lookup_range is not None:
            new.prepare_lookups(*self._lookup_range)
        new.select_outputs(self._filter)
        family[key] = new
        new._family = family
        new._reselections = count
        return new

    def state_from(self, values, old, d_old, p, t):
        """(x, z, d) of this simulator from the variable values of another selection."""
        x = np.array([values[n] for n in self.em.x_names])
        z = np.array([values.get(s.name(), 0.0) for s in self.em.z])
        old_d = dict(zip(old.em.d_names, d_old))
        d = np.array([old_d.get(n, 0.0) for n in self.em.d_names])
        z = self.solve_alg(x, z, p, d, t)
        return x, z, d

    def _integrate_safely(self, t, x, z, p, d, chunk, opts):
        """(X, Z, failure): the chunk integrated, or, when the solver fails, the output
        points it reached and the failure message. The caller looks for events in those
        points first: integrating with frozen conditions past a crossing can itself make
        the solver fail (a mode whose dynamics diverge)."""
        try:
            X, Z = self.integrate(t, x, z, p, d, chunk, opts)
            return X, Z, None
        except IntegrationFailure as err:
            first = str(err).strip().splitlines()[-1][:300]
            X, Z = err.X, err.Z
        k = X.shape[1]
        t_ok, x_ok, z_ok = (chunk[k - 1], X[:, -1], Z[:, -1]) if k else (t, x, z)
        return X, Z, self._failure_message(t_ok, x_ok, z_ok, p, d,
                                           chunk[min(k, len(chunk) - 1)], first)

    def _failure_message(self, t, x, z, p, d, t_fail, detail):
        lines = [f"the solver failed between t = {t:.10g} and t = {t_fail:.10g}: {detail}"]
        if self.nx:
            xdot = np.array(self.f_ode(x, z, p, d, t)).ravel()
            scale = np.abs(xdot) / (np.abs(x) + 1e-3)
            worst = np.argsort(-np.nan_to_num(scale, nan=np.inf))[:5]
            lines.append("fastest-changing states at the last good point: " + ", ".join(
                f"{self.em.x_names[k]} = {x[k]:.4g} (der = {xdot[k]:.4g})" for k in worst))
        lines.append("the result up to that time is kept")
        return "\n".join(lines)

def parameter_vector(compiled, overrides: dict | None = None) -> np.ndarray:
    """Parameter values (defaults, with overrides by name), checked like at build time."""
    from ..compiler.instantiate import check_parameters
    em = compiled.emitted
    values = dict(compiled.tree.values)
    if overrides:
        for name, v in overrides.items():
            if name in values:
                values[name] = float(v)
                continue
            p = compiled.tree.parameters.get(name)
            if p is None:
                import difflib
                hint = difflib.get_close_matches(name, list(values), n=4)
                raise ModelError(f"unknown parameter '{name}'" +
                                 (f"; did you mean {', '.join(hint)}?" if hint else ""))
            flat = np.broadcast_to(np.asarray(v, dtype=float), (len(p.elements),)).ravel()
            for (ename, _, _), val in zip(p.elements, flat):
                values[ename] = float(val)
        bound = set(compiled.tree.bindings)
        changed = {k for k in values if values[k] != compiled.tree.values.get(k)}
        if bound and changed:
            # re-evaluate parameters bound to changed ones
            from ..compiler.instantiate import _evaluate_bindings
            fresh = {k: v for k, v in values.items() if k not in bound or k in changed}
            _evaluate_bindings(fresh, {k: compiled.tree.bindings[k] for k in bound
                                       if k not in changed}, compiled.tree.table)
            values = fresh
        check_parameters(compiled.tree, values)
    return np.array([values[n] for n in em.p_names], dtype=float)


class _Reselect(Exception):
    """Raised inside a run where the chosen states stop determining the other variables."""

    def __init__(self, t, x, z, d):
        super().__init__(f"re-select states at t = {t}")
        self.t, self.x, self.z, self.d = t, x, z, d
