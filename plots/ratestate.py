"""The Dieterich-Ruina fit of a rate-step trace: the stress with the fitted law over it, and the
imposed rate.

usage: ratestate.py RATESTATE.csv STATS.json OUT.png
"""
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from common import plt, read_csv, save, usage  # noqa: E402

usage(3, "RATESTATE.csv STATS.json OUT.png")
d = read_csv(sys.argv[1])
with open(sys.argv[2]) as f:
    r = json.load(f)["ratestate"]
out = sys.argv[3]


def pm(k):
    v, e = r.get(k), r.get(k + "_err")
    if v is None:
        return "n/a"
    return "%.3g" % v + (r" $\pm$ %.2g" % e if e is not None else "")


fig, (ax, bx) = plt.subplots(2, 1, figsize=(11, 6), sharex=True, gridspec_kw={"height_ratios": [3, 1]})
ax.plot(d["t"], d["sigma"], lw=0.6, color="tab:blue", label="trace")
ax.plot(d["t"], d["fit"], lw=1.3, color="black", label="aging law + spring")
prot = r.get("protocol") or {}
extra = ""
if "a_minus_b" in prot:
    extra = "; the run's steady values: a - b = %.3g" % prot["a_minus_b"]
    if "a_minus_b_sem" in prot:
        extra += r" $\pm$ %.2g" % prot["a_minus_b_sem"]
ax.set_title("a = %s, b = %s, $D_c$ = %s, k = %s; a - b = %s%s" % (pm("a"), pm("b"), pm("dc"), pm("k"), pm("a_minus_b"), extra),
             loc="left", fontsize=9)
ax.set_ylabel(r"$\sigma$")
ax.legend(fontsize=8)
ax.grid(alpha=0.3)
bx.plot(d["t"], d["rate"], color="tab:red", lw=1.0, drawstyle="steps-post")
bx.set_yscale("log")
bx.set_ylabel("imposed rate")
bx.set_xlabel("t")
bx.grid(alpha=0.3, which="both")
save(fig, out)
