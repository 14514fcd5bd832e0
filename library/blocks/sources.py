"""Modelica.Blocks.Sources: signal sources (Real, Boolean, Integer).

Every relation on time in a source (``time < startTime``, the end of a pulse) is a time event:
the solver stops exactly at the instant and the output jumps there. Outputs are
right-continuous: at ``time == startTime`` a Step already has its new value.
Periodic sources (Pulse, SawTooth, Trapezoid) count periods with a discrete ``count`` and
remember the start of the current period in ``T_start``, as MSL does.
"""
from __future__ import annotations

import math

import casadi as ca
import numpy as np

from acausal import (Integer, IntegerParameter, Parameter, ParameterError, Variable, if_else,
                     initial, logical_and, logical_or, noEvent, pre, time, time_lookup, when)
from .interfaces import (Block, BooleanOutput, BooleanSignalSource, IntegerSignalSource,
                         IntegerSO, MO, RealOutput, SignalSource, SO)

SMALL = 1e-60            # Modelica.Constants.small
EPS = float(np.finfo(float).eps)   # Modelica.Constants.eps


def _pos(x):
    """Zero-safe denominator for branches that are only selected when x > 0."""
    return if_else(noEvent(x > 0), x, 1.0)


class RealExpression(Block):
    """Output a Real expression of time: ``RealExpression(y=2*ca.sin(time))``; y = 0 if no
    expression is given."""

    y = RealOutput(description="Value of Real output")

    def equations(self):
        bound = any(ca.is_equal(s, self.y) for s, _ in self._bindings)
        return [] if bound else [self.y == 0]


class ContinuousClock(SignalSource):
    """Current time as a signal: y = offset + (0 if time < startTime else time - startTime)
    [s]."""

    def equations(self):
        return [self.y == self.offset + if_else(time < self.startTime, 0,
                                                time - self.startTime)]


class Constant(SO):
    """Constant signal: y = k."""

    k = Parameter(1.0, description="Constant output value")

    def equations(self):
        return [self.y == self.k]


class Step(SignalSource):
    """Step: y = offset for time < startTime, offset + height from startTime on (time
    event)."""

    height = Parameter(1.0, description="Height of step")

    def equations(self):
        return [self.y == self.offset + if_else(time < self.startTime, 0, self.height)]


class Ramp(SignalSource):
    """Ramp from offset to offset + height between startTime and startTime + duration [s]:

    y = offset                                         time < startTime
    y = offset + (time - startTime)*height/duration    time < startTime + duration
    y = offset + height                                otherwise
    duration = 0 gives a step (time events at both corners).
    """

    height = Parameter(1.0, description="Height of ramps")
    duration = Parameter(2.0, unit="s", min=0.0,
                         description="Duration of ramp (= 0.0 gives a Step)")

    def equations(self):
        t0, T = self.startTime, self.duration
        ramp = (time - t0) * self.height / _pos(T)
        return [self.y == self.offset + if_else(
            time < t0, 0, if_else(time < t0 + T, ramp, self.height))]


class Sine(SignalSource):
    """Sine: y = offset + (0 if time < startTime else
    amplitude*sin(2*pi*f*(time - startTime) + phase)), f [Hz], phase [rad]."""

    amplitude = Parameter(1.0, description="Amplitude of sine wave")
    f = Parameter(1.0, unit="Hz", description="Frequency of sine wave")
    phase = Parameter(0.0, unit="rad", description="Phase of sine wave")

    def equations(self):
        arg = 2 * math.pi * self.f * (time - self.startTime) + self.phase
        return [self.y == self.offset + if_else(time < self.startTime, 0,
                                                self.amplitude * ca.sin(arg))]


class Cosine(SignalSource):
    """Cosine: y = offset + (0 if time < startTime else
    amplitude*cos(2*pi*f*(time - startTime) + phase)), f [Hz], phase [rad]."""

    amplitude = Parameter(1.0, description="Amplitude of cosine wave")
    f = Parameter(1.0, unit="Hz", description="Frequency of cosine wave")
    phase = Parameter(0.0, unit="rad", description="Phase of cosine wave")

    def equations(self):
        arg = 2 * math.pi * self.f * (time - self.startTime) + self.phase
        return [self.y == self.offset + if_else(time < self.startTime, 0,
                                                self.amplitude * ca.cos(arg))]


