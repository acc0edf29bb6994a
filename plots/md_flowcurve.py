"""MD flow curve (the paper's Fig. lf0): strain rate against shear stress with +-sigma_std bars
(the fluctuation), with aging and without (V0 = 0), linear and log rate axes; a third panel gives
the band share (1: uniform flow; w / L_y for a band of width w) against the rate. Points whose
window did not reach the sem target are drawn open.

usage: md_flowcurve.py FLOWCURVE.csv OUT.png [NOAGING.csv]
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from common import lever_rule, plt, read_csv, save, usage  # noqa: E402

usage(2, "FLOWCURVE.csv OUT.png [NOAGING.csv]")
main = read_csv(sys.argv[1])
ref = read_csv(sys.argv[3]) if len(sys.argv) > 3 else None
curves = [(main, "tab:red", "with aging (V0 > 0)")]
if ref is not None:
    curves.insert(0, (ref, "tab:blue", "no aging (V0 = 0)"))

fig, axes = plt.subplots(1, 3, figsize=(16, 4.8))
for ax, logy in zip(axes[:2], (False, True)):
    for c, color, label in curves:
        order = sorted(range(len(c["rate"])), key=lambda i: c["rate"][i])
        x = [c["sigma_mean"][i] for i in order]
        y = [c["rate"][i] for i in order]
        ax.plot(x, y, "-", color=color, lw=1)
        ax.errorbar(x, y, xerr=[c["sigma_std"][i] for i in order], fmt="none", ecolor=color, capsize=3, lw=0.8)
        for i in order:
            filled = c["converged"][i] > 0.5
            ax.plot(c["sigma_mean"][i], c["rate"][i], "o", color=color, mfc=color if filled else "white", ms=5)
        ax.plot([], [], "o-", color=color, label=label)
    ax.plot([], [], "o", color="gray", mfc="white", label="sem target not reached (cap)")
    if logy:
        ax.set_yscale("log")
    ax.set_xlabel(r"shear stress $\sigma$")
    ax.set_ylabel(r"strain rate $\dot\gamma$")
    ax.set_title("log rate axis" if logy else "linear rate axis")
    ax.grid(alpha=0.3)
axes[0].legend(fontsize=8)
ax = axes[2]
for c, color, label in curves:
    order = sorted(range(len(c["rate"])), key=lambda i: c["rate"][i])
    ax.plot([c["rate"][i] for i in order], [c["band_share"][i] for i in order], "o-", color=color, label=label)
# The lever rule on the aged curve (common.lever_rule): share = gdot / gdot_0 on the branch where
# the band thins as the rate falls; drawn only when that branch has at least three points.
lever = lever_rule(main)
if lever is not None:
    gdot0, thinnest, gstar = lever["gdot0"], lever["thinnest"], lever["gdot_star"]
    lo, hi = min(main["rate"]), max(main["rate"])
    xs = [lo * (hi / lo) ** (k / 50) for k in range(51)]
    ax.plot([x for x in xs if x / gdot0 <= 1.05], [x / gdot0 for x in xs if x / gdot0 <= 1.05], "k--", lw=1,
            label=r"lever rule $\dot\gamma/\dot\gamma_0$, $\dot\gamma_0$ = %.3g" % gdot0)
    ax.axhline(thinnest, color="gray", lw=0.8, ls=":", label=r"thinnest band $\delta^*/L_y$ = %.3f" % thinnest)
    ax.axvline(gstar, color="gray", lw=0.8, ls="-.", label=r"$\dot\gamma^* = \dot\gamma_0 \delta^*/L_y$ = %.2g" % gstar)
    ax.legend(fontsize=7, loc="lower right")
ax.set_xscale("log")
ax.set_ylim(0, 1.1)
ax.set_xlabel(r"strain rate $\dot\gamma$")
ax.set_ylabel("band share (participation of the local rates)")
ax.set_title("localisation")
ax.grid(alpha=0.3)
fig.suptitle("MD flow curve")
save(fig, sys.argv[2])
