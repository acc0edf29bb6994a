"""The paper's Fig. vdw from a measured MD flow curve: the aged flow curve (rate against stress,
log rate) with its three regimes shaded, uniform flow at the highest rates, a shear band obeying
the lever rule delta / L_y = gdot / gdot_0 between gdot* and gdot_u, stick-slip below gdot*; the
right panel the band share against the rate with the lever-rule line and the same regimes.

The boundaries come from the data, not from the paper:
- gdot* = gdot_0 delta* / L_y, the lever rule of common.lever_rule (as md_flowcurve.py draws it);
- gdot_u, the top of the band regime: going down from the highest rate, the first point whose
  band_share falls below 0.9 (the band threshold of lever_rule) and the last point above it;
  gdot_u is their geometric mean (both are written on the figure).
Without a lever rule (fewer than three band points) or without a banded point the figure is the
flow curve alone, with the reason in its title.

usage: md_vdw.py FLOWCURVE.csv OUT.png [NOAGING.csv]
"""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from common import lever_rule, plt, read_csv, save, usage  # noqa: E402

SHARE_BAND = 0.9  # band_share below this: the flow is localised

usage(2, "FLOWCURVE.csv OUT.png [NOAGING.csv]")
main = read_csv(sys.argv[1])
ref = read_csv(sys.argv[3]) if len(sys.argv) > 3 else None
order = sorted(range(len(main["rate"])), key=lambda i: main["rate"][i])
rates = [main["rate"][i] for i in order]

lever = lever_rule(main)
# gdot_u: from the top down, the first banded point and the uniform one above it.
upper = None
for k in range(len(order) - 1, -1, -1):
    if main["band_share"][order[k]] < SHARE_BAND:
        if k + 1 < len(order):
            hi_i, lo_i = order[k + 1], order[k]
            upper = (math.sqrt(main["rate"][hi_i] * main["rate"][lo_i]), main["rate"][hi_i], main["rate"][lo_i])
        break

fig, axes = plt.subplots(1, 2, figsize=(12, 5.2))
lo = min(rates) / 2.0
hi = max(rates) * 2.0
regimes = []
if lever is not None and upper is not None and lever["gdot_star"] < upper[0]:
    gstar, gu = lever["gdot_star"], upper[0]
    regimes = [(gu, hi, "#d8ecff", "uniform flow"),
               (gstar, gu, "#fff1cc", "shear band\n" + r"$\delta/L_y = \dot\gamma/\dot\gamma_0$"),
               (lo, gstar, "#ffd9d9", "stick-slip")]


def shade(ax, vertical):
    for a, b, colour, label in regimes:
        (ax.axvspan if vertical else ax.axhspan)(a, b, color=colour, zorder=0, lw=0)


ax = axes[0]
shade(ax, False)
if ref is not None:
    ro = sorted(range(len(ref["rate"])), key=lambda i: ref["rate"][i])
    ax.errorbar([ref["sigma_mean"][i] for i in ro], [ref["rate"][i] for i in ro],
                xerr=[ref["sigma_std"][i] for i in ro], fmt="o-", color="tab:blue", ms=4, lw=0.8, capsize=2,
                alpha=0.6, label="no aging (V0 = 0)")
ax.errorbar([main["sigma_mean"][i] for i in order], rates, xerr=[main["sigma_std"][i] for i in order],
            fmt="o-", color="tab:red", ms=5, lw=1.2, capsize=3, label=r"with aging, $\pm\delta\sigma$")
ax.set_yscale("log")
ax.set_ylim(lo, hi)
xmax = max(m + s for m, s in zip(main["sigma_mean"], main["sigma_std"]))
ax.set_xlim(0, 1.35 * xmax)
for a, b, colour, label in regimes:
    ax.text(1.3 * xmax, math.sqrt(a * b), label, ha="right", va="center", fontsize=9)
ax.set_xlabel(r"shear stress $\sigma$")
ax.set_ylabel(r"strain rate $\dot\gamma$")
ax.legend(fontsize=8, loc="lower left")
ax.set_title("flow curve and its regimes")

ax = axes[1]
shade(ax, True)
ax.plot(rates, [main["band_share"][i] for i in order], "o-", color="tab:red", label="with aging")
if ref is not None:
    ax.plot([ref["rate"][i] for i in ro], [ref["band_share"][i] for i in ro], "o-", color="tab:blue", alpha=0.6,
            label="no aging")
if lever is not None:
    g0 = lever["gdot0"]
    xs = [lo * (hi / lo) ** (k / 60) for k in range(61)]
    xs = [x for x in xs if lever["gdot_star"] <= x <= 1.05 * g0]
    ax.plot(xs, [x / g0 for x in xs], "k--", lw=1, label=r"lever rule, $\dot\gamma_0$ = %.3g" % g0)
    ax.axhline(lever["thinnest"], color="gray", ls=":", lw=0.8, label=r"$\delta^*/L_y$ = %.3f" % lever["thinnest"])
    ax.axvline(lever["gdot_star"], color="gray", ls="-.", lw=0.8,
               label=r"$\dot\gamma^*$ = %.2g" % lever["gdot_star"])
if upper is not None:
    ax.axvline(upper[0], color="gray", ls="--", lw=0.8,
               label=r"$\dot\gamma_u$ = %.3g (share < %.1f at %.3g, not at %.3g)"
               % (upper[0], SHARE_BAND, upper[2], upper[1]))
ax.axhline(SHARE_BAND, color="silver", lw=0.6)
ax.set_xscale("log")
ax.set_xlim(lo, hi)
ax.set_ylim(0, 1.1)
ax.set_xlabel(r"strain rate $\dot\gamma$")
ax.set_ylabel("band share")
ax.legend(fontsize=7, loc="upper left")
ax.set_title("localisation")
if regimes:
    fig.suptitle(r"MD regimes: stick-slip below $\dot\gamma^*$ = %.2g, band up to $\dot\gamma_u$ = %.3g, uniform above"
                 % (regimes[1][0], regimes[0][0]))
else:
    why = "no lever rule (fewer than 3 band points)" if lever is None else "no banded point"
    fig.suptitle("MD flow curve: regimes not shaded (%s)" % why)
save(fig, sys.argv[2])
