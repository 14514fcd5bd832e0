"""Time tables in a run (acausal.lang.lookup): the active polynomial piece of each table.

With timeEvents=Always the piece is a discrete value set at every breakpoint (a time event);
with AtDiscontinuities or NoTimeEvents the integrator's DAE picks the piece by time (an MX
function around the model's SX functions) and output points take the piece of their time.

:class:`TimeTables` is a part of :class:`~.simulate.Simulator`.
"""
from __future__ import annotations

import casadi as ca
import numpy as np

from .errors import SimulationError


class TimeTables:
    """The pieces of the time tables of a Simulator."""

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
