"""Writes animation_frame.png: one frame of the animation (the paper's Section 2 case, t = 2.4 s),
drawn with ``stickslip.animation.draw_frame`` and the bobs' trails of the 2 s before."""

from pathlib import Path

import numpy as np
import stickslip as ss
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from stickslip.animation import draw_frame
from stickslip.drawing import bob_positions, system_extent

T, TRAIL = 2.4, 2.0

sol = ss.simulate(None, (0.0, T), dense_output=True)
assert sol.sol is not None
bobs = bob_positions(sol.params, sol.sol(np.linspace(T - TRAIL, T, 201)))
trails = (bobs[0].T, bobs[1].T)
extent = system_extent(sol.params, np.concatenate(trails))
aspect = (extent[3] - extent[2]) / (extent[1] - extent[0])
fig = Figure(figsize=(8, 8 * aspect), dpi=100)
FigureCanvasAgg(fig)
draw_frame(sol.params, sol.sol(T), T, fig.add_axes((0, 0, 1, 1)), extent=extent, trails=trails)
out = Path(__file__).with_name("animation_frame.png")
fig.savefig(out)
print(out, out.stat().st_size, "bytes")