class ExpSine(SignalSource):
    """Exponentially damped sine: y = offset + (0 if time < startTime else
    amplitude*exp(-(time - startTime)*damping)*sin(2*pi*f*(time - startTime) + phase)),
    f [Hz], phase [rad], damping [1/s]."""

    amplitude = Parameter(1.0, description="Amplitude of sine wave")
    f = Parameter(2.0, unit="Hz", description="Frequency of sine wave")
    phase = Parameter(0.0, unit="rad", description="Phase of sine wave")
    damping = Parameter(1.0, unit="s-1", description="Damping coefficient of sine wave")

    def equations(self):
        dt = time - self.startTime
        val = self.amplitude * ca.exp(-dt * self.damping) * ca.sin(
            2 * math.pi * self.f * dt + self.phase)
        return [self.y == self.offset + if_else(time < self.startTime, 0, val)]


class Exponentials(SignalSource):
    """Rising then falling exponential (time constants riseTimeConst, fallTimeConst [s]):

    y = offset + outMax*(1 - exp(-(time - startTime)/riseTimeConst))  during riseTime,
    then y_riseTime*exp(-(time - startTime - riseTime)/fallTimeConst), with
    y_riseTime = outMax*(1 - exp(-riseTime/riseTimeConst)); offset before startTime.
    fallTimeConst defaults to riseTimeConst.
    """

    outMax = Parameter(1.0, description="Height of output for infinite riseTime")
    riseTime = Parameter(0.5, unit="s", min=0.0, description="Rise time")
    riseTimeConst = Parameter(0.1, unit="s", min=SMALL, description="Rise time constant")

    def build(self):
        self.fallTimeConst = Parameter(self.riseTimeConst, unit="s", min=SMALL,
                                       description="Fall time constant")
        self.y_riseTime = Variable(description="Output at the end of the rise time")

    def equations(self):
        t0 = self.startTime
        rise = self.outMax * (1 - ca.exp(-(time - t0) / self.riseTimeConst))
        fall = self.y_riseTime * ca.exp(-(time - t0 - self.riseTime) / self.fallTimeConst)
        return [self.y_riseTime == self.outMax * (1 - ca.exp(-self.riseTime /
                                                             self.riseTimeConst)),
                self.y == self.offset + if_else(time < t0, 0, if_else(
                    time < t0 + self.riseTime, rise, fall))]


class _Periodic(SignalSource):
    """Common part of Pulse, SawTooth and Trapezoid: the period counter.

    count (Integer) is the number of the current period and T_start [s] its start time:
    initially count = integer((time - startTime)/period), T_start = startTime + count*period;
    at the time event time = startTime + (pre(count) + 1)*period (the instant when
    integer((time - startTime)/period) exceeds pre(count)) count = pre(count) + 1 and
    T_start = time.
    """

    period = Parameter(1.0, unit="s", min=SMALL, description="Time for one period")
    nperiod = IntegerParameter(-1, description="Number of periods (< 0 means infinite "
                                               "number of periods)")
    T_start = Variable(variability="discrete", unit="s",
                       description="Start time of current period")
    count = Integer(0, description="Period count")

    def _counter(self):
        k0 = ca.floor((time - self.startTime) / self.period)
        next_period = time >= self.startTime + (pre(self.count) + 1) * self.period
        return when(logical_or(initial(), next_period),
                    self.count == if_else(initial(), k0, pre(self.count) + 1),
                    self.T_start == if_else(initial(), self.startTime + k0 * self.period,
                                            time))

    def _off(self):
        """True while the signal is off: before startTime or after nperiod periods."""
        if self.nperiod == 0:
            return ca.SX(1)
        off = time < self.startTime
        if self.nperiod > 0:
            # count changes only at events: the relation needs no crossing function
            off = logical_or(off, noEvent(self.count >= self.nperiod))
        return off


