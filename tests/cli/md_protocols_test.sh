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

finish
