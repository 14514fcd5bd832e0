"""Modelica.Electrical.Analog.Sources: ideal voltage and current sources.

A voltage source fixes ``v = p.v - n.v`` [V] whatever current flows; a current source fixes
the current ``i`` [A] flowing from p through the source to n, whatever the voltage. The
waveform sources use the Modelica.Blocks signal source as their sub-block ``signalSource``
(``offset`` and ``startTime`` [s] passed through), as MSL does: ``sineVoltage.signalSource.y``
is the waveform. Waveform parameters keep MSL's names (V or I for the amplitude or height).

MSL writes every waveform twice, for the voltage and for the current. Here each signal shape
is defined once (``_Step``, ``_Sine``, ...: its parameters and how they pass to the block) and
its two sources combine it with VoltageSource or CurrentSource; each source declares only its
amplitude, under MSL's name and unit.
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


# --- signal shapes, shared by the voltage and the current sources ----------------------------
def _periods():
    """period [s] and nperiod of the periodic shapes, in MSL's order."""
    return dict(period=Parameter(1.0, unit="s", min=SMALL, description="Time for one period"),
                nperiod=IntegerParameter(-1, description="Number of periods (< 0 means "
                                                         "infinite number of periods)"))


class _Waveform:
    """One signal shape of the waveform sources, combined with VoltageSource or
    CurrentSource: ``class SineVoltage(_Sine, VoltageSource, amplitude="V")``.

    The source declares its amplitude parameter (MSL's name and unit, e.g. V [V] or I [A])
    and names it with ``amplitude=``; the shape's own parameters (``_params``, in MSL's
    order) are added after it, so that each source lists its parameters as MSL does: offset,
    startTime, the amplitude, the shape's. ``signalSource`` is the block ``_block``: the
    amplitude is its parameter ``_block_keyword``, the shape's parameters (and ``_derived``
    ones, declared in build()) keep their names, offset and startTime are passed through.
    """
    _block: type
    _block_keyword = "amplitude"
    _params: dict = {}
    _derived: tuple = ()

    def __init_subclass__(cls, amplitude: str | None = None, **kw):
        super().__init_subclass__(**kw)
        if amplitude is not None:
            cls._amplitude_name = amplitude
            for name, decl in cls._params.items():
                setattr(cls, name, decl)

    def signal_source(self):
        shape = {name: getattr(self, name) for name in (*self._params, *self._derived)}
        return self._block(**{self._block_keyword: getattr(self, self._amplitude_name)},
                           **shape, offset=self.offset, startTime=self.startTime)


class _Step(_Waveform):
    """Step: offset + (0 if time < startTime else amplitude) (a time event)."""
    _block, _block_keyword = blk.Step, "height"


class _Ramp(_Waveform):
    """Ramp: offset, rising linearly by the amplitude over `duration` [s] > 0 from
    startTime, then offset + amplitude."""
    _block, _block_keyword = blk.Ramp, "height"
    _params = dict(duration=Parameter(2.0, unit="s", min=SMALL,
                                          description="Duration of ramp"))


class _Sine(_Waveform):
    """Sine: offset + (0 if time < startTime else
    amplitude*sin(2*pi*f*(time - startTime) + phase)), f [Hz], phase [rad]."""
    _block = blk.Sine
    _params = dict(phase=Parameter(0.0, unit="rad", description="Phase of sine wave"),
                       f=Parameter(1.0, unit="Hz", description="Frequency of sine wave"))


class _Cosine(_Waveform):
    """Cosine: offset + (0 if time < startTime else
    amplitude*cos(2*pi*f*(time - startTime) + phase)), f [Hz], phase [rad]."""
    _block = blk.Cosine
    _params = dict(phase=Parameter(0.0, unit="rad", description="Phase of cosine wave"),
                       f=Parameter(1.0, unit="Hz", description="Frequency of cosine wave"))


class _ExpSine(_Waveform):
    """Exponentially damped sine: offset + (0 if time < startTime else
    amplitude*exp(-(time - startTime)*damping)*sin(2*pi*f*(time - startTime) + phase)),
    f [Hz], phase [rad], damping [1/s]."""
    _block = blk.ExpSine
    _params = dict(
        f=Parameter(2.0, unit="Hz", description="Frequency of sine wave"),
        phase=Parameter(0.0, unit="rad", description="Phase of sine wave"),
        damping=Parameter(1.0, unit="s-1", description="Damping coefficient of sine wave"))


