"""The stability study's figures: one colour per series with none repeated, the legends outside the axes
(no pole under them), the modes named on the curves."""
from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from slung_mj.analysis.modes import Mode  # noqa: E402
from slung_mj.studies.stability import Series, Study  # noqa: E402
from slung_mj.studies.stability_plots import (  # noqa: E402
    least_stable_figure,
    root_locus_figure,
    series_colours,
)

#: name, eigenvalue at the first value, its change over the sweep, eigenvector (modes are tracked by MAC)
_MODES = [("phugoid", 0.22 + 0.5j, -0.01, 0), ("longitudinal pendulum", -0.02 + 1.8j, -0.1 + 0.1j, 1),
          ("lateral pendulum", -0.05 + 1.9j, -0.15 - 0.05j, 2), ("roll subsidence", -11.0 + 0j, -0.5, 3)]


def _study(n_series: int = 12, n_values: int = 5) -> Study:
    series = []
    for k in range(n_series):
        s = Series(f"series {k}: airframe {k % 2}, sling {10 + 5 * (k // 2 % 2)} ft", "load.mass",
                   list(np.linspace(200.0, 900.0, n_values)))
        for i in range(n_values):
            f = i / (n_values - 1)
            ms = []
            for name, lam, dl, j in _MODES:
                vec = np.zeros(4, complex)
                vec[j] = 1.0
                ev = lam + f * dl + 0.002 * k  # the series close together, as one study's are
                ms.append(Mode(name, ev, -ev.real / abs(ev), abs(ev), {}, vec))
            s.modes.append(ms)
        series.append(s)
    return Study("synthetic", "12 series", series)


def test_series_colours_never_repeat():
    for n in (1, 2, 12, 24, 40):
        cols = series_colours(n)
        assert len(cols) == n and len({tuple(np.round(c, 3)) for c in cols}) == n


def _pendulum(ms):
    return [m for m in ms if "pendulum" in m.name]


def _points_px(ax):
    """Every plotted point of ``ax`` in display pixels."""
    pts = [line.get_transform().transform(line.get_xydata()) for line in ax.get_lines() if len(line.get_xydata())]
    return np.concatenate(pts)


@pytest.mark.parametrize("which", ["root_locus", "least_stable"])
def test_legends_sit_outside_the_axes_and_the_modes_are_named_on_the_curves(which):
    study = _study()
    fig = root_locus_figure(study, "kg") if which == "root_locus" else least_stable_figure(study, "kg", _pendulum)
    try:
        fig.canvas.draw()
        renderer = fig.canvas.get_renderer()
        axes = fig.axes
        assert all(ax.get_legend() is None for ax in axes)
        (legend,) = fig.legends
        box = legend.get_window_extent(renderer)
        for ax in axes:
            assert not box.overlaps(ax.get_window_extent(renderer))
            pts = _points_px(ax)
            inside = (pts[:, 0] >= box.x0) & (pts[:, 0] <= box.x1) & (pts[:, 1] >= box.y0) & (pts[:, 1] <= box.y1)
            assert not inside.any()
        # one legend entry per series (its colour) and the key to the markers or line styles
        assert len(legend.get_texts()) == len(study.series) + 2
        colours = {tuple(np.round(h.get_color(), 3)) for h in legend.legend_handles[:len(study.series)]}
        assert len(colours) == len(study.series)
        names = {t.get_text() for ax in axes for t in ax.texts}
        want = {"phugoid", "longitudinal pendulum"} | ({"lateral pendulum", "roll subsidence"}
                                                       if which == "root_locus" else set())
        assert want <= names, names
        # named once where the curves of one mode lie together, not once per series
        assert sum(t.get_text() == "phugoid" for ax in axes for t in ax.texts) <= 2
        # no two names over one another
        boxes = [t.get_window_extent(renderer) for ax in axes for t in ax.texts]
        assert not any(a.overlaps(b) for i, a in enumerate(boxes) for b in boxes[i + 1:])
    finally:
        plt.close(fig)
