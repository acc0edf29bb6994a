"""stack_run.py DIR RATE LAYERS COUPLING: heat map of the slip-rate profile (layer against time),
the stress trace and the band width over time, from DIR/profile.csv, trace.csv, band.csv."""
import os
import sys

import numpy as np

from common import plt, read_csv, save, usage

usage(4, "DIR RATE LAYERS COUPLING")
d, rate, layers, coupling = sys.argv[1], float(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
p = read_csv(os.path.join(d, "profile.csv"))
tr = read_csv(os.path.join(d, "trace.csv"))
bd = read_csv(os.path.join(d, "band.csv"))
t = np.array(p["t"])
layer = np.array(p["layer"]).astype(int)
r = np.array(p["rate"])
times = np.unique(t)
prof = np.zeros((layers, len(times)))
prof[layer, np.searchsorted(times, t)] = r

fig, axes = plt.subplots(3, 1, figsize=(9, 8.5), sharex=True,
                         gridspec_kw={"height_ratios": [3, 1.3, 1]})
strain = times * rate
dt = times[1] - times[0] if len(times) > 1 else 1.0
extent = [strain[0] - rate * dt, strain[-1], -0.5, layers - 0.5]
vmax = np.percentile(prof, 99.5) if prof.max() > 0 else 1.0
im = axes[0].imshow(prof, aspect="auto", origin="lower", extent=extent, cmap="inferno", vmin=0, vmax=vmax,
                    interpolation="nearest")
fig.colorbar(im, ax=axes, location="right", shrink=0.5, anchor=(0, 1), label="slip rate dx/dt per layer")
axes[0].set_ylabel("layer")
axes[0].set_title(f"stack: N = {layers}, gdot = {rate:g}, coupling {coupling}")
axes[1].plot(tr["strain"], tr["sigma"], lw=0.8)
axes[1].set_ylabel("sigma")
axes[1].grid(alpha=0.3)
axes[2].plot(bd["strain"], bd["width"], lw=1, label="band width (layers)")
axes[2].plot(bd["strain"], bd["clusters"], lw=1, label="clusters")
axes[2].set_ylabel("layers")
axes[2].set_xlabel("imposed strain gdot t")
axes[2].legend(loc="upper right", fontsize=8)
axes[2].grid(alpha=0.3)
fig.savefig(os.path.join(d, "stack_run.png"), dpi=110)
