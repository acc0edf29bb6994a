#!/usr/bin/env bash
# tests/cli/resume_test.sh AGINGSHEAR -- md shear interrupted (SIGINT, SIGTERM, SIGKILL) and
# resumed into its own folder gives the same trace.csv, last.xyz and checkpoint as the run
# without interruption, byte for byte; a finished run resumed changes nothing; a raised target
# continues the trace; a new run into a folder holding one is refused without --fresh.
set -u
set -m  # background jobs in their own process group, so that they take SIGINT like a terminal's
source "$(dirname "$0")/harness.sh"

"$bin" md prepare --quiet --no-plot --out "$tmp/prep" --set md.n=100 2>/dev/null
args=(--quiet --no-plot --set md.rate=0.01 --set md.sample_every=10
      --set md.checkpoint_every=1000 --set md.snapshot_every=20000 --set md.strain=6)
shear() { "$bin" md shear "${args[@]}" "$@"; }
shear --from "$tmp/prep" --out "$tmp/full" 2>/dev/null
rows=$(wc -l <"$tmp/full/trace.csv")
check "uninterrupted trace has every row" test "$rows" -eq 6002
check "run.json states the disks that ran (md.n = 100)" grep -q '"n": 100' "$tmp/full/run.json"

same_as_full() {  # same_as_full DIR: every file of the run equals the uninterrupted one's
  local d=$1 f
  for f in trace.csv last.xyz checkpoint.bin snap_000020000.xyz snap_000060000.xyz; do
    cmp -s "$tmp/full/$f" "$d/$f" || { echo "     $d/$f differs"; return 1; }
  done
}

# interrupt DIR SIGNAL: start the run, wait for its second checkpoint, send the signal.
interrupt() {
  local dir=$1 sig=$2
  "$bin" md shear "${args[@]}" --from "$tmp/prep" --out "$dir" 2>/dev/null &  # not through shear(): $! must be the run
  local pid=$!
  for _ in $(seq 600); do
    [ -s "$dir/trace.csv" ] && [ "$(wc -l <"$dir/trace.csv")" -gt 201 ] && break
    sleep 0.01
  done
  kill -"$sig" "$pid" 2>/dev/null
  wait "$pid" 2>/dev/null
}

for sig in INT TERM KILL; do
  d="$tmp/$sig"
  interrupt "$d" "$sig"
  check "SIG$sig: stopped mid-run" grep -q '"finished": false' "$d/run.json"
  check "SIG$sig: trace so far holds whole lines" test "$(tail -c 1 "$d/trace.csv" | od -An -c | tr -d ' ')" = '\n'
  check "SIG$sig: trace so far is shorter" test "$(wc -l <"$d/trace.csv")" -lt "$rows"
  shear --from "$d" --out "$d" 2>/dev/null
  check "SIG$sig: resumed run equals the uninterrupted one" same_as_full "$d"
  check "SIG$sig: run.json has both segments" test "$(grep -c '"first_step"' "$d/run.json")" -eq 2
  check "SIG$sig: run.json says finished" grep -q '"finished": true' "$d/run.json"
done

# A kill during an append: a partial last line and rows past the checkpoint are dropped.
d="$tmp/torn"
interrupt "$d" KILL
step=$(awk -F, 'END { print $16 }' "$d/trace.csv")
printf '%s\n' "$(tail -n 1 "$d/trace.csv" | sed "s/,$step,/,$((step + 10)),/")" >>"$d/trace.csv"
printf '1.5,0.0' >>"$d/trace.csv"
shear --from "$d" --out "$d" 2>/dev/null
check "torn trace: resumed run equals the uninterrupted one" same_as_full "$d"

# A finished run resumed with the same target: nothing changes (not even run.json).
(cd "$tmp/full" && md5sum * >"$tmp/sums")
shear --from "$tmp/full" --out "$tmp/full" 2>"$tmp/err"; rc=$?
check "finished run resumed exits 0" test "$rc" -eq 0
check "finished run resumed says nothing to do" grep -q "nothing done" "$tmp/err"
check "finished run resumed changes no file" bash -c "cd '$tmp/full' && md5sum -c --quiet '$tmp/sums'"

# A raised target continues the trace: strain 6 then 9 equals 9 at once.
shear --from "$tmp/prep" --out "$tmp/long" --set md.strain=9 2>/dev/null
cp -r "$tmp/full" "$tmp/more"
shear --from "$tmp/more" --out "$tmp/more" --set md.strain=9 2>/dev/null
check "raised target continues the trace" cmp -s "$tmp/long/trace.csv" "$tmp/more/trace.csv"

# Resumed into another folder: the new folder's trace starts with the old rows.
shear --from "$tmp/INT/checkpoint.bin" --out "$tmp/other" --set md.strain=9 2>/dev/null
check "resume into another folder carries the trace" cmp -s "$tmp/long/trace.csv" "$tmp/other/trace.csv"

# A new run into a folder that holds one: refused (exit 2, one line, nothing touched) ...
(cd "$tmp/full" && md5sum * >"$tmp/sums")
shear --from "$tmp/prep" --out "$tmp/full" 2>"$tmp/err"; rc=$?
check "new run into a run's folder exits 2" test "$rc" -eq 2
check "refusal is one line naming --fresh" bash -c "test \$(wc -l <'$tmp/err') -eq 1 && grep -q -- --fresh '$tmp/err'"
check "refusal changes no file" bash -c "cd '$tmp/full' && md5sum -c --quiet '$tmp/sums'"
# ... and done with --fresh (old snapshots removed).
shear --from "$tmp/prep" --out "$tmp/full" --fresh --set md.strain=1 --set md.snapshot_every=0 2>/dev/null
check "--fresh starts over" test "$(wc -l <"$tmp/full/trace.csv")" -eq 1002
check "--fresh removes the old snapshots" test ! -e "$tmp/full/snap_000020000.xyz"

finish