class Pulse(_Periodic):
    """Periodic rectangular pulse: amplitude during the first width % of each period,
    0 otherwise; y = offset + ... (offset alone before startTime and after nperiod periods).
    """

    amplitude = Parameter(1.0, description="Amplitude of pulse")
    width = Parameter(50.0, min=SMALL, max=100.0, description="Width of pulse in % of period")

    def equations(self):
        T_width = self.period * self.width / 100
        on = if_else(time < self.T_start + T_width, self.amplitude, 0)
        return [self._counter(),
                self.y == self.offset + if_else(self._off(), 0, on)]


class SawTooth(_Periodic):
    """Saw tooth: y = offset + amplitude*(time - T_start)/period within each period."""

    amplitude = Parameter(1.0, description="Amplitude of saw tooth")

    def equations(self):
        return [self._counter(),
                self.y == self.offset + if_else(self._off(), 0, self.amplitude *
                                                (time - self.T_start) / self.period)]


class Trapezoid(_Periodic):
    """Periodic trapezoid: rises from 0 to amplitude in `rising`, stays for `width`, falls in
    `falling`, then 0 until the period ends (durations in s; offset added)."""

    amplitude = Parameter(1.0, description="Amplitude of trapezoid")
    rising = Parameter(0.0, unit="s", min=0.0, description="Rising duration of trapezoid")
    width = Parameter(0.5, unit="s", min=0.0, description="Width duration of trapezoid")
    falling = Parameter(0.0, unit="s", min=0.0, description="Falling duration of trapezoid")

    def equations(self):
        Tr = self.rising
        Tw = Tr + self.width
        Tf = Tw + self.falling
        Ts = self.T_start
        shape = if_else(time < Ts + Tr, self.amplitude * (time - Ts) / _pos(self.rising),
                        if_else(time < Ts + Tw, self.amplitude,
                                if_else(time < Ts + Tf, self.amplitude * (Ts + Tf - time) /
                                        _pos(self.falling), 0)))
        return [self._counter(),
                self.y == self.offset + if_else(self._off(), 0, shape)]


class TimeTable(SignalSource):
    """Linear interpolation in a table [time, value] (MSL Blocks.Sources.TimeTable).

    y = offset for time < startTime, else offset + the piecewise linear function through the
    rows of ``table`` at (time - shiftTime)/timeScale, extrapolated with the first or last
    interval outside the table. Two rows with the same time give a jump (the value of the
    later row holds from that instant). Every table time (but the last) is a time event.
    ``table`` is structural (an n x 2 array; the first time must be 0); shiftTime [s]
    defaults to startTime, timeScale [s] scales the first column.
    """

    table = Parameter(np.zeros((0, 2)), structural=True,
                      description="Table matrix (time = first column; e.g. [[0, 0], [1, 1]])")
    timeScale = Parameter(1.0, unit="s", min=EPS, description="Time scale of first table "
                                                               "column")

    def build(self):
        tab = np.asarray(self.table, dtype=float)
        if tab.ndim != 2 or tab.shape[1] != 2:
            raise ParameterError(self, "table", f"must have 2 columns (time, value), has "
                                                f"shape {tab.shape}")
        if tab.shape[0] == 0:
            raise ParameterError(self, "table", "no table values defined")
        if tab.shape[0] > 1 and tab[0, 0] != 0.0:
            raise ParameterError(self, "table", f"the first point in time has to be 0, "
                                                f"but is table[1,1] = {tab[0, 0]:g}")
        if np.any(np.diff(tab[:, 0]) < 0):
            raise ParameterError(self, "table", "the times (first column) must not decrease")
        object.__setattr__(self, "_tab", tab)
        self.shiftTime = Parameter(self.startTime, unit="s",
                                   description="Shift time of first table column")

    def _interpolation(self):
        tab = self._tab
        n = tab.shape[0]
        if n == 1:
            return ca.SX(tab[0, 1])
        tau = (time - self.shiftTime) / self.timeScale
        T = tab[:, 0]

        def segment(k):            # interval between rows k and k+1 (0-based)
            dt = T[k + 1] - T[k]
            if dt <= 100 * EPS * abs(T[k + 1]):
                return ca.SX(tab[k + 1, 1])
            a = (tab[k + 1, 1] - tab[k, 1]) / dt
            return tab[k, 1] + a * (tau - T[k])

        expr = segment(n - 2)
        for k in range(n - 3, -1, -1):
            expr = if_else(time < self.shiftTime + T[k + 1] * self.timeScale, segment(k), expr)
        return expr

    def equations(self):
        return [self.y == self.offset + if_else(time < self.startTime, 0,
                                                self._interpolation())]


