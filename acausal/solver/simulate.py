"""Stage 9, simulation: integration between events, event location and event iteration.

The run is split into segments at time events (instants known in advance: relations of
time and parameters, such as a Step's startTime). Each segment is integrated by SUNDIALS
through ``casadi.integrator`` (CVODES for an ODE, IDAS for an index-1 DAE) on the output grid
in chunks; between events every condition is frozen, so the integrator sees a smooth model.
After each chunk the crossing functions are evaluated at the output points: where a
relation's literal value differs from its frozen value, the crossing is bracketed and the
bracket refined by re-integrating from its left end on a finer grid until it is narrower
than ``event_tolerance`` (relative to time). Crossings in both directions are found this way
(a crossing that goes there and back between two output points is not).

At an event the result gets the left limit, then the event iteration runs (conditions,
discrete equations, when-clauses with reinit and terminate, until no discrete value
changes) and the result gets the right limit. ``terminate`` ends the run with status
'terminated'. A solver failure raises :class:`SimulationError` carrying the result computed
up to the failure.
"""
from __future__ import annotations

import itertools
import re
import time as _time
from dataclasses import dataclass

import casadi as ca
import numpy as np

from ..lang.component import ModelError
from ..lang.expressions import HOMOTOPY_LAMBDA, _INITIAL, time as TIME
from ..result import Result
from .initialize import Initializer

CHUNK = 100000          # output points per integrator call (a restart costs accuracy and time)
MAX_DET_SIZE = 8
CHUNK_WITH_CROSSINGS = 500   # with state events: look for crossings at least this often
MAX_EVENT_ITERATIONS = 50


class SimulationError(Exception):
    """The simulation failed; ``result`` holds what was computed up to the failure."""

    def __init__(self, message, result=None):
        super().__init__(message)
        self.result = result


@dataclass
class SimulationOptions:
    start_time: float
    stop_time: float
    interval: float
    tolerance: float
    solver: str          # 'cvodes' or 'idas'
    event_tolerance: float = 1e-12


