"""Convergence plots are real PNG files, also with missing upper bounds."""

from __future__ import annotations

import numpy as np
import pytest

from solver.plot import PNG_SIGNATURE, plot_history
from solver.policy.alpha import BoundsHistory


def _history(upper_inf: bool = False) -> BoundsHistory:
    history = BoundsHistory()
    for i, t in enumerate(np.linspace(0.0, 2.0, 12)):
        lower = 19.37 - 40 * 0.5**i
        upper = float("inf") if upper_inf else 19.38 + 60 * 0.5**i
        history.record(t, lower, upper)
    return history


def _image(path):
    from matplotlib.image import imread

    return imread(path)


@pytest.mark.parametrize("upper_inf", [False, True])
def test_writes_a_png(tmp_path, upper_inf):
    path = tmp_path / "plots" / "tiger.png"
    plot_history(_history(upper_inf), path, title="tiger: sarsop", reference=19.3711)
    data = path.read_bytes()
    assert data[:8] == PNG_SIGNATURE and len(data) > 5_000
    height, width, _ = _image(path).shape
    assert (width, height) == (770, 616)  # 7 x 5.6 inches at 110 dpi
    assert sorted(p.name for p in path.parent.iterdir()) == ["tiger.png"]  # no temp file left


def test_the_picture_is_not_blank(tmp_path):
    path = tmp_path / "p.png"
    plot_history(_history(), path)
    pixels = _image(path)[..., :3]
    assert len(np.unique(pixels.reshape(-1, 3), axis=0)) > 20


def test_empty_history_is_refused(tmp_path):
    with pytest.raises(ValueError, match="empty"):
        plot_history(BoundsHistory(), tmp_path / "x.png")
    assert not (tmp_path / "x.png").exists()
