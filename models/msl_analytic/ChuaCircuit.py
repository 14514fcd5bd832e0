"""Modelica.Electrical.Analog.Examples.ChuaCircuit (MSL 4.0.0): Chua's chaotic circuit
(time in ns, voltages in V, currents in A in MSL's scaling).

Node 1 (C1 = 10, the nonlinear resistor Nr) and node 2 (C2 = 100, the inductor L = 18 in
series with Ro = 12.5e-3 to ground) are coupled by the conductor G = 0.565. Nr is Chua's
piecewise linear resistor (slopes Ga = -0.757576 inside |v| <= Ve = 1, Gb = -0.409091
outside); every crossing of |v| = Ve is a state event. C1 starts at 4 V, C2 and L at 0: the
trajectory settles on the double scroll attractor. No MSL reference result exists (hence
models/msl_analytic, not models/msl); tests/electrical/test_analog_examples.py checks the
characteristic, the energy balance and the double scroll.
"""
from acausal import Experiment, Model, Parameter, connect, if_else
from acausal.library.electrical.analog.basic import (Capacitor, Conductor, Ground, Inductor,
                                                     Resistor)
from acausal.library.electrical.analog.interfaces import OnePort


class NonlinearResistor(OnePort):
    """Chua's resistor (MSL Analog.Examples.Utilities.NonlinearResistor):
    i = Gb*(v + Ve) - Ga*Ve for v < -Ve, Gb*(v - Ve) + Ga*Ve for v > Ve, Ga*v otherwise
    (Ga, Gb [S] >= -1, Ve [V])."""
    Ga = Parameter(unit="S", min=-1.0, description="Conductance in inner voltage range")
    Gb = Parameter(unit="S", min=-1.0, description="Conductance in outer voltage range")
    Ve = Parameter(unit="V", description="Inner voltage range limit")

    def equations(self):
        v, Ga, Gb, Ve = self.v, self.Ga, self.Gb, self.Ve
        return super().equations() + [self.i == if_else(
            v < -Ve, Gb * (v + Ve) - Ga * Ve, if_else(v > Ve, Gb * (v - Ve) + Ga * Ve,
                                                      Ga * v))]


class ChuaCircuit(Model):
    """Chua's circuit, ns, V, A."""
    experiment = Experiment(stop_time=5e4, interval=1.0)

    def build(self):
        self.L = Inductor(L=18, i={"start": 0, "fixed": True})
        self.Ro = Resistor(R=12.5e-3)
        self.G = Conductor(G=0.565)
        self.C1 = Capacitor(C=10, v={"start": 4, "fixed": True})
        self.C2 = Capacitor(C=100, v={"start": 0, "fixed": True})
        self.Nr = NonlinearResistor(Ga=-0.757576, Gb=-0.409091, Ve=1)
        self.Gnd = Ground()
        connect(self.L.n, self.Ro.p)
        connect(self.C2.p, self.G.p)
        connect(self.L.p, self.G.p)
        connect(self.G.n, self.Nr.p)
        connect(self.C1.p, self.G.n)
        connect(self.Ro.n, self.Gnd.p)
        connect(self.C2.n, self.Gnd.p)
        connect(self.Gnd.p, self.C1.n)
        connect(self.Gnd.p, self.Nr.n)
