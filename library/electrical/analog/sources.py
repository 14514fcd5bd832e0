"""Modelica.Electrical.Analog.Sources: ideal voltage and current sources.

A voltage source fixes ``v = p.v - n.v`` [V] whatever current flows; a current source fixes
the current ``i`` [A] flowing from p through the source to n, whatever the voltage. The
waveform sources use the Modelica.Blocks signal source as their sub-block ``signalSource``
(``offset`` and ``startTime`` [s] passed through), as MSL does: ``sineVoltage.signalSource.y``
is the waveform. Waveform parameters keep MSL's names (V or I for the amplitude or height).
"""
from __future__ import annotations

from acausal import Component, IntegerParameter, Parameter, RealInput, Variable
from acausal.library.blocks import sources as blk

from .interfaces import (SMALL, CurrentSource, NegativePin, OnePort, PositivePin,
                         VoltageSource)


# --- signal-driven and constant sources ------------------------------------------------------
class SignalVoltage(Component):
    """Voltage source with the voltage as input signal: v = p.v - n.v [V] (RealInput);
    0 = p.i + n.i;  i = p.i [A]."""
    p = PositivePin()
    n = NegativePin()
    v = RealInput(unit="V", description="Voltage between pin p and n (= p.v - n.v) as input "
                                        "signal")
    i = Variable(unit="A", description="Current flowing from pin p to pin n")

    def equations(self):
        return [self.v == self.p.v - self.n.v, 0 == self.p.i + self.n.i, self.i == self.p.i]


class SignalCurrent(Component):
    """Current source with the current as input signal: i = p.i [A] (RealInput);
    0 = p.i + n.i;  v = p.v - n.v [V]."""
    p = PositivePin()
    n = NegativePin()
    i = RealInput(unit="A", description="Current flowing from pin p to pin n as input signal")
    v = Variable(unit="V", description="Voltage drop between the two pins (= p.v - n.v)")

    def equations(self):
        return [self.v == self.p.v - self.n.v, 0 == self.p.i + self.n.i, self.i == self.p.i]


class ConstantVoltage(OnePort):
    """Constant voltage source: v = V [V]."""
    V = Parameter(1.0, unit="V", description="Value of constant voltage")

    def equations(self):
        return super().equations() + [self.v == self.V]


class ConstantCurrent(OnePort):
    """Constant current source: i = I [A]."""
    I = Parameter(1.0, unit="A", description="Value of constant current")  # noqa: E741

    def equations(self):
        return super().equations() + [self.i == self.I]


# --- voltage waveforms ---------------------------------------------------------------------
class StepVoltage(VoltageSource):
    """Step voltage: v = offset + (0 if time < startTime else V) [V] (a time event)."""
    V = Parameter(1.0, unit="V", description="Height of step")

    def signal_source(self):
        return blk.Step(height=self.V, offset=self.offset, startTime=self.startTime)


class RampVoltage(VoltageSource):
    """Ramp voltage: v = offset, rising linearly by V over `duration` [s] > 0 from startTime,
    then offset + V [V]."""
    V = Parameter(1.0, unit="V", description="Height of ramp")
    duration = Parameter(2.0, unit="s", min=SMALL, description="Duration of ramp")

    def signal_source(self):
        return blk.Ramp(height=self.V, duration=self.duration, offset=self.offset,
                        startTime=self.startTime)


class SineVoltage(VoltageSource):
    """Sine voltage: v = offset + (0 if time < startTime else
    V*sin(2*pi*f*(time - startTime) + phase)) [V], f [Hz], phase [rad]."""
    V = Parameter(1.0, unit="V", description="Amplitude of sine wave")
    phase = Parameter(0.0, unit="rad", description="Phase of sine wave")
    f = Parameter(1.0, unit="Hz", description="Frequency of sine wave")

    def signal_source(self):
        return blk.Sine(amplitude=self.V, f=self.f, phase=self.phase, offset=self.offset,
                        startTime=self.startTime)


class CosineVoltage(VoltageSource):
    """Cosine voltage: v = offset + (0 if time < startTime else
    V*cos(2*pi*f*(time - startTime) + phase)) [V], f [Hz], phase [rad]."""
    V = Parameter(1.0, unit="V", description="Amplitude of cosine wave")
    phase = Parameter(0.0, unit="rad", description="Phase of cosine wave")
    f = Parameter(1.0, unit="Hz", description="Frequency of cosine wave")

    def signal_source(self):
        return blk.Cosine(amplitude=self.V, f=self.f, phase=self.phase, offset=self.offset,
                          startTime=self.startTime)


class ExpSineVoltage(VoltageSource):
    """Exponentially damped sine voltage: v = offset + (0 if time < startTime else
    V*exp(-(time - startTime)*damping)*sin(2*pi*f*(time - startTime) + phase)) [V]."""
    V = Parameter(1.0, unit="V", description="Amplitude of sine wave")
    f = Parameter(2.0, unit="Hz", description="Frequency of sine wave")
    phase = Parameter(0.0, unit="rad", description="Phase of sine wave")
    damping = Parameter(1.0, unit="s-1", description="Damping coefficient of sine wave")

    def signal_source(self):
        return blk.ExpSine(amplitude=self.V, f=self.f, phase=self.phase, damping=self.damping,
                           offset=self.offset, startTime=self.startTime)


