"""Work-precision diagram of the PT solvers (log error against log CPU time, one line per
solver) and the stability map of the fixed-step solvers (measured largest stable step against
Gmax for each k0, with the explicit-Euler/RK4 bound c / (2 Gmax + k0) drawn over it).

usage: pt_work_precision.py WP.csv WP.png MAP.csv MAP.png
"""
import csv
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from common import plt, save, usage  # noqa: E402

usage(4, "WP.csv WP.png MAP.csv MAP.png")


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


wp = rows(sys.argv[1])
fig, ax = plt.subplots(figsize=(7, 5))
styles = {"exact": ("k", "*"), "cvode": ("tab:blue", "o"), "gsl": ("tab:green", "s"),
          "rk4": ("tab:orange", "^"), "euler": ("tab:red", "v")}
floor = 1e-16
for solver, (color, marker) in styles.items():
    pts = [(float(r["cpu_seconds"]), max(float(r["rel_error"]), floor), float(r["setting"]))
           for r in wp if r["solver"] == solver and r["status"] == "ok"]
    if not pts:
        continue
    pts.sort(key=lambda p: p[2])
    ax.plot([p[0] for p in pts], [p[1] for p in pts], marker=marker, color=color, lw=1, ms=5,
            label=solver if solver != "exact" else "exact (reference; error floor shown)")
    bad = [r for r in wp if r["solver"] == solver and r["status"] != "ok"]
    if bad:
        ax.plot([], [], " ", label="%s: %d settings unstable" % (solver, len(bad)))
ax.set_xscale("log")
ax.set_yscale("log")
ax.set_xlabel("CPU time [s]")
ax.set_ylabel(r"relative error of $\langle\sigma\rangle$ vs exact")
ax.set_title("PT work-precision (same landscape and wells)")
ax.grid(alpha=0.3, which="both")
ax.legend(fontsize=8)
save(fig, sys.argv[2])

mp = rows(sys.argv[3])
fig, axes = plt.subplots(1, 2, figsize=(11, 4.5), sharey=True)
for ax, solver in zip(axes, ("euler", "rk4")):
    sel = [r for r in mp if r["solver"] == solver]
    k0s = sorted({float(r["k0"]) for r in sel})
    for i, k in enumerate(k0s):
        pts = sorted((float(r["gmax"]), float(r["dt_measured"]), float(r["dt_theory"]))
                     for r in sel if float(r["k0"]) == k)
        color = plt.cm.viridis(i / max(1, len(k0s) - 1))
        ax.plot([p[0] for p in pts], [p[1] for p in pts], "o", color=color, label="measured, k0 = %g" % k)
        ax.plot([p[0] for p in pts], [p[2] for p in pts], "-", color=color, lw=1)
    c = "2" if solver == "euler" else "2.785"
    ax.plot([], [], "k-", lw=1, label=r"theory $dt < %s/(2G_{max}+k_0)$" % c)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(r"$G_{max}$")
    ax.set_title(solver)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)
axes[0].set_ylabel("largest stable step dt")
save(fig, sys.argv[4])
