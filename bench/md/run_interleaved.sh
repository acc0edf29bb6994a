#!/bin/bash
# bench/md/run_interleaved.sh -- before/after/LAMMPS, interleaved, several repetitions (medians).
# usage: run_interleaved.sh BASE_BENCH NEW_BENCH REPS_3000 REPS_30000 [NSTEPS=20000] [NWARM=1000]
# Prints CSV: rep,n,cores,engine,atom_steps_per_s,cpu_seconds,rebuilds (wall rate; process CPU
# time and list rebuilds of the timed steps from md_bench, empty for LAMMPS). Packings and LAMMPS
# as run_lammps_bench.sh.
# AFTER_STRESS=1 adds after_stress (NEW_BENCH with the stress on every step, md_bench's 8th
# argument); SIZES="3000 30000" (default) picks the system sizes; PIN_CPU=K runs every one-core
# run (ours and LAMMPS) on CPU K (taskset), so that the two binaries of a pair share a core (on
# a VM whose cores differ in speed from moment to moment); empty (default): no pinning.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
base=$1 new=$2 r3=$3 r30=$4 nsteps=${5:-20000} nwarm=${6:-1000}
peers=${AGINGSHEAR_PEERS:-$root/../shared/peers/lammps}
work=${AGINGSHEAR_BENCH_WORK:-/tmp/agingshear-bench-md}
lean=$work/lmp_harm_disk
mpirun=(mpirun --allow-run-as-root --oversubscribe)
pin() {  # pin CORES -> taskset prefix for one-core runs
  if [[ $1 == 1 && -n ${PIN_CPU:-} ]]; then echo "taskset -c $PIN_CPU"; fi
}
lammps() {
  local np=$1 data=$2 log=$work/lmp_il.log
  $(pin "$np") "${mpirun[@]}" -np "$np" "$lean" -in "$peers/in.shear" -var data "$data" -var pair "harm/disk 2.0 0.3" \
    -var skin 0.5 -var nwarm "$nwarm" -var nsteps "$nsteps" -log "$log" -screen none >/dev/null
  local t n
  t=$(grep "^Loop time" "$log" | tail -1 | awk '{print $4}')
  n=$(grep "^Loop time" "$log" | tail -1 | awk '{print $(NF-1)}')
  echo "$(python3 -c "print($n * $nsteps / $t)"),,"
}
# ours BENCH XYZ CORES V0 [STRESS] -> rate,cpu_seconds,rebuilds
ours() { OMP_PROC_BIND=false $(pin "$3") "$1" "$2" "$nsteps" "$3" "$4" "$nwarm" 0.002 1 "${5:-0}" | cut -d, -f6,7,9 | awk -F, '{print $1","$3","$2}'; }
echo "rep,n,cores,engine,atom_steps_per_s,cpu_seconds,rebuilds"
for n in ${SIZES:-3000 30000}; do
  reps=$r3; [[ $n == 30000 ]] && reps=$r30
  xyz=$work/p$n/packing.xyz data=$work/p$n/packing.data
  for rep in $(seq 1 "$reps"); do
    for cores in 1 2; do
      echo "$rep,$n,$cores,before,$(ours "$base" "$xyz" $cores 0)"
      echo "$rep,$n,$cores,after,$(ours "$new" "$xyz" $cores 0)"
      [[ ${AFTER_STRESS:-0} == 1 ]] && echo "$rep,$n,$cores,after_stress,$(ours "$new" "$xyz" $cores 0 1)"
      echo "$rep,$n,$cores,lammps_harm_disk,$(lammps $cores "$data")"
      echo "$rep,$n,$cores,before_aging,$(ours "$base" "$xyz" $cores 0.01)"
      echo "$rep,$n,$cores,after_aging,$(ours "$new" "$xyz" $cores 0.01)"
    done
  done
done
