"""MD rate steps (the paper's v1_v2): (a) the whole stress trace against strain with the slow
half cycles shaded; (b) the cycles superposed against the strain since the cycle's first step
(slow half, then fast half), the mean over the cycles thick black, with the steady values,
the overshoot and the undershoot.
usage: md_ratestep.py RUN_DIR  (reads trace.csv, ratestep_cycles.csv, ratestep_mean.csv,
ratestep.csv, run.json; writes ratestep.png)"""
import json
import math
import os
import sys

from common import plt, read_csv, save, usage

usage(1, "RUN_DIR")
run = sys.argv[1]
trace = read_csv(os.path.join(run, "trace.csv"))
cyc = read_csv(os.path.join(run, "ratestep_cycles.csv"))
mean = read_csv(os.path.join(run, "ratestep_mean.csv"))
info = json.load(open(os.path.join(run, "run.json")))
res = info["results"]
par = info["parameters"] if "parameters" in info else info.get("params", {})
sched = res["schedule"]
dt = 0.01
try:
    dt = par["md"]["dt"]
except (KeyError, TypeError):
    pass
rates = sorted({s["rate"] for s in sched})
slow, fast = rates[0], rates[-1]
step_strain = max(cyc["strain_since_step"]) * 1.0
# half-cycle length from the bins: the last centre is (bins - 1/2) / bins of it
nb = sum(1 for c, r in zip(cyc["cycle"], cyc["rate"]) if c == 0 and r == slow)
step_strain = step_strain * nb / (nb - 0.5)

fig, ax = plt.subplots(2, 1, figsize=(8, 8))
a = ax[0]
a.plot(trace["strain"], trace["sigma_xy"], lw=0.5, color="C0")
for s in sched:
    if s["label"] != "warmup" and s["rate"] == slow:
        # strain at the segment's start and end from the trace's steps
        st = [g for g, k in zip(trace["strain"], trace["step"]) if s["begin_step"] <= k <= s["end_step"]]
        if st:
            a.axvspan(min(st), max(st), color="0.88", lw=0)
a.set_xlabel(r"strain $\gamma$")
a.set_ylabel(r"$\sigma$")
a.set_title(r"(a) stress; shaded: $\dot\gamma$ = %g, else %g" % (slow, fast), fontsize=10)

b = ax[1]
ncyc = int(max(cyc["cycle"])) + 1
cmap = plt.get_cmap("viridis")
for c in range(ncyc):
    xs, ys = [], []
    for r in (slow, fast):
        off = 0.0 if r == slow else step_strain
        for cc, rr, x, y in zip(cyc["cycle"], cyc["rate"], cyc["strain_since_step"], cyc["sigma"]):
            if cc == c and rr == r:
                xs.append(x + off)
                ys.append(y)
    b.plot(xs, ys, lw=0.8, color=cmap(c / max(1, ncyc - 1)), alpha=0.8, label="cycle %d" % (c + 1))
xs, ys, es = [], [], []
for r in (slow, fast):
    off = 0.0 if r == slow else step_strain
    for rr, x, y, e in zip(mean["rate"], mean["strain_since_step"], mean["sigma_mean"], mean["sigma_std"]):
        if rr == r:
            xs.append(x + off)
            ys.append(y)
            es.append(e)
b.plot(xs, ys, lw=2.5, color="k", label="mean")
b.axvline(step_strain, color="0.5", lw=0.8, ls=":")
for r, key, lo, hi in ((slow, "sigma_ss_slow", 0, step_strain), (fast, "sigma_ss_fast", step_strain, 2 * step_strain)):
    v = res.get(key)
    if v is not None and math.isfinite(v):
        b.hlines(v, lo + 0.5 * step_strain, hi, colors="r", lw=1.2, ls="--")
b.set_xlabel("strain since the step to %g (the step to %g at %g)" % (slow, fast, step_strain))
b.set_ylabel(r"$\sigma$")
txt = ("weakening $\\sigma_{ss}(%g) - \\sigma_{ss}(%g)$ = %.4f $\\pm$ %.4f\n"
       "overshoot %.4f $\\pm$ %.4f, undershoot %.4f $\\pm$ %.4f (over the cycles)") % (
    slow, fast, res["weakening"], res["weakening_sem"], res["overshoot"], res["overshoot_sem"],
    res["undershoot"], res["undershoot_sem"])
b.set_title("(b) %d cycles superposed\n" % ncyc + txt, fontsize=9)
b.legend(fontsize=7, ncol=4)
save(fig, os.path.join(run, "ratestep.png"))
