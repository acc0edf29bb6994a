"""Writes bench/results/md_bench.md from md_lammps.csv and md_scaling.csv (run_lammps_bench.sh)."""
import csv
import platform
import subprocess
import sys

rows = list(csv.DictReader(open(sys.argv[1])))
scal = list(csv.DictReader(open(sys.argv[2])))
nsteps = sys.argv[3]
rate = {(r["n"], r["cores"], r["engine"]): float(r["atom_steps_per_s"]) for r in rows}
cpu = subprocess.run(["sh", "-c", "grep -m1 'model name' /proc/cpuinfo | cut -d: -f2"],
                     capture_output=True, text=True).stdout.strip()
print("# MD speed: agingshear against LAMMPS (one run each, interleaved)\n")
print(f"Machine: {cpu}, {platform.machine()}; {nsteps} timed steps, dt 0.01, gdot 0.002, skin 0.5,"
      " V0 = 0 (repulsion + dissipation), packings prepared by `agingshear md prepare` at P = 0.2."
      " The machine is shared with other work: rates are wall-clock atom-steps per second of one run,"
      " so compare the columns of a row (run back to back), not rows of different runs.\n")
print("| N | cores | agingshear | aging on | LAMMPS harm/disk | LAMMPS gran/hooke | ours / harm/disk | ours / gran/hooke | aging on: slower by |")
print("|---|---|---|---|---|---|---|---|---|")
for n in ("3000", "30000"):
    for c in ("1", "2"):
        k = lambda e: rate.get((n, c, e), float("nan"))
        o, a, l, g = k("agingshear"), k("agingshear_aging"), k("lammps_harm_disk"), k("lammps_gran_hooke")
        print(f"| {n} | {c} | {o/1e6:.1f} M | {a/1e6:.1f} M | {l/1e6:.1f} M | {g/1e6:.1f} M | {o/l:.2f} | {o/g:.2f} | {100*(1-a/o):.0f} % |")
print()
for n in ("3000", "30000"):
    o1, o2 = rate.get((n, "1", "agingshear")), rate.get((n, "2", "agingshear"))
    if o1 and o2:
        print(f"- N = {n}: two cores give {o2/o1:.2f} times our one-core throughput.")
print("\n## Cost per atom-step against N (one core, tiled packing) and memory\n")
print("| N | M atom-steps/s | ns per atom-step | engine bytes/particle | max RSS bytes/particle |")
print("|---|---|---|---|---|")
for r in scal:
    ns = r["ns_per_atom_step"]
    print(f"| {r['n']} | {float(r['atom_steps_per_s'])/1e6:.1f} | {float(ns):.1f} |" if ns else f"| {r['n']} | {float(r['atom_steps_per_s'])/1e6:.1f} | - |",
          f" {float(r['engine_bytes_per_particle']):.0f} | {float(r['max_rss_bytes_per_particle']):.0f} |")
