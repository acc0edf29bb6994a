"""agingshear compare: compare_curves.png (every curve in the reference's units after the map, and
the map's residuals) and compare_lever.png (the lever rule predicted by the mean field against the
measured band shares), from curves.csv, residuals.csv and lever.csv of the run folder.

usage: compare.py OUT_DIR REFERENCE_LABEL
"""
import csv
import math
import os
import sys

from common import plt, save, usage

usage(2, "OUT_DIR REFERENCE_LABEL")
out, ref = sys.argv[1], sys.argv[2]


def rows(name):
    path = os.path.join(out, name)
    if not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def num(v):
    try:
        return float(v)
    except ValueError:
        return float("nan")


COLOURS = {"pt": "tab:blue", "stack": "tab:green", "md": "tab:red", "file": "tab:purple"}


def colour(label):
    if label.startswith("pt fit"):
        return "black"
    base = label.split()[0].split("-")[0]
    c = COLOURS.get(base, "tab:gray")
    if "-" in label.split()[0]:
        c = "tab:orange" if base == "md" else "tab:cyan"
    return c


# compare_curves.png
curves = {}
for r in rows("curves.csv"):
    curves.setdefault(r["curve"], []).append(r)
res = {}
for r in rows("residuals.csv"):
    res.setdefault((r["curve"], r["aging"]), []).append(r)
fig, (ax, axr) = plt.subplots(2, 1, figsize=(8, 8), gridspec_kw={"height_ratios": [3, 1.3]}, sharex=True)
for name, pts in curves.items():
    x = [num(p["rate"]) for p in pts]
    y = [num(p["sigma_mean"]) for p in pts]
    s = [num(p["sigma_std"]) for p in pts]
    e = [num(p["sigma_sem"]) for p in pts]
    aging = pts[0]["aging"] == "1"
    c = colour(name)
    ax.fill_between(x, [a - b for a, b in zip(y, s)], [a + b for a, b in zip(y, s)], color=c, alpha=0.08 if aging else 0.05)
    ax.errorbar(x, y, yerr=e, color=c, ls="-" if aging else "--", marker="o" if aging else "s", ms=4, capsize=2,
                label=name + ("" if name.split()[0] == ref else " (mapped)"))
ax.set_xscale("log")
# the reference's stress range (mapped curves can run far beyond it)
ry = [num(p["sigma_mean"]) + k * num(p["sigma_std"]) for name, pts in curves.items() if name.split()[0] == ref
      for p in pts for k in (-1, 1)]
ry = [v for v in ry if math.isfinite(v)]
if ry:
    lo, hi = min(ry), max(ry)
    ax.set_ylim(lo - 0.3 * (hi - lo), hi + 0.3 * (hi - lo))
ax.set_ylabel("sigma (" + ref + " units)")
ax.set_title("flow curves in " + ref + "'s units (bars: sem; bands: +-dsigma)")
ax.legend(fontsize=8)
ax.grid(alpha=0.3)
for (name, aging), pts in res.items():
    x = [num(p["rate"]) for p in pts]
    y = [num(p["residual"]) for p in pts]
    axr.plot(x, y, color=colour(name), ls="-" if aging == "1" else "--", marker="o" if aging == "1" else "s", ms=4,
             label=name + (" aging" if aging == "1" else " noaging"))
fit = rows("fit_residuals.csv")
if fit:
    axr.plot([num(p["rate"]) for p in fit], [num(p["residual"]) for p in fit], color="black", marker="D", ms=4,
             label="pt fit aging")
axr.axhspan(-2, 2, color="0.85", alpha=0.5)
axr.axhline(0, color="k", lw=0.6)
axr.set_yscale("symlog", linthresh=2)
axr.set_xlabel("gdot (" + ref + " units)")
axr.set_ylabel("(ref - mapped) / err")
axr.legend(fontsize=7)
axr.grid(alpha=0.3)
save(fig, os.path.join(out, "compare_curves.png"))

# compare_lever.png
lev = {}
for r in rows("lever.csv"):
    lev.setdefault(r["curve"], []).append(r)
if lev:
    fig, axes = plt.subplots(1, len(lev), figsize=(5.5 * len(lev), 4.5), squeeze=False)
    for ax, (name, pts) in zip(axes[0], lev.items()):
        x = [num(p["rate"]) for p in pts]
        share = [num(p["share"]) for p in pts]
        band = [p["band_regime"] == "1" for p in pts]
        ss = [p["stick_slip"] == "1" for p in pts]
        L = num(pts[0]["system_size"])
        for xi, yi, b, s in zip(x, share, band, ss):
            ax.plot([xi], [yi], "o", color=colour(name), mfc=colour(name) if b else "none", ms=7)
        g0p = num(pts[0]["gdot_0_predicted"])
        g0m = num(pts[0]["gdot_0_measured"])
        lo, hi = min(x) / 1.5, max(x) * 1.5
        grid = [lo * (hi / lo) ** (k / 200) for k in range(201)]
        floor = min(v for v in share if v > 0) / 3 if any(v > 0 for v in share) else 1e-3

        def line(g0, style, text):
            gx = [g for g in grid if g / g0 >= floor]
            ax.plot(gx, [min(1, g / g0) for g in gx], style, label=text % g0)

        if math.isfinite(g0p):
            line(g0p, "b-", "mean field: gdot_0 = %.3g")
        if math.isfinite(g0m):
            line(g0m, "k:", "measured band rate: gdot_0 = %.3g")
        ax.plot([], [], "o", color=colour(name), label="band regime")
        ax.plot([], [], "o", color=colour(name), mfc="none", label="stick-slip or uniform")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("gdot")
        ax.set_ylabel("band share delta / L" + (" (L = %.4g)" % L if L > 0 else ""))
        ax.set_title(name + ": lever rule delta / L = gdot / gdot_0")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8, loc="lower right")
    save(fig, os.path.join(out, "compare_lever.png"))
