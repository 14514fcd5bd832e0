"""SP7 motion platform: the digital twin of the 7-DoF motion simulator (the README's main job).

    acausal simulate models/sp7.py --output sp7.csv
    acausal simulate models/sp7.py --param 'trajectoryFile="my.joints.txt"' --output my.csv

Structure (as the published OpenModelica model, from library components only):

* ``world``: gravity g_n along -z (the base frame is the world frame, z up);
* ``mechanics`` (sp7.mechanics.Six_rss_closedloop): ``base`` (six Fixed housings),
  ``legs`` (six Rss_leg: driven Revolute, crank, SphericalSpherical rod), ``platform``
  (BodyShape plate, six FixedTranslation housings, Revolute ``j_vertical`` with the seat);
* ``controlUnit`` (sp7.control.ControlUnit): the +1/-1 gains and seven DCPositionAxis
  (LimPID position loop, current loop, SignalVoltage, DC_PermanentMagnet, IdealGear);
* ``trajectory``: CombiTimeTable reading the joint-space table (time, g_1 q_1 .. g_6 q_6,
  q_7 [s, rad]) from the Modelica text file ``trajectoryFile`` (matrix ``joints``); the
  default is the test trajectory TranslationX-RotationX-RotationZ (models/sp7/data, written
  by sp7.trajectories.write_joint_table). Chosen: smoothness ContinuousDerivative (Akima),
  because the rows are samples of a smooth motion: linear segments would put a slope jump
  into the position loops every 8.3 ms, which the integrator has to resolve each time
  (7 times more steps over the first 2 s); timeEvents AtDiscontinuities, so the run stops only where the
  table jumps, not at each of its 120 rows per second (MSL's default Always, available
  with --param 'timeEvents="Always"');
* ``terminateSimulation``: ends the run at the table's last time.

Geometry and the choices the publication leaves open: sp7.geometry; masses, inertias, rotor
inertias, current-loop gains and the initialisation, with their reasons: sp7.parameters.
Experiment as published: tolerance 1e-6, output interval 0.011104617182934 s, StopTime 50 s
(the default trajectory ends at 38 s). The default output filter keeps the seven joint
angles, the plate frame's R and r_0 and, per axis, the motor current, voltage, torque and
electrical power.
"""
import os

from acausal import Experiment, Model, Parameter, connect, time
from acausal.library.blocks.logical import TerminateSimulation
from acausal.library.blocks.sources import CombiTimeTable
from acausal.library.mechanics import multibody as mb

from sp7.control import ControlUnit
from sp7.geometry import SP7Geometry
from sp7.mechanics import Six_rss_closedloop
from sp7.parameters import EXPERIMENT
from sp7.trajectories import JOINT_TABLE_NAME

#: the default joint-space trajectory (the test trajectory TranslationX-RotationX-RotationZ)
DEFAULT_TRAJECTORY = os.path.join(os.path.dirname(os.path.abspath(__file__)), "sp7", "data",
                                  "TranslationX-RotationX-RotationZ.joints.txt")

#: variables written by default: joint angles, plate frame, per axis i, v, tau, P
OUTPUT_FILTER = (r"^(mechanics\.legs\.leg\[\d\]\.revolute\.phi|"
                 r"mechanics\.platform\.j_vertical\.phi|"
                 r"mechanics\.platform\.frame_plate\.(R\.T\[\d,\d\]|r_0\[\d\])|"
                 r"controlUnit\.axis\[\d\]\.(current|voltage|torque|power))$")


class SP7(Model):
    """SP7: six RSS legs, the platform with j_vertical and seven position-controlled DC
    drives following a joint-space trajectory table."""
    experiment = Experiment(**EXPERIMENT, variable_filter=OUTPUT_FILTER)

    trajectoryFile = Parameter(DEFAULT_TRAJECTORY, structural=True,
                               description="Modelica text file with the joint-space table "
                                           f"'{JOINT_TABLE_NAME}'")
    timeEvents = Parameter("AtDiscontinuities",
                           choices=("Always", "AtDiscontinuities", "NoTimeEvents"),
                           description="Time events of the trajectory table (MSL's default "
                                       "Always stops at each of its 120 rows per second)")

    def build(self):
        geometry = SP7Geometry()
        self.world = mb.World(n=[0.0, 0.0, -1.0], animateWorld=False, animateGravity=False)
        self.mechanics = Six_rss_closedloop(geometry)
        self.controlUnit = ControlUnit(gains=geometry.gains)
        self.trajectory = CombiTimeTable(tableOnFile=True, fileName=self.trajectoryFile,
                                         tableName=JOINT_TABLE_NAME,
                                         columns=[2, 3, 4, 5, 6, 7, 8],
                                         extrapolation="HoldLastPoint",
                                         smoothness="ContinuousDerivative",
                                         timeEvents=self.timeEvents)
        self.terminateSimulation = TerminateSimulation(
            condition=time >= self.trajectory.t_max,
            terminationText="end of the trajectory table")
        connect(self.trajectory.y, self.controlUnit.u)
        for i in range(6):
            connect(self.controlUnit.flange_b[i], self.mechanics.axis[i])
        connect(self.controlUnit.flange_b[6], self.mechanics.axis_vertical)
