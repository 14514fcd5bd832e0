"""The solver's errors: a simulation that failed, with the result computed up to the failure;
an integrator call that failed, with the output points it reached."""
from __future__ import annotations

import numpy as np


class SimulationError(Exception):
    """The simulation failed; ``result`` holds what was computed up to the failure."""

    def __init__(self, message, result=None):
        super().__init__(message)
        self.result = result


class IntegrationFailure(RuntimeError):
    """An integrator call failed; ``X`` and ``Z`` (nx x k, nz x k) hold the states and
    algebraic variables at the first k output points, which it reached."""

    def __init__(self, message, X: np.ndarray, Z: np.ndarray):
        super().__init__(message)
        self.X, self.Z = X, Z

    @classmethod
    def from_outputs(cls, message, out_x: np.ndarray, out_z: np.ndarray):
        """From output arrays (points x variables) that were NaN before the call: the
        leading points the integrator wrote."""
        done = np.isfinite(out_x).all(axis=1) & np.isfinite(out_z).all(axis=1)
        k = len(done) if done.all() else int(np.argmin(done))
        return cls(message, out_x[:k].T.copy(), out_z[:k].T.copy())
