"""The system drawn as a mechanical sketch, like the paper's Fig. 2: artists made once on an
``Axes`` and moved to each new state."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, TypeVar

import numpy as np
import numpy.typing as npt

from ._symbols import hatched_line, spiral, spring_damper
from .params import Params
from .solution import STATE_NAMES

if TYPE_CHECKING:
    from matplotlib.artist import Artist
    from matplotlib.axes import Axes
    from matplotlib.collections import LineCollection
    from matplotlib.lines import Line2D
    from matplotlib.patches import Circle, Patch, Rectangle
    from matplotlib.text import Text

__all__ = ["Layout", "SystemArtist", "bob_positions", "draw_frame", "system_extent"]

Array = npt.NDArray[np.float64]
_P = TypeVar("_P", bound="Patch")
_IX = {name: i for i, name in enumerate(STATE_NAMES)}

_INK = "#222222"
_BLOCK = "#d9d9d9"
_BODY = "#3d6fb4"
_BELT = "#5a5a5a"
_SOURCE = "#7b5ea7"
_BOBS = ("#c0392b", "#1e8c6e")


@dataclass(frozen=True)
class Layout:
    """Drawing sizes [m]: the model has no block or belt size, so they are scaled to the pressing
    bodies' arms ``u = min(l_ix, l_iy)`` (blocks fit between the arms) and the pendulum lengths.
    """

    unit: float
    block_w: float
    block_h: float
    roller_r: float
    belt_t: float
    tick: float
    bob_r: tuple[float, float]
    source_r: tuple[float, float]

    @classmethod
    def of(cls, params: Params) -> Layout:
        """The layout of ``params``."""
        u = min(params.l1x, params.l1y, params.l2x, params.l2y)
        # Bob radius grows as the cube root of the mass (0.4 kg, the paper's value, is nominal).
        bob = [
            0.07 * l0 * min(max((m / 0.4) ** (1 / 3), 0.6), 1.5)
            for l0, m in ((params.l10, params.m1), (params.l20, params.m2))
        ]
        src = (0.055 * params.l10, 0.055 * params.l20)
        return cls(u, 0.72 * u, 0.48 * u, 0.05 * u, 0.12 * u, 0.2 * u, (bob[0], bob[1]), src)


def _add(ax: Axes, patch: _P) -> _P:
    """``ax.add_patch`` keeping the patch's type (matplotlib types the result as ``Patch``)."""
    _add(ax, patch)
    return patch


def _rot(v: Array, angle: float) -> Array:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([c * v[0] - s * v[1], s * v[0] + c * v[1]])


def bob_positions(params: Params, y: npt.ArrayLike) -> Array:
    """Positions [m] of the bobs in the drawing (oscillator 2 shifted by ``L``): shape ``(2, 2)``
    (rows ``m_1``, ``m_2``; columns x, y) for a state of shape ``(16,)``, ``(2, 2, n)`` for
    states of shape ``(16, n)``."""
    ys = np.asarray(y, dtype=float)
    out = []
    for n, origin, l0 in (("1", 0.0, params.l10), ("2", params.L, params.l20)):
        length = l0 + ys[_IX["dx" + n]]
        phi = ys[_IX["phi" + n]]
        xb = origin + ys[_IX["x" + n]] + length * np.sin(phi)
        out.append(np.stack((xb, -length * np.cos(phi))))
    pos: Array = np.stack(out)
    return pos


def system_extent(
    params: Params, points: npt.ArrayLike | None = None
) -> tuple[float, float, float, float]:
    """Axes limits ``(x0, x1, y0, y1)`` [m] that show the whole mechanism, both pendulums at rest
    length in any direction, and every point of ``points`` (shape ``(n, 2)``, e.g. the bobs'
    positions over a run) with a bob's radius around it."""
    lay = Layout.of(params)
    u = lay.unit
    xs = [-params.l1x - 0.16 * u, params.L + params.l2x + 0.16 * u]
    ys = [max(params.l1y, params.l2y) + 0.3 * u]
    for x0, l0, depth in ((0.0, params.l10, params.L1), (params.L, params.l20, params.L2)):
        reach = 1.15 * l0
        xs += [x0 - reach, x0 + reach]
        ys += [reach, -reach, -depth - 0.12 * u]
    if points is not None:
        pts = np.asarray(points, dtype=float).reshape(-1, 2)
        pts = pts[np.all(np.isfinite(pts), axis=1)]
        if pts.size:
            r = max(lay.bob_r)
            xs += [float(pts[:, 0].min()) - r, float(pts[:, 0].max()) + r]
            ys += [float(pts[:, 1].min()) - r, float(pts[:, 1].max()) + r]
    pad = 0.05 * u
    return min(xs) - pad, max(xs) + pad, min(ys) - pad, max(ys) + pad


