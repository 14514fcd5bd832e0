"""ModelicaTest.Tables.CombiTimeTable.Test1 (MSL 4.0.0): linear interpolation, periodic
extrapolation, t_min = 0.1 > 0, a jump at 0.51 and a repeated point at 0.7; the output and
its derivative (Blocks.Continuous.Der)."""
from acausal import Experiment, Model, connect
from acausal.library.blocks.continuous import Der
from acausal.library.blocks.sources import CombiTimeTable


class MT_CombiTimeTable_Test1(Model):
    experiment = Experiment(stop_time=2.5, interval=0.0005, tolerance=1e-6)

    def build(self):
        self.t_new = CombiTimeTable(
            table=[[0.1, 0], [0.3, 0], [0.5, -1], [0.51, -2], [0.51, -3], [0.6, -2],
                   [0.7, -2], [0.7, -2], [1, -4]],
            extrapolation="Periodic")
        self.d_t_new = Der()
        connect(self.t_new.y[0], self.d_t_new.u)
