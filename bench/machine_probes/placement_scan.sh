#!/bin/bash
# bench/machine_probes/placement_scan.sh -- the engine's two-thread speed-up against the cross-vCPU latency.
#
# usage: bench/machine_probes/placement_scan.sh BUILD_DIR PACKING.xyz SAMPLES [STEPS=20000] [OUT=placement]
# BUILD_DIR: a build with -DAGINGSHEAR_BENCHMARKS=ON (uses bench/md/md_bench and bench/machine_probes/md_pingpong).
# Each sample: the cache-line round trip between CPU 0 and CPU 1 (md_pingpong), md_bench on two
# threads, md_bench on one thread pinned to CPU 0 and then to CPU 1, the round trip again. On a VM
# the host moves the two vCPUs, so both the round trip and each vCPU's speed change by the minute;
# the speed-up is taken against the faster one-thread run of the same sample. Writes
# OUT.csv (columns: time_utc,round_trip_before_ns,round_trip_after_ns,rate_2t,rate_1t_cpu0,
# rate_1t_cpu1,speedup_vs_best,other_busy_s; rates in atom-steps per second, other_busy_s the CPU
# time the rest of the machine used during the two-thread run: /proc/stat's busy time less the
# run's own user and system time) and OUT.png (md_placement.py).
set -euo pipefail
if (( $# < 3 )); then sed -n 3,12p "$0"; exit 2; fi
build=$1 packing=$2 samples=$3 steps=${4:-20000} out=${5:-placement}
bench=$build/bench/md/md_bench pp=$build/bench/machine_probes/md_pingpong
for f in "$bench" "$pp"; do [[ -x $f ]] || { echo "placement_scan: $f missing (build with -DAGINGSHEAR_BENCHMARKS=ON)" >&2; exit 2; }; done
[[ -r $packing ]] || { echo "placement_scan: cannot read $packing" >&2; exit 2; }
here=$(cd "$(dirname "$0")" && pwd)
tf=$(mktemp); trap 'rm -f "$tf"' EXIT
busy() { awk '/^cpu /{print $2+$3+$4+$6+$7+$8}' /proc/stat; }
echo "time_utc,round_trip_before_ns,round_trip_after_ns,rate_2t,rate_1t_cpu0,rate_1t_cpu1,speedup_vs_best,other_busy_s" > "$out.csv"
for k in $(seq "$samples"); do
  p0=$("$pp" 0 1 100000 | cut -d, -f2)
  b0=$(busy)
  line=$(/usr/bin/time -o "$tf" -f "%U %S" "$bench" "$packing" "$steps" 2 0)
  b1=$(busy)
  r2=$(echo "$line" | cut -d, -f6) cpu2=$(awk '{print $1 + $2}' "$tf")
  a=$(taskset -c 0 "$bench" "$packing" "$steps" 1 0 | cut -d, -f6)
  b=$(taskset -c 1 "$bench" "$packing" "$steps" 1 0 | cut -d, -f6)
  p1=$("$pp" 0 1 100000 | cut -d, -f2)
  row=$(python3 -c "
r2, a, b = $r2, $a, $b
other = ($b1 - $b0) / 100.0 - $cpu2
print(f'$(date -u +%H:%M:%S),$p0,$p1,{r2:.4e},{a:.4e},{b:.4e},{r2 / max(a, b):.4f},{max(other, 0.0):.2f}')")
  echo "$row" >> "$out.csv"
  echo "sample $k/$samples: $row" >&2
done
# the plot's interpreter as the suite's (core/src/plot.cpp): $AGINGSHEAR_PYTHON, else Debian's
py=${AGINGSHEAR_PYTHON:-$( [[ -x /usr/bin/python3 ]] && echo /usr/bin/python3 || echo python3 )}
"$py" "$here/md_placement.py" "$out.csv" "$out.png"
echo "wrote $out.csv and $out.png"
