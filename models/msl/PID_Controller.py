"""Modelica.Blocks.Examples.PID_Controller (MSL 4.0.0).

A drive (inertia1 - spring/damper - inertia2, with a constant load torque on inertia2) follows
a reference speed: KinematicPTP plans a point-to-point move of driveAngle, its acceleration
profile is integrated to the reference speed (integrator.y), and a LimPID in PI mode with
output limit 12 N.m drives the motor torque from the speed error. The whole system starts in
steady state (initType SteadyState, der(spring.w_rel) = 0); the controller saturates while
the load torque is applied and while the reference accelerates.
"""
from acausal import Experiment, Model, Parameter, connect, der
from acausal.library.blocks import continuous, sources
from acausal.library.mechanics import rotational as rot


class PID_Controller(Model):
    """Demonstrates the usage of a Continuous.LimPID controller."""

    experiment = Experiment(stop_time=4.0, interval=0.0008, tolerance=1e-6)
    driveAngle = Parameter(1.570796326794897, unit="rad",
                           description="Reference distance to move")

    def build(self):
        self.PI = continuous.LimPID(k=100, Ti=0.1, yMax=12, Ni=0.1, initType="SteadyState",
                                    controllerType="PI", limiter={"u": {"start": 0}}, Td=0.1)
        self.inertia1 = rot.Inertia(phi={"fixed": True, "start": 0}, J=1,
                                    a={"fixed": True, "start": 0})
        self.torque = rot.Torque()
        self.spring = rot.SpringDamper(c=1e4, d=100, stateSelect="prefer",
                                       w_rel={"fixed": True})
        self.inertia2 = rot.Inertia(J=2)
        self.kinematicPTP = sources.KinematicPTP(startTime=0.5, deltaq=self.driveAngle,
                                                 qd_max=[1], qdd_max=[1])
        self.integrator = continuous.Integrator(initType="InitialState")
        self.speedSensor = rot.SpeedSensor()
        self.loadTorque = rot.ConstantTorque(tau_constant=10, useSupport=False)
        connect(self.spring.flange_b, self.inertia2.flange_a)
        connect(self.inertia1.flange_b, self.spring.flange_a)
        connect(self.torque.flange, self.inertia1.flange_a)
        connect(self.kinematicPTP.y[0], self.integrator.u)
        connect(self.speedSensor.flange, self.inertia1.flange_b)
        connect(self.loadTorque.flange, self.inertia2.flange_b)
        connect(self.PI.y, self.torque.tau)
        connect(self.speedSensor.w, self.PI.u_m)
        connect(self.integrator.y, self.PI.u_s)

    def initial_equations(self):
        return [der(self.spring.w_rel) == 0]


