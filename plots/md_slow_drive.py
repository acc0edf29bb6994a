"""md heal / md stickslip: a band made at one rate, then a slow drive (the paper's foto3_tanh and
foto3).
heal:      (a) the band share (localisation index: 1 uniform, the band's share of L_y otherwise)
           and the G_tot ratio band / rest per window against strain; (b) G_tot snapshots from
           the drive's start (start.xyz) through the drive, tracers black.
stickslip: (a) the stress of the drive with the catalogued drops (events.csv); (b) the band
           share per window; (c) the disks before and after the largest drop, tracers black
           (slip in the band, elastic rebound outside); (d) the mean x displacement per row
           across that drop.
usage: md_slow_drive.py RUN_DIR heal|stickslip"""
import glob
import json
import math
import os
import sys

import numpy as np

from common import draw_disks, plt, read_csv, read_xyz, save, usage

usage(2, "RUN_DIR heal|stickslip")
run, mode = sys.argv[1], sys.argv[2]
res = json.load(open(os.path.join(run, "run.json")))["results"]
w = read_csv(os.path.join(run, "windows.csv"))
drive_start = res.get("drive_start_step", 0)
snaps = sorted(glob.glob(os.path.join(run, "snap_*.xyz")))
snap_steps = [int(os.path.basename(s)[5:-4]) for s in snaps]


def share_panel(ax):
    mid = [(a + b) / 2 for a, b in zip(w["strain_start"], w["strain_end"])]
    band = [m for m, d in zip(mid, w["drive"]) if d == 0]
    ax.plot(mid, w["band_share"], "o-", ms=3, color="C0", label="band share of the window")
    if "band_share_cumulative" in w:
        ax.plot(mid, w["band_share_cumulative"], "-", lw=1.5, color="C2", label="accumulated since the stage's start")
    if band:
        ax.axvspan(min(w["strain_start"]), max(s for s, d in zip(w["strain_end"], w["drive"]) if d == 0),
                   color="0.9", lw=0, label="band made at %g" % w["rate"][0])
    ax.set_ylim(0, 1.05)
    ax.set_xlabel(r"strain $\gamma$")
    ax.set_ylabel("band share (1: uniform)")
    a2 = ax.twinx()
    a2.plot(mid, w["g_ratio"], "s--", ms=2.5, color="C3", lw=0.8)
    a2.set_ylabel(r"$G_{tot}$ band / rest", color="C3")
    ax.legend(fontsize=8, loc="lower left")


if mode == "heal":
    picks = [os.path.join(run, "start.xyz")] if os.path.exists(os.path.join(run, "start.xyz")) else []
    later = [s for s, k in zip(snaps, snap_steps) if k > drive_start]
    if later:
        idx = np.unique(np.linspace(0, len(later) - 1, min(5, len(later))).round().astype(int))
        picks += [later[i] for i in idx]
    frames = [read_xyz(p) for p in picks]
    vmax = max([float(np.max(f["g_tot"])) for f in frames] + [1e-9])
    ncol = 3
    nrow = 1 + max(1, math.ceil(len(frames) / ncol))
    fig = plt.figure(figsize=(10, 3.4 * nrow))
    share_panel(fig.add_subplot(nrow, 1, 1))
    coll = None
    for i, f in enumerate(frames):
        ax = fig.add_subplot(nrow, ncol, ncol + 1 + i)
        coll = draw_disks(ax, f, vmax)
        ax.set_title("strain %.3g (drive %+.3g)" % (f["strain"], f["strain"] - frames[0]["strain"]), fontsize=9)
    if coll is not None:
        fig.colorbar(coll, ax=fig.axes[1:], label=r"$G_{tot}$", fraction=0.02)
    fig.suptitle("md heal: band share %.3g at the drive's start, %.3g at its end" %
                 (res.get("band_share_drive_first", float("nan")), res.get("band_share_drive_last", float("nan"))))
    fig.savefig(os.path.join(run, "heal.png"), dpi=110)
    sys.exit(0)

