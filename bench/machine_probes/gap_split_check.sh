#!/bin/bash
# bench/machine_probes/gap_split_check.sh -- does the data crossing between the two threads cost the
# two-thread step at small N?
#
# usage: bench/machine_probes/gap_split_check.sh BUILD_DIR PACKING.xyz [REPS=6] [STEPS=5000]
# From the packing (the 3000-disk bench packing, say) it keeps the 2816 lowest disks (11 blocks
# of 256) and stacks two copies in y with an empty strip of about 10 above each, so that no pair
# joins the two copies. A: as built, the two-thread split fixed at block 11 (MD_BENCH_SPLIT), so
# each thread owns one copy and no pair, position or pair force crosses between the threads.
# B: the same system shifted by half a copy in y, so that the threads' boundaries cut through
# packed disks. Same N, same work; A/B pairs (order alternating) of md_bench on two threads,
# with one-thread runs on each CPU and the cache-line round trip (md_pingpong) beside them.
set -euo pipefail
if (( $# < 2 )); then sed -n 3,14p "$0"; exit 2; fi
build=$1 packing=$2 reps=${3:-6} steps=${4:-5000}
bench=$build/bench/md/md_bench pp=$build/bench/machine_probes/md_pingpong
for f in "$bench" "$pp"; do [[ -x $f ]] || { echo "gap_split_check: $f missing (build with -DAGINGSHEAR_BENCHMARKS=ON)" >&2; exit 2; }; done
[[ -r $packing ]] || { echo "gap_split_check: cannot read $packing" >&2; exit 2; }
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
python3 - "$packing" "$work" <<'PY'
import re, sys
lines = open(sys.argv[1]).read().splitlines()
n, hdr = int(lines[0]), lines[1]
rows = sorted((l.split() for l in lines[2:2 + n]), key=lambda r: float(r[2]))
keep = rows[:2816]
m = re.search(r'Lattice="(\S+) 0 0 0 (\S+) 0 0 0 1"', hdr)
lx, ly = m.group(1), float(m.group(2))
h = ly + 4.0  # one copy and its empty strip (the removed top rows plus 4)
for name, shift in (("A", 0.0), ("B", h / 2)):
    out = []
    for t in range(2):
        for r in keep:
            r = list(r)
            r[2] = repr((float(r[2]) + t * h + shift) % (2 * h))
            r[-1] = str(len(out))
            out.append(" ".join(r))
    head = hdr.replace(m.group(0), 'Lattice="%s 0 0 0 %r 0 0 0 1"' % (lx, 2 * h))
    open("%s/%s.xyz" % (sys.argv[2], name), "w").write("%d\n%s\n%s\n" % (len(out), head, "\n".join(out)))
PY
declare -A r2
for rep in $(seq "$reps"); do
  rt=$("$pp" 0 1 100000 | cut -d, -f2)
  if (( rep % 2 )); then order="A B"; else order="B A"; fi
  for c in $order; do
    r2[$c]=$(MD_BENCH_SPLIT=11 "$bench" "$work/$c.xyz" "$steps" 2 0 500 | cut -d, -f6)
    r1=$(taskset -c 1 "$bench" "$work/$c.xyz" "$steps" 1 0 500 | cut -d, -f6)
    r0=$(taskset -c 0 "$bench" "$work/$c.xyz" "$steps" 1 0 500 | cut -d, -f6)
    python3 -c "print(f'pair $rep, round trip $rt ns, $c: 2T {${r2[$c]} / 1e6:.1f} M, 1T CPU 0 {$r0 / 1e6:.1f} M, CPU 1 {$r1 / 1e6:.1f} M, 2T / faster 1T {${r2[$c]} / max($r0, $r1):.3f}')"
  done
  python3 -c "print(f'pair $rep: 2T A / B {${r2[A]} / ${r2[B]}:.3f}')"
done
