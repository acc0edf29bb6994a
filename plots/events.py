"""The catalogue of stress drops: (a) the trace with the detected drops marked, (b) the
complementary cumulative distribution of the event sizes on log-log axes.

usage: events.py EVENTS.csv TRACE_VIEW.csv OUT.png SIGMA_NAME THRESHOLD FLOOR
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from common import plt, read_csv, save, usage  # noqa: E402

usage(6, "EVENTS.csv TRACE_VIEW.csv OUT.png SIGMA_NAME THRESHOLD FLOOR")
ev = read_csv(sys.argv[1])
tv = read_csv(sys.argv[2])
out, sigma_name = sys.argv[3], sys.argv[4]
threshold, floor = float(sys.argv[5]), float(sys.argv[6])
n = len(ev["index"])

fig, (ax, bx) = plt.subplots(1, 2, figsize=(12, 4.6), gridspec_kw={"width_ratios": [2.2, 1]})
t, lo, hi = tv["t"], tv["sigma_min"], tv["sigma_max"]
if any(a != b for a, b in zip(lo, hi)):
    ax.fill_between(t, lo, hi, color="tab:blue", alpha=0.35, lw=0, step="post", label="trace (min-max per bin)")
ax.plot(t, hi, color="tab:blue", lw=0.6, label=None if any(a != b for a, b in zip(lo, hi)) else "trace")
if n:
    ax.vlines(ev["t_start"], ev["sigma_end"], ev["sigma_start"], color="tab:red", lw=1.2, alpha=0.8)
    ax.plot(ev["t_start"], ev["sigma_start"], "v", color="tab:red", ms=3.5, label="drop start (%d events)" % n)
    ax.plot(ev["t_end"], ev["sigma_end"], "^", color="black", ms=3, label="drop end")
ax.set_xlabel("t")
ax.set_ylabel(r"$\%s$" % sigma_name.replace("sigma", "sigma").replace("_xy", "_{xy}"))
ax.set_title("(a) threshold %.3g = max(k floor, min_drop), floor %.3g" % (threshold, floor), loc="left", fontsize=10)
ax.grid(alpha=0.3)
ax.legend(fontsize=8, loc="best")

sizes = sorted(s for s in ev["size"] if s > 0) if n else []
if sizes:
    m = len(sizes)
    ccdf = [(m - i) / m for i in range(m)]
    bx.loglog(sizes, ccdf, "o-", ms=3, lw=0.8, color="tab:red", drawstyle="steps-post")
    if m >= 2 and sizes[-1] > sizes[0]:
        s0 = sizes[0]
        xs = [s0, sizes[-1]]
        bx.loglog(xs, [1.0, (xs[1] / s0) ** -0.5], "--", color="gray", lw=0.8,
                  label=r"$S^{-1/2}$ (mean-field $\tau = 3/2$)")
        bx.legend(fontsize=8, loc="lower left")
else:
    bx.text(0.5, 0.5, "no events", ha="center", va="center", transform=bx.transAxes)
bx.set_xlabel("size S = drop x system_size")
bx.set_ylabel("P(size >= S)")
bx.set_title("(b) size distribution (CCDF)", loc="left", fontsize=10)
bx.grid(alpha=0.3, which="both")
save(fig, out)
