"""SP7 model data in one place: the published values, and the values the publication leaves
open with the reason for each choice.

Every number here is the default of a Real parameter of the model (models/sp7.py), so each can
be changed for a run with ``--param FULL.NAME=VALUE``; the full names are given in brackets.
Structural choices such as an axis's controller type are set the same way:
``--param "controlUnit.axis[1].controllerType='PID'"``.
Units: SI (kg, m, kg.m2, V, A, Ohm, H, rad/s, s).

Published (../shared/sp7/README.md)
-----------------------------------
Leg motors MotorPower DUET Flexi 80 2.0 and the vertical motor SPINEA DriveSpin 110-119:
:data:`LEG_MOTOR`, :data:`VERTICAL_MOTOR` (nominal voltage, current and speed, armature
resistance and inductance), the gear ratios, the position-controller gains and the current
limits (:data:`LEG_AXIS`, :data:`VERTICAL_AXIS`); the experiment: tolerance 1e-6, output
interval 0.011104617182934 s, StopTime 50 s (the run ends at the table's last time).

Chosen (not published)
----------------------
Masses and inertias [``mechanics.platform.*``, ``mechanics.legs.m_crank``]:

* plate 40 kg, a disc of radius 0.6 m (the housings sit at 0.5735 m): I = m r^2/4 about x
  and y (3.6 kg.m2), m r^2/2 about z (7.2 kg.m2), centre of mass at O_p;
* seat, seat plate and occupant 100 kg (an 80 kg occupant and a 20 kg seat), centre of mass
  0.35 m above O_p on the j_vertical axis, I = (12, 12, 6) kg.m2 about it (a seated person
  and seat, roughly a 0.5 x 0.5 x 1.2 m block);
* cranks 1.0 kg each (a 0.19 m steel lever), thin-rod inertia about their middle;
* rods massless (MSL's default m = 0 of SphericalSpherical): the distance constraint only.

At the zero pose this gives holding torques of about 45 N.m per leg joint, 0.3 N.m at the
motor behind the 150:1 gear: far inside the motors' nominal torque (kPhi IaNominal = 2.5 N.m), as a motion
simulator sized for dynamics should be.

Rotor inertias [``controlUnit.axis[i].Jr``]: 1.5e-4 kg.m2 for the leg motors (the range of
1 kW servo motors of 80 mm frame size), 1.0e-4 kg.m2 for the vertical motor (a hollow-shaft
servo actuator of 110 mm). Reflected through the gears they are 3.4 and 1.4 kg.m2, of the
order of the load inertia, as usual for such drives.

Current control [``controlUnit.axis[i].kCurrent``]: a proportional controller
v = kCurrent (i_ref - i), limited to +-VaNominal, without back-EMF feed-forward. Reason: with
an ideal current source behind it, the published PI position controller would act on a bare
inertia, J s^3 + K s + K/Ti = 0, which has no s^2 term and is unstable; through a
proportional current loop the motor's back-EMF adds the damping
D = kPhi^2 ratio^2 / (kCurrent + Ra) at the joint. kCurrent = 0.5 Ohm (legs) gives a current
time constant La/(kCurrent + Ra) = 0.5 ms and D = 1.1e3 N.m.s/rad. The vertical axis needs
kCurrent = 5 Ohm: at the fastest yaw of the test trajectories (1.97 rad/s, 234 rad/s at the
motor) the back-EMF is 31 V, which a 1 Ohm loop could not overcome within the 17 A set-point
limit (the seat would lag by 85 deg); 5 Ohm gives 1.2 ms, D = 38 N.m.s/rad and a yaw mode at
-2.6 +- 22j 1/s (damping ratio 0.12 with the seat).

The armature currents carry their nominal current as ``nominal`` (absolute tolerance
rtol * IaNominal): they pass through zero at every reversal of the load torque, where the
default absolute tolerance would make the integrator resolve the set-point spline's
third-derivative jumps at each table row (10 times more steps).

Initialisation [``DCPositionAxis(steadyStateInit=...)``, structural]: the platform starts at
rest in its steady state at the table's first row: every position controller in SteadyState
(der of its states = 0, so the joint is at its set-point), joint speeds and accelerations
zero, motor currents in steady state (der(ia) = 0). The integrators start with the holding
torques.
"""
from __future__ import annotations

import math

__all__ = ["LEG_MOTOR", "VERTICAL_MOTOR", "LEG_AXIS", "VERTICAL_AXIS", "PLATE", "SEAT",
           "CRANK_MASS", "EXPERIMENT", "rpm"]


def rpm(value: float) -> float:
    """Revolutions per minute -> rad/s."""
    return value * 2.0 * math.pi / 60.0


#: MotorPower DUET Flexi 80 2.0 (published), rotor inertia Jr chosen
LEG_MOTOR = dict(VaNominal=48.0, IaNominal=14.4, wNominal=rpm(2500.0), Ra=0.12, La=0.00031,
                 Jr=1.5e-4)
#: SPINEA DriveSpin 110-119 (published), rotor inertia Jr chosen
VERTICAL_MOTOR = dict(VaNominal=48.0, IaNominal=4.9, wNominal=rpm(3000.0), Ra=1.4, La=0.0074,
                      Jr=1.0e-4)

#: leg axes: gear ratio, PI position controller, current limit (published); kCurrent chosen
LEG_AXIS = dict(ratio=150.0, controllerType="PI", k=500.0, Ti=0.1, Td=0.1, I_max=39.8,
                kCurrent=0.5)
#: vertical axis: gear ratio, PID position controller, current limit (published); kCurrent
#: chosen
VERTICAL_AXIS = dict(ratio=119.0, controllerType="PID", k=300.0, Ti=10.0, Td=0.001,
                     I_max=17.0, kCurrent=5.0)

#: plate: mass [kg], centre of mass from O_p [m], principal inertia about it [kg.m2]
PLATE = dict(m=40.0, r_CM=(0.0, 0.0, 0.0), I=(3.6, 3.6, 7.2))
#: seat with seat plate and occupant on j_vertical
SEAT = dict(m=100.0, r_CM=(0.0, 0.0, 0.35), I=(12.0, 12.0, 6.0))
#: mass of each crank [kg]
CRANK_MASS = 1.0

#: the published experiment
EXPERIMENT = dict(stop_time=50.0, interval=0.011104617182934, tolerance=1e-6)
