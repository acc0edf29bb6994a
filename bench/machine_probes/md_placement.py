"""The MD engine's two-thread speed-up (against the faster vCPU's one-thread run of the same
sample) against the cache-line round trip between the two vCPUs, from
bench/machine_probes/placement_scan.sh; left: one point per sample, right: both against time.

usage: md_placement.py SCAN.csv OUT.png
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "plots"))  # plots/common.py
from common import plt, read_csv, save, usage  # noqa: E402

usage(2, "SCAN.csv OUT.png")
c = read_csv(sys.argv[1])
n = len(c["speedup_vs_best"])
rt = [0.5 * (a + b) for a, b in zip(c["round_trip_before_ns"], c["round_trip_after_ns"])]
# a sample whose two round trips differ by more than a factor 2 straddles a move of the vCPUs
steady = [max(a, b) < 2 * min(a, b) for a, b in zip(c["round_trip_before_ns"], c["round_trip_after_ns"])]
quiet = [o < 0.15 for o in c["other_busy_s"]]
# the two vCPUs at about the same speed (within 15 %): otherwise the split, not the latency, rules
even = [max(a, b) < 1.15 * min(a, b) for a, b in zip(c["rate_1t_cpu0"], c["rate_1t_cpu1"])]
fig, (ax, bx) = plt.subplots(1, 2, figsize=(12, 4.8))
groups = [
    ("steady latency, vCPUs within 15 % of each other", "tab:blue", "o",
     lambda i: steady[i] and quiet[i] and even[i]),
    ("steady latency, one vCPU slower", "tab:orange", "s",
     lambda i: steady[i] and quiet[i] and not even[i]),
    ("latency changed during the sample", "tab:gray", "x", lambda i: not steady[i] and quiet[i]),
    ("machine busy", "tab:red", "v", lambda i: not quiet[i]),
]
for i in range(n):  # each sample's two round trips (before and after its runs), joined
    ax.plot([c["round_trip_before_ns"][i], c["round_trip_after_ns"][i]], [c["speedup_vs_best"][i]] * 2,
            "-", color="0.8", lw=0.8, zorder=1)
for label, color, marker, sel in groups:
    idx = [i for i in range(n) if sel(i)]
    if idx:
        ax.plot([rt[i] for i in idx], [c["speedup_vs_best"][i] for i in idx], marker, color=color,
                ms=5, label="%s (%d)" % (label, len(idx)))
ax.axhline(1.7, color="k", ls="--", lw=1, label="target 1.7")
ax.set_xlabel("cache-line round trip CPU 0 - CPU 1 [ns]\n(marker: mean of the two taken before and after the runs; grey line: the two)")
ax.set_ylabel("two threads / faster one-thread run")
ax.set_title("MD engine, two threads against one (one point per sample)")
ax.grid(alpha=0.3)
ax.legend(fontsize=8)
t = list(range(n))
bx.plot(t, c["speedup_vs_best"], "o-", color="tab:blue", ms=3, lw=1, label="speed-up")
bx.set_xlabel("sample")
bx.set_ylabel("two threads / faster one-thread run", color="tab:blue")
bx.axhline(1.7, color="k", ls="--", lw=1)
b2 = bx.twinx()
b2.plot(t, rt, "s-", color="tab:orange", ms=3, lw=1, label="round trip")
b2.set_ylabel("round trip [ns]", color="tab:orange")
bx.set_title("in time order")
bx.grid(alpha=0.3)
save(fig, sys.argv[2])
