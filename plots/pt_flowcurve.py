"""Flow curve of the PT model: rate against stress with +-sigma_std bars, with and without
aging, linear and log rate axes (the paper's Fig. 2).

usage: pt_flowcurve.py FLOWCURVE.csv OUT.png NOAGING.csv|- AGING_KIND [SIGMA_C C]
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from common import plt, read_csv, save, usage  # noqa: E402

usage(4, "FLOWCURVE.csv OUT.png NOAGING.csv|- AGING_KIND [SIGMA_C C]")
main = read_csv(sys.argv[1])
ref = read_csv(sys.argv[3]) if sys.argv[3] != "-" else None
kind = sys.argv[4]
fit = (float(sys.argv[5]), float(sys.argv[6])) if len(sys.argv) > 6 else None

fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
for ax, logy in zip(axes, (False, True)):
    curves = []
    if ref is not None:
        curves.append((ref, "no aging", "tab:blue", "o"))
    curves.append((main, "aging: " + kind, "tab:red" if ref is not None else "tab:blue", "s"))
    for c, label, color, marker in curves:
        ax.errorbar(c["sigma_mean"], c["rate"], xerr=c["sigma_std"], fmt=marker + "-", color=color,
                    ms=4, capsize=2, lw=1, elinewidth=0.8, label=label + r" ($\pm\delta\sigma$)")
    if fit is not None:
        sc, C = fit
        ys = [r for r in sorted((ref or main)["rate"]) if 0 < r <= 1.0]
        ax.plot([sc + r / C for r in ys], ys, ":", color="k", lw=1,
                label=r"fit $\dot\gamma = C(\sigma-\sigma_c)$, $\sigma_c$=%.3g, C=%.3g" % (sc, C))
    ax.set_xlabel(r"stress $\sigma$")
    ax.set_ylabel(r"strain rate $\dot\gamma$")
    if logy:
        ax.set_yscale("log")
        ax.set_title("log rate axis")
    else:
        top = max(r for r in main["rate"] if r <= 3.5) if min(main["rate"]) <= 3.5 else max(main["rate"])
        ax.set_ylim(0, 1.08 * top)
        ax.set_title("linear rate axis (rates <= %.3g)" % top)
    ax.grid(alpha=0.3)
axes[0].legend(fontsize=8, loc="upper left")
fig.suptitle("Prandtl-Tomlinson flow curve")
save(fig, sys.argv[2])
