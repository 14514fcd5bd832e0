"""Adaptive Radau IIA integrator (3 stages, order 5): the RADAU5 scheme of Hairer & Wanner,
"Solving Ordinary Differential Equations II", 2nd ed., section IV.8, for semi-explicit
index-1 DAEs

    x' = f(t, x, z, p),    0 = g(t, x, z, p)          (nz = 0: a plain ODE),

written as  M y' = F(t, y)  with  y = (x, z),  F = (f, g),  M = diag(I_nx, 0).  It follows
Hairer's Fortran code RADAU5 (version of July 9, 1996, default parameters) step for step:
given the same tolerances (radau5_tolerances=True) it takes, on ODEs and on DAEs with this
mass matrix, the same steps, Jacobians and decompositions.

Method
------
Stages.  With the Radau IIA nodes c = ((4 - sqrt 6)/10, (4 + sqrt 6)/10, 1) and coefficient
matrix A = (a_ij), the stage increments Z_i = Y_i - y0 of a step t0 -> t0 + h solve

    M Z_i = h sum_j a_ij F(t0 + c_j h, y0 + Z_j),   i = 1, 2, 3,      y1 = y0 + Z_3.

(The algebraic rows say g = 0 at each stage; y1 is the last stage: the method is stiffly
accurate, which is what lets it solve index-1 DAEs as they are.)  Multiplied by A^-1/h and
transformed with T, T^-1 A^-1 T = diag(gamma, [[alpha, -beta], [beta, alpha]]), W = (T^-1 (x) I) Z,
the simplified Newton iteration with J = dF/dy at (t0, y0) splits into one real and one
complex n x n system (n = nx + nz):

    (gamma/h M - J) dW_1 = r_1,
    ((alpha + i beta)/h M - J) (dW_2 + i dW_3) = r_2 + i r_3,
    r = (T^-1 (x) I) (F(t0 + c_j h, y0 + Z_j))_j - (Lambda/h (x) M) W,

Lambda being the block diagonal matrix above.  Both matrices are LU-factored by LAPACK getrf
and solved by getrs (the routines behind scipy.linalg.lu_factor/lu_solve, called directly
for a small per-step overhead).  The residuals of the three stages are one CasADi call (the
model function inlined three times into one Function of t0, h, y0, W, p); the exact Jacobian
and F are CasADi Functions too, and so is the per-step vector algebra below; all are
evaluated through CasADi function buffers bound once to this object's work arrays.

Newton iteration (Hairer's rate monitoring).  ||v|| = sqrt(sum (v_i/sc_i)^2 / (3n)) and
Theta_k = ||dW_k|| / ||dW_(k-1)|| (from k = 3 on the geometric mean of the last two ratios).
The iteration stops when eta ||dW_k|| <= kappa, eta = Theta/(1 - Theta),
kappa = max(10 uround/rtol, min(0.03, sqrt(rtol))); in the first iteration eta is that of the
previous step raised to 0.8.  Theta >= 0.99 or nit = 7 iterations reject the step with h/2;
a predicted ||dW_nit|| = eta Theta^(nit-1-k) ||dW_k|| > kappa rejects it with
h * 0.8 (predicted/kappa)^(-1/(4 + nit - 1 - k)).  The iteration starts from the collocation
polynomial of the previous step, extrapolated (zero in the first step).

Error estimate (the embedded order-3 solution, filtered):

    err = (gamma/h M - J)^-1 [F(t0, y0) + M (d_1 Z_1 + d_2 Z_2 + d_3 Z_3)/h],
    d = (-(13 + 7 sqrt 6)/3, (-13 + 7 sqrt 6)/3, -1/3);

where ||err|| >= 1 in the first step or after a rejection, it is recomputed once with
F(t0, y0 + err) in place of F(t0, y0) (this tames the estimate for stiff components).
||err|| = sqrt(sum (err_i/sc_i)^2 / n), sc_i = atol_i + rtol |y0_i|.

Step-size control.  fac = min(safe, safe (1 + 2 nit)/(newt + 2 nit)) (safe = 0.9, newt the
Newton iterations of the step), quot = clip(||err||^(1/4)/fac, 1/8, 5), h_new = h/quot.
After an accepted step the predictive controller of Gustafsson can only shrink it further:
quot = max(quot, clip((h_acc/h) (||err||^2/err_acc)^(1/4)/safe, 1/8, 5)), h_acc and
err_acc = max(1e-2, ||err||) being those of the previous accepted step.  A rejected first step
is retried with h/10, other rejected ones with h_new; a step after a rejection may not grow.
After an accepted step the Jacobian is kept if the last Newton rate was Theta <= 1e-3, and
then, if also 1 <= h_new/h <= 1.2, h and the LU factors are kept as well.

Tolerances.  By default rtol and atol enter sc_i as given, as in scipy's Radau (the error
test is on the local error estimate, like CVODES').  The estimate is of order 3 while the
method has order 5, so the error actually made is much smaller than rtol: RADAU5 itself
therefore replaces rtol by rtol' = 0.1 rtol^(2/3) (and atol by atol rtol'/rtol), making the
global error about rtol; radau5_tolerances=True does the same.  The two are a relabelling of
one another: rtol = 1e-8 here is RADAU5 called with rtol = 3.2e-11.

Dense output: the collocation polynomial of the last step,
u(s) = y1 + s (k1 + (s - c2 + 1)(k2 + (s - c1 + 1) k3)), s = (t - t1)/h in [-1, 0],
gives the values at the output times (the steps do not stop at them).

Index-1 DAEs.  The algebraic rows of M are zero, so they carry no mass term in the Newton
residuals, the iteration matrices or the error estimate (Hairer's treatment of a singular
M); the algebraic variables are index-1 variables of RADAU5 (scaled like the states).  An
inconsistent z0 is first made consistent by Newton's method on g(t0, x0, z, p) = 0 for z.

Failures raise RuntimeError naming the time and the reason: step size too small
(0.1 |h| <= uround |t|; the message gives the reason of the last rejection: Newton iteration
diverged or did not converge, non-finite values, error test), iteration matrix repeatedly
singular, max_steps (accepted and rejected) between two output points reached (SUNDIALS'
mxstep), no consistent z0, F not finite at t0.
"""
from __future__ import annotations