def _broadcast(comp, names):
    """MSL's p_x[nout] = (if size(x,1) == 1 then ones(nout)*x[1] else x) for vector params."""
    vals = [getattr(comp, n) for n in names]
    sizes = [v.numel() for v in vals]
    nout = max(sizes)
    out = []
    for n, v, s in zip(names, vals, sizes):
        if s == 1:
            out.append(ca.repmat(v, nout, 1))
        elif s == nout:
            out.append(v)
        else:
            raise ParameterError(comp, n, f"has {s} elements; it must have 1 or {nout} "
                                          f"(the size of the other vector parameters)")
    return nout, out


def _ptp_times(deltaq, qd_max, qdd_max):
    """Path-parameter limits and switching times of a point-to-point motion (s in [0, 1]).

    Returns (sd_max, sdd_max, Ta1, Ta2, Tv, Te, noWphase) as expressions of the parameters.
    """
    sd_max = 1 / ca.mmax(ca.fabs(deltaq / qd_max))
    sdd_max = 1 / ca.mmax(ca.fabs(deltaq / qdd_max))
    Ta1 = ca.sqrt(1 / sdd_max)
    Ta2 = sd_max / sdd_max
    noWphase = noEvent(Ta2 >= Ta1)
    Tv = if_else(noWphase, Ta1, 1 / sd_max)
    Te = if_else(noWphase, Ta1 + Ta1, Tv + Ta2)
    return sd_max, sdd_max, Ta1, Ta2, Tv, Te, noWphase


def _ptp_phases(Ta1, Ta2, Tv, noWphase):
    """End of the acceleration phase T1 and start of the deceleration phase T2 (after the
    start time). Without a constant-speed phase T1 = T2 = Ta1, so one chain of four time
    relations (start, T1, T2, Te) describes both cases and only real switching instants
    become time events."""
    return if_else(noWphase, Ta1, Ta2), if_else(noWphase, Ta1, Tv)


class KinematicPTP(MO):
    """Time-optimal point-to-point motion: outputs the accelerations y[nout] = deltaq*sdd of
    a move over deltaq within the velocity limits qd_max and acceleration limits qdd_max
    (all vectors; a 1-element vector applies to every axis).

    With the path s (0..1): sd_max = 1/max|deltaq/qd_max|, sdd_max = 1/max|deltaq/qdd_max|,
    Ta1 = sqrt(1/sdd_max), Ta2 = sd_max/sdd_max. If Ta2 >= Ta1 the speed limit is never
    reached: sdd = sdd_max until Ta1, -sdd_max until 2*Ta1. Otherwise sdd = sdd_max until
    Ta2, 0 until Tv = 1/sd_max, -sdd_max until Te = Tv + Ta2 (times after startTime [s]).
    Integrate y twice for the velocities and positions.
    """

    deltaq = Parameter([1.0], description="Distance to move")
    qd_max = Parameter([1.0], min=SMALL, description="Maximum velocities der(q)")
    qdd_max = Parameter([1.0], min=SMALL, description="Maximum accelerations der(qd)")
    startTime = Parameter(0.0, unit="s", description="Time instant at which movement starts")

    def build(self):
        nout, (dq, qd, qdd) = _broadcast(self, ("deltaq", "qd_max", "qdd_max"))
        object.__setattr__(self, "_p", (dq, qd, qdd))
        object.__setattr__(self, "nout", nout)
        self._structural["nout"] = nout
        super().build()

    def equations(self):
        dq, qd, qdd = self._p
        sd_max, sdd_max, Ta1, Ta2, Tv, Te, noW = _ptp_times(dq, qd, qdd)
        T1, T2 = _ptp_phases(Ta1, Ta2, Tv, noW)
        t0 = self.startTime
        sdd = if_else(time < t0, 0, if_else(time < t0 + T1, sdd_max, if_else(
            time < t0 + T2, 0, if_else(time < t0 + Te, -sdd_max, 0))))
        return [self.y == dq * sdd]


