"""MD shear trace: shear stress sigma_xy (interaction part, the paper's sigma) against strain,
with the normal stress p_yy held by the barostat, L_y and the mean contact G.
usage: md_trace.py trace.csv out.png"""
import sys

from common import plt, read_csv, save, usage

usage(2, "trace.csv out.png")
d = read_csv(sys.argv[1])
fig, ax = plt.subplots(3, 1, figsize=(7, 7.5), sharex=True)
g = d["strain"]
# a run with a rest (rate 0: md stop) is drawn against time, where the strain stands still
still = sum(1 for a, b in zip(g, g[1:]) if b <= a)
xlabel = r"strain $\dot\gamma t$"
if still > 0.1 * len(g):
    g = d["t"]
    xlabel = "time"
ax[0].plot(g, d["sigma_xy"], lw=0.8, color="C0", label=r"$\sigma_{xy}$ (interaction)")
if "sigma_xy_diss" in d:
    ax[0].plot(g, d["sigma_xy_diss"], lw=0.6, color="C1", alpha=0.7, label=r"dissipative $\sum f_x\,dy$")
ax[0].set_ylabel("shear stress")
ax[0].legend(fontsize=8)
ax[1].plot(g, d["p_yy"], lw=0.6, color="C2", label=r"$p_{yy}$")
ax[1].plot(g, d["p_xx"], lw=0.6, color="C3", alpha=0.7, label=r"$p_{xx}$")
ax[1].set_ylabel("pressure")
ax[1].legend(fontsize=8)
ax2 = ax[2].twinx()
ax[2].plot(g, d["l_y"], color="C4", lw=0.8)
ax[2].set_ylabel(r"$L_y$", color="C4")
ax2.plot(g, d["mean_g"], color="C5", lw=0.8)
ax2.set_ylabel("mean G of contacts", color="C5")
ax[2].set_xlabel(xlabel)
fig.suptitle("MD shear trace")
save(fig, sys.argv[2])
