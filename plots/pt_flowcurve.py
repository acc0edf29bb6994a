"""Flow curve of the PT model: rate against stress with +-sigma_std bars, with and without
aging, linear and log rate axes (the paper's Fig. 2). With --minimum, the rates added around the
reentrant minimum (minimum.csv) join the aging curve as small dots and the minimum is marked with
its error bars (stress: sigma_err; rate: rate_lo .. rate_hi).

usage: pt_flowcurve.py FLOWCURVE.csv OUT.png NOAGING.csv|- AGING_KIND [--fit SIGMA_C C]
                       [--minimum MINIMUM.csv|- RATE RATE_LO RATE_HI SIGMA SIGMA_ERR STATUS]
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from common import plt, read_csv, save, usage  # noqa: E402

usage(4, "FLOWCURVE.csv OUT.png NOAGING.csv|- AGING_KIND [--fit SIGMA_C C] "
         "[--minimum MINIMUM.csv|- RATE RATE_LO RATE_HI SIGMA SIGMA_ERR STATUS]")
main = read_csv(sys.argv[1])
ref = read_csv(sys.argv[3]) if sys.argv[3] != "-" else None
kind = sys.argv[4]
fit = None
minimum = None
rest = sys.argv[5:]
while rest:
    if rest[0] == "--fit" and len(rest) >= 3:
        fit = (float(rest[1]), float(rest[2]))
        rest = rest[3:]
    elif rest[0] == "--minimum" and len(rest) >= 8:
        extra = read_csv(rest[1]) if rest[1] != "-" else None
        rate, lo, hi, sigma, err = (float(v) for v in rest[2:7])
        minimum = dict(extra=extra, rate=rate, lo=lo, hi=hi, sigma=sigma, err=err, status=rest[7])
        rest = rest[8:]
    else:
        sys.exit("pt_flowcurve.py: unexpected arguments " + " ".join(rest))

aging_color = "tab:red" if ref is not None else "tab:blue"
zoom = minimum is not None and minimum["extra"] is not None
fig, axes = plt.subplots(1, 3 if zoom else 2, figsize=(16, 4.8) if zoom else (11, 4.8))
for ax, logy in zip(axes[:2], (False, True)):
    curves = []
    if ref is not None:
        curves.append((ref, "no aging", "tab:blue", "o"))
    curves.append((main, "aging: " + kind, aging_color, "s"))
    for c, label, color, marker in curves:
        refined = c is main and minimum is not None and minimum["extra"] is not None
        if refined:  # the line through every computed rate, the given ones with their bars
            pts = sorted(zip(c["rate"] + minimum["extra"]["rate"], c["sigma_mean"] + minimum["extra"]["sigma_mean"]))
            ax.plot([p[1] for p in pts], [p[0] for p in pts], "-", color=color, lw=1)
            ax.errorbar(c["sigma_mean"], c["rate"], xerr=c["sigma_std"], fmt=marker, color=color,
                        ms=4, capsize=2, elinewidth=0.8, label=label + r" ($\pm\delta\sigma$)")
            e = minimum["extra"]
            ax.plot(e["sigma_mean"], e["rate"], ".", color=color, ms=3,
                    label="%d rates added around the minimum" % len(e["rate"]))
        else:
            ax.errorbar(c["sigma_mean"], c["rate"], xerr=c["sigma_std"], fmt=marker + "-", color=color,
                        ms=4, capsize=2, lw=1, elinewidth=0.8, label=label + r" ($\pm\delta\sigma$)")
    if fit is not None:
        sc, C = fit
        ys = [r for r in sorted((ref or main)["rate"]) if 0 < r <= 1.0]
        ax.plot([sc + r / C for r in ys], ys, ":", color="k", lw=1,
                label=r"fit $\dot\gamma = C(\sigma-\sigma_c)$, $\sigma_c$=%.3g, C=%.3g" % (sc, C))
    if minimum is not None:
        m = minimum
        status = {"converged": "", "not-converged": ", not converged", "coarse": ", given rates only"}.get(
            m["status"], "")
        ax.errorbar([m["sigma"]], [m["rate"]], xerr=[[m["err"]], [m["err"]]],
                    yerr=[[m["rate"] - m["lo"]], [m["hi"] - m["rate"]]], fmt="*", color="k", ms=9,
                    capsize=3, elinewidth=1.2, zorder=5,
                    label=r"minimum $\sigma$ = %.4g $\pm$ %.2g at $\dot\gamma$ = %.3g (%.3g .. %.3g)%s"
                    % (m["sigma"], m["err"], m["rate"], m["lo"], m["hi"], status))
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
axes[0].legend(fontsize=7, loc="center right")
if zoom:  # around the minimum: every rate computed there, +-sigma_sem bars, the estimate and its errors
    ax = axes[2]
    m = minimum
    e = m["extra"]
    lo_r, hi_r = m["rate"] / 1.2, m["rate"] * 1.2  # +-20 % in rate around the estimate
    pts = sorted(p for p in zip(main["rate"] + e["rate"], main["sigma_mean"] + e["sigma_mean"],
                                main["sigma_sem"] + e["sigma_sem"]) if lo_r <= p[0] <= hi_r)
    ax.errorbar([p[1] for p in pts], [p[0] for p in pts], xerr=[p[2] for p in pts], fmt=".-", color=aging_color,
                ms=4, lw=0.8, capsize=2, elinewidth=0.8, label=r"aging: every rate here ($\pm$ sem)")
    ax.axhspan(m["lo"], m["hi"], color="0.85", zorder=0, label="rate range of the minimum")
    ax.errorbar([m["sigma"]], [m["rate"]], xerr=[[m["err"]], [m["err"]]],
                yerr=[[m["rate"] - m["lo"]], [m["hi"] - m["rate"]]], fmt="*", color="k", ms=10, capsize=3,
                elinewidth=1.2, zorder=5, label="estimate (parabola vertex)")
    span = max(p[1] + p[2] for p in pts) - m["sigma"]
    ax.set_xlim(m["sigma"] - max(3 * m["err"], 0.08 * span), m["sigma"] + 1.05 * span)
    ax.set_ylim(lo_r, hi_r)
    ax.set_xlabel(r"stress $\sigma$")
    ax.set_ylabel(r"strain rate $\dot\gamma$")
    ax.set_title("around the reentrant minimum (%s)" % m["status"].replace("-", " "))
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7, loc="center right")
fig.suptitle("Prandtl-Tomlinson flow curve")
save(fig, sys.argv[2])