class KinematicPTP2(Block):
    """Time-optimal point-to-point motion from q_begin to q_end with outputs q, qd = der(q),
    qdd = der(qd) and moving (true until the end position is reached); limits qd_max,
    qdd_max as in KinematicPTP. endTime [s] is the instant the movement stops.

    The path s(t) in [0, 1] is piecewise quadratic: acceleration phase s = sdd_max/2*t^2,
    optional constant-speed phase s = s1 + sd_max*(t - Ta2), deceleration phase; q =
    q_begin + deltaq*s, qd = deltaq*sd, qdd = deltaq*sdd. If every distance is (nearly) zero
    the outputs stay at q_begin.
    """

    q_begin = Parameter([0.0], description="Start position")
    q_end = Parameter([1.0], description="End position")
    qd_max = Parameter([1.0], min=SMALL, description="Maximum velocities der(q)")
    qdd_max = Parameter([1.0], min=SMALL, description="Maximum accelerations der(qd)")
    startTime = Parameter(0.0, unit="s", description="Time instant at which movement starts")
    endTime = Variable(unit="s", causality="output",
                       description="Time instant at which movement stops")

    def build(self):
        nout, (qb, qe, qd, qdd) = _broadcast(self, ("q_begin", "q_end", "qd_max", "qdd_max"))
        object.__setattr__(self, "nout", nout)
        self._structural["nout"] = nout
        object.__setattr__(self, "_p", (qb, qe, qd, qdd))
        self.q = RealOutput(shape=nout, description="Reference position of path planning")
        self.qd = RealOutput(shape=nout, description="Reference speed of path planning")
        self.qdd = RealOutput(shape=nout, description="Reference acceleration of path "
                                                      "planning")
        self.moving = BooleanOutput(shape=nout, description="true if end position not yet "
                                                            "reached")

    def equations(self):
        qb, qe, qd_max, qdd_max = self._p
        eps = 10 * EPS
        dq = qe - qb
        sd_inv = ca.mmax(ca.fabs(dq / qd_max))
        sdd_inv = ca.mmax(ca.fabs(dq / qdd_max))
        still = noEvent(logical_or(sd_inv <= eps, sdd_inv <= eps))
        # a motion of (almost) zero length: every quantity is 0, as in MSL
        dq_safe = if_else(still, ca.DM.ones(dq.shape), dq)
        sd_max, sdd_max, Ta1, Ta2, Tv, Te, noW = _ptp_times(dq_safe, qd_max, qdd_max)
        T1, T2 = _ptp_phases(Ta1, Ta2, Tv, noW)
        t0 = self.startTime
        Tes = Te + t0
        sd_max2 = sdd_max * Ta1
        s1 = sdd_max * if_else(noW, Ta1 * Ta1, Ta2 * Ta2) / 2
        s2 = s1 + if_else(noW, sd_max2 * (Te - Ta1) - (sdd_max / 2) * (Te - Ta1) ** 2,
                          sd_max * (Tv - Ta2))
        s3 = s2 + sd_max * (Te - Tv) - (sdd_max / 2) * (Te - Tv) * (Te - Tv)
        # position and speed at the start of the deceleration, and the end position
        s_T2 = if_else(noW, s1, s2)
        v_T2 = if_else(noW, sd_max2, sd_max)
        s_end = if_else(noW, s2, s3)
        ta, tc, td = time - t0, time - (t0 + T1), time - (t0 + T2)
        accel = (sdd_max / 2 * ta * ta, sdd_max * ta, sdd_max)
        cruise = (s1 + sd_max * tc, sd_max, 0)
        decel = (s_T2 + v_T2 * td - (sdd_max / 2) * td * td, v_T2 - sdd_max * td, -sdd_max)

        def pick(c, a, b):
            return tuple(if_else(c, x, y) for x, y in zip(a, b))

        profile = pick(time < t0 + T1, accel, pick(time < t0 + T2, cruise, pick(
            time < Tes, decel, (s_end, 0, 0))))
        s, sd, sdd = pick(logical_or(still, time < t0), (0, 0, 0), profile)
        end = if_else(still, 0, Tes)
        motion_ref = time < self.endTime
        moving = [if_else(noEvent(ca.fabs(qb[i] - qe[i]) > eps), motion_ref, 0)
                  for i in range(self.nout)]
        return [self.qdd == dq * sdd, self.qd == dq * sd, self.q == qb + dq * s,
                self.endTime == end, self.moving == ca.vertcat(*moving)]


