"""MultiBody benchmark (issue 4): compile and simulation time of MultiBody models.

1. MSL DoublePendulum (3 s) and Fourbar1 (5 s) from models/msl, each on its reference
   output grid at rtol 1e-6 (the models' experiments equal the MSL reference settings in
   /work/shared/reference/msl/<Name>/experiment.json: interval 6e-4 s and 1e-3 s, 5000
   intervals): compile time (all compiler stages, best of 3), the time to build the solver's
   functions and the simulation time (Simulator.run alone, best of 5), once with every
   variable as a result column (the default) and once with only the reference signals
   (variable_filter), which shows how much of the run is spent computing output columns.
2. DoublePendulum against a hand-derived minimal-coordinate CasADi ODE of the same system
   (two revolute joints about z, the two steel boxes of MSL's DoublePendulum, damper
   d = 0.1 N.m.s/rad on the first joint, g = 9.80665 m/s2 along -y) integrated by the same
   SUNDIALS solver (CVODES through casadi.integrator, same reltol/abstol, same grid) in the
   same process, best of 5; the ratio is printed for both acausal runs. The hand ODE is first checked to be the same system: its joint
   angles must agree with acausal's revolute1.phi and revolute2.phi over the run (the script
   fails if the maximum difference exceeds ANGLE_TOL).
   The same system without the damper over 20 s at rtol 1e-8 with CVODES and with Radau
   IIA: simulation time and energy drift (goal: constant to 1e-7 of the largest kinetic
   energy), the energy from the hand-derived formulas.
3. An N-link planar pendulum chain (N = 5, 10, 20, 50 revolute joints about z, links
   alternately BodyCylinder and BodyShape, 0.2 m each) built from
   acausal.library.mechanics.multibody like the MSL examples: compile time (with time/N and
   the fitted exponent k of compile ~ N^k) and simulation time of 2 s.

Goals (issue 4): DoublePendulum simulation <= 2x the hand ODE; Fourbar1 simulation < 0.3 s;
compile time about linear in N, N = 50 under 10 s. Figures are printed as measured; a goal
not met is reported, not hidden. Run: python bench/bench_multibody.py [--sizes 5,10,20,50]
"""
from __future__ import annotations

import argparse
import math
import re
import sys
import time

import casadi as ca
import numpy as np

from common import best_of, load_msl

from acausal import Experiment, Model, connect
from acausal.compiler.pipeline import compile_model
from acausal.library.mechanics import multibody as mb
from acausal.simulate import options_for
from acausal.solver.simulate import SimulationError, Simulator, parameter_vector

RTOL = 1e-6
G = 9.80665                    # Modelica.Constants.g_n, the World's default gravity
ANGLE_TOL = 1e-5               # hand ODE vs acausal, max |joint angle difference| [rad]
SIZES = (5, 10, 20, 50)
CHAIN_STOP, CHAIN_INTERVAL = 2.0, 2e-3
LINK = 0.2                     # chain link length [m]
GOAL_DP_RATIO, GOAL_FOURBAR, GOAL_N50 = 2.0, 0.3, 10.0
ENERGY_STOP, GOAL_DRIFT = 20.0, 1e-7




def stages(compiled) -> str:
    return ", ".join(f"{k} {v * 1e3:.0f}" for k, v in compiled.timings.items()) + " ms"


# --- the hand-derived DoublePendulum ------------------------------------------------------

