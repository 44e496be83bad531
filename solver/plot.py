"""Convergence plots: lower and upper bounds at the initial belief against solving time.

matplotlib is imported only when a plot is drawn, and only its object-oriented ``Figure``
(rendered by Agg), so solving never needs a display and no global backend is changed.

Examples
--------
>>> import tempfile, pathlib
>>> from solver.policy.alpha import BoundsHistory
>>> history = BoundsHistory()
>>> for t, lo, up in [(0.0, -20.0, 60.0), (0.5, 15.0, 25.0), (1.0, 19.3, 19.4)]:
...     history.record(t, lo, up)
>>> path = pathlib.Path(tempfile.mkdtemp()) / "tiger.png"
>>> plot_history(history, path, title="tiger: sarsop")
>>> path.read_bytes()[:8] == PNG_SIGNATURE
True
"""

from __future__ import annotations

import os

import numpy as np

from compiler.atomic import atomic_path
from solver.policy.alpha import BoundsHistory

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def plot_history(
    history: BoundsHistory,
    path: str | os.PathLike[str],
    title: str = "bounds at the initial belief",
    *,
    reference: float | None = None,
) -> None:
    """Write a PNG of the lower and upper bounds over time, atomically.

    Parameters
    ----------
    history : BoundsHistory
        ``(seconds, lower, upper)`` points; infinite bounds (no upper bound yet) are left out.
    path : path-like
        The PNG file.
    title : str
        Plot title (e.g. ``"tiger: sarsop"``).
    reference : float, optional
        A known value (e.g. SARSOP's) drawn as a dashed line.

    Raises
    ------
    ValueError
        If the history is empty.
    """
    if len(history) == 0:
        raise ValueError("the bounds history is empty: nothing to plot")
    from matplotlib.figure import Figure  # no pyplot: no global backend, no display

    data = history.as_array()
    seconds, lower, upper = data[:, 0], data[:, 1], data[:, 2]
    has_lower, has_upper = np.isfinite(lower), np.isfinite(upper)
    both = has_lower & has_upper
    figure = Figure(figsize=(7.0, 5.6), dpi=110, layout="constrained")
    bounds, gaps = figure.subplots(2, 1, sharex=True, height_ratios=(3, 2))
    # bounds change in steps: each record holds until the next one
    bounds.step(seconds[has_lower], lower[has_lower], where="post", label="lower bound")
    if has_upper.any():
        bounds.step(seconds[has_upper], upper[has_upper], where="post", label="upper bound")
    if reference is not None:
        bounds.axhline(reference, linestyle="--", color="0.4", linewidth=1, label="reference")
    final_gap = upper[-1] - lower[-1]
    gap_text = f", final gap {final_gap:.3g}" if np.isfinite(final_gap) else ""
    bounds.set_title(f"{title}{gap_text}")
    bounds.set_ylabel("value at b0")
    bounds.grid(True, alpha=0.3)
    bounds.legend(loc="lower right")
    # the gap on a log scale shows the late progress that the bounds' range hides
    positive = both & (upper - lower > 0)
    if positive.any():
        gaps.step(seconds[positive], (upper - lower)[positive], where="post", color="tab:purple")
        gaps.set_yscale("log")
    else:
        message = "no finite upper bound recorded" if not both.any() else "gap closed"
        gaps.text(0.5, 0.5, message, transform=gaps.transAxes, ha="center", color="0.4")
        gaps.set_yticks([])
    gaps.set_ylabel("upper - lower")
    gaps.set_xlabel("seconds")
    gaps.grid(True, which="both", alpha=0.3)
    with atomic_path(path) as tmp, open(tmp, "wb") as handle:
        figure.savefig(handle, format="png")
