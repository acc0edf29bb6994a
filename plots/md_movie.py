"""The frames of `agingshear md movie`: each snapshot's disks drawn with their true radii,
coloured by G_tot on one fixed scale (0 .. COLOR_MAX) for the whole movie, with a colour bar;
tracer disks in black (as the paper draws them); strain, time and rate written on each frame.
One figure, one EllipseCollection updated frame by frame (offsets and colours), saved at a fixed,
even pixel size so that ffmpeg can encode yuv420p.

usage: md_movie.py FRAMES.csv OUT_DIR COLOR_MAX WIDTH_PX SNAP_0.xyz [SNAP_1.xyz ...]
writes OUT_DIR/frame_00000.png, frame_00001.png, ... (one per snapshot, in order)
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from common import plt, read_csv, read_xyz, usage  # noqa: E402
from matplotlib.collections import EllipseCollection  # noqa: E402
from matplotlib.colors import Normalize  # noqa: E402
from matplotlib.cm import ScalarMappable  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402

usage(5, "FRAMES.csv OUT_DIR COLOR_MAX WIDTH_PX SNAP_0.xyz [SNAP_1.xyz ...]")
frames = read_csv(sys.argv[1])
out_dir, cmax, width = sys.argv[2], float(sys.argv[3]), int(sys.argv[4])
snaps = sys.argv[5:]

dpi = 100
margin = 1.5  # disk diameters around the box, as in md_snapshot.py
lx = max(frames["lx"])
ly = max(frames["ly"])  # the box breathes under the barostat: the largest L_y fits every frame
width += width % 2
ax_w = 0.80 * width  # pixels of the axes; the colour bar and labels take the rest
ax_h = ax_w * (ly + 2 * margin) / (lx + 2 * margin)
top, bottom = 46, 16
height = int(round(ax_h + top + bottom))
height += height % 2
fig = plt.figure(figsize=(width / dpi, height / dpi), dpi=dpi)
ax = fig.add_axes([0.03, bottom / height, 0.80, ax_h / height])
ax.set_xlim(-margin, lx + margin)
ax.set_ylim(-margin, ly + margin)
ax.set_aspect("equal", adjustable="box")
ax.set_xticks([])
ax.set_yticks([])
for side in ax.spines.values():
    side.set_visible(False)
cmap = plt.get_cmap("viridis")
norm = Normalize(0.0, cmax)
cax = fig.add_axes([0.86, bottom / height + 0.1 * ax_h / height, 0.025, 0.8 * ax_h / height])
fig.colorbar(ScalarMappable(norm=norm, cmap=cmap), cax=cax, label=r"$G_{tot}$")
title = fig.text(0.03, 1.0 - 12 / height, "", ha="left", va="top", fontsize=12)
box = Rectangle((0, 0), lx, ly, fill=False, lw=0.8, color="k")
ax.add_patch(box)
coll = None
n_prev = -1

for k, path in enumerate(snaps):
    s = read_xyz(path)
    x, y = s["x"], s["y"]
    # Wrap into the box (an image above is shifted by the Lees-Edwards offset).
    sy = np.floor(y / s["ly"])
    y = y - sy * s["ly"]
    x = np.mod(x - sy * s["offset"], s["lx"])
    xy = np.column_stack([x, y])
    colours = cmap(norm(s["g_tot"]))
    colours[s["tracer"] != 0] = (0.0, 0.0, 0.0, 1.0)
    if coll is None or len(x) != n_prev:
        if coll is not None:
            coll.remove()
        d = 2.0 * s["radius"]
        coll = EllipseCollection(d, d, np.zeros_like(d), units="xy", offsets=xy,
                                 offset_transform=ax.transData, linewidths=0)
        ax.add_collection(coll)
        n_prev = len(x)
    coll.set_offsets(xy)
    coll.set_facecolors(colours)
    box.set_height(s["ly"])
    title.set_text("strain %.3f    t = %.1f    rate %.3g    N = %d    mean G$_{tot}$ %.3f"
                   % (s["strain"], s["time"], s["rate"], len(x), float(np.mean(s["g_tot"]))))
    fig.savefig(os.path.join(out_dir, "frame_%05d.png" % k), dpi=dpi)
plt.close(fig)
