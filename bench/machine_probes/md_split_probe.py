"""What the MD engine's two-thread step costs beyond the work it splits, from
bench/machine_probes/split_probe.sh: per sample, the two-thread code path with all blocks on thread 0
(against one thread on CPU 0), the same with the top block moved to thread 1 (against its ideal,
blocks / (blocks - 1) of the former), and the even split against the faster one-thread run.

usage: md_split_probe.py PROBE.csv OUT.png
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "plots"))  # plots/common.py
from common import plt, read_csv, save, usage  # noqa: E402

usage(2, "PROBE.csv OUT.png")
c = read_csv(sys.argv[1])
n = len(c["rate_all"])
nb = c["blocks"][0]
t = list(range(1, n + 1))
code_path = [al / a for al, a in zip(c["rate_all"], c["rate_1t_cpu0"])]
sharing = [on / al for on, al in zip(c["rate_one"], c["rate_all"])]
even = [ev / max(a, b) for ev, a, b in zip(c["rate_even"], c["rate_1t_cpu0"], c["rate_1t_cpu1"])]
# the two vCPUs at about the same speed (within 15 %): otherwise the even split runs at the slower one's pace
uneven = [max(a, b) > 1.15 * min(a, b) for a, b in zip(c["rate_1t_cpu0"], c["rate_1t_cpu1"])]
fig, (ax, bx) = plt.subplots(1, 2, figsize=(12, 4.8))
ax.plot(t, code_path, "o-", color="tab:blue", ms=4, lw=1,
        label="all blocks on thread 0 / one thread on CPU 0")
ax.plot(t, sharing, "s-", color="tab:orange", ms=4, lw=1,
        label="top block on thread 1 / all blocks on thread 0")
ax.axhline(1.0, color="tab:blue", ls=":", lw=1)
ax.axhline(nb / (nb - 1), color="tab:orange", ls="--", lw=1,
           label="ideal for the latter: %d / %d (no cost for sharing)" % (nb, nb - 1))
ax.set_xlabel("sample")
ax.set_ylabel("ratio of atom-steps per second")
ax.set_title("two-thread step, split fixed: code path and sharing the boundaries")
ax.grid(alpha=0.3)
ax.legend(fontsize=8)
bx.plot(t, even, "o-", color="tab:green", ms=4, lw=1, label="even split / faster one-thread run")
for i in range(n):
    if uneven[i]:
        bx.plot(t[i], even[i], "x", color="tab:red", ms=9)
bx.plot([], [], "x", color="tab:red", ms=9, label="vCPUs differ by more than 15 %")
bx.axhline(1.7, color="k", ls="--", lw=1, label="target 1.7")
b2 = bx.twinx()
b2.plot(t, c["round_trip_ns"], "^-", color="0.6", ms=3, lw=0.8)
b2.set_ylabel("round trip CPU 0 - CPU 1 [ns] (grey)")
bx.set_xlabel("sample")
bx.set_ylabel("two threads / faster one-thread run")
bx.set_title("even split, fixed")
bx.grid(alpha=0.3)
bx.legend(fontsize=8, loc="lower left")
save(fig, sys.argv[2])