class Simulator:
    """Compiled numeric functions of one model, reusable for many runs."""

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
        last block is padded with copies of its last column). Returns a callable of the
        column arrays; one array per output of f (a tuple when f has several)."""
        key = (f.name(), id(f))
        if key not in self._maps:
            self._maps[key] = f.map(self.MAP_BLOCK)
        fm, B = self._maps[key], self.MAP_BLOCK

        def call(*args):
            args = [np.asarray(a, dtype=float) for a in args]
            outs = [[] for _ in range(f.n_out())]
            for a in range(0, n, B):
                cols = np.minimum(np.arange(a, a + B), n - 1)
                res = fm(*[x[:, cols] if x.shape[1] == n else x for x in args])
                res = res if isinstance(res, tuple) else (res,)
                for k, r in enumerate(res):
                    outs[k].append(np.array(r)[:, :min(B, n - a)])
            arrays = tuple(np.hstack(o) if o else np.zeros((f.size1_out(k), 0))
                           for k, o in enumerate(outs))
            return arrays if len(arrays) > 1 else arrays[0]
        return call

    def literal(self, g):
        return np.where(self.strict, g > 0, g >= 0).astype(float)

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
        options = self._integrator_options(opts)
        F = ca.integrator("F", opts.solver, self.dae_integrated, float(t0),
                          list(map(float, times)), options)
        try:
            r = F(x0=x, z0=z, p=np.concatenate([p, d]))
        except RuntimeError as err:
            if "IDACalcIC" not in str(err):
                raise
            # IDAS' own consistent-initial-value search can fail where (x, z) is already
            # consistent (a restart between output points): start from it as it is
            options["calc_ic"] = False
            F = ca.integrator("F", opts.solver, self.dae_integrated, float(t0),
                              list(map(float, times)), options)
            r = F(x0=x, z0=z, p=np.concatenate([p, d]))
        X = np.array(r["xf"]).reshape(self.nx, len(times))
        Z = np.array(r["zf"]).reshape(self.nz, len(times)) if self.nz else \
            np.zeros((0, len(times)))
        return X, Z

    def _absolute_tolerances(self, tol):
        """Per variable (states, then algebraic): tol * |nominal| where the variable has a
        nominal value (Modelica's convention), else tol * 1e-2; None when no variable has
        one (then the scalar tol * 1e-2 applies). Used with IDAS."""
        if not hasattr(self, "_nominals"):
            variables = self.compiled.alias.variables
            nominal = [self._nominal_value(getattr(variables.get(s.name()), "nominal", None))
                       for s in list(self.em.x) + list(self.em.z)]
            self._nominals = None if all(n is None for n in nominal) else \
                np.array([abs(n) if n else np.nan for n in nominal])
        if self._nominals is None:
            return None
        return np.where(np.isnan(self._nominals), tol * 1e-2, tol * self._nominals)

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
             "max_num_steps": getattr(self, "_max_steps", 100000), "print_stats": False,
             "show_eval_warnings": False}
        atol = self._absolute_tolerances(opts.tolerance)
        if atol is not None and opts.solver == "idas":
            o["abstolv"] = list(atol)      # (CasADi's CVODES takes a scalar abstol only)
        if opts.solver == "idas":
            o["calc_ic"] = True   # consistent z and derivatives at every (re)start
            # after index reduction the algebraic variables include dummy derivatives
            # (accelerations, constraint forces); in large systems (more iteration variables
            # than MAX_DET_SIZE, e.g. multibody loops) they dominate the local error estimate
            # without adding accuracy to the states: the error test then judges the states
            # only (IDAS' suppressalg; SP7 takes 2.2 times fewer steps)
            o["suppress_algebraic"] = bool(self.compiled.reduced.dummies) and \
                self.nz > MAX_DET_SIZE
        return o

    def crossings(self, X, Z, p, D, T):
        """Crossing function values at many points (columns)."""
        n = len(T)
        if not len(self.strict):
            return np.zeros((0, n))
        f = self.mapped(self.f_cross, n)
        return np.array(f(X, Z, np.tile(p[:, None], (1, n)), D, np.asarray(T)[None, :]))

    def mismatch(self, G, d):
        """Columns of G where a state-dependent relation differs from its frozen value."""
        if not len(self.strict):
            return np.zeros(G.shape[1], dtype=bool)
        lit = np.where(self.strict[:, None], G > 0, G >= 0)
        frozen = d[self.cond_idx][:, None] > 0.5
        return np.any((lit != frozen) & self.state_cross[:, None], axis=0)

    def changed_between(self, t0, x0, z0, X, Z, p, D, T, d):
        """Output points by which a relation has changed: where its literal value differs
        from the frozen one, or where, between the previous point and this one, the cubic
        Hermite interpolant of its crossing function (values and slopes at both ends) dips
        to the other side and back (a short flight between two output points)."""
        n = len(T)
        Xa = np.column_stack([x0, X]) if self.nx else np.zeros((0, n + 1))
        Za = np.column_stack([z0, Z]) if self.nz else np.zeros((0, n + 1))
        Ta = np.concatenate([[t0], T])
        Da = np.column_stack([D[:, :1], D])
        f = self.mapped(self.f_cross_slope, n + 1)
        G, dG = (np.array(v) for v in f(Xa, Za, np.tile(p[:, None], (1, n + 1)), Da,
                                        Ta[None, :]))
        bad = self.mismatch(G[:, 1:], d)
        h = np.diff(Ta)
        g0, g1, s0, s1 = G[:, :-1], G[:, 1:], dG[:, :-1] * h, dG[:, 1:] * h
        # g(u) = a u^3 + b u^2 + c u + g0 on u in [0, 1]; extrema where 3a u^2 + 2b u + c = 0
        a = 2 * g0 - 2 * g1 + s0 + s1
        b = -3 * g0 + 3 * g1 - 2 * s0 - s1
        c = s0
        disc = np.maximum(b * b - 3 * a * c, 0.0)
        root = np.sqrt(disc)
        with np.errstate(divide="ignore", invalid="ignore"):
            u1 = np.where(a != 0, (-b - root) / (3 * a), np.where(b != 0, -c / (2 * b), -1))
            u2 = np.where(a != 0, (-b + root) / (3 * a), -1)
        dip = np.zeros_like(bad)
        frozen = d[self.cond_idx][:, None] > 0.5
        for u in (u1, u2):
            inside = (u > 0) & (u < 1)
            gu = ((a * u + b) * u + c) * u + g0
            lit = np.where(self.strict[:, None], gu > 0, gu >= 0)
            dip |= np.any(inside & (lit != frozen) & self.state_cross[:, None], axis=0)
        return bad | dip

    def _singular_selection(self, t0, x0, z0, X, Z, p, d, T):
        """(index of the first output point past a singular state selection, message), or
        None while the chosen states determine the algebraic variables."""
        n = len(T)
        dets = np.array(self.mapped(self.f_alg_det, n + 1)(
            np.column_stack([x0, X]), np.column_stack([z0, Z]), np.tile(p[:, None], (1, n + 1)),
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
        ok = np.array(self.mapped(self.f_assert, n)(X, Z, np.tile(p[:, None], (1, n)),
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

    def prepare_lookups(self, t0, tf):
        """For the time tables evaluated inside the integrator: their pieces over [t0, tf]
        and the DAE that picks the active piece by time (MX: a table lookup by
        ``low(starts, t)`` around the model's SX functions)."""
        if not self.timed_lookups or self._lookup_range == (t0, tf):
            return
        self._lookup_range = (t0, tf)
        self._pieces = {id(src): src.pieces(t0, tf) for src, _, _ in self.timed_lookups}
        x, z, p, d, t = self.em.args()
        n_p = p.numel()
        f = ca.Function("dae", [x, z, p, d, t],
                        [self.dae["ode"], self.dae.get("alg", ca.SX(0, 1))])
        X, Z = ca.MX.sym("x", self.nx), ca.MX.sym("z", self.nz)
        P, T = ca.MX.sym("p", n_p + d.numel()), ca.MX.sym("t")
        entries = ca.vertsplit(P[n_p:], 1)
        for src, i_t0, idx in self.timed_lookups:
            starts, origins, coefs, _ = self._pieces[id(src)]
            k = ca.low(ca.DM(np.append(starts, np.inf)), T)
            entries[i_t0] = ca.MX(ca.DM(origins))[k]
            for (r, c), j in np.ndenumerate(np.asarray(idx)):
                entries[j] = ca.MX(ca.DM(coefs[:, r, c]))[k]
        ode, alg = f(X, Z, P[:n_p], ca.vertcat(*entries), T)
        self.dae_integrated = {"x": X, "z": Z, "p": P, "t": T, "ode": ode}
        if self.nz:
            self.dae_integrated["alg"] = alg

    def columns_d(self, d, T):
        """The discrete values d at the times T, one column each: d itself, with the pieces
        of the time tables evaluated inside the integrator taken at each time."""
        D = np.tile(d[:, None], (1, len(T)))
        for src, i_t0, idx in self.timed_lookups:
            starts, origins, coefs, _ = self._pieces[id(src)]
            k = np.clip(np.searchsorted(starts, np.asarray(T, dtype=float), side="right") - 1,
                        0, len(starts) - 1)
            idx = np.asarray(idx)
            D[i_t0] = origins[k]
            D[idx.ravel()] = coefs[k][:, :, :idx.shape[1]].reshape(len(k), -1).T
        return D

    def update_lookups(self, d, t):
        """Set the active pieces of the time tables for the interval starting at t."""
        for source, i_t0, idx in self.em.lookups:
            try:
                t0, coef, _ = source.piece(t)
            except ValueError as err:
                raise SimulationError(f"time table at t = {t:.10g}: {err}") from None
            d[i_t0] = t0
            d[np.asarray(idx)] = np.asarray(coef)[:, :len(idx[0])]

    def next_time_event(self, p, d, t, t_stop):
        """The next instant after t where a relation of time (and parameters) changes, or a
        time table moves to its next piece."""
        best = np.inf
        scale = max(1.0, abs(t), abs(t_stop))
        for source, _, _ in self.em.lookups:
            mode = getattr(source, "timeEvents", "Always")
            if mode == "Always":
                t_next = source.piece(t)[2]
            elif mode == "AtDiscontinuities":
                starts, _, _, jumps = self._pieces[id(source)]
                later = starts[jumps & (starts > t + 1e-12 * scale)]
                t_next = later[0] if len(later) else np.inf
            else:
                continue
            if t_next > t + 1e-12 * scale:
                best = min(best, t_next)
        if not np.any(self.affine):
            return best
        g, dg = self.f_time(np.zeros(self.nx), np.zeros(self.nz), p, d, t)
        g, dg = np.array(g).ravel(), np.array(dg).ravel()
        for k in np.nonzero(self.affine & (dg != 0))[0]:
            te = t - g[k] / dg[k]
            if te > t + 1e-12 * scale:      # at or behind t: already taken into account
                best = min(best, te)
        return best

    # --- event iteration ------------------------------------------------------------------
    def condition_values(self, x, z, p, d, t, slopes=True):
        """Truth values of the relations at an event instant.

        A relation of time whose own crossing is at this instant (within 1e-12 relative, so
        that 0.1*3 and 0.3 are the same instant) takes the value it has just after it; every
        other relation is evaluated literally.

        After the initialisation the same holds for a relation of the states (not of the
        algebraic variables) that is at its zero: where its crossing function g, moving
        with the slope dg/dt the current discrete values give, crosses zero within the same
        1e-12 relative of this instant, the relation takes the sign of dg/dt. A friction
        that breaks away at rest has w = 0 up to the integration noise (1e-22) and a > 0:
        w > 0 is then true at once (mode = Forward in the same event, as Dymola has it)
        rather than whatever sign the noise has. (slopes=False: literally; settle falls
        back to that where the slopes admit no consistent values, e.g. a sliding mode.)"""
        g = np.array(self.f_cross(x, z, p, d, t)).ravel()
        lit = self.literal(g)
        scale = 1e-12 * max(1.0, abs(t))
        if np.any(self.affine):
            gt, dg = self.f_time(x, z, p, d, t)
            gt, dg = np.array(gt).ravel(), np.array(dg).ravel()
            at = self.affine & (np.abs(gt) <= scale * np.abs(dg)) & (dg != 0)
            lit[at] = (dg[at] > 0).astype(float)
        moving = self._slope_relations()
        if slopes and np.any(moving) and d[self.i_initial] < 0.5:
            gs, dg = self.f_cross_slope(x, z, p, d, t)
            gs, dg = np.array(gs).ravel(), np.array(dg).ravel()
            at = moving & (np.abs(gs) <= scale * np.abs(dg)) & (dg != 0)
            lit[at] = (dg[at] > 0).astype(float)
        return lit

    def _slope_relations(self):
        """Relations whose right limit condition_values may take from their slope: those
        of the states and time but not of the algebraic variables (f_cross_slope holds z)
        nor affine in time (handled exactly)."""
        if getattr(self, "_slope_mask", None) is None:
            z = ca.vertcat(*self.em.z) if self.nz else None
            self._slope_mask = np.array(
                [not aff and (z is None or not ca.depends_on(c, z))
                 for c, aff in zip(self.em.crossings, self.affine)], dtype=bool)
        return self._slope_mask

    def discrete_values(self, x, z, p, d, t):
        """d with its discrete variables from the discrete equations at d's relation values.
        The equations are sorted but evaluated together (one function of d), so a variable
        that reads another one (locked reads startForward) would see its previous value:
        they are evaluated again until none changes (at most their number of passes)."""
        new = d.copy()
        if not len(self.upd_idx):
            return new
        for _ in range(len(self.upd_idx) + 1):
            vals = np.array(self.f_upd(x, z, p, new, t)).ravel()
            if np.array_equal(vals, new[self.upd_idx]):
                break
            new[self.upd_idx] = vals
        return new

    #: at most 2**MAX_SEARCHED relations are tried together (see settle)
    MAX_SEARCHED = 12

    def _consistent(self, x, z, p, d, t, slopes=True):
        """(z, d'): the algebraic variables for d and the relations and discrete variables
        they give; d is consistent when d' == d."""
        z = self.solve_alg(x, z, p, d, t)
        new = d.copy()
        if len(self.cond_idx):
            new[self.cond_idx] = self.condition_values(x, z, p, d, t, slopes)
        return z, self.discrete_values(x, z, p, new, t)

    def settle(self, x, z, p, d, t):
        """(z, d) with the relations, the discrete variables and the algebraic variables
        consistent with each other for the pre() values held in d: Modelica's mixed system
        at an event instant, which one step of the event iteration solves before pre() is
        updated.

        By fixed-point iteration; where that cycles (a light inertia stopping on
        BearingFriction: the algebraic solution with startForward gives sa < -tau0_max, the
        one with startBackward sa > tau0_max, and only 'locked', with both false, is
        consistent), the combinations of the relations that change along the cycle are
        tried, those with the fewest changes from the values at the start first, and the
        first consistent one is taken. Relations at their zero take the value they have
        just after the instant (condition_values); where no values are consistent that way
        (a sliding mode: x' = if x < 1 then 1 - x else x - 3 at x = 1), they are taken
        literally."""
        try:
            return self._settle(x, z, p, d, t, True)
        except SimulationError:
            if not np.any(self._slope_relations()):
                raise
        return self._settle(x, z, p, d, t, False)

    def _settle(self, x, z, p, d, t, slopes):
        start = d.copy()
        seen = [d]
        for _ in range(MAX_EVENT_ITERATIONS):
            z, new = self._consistent(x, z, p, d, t, slopes)
            if np.array_equal(new, d):
                return z, d
            if any(np.array_equal(new, s) for s in seen):
                return self._search(x, z, p, start, t, seen + [new], slopes)
            seen.append(new)
            d = new
        return self._search(x, z, p, start, t, seen, slopes)

    def _search(self, x, z, p, start, t, cycle, slopes):
        """The consistent combination of the relations that switch along `cycle` (see
        settle); raises SimulationError if there is none."""
        cond = self.cond_idx
        states = np.array([s[cond] for s in cycle])
        switching = np.nonzero(np.any(states != states[-1], axis=0))[0]
        if 0 < len(switching) <= self.MAX_SEARCHED:
            base = cycle[-1].copy()
            combos = sorted(itertools.product((0.0, 1.0), repeat=len(switching)),
                            key=lambda c: (int(np.sum(np.array(c) != start[cond[switching]])),
                                           c))
            for combo in combos:
                trial = base.copy()
                trial[cond[switching]] = combo
                trial = self.discrete_values(x, z, p, trial, t)
                try:
                    zt, new = self._consistent(x, z, p, trial, t, slopes)
                except SimulationError:
                    continue
                if np.array_equal(new, trial):
                    return zt, trial
        names = [self.em.crossing_text[k] for k in switching]
        names += [self.em.d_names[k] for k in self.upd_idx
                  if len({s[k] for s in cycle}) > 1]
        raise SimulationError(f"the event iteration at t = {t:.10g} found no consistent "
                              f"values of the relations and discrete variables (searched "
                              f"{len(switching)} relations); these keep switching: " +
                              "; ".join(names[:8]))

    def event_iteration(self, t, x, z, p, d, at_init=False):
        """Returns (x, z, d, terminate_message). Each step solves the mixed system for the
        current pre() values (settle), fires the when-clauses and sets pre(v) := v, until no
        discrete value changes."""
        d = d.copy()
        x = x.copy()
        out = np.array(self.f_out(x, z, p, d, t)).ravel()
        for k, j in self.pre_map:
            if j is not None:
                d[k] = out[j]
        self.update_lookups(d, t)
        terminate = None
        for _ in range(MAX_EVENT_ITERATIONS):
            z, new = self.settle(x, z, p, d, t)
            new = new.copy()
            reinit = False
            if self.whens:
                c_new = np.array(self.f_whencond(x, z, p, new, t)).ravel() > 0.5
                c_old = np.array(self.f_whencond(x, z, p, d, t)).ravel() > 0.5
                for k, w in enumerate(self.whens):
                    fire = (c_new[k] and self.when_initial[k]) if at_init else \
                        (c_new[k] and not c_old[k])
                    if not fire:
                        continue
                    vals = np.array(self.f_when[k](x, z, p, new, t)).ravel()
                    nr = len(w["reinits"])
                    for (ix, _), v in zip(w["reinits"], vals[:nr]):
                        x[ix] = v
                        reinit = True
                    for (idx, _), v in zip(w["assigns"], vals[nr:]):
                        new[idx] = v
                    if w["terminate"]:
                        terminate = w["terminate"]
            changed = not np.array_equal(new, d)
            last = d
            # pre(v) := v for the next iteration
            out = np.array(self.f_out(x, z, p, new, t)).ravel()
            for k, j in self.pre_map:
                if j is not None:
                    new[k] = out[j]
            d = new
            if not changed and not reinit:
                break

        else:
            switching = [self.em.crossing_text[k] for k in range(len(self.cond_idx))
                         if d[self.cond_idx[k]] != last[self.cond_idx[k]]]
            switching += [self.em.d_names[k] for k in self.upd_idx if d[k] != last[k]]
            raise SimulationError(f"the event iteration at t = {t:.10g} did not converge after "
                                  f"{MAX_EVENT_ITERATIONS} iterations; these keep switching: " +
                                  "; ".join(switching[:8]))
        z = self.solve_alg(x, z, p, d, t)
        return x, z, d, terminate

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
        rows = _Rows(self.columns_d)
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
                        raise SimulationError(message, _merge(parts, "failed", message,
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
                sim, rows = new, _Rows(new.columns_d)   # (the row at t is the previous
                #                                          part's last)
                continue
            except SimulationError as e:
                parts.append(sim._result(rows, p, "failed", str(e), []))
                result = _merge(parts, "failed", str(e), events)
                raise SimulationError(str(e), result) from None
            break
        wall = _time.perf_counter() - wall0
        if sim._warnings:
            message = "; ".join(([message] if message else []) + sim._warnings)
        parts.append(sim._result(rows, p, status, message, []))
        res = _merge(parts, status, message, events)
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
        points it can reach (found by bisection) and the failure message. The caller looks
        for events in those points first: integrating with frozen conditions past a
        crossing can itself make the solver fail (a mode whose dynamics diverge)."""
        try:
            X, Z = self.integrate(t, x, z, p, d, chunk, opts)
            return X, Z, None
        except RuntimeError as err:
            first = str(err).strip().splitlines()[-1][:300]
        lo, hi = 0, len(chunk)
        t_ok, x_ok, z_ok = t, x, z
        Xs, Zs = [np.zeros((self.nx, 0))], [np.zeros((self.nz, 0))]
        self._max_steps = 20000     # the retries only need to reach the failure point
        try:
            while hi - lo > 1:
                mid = (lo + hi) // 2
                try:
                    X, Z = self.integrate(t_ok, x_ok, z_ok, p, d, chunk[lo:mid], opts)
                except RuntimeError:
                    hi = mid
                    continue
                Xs.append(X), Zs.append(Z)
                t_ok, x_ok, z_ok = chunk[mid - 1], X[:, -1], Z[:, -1]
                lo = mid
        finally:
            del self._max_steps
        return np.hstack(Xs), np.hstack(Zs), self._failure_message(t_ok, x_ok, z_ok, p, d,
                                                                   chunk[lo], first)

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

    def _locate(self, t_a, x_a, z_a, p, d, t_b, x_b, z_b, opts):
        """Narrow a crossing bracketed by (t_a, t_b]; return the state just past it.

        (t_b, x_b, z_b) is a point where the relation has changed. Each round re-integrates
        from t_a on 16 sub-intervals; the first point that shows the change becomes the new
        right end. The returned point always shows the change (integrations from different
        points differ by the integration error, so a round may find none: then the previous
        right end stands)."""
        tol = opts.event_tolerance * max(1.0, abs(t_b))
        # without states every point is exact; with states, below ~1e-9 the integrator
        # cannot resolve the bracket any more
        resolution = 1e-9 * max(1.0, abs(t_b)) if self.nx else tol
        while t_b - t_a > resolution:
            pts = np.linspace(t_a, t_b, 17)[1:]
            X, Z = self.integrate(t_a, x_a, z_a, p, d, pts, opts)
            D = self.columns_d(d, pts)
            bad = self.mismatch(self.crossings(X, Z, p, D, pts), d)
            if not np.any(bad):
                break
            k = int(np.argmax(bad))
            t_b, x_b, z_b = pts[k], X[:, k], Z[:, k]
            if k > 0:
                t_a, x_a, z_a = pts[k - 1], X[:, k - 1], Z[:, k - 1]
        # below ~1e-9 the integrator cannot resolve the bracket; the cubic Hermite
        # interpolant of the states (values and derivatives at both ends, error O(h^4))
        # locates the crossing to `event_tolerance` by bisection
        if t_b - t_a > tol and self.nx:
            h = t_b - t_a
            fa = np.array(self.f_ode(x_a, z_a, p, d, t_a)).ravel()
            fb = np.array(self.f_ode(x_b, z_b, p, d, t_b)).ravel()

            def state(t):
                s = (t - t_a) / h
                h00, h10 = 2 * s ** 3 - 3 * s ** 2 + 1, s ** 3 - 2 * s ** 2 + s
                h01, h11 = -2 * s ** 3 + 3 * s ** 2, s ** 3 - s ** 2
                x = h00 * x_a + h10 * h * fa + h01 * x_b + h11 * h * fb
                return x, z_a + s * (z_b - z_a)

            lo, hi = t_a, t_b
            while hi - lo > tol:
                mid = 0.5 * (lo + hi)
                xm, zm = state(mid)
                g = np.array(self.f_cross(xm, zm, p, d, mid))
                if self.mismatch(g.reshape(-1, 1), d)[0]:
                    hi = mid
                else:
                    lo = mid
            if hi < t_b:
                x_b, z_b = state(hi)
                z_b = self.solve_alg(x_b, z_b, p, d, hi)
                t_b = hi
        return t_b, x_b, z_b

    def select_outputs(self, variable_filter):
        """Result columns: the variables whose name matches the regular expression (all for
        None). Only those are computed."""
        if getattr(self, "_filter", None) == variable_filter and hasattr(self, "_plan"):
            return
        self._filter = variable_filter
        names = self.em.out_names
        keep = range(len(names)) if variable_filter is None else \
            [k for k, n in enumerate(names) if re.search(variable_filter, n)]
        self._out_index = list(keep)
        self.result_names = [names[k] for k in keep]
        self._plan = self._output_plan(self._out_index)

    def _output_plan(self, index):
        """How each result column (outputs ``index``) is obtained: most are a state, an
        algebraic variable, a discrete value or a parameter (up to sign), or a copy of
        another column; only the rest is computed by one CasADi function mapped over the
        grid."""
        em = self.em
        where = {}
        for k, s in enumerate(em.x):
            where[s.element_hash()] = ("x", k)
        for k, s in enumerate(em.z):
            where[s.element_hash()] = ("z", k)
        for k, s in enumerate(em.d):
            where[s.element_hash()] = ("d", k)
        for k, s in enumerate(em.p):
            where[s.element_hash()] = ("p", k)
        plan, computed, seen = [], [], {}
        for e in (em.outputs[k] for k in index):
            e = ca.SX(e)
            sign, base = 1.0, e
            if e.is_op(ca.OP_NEG):
                sign, base = -1.0, e.dep(0)
            if base.is_constant():
                plan.append(("c", float(ca.evalf(base)) * sign, 1.0))
                continue
            h = base.element_hash()
            if h in where:
                plan.append((*where[h], sign))
            else:
                if h not in seen:
                    seen[h] = len(computed)
                    computed.append(base)
                plan.append(("f", seen[h], sign))
        f = ca.Function("computed_outputs", em.args(),
                        [ca.vertcat(*computed) if computed else ca.SX(0, 1)])
        return plan, f

    def _output_columns(self, Xm, Zm, Pm, Dm, T):
        plan, f = self._plan
        n = len(T)
        if f.numel_out():
            F = np.array(self.mapped(f, n)(Xm, Zm, Pm, Dm, np.asarray(T)[None, :]))
        else:
            F = np.zeros((0, n))
        sources = {"x": Xm, "z": Zm, "d": Dm, "p": Pm, "f": F}
        data = np.empty((n, len(plan)))
        for j, (kind, k, sign) in enumerate(plan):
            data[:, j] = k if kind == "c" else sign * sources[kind][k]
        return data

    def _result(self, rows, p, status, message, events):
        T = np.concatenate(rows.t) if rows.t else np.zeros(0)
        n = len(T)
        if n == 0:
            data = np.zeros((0, len(self.result_names)))
        else:
            Xm = np.hstack(rows.x)
            Zm = np.hstack(rows.z)
            Dm = np.hstack(rows.d)
            Pm = np.tile(p[:, None], (1, n))
            if self.nz:
                # IDAS meets the algebraic equations to its own tolerance; a Newton step at
                # each output point (quadratic convergence) makes them hold to machine
                # precision
                Zn = np.array(self.mapped(self.f_newton, n)(Xm, Zm, Pm, Dm, np.asarray(T)[None, :]))
                Zm = np.where(np.isfinite(Zn), Zn, Zm)
            data = self._output_columns(Xm, Zm, Pm, Dm, T)
        fv = self.compiled.flat.variables
        names = list(self.result_names)
        units = {k: fv[k].unit for k in names if k in fv and fv[k].unit}
        desc = {k: fv[k].description for k in names if k in fv and fv[k].description}
        params = dict(zip(self.em.p_names, map(float, p)))
        return Result(np.asarray(T, dtype=float), names, data, units=units, descriptions=desc,
                      parameters=params, model_name=self.compiled.name, status=status,
                      message=message, events=events)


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


class _Rows:
    """Result rows as blocks of columns (time, states, algebraic, discrete values);
    ``columns_d(d, T)`` gives the discrete values at each time (Simulator.columns_d)."""

    def __init__(self, columns_d):
        self.t, self.x, self.z, self.d = [], [], [], []
        self.columns_d = columns_d

    def record_many(self, T, X, Z, d):
        self.t.append(np.asarray(T, dtype=float))
        self.x.append(X), self.z.append(Z)
        self.d.append(self.columns_d(d, T))

    def record(self, t, x, z, d):
        self.record_many([t], x[:, None], z[:, None], d)

    def last_time(self):
        return self.t[-1][-1] if self.t else None


class _Reselect(Exception):
    """Raised inside a run where the chosen states stop determining the other variables."""

    def __init__(self, t, x, z, d):
        super().__init__(f"re-select states at t = {t}")
        self.t, self.x, self.z, self.d = t, x, z, d


def _merge(parts: list, status, message, events) -> Result:
    """One Result from the parts of a run with several state selections (columns by the
    names of the first part; a name a later part lacks is NaN there)."""
    if len(parts) == 1:
        r = parts[0]
        r.status, r.message, r.events = status, message, events
        return r
    names = parts[0].names
    blocks = []
    for r in parts:
        index = {n: k for k, n in enumerate(r.names)}
        block = np.full((len(r.time), len(names)), np.nan)
        for j, n in enumerate(names):
            if n in index:
                block[:, j] = r.data[:, index[n]]
        blocks.append(block)
    first = parts[0]
    return Result(np.concatenate([r.time for r in parts]), names, np.vstack(blocks),
                  units=first.units, descriptions=first.descriptions,
                  parameters=first.parameters, model_name=first.model_name, status=status,
                  message=message, events=events)
