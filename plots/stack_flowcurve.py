"""stack_flowcurve.py DIR LAYERS GDOT0 SIGMA0 [GDOT0_SINGLE]: the stack's flow curve beside the
single-interface (tier-1) curve (and the coupled reference curve, coupled_flowcurve.csv, if the run
wrote one), and band width against rate beside the lever rule delta/N = gdot/gdot_0. GDOT0_SINGLE:
gdot_0 of the single-interface curve, drawn too when it differs from GDOT0."""
import os
import sys

import numpy as np

from common import plt, read_csv, save, usage

usage(4, "DIR LAYERS GDOT0 SIGMA0 [GDOT0_SINGLE]")
d, n, g0, s0 = sys.argv[1], int(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4])
g0s = float(sys.argv[5]) if len(sys.argv) > 5 else g0
fc = read_csv(os.path.join(d, "flowcurve.csv"))
sg = read_csv(os.path.join(d, "single_flowcurve.csv"))
cp_path = os.path.join(d, "coupled_flowcurve.csv")
cp = read_csv(cp_path) if os.path.exists(cp_path) else None
rate = np.array(fc["rate"])


def rate_axis(a, title, ylabel=None, logy=True):
    """The common frame of the panels against the imposed rate."""
    a.set_xscale("log")
    if logy:
        a.set_yscale("log")
    a.set_xlabel("imposed rate gdot")
    if ylabel:
        a.set_ylabel(ylabel)
    a.legend(fontsize=7)
    a.grid(alpha=0.3, which="both")
    a.set_title(title)


fig, ax = plt.subplots(1, 4, figsize=(20, 4.4))
ax[0].errorbar(sg["sigma_mean"], sg["rate"], xerr=sg["sigma_std"], fmt="s-", ms=3, color="0.5", alpha=0.7,
               label="single interface (tier 1, N = 1)")
if cp is not None:
    ax[0].errorbar(cp["sigma_mean"], cp["rate"], xerr=cp["sigma_std"], fmt="d-", ms=3, color="tab:green",
                   alpha=0.8, label="coupled homogeneous stack (reference)")
ax[0].errorbar(fc["sigma_mean"], rate, xerr=fc["sigma_std"], fmt="o-", ms=5, label=f"stack, N = {n}")
if s0 > 0:
    ax[0].axvline(s0, ls=":", color="k", lw=1, label=f"band plateau sigma_0 = {s0:.3g}")
if g0 > 0:
    ax[0].axhline(g0, ls="--", color="r", lw=1, label=f"gdot_0 = {g0:.3g}")
ax[0].set_yscale("log")
ax[0].set_xlabel("mean stress sigma (bars: fluctuation)")
ax[0].set_ylabel("imposed rate gdot (per layer)")
ax[0].legend(fontsize=7)
ax[0].grid(alpha=0.3)
ax[0].set_title("flow curves")

ax[1].plot(rate, fc["band_width"], "o-", label="band width (largest run, half max)")
ax[1].plot(rate, fc["sliding"], "^", mfc="none", label="sliding layers (all runs)")
ax[1].plot(rate, fc["window_sliding"], "s", mfc="none", label="sliding layers, mean over windows")
if g0 > 0:
    rr = np.geomspace(rate.min(), rate.max(), 100)
    ax[1].plot(rr, np.minimum(n * rr / g0, n), "r--", label=f"lever rule N gdot / gdot_0, gdot_0 = {g0:.4g}")
    if g0s > 0 and abs(g0s - g0) > 1e-9 * g0:
        ax[1].plot(rr, np.minimum(n * rr / g0s, n), ":", color="0.4",
                   label=f"lever rule from the single interface, gdot_0 = {g0s:.4g}")
ax[1].axhline(n, color="0.6", lw=0.8)
rate_axis(ax[1], "shear band width: the lever rule", "layers")

ax[2].plot(rate, fc["band_rate"], "o-", label="slip rate inside the band")
ax[2].plot(rate, fc["drop_max"], "v-", label="largest stress drop")
ax[2].plot(rate, fc["clusters"], "x", label="clusters of sliding layers")
if g0 > 0:
    ax[2].axhline(g0, ls="--", color="r", lw=1, label="gdot_0")
rate_axis(ax[2], "band rate, stress drops, clusters")
# the lever rule's test: sliding layers minus the prediction, in layers (within one layer: shaded)
ax[3].axhspan(-1, 1, color="0.9", label="within one layer")
ax[3].axhline(0, color="0.5", lw=0.8)
if g0 > 0:
    ax[3].plot(rate, np.array(fc["window_sliding"]) - np.minimum(n * rate / g0, n), "s-", mfc="none", color="r",
               label=f"sliding (windows) - N gdot / {g0:.4g}")
    if g0s > 0 and abs(g0s - g0) > 1e-9 * g0:
        ax[3].plot(rate, np.array(fc["window_sliding"]) - np.minimum(n * rate / g0s, n), "o:", mfc="none",
                   color="0.4", label=f"sliding (windows) - N gdot / {g0s:.4g} (single interface)")
rate_axis(ax[3], "sliding layers minus the lever rule", "layers", logy=False)
save(fig, os.path.join(d, "stack_flowcurve.png"))
