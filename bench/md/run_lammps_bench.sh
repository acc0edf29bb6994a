#!/bin/bash
# bench/md/run_lammps_bench.sh -- our MD engine against LAMMPS on the same workload, one script.
#
# Workload (shared/peers/lammps/README.md): 2D soft disks prepared by `agingshear md prepare` at
# pressure 0.2, repulsion + dissipation only (V0 = 0), gdot = 0.002, dt = 0.01, skin 0.5, fixed
# volume, NSTEPS timed steps after NWARM warm-up steps, N = 3000 and N = 30000, on one core and
# then two (LAMMPS: MPI ranks; ours: OpenMP threads). LAMMPS variants: stock gran/hooke and the
# lean harm/disk pair style (exactly our force) built by shared/peers/lammps/build.sh. LAMMPS is
# installed here (apt) if missing: it is never a build dependency of agingshear.
# Also: aging on (V0 = 0.01, G = log(1 + s/30)) against off, the cost per atom-step from 3000 to
# 48000 disks (tiled packings) and the memory per particle (up to ~1e6 disks).
#
# usage: bench/md/run_lammps_bench.sh [BUILD_DIR=build] [NSTEPS=20000] [NWARM=1000]
# output: bench/results/md_lammps.csv, md_scaling.csv, md_bench.md (atom-steps per second);
# AGINGSHEAR_BENCH_RESULTS=DIR writes them to DIR instead. PIN_CPU=K runs the one-core runs
# (ours and LAMMPS) on CPU K (taskset); empty (default): no pinning. OMP_WAIT_POLICY and other
# OpenMP variables are passed through.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
build=${1:-$root/build}
nsteps=${2:-20000}
nwarm=${3:-1000}
peers=${AGINGSHEAR_PEERS:-$root/../shared/peers/lammps}
work=${AGINGSHEAR_BENCH_WORK:-/tmp/agingshear-bench-md}
res=${AGINGSHEAR_BENCH_RESULTS:-$root/bench/results}
mkdir -p "$work" "$res"

# --- tools -----------------------------------------------------------------------------------
agingshear=$build/agingshear
[[ -x $agingshear ]] || { echo "build agingshear first (cmake --build $build)"; exit 2; }
bench=$build/bench/md/md_bench
if [[ ! -x $bench ]]; then  # not configured with AGINGSHEAR_BENCHMARKS: compile it here, afresh
  bench=$work/md_bench
  g++ -O3 -std=c++20 -fopenmp -I"$root" "$root/bench/md/md_bench.cpp" -o "$bench" \
    "$build/md/libmd.a" "$build/aging/libaging.a" "$build/core/libcore.a" -ltomlplusplus
fi
lean=$work/lmp_harm_disk
[[ -x $lean ]] || bash "$peers/build.sh" "$lean" >/dev/null
command -v lmp >/dev/null || { apt-get update -qq && apt-get install -y -qq lammps >/dev/null; }
mpirun=(mpirun --allow-run-as-root --oversubscribe)

# --- packings (prepared by us at P = 0.2), as xyz for us and LAMMPS data files -----------------
for n in 3000 30000; do
  if [[ ! -f $work/p$n/packing.xyz ]]; then
    "$agingshear" md prepare --out "$work/p$n" --set md.n=$n -q --threads 2 \
      --set md.prep_pressure_tol=0.005 --set md.prep_energy_tol=5e-5 --set md.prep_ke_tol=1e-8
  fi
done