# stickslip
t = read_csv(os.path.join(run, "trace.csv"))
ev = read_csv(os.path.join(run, "events.csv")) if os.path.exists(os.path.join(run, "events.csv")) else None
fig = plt.figure(figsize=(11, 10))
ax = fig.add_subplot(3, 2, (1, 2))
keep = [i for i, s in enumerate(t["step"]) if s >= drive_start]
strain = [t["strain"][i] for i in keep]
ax.plot(strain, [t["sigma_xy"][i] for i in keep], lw=0.6, color="C0")
big = None
if ev and ev["drop"]:
    s_of = dict(zip(t["step"], t["strain"]))
    for a, b, d, tr in zip(ev["step_start"], ev["step_end"], ev["drop"], ev["transient"]):
        if a in s_of and b in s_of:
            ax.axvspan(s_of[a], s_of[b], color="0.7" if tr else "C3", alpha=0.3, lw=0)
    cand = [k for k in range(len(ev["drop"])) if not ev["transient"][k]]
    if cand:
        k = max(cand, key=lambda j: ev["drop"][j])
        big = (ev["step_start"][k], ev["step_end"][k], ev["drop"][k])
ax.set_xlabel(r"strain $\gamma$")
ax.set_ylabel(r"$\sigma$")
ax.set_title("(a) the drive at %g: %d drops above %.3g (largest %.3g; grey: the relaxation after the step down)" %
             (w["rate"][-1], res.get("events", 0), res.get("drop_threshold", float("nan")),
              res.get("largest_drop", float("nan"))), fontsize=10)
share_panel(fig.add_subplot(3, 2, (3, 4)))
if big and snaps:
    before = [s for s, k in zip(snaps, snap_steps) if k <= big[0]]
    after = [s for s, k in zip(snaps, snap_steps) if k >= big[1]]
    if before and after:
        a, b = read_xyz(before[-1]), read_xyz(after[0])
        ax = fig.add_subplot(3, 2, 5)
        draw_disks(ax, b, tracers=None)
        ia, ib = np.argsort(a["id"]), np.argsort(b["id"])
        ta = a["tracer"][ia] == 1
        ax.plot(a["x"][ia][ta], a["y"][ia][ta], ".", ms=2.5, color="0.6", label="before")
        ax.plot(b["x"][ib][ta], b["y"][ib][ta], ".", ms=2.5, color="k", label="after")
        ax.legend(fontsize=7, loc="upper right")
        ax.set_title("(c) tracers before (grey, strain %.4g) and after (black, %.4g)" % (a["strain"], b["strain"]),
                     fontsize=9)
        ax = fig.add_subplot(3, 2, 6)
        dx = b["x"][ib] - a["x"][ia]
        dy = b["y"][ib] - a["y"][ia]
        # minimum image across the Lees-Edwards boundary and along x
        jump = np.round(dy / a["ly"])
        dx = dx - jump * b["offset"]
        dx = dx - np.round(dx / a["lx"]) * a["lx"]
        affine = (b["strain"] - a["strain"]) * (a["y"][ia] - a["ly"] / 2)
        rows = 50
        k = np.clip((a["y"][ia] / a["ly"] * rows).astype(int), 0, rows - 1)
        prof = np.array([np.mean((dx - affine)[k == r]) if np.any(k == r) else np.nan for r in range(rows)])
        ax.plot(prof, (np.arange(rows) + 0.5) / rows, "o-", ms=3)
        ax.axvline(0, color="0.5", lw=0.8)
        ax.set_xlabel(r"mean $\Delta x$ minus the affine part, per row")
        ax.set_ylabel(r"$y / L_y$")
        ax.set_title("(d) across the largest drop (%.3g)" % big[2], fontsize=9)
save(fig, os.path.join(run, "stickslip.png"))