def double_pendulum_ode(d=0.1):
    """Minimal-coordinate ODE of MSL's DoublePendulum; x = (phi1, phi2, w1, w2), the
    relative joint angles and speeds of revolute1 and revolute2 (as acausal names them).
    Returns (dae, x0, energy): energy(x) gives (T, V), the kinetic and potential energy of
    the two boxes.

    Each BodyBox: r = {0.5, 0, 0}, width = height = 0.06 m, density 7700 kg/m3, so
    m = 7700*0.5*0.06*0.06 = 13.86 kg, centre of mass at 0.25 m along the box and
    I_zz = m*(L^2 + W^2)/12 about it. Planar motion in x-y, gravity along -y, joints about z;
    the damper adds the torque -d*w1 to joint 1. Lagrange's equations
    M(q) qdd = Q - dM/dt qd + dT/dq - dV/dq, derived symbolically by CasADi."""
    L, W, rho = 0.5, 0.06, 7700.0
    m = rho * L * W * W
    a = L / 2
    Izz = m * (L * L + W * W) / 12
    x = ca.SX.sym("x", 4)
    q, qd = x[:2], x[2:]
    th1, th2 = q[0], q[0] + q[1]                       # absolute angles of the two boxes
    c1 = ca.vertcat(a * ca.cos(th1), a * ca.sin(th1))
    o2 = ca.vertcat(L * ca.cos(th1), L * ca.sin(th1))
    c2 = o2 + ca.vertcat(a * ca.cos(th2), a * ca.sin(th2))
    v1, v2 = ca.jtimes(c1, q, qd), ca.jtimes(c2, q, qd)
    om1, om2 = qd[0], qd[0] + qd[1]
    T = 0.5 * m * (ca.dot(v1, v1) + ca.dot(v2, v2)) + 0.5 * Izz * (om1 ** 2 + om2 ** 2)
    V = m * G * (c1[1] + c2[1])
    M = ca.hessian(T, qd)[0]
    Q = ca.vertcat(-d * qd[0], 0)
    rhs = Q - ca.jtimes(ca.gradient(T, qd), q, qd) + ca.gradient(T, q) - ca.gradient(V, q)
    qdd = ca.solve(M, rhs)
    return ({"x": x, "ode": ca.simplify(ca.vertcat(qd, qdd))}, np.zeros(4),
            ca.Function("energy", [x], [T, V]))


def hand_integrator(dae, grid, rtol):
    return ca.integrator("F", "cvodes", dae, 0.0, list(grid),
                         {"reltol": rtol, "abstol": rtol * 1e-2})


# --- the N-link chain ----------------------------------------------------------------------

def chain_model(n: int):
    """World -> (Revolute about z -> link) x n; odd links BodyCylinder (steel, diameter
    0.02 m), even links BodyShape (0.5 kg, centre of mass mid-link, I_33 = m*l^2/12). The
    first joint starts at 0.3 rad, the others at 0, all at rest (fixed)."""
    def build(self):
        self.world = mb.World()
        prev = self.world.frame_b
        for i in range(1, n + 1):
            joint = mb.Revolute(n=[0, 0, 1], phi={"start": 0.3 if i == 1 else 0.0,
                                                  "fixed": True}, w={"fixed": True})
            if i % 2:
                link = mb.BodyCylinder(r=[LINK, 0, 0], diameter=0.02)
            else:
                link = mb.BodyShape(r=[LINK, 0, 0], r_CM=[LINK / 2, 0, 0], m=0.5,
                                    I_33=0.5 * LINK * LINK / 12)
            setattr(self, f"rev{i}", joint)
            setattr(self, f"link{i}", link)
            connect(prev, joint.frame_a)
            connect(joint.frame_b, link.frame_a)
            prev = link.frame_b
    return type(f"Chain{n}", (Model,), {
        "__module__": __name__, "__doc__": f"Planar pendulum chain of {n} links.",
        "experiment": Experiment(stop_time=CHAIN_STOP, interval=CHAIN_INTERVAL,
                                 tolerance=RTOL),
        "build": build})


# --- benchmarks ----------------------------------------------------------------------------

def signal_filter(names) -> str:
    """A variable_filter regex for exactly these result columns."""
    return "^(" + "|".join(re.escape(n) for n in names) + ")$"


