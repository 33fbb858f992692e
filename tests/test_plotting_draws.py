"""pipeline.core.plotting.save draws a figure only when something changed since its last draw
(matplotlib's stale flag): fewer draws, the same pixels for figures without a layout engine,
including a 3-D figure whose axis labels the repair moves (a plain attribute, marked by hand)."""
import matplotlib.figure
import matplotlib.pyplot as plt
import numpy as np
import pytest

import pipeline.core.plotting as plotting


def _crowded_2d():
    fig, ax = plt.subplots(figsize=(3, 2.5))
    x = np.linspace(0, 1e5, 50)
    ax.plot(x, np.sin(x / 1e4), label="a long legend label over the data")
    ax.legend(loc="center")
    ax.set_xticks(np.linspace(0, 1e5, 25))  # crowded ticks: the repair thins them
    ax.set_xlabel("x [mm]")
    return fig


def _labelled_3d():
    fig = plt.figure(figsize=(3.2, 3.0))
    ax = fig.add_subplot(projection="3d")
    ax.plot([0, 1], [0, 1], [0, 1])
    ax.set_xlabel("x along the row [m]"); ax.set_ylabel("y across [m]"); ax.set_zlabel("z [m]")
    ax.set_xticks(np.linspace(0, 1, 11))
    return fig


@pytest.mark.parametrize("make", [_crowded_2d, _labelled_3d])
def test_skipped_draws_save_the_same_pixels(make, tmp_path, monkeypatch):
    draws = []
    real = matplotlib.figure.Figure.draw

    def counted(self, renderer):
        draws.append(1)
        return real(self, renderer)

    monkeypatch.setattr(matplotlib.figure.Figure, "draw", counted)
    plotting.save(make(), tmp_path / "skip.png")
    fewer = len(draws)
    draws.clear()
    monkeypatch.setattr(plotting, "_draw", lambda fig: fig.canvas.draw())  # every draw, as before
    plotting.save(make(), tmp_path / "all.png")
    assert (tmp_path / "skip.png").read_bytes() == (tmp_path / "all.png").read_bytes()
    assert fewer < len(draws)


def test_a_changed_figure_is_drawn_again():
    fig = _crowded_2d()
    plotting._draw(fig)
    assert not fig.stale
    fig.axes[0].set_title("changed")
    assert fig.stale
    plotting._draw(fig)
    assert not fig.stale
    plt.close(fig)