class _Pulse(_Waveform):
    """Periodic rectangle: offset + amplitude during the first `width` % of each `period`
    [s] from startTime, offset otherwise (time events)."""
    _block = blk.Pulse
    _params = dict(width=Parameter(50.0, min=SMALL, max=100.0,
                                       description="Width of pulse in % of period"),
                       **_periods())


class _SawTooth(_Waveform):
    """Saw tooth: offset + amplitude*(time - T_start)/period within each period [s]."""
    _block = blk.SawTooth
    _params = _periods()


class _Trapezoid(_Waveform):
    """Periodic trapezoid: rises to the amplitude in `rising`, stays for `width`, falls in
    `falling`, 0 for the rest of the `period` (durations in s; offset added)."""
    _block = blk.Trapezoid
    _params = dict(
        rising=Parameter(0.0, unit="s", min=0.0, description="Rising duration of trapezoid"),
        width=Parameter(0.5, unit="s", min=0.0, description="Width duration of trapezoid"),
        falling=Parameter(0.0, unit="s", min=0.0, description="Falling duration of trapezoid"),
        **_periods())


class _Exponentials(_Waveform):
    """Rising and falling exponential: amplitude*(1 - exp(-(time - startTime)/
    riseTimeConst)) during riseTime [s], then an exponential decay with fallTimeConst [s]
    (default riseTimeConst; offset added)."""
    _block, _block_keyword = blk.Exponentials, "outMax"
    _params = dict(
        riseTime=Parameter(0.5, unit="s", min=0.0, description="Rise time"),
        riseTimeConst=Parameter(0.1, unit="s", min=SMALL, description="Rise time constant"))
    _derived = ("fallTimeConst",)

    def build(self):
        self.fallTimeConst = Parameter(self.riseTimeConst, unit="s", min=SMALL,
                                       description="Fall time constant")
        super().build()


# --- voltage waveforms ---------------------------------------------------------------------
class StepVoltage(_Step, VoltageSource, amplitude="V"):
    """Step voltage: v = offset + (0 if time < startTime else V) [V] (a time event)."""
    V = Parameter(1.0, unit="V", description="Height of step")


class RampVoltage(_Ramp, VoltageSource, amplitude="V"):
    """Ramp voltage: v = offset, rising linearly by V over `duration` [s] > 0 from startTime,
    then offset + V [V]."""
    V = Parameter(1.0, unit="V", description="Height of ramp")


class SineVoltage(_Sine, VoltageSource, amplitude="V"):
    """Sine voltage: v = offset + (0 if time < startTime else
    V*sin(2*pi*f*(time - startTime) + phase)) [V], f [Hz], phase [rad]."""
    V = Parameter(1.0, unit="V", description="Amplitude of sine wave")


class CosineVoltage(_Cosine, VoltageSource, amplitude="V"):
    """Cosine voltage: v = offset + (0 if time < startTime else
    V*cos(2*pi*f*(time - startTime) + phase)) [V], f [Hz], phase [rad]."""
    V = Parameter(1.0, unit="V", description="Amplitude of cosine wave")


class ExpSineVoltage(_ExpSine, VoltageSource, amplitude="V"):
    """Exponentially damped sine voltage: v = offset + (0 if time < startTime else
    V*exp(-(time - startTime)*damping)*sin(2*pi*f*(time - startTime) + phase)) [V]."""
    V = Parameter(1.0, unit="V", description="Amplitude of sine wave")


class PulseVoltage(_Pulse, VoltageSource, amplitude="V"):
    """Periodic rectangular voltage: offset + V during the first `width` % of each
    `period` [s] from startTime, offset otherwise (time events)."""
    V = Parameter(1.0, unit="V", description="Amplitude of pulse")


class SawToothVoltage(_SawTooth, VoltageSource, amplitude="V"):
    """Saw tooth voltage: offset + V*(time - T_start)/period within each period [s]."""
    V = Parameter(1.0, unit="V", description="Amplitude of saw tooth")


