"""md stop (the paper's aftersh): stop.png: (a) the disks at the stop coloured by G_tot, tracers
black; (b) the stress after the stop against the time since the stop (log), with aging and
with aging frozen (the control, dotted), the aftershocks (aftershocks.csv) marked by arrows.
stop_aftershocks.png: the displacement field of the largest aftershocks (from frames.bin, the
frames before and after each), amplified, only the disks moving more than a threshold.
usage: md_stop.py RUN_DIR"""
import json
import os
import sys

import numpy as np

from common import draw_disks, plt, read_csv, read_xyz, save, usage

usage(1, "RUN_DIR")
run = sys.argv[1]
res = json.load(open(os.path.join(run, "run.json")))["results"]
stop = res["stop_step"]
t = read_csv(os.path.join(run, "trace.csv"))
ev = read_csv(os.path.join(run, "aftershocks.csv"))
ctl = os.path.join(run, "control", "trace.csv")


def rest(d):
    k = [i for i, s in enumerate(d["step"]) if s >= stop]
    t0 = d["t"][k[0]]
    return np.array([d["t"][i] - t0 for i in k]), np.array([d["sigma_xy"][i] for i in k]), t0


fig = plt.figure(figsize=(12, 5.5))
ax = fig.add_subplot(1, 2, 1)
if os.path.exists(os.path.join(run, "stop.xyz")):
    s = read_xyz(os.path.join(run, "stop.xyz"))
    coll = draw_disks(ax, s)
    fig.colorbar(coll, ax=ax, label=r"$G_{tot}$", fraction=0.045)
    ax.set_title("(a) at the stop (strain %.3g): band share %.3g" % (s["strain"], res.get("band_share_at_stop", np.nan)),
                 fontsize=10)
ax = fig.add_subplot(1, 2, 2)
x, y, t0 = rest(t)
ax.plot(np.maximum(x, 1e-2), y, lw=0.8, color="C0", label="aging on (%d aftershocks)" % res["aftershocks"]["events"])
if os.path.exists(ctl):
    xc, yc, _ = rest(read_csv(ctl))
    ax.plot(np.maximum(xc, 1e-2), yc, ":", lw=1.2, color="k",
            label="aging frozen (%d aftershocks)" % res.get("aftershocks_control", {}).get("events", 0))
for ts, ss, af in zip(ev["t_start"], ev["sigma_start"], ev["aftershock"]):
    if not af:
        continue
    ax.annotate("", xy=(max(ts - t0, 1e-2), ss), xytext=(max(ts - t0, 1e-2), ss + 0.1 * (max(y) - min(y) + 1e-9)),
                arrowprops=dict(arrowstyle="->", color="C3", lw=1))
ax.set_xscale("log")
ax.set_xlim(left=1.0)
ax.set_xlabel("time since the stop")
ax.set_ylabel(r"$\sigma$")
ax.legend(fontsize=8)
settle = json.load(open(os.path.join(run, "run.json")))["parameters"]["stop"]["settle_time"]
ax.axvspan(1.0, max(settle, 1.0), color="0.92", lw=0)
ax.set_title("(b) after the stop: drops above %.3g after t = %g\n(shaded: the stop's own relaxation)"
             % (res["aftershocks"].get("threshold", np.nan), settle), fontsize=10)
save(fig, os.path.join(run, "stop.png"))

# (c) the displacement fields of the largest aftershocks
fb = os.path.join(run, "frames.bin")
if not os.path.exists(fb) or not ev["drop"]:
    sys.exit(0)
raw = open(fb, "rb").read()
n = int(np.frombuffer(raw[8:12], dtype="<i4")[0])
fsize = 48 + 8 * n
nf = (len(raw) - 12) // fsize
steps, boxes, xs, ys = [], [], [], []
for k in range(nf):
    o = 12 + k * fsize
    steps.append(int(np.frombuffer(raw[o:o + 8], dtype="<i8")[0]))
    boxes.append(np.frombuffer(raw[o + 8:o + 48], dtype="<f8"))  # time, lx, ly, offset, strain
    xs.append(np.frombuffer(raw[o + 48:o + 48 + 4 * n], dtype="<f4").astype(float))
    ys.append(np.frombuffer(raw[o + 48 + 4 * n:o + fsize], dtype="<f4").astype(float))
steps = np.array(steps)
cand = [k for k in range(len(ev["drop"])) if ev["aftershock"][k]]
order = sorted(cand, key=lambda k: -ev["drop"][k])[:3]
if not order:
    sys.exit(0)
fig, axs = plt.subplots(1, len(order), figsize=(5.2 * len(order), 5.2), squeeze=False)
amp = 8.0
for a, k in zip(axs[0], order):
    b0 = np.searchsorted(steps, ev["step_start"][k], side="right") - 1
    b1 = np.searchsorted(steps, ev["step_end"][k], side="left")
    if b0 < 0 or b1 >= len(steps):
        a.set_visible(False)
        continue
    lx, ly = boxes[b0][1], boxes[b0][2]
    dx = xs[b1] - xs[b0]
    dy = ys[b1] - ys[b0]
    dx -= np.round(dy / ly) * boxes[b1][3]
    dy -= np.round(dy / ly) * ly
    dx -= np.round(dx / lx) * lx
    mag = np.hypot(dx, dy)
    thr = max(5.0 * np.median(mag), np.quantile(mag, 0.9))
    m = mag > thr
    a.quiver(xs[b0][m], ys[b0][m], amp * dx[m], amp * dy[m], angles="xy", scale_units="xy", scale=1.0,
             width=0.003, color="C3")
    a.set_xlim(0, lx)
    a.set_ylim(0, ly)
    a.set_aspect("equal")
    a.set_title("drop %.3g at t = %.4g after the stop\n%d disks moved > %.2g (x%d)" %
                (ev["drop"][k], ev["t_start"][k] - t0, int(m.sum()), thr, int(amp)), fontsize=9)
save(fig, os.path.join(run, "stop_aftershocks.png"))
