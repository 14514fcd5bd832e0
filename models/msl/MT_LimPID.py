"""ModelicaTest.Blocks.LimPID (MSL 4.0.0): four PI controllers with limited output, each
closing a loop around a first order lag, initialised in steady state with the limiter's
homotopy simplified models Linear (PID1), UpperLimit (PID2), LowerLimit (PID3) and
NoHomotopy (PID4). PID2 starts saturated at yMax, PID3 at yMin; the set-point steps at
t = 1 s move every loop to a new operating point (PID2 and PID3 leave saturation).
"""
from acausal import Experiment, Model, connect
from acausal.library.blocks import continuous, sources


class MT_LimPID(Model):
    """Test cases for the LimPID block (ModelicaTest.Blocks.LimPID)."""

    experiment = Experiment(stop_time=10.0, interval=0.002, tolerance=1e-6)

    def build(self):
        pi = dict(Ti=1, yMax=1, yMin=0, initType="SteadyState", controllerType="PI")
        self.PID1 = continuous.LimPID(**pi)
        self.step1 = sources.Step(height=0.4, offset=0.5, startTime=1)
        self.firstOrder1 = continuous.FirstOrder(T=1, initType="SteadyState")
        self.PID2 = continuous.LimPID(**pi, homotopyType="UpperLimit")
        self.step2 = sources.Step(startTime=1, height=-1.5, offset=2)
        self.firstOrder2 = continuous.FirstOrder(T=1, initType="SteadyState")
        self.PID3 = continuous.LimPID(**pi, homotopyType="LowerLimit")
        self.step3 = sources.Step(startTime=1, height=1.5, offset=-1)
        self.firstOrder3 = continuous.FirstOrder(T=1, initType="SteadyState")
        self.PID4 = continuous.LimPID(**pi, homotopyType="NoHomotopy")
        self.step4 = sources.Step(startTime=1, height=0.4, offset=0.5)
        self.firstOrder4 = continuous.FirstOrder(T=1, initType="SteadyState")
        for k in range(1, 5):
            pid, fo, st = (getattr(self, f"{n}{k}") for n in ("PID", "firstOrder", "step"))
            connect(fo.y, pid.u_m)
            connect(pid.y, fo.u)
            connect(st.y, pid.u_s)


