#!/usr/bin/env bash
# tests/cli/md_protocols_test.sh AGINGSHEAR -- the MD protocols end to end at a reduced size
# (100 disks, short windows): files, resume without redoing finished points, bad input.
set -u
set -m
source "$(dirname "$0")/harness.sh"
json() { python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['results'][sys.argv[2]])" "$@"; }

"$bin" md prepare --quiet --no-plot --out "$tmp/prep" --set md.n=100 2>/dev/null
small=(--quiet --from "$tmp/prep" --set 'md.rates=[0.02,0.05]' --set md.flow_strain_min=0.2
       --set md.flow_window_min=0.2 --set md.flow_strain_max=0.6 --set md.flow_check_strain=0.1
       --set md.flow_sample_every=20 --set md.profile_bins=10)

# md flowcurve: both curves, one row per rate in the order given, the band and window columns.
"$bin" md flowcurve "${small[@]}" --out "$tmp/fc" 2>"$tmp/fc.err"; rc=$?
check "md flowcurve exits 0" test "$rc" -eq 0
check "flowcurve.csv: a row per rate" test "$(wc -l <"$tmp/fc/flowcurve.csv")" -eq 3
check "flowcurve_noaging.csv: a row per rate" test "$(wc -l <"$tmp/fc/flowcurve_noaging.csv")" -eq 3
check "flowcurve.csv starts rate,sigma_mean,sigma_std,sigma_sem" bash -c "head -1 '$tmp/fc/flowcurve.csv' | grep -q '^rate,sigma_mean,sigma_std,sigma_sem,strain_skipped,strain_used,drift'"
check "flowcurve.csv has band_share" bash -c "head -1 '$tmp/fc/flowcurve.csv' | grep -q ',band_share,'"
check "rates in the order given" bash -c "cut -d, -f1 '$tmp/fc/flowcurve.csv' | tr '\n' ' ' | grep -q '^rate 0.02 0.05 \$'"
check "every point has its folder with point.json" test "$(ls "$tmp"/fc/points/*/point.json | wc -l)" -eq 4
check "run.json: 4 points run" test "$(json "$tmp/fc/run.json" points_run)" = 4
if /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then
  check "flowcurve.png drawn" test -s "$tmp/fc/flowcurve.png"
fi

# Run again: nothing recomputed, the same curve.
cp "$tmp/fc/flowcurve.csv" "$tmp/first.csv"
"$bin" md flowcurve "${small[@]}" --out "$tmp/fc" --no-plot 2>/dev/null
check "rerun reads the 4 points back" test "$(json "$tmp/fc/run.json" points_loaded)" = 4
check "rerun runs none" test "$(json "$tmp/fc/run.json" points_run)" = 0
check "rerun gives the same curve" cmp -s "$tmp/first.csv" "$tmp/fc/flowcurve.csv"

# Interrupted (SIGTERM after the first finished point), then continued: the same curve (all
# columns but the last, wall_seconds). Six rates, each to the strain cap, one after the other.
long=("${small[@]}" --set 'md.rates=[0.01,0.02,0.03,0.04,0.05,0.06]' --set md.flow_sem_target=1e-9
      --set md.flow_strain_max=2 --no-plot --threads 1)