class PulseVoltage(VoltageSource):
    """Periodic rectangular voltage: offset + V during the first `width` % of each
    `period` [s] from startTime, offset otherwise (time events)."""
    V = Parameter(1.0, unit="V", description="Amplitude of pulse")
    width = Parameter(50.0, min=SMALL, max=100.0, description="Width of pulse in % of period")
    period = Parameter(1.0, unit="s", min=SMALL, description="Time for one period")
    nperiod = IntegerParameter(-1, description="Number of periods (< 0 means infinite number "
                                               "of periods)")

    def signal_source(self):
        return blk.Pulse(amplitude=self.V, width=self.width, period=self.period,
                         nperiod=self.nperiod, offset=self.offset, startTime=self.startTime)


class SawToothVoltage(VoltageSource):
    """Saw tooth voltage: offset + V*(time - T_start)/period within each period [s]."""
    V = Parameter(1.0, unit="V", description="Amplitude of saw tooth")
    period = Parameter(1.0, unit="s", min=SMALL, description="Time for one period")
    nperiod = IntegerParameter(-1, description="Number of periods (< 0 means infinite number "
                                               "of periods)")

    def signal_source(self):
        return blk.SawTooth(amplitude=self.V, period=self.period, nperiod=self.nperiod,
                            offset=self.offset, startTime=self.startTime)


class TrapezoidVoltage(VoltageSource):
    """Periodic trapezoidal voltage: rises to V in `rising`, stays for `width`, falls in
    `falling`, 0 for the rest of the `period` (durations in s; offset added)."""
    V = Parameter(1.0, unit="V", description="Amplitude of trapezoid")
    rising = Parameter(0.0, unit="s", min=0.0, description="Rising duration of trapezoid")
    width = Parameter(0.5, unit="s", min=0.0, description="Width duration of trapezoid")
    falling = Parameter(0.0, unit="s", min=0.0, description="Falling duration of trapezoid")
    period = Parameter(1.0, unit="s", min=SMALL, description="Time for one period")
    nperiod = IntegerParameter(-1, description="Number of periods (< 0 means infinite number "
                                               "of periods)")

    def signal_source(self):
        return blk.Trapezoid(amplitude=self.V, rising=self.rising, width=self.width,
                             falling=self.falling, period=self.period, nperiod=self.nperiod,
                             offset=self.offset, startTime=self.startTime)


class ExponentialsVoltage(VoltageSource):
    """Rising and falling exponential voltage: vMax*(1 - exp(-(time - startTime)/
    riseTimeConst)) during riseTime [s], then an exponential decay with fallTimeConst [s]
    (offset added)."""
    vMax = Parameter(1.0, description="Upper bound for rising edge")
    riseTime = Parameter(0.5, unit="s", min=0.0, description="Rise time")
    riseTimeConst = Parameter(0.1, unit="s", min=SMALL, description="Rise time constant")

    def build(self):
        self.fallTimeConst = Parameter(self.riseTimeConst, unit="s", min=SMALL,
                                       description="Fall time constant")
        super().build()

    def signal_source(self):
        return blk.Exponentials(outMax=self.vMax, riseTime=self.riseTime,
                                riseTimeConst=self.riseTimeConst,
                                fallTimeConst=self.fallTimeConst, offset=self.offset,
                                startTime=self.startTime)


# --- current waveforms ---------------------------------------------------------------------
class StepCurrent(CurrentSource):
    """Step current: i = offset + (0 if time < startTime else I) [A] (a time event)."""
    I = Parameter(1.0, unit="A", description="Height of step")  # noqa: E741

    def signal_source(self):
        return blk.Step(height=self.I, offset=self.offset, startTime=self.startTime)


class RampCurrent(CurrentSource):
    """Ramp current: i = offset, rising linearly by I over `duration` [s] > 0 from
    startTime, then offset + I [A]."""
    I = Parameter(1.0, unit="A", description="Height of ramp")  # noqa: E741
    duration = Parameter(2.0, unit="s", min=SMALL, description="Duration of ramp")

    def signal_source(self):
        return blk.Ramp(height=self.I, duration=self.duration, offset=self.offset,
                        startTime=self.startTime)


class SineCurrent(CurrentSource):
    """Sine current: i = offset + (0 if time < startTime else
    I*sin(2*pi*f*(time - startTime) + phase)) [A], f [Hz], phase [rad]."""
    I = Parameter(1.0, unit="A", description="Amplitude of sine wave")  # noqa: E741
    phase = Parameter(0.0, unit="rad", description="Phase of sine wave")
    f = Parameter(1.0, unit="Hz", description="Frequency of sine wave")

    def signal_source(self):
        return blk.Sine(amplitude=self.I, f=self.f, phase=self.phase, offset=self.offset,
                        startTime=self.startTime)


