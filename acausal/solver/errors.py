"""The solver's error: a simulation that failed, with the result computed up to the failure."""
from __future__ import annotations


class SimulationError(Exception):
    """The simulation failed; ``result`` holds what was computed up to the failure."""

    def __init__(self, message, result=None):
        super().__init__(message)
        self.result = result