"$bin" md flowcurve "${long[@]}" --out "$tmp/whole" 2>/dev/null
"$bin" md flowcurve "${long[@]}" --out "$tmp/int" 2>/dev/null &
pid=$!
for _ in $(seq 3000); do ls "$tmp"/int/points/*/point.json >/dev/null 2>&1 && break; sleep 0.01; done
kill -TERM "$pid"; wait "$pid"; rc=$?
check "SIGTERM stops the sweep with exit 0" test "$rc" -eq 0
check "stopped sweep says so in run.json" test "$(json "$tmp/int/run.json" stopped)" = True
check "stopped sweep wrote no flow curve" test ! -e "$tmp/int/flowcurve.csv"
"$bin" md flowcurve "${long[@]}" --out "$tmp/int" 2>/dev/null
same_but_wall() { cmp -s <(cut -d, -f1-20 "$1") <(cut -d, -f1-20 "$2"); }
check "continued sweep equals the uninterrupted one" same_but_wall "$tmp/whole/flowcurve.csv" "$tmp/int/flowcurve.csv"
check "continued sweep read finished points back" test "$(json "$tmp/int/run.json" points_loaded)" -ge 1

# Bad input: one line, exit 2, nothing written.
bad() {  # bad NAME ARGS...: exit 2, one line naming the problem, no folder
  local name=$1; shift
  "$bin" md flowcurve --quiet --out "$tmp/bad" "$@" 2>"$tmp/bad.err"; local rc=$?
  check "$name exits 2 with one line" bash -c "test $rc -eq 2 && test \$(wc -l <'$tmp/bad.err') -eq 1"
  check "$name writes nothing" bash -c "test ! -e '$tmp/bad/flowcurve.csv' && test ! -e '$tmp/bad/points'"
}
bad "a zero rate" --from "$tmp/prep" --set 'md.rates=[0.0,0.01]'
check "the zero-rate message names md.rates" grep -q "md.rates" "$tmp/bad.err"
bad "a window longer than the run" --from "$tmp/prep" --set md.flow_window_min=5 --set md.flow_strain_max=2
"$bin" md shear --quiet --no-plot --from "$tmp/prep" --out "$tmp/run" --set md.strain=0.01 2>/dev/null
bad "a checkpoint as --from" --from "$tmp/run/checkpoint.bin"

# md ratemap: from the snapshots of a short shear, after the fact.
"$bin" md shear --quiet --no-plot --from "$tmp/prep" --out "$tmp/rm" --set md.strain=0.1 \
  --set md.snapshot_every=250 2>/dev/null
rmset=(--set 'ratemap.windows=[0.02,0.05]' --set ratemap.bins_x=10 --set ratemap.bins_y=10)
"$bin" md ratemap --quiet --in "$tmp/rm" "${rmset[@]}" 2>"$tmp/rm.err"; rc=$?
check "md ratemap exits 0" test "$rc" -eq 0
check "ratemap_0.csv and ratemap_1.csv: a row per cell" bash -c "test \$(wc -l <'$tmp/rm/ratemap/ratemap_0.csv') -eq 101 && test \$(wc -l <'$tmp/rm/ratemap/ratemap_1.csv') -eq 101"
check "ratemap_0.csv starts ix,iy,x,y,rate" bash -c "head -1 '$tmp/rm/ratemap/ratemap_0.csv' | grep -q '^ix,iy,x,y,rate'"
check "windows.csv: a row per window" test "$(wc -l <"$tmp/rm/ratemap/windows.csv")" -eq 3
check "windows.csv starts window,strain_start,strain_end,snapshots" bash -c "head -1 '$tmp/rm/ratemap/windows.csv' | grep -q '^window,strain_start,strain_end,snapshots,'"
check "profile.csv: a row per row" test "$(wc -l <"$tmp/rm/ratemap/profile.csv")" -eq 11
check "run.json has the band share" bash -c "python3 -c \"import json; json.load(open('$tmp/rm/ratemap/run.json'))['results']['band_share']\""
check "run.json has the G_tot ratio inside / outside the band" bash -c "python3 -c \"import json; r = json.load(open('$tmp/rm/ratemap/run.json'))['results']; r['g_tot_ratio']; r['g_tot_ratio_core']\""
check "disks.csv: a row per disk of the last snapshot" bash -c "head -1 '$tmp/rm/ratemap/disks.csv' | grep -q '^id,x,y,radius,g_tot,tracer,in_band,in_core' && test \$(wc -l <'$tmp/rm/ratemap/disks.csv') -eq 101"
if /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then
  check "ratemap.png drawn" test -s "$tmp/rm/ratemap/ratemap.png"
fi
badmap() {  # badmap NAME ARGS...: exit 2, one line, no output folder
  local name=$1; shift
  "$bin" md ratemap --quiet --out "$tmp/badmap" "$@" 2>"$tmp/badmap.err"; local rc=$?
  check "md ratemap: $name exits 2 with one line" bash -c "test $rc -eq 2 && test \$(wc -l <'$tmp/badmap.err') -eq 1"
  check "md ratemap: $name writes nothing" test ! -e "$tmp/badmap"
}
badmap "a window longer than the run" --in "$tmp/rm" --set 'ratemap.windows=[5]'
check "the long-window message names ratemap.windows" grep -q "ratemap.windows" "$tmp/badmap.err"
badmap "a folder without snapshots" --in "$tmp/prep"
badmap "one bin" --in "$tmp/rm" --set ratemap.bins_x=1

finish
