#!/bin/bash
# bench/machine_probes/split_probe.sh -- what the two-thread step costs beyond the work it splits.
#
# usage: bench/machine_probes/split_probe.sh BUILD_DIR PACKING.xyz SAMPLES [STEPS=20000] [OUT=split_probe]
# BUILD_DIR: a build with -DAGINGSHEAR_BENCHMARKS=ON (uses bench/md/md_bench and bench/machine_probes/md_pingpong).
# Each sample: the cache-line round trip between CPU 0 and CPU 1 (md_pingpong); md_bench on one
# thread pinned to CPU 0 and to CPU 1; md_bench on two threads (thread 0 on CPU 0, thread 1 on
# CPU 1) with the split of the blocks fixed (md::set_thread_split): all blocks on thread 0
# ("all": thread 1 only answers the signals), all but the last block on thread 0 ("one": thread 1
# takes the top block, so the two threads share both boundaries, the split and the periodic one,
# while thread 0 still does almost all the work), and the even split ("even").
# Read: all / 1T(CPU 0) is the cost of the two-thread code path (signals, the drift done ahead)
# with no data shared; one / all against its ideal nb / (nb - 1) is the cost of sharing the
# boundaries; even / max(1T) is the usual speed-up with a fixed even split.
# Writes OUT.csv (columns: time_utc,round_trip_ns,blocks,rate_1t_cpu0,rate_1t_cpu1,rate_all,
# rate_one,rate_even; atom-steps per second) and OUT.png (md_split_probe.py).
# The one-thread runs must not see GOMP_CPU_AFFINITY: libgomp pins the initial thread to the
# list's first CPU at start, over taskset's choice. It is set for the two-thread runs only.
set -euo pipefail
if (( $# < 3 )); then sed -n 3,19p "$0"; exit 2; fi
build=$1 packing=$2 samples=$3 steps=${4:-20000} out=${5:-split_probe}
bench=$build/bench/md/md_bench pp=$build/bench/machine_probes/md_pingpong
for f in "$bench" "$pp"; do [[ -x $f ]] || { echo "split_probe: $f missing (build with -DAGINGSHEAR_BENCHMARKS=ON)" >&2; exit 2; }; done
[[ -r $packing ]] || { echo "split_probe: cannot read $packing" >&2; exit 2; }
unset GOMP_CPU_AFFINITY OMP_PROC_BIND OMP_PLACES
here=$(cd "$(dirname "$0")" && pwd)
n=$(head -1 "$packing" | tr -d ' ')
nb=$(( (n + 255) / 256 ))
(( nb >= 4 )) || { echo "split_probe: $n disks are $nb blocks of 256; use at least 1024 disks" >&2; exit 2; }
rate() { cut -d, -f6; }
two() { GOMP_CPU_AFFINITY="0 1" MD_BENCH_SPLIT=$1 "$bench" "$packing" "$steps" 2 0 | rate; }
echo "time_utc,round_trip_ns,blocks,rate_1t_cpu0,rate_1t_cpu1,rate_all,rate_one,rate_even" > "$out.csv"
for k in $(seq "$samples"); do
  rt=$("$pp" 0 1 100000 | cut -d, -f2)
  a=$(taskset -c 0 "$bench" "$packing" "$steps" 1 0 | rate)
  b=$(taskset -c 1 "$bench" "$packing" "$steps" 1 0 | rate)
  all=$(two "$nb") one=$(two $((nb - 1))) even=$(two $((nb / 2)))
  row="$(date -u +%H:%M:%S),$rt,$nb,$a,$b,$all,$one,$even"
  echo "$row" >> "$out.csv"
  python3 -c "
a, b, al, on, ev, nb = $a, $b, $all, $one, $even, $nb
print(f'sample $k/$samples: round trip $rt ns; 1T {a / 1e6:.1f} / {b / 1e6:.1f} M; all / 1T(CPU 0) {al / a:.3f}; '
      f'one / all {on / al:.3f} (ideal {nb / (nb - 1):.3f}); even / faster 1T {ev / max(a, b):.3f}')" >&2
done
py=${AGINGSHEAR_PYTHON:-$( [[ -x /usr/bin/python3 ]] && echo /usr/bin/python3 || echo python3 )}
"$py" "$here/md_split_probe.py" "$out.csv" "$out.png"
echo "wrote $out.csv and $out.png"
