#!/bin/bash
# bench/machine_probes/cache_sim.sh -- simulated cache misses of the engine's step, per phase and atom-step.
#
# usage: bench/machine_probes/cache_sim.sh BUILD_DIR PACKING.xyz [TILES="1x1 2x2 3x3 4x3 3x4 4x4"]
#                              [ATOM_STEPS=5400000] [OUT=cache_sim]
# BUILD_DIR: a build with -DAGINGSHEAR_BENCHMARKS=ON (uses bench/md/md_bench). Each tiling KxM of
# the packing (md_bench's tile argument) runs one thread under valgrind's cachegrind, about
# ATOM_STEPS atom-steps (20 warm-up steps included), with a simulated first-level data cache and
# a simulated last level standing for this machine's private L2: CG_D1 (default 49152,12,64:
# 48 KiB, 12-way, 64-byte lines) and CG_LL (default 1048576,16,64: 1 MiB, 16-way). Cachegrind
# models neither hardware prefetch nor the L3, and runs the AVX2 clones (valgrind has no
# AVX-512), so its counts are not times; but they are the same on every run, which timings on
# this VM are not. Two runs at a time (one per core). Writes OUT.csv (columns:
# n,tiles,steps,phase,instr,d1_miss,ll_miss; per atom-step) and OUT.png (md_cache_sim.py).
# The phases, by function: kernel (entry_math*, log_zone*), pair_sums (force_range*: the batch
# set-up, the per-particle sums and the scatter), gather (run_forces: Newton's third law, the
# kick, the drift done ahead), drift (drift_*), rebuild (build_list, build_reverse), other.
set -euo pipefail
if (( $# < 2 )); then sed -n 3,20p "$0"; exit 2; fi
build=$1 packing=$2 tiles=${3:-"1x1 2x2 3x3 4x3 3x4 4x4"} atom_steps=${4:-5400000} out=${5:-cache_sim}
bench=$build/bench/md/md_bench
[[ -x $bench ]] || { echo "cache_sim: $bench missing (build with -DAGINGSHEAR_BENCHMARKS=ON)" >&2; exit 2; }
[[ -r $packing ]] || { echo "cache_sim: cannot read $packing" >&2; exit 2; }
command -v valgrind >/dev/null || { echo "cache_sim: valgrind missing (apt-get install valgrind)" >&2; exit 2; }
d1=${CG_D1:-49152,12,64} ll=${CG_LL:-1048576,16,64}
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
n0=$(head -1 "$packing" | tr -d ' ')
warm=20
read -ra tl <<< "$tiles"
for t in "${tl[@]}"; do  # all checked before any run starts
  [[ $t =~ ^[1-9][0-9]*x[1-9][0-9]*$ ]] || { echo "cache_sim: tiling '$t' is not KxM" >&2; exit 2; }
done
pids=() names=()
finish() {  # waits for the runs started so far; a failed one stops the script with its log
  for i in "${!pids[@]}"; do
    wait "${pids[$i]}" || { echo "cache_sim: the run of ${names[$i]} failed:" >&2; tail -5 "$work/${names[$i]}.log" >&2; exit 1; }
  done
  pids=() names=()
}
for t in "${tl[@]}"; do
  k=$(( ${t%x*} * ${t#*x} ))
  steps=$(( atom_steps / (n0 * k) - warm )); (( steps >= 10 )) || steps=10
  echo "$steps" > "$work/$t.steps"
  echo "cache_sim: $t ($(( n0 * k )) disks, $steps + $warm steps)" >&2
  valgrind --tool=cachegrind --cache-sim=yes --D1="$d1" --LL="$ll" --cachegrind-out-file="$work/$t.cg" \
    "$bench" "$packing" "$steps" 1 0 "$warm" 0.002 "$t" > "$work/$t.out" 2> "$work/$t.log" &
  pids+=($!) names+=("$t")
  (( ${#pids[@]} < 2 )) || finish
done
finish
python3 - "$work" "$out.csv" "$n0" "$warm" "${tl[@]}" <<'PY'
import re, sys
work, out, n0, warm, tiles = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), sys.argv[5:]
def phase(fn):
    for key, name in (("entry_math", "kernel"), ("log_zone", "kernel"), ("force_range", "pair_sums"),
                      ("drift_", "drift"), ("run_forces", "gather"), ("build_list", "rebuild"),
                      ("build_reverse", "rebuild")):
        if key in fn:
            return name
    return "other"
rows = ["n,tiles,steps,phase,instr,d1_miss,ll_miss"]
for t in tiles:
    kx, ky = map(int, t.split("x"))
    n = n0 * kx * ky
    steps = int(open(f"{work}/{t}.steps").read())
    events, sums, fn = None, {}, None
    for line in open(f"{work}/{t}.cg"):
        if line.startswith("events:"):
            events = line.split()[1:]
        elif line.startswith("fn="):
            fn = phase(line[3:])
        elif fn and line[:1].isdigit():
            v = [int(x) for x in line.split()[1:]]
            acc = sums.setdefault(fn, [0] * len(events))
            for i, x in enumerate(v):
                acc[i] += x
    ix = {e: i for i, e in enumerate(events)}
    per = 1.0 / (n * (steps + warm))
    for ph in ("kernel", "pair_sums", "gather", "drift", "rebuild", "other"):
        c = sums.get(ph, [0] * len(events))
        d1 = c[ix["D1mr"]] + c[ix["D1mw"]]
        ll = c[ix["DLmr"]] + c[ix["DLmw"]]
        rows.append(f"{n},{t},{steps},{ph},{c[ix['Ir']] * per:.2f},{d1 * per:.4f},{ll * per:.4f}")
open(out, "w").write("\n".join(rows) + "\n")
PY
py=${AGINGSHEAR_PYTHON:-$( [[ -x /usr/bin/python3 ]] && echo /usr/bin/python3 || echo python3 )}
"$py" "$here/md_cache_sim.py" "$out.csv" "$out.png"
echo "wrote $out.csv and $out.png"