class SystemArtist:
    """The two oscillators drawn on ``ax``; :meth:`update` moves them to a state.

    Every artist is created once here and later only moved (``set_data``, ``set_xy``, ...), so
    drawing a frame costs one render and no allocation of patches.

    Geometry, per oscillator ``i`` in its own frame (origin at the block's rest position, so
    oscillator 2 is shifted by ``L``; ``y = 0`` is the block's centre and the pendulum pivot):

    * the block ``M_i`` at ``x_i`` on the belt, whose dashes move at ``v_dr``;
    * the pressing body ``B_i``, an L-shaped bar on a fixed pivot ``(-l_ix, l_iy)`` (mirrored for
      oscillator 2: ``(+l_ix, l_iy)``), turned by ``theta_i`` (clockwise for 1, counter-clockwise
      for 2). Its arm of length ``l_iy`` points down to the block's height and pushes it through
      the horizontal element ``k_ix, c_ix`` (end displaced by ``-l_iy theta_i``, mirrored
      ``+l_iy theta_i``, so the element's extension is Eq. (1)'s ``l_1y theta_1 + x_1``, resp.
      ``l_2y theta_2 - x_2``); its arm of length ``l_ix`` reaches over the block and presses it
      down through the vertical element ``k_iy, c_iy`` on a roller (end lowered by
      ``l_ix theta_i``, the compression in ``P_iy``; the roller lets the block slide, as
      ``P_iy`` does not depend on ``x_i``). A spiral at the pivot is the torsion spring
      ``k_i, c_i``;
    * the coupling element ``k, c`` between the blocks;
    * the pendulum element ``k_pi, c_pi`` of length ``l_i0 + dx_i`` at angle ``phi_i``
      (``phi = 0`` hanging down) and the bob ``m_i``; the repelling body at ``(0, -L_i)``.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Where to draw; its limits are set to ``extent``, its aspect to equal and its axis off.
    params : Params
        The parameters (lengths ``l_ix, l_iy, l_i0, L_i, L``, masses, belt velocity).
    extent : (float, float, float, float), optional
        Axes limits ``(x0, x1, y0, y1)`` [m]; default :func:`system_extent` of ``params``.
    trail_points : int
        Length of a full trail, in points: a trail point that many points old is transparent.
    time_digits : int
        Decimals of the time stamp.
    """

    def __init__(
        self,
        ax: Axes,
        params: Params,
        *,
        extent: tuple[float, float, float, float] | None = None,
        trail_points: int = 100,
        time_digits: int = 2,
    ) -> None:
        from matplotlib.collections import LineCollection
        from matplotlib.patches import Circle, Polygon, Rectangle

        self.ax = ax
        self.params = params
        self.layout = lay = Layout.of(params)
        self.trail_points = max(int(trail_points), 2)
        self.time_digits = int(time_digits)
        x0, x1, y0, y1 = extent if extent is not None else system_extent(params)
        u, p = lay.unit, params
        self._origins = (0.0, p.L)
        self._mirror = (1.0, -1.0)
        self._lx = (p.l1x, p.l2x)
        self._ly = (p.l1y, p.l2y)
        self._l0 = (p.l10, p.l20)
        self._pivots = tuple(
            np.array([o - s * lx, ly])
            for o, s, lx, ly in zip(self._origins, self._mirror, self._lx, self._ly, strict=True)
        )
        static: list[Artist] = []

        # The belt: a band between two rollers; its dashes and the rollers' spokes move.
        top = -lay.block_h / 2
        self._belt_y = top - lay.belt_t / 2
        self._belt_x = (x0 + lay.belt_t, x1 - lay.belt_t)
        static.append(
            _add(
                ax,
                Rectangle(
                    (self._belt_x[0], top - lay.belt_t),
                    self._belt_x[1] - self._belt_x[0],
                    lay.belt_t,
                    facecolor=_BELT,
                    edgecolor=_INK,
                    lw=0.8,
                    zorder=1,
                ),
            )
        )
        for xr in self._belt_x:
            static.append(
                _add(
                    ax,
                    Circle((xr, self._belt_y), lay.belt_t / 2, fc="#9a9a9a", ec=_INK, zorder=1.2),
                )
            )
        self._n_ticks = int((self._belt_x[1] - self._belt_x[0]) / lay.tick) + 2
        (self._ticks,) = ax.plot([], [], color="#e6e6e6", lw=1.2, zorder=1.5)
        (self._spokes,) = ax.plot([], [], color=_INK, lw=0.8, zorder=1.5)
        if p.v_dr != 0.0:
            # The belt's velocity: an arrow under the belt, midway between the oscillators.
            sgn = math.copysign(1.0, p.v_dr)
            ya = top - lay.belt_t - 0.14 * u
            xa = p.L / 2 - sgn * 0.3 * u
            static.append(
                ax.annotate(
                    "",
                    xy=(xa + sgn * 0.6 * u, ya),
                    xytext=(xa, ya),
                    arrowprops={"arrowstyle": "->", "color": _INK, "lw": 0.9},
                    zorder=7,
                )
            )
            static.append(
                ax.text(
                    p.L / 2,
                    ya - 0.06 * u,
                    rf"$v_{{dr}} = {p.v_dr:g}$ m/s",
                    ha="center",
                    va="top",
                    fontsize=8,
                    zorder=7,
                )
            )

        # Fixed parts: the pressing bodies' supports and the repelling bodies with their bases.
        for pivot in self._pivots:
            h, w = 0.16 * u, 0.09 * u
            tri = [(pivot[0], pivot[1]), (pivot[0] - w, pivot[1] + h), (pivot[0] + w, pivot[1] + h)]
            static.append(
                _add(ax, Polygon(tri, closed=True, fc="white", ec=_INK, lw=0.8, zorder=2))
            )
            hatch = hatched_line(pivot[0] - 1.5 * w, pivot[0] + 1.5 * w, pivot[1] + h, 0.05 * u)
            static += ax.plot(hatch[:, 0], hatch[:, 1], color=_INK, lw=0.8, zorder=2)
        for o, depth, r in zip(self._origins, (p.L1, p.L2), lay.source_r, strict=True):
            base = hatched_line(o - 2 * r, o + 2 * r, -depth - 1.6 * r, 0.6 * r, up=False)
            static += ax.plot(base[:, 0], base[:, 1], color=_INK, lw=0.8, zorder=2)
            static += ax.plot([o, o], [-depth, -depth - 1.6 * r], color=_INK, lw=1.0, zorder=2)
            static.append(_add(ax, Circle((o, -depth), r, fc=_SOURCE, ec=_INK, zorder=2.2)))

        # Moving parts.
        self._trails: list[LineCollection] = []
        for color in _BOBS:
            lc = LineCollection([], colors=color, linewidths=1.4, zorder=2.5, capstyle="round")
            ax.add_collection(lc)
            self._trails.append(lc)
        self._blocks: list[Rectangle] = []
        self._block_labels: list[Text] = []
        self._bodies: list[Line2D] = []
        self._spirals: list[Line2D] = []
        self._hor: list[Line2D] = []
        self._ver: list[Line2D] = []
        self._rollers: list[Circle] = []
        self._pendulums: list[Line2D] = []
        self._bobs: list[Circle] = []
        self._bob_labels: list[Text] = []
        for i in range(2):
            self._blocks.append(
                _add(
                    ax,
                    Rectangle(
                        (0, 0), lay.block_w, lay.block_h, fc=_BLOCK, ec=_INK, lw=1.0, zorder=3.5
                    ),
                )
            )
            self._block_labels.append(
                ax.text(0, 0, f"$M_{i + 1}$", ha="center", va="center", fontsize=9, zorder=7)
            )
            self._hor += ax.plot([], [], color=_INK, lw=0.9, zorder=3)
            self._ver += ax.plot([], [], color=_INK, lw=0.9, zorder=3)
            self._rollers.append(
                _add(ax, Circle((0, 0), lay.roller_r, fc="white", ec=_INK, lw=0.8, zorder=4))
            )
            self._spirals += ax.plot([], [], color=_INK, lw=0.8, zorder=4.2)
            self._bodies += ax.plot(
                [], [], color=_BODY, lw=5, solid_capstyle="round", solid_joinstyle="round", zorder=4
            )
            pivot = self._pivots[i]
            static += ax.plot(*pivot, "o", ms=4, mfc="white", mec=_INK, mew=0.8, zorder=4.5)
            static.append(
                ax.text(
                    pivot[0] + (0.14 if i == 0 else -0.14) * u,
                    pivot[1] - 0.12 * u,
                    f"$B_{i + 1}$",
                    ha="left" if i == 0 else "right",
                    va="top",
                    fontsize=9,
                    color=_BODY,
                    zorder=7,
                )
            )
            self._pendulums += ax.plot([], [], color=_INK, lw=0.9, zorder=5)
            self._bobs.append(
                _add(ax, Circle((0, 0), lay.bob_r[i], fc=_BOBS[i], ec=_INK, lw=0.8, zorder=6))
            )
            self._bob_labels.append(
                ax.text(0, 0, f"$m_{i + 1}$", ha="center", va="center", fontsize=9, zorder=7)
            )
        (self._coupling,) = ax.plot([], [], color=_INK, lw=0.9, zorder=3)
        (self._pins,) = ax.plot([], [], "o", ms=3, color=_INK, zorder=5.5)
        self._time = ax.text(
            0.5, 0.98, "", transform=ax.transAxes, va="top", ha="center", fontsize=9, zorder=8
        )

        ax.set_xlim(x0, x1)
        ax.set_ylim(y0, y1)
        ax.set_aspect("equal")
        ax.set_axis_off()
        self.dynamic: list[Artist] = [
            self._ticks,
            self._spokes,
            *self._trails,
            *self._blocks,
            *self._block_labels,
            *self._hor,
            *self._ver,
            *self._rollers,
            *self._spirals,
            *self._bodies,
            self._coupling,
            *self._pendulums,
            self._pins,
            *self._bobs,
            *self._bob_labels,
            self._time,
        ]
        #: Every artist of the sketch, fixed ones first.
        self.artists: list[Artist] = [*static, *self.dynamic]

    def update(
        self, y: npt.ArrayLike, t: float, trails: tuple[Array, Array] | None = None
    ) -> list[Artist]:
        """Moves the sketch to state ``y`` (shape ``(16,)``) at time ``t`` [s].

        ``trails`` are the bobs' past positions, each of shape ``(n, 2)``, oldest first; they are
        drawn fading over :attr:`trail_points` points. Returns the artists that changed.
        """
        ys = np.asarray(y, dtype=float)
        lay, p = self.layout, self.params
        bobs = bob_positions(p, ys)
        block_x = [o + ys[_IX[f"x{i + 1}"]] for i, o in enumerate(self._origins)]
        half_w, half_h = lay.block_w / 2, lay.block_h / 2
        pins = []
        for i in range(2):
            s, xb = self._mirror[i], block_x[i]
            theta = float(ys[_IX[f"theta{i + 1}"]])
            turn = -s * theta  # counter-clockwise rotation of the body in the drawing
            pivot = self._pivots[i]
            down = pivot + _rot(np.array([0.0, -self._ly[i]]), turn)
            side = pivot + _rot(np.array([s * self._lx[i], 0.0]), turn)
            self._bodies[i].set_data([down[0], pivot[0], side[0]], [down[1], pivot[1], side[1]])
            self._spirals[i].set_data(*spiral(pivot, 0.03 * lay.unit, 0.09 * lay.unit, 1.5, turn).T)
            face = np.array([xb - s * half_w, down[1]])
            self._hor[i].set_data(
                *spring_damper(down, face, self._lx[i] - half_w, 0.09 * lay.unit, 4).T
            )
            roller = np.array([side[0], half_h + lay.roller_r])
            self._rollers[i].set_center((float(roller[0]), float(roller[1])))
            roller_top = roller + np.array([0.0, lay.roller_r])
            rest_v = self._ly[i] - half_h - 2 * lay.roller_r
            self._ver[i].set_data(*spring_damper(side, roller_top, rest_v, 0.09 * lay.unit, 4).T)
            self._blocks[i].set_xy((xb - half_w, -half_h))
            self._block_labels[i].set_position((xb - 0.5 * half_w, 0.5 * half_h))
            pin = np.array([xb, 0.0])
            pins.append(pin)
            bob = bobs[i]
            self._pendulums[i].set_data(
                *spring_damper(pin, bob, self._l0[i], 0.08 * self._l0[i], 6).T
            )
            self._bobs[i].set_center((float(bob[0]), float(bob[1])))
            # The label sits beyond the bob on the pendulum's line, clear of the spring.
            radial = bob - pin
            radial /= max(math.hypot(float(radial[0]), float(radial[1])), 1e-12)
            label = bob + 2.2 * lay.bob_r[i] * radial
            self._bob_labels[i].set_position((float(label[0]), float(label[1])))
            self._set_trail(i, None if trails is None else trails[i])
        left = np.array([block_x[0] + half_w, 0.0])
        right = np.array([block_x[1] - half_w, 0.0])
        self._coupling.set_data(*spring_damper(left, right, p.L - lay.block_w, 0.1 * lay.unit).T)
        self._pins.set_data([q[0] for q in pins], [q[1] for q in pins])
        self._move_belt(t)
        self._time.set_text(f"t = {t:.{self.time_digits}f} s")
        return self.dynamic

    def _set_trail(self, i: int, points: Array | None) -> None:
        lc = self._trails[i]
        if points is None or len(points) < 2:
            lc.set_segments([])
            return
        pts = np.asarray(points, dtype=float)[-self.trail_points :]
        segments = np.stack((pts[:-1], pts[1:]), axis=1)
        age = np.arange(len(segments))[::-1]  # in points; the newest segment has age 0
        alpha = 0.85 * np.clip(1.0 - age / (self.trail_points - 1), 0.0, 1.0)
        lc.set_segments(list(segments))
        lc.set_alpha(alpha.tolist())

    def _move_belt(self, t: float) -> None:
        lay, v = self.layout, self.params.v_dr
        xa, xb = self._belt_x
        shift = v * t
        # The dashes are material points of the belt: dash k sits at k * tick + v_dr t.
        k = math.ceil((xa - shift) / lay.tick) + np.arange(self._n_ticks)
        xs = k * lay.tick + shift
        long = (k % 4) == 0  # every fourth dash is longer, so fast belts do not alias
        half = np.where(long, 0.36, 0.18) * lay.belt_t
        xs = np.where(xs <= xb, xs, np.nan)
        nan = np.full_like(xs, np.nan)
        y = self._belt_y
        self._ticks.set_data(
            np.column_stack((xs, xs, nan)).ravel(),
            np.column_stack((y - half, y + half, nan)).ravel(),
        )
        # Rollers of radius belt_t / 2 turn clockwise for a belt moving to the right.
        angle = -v * t / (lay.belt_t / 2)
        r = 0.45 * lay.belt_t
        dx, dy = r * math.cos(angle), r * math.sin(angle)
        sx = [xa - dx, xa + dx, np.nan, xb - dx, xb + dx]
        sy = [y - dy, y + dy, np.nan, y - dy, y + dy]
        self._spokes.set_data(sx, sy)


def draw_frame(
    params: Params | None,
    y: npt.ArrayLike,
    t: float = 0.0,
    ax: Axes | None = None,
    *,
    extent: tuple[float, float, float, float] | None = None,
    trails: tuple[Array, Array] | None = None,
) -> list[Artist]:
    """Draws the system in state ``y`` (shape ``(16,)``, :data:`~stickslip.STATE_NAMES` order)
    at time ``t`` [s] on ``ax`` (default the current axes), as one frame of the animation.

    ``extent`` are the axes limits (default: the mechanism and this state's bobs, see
    :func:`system_extent`); ``trails`` the bobs' past positions, each of shape ``(n, 2)``,
    oldest first, drawn fading over their whole length. Returns every artist drawn (a
    :class:`SystemArtist`'s ``artists``).
    """
    params = Params() if params is None else params
    if ax is None:
        import matplotlib.pyplot as plt

        ax = plt.gca()
    if extent is None:
        extent = system_extent(params, bob_positions(params, y))
    n_trail = max(len(trails[0]), len(trails[1])) if trails is not None else 2
    artist = SystemArtist(ax, params, extent=extent, trail_points=n_trail)
    artist.update(y, t, trails)
    return artist.artists
