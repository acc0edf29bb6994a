#!/bin/bash
# bench/machine_probes/size_scan.sh -- the engine's cost per atom-step against N, one core.
#
# usage: bench/machine_probes/size_scan.sh BUILD_DIR PACKING.xyz [REPS=3] [OUT=size_scan] [CPU=1]
# BUILD_DIR: a build with -DAGINGSHEAR_BENCHMARKS=ON. The packing (the 3000-disk bench packing of
# run_lammps_bench.sh, say) is tiled K times in x and M times in y (md_bench's tile argument KxM)
# for N from 1 to 25 times its size, 24000 / (K M) steps each (at least 1500), so that each run
# takes about a second. Every repetition runs all sizes in a shuffled order, pinned to CPU
# (default 1), and each size run sits between two runs of the untiled packing (8000 steps): the
# VM's vCPUs change speed for a minute at a time, so the cost is also given relative to the mean
# of those two neighbours. Writes OUT.csv (columns: n,tiles,rep,steps,ns_per_atom_step,
# ref_ns_per_atom_step,relative,bytes_per_particle) and OUT.png (md_size_scan.py).
set -euo pipefail
if (( $# < 2 )); then sed -n 3,13p "$0"; exit 2; fi
build=$1 packing=$2 reps=${3:-3} out=${4:-size_scan} cpu=${5:-1}
bench=$build/bench/md/md_bench
[[ -x $bench ]] || { echo "size_scan: $bench missing (build with -DAGINGSHEAR_BENCHMARKS=ON)" >&2; exit 2; }
[[ -r $packing ]] || { echo "size_scan: cannot read $packing" >&2; exit 2; }
here=$(cd "$(dirname "$0")" && pwd)
tiles=(1x1 2x1 1x2 2x2 3x2 2x3 4x2 3x3 5x2 4x3 3x4 5x3 4x4 6x3 5x4 6x4 5x5)
echo "n,tiles,rep,steps,ns_per_atom_step,ref_ns_per_atom_step,relative,bytes_per_particle" > "$out.csv"
ns_of() {  # ns_of TILES STEPS -> "ns_per_atom_step bytes_per_particle"
  local line rate bpp
  line=$(taskset -c "$cpu" "$bench" "$packing" "$2" 1 0 200 0.002 "$1")
  IFS=, read -r _ _ _ _ _ rate _ bpp _ <<< "$line"
  python3 -c "print(f'{1e9 / $rate:.3f} $bpp')"
}
for rep in $(seq "$reps"); do
  for t in $(printf '%s\n' "${tiles[@]}" | shuf); do
    k=$(( ${t%x*} * ${t#*x} ))
    steps=$(( 24000 / k > 1500 ? 24000 / k : 1500 ))
    read -r r0 _ <<< "$(ns_of 1x1 8000)"
    read -r ns bpp <<< "$(ns_of "$t" "$steps")"
    read -r r1 _ <<< "$(ns_of 1x1 8000)"
    n0=$(head -1 "$packing" | tr -d ' ')
    row=$(python3 -c "
ref = 0.5 * ($r0 + $r1)
print(f'{$n0 * $k},$t,$rep,$steps,{$ns:.2f},{ref:.2f},{$ns / ref:.3f},$bpp')")
    echo "$row" >> "$out.csv"
    echo "rep $rep: $row" >&2
  done
done
py=${AGINGSHEAR_PYTHON:-$( [[ -x /usr/bin/python3 ]] && echo /usr/bin/python3 || echo python3 )}
"$py" "$here/md_size_scan.py" "$out.csv" "$out.png"
echo "wrote $out.csv and $out.png"
