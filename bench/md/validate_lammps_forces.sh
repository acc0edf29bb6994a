#!/bin/bash
# bench/md/validate_lammps_forces.sh -- `agingshear md forces` against LAMMPS on one configuration.
#
# An independent check of the engine's pair forces, its Lees-Edwards image velocities and its
# stress: a packing of N disks (default 1000) prepared by `md prepare` at P = 0.2 and sheared for
# 500 steps at gdot = 0.002 (so the velocities carry the flow profile, and pairs across the
# sheared boundary have relative velocities of order gdot L_y) is written as a LAMMPS data file
# (`md export-lammps`). LAMMPS evaluates the forces of that configuration (step 0 of a `run 1`:
# fix deform sets the boundary's shear velocity from the run's length, so `run 0` would leave it
# at zero and the images unshifted) twice:
# stock `pair_style gran/hooke 2.0 0.0 0.6 0.6 10000.0 1` (normal spring 2, normal and tangential
# damping 0.6 times the reduced mass 1/2, i.e. -0.3 (v_i - v_j), no rotation) and the lean
# `harm/disk 2.0 0.3` of ../shared/peers/lammps (our force law inside LAMMPS). `fix deform ... remap v`
# makes LAMMPS shift the velocities of images across the tilted boundary by the box's shear
# velocity, as our engine does. Our side: `md forces` with V0 = 0 (repulsion and dashpot).
#
# Compared: every particle's total force (largest |F_ours - F_lammps| over max |F|), and the
# virial pressure tensor, LAMMPS `compute pressure NULL virial` against ours from stress.csv:
#   P_xx = p_xx + sigma_xx_kin, P_yy = p_yy + sigma_yy_kin, P_xy = -(sigma_yx + sigma_yx_diss)
# (LAMMPS's W_xy = sum x_i f_y,i, ours sigma_ab = (1/A) sum f_a (r_j - r_i)_b; see docs/md.md).
# LAMMPS is installed (apt) if missing: it is never a build dependency of agingshear.
#
# usage: bench/md/validate_lammps_forces.sh [BUILD_DIR=build] [N=1000]
# output: bench/results/md_lammps_forces.md (AGINGSHEAR_BENCH_RESULTS=DIR: DIR instead); exit 1
# if a force differs by more than 1e-10 (contact forces here are ~0.1-0.5, the net forces of a
# sheared packing ~1e-3) or a pressure component by more than 1e-10 relative.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
build=${1:-$root/build}
n=${2:-1000}
peers=${AGINGSHEAR_PEERS:-$root/../shared/peers/lammps}
work=${AGINGSHEAR_BENCH_WORK:-/tmp/agingshear-validate-forces}
res=${AGINGSHEAR_BENCH_RESULTS:-$root/bench/results}
mkdir -p "$work" "$res"
agingshear=$build/agingshear
[[ -x $agingshear ]] || { echo "build agingshear first (cmake --build $build)"; exit 2; }
command -v lmp >/dev/null || { apt-get update -qq && apt-get install -y -qq lammps >/dev/null; }
lean=$work/lmp_harm_disk
[[ -x $lean ]] || bash "$peers/build.sh" "$lean" >/dev/null

# --- the configuration: prepared, then sheared a little (V0 = 0) -----------------------------
"$agingshear" md prepare -q --out "$work/prep" --set md.n="$n" --threads 1
"$agingshear" md shear -q --from "$work/prep" --out "$work/shear" --threads 1 --set md.v0=0 \
  --set md.rate=0.002 --set md.time=5 --set md.barostat=none
snap=$work/shear/last.xyz
"$agingshear" md export-lammps --in "$snap" --out "$work/config.data"
"$agingshear" md forces -q --in "$snap" --out "$work/ours" --set md.v0=0 --set md.rate=0.002

