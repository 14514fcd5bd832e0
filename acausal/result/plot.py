"""Plots of result variables over time (matplotlib).

When ``output`` is given the figure is drawn with the Agg renderer and saved,
without touching pyplot or the interactive backend (safe on machines without
a display and in parallel test runs).  Without ``output`` the figure is made
through pyplot so ``plt.show()`` or a notebook displays it; matplotlib falls
back to Agg by itself when there is no display.  matplotlib is imported on
the first call, so importing :mod:`acausal.result` stays cheap.
"""

from __future__ import annotations

import os
from typing import TYPE_CHECKING

from .result import Result

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["plot"]


def plot(result_or_path: Result | str | os.PathLike, variables: list[str],
         output: str | os.PathLike | None = None, title: str | None = None, *,
         group_by_unit: bool = True) -> Figure:
    """Plot ``variables`` of a result (or of a CSV/MAT result file) against time.

    With ``group_by_unit`` (default) there is one axes per unit, stacked with
    a shared time axis and the unit as y label (variables without a known
    unit share one axes); otherwise all variables go into one axes.  Every
    axes has a legend.  ``title`` defaults to the model name.  ``output``:
    save the figure there (format from the suffix: .png, .pdf, .svg, ...).
    A run that did not end "ok" says so in the title (status and message).

    Returns the figure.  An unknown variable raises
    :class:`~acausal.result.result.UnknownVariableError` (a KeyError) with
    close matches, before anything is drawn.
    """
    res = result_or_path if isinstance(result_or_path, Result) else Result.read(result_or_path)
    if isinstance(variables, str):
        variables = [variables]
    if not variables:
        raise ValueError("no variables to plot")
    series = [(name, res[name]) for name in variables]      # KeyError before drawing
    units = res.units

    groups: dict[str, list] = {}
    for name, values in series:
        key = units.get(name, "") if group_by_unit else ""
        groups.setdefault(key, []).append((name, values))

    size = (8, 2.0 + 2.2 * len(groups))
    if output is None:
        from matplotlib import pyplot
        fig = pyplot.figure(figsize=size)
    else:
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure
        fig = Figure(figsize=size)
        FigureCanvasAgg(fig)
    axes = fig.subplots(len(groups), 1, sharex=True, squeeze=False)[:, 0]
    for ax, (unit, members) in zip(axes, groups.items()):
        for name, values in members:
            ax.plot(res.time, values, label=name)
        if unit:
            ax.set_ylabel(f"[{unit}]")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best", fontsize="small")
    axes[-1].set_xlabel(f"time [{units.get('time', 's')}]")
    heading = title if title is not None else res.model_name
    if res.status != "ok":
        note = f"{res.status}: {res.message}" if res.message else res.status
        heading = f"{heading} ({note})".strip()
    if heading:
        fig.suptitle(heading)
    fig.tight_layout()
    if output is not None:
        fig.savefig(os.fspath(output))
    return fig
