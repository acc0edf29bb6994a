"""MD rate maps (the paper's Figs. foto1 / foto2): the local strain rate on the grid, one panel
per strain window, in units of gdot, with a diverging colour map centred on 0 (red: faster than
the row below, blue: slower; white cells had no disk). The title gives the window's strain range,
its snapshots and the uniformity index (participation: 1 for uniform flow).
With --disks DISKS.csv (id,x,y,radius,g_tot,tracer,in_band,in_core: the window's last snapshot), one row
per window: the heat map left and, right, the disks with their true radii coloured by G_tot, the
tracers (the disks on x = L_x/2 when the shear started) in black, as the paper's foto2 / foto3;
ticks on the right edge mark the rows counted as the band: red the sliding rows (in_band), orange
the band's connected core (in_core).

usage: md_ratemap.py WINDOWS.csv OUT.png [--disks DISKS.csv] RATEMAP_0.csv [RATEMAP_1.csv ...]
"""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from common import plt, read_csv, save, usage  # noqa: E402

usage(3, "WINDOWS.csv OUT.png [--disks DISKS.csv] RATEMAP_0.csv [RATEMAP_1.csv ...]")
win = read_csv(sys.argv[1])
rest = sys.argv[3:]
disks = None
if len(rest) >= 2 and rest[0] == "--disks":
    disks = read_csv(rest[1])
    rest = rest[2:]
maps = [read_csv(p) for p in rest]
n = len(maps)
if disks is not None:
    cols, rows = 2, n
else:
    cols = min(n, 4)
    rows = int(math.ceil(n / cols))
fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 4.0 * rows), squeeze=False)


def draw_disks(ax, d, lx, ly):
    """The snapshot's disks, true radii, coloured by G_tot; tracers black; the band's extent."""
    from matplotlib.collections import EllipseCollection
    from matplotlib.colors import Normalize
    g = d["g_tot"]
    gmax = max(g) if g and max(g) > 0 else 1.0
    norm = Normalize(0.0, gmax)
    cmap = plt.get_cmap("viridis")
    colours = [(0.0, 0.0, 0.0, 1.0) if t else cmap(norm(v)) for v, t in zip(g, d["tracer"])]
    diam = [2.0 * r for r in d["radius"]]
    ec = EllipseCollection(diam, diam, [0.0] * len(diam), units="xy", offsets=list(zip(d["x"], d["y"])),
                           offset_transform=ax.transData, linewidths=0, facecolors=colours)
    ax.add_collection(ec)
    ax.set_xlim(0, lx)
    ax.set_ylim(0, ly)
    ax.set_aspect("equal")
    for key, colour, dx in (("in_band", "red", 1.0), ("in_core", "darkorange", 2.2)):
        if key not in d:
            continue
        ys = [y for y, b in zip(d["y"], d[key]) if b]
        if ys:
            ax.plot([lx + dx] * len(ys), ys, ls="none", marker="_", ms=5, color=colour, clip_on=False)
    from matplotlib.cm import ScalarMappable
    fig.colorbar(ScalarMappable(norm=norm, cmap=cmap), ax=ax, fraction=0.046, pad=0.08, label=r"$G_{tot}$")

    def ratio(key):
        if key not in d:
            return float("nan")
        gi = [v for v, b in zip(g, d[key]) if b]
        go = [v for v, b in zip(g, d[key]) if not b]
        return (sum(gi) / len(gi)) / (sum(go) / len(go)) if gi and go and sum(go) > 0 else float("nan")
    ax.set_title("last snapshot: G$_{tot}$, tracers black; mean G$_{tot}$ inside / outside:\n"
                 "sliding rows (red) %.3g, band core (orange) %.3g" % (ratio("in_band"), ratio("in_core")),
                 fontsize=8)
    ax.set_xlabel("x")
    ax.set_ylabel("y")


for k, m in enumerate(maps):
    ax = axes[k][0] if disks is not None else axes[k // cols][k % cols]
    nx = int(max(m["ix"])) + 1
    ny = int(max(m["iy"])) + 1
    grid = [[float("nan")] * nx for _ in range(ny)]
    for ix, iy, r in zip(m["ix"], m["iy"], m["rate_over_gdot"]):
        grid[int(iy)][int(ix)] = r
    finite = sorted(abs(v) for row in grid for v in row if v == v)
    vmax = finite[int(0.98 * (len(finite) - 1))] if finite else 1.0  # the 98th percentile of |r|
    vmax = max(vmax, 1.0)
    lx = max(m["x"]) * nx / (nx - 0.5)
    ly = max(m["y"])
    im = ax.imshow(grid, origin="lower", cmap="RdBu_r", vmin=-vmax, vmax=vmax,
                   extent=(0, lx, 0, ly), interpolation="nearest", aspect="equal")
    fig.colorbar(im, ax=ax, fraction=0.046, pad=0.04, label=r"local rate / $\dot\gamma$")
    ax.set_title("window %.3g: strain %.3g-%.3g\n%d snapshots, uniformity %.2f"
                 % (win["window"][k], win["strain_start"][k], win["strain_end"][k],
                    int(win["snapshots"][k]), win["uniformity"][k]), fontsize=9)
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    if disks is not None:
        draw_disks(axes[k][1], disks, lx, ly)
if disks is None:
    for k in range(n, rows * cols):
        axes[k // cols][k % cols].axis("off")
save(fig, sys.argv[2])
