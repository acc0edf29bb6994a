"""The MD engine's cost per atom-step against N (one core), from bench/machine_probes/size_scan.sh. Left:
ns per atom-step, every run and the median per N. Right: the same relative to the untiled
packing run just before and after each size (the VM's cores change speed by the minute; the
ratio cancels that), every run and the median per N.

usage: md_size_scan.py SCAN.csv OUT.png
"""
import os
import statistics
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "plots"))  # plots/common.py
from common import plt, read_csv, save, usage  # noqa: E402

usage(2, "SCAN.csv OUT.png")
c = read_csv(sys.argv[1])


def medians(col):
    by_n = {}
    for n, v in zip(c["n"], c[col]):
        by_n.setdefault(int(n), []).append(v)
    ns = sorted(by_n)
    return ns, [statistics.median(by_n[n]) for n in ns]


fig, (ax, bx) = plt.subplots(1, 2, figsize=(12, 4.8))
for a, col, ylabel in ((ax, "ns_per_atom_step", "ns per atom-step, one core"),
                       (bx, "relative", "cost / cost of the untiled packing (runs before and after)")):
    ns, med = medians(col)
    a.plot(c["n"], c[col], "o", color="tab:blue", ms=3, alpha=0.5, label="one run")
    a.plot(ns, med, "-", color="tab:blue", lw=1.5, label="median per N")
    a.set_xscale("log")
    a.set_xlabel("N (disks; the packing tiled K x M)")
    a.set_ylabel(ylabel)
    a.set_ylim(0, 1.15 * max(c[col]))
    a.grid(alpha=0.3, which="both")
    a.legend(fontsize=8, loc="lower right")
    a.set_title("max / min of the medians: %.2f" % (max(med) / min(med)))
bx.axhline(1.0, color="k", lw=0.8)
fig.suptitle("MD engine: cost per atom-step against N (repulsion and dissipation, gdot 0.002)")
save(fig, sys.argv[2])
