"""Shared helpers of the plots/ scripts: read CSV with the header row, save PNG."""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_csv(path):
    """Returns a dict column name -> list of floats (non-numbers become nan)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    cols = {h: [] for h in header}
    for r in body:
        for h, v in zip(header, r):
            try:
                cols[h].append(float(v))
            except ValueError:
                cols[h].append(float("nan"))
    return cols


def save(fig, path):
    """Saves a figure as PNG at a resolution fit for screens and slides."""
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def usage(n, text):
    if len(sys.argv) < n + 1:
        sys.exit("usage: " + sys.argv[0] + " " + text)


def read_xyz(path):
    """Reads the first frame of an agingshear extended XYZ file: a dict with the box (lx, ly,
    offset), time, step, strain, rate and per-disk numpy arrays x, y, radius, vx, vy, g_tot,
    tracer, id (columns the file lacks are zeros)."""
    import numpy as np
    with open(path) as f:
        n = int(f.readline())
        comment = f.readline()
        rows = [f.readline().split() for _ in range(n)]
    lat = [float(v) for v in comment.split('Lattice="')[1].split('"')[0].split()]
    props = comment.split("Properties=")[1].split()[0].split(":")
    col, k = {}, 0
    for i in range(0, len(props), 3):
        col[props[i]] = k
        k += int(props[i + 2])
    out = {"n": n, "lx": lat[0], "offset": lat[3], "ly": lat[4]}
    for key in ("Time", "Step", "Strain", "Rate"):
        v = comment.split(key + "=")[1].split()[0] if key + "=" in comment else "0"
        out[key.lower()] = float(v)
    table = np.array([r[1:] for r in rows], dtype=float) if n else np.zeros((0, k - 1))

    def column(name, offset=0):
        return table[:, col[name] - 1 + offset] if name in col else np.zeros(n)
    out["x"], out["y"] = column("pos"), column("pos", 1)
    out["vx"], out["vy"] = column("velo"), column("velo", 1)
    out["radius"], out["g_tot"] = column("radius"), column("g_tot")
    out["tracer"], out["id"] = column("tracer").astype(int), column("id").astype(int)
    return out


def lever_rule(fc):
    """The lever rule on an aged MD flow curve (columns rate, band_share, band_rate): the points
    with a band (0.05 < share < 0.9), from the thinnest one (the highest rate among those within
    5 % of the smallest share: delta* / L_y) up, are the branch where the band thins as the rate
    falls; gdot_0 the median inner rate of that branch, gdot* = gdot_0 delta* / L_y, below which
    the band cannot thin further. None when the branch has fewer than three points (with two, one
    noisy profile sets gdot_0). Returns dict(gdot0, thinnest, gdot_star, branch = row indices)."""
    band = sorted((i for i in range(len(fc["rate"])) if 0.05 < fc["band_share"][i] < 0.9),
                  key=lambda i: fc["rate"][i])
    if not band:
        return None
    thinnest = min(fc["band_share"][i] for i in band)
    start = max(fc["rate"][i] for i in band if fc["band_share"][i] <= 1.05 * thinnest)
    branch = [i for i in band if fc["rate"][i] >= start]
    if len(branch) < 3:
        return None
    inner = sorted(fc["band_rate"][i] for i in branch)
    mid = len(inner) // 2
    gdot0 = inner[mid] if len(inner) % 2 else 0.5 * (inner[mid - 1] + inner[mid])
    return {"gdot0": gdot0, "thinnest": thinnest, "gdot_star": gdot0 * thinnest, "branch": branch}


def draw_disks(ax, snap, vmax=None, tracers="black", cmap="viridis"):
    """Draws the disks of a read_xyz() snapshot with their true radii, coloured by G_tot on
    [0, vmax] (vmax None: the snapshot's largest), tracers filled with `tracers` (None: coloured
    as the rest); returns the collection (for a colour bar)."""
    import numpy as np
    from matplotlib.collections import EllipseCollection
    d = 2.0 * snap["radius"]
    xy = np.column_stack([snap["x"], snap["y"]])
    coll = EllipseCollection(d, d, np.zeros_like(d), units="xy", offsets=xy,
                             offset_transform=ax.transData, cmap=cmap, linewidths=0)
    coll.set_array(snap["g_tot"])
    top = vmax if vmax else (float(np.max(snap["g_tot"])) if snap["n"] else 1.0)
    coll.set_clim(0.0, top if top > 0 else 1.0)
    ax.add_collection(coll)
    if tracers and snap["n"]:
        t = snap["tracer"] == 1
        if t.any():
            ax.add_collection(EllipseCollection(d[t], d[t], np.zeros(int(t.sum())), units="xy", offsets=xy[t],
                                                offset_transform=ax.transData, facecolors=tracers,
                                                linewidths=0))
    ax.set_xlim(0, snap["lx"])
    ax.set_ylim(0, snap["ly"])
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    return coll
