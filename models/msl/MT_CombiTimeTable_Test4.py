"""ModelicaTest.Tables.CombiTimeTable.Test4 (MSL 4.0.0): Akima interpolation
(smoothness ContinuousDerivative); the output and its first and second derivatives."""
from acausal import Experiment, Model, connect
from acausal.library.blocks.continuous import Der
from acausal.library.blocks.sources import CombiTimeTable


class MT_CombiTimeTable_Test4(Model):
    experiment = Experiment(stop_time=1.0, interval=0.0002, tolerance=1e-6)

    def build(self):
        self.t_new = CombiTimeTable(table=[[0.3, 0], [0.4, 1], [0.5, 0], [0.6, -1], [0.7, 0]],
                                    smoothness="ContinuousDerivative")
        self.d_t_new = Der()
        self.d2_t_new = Der()
        connect(self.t_new.y[0], self.d_t_new.u)
        connect(self.d_t_new.y, self.d2_t_new.u)
