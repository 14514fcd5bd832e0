"""Stage 8b, initialisation: a consistent start point (x0, z0, d0) from the initial system.

The tearing variables of the initial system are solved by a damped Newton method from their
start values (CasADi evaluates residuals and the exact Jacobian). Discrete values (event
conditions, discrete variables, pre() values) are iterated to a fixed point around it, as
Modelica's initial event iteration does. If Newton fails and the model uses homotopy(),
the homotopy parameter is swept from 0 (simplified model) to 1. On failure the error names
the equations with the largest residuals at the best point found.
"""
from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from ..lang.component import ModelError
from ..lang.expressions import HOMOTOPY_LAMBDA, _INITIAL, time as TIME


class InitializationError(ModelError):
    """No consistent initial point was found."""


@dataclass
class InitialPoint:
    x: np.ndarray
    z: np.ndarray
    d: np.ndarray
    iterations: int


class Initializer:
    """Compiled functions of a model's initial system (built once per compiled model)."""

    def __init__(self, compiled):
        em = compiled.emitted
        ini = compiled.initial
        self.em, self.ini = em, ini
        zi = ca.vertcat(*ini.composed.z) if ini.composed.z else ca.SX(0, 1)
        p = ca.vertcat(*em.p) if em.p else ca.SX(0, 1)
        d = ca.vertcat(*em.d) if em.d else ca.SX(0, 1)
        res = ca.vertcat(*ini.composed.residuals) if ini.composed.residuals else ca.SX(0, 1)
        value = ini.composed.value
        xs = [value.get(n, s) for n, s in zip(em.x_names, em.x)]
        zs = [value.get(s.name(), s) for s in em.z]
        args = [zi, p, d, TIME]
        self.n_zi = zi.numel()
        self.residual = ca.Function("init_res", args, [res])
        self.jacobian = ca.Function("init_jac", args, [ca.jacobian(res, zi)])
        self.point = ca.Function("init_point", args,
                                 [ca.vertcat(*xs) if xs else ca.SX(0, 1),
                                  ca.vertcat(*zs) if zs else ca.SX(0, 1)])
        self.res_text = [ini.sorted.equations[i].describe() for i in ini.composed.residual_eq]
        self.redundant_text = [e.describe() for e, _ in ini.redundant]
        self.redundant = ca.Function("init_redundant", args, [ca.vertcat(*[r for _, r in ini.redundant])
                                                              if ini.redundant else ca.SX(0, 1)])
        guesses = [ini.guesses[s.name()] for s in ini.composed.z]
        self.f_guess = ca.Function("init_guess", [p], [ca.vertcat(*guesses) if guesses
                                                       else ca.SX(0, 1)])
        self.uses_homotopy = ca.depends_on(res, HOMOTOPY_LAMBDA) if self.n_zi else False
        self.i_lambda = em.d_names.index(HOMOTOPY_LAMBDA.name())
        self.i_initial = em.d_names.index(_INITIAL.name())

    def newton(self, zi, p, d, t, tol=1e-10, max_iter=60):
        """Damped Newton; returns (z, ||residual||_inf, converged)."""
        if self.n_zi == 0:
            return zi, 0.0, True
        r = np.array(self.residual(zi, p, d, t)).ravel()
        nr = np.max(np.abs(r))
        for _ in range(max_iter):
            if not np.all(np.isfinite(r)):
                return zi, np.inf, False
            if nr <= tol * (1 + np.max(np.abs(zi))):
                return zi, nr, True
            J = np.array(self.jacobian(zi, p, d, t))
            try:
                step = np.linalg.solve(J, -r)
            except np.linalg.LinAlgError:
                step = np.linalg.lstsq(J, -r, rcond=None)[0]
            lam = 1.0
            while lam > 1e-6:
                zn = zi + lam * step
                rn = np.array(self.residual(zn, p, d, t)).ravel()
                nrn = np.max(np.abs(rn)) if np.all(np.isfinite(rn)) else np.inf
                if nrn < nr * (1 - 1e-4 * lam) or nrn <= tol:
                    break
                lam *= 0.5
            else:
                return zi, nr, False
            zi, r, nr = zn, rn, nrn
        return zi, nr, nr <= tol * 1e3 * (1 + np.max(np.abs(zi)))

    def solve(self, p, d, t, check_redundant=True):
        """(x, z) at the start; check_redundant: verify the redundant initial equations
        (only once the discrete values have settled)."""
        guess = np.array(self.f_guess(p)).ravel()
        zi = guess.copy()
        zi, nr, ok = self.newton(zi, p, d, t)
        if not ok and self.uses_homotopy:
            d_h = d.copy()
            zh = guess.copy()
            ok = True
            for lam in np.linspace(0.0, 1.0, 21):
                d_h[self.i_lambda] = lam
                zh, nr, ok = self.newton(zh, p, d_h, t)
                if not ok:
                    break
            if ok:
                zi = zh
        if not ok:
            r = np.array(self.residual(zi, p, d, t)).ravel()
            worst = np.argsort(-np.abs(np.nan_to_num(r, nan=np.inf)))[:5]
            lines = [f"initialisation failed at t = {t:g}: no consistent start point found "
                     f"(Newton on {self.n_zi} iteration variables, residual {nr:.3g}). "
                     f"Equations with the largest residuals:"]
            for k in worst:
                lines.append(f"  - {self.res_text[k]}: residual {r[k]:.4g}")
            lines.append("Check the start values (guesses) of the iteration variables: " +
                         ", ".join(f"{s.name()}={v:.4g}" for s, v in
                                   zip(self.ini.composed.z, zi)) + ".")
            raise InitializationError("\n".join(lines))
        if self.redundant_text and check_redundant:
            r = np.array(self.redundant(zi, p, d, t)).ravel()
            bad = [k for k in range(len(r)) if not abs(r[k]) <= 1e-8 * (1 + np.max(np.abs(zi),
                                                                                  initial=0))]
            if bad:
                raise InitializationError(
                    "the initial conditions are inconsistent: these initial equations are "
                    "redundant and do not hold at the start point found:\n" + "\n".join(
                        f"  - {self.redundant_text[k]}: residual {r[k]:.4g}" for k in bad))
        x, z = self.point(zi, p, d, t)
        return np.array(x).ravel(), np.array(z).ravel()
