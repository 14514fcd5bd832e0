"""Modelica.Electrical.Machines.Examples.DCMachines.DCPM_CurrentControlled (MSL 4.0.0):
start-up of a permanent magnet DC machine with an armature current controller.

``dcpm`` (DC_PermanentMagnet with the default DcPermanentMagnetData ``dcpmData``) is fed by
a SignalVoltage whose voltage is the output of ``firstOrder`` (the inverter, a first-order lag
with the dead time Ts = 1 ms), driven by ``PID``: a LimPID in PI mode with feed-forward of the
speed (kFF = kPhi, the voltage constant), limited to +-VaNominal, tuned by the absolute
optimum: k = Ra*Ta/(2*Ts), Ti = Ta = La/Ra (the armature time constant, with the warm
armature resistance Ra). The reference current steps to IaNominal at 0.1 s; ``currentSensor``
measures the armature current, ``speedSensor`` the speed. The shaft drives ``loadInertia``
(J = Jr) against ``loadTorque``, quadratic in the speed (-TLoad at wLoad = wNominal, against
the direction of rotation). phiMechanical, wMechanical and ia start fixed at 0; the PI
controller and the lag start with output 0 (InitialOutput). One time event (the step).

Experiment: the settings of the MSL reference run (StopTime 2 s, Interval 5e-5 s,
Tolerance 1e-7; the model annotation has Interval 1e-4 s and Tolerance 1e-6).
"""
from acausal import Experiment, Model, Parameter, ParameterError, connect
from acausal.library.blocks.continuous import FirstOrder, LimPID
from acausal.library.blocks.sources import Step
from acausal.library.electrical.analog.basic import Ground
from acausal.library.electrical.analog.sensors import CurrentSensor
from acausal.library.electrical.analog.sources import SignalVoltage
from acausal.library.electrical.machines import (DC_PermanentMagnet, DcPermanentMagnetData,
                                                 convertResistance)
from acausal.library.mechanics.rotational.components import Inertia
from acausal.library.mechanics.rotational.sensors import SpeedSensor
from acausal.library.mechanics.rotational.sources import QuadraticSpeedDependentTorque


class DCPM_CurrentControlled(Model):
    """Test example: DC with permanent magnet starting with current controller."""
    experiment = Experiment(stop_time=2.0, interval=5e-5, tolerance=1e-7)

    Ts = Parameter(1e-3, unit="s", description="Dead time of inverter")

    def build(self):
        self.dcpmData = DcPermanentMagnetData()
        d = self.dcpmData
        self.Ra = Parameter(convertResistance(d.Ra, d.TaRef, d.alpha20a, d.TaNominal),
                            unit="Ohm", description="Warm armature resistance")
        self.ViNominal = Parameter(d.VaNominal - self.Ra * d.IaNominal, unit="V",
                                   description="Nominal induced voltage")
        self.TLoad = Parameter(self.ViNominal * d.IaNominal / d.wNominal, unit="N.m",
                               description="Nominal load torque")
        self.wLoad = Parameter(d.wNominal, unit="rad/s", description="Nominal load torque")
        self.JLoad = Parameter(d.Jr, unit="kg.m2", description="Load's moment of inertia")
        self.Ta = Parameter(d.La / self.Ra, unit="s", description="Armature time constant")
        self.k = Parameter(self.Ra * self.Ta / (2 * self.Ts), unit="Ohm",
                           description="Current controller proportional gain")
        self.Ti = Parameter(self.Ta, unit="s",
                            description="Current controller integral time constant")
        self.kPhi = Parameter(self.ViNominal / d.wNominal, unit="Wb",
                              description="Voltage constant")
        self.dcpm = DC_PermanentMagnet(
            VaNominal=d.VaNominal, IaNominal=d.IaNominal, wNominal=d.wNominal,
            TaNominal=d.TaNominal, Ra=d.Ra, TaRef=d.TaRef, La=d.La, Jr=d.Jr, useSupport=False,
            Js=d.Js, frictionParameters=d.frictionParameters, coreParameters=d.coreParameters,
            strayLoadParameters=d.strayLoadParameters, brushParameters=d.brushParameters,
            TaOperational=293.15, alpha20a=d.alpha20a,
            phiMechanical={"fixed": True}, wMechanical={"fixed": True}, ia={"fixed": True})
        self.step = Step(height=d.IaNominal, offset=0, startTime=0.1)
        self.signalVoltage = SignalVoltage()
        self.ground = Ground()
        self.loadInertia = Inertia(J=self.JLoad)
        self.loadTorque = QuadraticSpeedDependentTorque(useSupport=False,
                                                        tau_nominal=-self.TLoad,
                                                        TorqueDirection=False,
                                                        w_nominal=self.wLoad)
        self.currentSensor = CurrentSensor()
        self.speedSensor = SpeedSensor()
        self.firstOrder = FirstOrder(k=1, T=self.Ts, initType="InitialOutput", y_start=0)
        self.PID = LimPID(withFeedForward=True, initType="InitialOutput", controllerType="PI",
                          k=self.k, Ti=self.Ti, yMax=d.VaNominal, kFF=self.kPhi)
        connect(self.signalVoltage.n, self.ground.p)
        connect(self.loadInertia.flange_b, self.loadTorque.flange)
        connect(self.dcpm.flange, self.loadInertia.flange_a)
        connect(self.dcpm.pin_an, self.ground.p)
        connect(self.signalVoltage.p, self.currentSensor.p)
        connect(self.currentSensor.n, self.dcpm.pin_ap)
        connect(self.dcpm.flange, self.speedSensor.flange)
        connect(self.firstOrder.y, self.signalVoltage.v)
        connect(self.PID.y, self.firstOrder.u)
        connect(self.step.y, self.PID.u_s)
        connect(self.currentSensor.i, self.PID.u_m)
        connect(self.speedSensor.w, self.PID.u_ff)

    def validate(self, value):
        if value("Ra") == 0:
            raise ParameterError(self, "Ra", "must not be zero (the armature time constant is "
                                             "Ta = La/Ra)", value("Ra"))
        if not value("Ts") > 0:
            raise ParameterError(self, "Ts", "must be > 0 (k = Ra*Ta/(2*Ts))", value("Ts"))