def bench_msl(name: str, signals, n_compile=3, n_sim=5) -> dict:
    model = load_msl(name)
    t_compile, compiled = best_of(lambda: compile_model(model), n_compile)
    t0 = time.perf_counter()
    sim = Simulator(compiled)
    t_functions = time.perf_counter() - t0
    opts = options_for(compiled, tolerance=RTOL)
    p = parameter_vector(compiled)
    t_sim, result = best_of(lambda: sim.run(opts, p), n_sim)
    flt = signal_filter(signals)
    t_sig, _ = best_of(lambda: sim.run(opts, p, variable_filter=flt), n_sim)
    e = compiled.emitted
    print(f"{name:16s} compile {t_compile * 1e3:7.1f} ms  (+ functions "
          f"{t_functions * 1e3:6.1f} ms)  simulate {t_sim * 1e3:8.1f} ms  [stop "
          f"{opts.stop_time:g} s, interval {opts.interval:g} s, rtol {opts.tolerance:g}, "
          f"{len(result.time)} points; {opts.solver}, {len(e.x)} states, {len(e.z)} algebraic]")
    print(f"{'':16s} simulate {t_sig * 1e3:8.1f} ms with only the reference signals "
          f"({', '.join(signals)}) as result columns instead of all {len(result.names)}")
    print(f"{'':16s} stages: {stages(compiled)}")
    return dict(name=name, compile=t_compile, simulate=t_sim, simulate_signals=t_sig,
                opts=opts, result=result, compiled=compiled)


def bench_hand(row: dict, n=5) -> float:
    """Hand ODE of DoublePendulum on acausal's grid; returns its best time."""
    opts, result = row["opts"], row["result"]
    if opts.solver != "cvodes":
        print(f"  note: acausal integrates DoublePendulum with {opts.solver}, the hand ODE "
              f"with cvodes")
    t = np.asarray(result.time)
    grid = t[1:]
    if np.any(np.diff(t) <= 0):
        raise SystemExit("DoublePendulum result has repeated time points (events?); the "
                         "hand ODE comparison assumes a plain grid")
    dae, x0, _ = double_pendulum_ode()
    F = hand_integrator(dae, grid, opts.tolerance)
    xf = np.asarray(F(x0=x0)["xf"])
    diffs = {}
    for k, var in enumerate(("revolute1.phi", "revolute2.phi")):
        diffs[var] = float(np.max(np.abs(xf[k] - np.asarray(result[var])[1:])))
    for k, var in enumerate(("revolute1.w", "revolute2.w")):
        diffs[var] = float(np.max(np.abs(xf[2 + k] - np.asarray(result[var])[1:])))
    worst = max(diffs["revolute1.phi"], diffs["revolute2.phi"])
    print(f"{'':16s} hand ODE vs acausal over {t[-1]:g} s: max |d phi1| "
          f"{diffs['revolute1.phi']:.2e}, max |d phi2| {diffs['revolute2.phi']:.2e} rad "
          f"(max |d w1| {diffs['revolute1.w']:.2e}, |d w2| {diffs['revolute2.w']:.2e} "
          f"rad/s; limit {ANGLE_TOL:g} rad)")
    if not worst <= ANGLE_TOL:
        raise SystemExit(f"FAIL: the hand-derived DoublePendulum ODE differs from acausal's "
                         f"result by {worst:.3e} rad > {ANGLE_TOL:g}: not the same system, "
                         f"the simulation-time ratio would mean nothing")

    def run():
        hand_integrator(dae, grid, opts.tolerance)(x0=x0)
    t_hand, _ = best_of(run, n)
    ratio, ratio_sig = row["simulate"] / t_hand, row["simulate_signals"] / t_hand
    print(f"{'':16s} hand-written ODE {t_hand * 1e3:7.1f} ms (cvodes, best of {n}; the "
          f"integrator is built inside the timing, as Simulator.run builds its own)")
    print(f"{'':16s} ratio {ratio:6.2f} with all result columns, {ratio_sig:5.2f} with the 4 "
          f"joint signals (the hand ODE outputs its 4 states)  goal <= {GOAL_DP_RATIO:g}: "
          f"{'met' if ratio <= GOAL_DP_RATIO else 'NOT met'} (all columns), "
          f"{'met' if ratio_sig <= GOAL_DP_RATIO else 'NOT met'} (4 signals)")
    return t_hand