import math
from bisect import bisect_right

import casadi as ca
import numpy as np
from scipy.linalg import lapack

from .errors import IntegrationFailure

# --- method constants (RADCOR of radau5.f) ---------------------------------------------
_SQ6 = math.sqrt(6.0)
C1 = (4.0 - _SQ6) / 10.0
C2 = (4.0 + _SQ6) / 10.0
C1M1 = C1 - 1.0
C2M1 = C2 - 1.0
C1MC2 = C1 - C2
DD = (-(13.0 + 7.0 * _SQ6) / 3.0, (-13.0 + 7.0 * _SQ6) / 3.0, -1.0 / 3.0)
_CBRT81, _CBRT9 = 81.0 ** (1.0 / 3.0), 9.0 ** (1.0 / 3.0)
_U1 = (6.0 + _CBRT81 - _CBRT9) / 30.0          # real eigenvalue of A
_ALPH = (12.0 - _CBRT81 + _CBRT9) / 60.0       # complex pair of A
_BETA = (_CBRT81 + _CBRT9) * math.sqrt(3.0) / 60.0
_CNO = _ALPH ** 2 + _BETA ** 2
GAMMA = 1.0 / _U1                   # eigenvalues of A^-1: gamma, alpha +- i beta
ALPHA = _ALPH / _CNO
BETA = _BETA / _CNO
T = ((9.1232394870892942792e-02, -0.14125529502095420843, -3.0029194105147424492e-02),
     (0.24171793270710701896, 0.20412935229379993199, 0.38294211275726193779),
     (0.96604818261509293619, 1.0, 0.0))
TI = ((4.3255798900631553510, 0.33919925181580986954, 0.54177053993587487119),
      (-4.1787185915519047273, -0.32768282076106238708, 0.47662355450055045196),
      (-0.50287263494578687595, 2.5719269498556054292, -0.59603920482822492497))

# --- RADAU5 default parameters ------------------------------------------------------------
UROUND = 1e-16
SAFE = 0.9
THET = 0.001              # keep the Jacobian when the Newton rate is below this
NIT = 7                   # max Newton iterations per step
QUOT1, QUOT2 = 1.0, 1.2   # keep h (and the LU factors) when QUOT1 <= h_new/h <= QUOT2
FACL, FACR = 5.0, 1.0 / 8.0   # 1/5 <= h_new/h <= 8
H0 = 1e-6                 # initial step size
CFAC = SAFE * (1 + 2 * NIT)


