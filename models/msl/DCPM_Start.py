"""Modelica.Electrical.Machines.Examples.DCMachines.DCPM_Start (MSL 4.0.0): start-up of a
permanent magnet DC machine with an armature voltage ramp.

The armature of ``dcpm`` (DC_PermanentMagnet with the default DcPermanentMagnetData
``dcpmData``: 100 V, 100 A, 1425 rpm, Ra = 0.05 Ohm, La = 1.5 mH, Jr = Js = 0.15 kg.m2, no
losses) is fed by a SignalVoltage driven by a Ramp from 0 to Va = 100 V between tStart = 0.2 s
and tStart + tRamp = 1.0 s. The shaft drives the load inertia (JLoad = 0.15 kg.m2); at
tStep = 1.5 s a load torque step of -TLoad = -63.66 N.m (the nominal torque) is applied. The
machine starts at rest with zero armature current (phiMechanical, wMechanical, ia fixed).
Three time events (both ramp corners and the torque step).

Experiment: the settings of the MSL reference run (StopTime 2 s, Interval 5e-5 s,
Tolerance 1e-7; the model annotation has Interval 1e-4 s and Tolerance 1e-6).
"""
from acausal import Experiment, Model, Parameter, connect
from acausal.library.blocks.sources import Ramp
from acausal.library.electrical.analog.basic import Ground
from acausal.library.electrical.analog.sources import SignalVoltage
from acausal.library.electrical.machines import DC_PermanentMagnet, DcPermanentMagnetData
from acausal.library.mechanics.rotational.components import Inertia
from acausal.library.mechanics.rotational.sources import TorqueStep


class DCPM_Start(Model):
    """Test example: DC with permanent magnet starting with voltage ramp."""
    experiment = Experiment(stop_time=2.0, interval=5e-5, tolerance=1e-7)

    Va = Parameter(100.0, unit="V", description="Actual armature voltage")
    tStart = Parameter(0.2, unit="s", description="Start of armature voltage ramp")
    tRamp = Parameter(0.8, unit="s", description="Armature voltage ramp")
    TLoad = Parameter(63.66, unit="N.m", description="Nominal load torque")
    tStep = Parameter(1.5, unit="s", description="Time of load torque step")
    JLoad = Parameter(0.15, unit="kg.m2", description="Load's moment of inertia")

    def build(self):
        self.dcpmData = DcPermanentMagnetData()
        d = self.dcpmData
        self.dcpm = DC_PermanentMagnet(
            VaNominal=d.VaNominal, IaNominal=d.IaNominal, wNominal=d.wNominal,
            TaNominal=d.TaNominal, Ra=d.Ra, TaRef=d.TaRef, La=d.La, Jr=d.Jr, useSupport=False,
            Js=d.Js, frictionParameters=d.frictionParameters, coreParameters=d.coreParameters,
            strayLoadParameters=d.strayLoadParameters, brushParameters=d.brushParameters,
            TaOperational=293.15, alpha20a=d.alpha20a,
            phiMechanical={"fixed": True}, wMechanical={"fixed": True}, ia={"fixed": True})
        self.ramp = Ramp(duration=self.tRamp, height=self.Va, startTime=self.tStart)
        self.signalVoltage = SignalVoltage()
        self.ground = Ground()
        self.loadInertia = Inertia(J=self.JLoad)
        self.loadTorqueStep = TorqueStep(startTime=self.tStep, stepTorque=-self.TLoad,
                                         useSupport=False, offsetTorque=0)
        connect(self.ramp.y, self.signalVoltage.v)
        connect(self.signalVoltage.p, self.dcpm.pin_ap)
        connect(self.signalVoltage.n, self.ground.p)
        connect(self.dcpm.pin_an, self.signalVoltage.n)
        connect(self.loadInertia.flange_b, self.loadTorqueStep.flange)
        connect(self.dcpm.flange, self.loadInertia.flange_a)
