"""The figures of a stability study (:mod:`slung_mj.studies.stability`): the root locus, full and zoomed near
Re = 0, and the trend of the least-stable pole.

Each series has its own colour, sampled evenly from one colour map (:func:`series_colours`: as many colours
as series, none repeated, whatever their number); the legends sit outside the axes, below them, so that no
pole is hidden; the modes are named on the curves (each name once where several series' curves lie together).
On the root locus each mode is followed along the sweep (:func:`slung_mj.studies.tracking.track`) and drawn
as a line from its first value (open circle) to its last (filled), complex pairs with their mirror image.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..analysis.modes import least_stable
from .tracking import track

#: the zoom of the root locus near Re = 0: Re from, to [1/s]
ZOOM_RE = (-0.6, 0.4)


def series_colours(n: int) -> list[tuple]:
    """``n`` distinct RGBA colours, evenly spaced along the ``turbo`` colour map (its darkest and lightest ends
    left out, which read badly on white)."""
    import matplotlib

    cmap = matplotlib.colormaps["turbo"]
    return [cmap(x) for x in np.linspace(0.05, 0.9, n)] if n > 1 else [cmap(0.15)]


#: where a mode's name may go from its point [points]: up right first, then below, left, above
_OFFSETS = ((4, 4), (4, -12), (-8, 6), (-8, -12), (4, 14), (4, -22))


def _label_once(ax, items: list[tuple[float, float, str, tuple]], *, close: tuple[float, float] = (0.25, 0.06)
                ) -> list[str]:
    """Write each ``(x, y, text, colour)`` beside its point, unless the same text is already written within
    ``close`` (a fraction of the axes' width, of its height: several series' curves of one mode lie together)
    or no place beside the point (:data:`_OFFSETS`) is clear of the texts already written.  Points outside the
    axes' limits are left out.  Returns the texts written."""
    fig = ax.figure
    renderer = fig.canvas.get_renderer()
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    done: list[tuple[float, float, str]] = []
    boxes = []
    for x, y, text, colour in items:
        if not (np.isfinite(x) and np.isfinite(y) and x0 <= x <= x1 and y0 <= y <= y1):
            continue
        u, v = (x - x0) / (x1 - x0), (y - y0) / (y1 - y0)
        if any(t == text and abs(u - a) < close[0] and abs(v - b) < close[1] for a, b, t in done):
            continue
        for dx, dy in _OFFSETS:
            note = ax.annotate(text, (x, y), xytext=(dx, dy), textcoords="offset points", fontsize=7.5,
                               color="0.1", ha="left" if dx > 0 else "right", zorder=5,
                               bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": colour, "alpha": 0.85})
            box = note.get_window_extent(renderer).expanded(1.05, 1.1)
            if not any(box.overlaps(other) for other in boxes):
                boxes.append(box)
                done.append((u, v, text))
                break
            note.remove()
    return [t for _, _, t in done]


def _wrap(label: str, width: int = 64) -> str:
    """A long series label on two lines or more, so that two legend columns fit the figure's width."""
    import textwrap

    return "\n".join(textwrap.wrap(label, width)) or label


def _branches(series) -> list[tuple[str, np.ndarray]]:
    """(name, poles along the sweep, NaN where the mode is absent) of each mode of ``series`` followed along
    it; the neutral heading and position roots and roots at the origin left out."""
    out = []
    for b in track(series.modes):
        p = np.array([m.eigenvalue if m is not None else np.nan for m in b.modes], dtype=complex)
        if np.nanmax(np.abs(p)) > 1e-5:
            out.append((b.name, p))
    return out


def root_locus(study, path: Path, unit: str) -> Path:
    """Write :func:`root_locus_figure` to ``path`` (PNG)."""
    import matplotlib.pyplot as plt

    fig = root_locus_figure(study, unit)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def least_stable_trend(study, path: Path, unit: str, pendulum_of) -> Path:
    """Write :func:`least_stable_figure` to ``path`` (PNG)."""
    import matplotlib.pyplot as plt

    fig = least_stable_figure(study, unit, pendulum_of)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def root_locus_figure(study, unit: str):
    """The root locus (``root_locus.png``): the poles of every series, full view and zoom (:data:`ZOOM_RE`);
    ``unit`` is the swept key's unit symbol."""
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D

    colours = series_colours(len(study.series))
    fig, axes = plt.subplots(1, 2, figsize=(14, 7.5), layout="constrained")
    labels: list[tuple[float, float, str, tuple]] = []
    zoom_im = [1.0]
    for s, colour in zip(study.series, colours, strict=True):
        for name, p in _branches(s):
            for ax in axes:
                for q in (p, np.conj(p)) if np.nanmax(np.abs(p.imag)) > 1e-9 else (p,):
                    ax.plot(q.real, q.imag, "-", color=colour, lw=1.0, alpha=0.8, zorder=2)
                    ax.plot(q.real[0], q.imag[0], "o", mfc="white", mec=colour, ms=4, zorder=3)
                    ax.plot(q.real[-1], q.imag[-1], "o", color=colour, ms=4, zorder=3)
            end = p[-1] if np.isfinite(p[-1]) else p[np.isfinite(p)][-1]
            labels.append((end.real, abs(end.imag), name, colour))
            if ZOOM_RE[0] < end.real < ZOOM_RE[1]:
                zoom_im.append(float(np.nanmax(np.abs(p.imag))))
    key = study.series[0].key
    for ax, zoom in zip(axes, (False, True), strict=True):
        ax.axvline(0.0, color="k", lw=0.8)
        ax.axhline(0.0, color="k", lw=0.5)
        ax.set_xlabel("Re [1/s]")
        ax.set_ylabel("Im [rad/s]")
        ax.grid(True, alpha=0.3)
        if zoom:
            ax.set_xlim(*ZOOM_RE)
            ax.set_ylim(-0.05, 1.15 * max(zoom_im))
            ax.set_title("zoom near Re = 0")
        else:
            ax.set_title(f"{study.name}: root locus")
        # the zoom names the modes near Re = 0; the full view those outside the zoom, where the real roots of
        # one name lie apart along the axis (the two airframes')
        _label_once(ax, [lb for lb in labels if zoom or not ZOOM_RE[0] < lb[0] < ZOOM_RE[1]],
                    close=(0.25, 0.06) if zoom else (0.05, 0.06))
    handles = [Line2D([], [], color=c, marker="o", ms=4, label=s.label) for s, c in zip(study.series, colours,
                                                                                       strict=True)]
    handles += [Line2D([], [], ls="", marker="o", mfc="white", mec="0.3", label=f"first {key} [{unit}]"),
                Line2D([], [], ls="", marker="o", color="0.3", label=f"last {key} [{unit}]")]
    fig.legend(handles=handles, loc="outside lower center", ncols=2, fontsize=8, frameon=False)
    return fig


def least_stable_figure(study, unit: str, pendulum_of):
    """The least-stable trend (``least_stable.png``): per series the real part of its least-stable pole
    (solid) and of its least-stable pendulum pole (dashed) against the swept value, each curve's mode named
    on it (at its last point, and where another mode becomes the least stable); ``pendulum_of(modes)``
    gives the pendulum modes of one sweep point."""
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D

    colours = series_colours(len(study.series))
    fig, ax = plt.subplots(figsize=(11, 8), layout="constrained")
    labels: list[tuple[float, float, str, tuple]] = []
    for s, colour in zip(study.series, colours, strict=True):
        for ls, picks in (("-", [least_stable(ms) for ms in s.modes]),
                          ("--", [max(pendulum_of(ms), key=lambda m: m.eigenvalue.real, default=None)
                                  for ms in s.modes])):
            re = [m.eigenvalue.real if m is not None else np.nan for m in picks]
            ax.plot(s.values, re, ls, marker="o" if ls == "-" else "s", ms=3.5, color=colour, lw=1.2)
            names = [m.name if m is not None else "" for m in picks]
            # a name at the end, and where another mode takes over along the curve
            for i, name in enumerate(names):
                if name and ((i > 0 and name != names[i - 1]) or i == len(names) - 1):
                    labels.append((s.values[i], re[i], name, colour))
    ax.axhline(0.0, color="k", lw=0.8)
    ax.set_xlabel(f"{study.series[0].key} [{unit}]")
    ax.set_ylabel("max Re [1/s]")
    ax.set_title(f"{study.name}: the least-stable pole of each series")
    ax.grid(True, alpha=0.3)
    ax.margins(x=0.12)  # room at the ends for the names
    # the names at the ends of the curves first: where curves of one mode lie together, their last point
    _label_once(ax, sorted(labels, key=lambda lb: -lb[0]), close=(0.3, 0.05))
    handles = [Line2D([], [], color=c, lw=2, label=_wrap(s.label)) for s, c in zip(study.series, colours,
                                                                                  strict=True)]
    handles += [Line2D([], [], color="0.3", ls="-", marker="o", ms=3.5, label="least-stable pole"),
                Line2D([], [], color="0.3", ls="--", marker="s", ms=3.5, label="least-stable pendulum pole")]
    fig.legend(handles=handles, loc="outside lower center", ncols=2, fontsize=8, frameon=False)
    return fig