def bench_energy(compiled, n=3) -> dict:
    """DoublePendulum without its damper (damper.d = 0) over ENERGY_STOP s at rtol 1e-8 with
    each integrator: simulation time (best of n, joint signals as result) and the energy
    drift max |E - E(0)| / max T, E evaluated by the hand-derived formulas from the
    simulated joint angles and speeds (an independent formulation of the energy)."""
    _, _, energy = double_pendulum_ode(d=0.0)
    sim = Simulator(compiled)
    p = parameter_vector(compiled, {"damper.d": 0.0})
    names = ("revolute1.phi", "revolute2.phi", "revolute1.w", "revolute2.w")
    out = {}
    for solver in ("cvodes", "radau"):
        opts = options_for(compiled, stop_time=ENERGY_STOP, interval=0.01, tolerance=1e-8,
                           solver=solver)
        t_run, res = best_of(lambda: sim.run(opts, p, variable_filter=signal_filter(names)), n)
        X = np.vstack([res[v] for v in names])
        K, V = (np.asarray(e).ravel() for e in energy.map(X.shape[1])(X))
        E = K + V
        out[solver] = (t_run, float(np.max(np.abs(E - E[0])) / np.max(K)))
    (t_c, d_c), (t_r, d_r) = out["cvodes"], out["radau"]
    print(f"DoublePendulum without damper, {ENERGY_STOP:g} s at rtol 1e-8 (goal: energy "
          f"constant to {GOAL_DRIFT:g} of max T): cvodes {t_c * 1e3:.0f} ms, drift {d_c:.1e} "
          f"({'met' if d_c < GOAL_DRIFT else 'NOT met'}); radau {t_r * 1e3:.0f} ms, drift "
          f"{d_r:.1e} ({'met' if d_r < GOAL_DRIFT else 'NOT met'}); time ratio radau/cvodes "
          f"{t_r / t_c:.1f}")
    return out


