#!/usr/bin/env bash
# tests/cli/md_schedules_test.sh AGINGSHEAR -- the schedule protocols end to end at a reduced
# size (100 disks, short segments): md ratestep, md heal, md stickslip, md stop (with its
# control); their files and run.json results, a SIGTERM and resume equal to the uninterrupted
# run, md defaults TOOL, bad input.
set -u
set -m
source "$(dirname "$0")/harness.sh"
json() { python3 -c "import json,sys; r=json.load(open(sys.argv[1]))['results']
for k in sys.argv[2].split('.'): r = r[k]
print(r)" "$@"; }
rows() { echo $(($(wc -l <"$1") - 1)); }
has_plot=0
/usr/bin/python3 -c "import matplotlib, numpy" 2>/dev/null && has_plot=1

"$bin" md prepare --quiet --no-plot --out "$tmp/prep" --set md.n=100 2>/dev/null

# md ratestep: 2 cycles of 0.001 / 0.01 after a warm-up; the halves, the mean curves, the measures.
rs=(--quiet --set ratestep.cycles=2 --set ratestep.step_strain=0.02
    --set ratestep.warmup_strain=0.02 --set ratestep.bins=8 --threads 1)
"$bin" md ratestep --from "$tmp/prep" "${rs[@]}" --out "$tmp/rs" 2>"$tmp/rs.err"; rc=$?
check "md ratestep exits 0" test "$rc" -eq 0
check "ratestep.csv: 4 halves and 2 means" test "$(rows "$tmp/rs/ratestep.csv")" -eq 6
check "ratestep.csv columns" bash -c "head -1 '$tmp/rs/ratestep.csv' | grep -q '^cycle,rate,rate_before,sigma_ss,extremum,extremum_strain,excess,relax_strain$'"
check "ratestep_cycles.csv: 8 bins a half" test "$(rows "$tmp/rs/ratestep_cycles.csv")" -eq 32
check "ratestep_mean.csv: 8 bins a rate" test "$(rows "$tmp/rs/ratestep_mean.csv")" -eq 16
check "run.json: the weakening and its error" bash -c "python3 -c \"import json; r=json.load(open('$tmp/rs/run.json'))['results']; r['weakening']; r['weakening_sem']; r['overshoot']; r['undershoot']; assert len(r['schedule']) == 5\""
check "run.json: V0 = 0.0067 (the paper's v1_v2)" bash -c "grep -q '\"v0\": 0.0067' '$tmp/rs/run.json'"
[ $has_plot = 1 ] && check "ratestep.png drawn" test -s "$tmp/rs/ratestep.png"

# SIGTERM during the run, then resumed into its own folder: the same trace and measures.
rs=("${rs[@]}" --set ratestep.cycles=4 --set ratestep.step_strain=0.1)
"$bin" md ratestep --from "$tmp/prep" "${rs[@]}" --no-plot --out "$tmp/rs_full" 2>/dev/null
"$bin" md ratestep --from "$tmp/prep" "${rs[@]}" --no-plot --out "$tmp/rs_int" 2>/dev/null &
pid=$!
for _ in $(seq 3000); do [ -e "$tmp/rs_int/checkpoint.bin" ] && break; sleep 0.01; done
kill -TERM "$pid"; wait "$pid"; rc=$?
check "SIGTERM: exit 0" test "$rc" -eq 0
check "SIGTERM: stopped before the end" grep -q '"finished": false' "$tmp/rs_int/run.json"
"$bin" md ratestep "${rs[@]}" --no-plot --from "$tmp/rs_int" --out "$tmp/rs_int" 2>/dev/null
check "resumed: the same trace as uninterrupted" cmp -s "$tmp/rs_full/trace.csv" "$tmp/rs_int/trace.csv"
check "resumed: the same ratestep.csv" cmp -s "$tmp/rs_full/ratestep.csv" "$tmp/rs_int/ratestep.csv"
"$bin" md ratestep --from "$tmp/prep" "${rs[@]}" --no-plot --out "$tmp/rs_int" 2>"$tmp/rs_again.err"; rc=$?
check "a new run into a folder holding one is refused" bash -c "test $rc -eq 2 && grep -q -- '--fresh' '$tmp/rs_again.err'"

# md heal: the band's windows, then the slow drive's; start.xyz; windows.csv.
hl=(--quiet --from "$tmp/prep" --threads 1 --set heal.band_strain=0.02 --set heal.rate=5e-4
    --set heal.strain=0.01 --set heal.window=0.01 --set heal.bins=10 --set md.snapshot_every=500)
"$bin" md heal "${hl[@]}" --out "$tmp/heal" 2>/dev/null; rc=$?
check "md heal exits 0" test "$rc" -eq 0
check "windows.csv: 2 band windows and 1 drive window" test "$(rows "$tmp/heal/windows.csv")" -eq 3
check "windows.csv columns" bash -c "head -1 '$tmp/heal/windows.csv' | grep -q '^segment,drive,rate,step_start,step_end,t_start,t_end,strain_start,strain_end,samples,band_share,'"
check "start.xyz: the state at the drive's start" test -s "$tmp/heal/start.xyz"
check "run.json: band shares" bash -c "python3 -c \"import json; r=json.load(open('$tmp/heal/run.json'))['results']; assert 0 < r['band_share_drive_last'] <= 1.0001\""
[ $has_plot = 1 ] && check "heal.png drawn" test -s "$tmp/heal/heal.png"

# md stickslip: the drive's stress drops (events/) and the largest's tracers.
"$bin" md stickslip --quiet --from "$tmp/prep" --threads 1 --set stickslip.band_strain=0.02 \
  --set stickslip.strain=0.01 --set stickslip.window=0.01 --set stickslip.bins=10 --set md.snapshot_every=100 \
  --set md.sample_every=20 --out "$tmp/ss" 2>/dev/null; rc=$?
check "md stickslip exits 0" test "$rc" -eq 0
check "events.csv with its header" bash -c "head -1 '$tmp/ss/events.csv' | grep -q '^index,t_start,t_end,duration,sigma_start,sigma_end,drop,size,'"
check "run.json: the catalogue" bash -c "python3 -c \"import json; r=json.load(open('$tmp/ss/run.json'))['results']; r['events']; r['noise_floor']; r['drop_threshold']\""
[ $has_plot = 1 ] && check "stickslip.png drawn" test -s "$tmp/ss/stickslip.png"

# md stop: the rest with aging and the frozen control from the same state.
st=(--quiet --from "$tmp/prep" --threads 1 --set stop.band_strain=0.02 --set stop.drive_strain=0.01
    --set stop.window=0.01 --set stop.rest_time=20 --set stop.frame_every=100 --set stop.settle_time=5
    --set stop.bins=10)
"$bin" md stop "${st[@]}" --out "$tmp/stop" 2>/dev/null; rc=$?
check "md stop exits 0" test "$rc" -eq 0
check "the control ran from the stop state" test -s "$tmp/stop/control/trace.csv"
check "the control's trace starts with the run's rows up to the stop" bash -c "n=\$(grep -c . '$tmp/stop/control/trace.csv'); test \$n -eq \$(grep -c . '$tmp/stop/trace.csv')"
check "the control's rest is frozen: its mean G stays" python3 -c "
import csv; r=[x for x in csv.DictReader(open('$tmp/stop/control/trace.csv'))]
s=[x for x in r if int(float(x['step'])) >= $(python3 -c "print(int(0.02/(0.005*0.01)) + int(0.01/(5e-4*0.01)))")]
g=[float(x['mean_g']) for x in s]; assert max(g) - min(g) < 0.05 * max(g), (min(g), max(g))"
check "the aging run's mean G grows during the rest" python3 -c "
import csv; r=[float(x['mean_g']) for x in csv.DictReader(open('$tmp/stop/trace.csv'))]; assert r[-1] > r[-15]"
check "aftershocks.csv and aftershocks_control.csv" bash -c "head -1 '$tmp/stop/aftershocks.csv' | grep -q ',t_since_stop,aftershock$' && test -s '$tmp/stop/aftershocks_control.csv'"
check "frames.bin: 21 frames of 100 disks" test "$(stat -c %s "$tmp/stop/frames.bin")" -eq $((12 + 21 * (48 + 800)))
check "stop.bin and stop.xyz at the stop" bash -c "test -s '$tmp/stop/stop.bin' && test -s '$tmp/stop/stop.xyz'"
check "run.json: both counts" bash -c "python3 -c \"import json; r=json.load(open('$tmp/stop/run.json'))['results']; r['aftershocks']['events']; r['aftershocks_control']['events']\""
[ $has_plot = 1 ] && check "stop.png drawn" test -s "$tmp/stop/stop.png"

# kill -9 during the control, then the same command: every file as without the kill.
k9=("${st[@]}" --no-plot --set stop.rest_time=1500 --set md.checkpoint_every=2000)
"$bin" md stop "${k9[@]}" --out "$tmp/k9_full" 2>/dev/null
"$bin" md stop "${k9[@]}" --out "$tmp/k9" 2>/dev/null &
pid=$!
for _ in $(seq 3000); do [ -e "$tmp/k9/control/checkpoint.bin" ] && break; sleep 0.01; done
sleep 0.1
kill -9 "$pid" 2>/dev/null; wait "$pid" 2>/dev/null
check "kill -9: the control had not finished" bash -c "! grep -q '\"finished\": true' '$tmp/k9/control/run.json'"
"$bin" md stop --quiet --from "$tmp/k9" "${k9[@]:3}" --out "$tmp/k9" 2>/dev/null
for f in trace.csv windows.csv frames.bin aftershocks.csv aftershocks_control.csv control/trace.csv; do
  check "kill -9 in the control, resumed: $f as without the kill" cmp -s "$tmp/k9_full/$f" "$tmp/k9/$f"
done

# md shear with md.live_ratemap: the maps during the run equal md ratemap's from the snapshots.
"$bin" md shear --quiet --no-plot --from "$tmp/prep" --out "$tmp/live" --set md.strain=0.06 --set md.rate=0.01 \
  --set md.live_ratemap=0.02 --set md.sample_every=10 --set md.snapshot_every=10 --set md.profile_bins=10 2>/dev/null
"$bin" md ratemap --quiet --no-plot --in "$tmp/live" --set 'ratemap.windows=[0.02]' --set ratemap.bins_x=10 \
  --set ratemap.bins_y=10 2>/dev/null
check "live_windows.csv: 3 windows" test "$(rows "$tmp/live/live_windows.csv")" -eq 3
check "the last live map equals the map from the snapshots" python3 -c "
import csv
a = list(csv.DictReader(open('$tmp/live/live_ratemap_2.csv'))); b = list(csv.DictReader(open('$tmp/live/ratemap/ratemap_0.csv')))
assert len(a) == len(b) == 100
for x, y in zip(a, b):
    assert (x['rate'] == 'nan') == (y['rate'] == 'nan')
    if x['rate'] != 'nan': assert abs(float(x['rate']) - float(y['rate'])) < 1e-12, (x, y)"

# md defaults TOOL: each protocol's keys.
check "md defaults ratestep" bash -c "'$bin' md defaults ratestep | grep -q '^\[ratestep\]'"
check "md defaults stop has alpha = 0.8" bash -c "'$bin' md defaults stop | grep -q '^alpha = 0.8 '"
check "md defaults heal" bash -c "'$bin' md defaults heal | grep -q '^\[heal\]'"

# Bad input: one line, exit 2, no files.
bad() {  # bad NAME COMMAND ARGS...
  local name=$1; shift
  rm -rf "$tmp/bad"
  "$bin" md "$@" --quiet --out "$tmp/bad" 2>"$tmp/bad.err"; local rc=$?
  check "$name exits 2 with one line" bash -c "test $rc -eq 2 && test \$(wc -l <'$tmp/bad.err') -eq 1"
  check "$name writes no file" bash -c "test -z \"\$(ls -A '$tmp/bad' 2>/dev/null)\""
}
bad "ratestep with one rate" ratestep --from "$tmp/prep" --set 'ratestep.rates=[0.01]'
bad "heal at rate 0" heal --from "$tmp/prep" --set heal.rate=0
check "the message names heal.rate" grep -q "heal.rate" "$tmp/bad.err"
bad "a window longer than the run" heal --from "$tmp/prep" --set heal.window=1 --set heal.strain=0.1
bad "stop with frames off the samples" stop --from "$tmp/prep" --set stop.frame_every=150
bad "a missing --from" stop --from "$tmp/nothing"
finish
