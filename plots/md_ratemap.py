"""MD rate maps (the paper's Figs. foto1 / foto2): the local strain rate on the grid, one panel
per strain window, in units of gdot, with a diverging colour map centred on 0 (red: faster than
the row below, blue: slower; white cells had no disk). The title gives the window's strain range,
its snapshots and the uniformity index (participation: 1 for uniform flow).

usage: md_ratemap.py WINDOWS.csv OUT.png RATEMAP_0.csv [RATEMAP_1.csv ...]
"""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from common import plt, read_csv, save, usage  # noqa: E402

usage(3, "WINDOWS.csv OUT.png RATEMAP_0.csv [RATEMAP_1.csv ...]")
win = read_csv(sys.argv[1])
maps = [read_csv(p) for p in sys.argv[3:]]
n = len(maps)
cols = min(n, 4)
rows = int(math.ceil(n / cols))
fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 4.0 * rows), squeeze=False)
for k, m in enumerate(maps):
    ax = axes[k // cols][k % cols]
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
for k in range(n, rows * cols):
    axes[k // cols][k % cols].axis("off")
save(fig, sys.argv[2])
