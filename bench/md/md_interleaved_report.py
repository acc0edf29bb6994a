"""Medians of run_interleaved.sh CSV files (rows rep,n,cores,engine,atom_steps_per_s), as a table.
usage: md_interleaved_report.py FILE.csv [FILE.csv ...]"""
import csv
import statistics
import sys
from collections import defaultdict

r = defaultdict(list)
for f in sys.argv[1:]:
    for row in csv.DictReader(open(f)):
        r[(row["n"], row["cores"], row["engine"])].append(float(row["atom_steps_per_s"]))
med = {k: statistics.median(v) for k, v in r.items()}
M = lambda n, c, e: med.get((n, c, e), float("nan"))
has_s = any(k[2] == "after_stress" for k in med)
print("| N | cores | reps | before | after | after / before |" + (" after, stress every step |" if has_s else "") +
      " LAMMPS harm/disk | after / LAMMPS | before, aging on | after, aging on | aging on slower by (after) |")
print("|---|---|---|---|---|---|" + ("---|" if has_s else "") + "---|---|---|---|---|")
for n in sorted({k[0] for k in med}, key=int):
    for c in ("1", "2"):
        b, a, l = M(n, c, "before"), M(n, c, "after"), M(n, c, "lammps_harm_disk")
        ba, aa = M(n, c, "before_aging"), M(n, c, "after_aging")
        reps = len(r.get((n, c, "after"), []))
        s = f" {M(n, c, 'after_stress')/1e6:.1f} M |" if has_s else ""
        print(f"| {n} | {c} | {reps} | {b/1e6:.1f} M | {a/1e6:.1f} M | {a/b:.2f} |{s} {l/1e6:.1f} M | {a/l:.2f} |"
              f" {ba/1e6:.1f} M | {aa/1e6:.1f} M | {100*(1-aa/a):.0f} % |")
print()
for n in sorted({k[0] for k in med}, key=int):
    for e in ("before", "after"):
        one, two = r.get((n, "1", e), []), r.get((n, "2", e), [])
        if one and two:
            per = ", ".join(f"{t/o:.2f}" for o, t in zip(one, two))
            print(f"- N = {n}, {e}: two cores / one core (medians) {M(n, '2', e)/M(n, '1', e):.2f}; per rep {per}")
