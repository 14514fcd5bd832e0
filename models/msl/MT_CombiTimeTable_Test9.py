"""ModelicaTest.Tables.CombiTimeTable.Test9 (MSL 4.0.0): linear interpolation of a table
with two jumps (time events at 2.5 and 3); the output and its derivative."""
from acausal import Experiment, Model, connect
from acausal.library.blocks.continuous import Der
from acausal.library.blocks.sources import CombiTimeTable


class MT_CombiTimeTable_Test9(Model):
    experiment = Experiment(stop_time=3.5, interval=0.0007, tolerance=1e-6)

    def build(self):
        self.t_new = CombiTimeTable(table=[[0, 0], [2.5, 0], [2.5, 1], [3, 1], [3, 0]])
        self.d_t_new = Der()
        connect(self.t_new.y[0], self.d_t_new.u)