class CosineCurrent(CurrentSource):
    """Cosine current: i = offset + (0 if time < startTime else
    I*cos(2*pi*f*(time - startTime) + phase)) [A], f [Hz], phase [rad]."""
    I = Parameter(1.0, unit="A", description="Amplitude of cosine wave")  # noqa: E741
    phase = Parameter(0.0, unit="rad", description="Phase of cosine wave")
    f = Parameter(1.0, unit="Hz", description="Frequency of cosine wave")

    def signal_source(self):
        return blk.Cosine(amplitude=self.I, f=self.f, phase=self.phase, offset=self.offset,
                          startTime=self.startTime)


class ExpSineCurrent(CurrentSource):
    """Exponentially damped sine current: i = offset + (0 if time < startTime else
    I*exp(-(time - startTime)*damping)*sin(2*pi*f*(time - startTime) + phase)) [A]."""
    I = Parameter(1.0, unit="A", description="Amplitude of sine wave")  # noqa: E741
    f = Parameter(2.0, unit="Hz", description="Frequency of sine wave")
    phase = Parameter(0.0, unit="rad", description="Phase of sine wave")
    damping = Parameter(1.0, unit="s-1", description="Damping coefficient of sine wave")

    def signal_source(self):
        return blk.ExpSine(amplitude=self.I, f=self.f, phase=self.phase, damping=self.damping,
                           offset=self.offset, startTime=self.startTime)


class PulseCurrent(CurrentSource):
    """Periodic rectangular current: offset + I during the first `width` % of each
    `period` [s] from startTime, offset otherwise (time events)."""
    I = Parameter(1.0, unit="A", description="Amplitude of pulse")  # noqa: E741
    width = Parameter(50.0, min=SMALL, max=100.0, description="Width of pulse in % of period")
    period = Parameter(1.0, unit="s", min=SMALL, description="Time for one period")
    nperiod = IntegerParameter(-1, description="Number of periods (< 0 means infinite number "
                                               "of periods)")

    def signal_source(self):
        return blk.Pulse(amplitude=self.I, width=self.width, period=self.period,
                         nperiod=self.nperiod, offset=self.offset, startTime=self.startTime)


class SawToothCurrent(CurrentSource):
    """Saw tooth current: offset + I*(time - T_start)/period within each period [s]."""
    I = Parameter(1.0, unit="A", description="Amplitude of saw tooth")  # noqa: E741
    period = Parameter(1.0, unit="s", min=SMALL, description="Time for one period")
    nperiod = IntegerParameter(-1, description="Number of periods (< 0 means infinite number "
                                               "of periods)")

    def signal_source(self):
        return blk.SawTooth(amplitude=self.I, period=self.period, nperiod=self.nperiod,
                            offset=self.offset, startTime=self.startTime)


class TrapezoidCurrent(CurrentSource):
    """Periodic trapezoidal current: rises to I in `rising`, stays for `width`, falls in
    `falling`, 0 for the rest of the `period` (durations in s; offset added)."""
    I = Parameter(1.0, unit="A", description="Amplitude of trapezoid")  # noqa: E741
    rising = Parameter(0.0, unit="s", min=0.0, description="Rising duration of trapezoid")
    width = Parameter(0.5, unit="s", min=0.0, description="Width duration of trapezoid")
    falling = Parameter(0.0, unit="s", min=0.0, description="Falling duration of trapezoid")
    period = Parameter(1.0, unit="s", min=SMALL, description="Time for one period")
    nperiod = IntegerParameter(-1, description="Number of periods (< 0 means infinite number "
                                               "of periods)")

    def signal_source(self):
        return blk.Trapezoid(amplitude=self.I, rising=self.rising, width=self.width,
                             falling=self.falling, period=self.period, nperiod=self.nperiod,
                             offset=self.offset, startTime=self.startTime)


class ExponentialsCurrent(CurrentSource):
    """Rising and falling exponential current: iMax*(1 - exp(-(time - startTime)/
    riseTimeConst)) during riseTime [s], then an exponential decay with fallTimeConst [s]
    (offset added)."""
    iMax = Parameter(1.0, description="Upper bound for rising edge")
    riseTime = Parameter(0.5, unit="s", min=0.0, description="Rise time")
    riseTimeConst = Parameter(0.1, unit="s", min=SMALL, description="Rise time constant")

    def build(self):
        self.fallTimeConst = Parameter(self.riseTimeConst, unit="s", min=SMALL,
                                       description="Fall time constant")
        super().build()

    def signal_source(self):
        return blk.Exponentials(outMax=self.iMax, riseTime=self.riseTime,
                                riseTimeConst=self.riseTimeConst,
                                fallTimeConst=self.fallTimeConst, offset=self.offset,
                                startTime=self.startTime)


__all__ = ["SignalVoltage", "SignalCurrent", "ConstantVoltage", "ConstantCurrent",
           "StepVoltage", "RampVoltage", "SineVoltage", "CosineVoltage", "ExpSineVoltage",
           "PulseVoltage", "SawToothVoltage", "TrapezoidVoltage", "ExponentialsVoltage",
           "StepCurrent", "RampCurrent", "SineCurrent", "CosineCurrent", "ExpSineCurrent",
           "PulseCurrent", "SawToothCurrent", "TrapezoidCurrent", "ExponentialsCurrent"]
