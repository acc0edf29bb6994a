"""The statistics of a catalogue: (a) the size CCDF with the fitted power law above the completeness
threshold and the mean-field tau = 3/2 reference, (b) the waiting-time density with the Poisson
process of the same mean, (c) the Omori-Utsu rate after the main shock with its fit (when fitted).

usage: event_stats.py CCDF.csv WAITING.csv OMORI.csv|- STATS.json OUT.png
"""
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from common import plt, read_csv, save, usage  # noqa: E402

usage(5, "CCDF.csv WAITING.csv OMORI.csv|- STATS.json OUT.png")
cc = read_csv(sys.argv[1])
wt = read_csv(sys.argv[2])
om = read_csv(sys.argv[3]) if sys.argv[3] != "-" else None
with open(sys.argv[4]) as f:
    st = json.load(f)
out = sys.argv[5]


def num(v):
    return v if isinstance(v, (int, float)) and v == v else float("nan")


def fmt(v, e=None, d=3):
    v = num(v)
    if math.isnan(v):
        return "n/a"
    s = "%.*g" % (d, v)
    if e is not None and not math.isnan(num(e)):
        s += r" $\pm$ %.2g" % num(e)
    return s


panels = 3 if om is not None else 2
fig, axes = plt.subplots(1, panels, figsize=(5.0 * panels, 4.4))
ax = axes[0]
sz = st["sizes"]
if cc["size"]:
    ax.loglog(cc["size"], cc["ccdf"], "o", ms=3, color="tab:red", label="events (%d)" % len(cc["size"]))
    xs = [x for x, y in zip(cc["size"], cc["fit_ccdf"]) if y == y]
    ys = [y for y in cc["fit_ccdf"] if y == y]
    ms = [y for y in cc["mean_field_ccdf"] if y == y]
    if xs:
        ax.loglog(xs, ys, "-", color="black", lw=1.2,
                  label=r"fit $\tau$ = %s above $S_{min}$ = %s (%d)" % (fmt(sz["tau"], sz["tau_err"]), fmt(sz["xmin"]), sz["n_tail"]))
        ax.loglog(xs, ms, "--", color="gray", lw=0.9, label=r"mean field $\tau = 3/2$")
        ax.axvline(sz["xmin"], color="black", lw=0.5, ls=":")
    bs = sz["bootstrap"]
    title = "(a) sizes: b = %s, b+ = %s" % (fmt(sz["b"], sz["b_err"]), fmt(sz["b_positive"]["b"], sz["b_positive"]["b_err"]))
    lr = sz["lr_vs_exponential"]
    sub = "95%% boot. tau [%s, %s]; LR vs exp: R = %s, p = %s" % (fmt(bs["tau_lo"]), fmt(bs["tau_hi"]), fmt(lr["R"]), fmt(lr["p"], d=2))
    ax.set_title(title + "\n" + sub, loc="left", fontsize=9)
    ax.legend(fontsize=7, loc="lower left")
else:
    ax.text(0.5, 0.5, "no events", ha="center", va="center", transform=ax.transAxes)
if sz.get("note"):
    ax.text(0.02, 0.02, sz["note"], transform=ax.transAxes, fontsize=7, color="tab:red", va="bottom")
ax.set_xlabel("size S")
ax.set_ylabel("P(size >= S)")
ax.grid(alpha=0.3, which="both")

bx = axes[1]
w = st["waiting"]
pts = [(x, d, p) for x, d, p in zip(wt["dt"], wt["density"], wt["poisson_density"]) if d > 0]
if pts:
    bx.loglog([p[0] for p in pts], [p[1] for p in pts], "o-", ms=3.5, color="tab:blue", lw=0.8, label="waiting times")
    allp = [(x, p) for x, p in zip(wt["dt"], wt["poisson_density"]) if p > 0]
    if allp:
        bx.loglog([p[0] for p in allp], [p[1] for p in allp], "--", color="gray", lw=0.9, label="Poisson, same mean")
    bx.legend(fontsize=8, loc="lower left")
else:
    bx.text(0.5, 0.5, "fewer than 2 events", ha="center", va="center", transform=bx.transAxes)
bx.set_title("(b) waiting times: %d, CV = %s" % (w["intervals"], fmt(w["cv"], w["cv_err"])), loc="left", fontsize=9)
bx.set_xlabel(r"$\Delta t$ between event starts")
bx.set_ylabel("probability density")
bx.grid(alpha=0.3, which="both")

if om is not None:
    cx = axes[2]
    o = st["omori"]
    pts = [(t, r, e) for t, r, e in zip(om["t"], om["rate"], om["rate_err"]) if r > 0]
    if pts:
        cx.errorbar([p[0] for p in pts], [p[1] for p in pts], yerr=[p[2] for p in pts], fmt="o", ms=3.5,
                    color="tab:green", lw=0.8, label="events per unit time")
    ctl = o.get("control")
    if ctl is not None:
        cp = [(t, r) for t, r in zip(om["t"], om["control_rate"]) if r == r and r > 0]
        if cp:
            cx.plot([p[0] for p in cp], [p[1] for p in cp], "s", ms=4, mfc="none", color="tab:purple",
                    label="control: %d events" % ctl["n"])
        else:
            cx.plot([], [], "s", mfc="none", color="tab:purple", label="control: %d events" % ctl["n"])
    fx = [(t, r) for t, r in zip(om["t"], om["fit_rate"]) if r == r and r > 0]
    if fx:
        cx.plot([p[0] for p in fx], [p[1] for p in fx], "-", color="black", lw=1.2,
                label="K/(c+t)^p: p = %s, c = %s" % (fmt(o["p"], o["p_err"]), fmt(o["c"], o["c_err"])))
    cx.set_xscale("log")
    if pts:
        cx.set_yscale("log")
        cx.legend(fontsize=7, loc="lower left")
    title = "(c) Omori-Utsu: %d events after t = %s" % (o["n"], fmt(o["t_main"], d=6))
    if ctl is not None:
        title += " (control %d)" % ctl["n"]
    cx.set_title(title, loc="left", fontsize=9)
    if o.get("note"):
        cx.text(0.02, 0.95, o["note"], transform=cx.transAxes, fontsize=7, color="tab:red", va="top", wrap=True)
    cx.set_xlabel("t since the main shock / stop")
    cx.set_ylabel("rate")
    cx.grid(alpha=0.3, which="both")
save(fig, out)
