"""aging_curve.py CSV PNG KIND [COMPARE_CSV COMPARE_PNG]: draws G(s), G'(s), int G."""
import sys

from common import plt, read_csv, save, usage

usage(3, "aging_curve.csv aging_curve.png KIND [aging_compare.csv aging_compare.png]")
d = read_csv(sys.argv[1])
kind = sys.argv[3]
s = d["s"][1:]  # s = 0 cannot sit on a log axis
fig, axes = plt.subplots(1, 3, figsize=(12, 3.8))
for ax, key, label in zip(axes, ["g", "dg_ds", "integral"],
                          ["G(s)", "dG/ds", r"$\int_0^s G(u)\,du$"]):
    ax.plot(s, d[key][1:], lw=2)
    ax.set_xscale("log")
    ax.set_xlabel("age s")
    ax.set_ylabel(label)
    ax.grid(alpha=0.3)
axes[0].set_title(f"aging law: {kind}  (G(0) = {d['g'][0]:.4g})")
save(fig, sys.argv[2])

if len(sys.argv) >= 6:
    c = read_csv(sys.argv[4])
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    s = c["s"][1:]
    for key in c:
        if key.startswith("g_"):
            ax.plot(s, c[key][1:], lw=2, label=key[2:])
    ax.set_xscale("log")
    ax.set_xlabel("age s")
    ax.set_ylabel("G(s)")
    ax.set_title("aging laws with the configured parameters")
    ax.legend()
    ax.grid(alpha=0.3)
    save(fig, sys.argv[5])
