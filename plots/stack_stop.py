"""stack_stop.py DIR: the stop-driving protocol -- stress after the stop with aging on and frozen,
the slip-rate heat maps after the stop, and the aftershocks (abrupt stress drops: times, sizes, and
their rate per logarithmic time bin)."""
import os
import sys

import numpy as np

from common import plt, read_csv, save, usage

usage(1, "DIR")
d = sys.argv[1]
fig, ax = plt.subplots(3, 2, figsize=(12, 10.5))
axm = ax[1, 0].twinx()
events = {}
for tag, color in (("aging", "C0"), ("frozen", "C1")):
    tr = read_csv(os.path.join(d, f"stop_trace_{tag}.csv"))
    ev = read_csv(os.path.join(d, f"aftershocks_{tag}.csv"))
    events[tag] = ev
    n = len(ev["t_start"]) if ev["t_start"] else 0
    ax[0, 0].plot(tr["t"], tr["sigma"], color=color, lw=1.0,
                  label=f"aging {'on' if tag == 'aging' else 'frozen at the stop'}: {n} aftershocks")
    ax[1, 0].plot(tr["t"], np.maximum(tr["max_rate"], 1e-12), color=color, lw=0.8)
    if "margin" in tr:
        axm.plot(tr["t"], tr["margin"], color=color, lw=1.2, ls="--")
    if n:
        ax[0, 0].plot(ev["t_start"], ev["sigma_start"], "v", color="C3" if tag == "aging" else color, ms=6)
ax[0, 0].set_xscale("symlog", linthresh=10)
ax[0, 0].set_xlabel("time since the stop")
ax[0, 0].set_ylabel("sigma (drive held)")
ax[0, 0].set_title("held stress; triangles: aftershocks (abrupt drops)", fontsize=9)
ax[0, 0].legend(fontsize=8, loc="best")
ax[0, 0].grid(alpha=0.3)
ax[1, 0].set_xscale("symlog", linthresh=10)
ax[1, 0].set_yscale("log")
ax[1, 0].set_xlabel("time since the stop")
ax[1, 0].set_ylabel("largest slip rate (solid)")
axm.axhline(1.0, color="k", lw=0.6, ls=":")
axm.set_ylabel("static margin (dashed)")
ax[1, 0].grid(alpha=0.3)
for k, tag in enumerate(("aging", "frozen")):
    p = read_csv(os.path.join(d, f"stop_profile_{tag}.csv"))
    t = np.array(p["t"])
    layer = np.array(p["layer"]).astype(int)
    times = np.unique(t)
    prof = np.zeros((layer.max() + 1, len(times)))
    prof[layer, np.searchsorted(times, t)] = np.abs(p["rate"])
    a = ax[k, 1]
    im = a.imshow(np.log10(np.maximum(prof, 1e-8)), aspect="auto", origin="lower", cmap="magma", vmin=-8, vmax=0,
                  extent=[0, times[-1], -0.5, prof.shape[0] - 0.5], interpolation="nearest")
    a.set_title(f"log10 |slip rate| after the stop (frame means), aging {'on' if tag == 'aging' else 'frozen'}",
                fontsize=9)
    a.set_ylabel("layer")
    a.set_xlabel("time since the stop")
    fig.colorbar(im, ax=a)
ev = events["aging"]
tr = read_csv(os.path.join(d, "stop_trace_aging.csv"))
t_end = max(tr["t"])
edges = np.logspace(0, np.log10(max(t_end, 10.0)), 9)
if ev["t_start"]:
    ts = np.array(ev["t_start"])
    counts, _ = np.histogram(ts, bins=edges)
    centres = np.sqrt(edges[1:] * edges[:-1])
    ax[2, 0].bar(centres, counts / np.diff(edges), width=np.diff(edges) * 0.8, color="C0", alpha=0.7,
                 label="aging on")
    ax[2, 1].plot(ts, ev["drop"], "o", color="C0", ms=4, label="aging on")
ax[2, 0].set_xscale("log")
ax[2, 0].set_yscale("log")
ax[2, 0].set_xlabel("time since the stop")
ax[2, 0].set_ylabel("aftershocks per unit time (log bins)")
ax[2, 0].set_title("rate of aftershocks; frozen: none", fontsize=9)
ax[2, 0].grid(alpha=0.3)
ax[2, 1].set_xscale("log")
ax[2, 1].set_xlabel("time since the stop")
ax[2, 1].set_ylabel("stress drop")
ax[2, 1].set_title("aftershock sizes (aging on; frozen: none)", fontsize=9)
ax[2, 1].grid(alpha=0.3)
save(fig, os.path.join(d, "stack_stop.png"))
