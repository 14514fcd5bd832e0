"""Modelica.Electrical.Analog.Examples.CharacteristicIdealDiodes (MSL 4.0.0): the
characteristic of three ideal diodes.

Each diode is in series with a 1 mOhm resistor across a sine source (10 V, 1 Hz):
``Ideal`` (Ron = Goff = Vknee = 0: a perfect switch), ``With_Ron_Goff`` (Ron = Goff = 0.1,
source offset -9 V: conducting only near the peaks) and ``With_Ron_Goff_Vknee`` (Ron = Goff =
0.2, Vknee = 5 V). Plot the diode currents over their voltages. Every change of a diode's state
is a state event. No MSL reference result exists (hence models/msl_analytic, not
models/msl); tests/electrical/test_analog_examples.py checks the piecewise linear
characteristics exactly.
"""
from acausal import Experiment, Model, connect
from acausal.library.electrical.analog.basic import Ground, Resistor
from acausal.library.electrical.analog.ideal import IdealDiode
from acausal.library.electrical.analog.sources import SineVoltage


class CharacteristicIdealDiodes(Model):
    """Characteristic of ideal diodes."""
    experiment = Experiment(stop_time=1.0)

    def build(self):
        self.Ideal = IdealDiode(Ron=0, Goff=0, Vknee=0)
        self.With_Ron_Goff = IdealDiode(Ron=0.1, Goff=0.1, Vknee=0)
        self.With_Ron_Goff_Vknee = IdealDiode(Ron=0.2, Goff=0.2, Vknee=5)
        self.SineVoltage1 = SineVoltage(V=10, offset=-9, f=1)
        self.Ground1 = Ground()
        self.R1 = Resistor(R=1e-3)
        self.R2 = Resistor(R=1e-3)
        self.R3 = Resistor(R=1e-3)
        self.SineVoltage2 = SineVoltage(V=10, offset=0, f=1)
        self.SineVoltage3 = SineVoltage(V=10, offset=0, f=1)
        connect(self.Ground1.p, self.SineVoltage1.n)
        connect(self.Ideal.n, self.R1.p)
        connect(self.With_Ron_Goff.n, self.R2.p)
        connect(self.With_Ron_Goff_Vknee.n, self.R3.p)
        connect(self.R1.n, self.R2.n)
        connect(self.R2.n, self.R3.n)
        connect(self.R3.n, self.Ground1.p)
        connect(self.SineVoltage2.p, self.Ideal.p)
        connect(self.SineVoltage2.n, self.Ground1.p)
        connect(self.SineVoltage1.p, self.With_Ron_Goff.p)
        connect(self.With_Ron_Goff_Vknee.p, self.SineVoltage3.p)
        connect(self.SineVoltage3.n, self.Ground1.p)