# --- LAMMPS: the forces and the virial of the same configuration, step 0 ------------------------
cat > "$work/in.forces" <<'EOF'
units           lj
dimension       2
atom_style      sphere
boundary        p p p
comm_modify     vel yes
read_data       ${data}
set             group all mass 1.0
pair_style      ${pair}
pair_coeff      * *
neighbor        0.5 bin
timestep        0.01
fix             1 all nve
fix             3 all deform 1 xy erate 0.002 remap v
fix             e2d all enforce2d
compute         pv all pressure NULL virial
thermo_style    custom step c_pv[1] c_pv[2] c_pv[4]
thermo_modify   format float %.17g
dump            d all custom 1 ${dump} id fx fy
dump_modify     d sort id format float %.17g
run             1
EOF
lammps() {  # lammps BINARY PAIR NAME
  (cd "$work" && "$1" -in in.forces -var data config.data -var pair "$2" -var dump "$3.dump" \
    -log "$3.log" -screen none >/dev/null)
}
lammps lmp "gran/hooke 2.0 0.0 0.6 0.6 10000.0 1" gran_hooke
lammps "$lean" "harm/disk 2.0 0.3" harm_disk

python3 - "$work" "$res/md_lammps_forces.md" "$n" <<'EOF'
import csv, os, sys
work, out, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
ours = {int(float(r["id"])): (float(r["fx_total"]), float(r["fy_total"]))
        for r in csv.DictReader(open(os.path.join(work, "ours", "forces.csv")))}
st = next(csv.DictReader(open(os.path.join(work, "ours", "stress.csv"))))
p_ours = (float(st["p_xx"]) + float(st["sigma_xx_kin"]), float(st["p_yy"]) + float(st["sigma_yy_kin"]),
          -(float(st["sigma_yx"]) + float(st["sigma_yx_diss"])))
fmax = max(max(abs(a), abs(b)) for a, b in ours.values())
rows, worst_f, worst_p = [], 0.0, 0.0
for name in ("gran_hooke", "harm_disk"):
    step0 = open(os.path.join(work, name + ".dump")).read().split("ITEM: TIMESTEP")[1]  # the first snapshot
    lines = step0.split("ITEM: ATOMS")[1].split("\n")[1:]
    theirs = {}
    for l in lines:
        if l.strip():
            i, fx, fy = l.split()
            theirs[int(i) - 1] = (float(fx), float(fy))
    assert len(theirs) == len(ours) == n, (len(theirs), len(ours), n)
    df = max(max(abs(ours[i][0] - theirs[i][0]), abs(ours[i][1] - theirs[i][1])) for i in ours)
    log = open(os.path.join(work, name + ".log")).read().split("\n")
    k = next(j for j, l in enumerate(log) if l.split()[:1] == ["Step"])
    pl = [float(v) for v in log[k + 1].split()[1:4]]
    dp = [abs(a - b) / max(abs(b), 1e-300) for a, b in zip(p_ours, pl)]
    worst_f, worst_p = max(worst_f, df), max(worst_p, *dp)
    rows.append(f"| {name.replace('_', '/')} | {df:.3g} | {df / fmax:.3g} | "
                + " | ".join(f"{a:.12g} / {b:.12g} ({d:.2g})" for a, b, d in zip(p_ours, pl, dp)) + " |")
text = "\n".join([
    f"# md forces against LAMMPS (bench/md/validate_lammps_forces.sh, N = {n})", "",
    "One configuration, prepared at P = 0.2 and sheared 500 steps at gdot = 0.002 (V0 = 0): every",
    "particle's total force (repulsion and dashpot) and the virial pressure tensor, ours / LAMMPS",
    "(relative difference).", "",
    f"largest |F| = {fmax:.6g}", "",
    "| LAMMPS pair style | max abs force difference | relative to max abs F | P_xx | P_yy | P_xy |",
    "| --- | --- | --- | --- | --- | --- |", *rows, "",
    f"largest force difference {worst_f:.3g}, largest relative pressure difference {worst_p:.3g}: "
    + ("PASS" if worst_f < 1e-10 and worst_p < 1e-10 else "FAIL") + " (tolerances 1e-10)", ""])
open(out, "w").write(text)
print(text)
sys.exit(0 if worst_f < 1e-10 and worst_p < 1e-10 else 1)
EOF
