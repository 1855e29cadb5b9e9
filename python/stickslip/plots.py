"""Plots of a :class:`~stickslip.Solution`: each function draws on an optional ``ax`` and returns
its artists; none of them integrates (matplotlib's recommended signature)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from .solution import Solution

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.lines import Line2D

__all__ = ["plot_angles", "plot_trajectories"]


def _axes(ax: Axes | None) -> Axes:
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt

    return plt.gca()


def plot_angles(sol: Solution, *, ax: Axes | None = None, **kwargs: Any) -> list[Line2D]:
    """Time histories of the pendulum angles ``phi_1(t)``, ``phi_2(t)`` (the paper's Figs. 5-13).

    Parameters
    ----------
    sol : Solution
        A finished (or partial) run.
    ax : matplotlib.axes.Axes, optional
        Where to draw; default the current axes.
    **kwargs
        Passed to ``Axes.plot`` for both lines.

    Returns
    -------
    list of Line2D
        The two lines, ``phi_1`` first.
    """
    ax = _axes(ax)
    lines = [
        *ax.plot(sol.t, sol["phi1"], label=r"$\varphi_1(t)$", **kwargs),
        *ax.plot(sol.t, sol["phi2"], label=r"$\varphi_2(t)$", **kwargs),
    ]
    ax.set_xlabel("t [s]")
    ax.set_ylabel(r"$\varphi_i$ [rad]")
    ax.legend(loc="best")
    return lines


def plot_trajectories(sol: Solution, *, ax: Axes | None = None, **kwargs: Any) -> list[Line2D]:
    """Trajectories of the bobs ``m_i`` in the x-y plane, each in its oscillator's frame (the
    repelling body at ``(0, -L_i)``), as in the paper's Figs. 5-10.

    Returns the two trajectory lines and the two start markers.
    """
    ax = _axes(ax)
    artists: list[Line2D] = []
    for i in (1, 2):
        x, y = sol[f"xp{i}"], sol[f"yp{i}"]
        (line,) = ax.plot(x, y, label=f"bob $m_{i}$", **kwargs)
        (start,) = ax.plot(x[:1], y[:1], "o", color=line.get_color(), ms=4)
        artists += [line, start]
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend(loc="best")
    return artists
