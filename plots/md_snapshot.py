"""MD snapshot: disks drawn as circles with their true radii, coloured by G_tot (the mean G over
the disks each one touches); tracers outlined. Reads the extended XYZ of agingshear.
usage: md_snapshot.py snapshot.xyz out.png"""
import sys

from matplotlib.collections import PatchCollection
from matplotlib.patches import Circle, Rectangle

from common import plt, save, usage

usage(2, "snapshot.xyz out.png")
with open(sys.argv[1]) as f:
    n = int(f.readline())
    comment = f.readline()
    rows = [f.readline().split() for _ in range(n)]
lat = [float(v) for v in comment.split('Lattice="')[1].split('"')[0].split()]
lx, offset, ly = lat[0], lat[3], lat[4]
props = comment.split("Properties=")[1].split()[0].split(":")
col, k = {}, 0
for i in range(0, len(props), 3):
    col[props[i]] = k
    k += int(props[i + 2])
x = [float(r[col["pos"]]) for r in rows]
y = [float(r[col["pos"] + 1]) for r in rows]
rad = [float(r[col["radius"]]) for r in rows]
g = [float(r[col["g_tot"]]) for r in rows] if "g_tot" in col else [0.0] * n
tr = [int(r[col["tracer"]]) for r in rows] if "tracer" in col else [0] * n
time = comment.split("Strain=")[1].split()[0] if "Strain=" in comment else "?"

size = 7.0 if lx >= ly else 7.0 * lx / ly
fig, ax = plt.subplots(figsize=(size + 1.2, size * ly / lx))
patches = [Circle((xi, yi), ri) for xi, yi, ri in zip(x, y, rad)]
pc = PatchCollection(patches, cmap="viridis", linewidths=0)
pc.set_array(g)
gmax = max(g) if max(g) > 0 else 1.0
pc.set_clim(0.0, gmax)
ax.add_collection(pc)
tp = [Circle((xi, yi), ri) for xi, yi, ri, t in zip(x, y, rad, tr) if t]
if tp:
    ax.add_collection(PatchCollection(tp, facecolor="none", edgecolor="red", linewidths=0.6))
ax.add_patch(Rectangle((0, 0), lx, ly, fill=False, lw=0.8, color="k"))
ax.set_xlim(-1.5, lx + 1.5)
ax.set_ylim(-1.5, ly + 1.5)
ax.set_aspect("equal")
fig.colorbar(pc, ax=ax, label=r"$G_{tot}$", fraction=0.04)
ax.set_title(f"{n} disks, strain {float(time):.3g}, offset {offset:.3g}" if time != "?" else f"{n} disks")
save(fig, sys.argv[2])
