"""sigma(t) of the PT model at a few rates, without (a) and with (b) aging (the paper's Fig. 3).
The time axis is the drive displacement gdot (t - t_start), so rates share one axis.

usage: pt_trace.py OUT.png [TRACE.csv RATE AGING]...
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from common import plt, read_csv, save, usage  # noqa: E402

usage(4, "OUT.png [TRACE.csv RATE AGING]...")
items = sys.argv[2:]
traces = [(items[i], float(items[i + 1]), items[i + 2]) for i in range(0, len(items) - 2, 3)]
fig, axes = plt.subplots(2, 1, figsize=(10, 6.5), sharex=True, sharey=True)
colors = ["tab:blue", "tab:orange", "tab:green", "tab:purple"]
for ax, kind, title in ((axes[0], "none", "(a) without aging"), (axes[1], "aging", "(b) with aging")):
    k = 0
    for path, rate, ag in traces:
        if ag != kind:
            continue
        c = read_csv(path)
        t0 = c["t"][0]
        ax.plot([rate * (t - t0) for t in c["t"]], c["sigma"], lw=0.8, color=colors[k % len(colors)],
                label=r"$\dot\gamma$ = %g" % rate)
        k += 1
    ax.set_title(title, loc="left", fontsize=10)
    ax.set_ylabel(r"$\sigma$")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper right")
axes[1].set_xlabel(r"drive displacement $\dot\gamma\,(t - t_0)$")
save(fig, sys.argv[1])
