"""plot(): files are written, axes follow the unit groups, unknown names fail early."""

import numpy as np
import pytest

from acausal.result import Result, plot


def _result(**kw):
    t = np.linspace(0, 1, 21)
    return Result(t, ["J.phi", "J.w", "R.v"], np.column_stack([t, 2 * t, np.sin(t)]),
                  units={"J.phi": "rad", "J.w": "rad/s"}, model_name="Demo", **kw)


def test_png_with_one_axes_per_unit(tmp_path):
    out = tmp_path / "p.png"
    fig = plot(_result(), ["J.phi", "J.w", "R.v"], output=out)
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    axes = fig.get_axes()
    assert [ax.get_ylabel() for ax in axes] == ["[rad]", "[rad/s]", ""]
    assert [[line.get_label() for line in ax.get_lines()] for ax in axes] == \
        [["J.phi"], ["J.w"], ["R.v"]]
    assert axes[-1].get_xlabel() == "time [s]"
    assert fig._suptitle.get_text() == "Demo"
    np.testing.assert_array_equal(axes[1].get_lines()[0].get_ydata(), 2 * np.linspace(0, 1, 21))


def test_all_in_one_axes_from_a_file(tmp_path):
    _result().to_mat(tmp_path / "r.mat")
    out = tmp_path / "p.svg"
    fig = plot(tmp_path / "r.mat", ["J.phi", "R.v"], output=out, title="Mine",
               group_by_unit=False)
    assert out.read_text().lstrip().startswith("<?xml")
    (ax,) = fig.get_axes()
    assert [line.get_label() for line in ax.get_lines()] == ["J.phi", "R.v"]
    assert fig._suptitle.get_text() == "Mine"


def test_failed_run_is_marked_in_the_title(tmp_path):
    fig = plot(_result(status="failed", message="IDAS error"), ["J.w"], output=tmp_path / "f.png")
    assert fig._suptitle.get_text() == "Demo (failed: IDAS error)"


def test_without_output_returns_a_pyplot_figure():
    from matplotlib import pyplot
    fig = plot(_result(), "J.w")
    try:
        assert pyplot.fignum_exists(fig.number) and len(fig.get_axes()) == 1
    finally:
        pyplot.close(fig)


def test_unknown_variable_raises_before_drawing(tmp_path):
    out = tmp_path / "none.png"
    with pytest.raises(KeyError, match="close matches: J.w"):
        plot(_result(), ["J.phi", "J.ww"], output=out)
    assert not out.exists()
    with pytest.raises(ValueError, match="no variables"):
        plot(_result(), [], output=out)