class TrapezoidVoltage(_Trapezoid, VoltageSource, amplitude="V"):
    """Periodic trapezoidal voltage: rises to V in `rising`, stays for `width`, falls in
    `falling`, 0 for the rest of the `period` (durations in s; offset added)."""
    V = Parameter(1.0, unit="V", description="Amplitude of trapezoid")


class ExponentialsVoltage(_Exponentials, VoltageSource, amplitude="vMax"):
    """Rising and falling exponential voltage: vMax*(1 - exp(-(time - startTime)/
    riseTimeConst)) during riseTime [s], then an exponential decay with fallTimeConst [s]
    (offset added)."""
    vMax = Parameter(1.0, description="Upper bound for rising edge")


# --- current waveforms ---------------------------------------------------------------------
class StepCurrent(_Step, CurrentSource, amplitude="I"):
    """Step current: i = offset + (0 if time < startTime else I) [A] (a time event)."""
    I = Parameter(1.0, unit="A", description="Height of step")  # noqa: E741


class RampCurrent(_Ramp, CurrentSource, amplitude="I"):
    """Ramp current: i = offset, rising linearly by I over `duration` [s] > 0 from
    startTime, then offset + I [A]."""
    I = Parameter(1.0, unit="A", description="Height of ramp")  # noqa: E741


class SineCurrent(_Sine, CurrentSource, amplitude="I"):
    """Sine current: i = offset + (0 if time < startTime else
    I*sin(2*pi*f*(time - startTime) + phase)) [A], f [Hz], phase [rad]."""
    I = Parameter(1.0, unit="A", description="Amplitude of sine wave")  # noqa: E741


class CosineCurrent(_Cosine, CurrentSource, amplitude="I"):
    """Cosine current: i = offset + (0 if time < startTime else
    I*cos(2*pi*f*(time - startTime) + phase)) [A], f [Hz], phase [rad]."""
    I = Parameter(1.0, unit="A", description="Amplitude of cosine wave")  # noqa: E741


class ExpSineCurrent(_ExpSine, CurrentSource, amplitude="I"):
    """Exponentially damped sine current: i = offset + (0 if time < startTime else
    I*exp(-(time - startTime)*damping)*sin(2*pi*f*(time - startTime) + phase)) [A]."""
    I = Parameter(1.0, unit="A", description="Amplitude of sine wave")  # noqa: E741


class PulseCurrent(_Pulse, CurrentSource, amplitude="I"):
    """Periodic rectangular current: offset + I during the first `width` % of each
    `period` [s] from startTime, offset otherwise (time events)."""
    I = Parameter(1.0, unit="A", description="Amplitude of pulse")  # noqa: E741


class SawToothCurrent(_SawTooth, CurrentSource, amplitude="I"):
    """Saw tooth current: offset + I*(time - T_start)/period within each period [s]."""
    I = Parameter(1.0, unit="A", description="Amplitude of saw tooth")  # noqa: E741


class TrapezoidCurrent(_Trapezoid, CurrentSource, amplitude="I"):
    """Periodic trapezoidal current: rises to I in `rising`, stays for `width`, falls in
    `falling`, 0 for the rest of the `period` (durations in s; offset added)."""
    I = Parameter(1.0, unit="A", description="Amplitude of trapezoid")  # noqa: E741


class ExponentialsCurrent(_Exponentials, CurrentSource, amplitude="iMax"):
    """Rising and falling exponential current: iMax*(1 - exp(-(time - startTime)/
    riseTimeConst)) during riseTime [s], then an exponential decay with fallTimeConst [s]
    (offset added)."""
    iMax = Parameter(1.0, description="Upper bound for rising edge")


__all__ = ["SignalVoltage", "SignalCurrent", "ConstantVoltage", "ConstantCurrent",
           "StepVoltage", "RampVoltage", "SineVoltage", "CosineVoltage", "ExpSineVoltage",
           "PulseVoltage", "SawToothVoltage", "TrapezoidVoltage", "ExponentialsVoltage",
           "StepCurrent", "RampCurrent", "SineCurrent", "CosineCurrent", "ExpSineCurrent",
           "PulseCurrent", "SawToothCurrent", "TrapezoidCurrent", "ExponentialsCurrent"]