# --- Boolean and Integer sources -------------------------------------------------------------
class BooleanConstant(BooleanSignalSource):
    """Constant Boolean signal: y = k."""

    k = Parameter(True, description="Constant output value")

    def equations(self):
        return [self.y == (1 if self.k else 0)]


class BooleanStep(BooleanSignalSource):
    """Boolean step: y = startValue for time < startTime, not startValue afterwards."""

    startTime = Parameter(0.0, unit="s", description="Time instant of step start")
    startValue = Parameter(False, description="Output before startTime")

    def equations(self):
        if self.startValue:
            return [self.y == (time < self.startTime)]
        return [self.y == (time >= self.startTime)]


class BooleanPulse(BooleanSignalSource):
    """Periodic Boolean pulse: true during the first width % of each period after
    startTime [s]."""

    width = Parameter(50.0, min=SMALL, max=100.0, description="Width of pulse in % of period")
    period = Parameter(1.0, unit="s", min=SMALL, description="Time for one period")
    startTime = Parameter(0.0, unit="s", description="Time instant of first pulse")
    pulseStart = Variable(variability="discrete", unit="s",
                          description="Start time of the current pulse")
    count = Integer(0, description="Period count")

    def equations(self):
        # pulseStart = startTime initially; at every sample instant startTime + k*period
        # (k = count = 0, 1, ...) pulseStart = time
        Twidth = self.period * self.width / 100
        started = time >= self.startTime
        k0 = if_else(started, ca.floor((time - self.startTime) / self.period) + 1, 0)
        nxt = time >= self.startTime + pre(self.count) * self.period
        return [when(logical_or(initial(), nxt),
                     self.count == if_else(initial(), k0, pre(self.count) + 1),
                     self.pulseStart == if_else(initial(), self.startTime + ca.fmax(k0 - 1, 0)
                                                * self.period, time)),
                self.y == logical_and(time >= self.pulseStart,
                                      time < self.pulseStart + Twidth)]


class IntegerConstant(IntegerSO):
    """Constant Integer signal: y = k."""

    k = IntegerParameter(1, description="Constant output value")

    def equations(self):
        return [self.y == self.k]


class IntegerStep(IntegerSignalSource):
    """Integer step: y = offset for time < startTime, offset + height afterwards."""

    height = IntegerParameter(1, description="Height of step")

    def equations(self):
        return [self.y == self.offset + if_else(time < self.startTime, 0, self.height)]


__all__ = ["RealExpression", "ContinuousClock", "Constant", "Step", "Ramp", "Sine", "Cosine",
           "ExpSine", "Exponentials", "Pulse", "SawTooth", "Trapezoid", "TimeTable",
           "KinematicPTP", "KinematicPTP2", "BooleanConstant", "BooleanStep", "BooleanPulse",
           "IntegerConstant", "IntegerStep"]