def _combine(M, cols):
    """The columns sum_j M[i][j] cols[j], i = 0..2 (M a 3 x 3 matrix of numbers)."""
    return [sum(M[i][j] * cols[j] for j in range(3)) for i in range(3)]


class RadauIntegrator:
    """Radau IIA (RADAU5) for the DAE ``dae``, the dict casadi.integrator takes ("x", "z",
    "p", "t", "ode", "alg"; "z"/"alg" absent or empty for an ODE, "p"/"t" may be absent;
    SX or MX, MX being expanded to SX where possible).

    ``rtol`` (scalar) and ``atol`` (scalar, or per variable: nx + nz entries, states first)
    are fixed at construction; ``radau5_tolerances`` selects RADAU5's transformation of them
    (see the module docstring); ``max_steps`` bounds the steps, accepted and rejected, from
    one output point to the next (as SUNDIALS' max_num_steps).  Build once per model and call :meth:`integrate` for each run;
    after a call ``stats`` holds its counters (steps, accepted, rejected (after the first
    accepted step, as RADAU5 counts them), newton (iterations = evaluations of the 3 stages),
    jacobians, decompositions)."""

    def __init__(self, dae: dict, rtol: float, atol, max_steps: int = 100000,
                 radau5_tolerances: bool = False):
        x = dae["x"]
        kind = ca.MX if isinstance(x, ca.MX) else ca.SX
        z = dae.get("z")
        z = kind.sym("z", 0) if z is None else z
        p = dae.get("p")
        p = kind.sym("p", 0) if p is None else p
        t = dae.get("t")
        t = kind.sym("t") if t is None else t
        alg = dae.get("alg")
        alg = kind(0, 1) if alg is None else alg
        if alg.numel() != z.numel() or dae["ode"].numel() != x.numel():
            raise ValueError("RadauIntegrator: the sizes of ode/alg and x/z differ")
        nx, nz = self.nx, self.nz = x.numel(), z.numel()
        n = self.n = nx + nz
        self.np = p.numel()
        f0 = ca.Function("radau_F0", [t, x, z, p], [ca.vertcat(dae["ode"], alg)])
        if kind is ca.MX:
            try:
                f0 = f0.expand()
            except RuntimeError:
                pass        # calls that cannot be expanded: stay MX

        rtol = float(rtol)
        atol = np.asarray(atol, dtype=float).ravel()
        if atol.size == 1:
            atol = np.full(n, atol[0])
        elif atol.size != n:
            raise ValueError(f"RadauIntegrator: atol must be a scalar or have {n} entries")
        if rtol <= 10 * UROUND or np.any(atol <= 0):
            raise ValueError("RadauIntegrator: the tolerances must be positive, rtol > 1e-15")
        self.rtol, self.atol = rtol, atol
        self._rtol = 0.1 * rtol ** (2.0 / 3.0) if radau5_tolerances else rtol
        self._atol = atol * (self._rtol / rtol)
        self._fnewt = max(10 * UROUND / self._rtol, min(0.03, math.sqrt(self._rtol)))
        self.max_steps = int(max_steps)
        self._build(f0)

        # work arrays, bound to the CasADi function buffers and updated in place
        self._tb = np.zeros(2)              # (t0, h) of the step
        self._q = np.zeros(1)               # h/h_old, for the Newton starting values
        self._y = np.zeros(n)               # y0, the solution at t0
        self._y1 = np.zeros(n)              # y1 = y0 + Z_3
        self._ye = np.zeros(n)              # y0 + err (second error estimate)
        self._p = np.zeros(self.np)
        self._w = np.zeros((n, 3))          # W, row i = (W1_i, W2_i, W3_i)
        self._cont = np.zeros((3, n))       # dense output coefficients k1, k2, k3
        self._r1 = np.zeros(n)              # r1, solved in place into dW1
        self._r23 = np.zeros(2 * n)         # r2 + i r3 as (re, im) pairs, then dW2 + i dW3
        self._rs = np.zeros(n)              # 1/sc of the step
        self._rs2 = np.zeros(2 * n)         # each 1/sc_i twice
        self._dyno = np.zeros(1)            # ||dW||
        self._f = np.zeros(n)               # F(t0, y0)
        self._fe = np.zeros(n)              # F(t0, y0 + err)
        self._f2 = np.zeros(n)              # M (d . Z)/h
        self._rhs = np.zeros(n)             # F(t0, y0) + M (d . Z)/h
        self._jac = np.zeros(n * n)         # J, column-major
        self._buffers = []
        t_arg, w_arg = memoryview(self._tb[:1]), self._w.reshape(-1)
        cont_arg = self._cont.reshape(-1)
        self._eval_R = self._bind(self._R, [self._tb, self._y, w_arg, self._p],
                                  [self._r1, self._r23])
        self._eval_F = self._bind(self._F, [t_arg, self._y, self._p], [self._f])
        self._eval_Fe = self._bind(self._F, [t_arg, self._ye, self._p], [self._fe])
        self._eval_J = self._bind(self._J, [t_arg, self._y, self._p], [self._jac])
        self._eval_S = self._bind(self._S, [self._q, cont_arg], [w_arg])
        self._eval_E = self._bind(self._E, [self._tb, w_arg, self._f], [self._f2, self._rhs])
        self._eval_A = self._bind(self._A, [self._y, w_arg],
                                  [self._y1, cont_arg, self._rs, self._rs2])
        self._eval_N = self._bind(self._N, [self._r1, self._r23, self._rs], [self._dyno])
        self.stats = {}

    def _build(self, f0):
        """The CasADi Functions: F, J = dF/dy and (g, dg/dz) of (t, y, p); R, the Newton
        residuals (r1, r2 + i r3) of the 3 stages; S, the Newton starting values W from the
        last step's dense output; E, the error estimate's right-hand side; A, y1, the dense
        output coefficients and the error weights 1/sc of an accepted step; N, ||dW||."""
        nx, nz, n = self.nx, self.nz, self.n
        K = ca.SX if f0.is_a("SXFunction") else ca.MX
        t, y, p = K.sym("t"), K.sym("y", n), K.sym("p", self.np)

        def F(tt, yy):
            return f0(tt, yy[:nx], yy[nx:], p)

        Fy = F(t, y)
        self._F = ca.Function("radau_F", [t, y, p], [ca.densify(Fy)])
        self._J = ca.Function("radau_J", [t, y, p], [ca.densify(ca.jacobian(Fy, y))])
        self._G = ca.Function("radau_G", [t, y, p], [ca.densify(Fy[nx:]),
                                                     ca.densify(ca.jacobian(Fy[nx:], y)[:, nx:])])

        def mass(v):                        # M v
            return ca.vertcat(v[:nx], ca.DM.zeros(nz))

        def stage_matrix(sym):              # the 3n-vector of an (n, 3) row-major array
            m = ca.reshape(sym, 3, n).T
            return [m[:, j] for j in range(3)]

        # R: inputs (t0, h), y0, W, p
        tv, w = K.sym("tv", 2), K.sym("w", 3 * n)
        t0, h = tv[0], tv[1]
        W = stage_matrix(w)
        Z = _combine(T, W)
        G = _combine(TI, [F(t0 + c * h, y + Zi) for c, Zi in zip((C1, C2, 1.0), Z)])
        r1 = G[0] - (GAMMA / h) * mass(W[0])
        r2 = G[1] - (ALPHA / h) * mass(W[1]) + (BETA / h) * mass(W[2])
        r3 = G[2] - (ALPHA / h) * mass(W[2]) - (BETA / h) * mass(W[1])
        self._R = ca.Function("radau_R", [tv, y, w, p],
                              [ca.densify(r1), ca.densify(ca.vec(ca.horzcat(r2, r3).T))])

        # the model-independent algebra: SX
        q, ys, ws, y0f = ca.SX.sym("q"), ca.SX.sym("y", n), ca.SX.sym("w", 3 * n), \
            ca.SX.sym("f", n)
        tvs, cs = ca.SX.sym("tv", 2), ca.SX.sym("cont", 3 * n)
        k1, k2, k3 = cs[:n], cs[n:2 * n], cs[2 * n:]
        Zs = [cq * (k1 + (cq - C2M1) * (k2 + (cq - C1M1) * k3)) for cq in (C1 * q, C2 * q, q)]
        self._S = ca.Function("radau_S", [q, cs], [ca.vec(ca.horzcat(*_combine(TI, Zs)).T)])
        Z = _combine(T, stage_matrix(ws))
        f2 = mass(sum(d * Zi for d, Zi in zip(DD, Z)) / tvs[1])
        self._E = ca.Function("radau_E", [tvs, ws, y0f],
                              [ca.densify(f2), ca.densify(f2 + y0f)])
        c1 = (Z[1] - Z[2]) / C2M1
        ak = (Z[0] - Z[1]) / C1MC2
        acont3 = (ak - Z[0] / C1) / C2
        c2 = (ak - c1) / C1M1
        y1 = ys + Z[2]
        rs = 1 / (ca.DM(self._atol) + self._rtol * ca.fabs(y1))
        self._A = ca.Function("radau_A", [ys, ws], [y1, ca.vertcat(c1, c2, c2 - acont3), rs,
                                                    ca.repmat(rs.T, 2, 1)[:]])
        d1, d23, rss = ca.SX.sym("d1", n), ca.SX.sym("d23", 2 * n), ca.SX.sym("rs", n)
        scaled = ca.vertcat(d1 * rss, d23 * ca.repmat(rss.T, 2, 1)[:])
        self._N = ca.Function("radau_N", [d1, d23, rss], [ca.sqrt(ca.sumsqr(scaled) / (3 * n))])

    def _bind(self, fn, args, results):
        """A no-argument evaluator of ``fn`` reading ``args`` and writing ``results``
        (contiguous float arrays, kept alive by self; CasADi checks only that each is large
        enough, the assertions here that each has exactly the size of its argument)."""
        buf, evaluate = fn.buffer()
        for i, a in enumerate(args):
            a = a if isinstance(a, memoryview) else memoryview(a)
            assert a.nbytes == 8 * fn.nnz_in(i), (fn.name(), i)
            buf.set_arg(i, a)
        for i, r in enumerate(results):
            assert r.size == fn.nnz_out(i) == fn.numel_out(i), (fn.name(), i)
            buf.set_res(i, memoryview(r))
        self._buffers.append(buf)
        return evaluate

    # ------------------------------------------------------------------------------------
    def integrate(self, t0: float, times, x0, z0, p):
        """Integrate from (t0, x0, z0) with parameters p; return (X, Z), nx x len(times) and
        nz x len(times), at the output ``times`` (increasing, >= t0; those equal to t0 get
        the consistent initial values).  z0 may be inconsistent (ignored for an ODE).
        On failure IntegrationFailure (a RuntimeError) with the output points reached."""
        times = np.asarray(times, dtype=float).ravel()
        t0 = float(t0)
        if times.size and (np.any(np.diff(times) < 0) or times[0] < t0):
            raise ValueError("RadauIntegrator: output times must be increasing and >= t0")
        nx = self.nx
        out = np.full((times.size, self.n), np.nan)
        try:
            self._p[:] = np.asarray(p, dtype=float).ravel()
            self._y[:nx] = np.asarray(x0, dtype=float).ravel()
            if self.nz:
                self._y[nx:] = self._consistent_z(t0, np.asarray(z0, dtype=float).ravel())
            k = bisect_right(times.tolist(), t0)
            out[:k] = self._y
            if k < times.size:
                self._run(t0, times, k, out)
        except RuntimeError as err:
            raise IntegrationFailure.from_outputs(str(err), out[:, :nx], out[:, nx:]) from err
        return out[:, :nx].T.copy(), out[:, nx:].T.copy()

    def _consistent_z(self, t0, z):
        """z with g(t0, x0, z, p) = 0 by Newton's method (the step halved until the residual
        decreases); converged when the Newton step is below 1e-6 of the user's error
        weights atol + rtol |z|."""
        nx = self.nx
        y = self._y.copy()
        y[nx:] = z

        def residual(yy):
            g, gz = self._G(t0, yy, self._p)
            return np.array(g).ravel(), np.array(gz)

        g, gz = residual(y)
        for _ in range(50):
            if not (np.all(np.isfinite(g)) and np.all(np.isfinite(gz))):
                break
            try:
                dz = -np.linalg.solve(gz, g)
            except np.linalg.LinAlgError:
                break
            sc = self.atol[nx:] + self.rtol * np.abs(y[nx:])
            if math.sqrt(np.mean((dz / sc) ** 2)) <= 1e-6:
                return y[nx:] + dz
            lam, norm = 1.0, np.linalg.norm(g)
            while lam > 1e-6:
                yt = y.copy()
                yt[nx:] += lam * dz
                gt, gzt = residual(yt)
                if np.linalg.norm(gt) < norm:
                    break
                lam *= 0.5
            else:
                break
            y, g, gz = yt, gt, gzt
        raise RuntimeError(f"Radau: no consistent algebraic variables at t = {t0:.10g} "
                           f"(Newton's method on the algebraic equations did not converge)")

    # ------------------------------------------------------------------------------------
    def _run(self, t0, times, k, out):
        """RADAU5's step loop (RADCOR) from t0 to times[-1], filling out[k:] by dense
        output.  need_jac/need_dec stand for Hairer's labels 10 (new Jacobian) and 20 (new
        LU factors); with neither the step is retried at label 30 with the old factors."""
        nx, n = self.nx, self.n
        y, y1, ye, w, tb, q = self._y, self._y1, self._ye, self._w, self._tb, self._q
        cont, r1, r23c, dyn = self._cont, self._r1, self._r23.view(complex), self._dyno
        f, fe, f2, rhs = self._f, self._fe, self._f2, self._rhs
        W1, W23 = w[:, 0], w[:, 1:].view(complex)[:, 0]
        jac = self._jac.reshape((n, n), order="F")
        mass = np.zeros((n, n), order="F")           # M = diag(I_nx, 0)
        mass[range(nx), range(nx)] = 1.0
        mass_c = mass.astype(complex, order="F")
        eval_R, eval_F, eval_Fe, eval_J = self._eval_R, self._eval_F, self._eval_Fe, self._eval_J
        eval_S, eval_E, eval_A, eval_N = self._eval_S, self._eval_E, self._eval_A, self._eval_N
        dgetrf, zgetrf, dgetrs, zgetrs = lapack.dgetrf, lapack.zgetrf, lapack.dgetrs, \
            lapack.zgetrs
        rtol, atol, fnewt, max_steps = self._rtol, self._atol, self._fnewt, self.max_steps
        sqrt, inf = math.sqrt, math.inf
        tlist = times.tolist()
        nout = len(tlist)
        tend = tlist[-1]
        steps = accepted = rejected = newton = jacobians = decompositions = 0
        steps_at_output = 0     # steps taken when the last output point was passed

        x = t0
        hmaxn = tend - t0
        h = min(H0, hmaxn)
        last = False
        if x + h * 1.0001 - tend >= 0:
            h, last = tend - x, True
        hold = h
        reject, first = False, True
        faccon, theta = 1.0, THET
        nsing = 0
        hacc = erracc = 1.0
        why = ""            # reason of the last rejection, for the error message
        rs = self._rs
        rs[:] = 1.0 / (atol + rtol * np.abs(y))
        self._rs2[:] = np.repeat(rs, 2)
        tb[0] = x
        eval_F()
        if not np.all(np.isfinite(f)):
            raise RuntimeError(f"Radau: the right-hand side is not finite at t = {x:.10g}")
        lu1 = piv1 = lu2 = piv2 = jac_c = None
        need_jac = need_dec = True
        caljac = False
        try:
            while True:
                if need_jac:
                    tb[0] = x
                    eval_J()
                    jac_c = jac.astype(complex, order="F")
                    caljac = True
                    jacobians += 1
                if need_dec:
                    e1 = mass * (GAMMA / h)
                    e1 -= jac
                    lu1, piv1, info1 = dgetrf(e1, overwrite_a=1)
                    e2 = mass_c * complex(ALPHA / h, BETA / h)
                    e2 -= jac_c
                    lu2, piv2, info2 = zgetrf(e2, overwrite_a=1)
                    decompositions += 1
                    if info1 or info2:
                        nsing += 1
                        if nsing >= 5:
                            raise RuntimeError(f"Radau: the iteration matrix is repeatedly "
                                               f"singular at t = {x:.10g} (h = {h:.3g})")
                        why = "singular iteration matrix"
                        h *= 0.5
                        reject, last = True, False
                        need_jac = not caljac
                        continue
                need_jac = need_dec = False
                # --- label 30: the step x -> x + h
                steps += 1
                if steps - steps_at_output > max_steps:
                    raise RuntimeError(f"Radau: max_steps = {max_steps} reached after the "
                                       f"last output point, at t = {x:.10g} (h = {h:.3g})")
                if 0.1 * abs(h) <= abs(x) * UROUND:
                    raise RuntimeError(f"Radau: the step size became too small at "
                                       f"t = {x:.10g} (h = {h:.3g}"
                                       + (f"; last rejection: {why})" if why else ")"))
                xph = tend if last else x + h
                if first:
                    w[:] = 0.0
                else:
                    q[0] = h / hold
                    eval_S()
                # --- simplified Newton iteration
                tb[0], tb[1] = x, h
                newt = 0
                faccon = max(faccon, UROUND) ** 0.8
                theta = THET
                dynold = thqold = 1.0
                fail = None     # "halve" (Hairer's label 78) or "shrink" (slow convergence)
                while True:
                    if newt >= NIT:
                        fail, why = "halve", "Newton iteration did not converge"
                        break
                    eval_R()
                    dgetrs(lu1, piv1, r1, 0, 1)       # in place (overwrite_b): r1 := dW1
                    zgetrs(lu2, piv2, r23c, 0, 1)     # r23 := dW2 + i dW3
                    newt += 1
                    eval_N()
                    dyno = float(dyn[0])
                    if not dyno < inf:
                        fail, why = "halve", "non-finite residuals"
                        break
                    if 1 < newt < NIT:
                        thq = dyno / dynold
                        theta = thq if newt == 2 else sqrt(thq * thqold)
                        thqold = thq
                        if theta < 0.99:
                            faccon = theta / (1.0 - theta)
                            dyth = faccon * dyno * theta ** (NIT - 1 - newt) / fnewt
                            if dyth >= 1.0:
                                qnewt = max(1e-4, min(20.0, dyth))
                                h *= 0.8 * qnewt ** (-1.0 / (4.0 + NIT - 1 - newt))
                                fail, why = "shrink", "slow Newton convergence"
                                break
                        else:
                            fail, why = "halve", "Newton iteration diverged"
                            break
                    dynold = max(dyno, UROUND)
                    W1 += r1
                    W23 += r23c
                    if faccon * dyno <= fnewt:
                        break
                newton += newt
                if fail is None:
                    # --- error estimate
                    eval_E()
                    e = dgetrs(lu1, piv1, rhs)[0]
                    es = e * rs
                    err = max(sqrt(es.dot(es) / n), 1e-10)
                    if err >= 1.0 and (first or reject):
                        np.add(y, e, out=ye)
                        eval_Fe()
                        es = dgetrs(lu1, piv1, fe + f2)[0] * rs
                        err = max(sqrt(es.dot(es) / n), 1e-10)
                    if not err < inf:
                        fail, why = "halve", "non-finite error estimate"
                if fail is not None:
                    if fail == "halve":
                        h *= 0.5
                    reject, last = True, False
                    need_dec, need_jac = True, not caljac
                    continue
                # --- new step size
                fac = min(SAFE, CFAC / (newt + 2 * NIT))
                quot = max(FACR, min(FACL, err ** 0.25 / fac))
                hnew = h / quot
                if err >= 1.0:
                    # --- rejected
                    reject, last = True, False
                    why = "error test"
                    h = h * 0.1 if first else hnew
                    if accepted:
                        rejected += 1
                    need_dec, need_jac = True, not caljac
                    continue
                # --- accepted
                first = False
                accepted += 1
                if accepted > 1:                # predictive controller of Gustafsson
                    facgus = (hacc / h) * (err * err / erracc) ** 0.25 / SAFE
                    quot = max(quot, max(FACR, min(FACL, facgus)))
                    hnew = h / quot
                hacc, erracc = h, max(1e-2, err)
                hold, x = h, xph
                eval_A()
                y[:] = y1
                if last or tlist[k] <= x:       # dense output on (x - hold, x]
                    j = nout if last else bisect_right(tlist, x, k)
                    s = ((times[k:j] - x) / hold)[:, None]
                    out[k:j] = y + s * (cont[0] + (s - C2M1) * (cont[1] + (s - C1M1) * cont[2]))
                    k, steps_at_output = j, steps
                caljac = False
                if last:
                    return
                tb[0] = x
                eval_F()
                hnew = min(hnew, hmaxn)
                if reject:
                    hnew = min(hnew, h)
                reject = False
                if x + hnew / QUOT1 - tend >= 0:
                    h, last = tend - x, True
                else:
                    if theta <= THET and QUOT1 <= hnew / h <= QUOT2:
                        continue                # label 30: same h, same LU factors
                    h = hnew
                need_dec, need_jac = True, theta > THET
        finally:
            self.stats = dict(steps=steps, accepted=accepted, rejected=rejected, newton=newton,
                              jacobians=jacobians, decompositions=decompositions)
