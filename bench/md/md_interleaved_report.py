"""Medians of run_interleaved.sh CSV files (rows rep,n,cores,engine,atom_steps_per_s[,cpu_seconds,
rebuilds]), as tables: wall rates; where the rows carry them, CPU-time rates, the paired
(same-repetition) ratios and the list rebuilds per 1000 steps.
usage: md_interleaved_report.py [--steps NSTEPS] FILE.csv [FILE.csv ...]"""
import csv
import statistics
import sys
from collections import defaultdict

args = sys.argv[1:]
nsteps = 20000
if args and args[0] == "--steps":
    nsteps, args = int(args[1]), args[2:]
r = defaultdict(list)      # (n, cores, engine) -> wall rates, in repetition order
cpu = defaultdict(list)    # (n, cores, engine) -> CPU-time rates (atom-steps per CPU second, times cores)
reb = defaultdict(list)    # (n, cores, engine) -> rebuilds in the timed steps
rep = defaultdict(dict)    # (n, cores, engine) -> {rep: wall rate}
for f in args:
    for row in csv.DictReader(open(f)):
        k = (row["n"], row["cores"], row["engine"])
        a = float(row["atom_steps_per_s"])
        r[k].append(a)
        rep[k][(f, row["rep"])] = a
        c = row.get("cpu_seconds") or ""
        if c:
            cpu[k].append(int(row["n"]) * nsteps / float(c) * int(row["cores"]))
        b = row.get("rebuilds") or ""
        if b:
            reb[k].append(float(b))
med = {k: statistics.median(v) for k, v in r.items()}
M = lambda n, c, e: med.get((n, c, e), float("nan"))
has_s = any(k[2] == "after_stress" for k in med)
sizes = sorted({k[0] for k in med}, key=int)
print("Wall-clock rates (medians):\n")
print("| N | cores | reps | before | after | after / before |" + (" after, stress every step |" if has_s else "") +
      " LAMMPS harm/disk | after / LAMMPS | before, aging on | after, aging on | aging on slower by (after) |")
print("|---|---|---|---|---|---|" + ("---|" if has_s else "") + "---|---|---|---|---|")
for n in sizes:
    for c in ("1", "2"):
        b, a, l = M(n, c, "before"), M(n, c, "after"), M(n, c, "lammps_harm_disk")
        ba, aa = M(n, c, "before_aging"), M(n, c, "after_aging")
        reps = len(r.get((n, c, "after"), []))
        s = f" {M(n, c, 'after_stress')/1e6:.1f} M |" if has_s else ""
        print(f"| {n} | {c} | {reps} | {b/1e6:.1f} M | {a/1e6:.1f} M | {a/b:.2f} |{s} {l/1e6:.1f} M | {a/l:.2f} |"
              f" {ba/1e6:.1f} M | {aa/1e6:.1f} M | {100*(1-aa/a):.0f} % |")
print()
for n in sizes:
    for e in ("before", "after"):
        one, two = r.get((n, "1", e), []), r.get((n, "2", e), [])
        if one and two:
            per = ", ".join(f"{t/o:.2f}" for o, t in zip(one, two))
            print(f"- N = {n}, {e}: two cores / one core (medians) {M(n, '2', e)/M(n, '1', e):.2f}; per rep {per}")
if cpu:
    cm = {k: statistics.median(v) for k, v in cpu.items()}
    C = lambda n, c, e: cm.get((n, c, e), float("nan"))
    print("\nCPU-time rates (atom-steps per CPU second of the process, times the cores; medians;"
          " insensitive to being descheduled, not to a shared core's slowdown):\n")
    print("| N | cores | before | after | after / before | before, aging on | after, aging on | aging on slower by (after) |")
    print("|---|---|---|---|---|---|---|---|")
    for n in sizes:
        for c in ("1", "2"):
            b, a, ba, aa = C(n, c, "before"), C(n, c, "after"), C(n, c, "before_aging"), C(n, c, "after_aging")
            print(f"| {n} | {c} | {b/1e6:.1f} M | {a/1e6:.1f} M | {a/b:.2f} | {ba/1e6:.1f} M | {aa/1e6:.1f} M | {100*(1-aa/a):.0f} % |")

def paired(n, c, num, den):
    x, y = rep.get((n, c, num), {}), rep.get((n, c, den), {})
    v = [x[k] / y[k] for k in x if k in y]
    return v

print("\nPaired ratios (the two runs of a ratio ran back to back; median [all]):\n")
for n in sizes:
    for c in ("1", "2"):
        parts = []
        for label, num, den in (("after / before", "after", "before"),
                                ("after / LAMMPS", "after", "lammps_harm_disk"),
                                ("after aging on / off", "after_aging", "after"),
                                ("before aging on / off", "before_aging", "before"),
                                ("after aging on / before aging on", "after_aging", "before_aging")):
            v = paired(n, c, num, den)
            if v:
                parts.append(f"{label} {statistics.median(v):.2f} [{', '.join(f'{t:.2f}' for t in v)}]")
        print(f"- N = {n}, {c} core{'s' if c == '2' else ''}: " + "; ".join(parts))
    v = [t / o for o, t in zip(r.get((n, "1", "after"), []), r.get((n, "2", "after"), []))]
if reb:
    print("\nList rebuilds per 1000 timed steps (medians):\n")
    for n in sizes:
        items = [f"{e} {1000*statistics.median(reb[(n, '1', e)])/nsteps:.1f}"
                 for e in ("before", "after", "before_aging", "after_aging") if (n, "1", e) in reb]
        print(f"- N = {n}: " + ", ".join(items))
