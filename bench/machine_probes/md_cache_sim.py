"""Simulated cache misses of the MD engine's step per atom-step, by phase and system size, from
bench/machine_probes/cache_sim.sh (cachegrind: 48 KiB L1 data cache, 1 MiB last level standing for the L2);
left: misses of the last level, middle: of the L1, right: instructions.

usage: md_cache_sim.py SIM.csv OUT.png
"""
import csv
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "plots"))  # plots/common.py
from common import plt, read_csv, save, usage  # noqa: E402

usage(2, "SIM.csv OUT.png")
c = read_csv(sys.argv[1])
with open(sys.argv[1], newline="") as f:  # the text columns (read_csv keeps numbers only)
    text = list(csv.DictReader(f))
c["tiles"] = [r["tiles"] for r in text]
c["phase"] = [r["phase"] for r in text]
phases = ["kernel", "pair_sums", "gather", "drift", "rebuild", "other"]
runs = []  # (label, {phase: row index}) in file order
for i, (n, t) in enumerate(zip(c["n"], c["tiles"])):
    label = "%d (%s)" % (int(n), t)
    if not runs or runs[-1][0] != label:
        runs.append((label, {}))
    runs[-1][1][c["phase"][i]] = i
colors = {"kernel": "tab:blue", "pair_sums": "tab:orange", "gather": "tab:green", "drift": "tab:red",
          "rebuild": "tab:purple", "other": "0.6"}
fig, axes = plt.subplots(1, 3, figsize=(15, 4.8))
for ax, key, title in zip(axes, ("ll_miss", "d1_miss", "instr"),
                          ("last-level (1 MiB) misses", "L1 (48 KiB) misses", "instructions")):
    x = list(range(len(runs)))
    bottom = [0.0] * len(runs)
    for ph in phases:
        v = [c[key][r[1][ph]] if ph in r[1] else 0.0 for r in runs]
        ax.bar(x, v, bottom=bottom, color=colors[ph], label=ph, width=0.7)
        bottom = [b + w for b, w in zip(bottom, v)]
    ax.set_xticks(x)
    ax.set_xticklabels([r[0] for r in runs], rotation=30, ha="right", fontsize=8)
    ax.set_xlabel("disks (tiling of the packing)")
    ax.set_ylabel("per atom-step")
    ax.set_title(title)
    ax.grid(alpha=0.3, axis="y")
axes[0].legend(fontsize=8)
fig.suptitle("MD engine, one thread: cachegrind's counts per atom-step (deterministic; no prefetch, no L3)")
save(fig, sys.argv[2])
