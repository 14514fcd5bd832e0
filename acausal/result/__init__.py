"""Results layer: simulation results, their files, comparison and plots.

The ground layer of acausal: it depends on numpy, scipy and matplotlib only,
never on the rest of the package.

* :class:`Result` - trajectories and parameters of one run; CSV (MSL
  reference layout) and Dymola/OpenModelica MAT files (``Result.read``,
  ``result.write``), regex filters, interpolation.
* :func:`compare` / :class:`ComparisonReport` - MSL-style tube comparison
  against a reference.
* :func:`plot` - matplotlib plots of chosen variables.
* :func:`read_mat4` / :func:`write_mat4` - the MATLAB v4 container underneath
  (also used for CombiTimeTable files), with :func:`mat4_strings` and
  :func:`mat4_text` for text matrices.
"""

from .compare import ComparisonReport, MissingSignalError, SignalComparison, compare
from .mat4 import Mat4Error, mat4_strings, mat4_text, read_mat4, write_mat4
from .plot import plot
from .result import Result, ResultFileError, UnknownVariableError

__all__ = ["Result", "ResultFileError", "UnknownVariableError",
           "compare", "ComparisonReport", "SignalComparison", "MissingSignalError",
           "plot", "read_mat4", "write_mat4", "mat4_strings", "mat4_text", "Mat4Error"]