pin() {  # pin CORES -> taskset prefix for one-core runs
  if [[ $1 == 1 && -n ${PIN_CPU:-} ]]; then echo "taskset -c $PIN_CPU"; fi
}
lammps() {  # lammps NP BINARY PAIR DATA -> atom-steps/s of the timed run
  local np=$1 bin=$2 pair=$3 data=$4 log=$work/lmp.log
  # the rank is pinned, not mpirun: pinned mpirun still binds its rank to a core of its own choice
  # (CPU 0 here), which halved LAMMPS when another job ran there
  local bind=(); [[ -n $(pin "$np") ]] && bind=(--bind-to none)
  "${mpirun[@]}" "${bind[@]}" -np "$np" $(pin "$np") "$bin" -in "$peers/in.shear" -var data "$data" -var pair "$pair" \
    -var skin 0.5 -var nwarm "$nwarm" -var nsteps "$nsteps" -log "$log" -screen none >/dev/null
  local t n
  t=$(grep "^Loop time" "$log" | tail -1 | awk '{print $4}')
  n=$(grep "^Loop time" "$log" | tail -1 | awk '{print $(NF-1)}')
  python3 -c "print($n * $nsteps / $t)"
}
ours() {  # ours THREADS V0 XYZ [TILE] -> csv line of md_bench
  OMP_PROC_BIND=false $(pin "$1") "$bench" "$3" "$nsteps" "$1" "$2" "$nwarm" 0.002 "${4:-1}"
}

# --- engines side by side (interleaved, one run each) ------------------------------------------
echo "n,cores,engine,atom_steps_per_s,cpu_atom_steps_per_s" > "$res/md_lammps.csv"
for n in 3000 30000; do
  xyz=$work/p$n/packing.xyz
  data=$work/p$n/packing.data
  for cores in 1 2; do
    line=$(ours $cores 0 "$xyz")
    a=$(echo "$line" | cut -d, -f6); cpu=$(echo "$line" | cut -d, -f9)
    echo "$n,$cores,agingshear,$a,$(python3 -c "print($n * $nsteps / $cpu * $cores)")" >> "$res/md_lammps.csv"
    line=$(ours $cores 0.01 "$xyz")
    a=$(echo "$line" | cut -d, -f6); cpu=$(echo "$line" | cut -d, -f9)
    echo "$n,$cores,agingshear_aging,$a,$(python3 -c "print($n * $nsteps / $cpu * $cores)")" >> "$res/md_lammps.csv"
    echo "$n,$cores,lammps_harm_disk,$(lammps $cores "$lean" "harm/disk 2.0 0.3" "$data")," >> "$res/md_lammps.csv"
    echo "$n,$cores,lammps_gran_hooke,$(lammps $cores lmp "gran/hooke 2.0 0.0 0.6 0.6 10000.0 1" "$data")," >> "$res/md_lammps.csv"
    tail -4 "$res/md_lammps.csv"
  done
done

# --- cost per atom-step against N (tiled 3000-disk packing), one core; memory per particle ------
echo "n,atom_steps_per_s,ns_per_atom_step,engine_bytes_per_particle,max_rss_bytes_per_particle" > "$res/md_scaling.csv"
for tile in 1 2 3 4; do
  n=$((3000 * tile * tile))
  steps=$((nsteps / (tile * tile) > 1000 ? nsteps / (tile * tile) : 1000))
  out=$( { /usr/bin/time -f "rss %M" "$bench" "$work/p3000/packing.xyz" "$steps" 1 0 200 0.002 $tile; } 2>&1 )
  line=$(echo "$out" | grep -v rss); rss=$(echo "$out" | grep rss | awk '{print $2}')
  a=$(echo "$line" | cut -d, -f6); b=$(echo "$line" | cut -d, -f8)
  echo "$n,$a,$(python3 -c "print(1e9 / $a)"),$b,$(python3 -c "print($rss * 1024 / $n)")" >> "$res/md_scaling.csv"
done
out=$( { /usr/bin/time -f "rss %M" "$bench" "$work/p3000/packing.xyz" 20 1 0 2 0.002 18; } 2>&1 )
rss=$(echo "$out" | grep rss | awk '{print $2}')
line=$(echo "$out" | grep -v rss)
echo "972000,$(echo "$line" | cut -d, -f6),,$(echo "$line" | cut -d, -f8),$(python3 -c "print($rss * 1024 / 972000)")" >> "$res/md_scaling.csv"
cat "$res/md_scaling.csv"

python3 "$root/bench/md/md_report.py" "$res/md_lammps.csv" "$res/md_scaling.csv" "$nsteps" > "$res/md_bench.md"
cat "$res/md_bench.md"
