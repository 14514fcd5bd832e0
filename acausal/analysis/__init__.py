"""Analysis of results: validation of a model against measurements (:mod:`.validation`).

Ground layer, like :mod:`acausal.result`: numpy, scipy and matplotlib only.
"""

from .validation import (ErrorStatistics, Flags, HypothesisTest, align_to_flags,
                         average_error_test, common_grid, error_statistics, find_flags,
                         maximum_error_test, plot_error_boxplot, plot_errors, resample, smooth)

__all__ = ["Flags", "ErrorStatistics", "HypothesisTest", "smooth", "find_flags",
           "align_to_flags", "common_grid", "resample", "error_statistics",
           "average_error_test", "maximum_error_test", "plot_errors", "plot_error_boxplot"]