def bench_chain(n: int) -> dict:
    model = chain_model(n)
    reps = 2 if n <= 20 else 1
    try:
        t_compile, compiled = best_of(lambda: compile_model(model), reps)
    except Exception as err:  # noqa: BLE001 - report and go on with the next size
        print(f"N = {n:3d}  compile FAILED: {type(err).__name__}: "
              f"{str(err).splitlines()[0] if str(err) else ''}")
        return dict(n=n, compile=None, simulate=None, error=err)
    sim = Simulator(compiled)
    opts = options_for(compiled)
    p = parameter_vector(compiled)
    error = None

    def run():
        try:
            return sim.run(opts, p), None
        except SimulationError as err:
            return err.result, err
    t_sim, (result, error) = best_of(run, reps)
    reached = float(result.time[-1]) if result is not None and len(result.time) else 0.0
    e = compiled.emitted
    print(f"N = {n:3d}  compile {t_compile:7.3f} s  ({t_compile / n * 1e3:6.1f} ms per "
          f"joint)  simulate {t_sim:7.3f} s  [{opts.solver}, {len(e.x)} states, "
          f"{len(e.z)} algebraic; reached {reached:g} s]")
    print(f"{'':9s}stages: {stages(compiled)}")
    if error is not None:
        print(f"{'':9s}simulation FAILED: {str(error).splitlines()[0]}")
    return dict(n=n, compile=t_compile, simulate=t_sim, error=error, reached=reached,
                solver=opts.solver)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default=",".join(map(str, SIZES)),
                    help="chain sizes N, comma separated (default %(default)s)")
    args = ap.parse_args(argv)
    sizes = [int(s) for s in args.sizes.split(",") if s]

    print(f"MSL MultiBody examples on their reference grids, rtol {RTOL:g}; compile best of "
          f"3, simulation best of 5 (Simulator.run only)")
    dp = bench_msl("DoublePendulum", ("revolute1.phi", "revolute1.w", "revolute2.phi",
                                      "revolute2.w"))
    t_hand = bench_hand(dp)
    drift = bench_energy(dp["compiled"])
    fb = bench_msl("Fourbar1", ("j1.phi", "j1.w"))
    print(f"{'':16s} Fourbar1 simulation goal < {GOAL_FOURBAR:g} s: "
          f"{'met' if fb['simulate'] < GOAL_FOURBAR else 'NOT met'} (all columns), "
          f"{'met' if fb['simulate_signals'] < GOAL_FOURBAR else 'NOT met'} (j1.phi, j1.w)")

    print(f"\nN-link pendulum chain, {CHAIN_STOP:g} s simulated, interval "
          f"{CHAIN_INTERVAL:g} s, rtol {RTOL:g}; best of 2 for N <= 20, single run above")
    chain = [bench_chain(n) for n in sizes]
    ok = [r for r in chain if r["compile"] is not None]
    if len(ok) >= 2:
        ns = np.array([r["n"] for r in ok], float)
        ts = np.array([r["compile"] for r in ok])
        k = float(np.polyfit(np.log(ns), np.log(ts), 1)[0])
        k_hi = math.log(ts[-1] / ts[-2]) / math.log(ns[-1] / ns[-2])
        per = ", ".join(f"N={int(a)}: {b / a * 1e3:.0f} ms" for a, b in zip(ns, ts))
        print(f"compile time per joint: {per}")
        print(f"compile ~ N^k: k = {k:.2f} fitted over all sizes, {k_hi:.2f} between N = "
              f"{int(ns[-2])} and {int(ns[-1])}  (goal: about linear, k ~ 1: "
              f"{'met' if k_hi <= 1.25 else 'NOT met'})")
    big = next((r for r in chain if r["n"] == 50), None)
    if big is not None:
        if big["compile"] is None:
            print(f"N = 50 compile goal < {GOAL_N50:g} s: NOT met (compile failed)")
        else:
            print(f"N = 50 compile {big['compile']:.2f} s, goal < {GOAL_N50:g} s: "
                  f"{'met' if big['compile'] < GOAL_N50 else 'NOT met'}")

    print("\n| model | compile [s] | simulation [s] | ratio / goal |")
    print("|---|---|---|---|")
    print(f"| DoublePendulum (3 s) | {dp['compile']:.2f} | {dp['simulate']:.3f} (4 signals: "
          f"{dp['simulate_signals']:.4f}) | {dp['simulate'] / t_hand:.1f}x (4 signals: "
          f"{dp['simulate_signals'] / t_hand:.1f}x) hand ODE {t_hand:.4f} s / <= 2x |")
    print(f"| Fourbar1 (5 s) | {fb['compile']:.2f} | {fb['simulate']:.3f} (2 signals: "
          f"{fb['simulate_signals']:.3f}) | goal < {GOAL_FOURBAR:g} s |")
    for solver, (t_run, d) in drift.items():
        print(f"| DoublePendulum, no damper ({ENERGY_STOP:g} s, rtol 1e-8, {solver}) | - | "
              f"{t_run:.3f} | energy drift {d:.1e} / < {GOAL_DRIFT:g} |")
    for r in chain:
        if r["compile"] is None:
            print(f"| chain N = {r['n']} ({CHAIN_STOP:g} s) | failed | - | - |")
            continue
        goal = f"< {GOAL_N50:g} s compile" if r["n"] == 50 else "~linear in N"
        print(f"| chain N = {r['n']} ({CHAIN_STOP:g} s) | {r['compile']:.2f} | "
              f"{r['simulate']:.2f} | {r['compile'] / r['n'] * 1e3:.0f} ms/joint; {goal} |")
    failed = [f"N={r['n']}" for r in chain if r["error"] is not None]
    if failed:
        print("failed:", ", ".join(failed))
    return 0


if __name__ == "__main__":
    sys.exit(main())
