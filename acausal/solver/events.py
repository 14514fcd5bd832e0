"""Events of a run: crossings of the relations, their location, and the event iteration.

Between events every relation is frozen (a discrete value); after each chunk of integration
the crossing functions are evaluated at the output points (and on the cubic Hermite
interpolant between them, for a crossing that goes there and back). A crossing is bracketed
and refined by re-integration, then on the Hermite interpolant to ``event_tolerance``.
Relations of time and parameters only are time events in closed form.

At an event instant the event iteration solves, for the pre() values held, the mixed system
of relations, discrete variables and algebraic variables (:meth:`EventHandling.settle`),
fires the when-clauses (reinit, assignments, terminate), sets pre(v) := v, and repeats until
no discrete value changes.

:class:`EventHandling` is a part of :class:`~.simulate.Simulator` (it uses the compiled
functions the Simulator builds).
"""
from __future__ import annotations

import itertools

import casadi as ca
import numpy as np

from .errors import SimulationError

MAX_EVENT_ITERATIONS = 50


class EventHandling:
    """Relations, crossings, event location and the event iteration of a Simulator."""

    def literal(self, g):
        return np.where(self.strict, g > 0, g >= 0).astype(float)


    def crossings(self, X, Z, p, D, T):
        """Crossing function values at many points (columns)."""
        n = len(T)
        if not len(self.strict):
            return np.zeros((0, n))
        f = self.mapped(self.f_cross, n)
        return np.array(f(X, Z, p[:, None], D, np.asarray(T)[None, :]))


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
        G, dG = (np.array(v) for v in f(Xa, Za, p[:, None], Da,
                                        Ta[None, :]))
        bad = self.mismatch(G[:, 1:], d)
        h = np.diff(Ta)
        g0, g1, s0, s1 = G[:, :-1], G[:, 1:], dG[:, :-1] * h, dG[:, 1:] * h
        # g(u) = a u^3 + b u^2 + c u + g0 on u in [0, 1]; extrema where 3a u^2 + 2b u + c = 0
        a = 2 * g0 - 2 * g1 + s0 + s1
        b = -3 * g0 + 3 * g1 - 2 * s0 - s1
        c = s0
        # (points past a failure of a diverging frozen mode may hold huge values)
        with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
            root = np.sqrt(np.maximum(b * b - 3 * a * c, 0.0))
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
        searched = (f"searched the {2 ** len(switching)} combinations of {len(switching)} "
                    f"relations" if 0 < len(switching) <= self.MAX_SEARCHED else
                    f"{len(switching)} relations switch, too many to search")
        raise SimulationError(f"the event iteration at t = {t:.10g} found no consistent "
                              f"values of the relations and discrete variables ({searched}); "
                              f"these keep switching: " + "; ".join(names[:8]))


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