class CombiTimeTable(Block):
    """Table look-up with respect to time (MSL Blocks.Sources.CombiTimeTable).

    y[i] = f_i((time - shiftTime)/timeScale) + offset[i], where f_i interpolates column
    ``columns[i]`` of the table against its first column with ``smoothness``
    (LinearSegments, ContinuousDerivative (Akima), ConstantSegments,
    MonotoneContinuousDerivative1/2, ModifiedContinuousDerivative) and ``extrapolation``
    outside it (HoldLastPoint, LastTwoPoints, Periodic, NoExtrapolation: an error).
    Rows with equal times are a jump. Outputs t_min, t_max (first/last table time) and
    t_minScaled, t_maxScaled (the same in simulation time). The table comes from ``table``
    or, with ``tableOnFile=True``, from ``fileName`` (Modelica text format "#1" with
    ``double tableName(rows, cols)``, CSV, or a MAT v4 file) and ``tableName``.
    timeEvents (MSL 4.0.0 Types.TimeEvents): Always (default) makes every breakpoint a
    time event: the active polynomial piece is a discrete-time value (see
    acausal.lang.lookup), so y and its derivatives are exact on each piece;
    AtDiscontinuities stops only where the signal jumps and NoTimeEvents never: between
    those instants the integrator evaluates the pieces as a function of time and steps over
    the breakpoints under its error control (far fewer restarts for long tables sampled
    densely, such as measured trajectories).
    Difference from MSL: timeScale, offset, startTime and shiftTime are structural (fixed
    when the model is compiled).
    """

    tableOnFile = Parameter(False, description="true if table is defined on file")
    table = Parameter(None, structural=True, description="Table matrix (time = first column)")
    tableName = Parameter("NoName", description="Table name on file")
    fileName = Parameter("NoName", description="File where the table is stored")
    columns = Parameter(None, structural=True,
                        description="Columns of table to be interpolated (1-based)")
    smoothness = Parameter("LinearSegments", structural=True,
                           description="Smoothness of table interpolation")
    extrapolation = Parameter("LastTwoPoints", structural=True,
                              description="Extrapolation of data outside the definition range")
    timeScale = Parameter(1.0, structural=True, description="Time scale of first table column [s]")
    offset = Parameter(0.0, structural=True, description="Offsets of output signals")
    startTime = Parameter(0.0, structural=True, description="Output = offset for time < startTime [s]")
    shiftTime = Parameter(None, structural=True, description="Shift time of first table column "
                                                             "(default startTime) [s]")
    timeEvents = Parameter("Always", choices=("Always", "AtDiscontinuities", "NoTimeEvents"),
                           description="Time event handling of table interpolation")

    def build(self):
        from .tables.interpolation import TimeTable as Interpolation
        from .tables.table_data import TableFileError, load_table
        try:
            data = load_table(table=None if self.tableOnFile else self.table,
                              fileName=self.fileName if self.tableOnFile else None,
                              tableName=self.tableName if self.tableOnFile else None,
                              tableOnFile=self.tableOnFile)
            interp = Interpolation(data, columns=self.columns, smoothness=self.smoothness,
                                   extrapolation=self.extrapolation, timeScale=self.timeScale,
                                   offset=self.offset, startTime=self.startTime,
                                   shiftTime=self.shiftTime, timeEvents=self.timeEvents)
        except (TableFileError, ValueError) as err:
            raise ParameterError(self, "fileName" if self.tableOnFile else "table",
                                 str(err)) from None
        object.__setattr__(self, "_interp", interp)
        self.nout = Parameter(interp.ncols, structural=True, description="Number of outputs")
        self.y = RealOutput(shape=interp.ncols, description="Connector of Real output signals")
        self.t_min = RealOutput(description="Minimum abscissa value defined in table")
        self.t_max = RealOutput(description="Maximum abscissa value defined in table")
        self.t_minScaled = RealOutput(description="Scaled minimum abscissa value")
        self.t_maxScaled = RealOutput(description="Scaled maximum abscissa value")

    def equations(self):
        it = self._interp
        return [self.y == time_lookup(it, it.ncols),
                self.t_min == it.t_min, self.t_max == it.t_max,
                self.t_minScaled == it.t_minScaled, self.t_maxScaled == it.t_maxScaled]
