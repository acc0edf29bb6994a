#!/usr/bin/env bash
# tests/cli/events_test.sh AGINGSHEAR -- `agingshear events` end to end: a short PT stick-slip
# trace catalogued from its run folder, the stack's stop trace by file, bad input (exit 2, one
# line, nothing written).
set -u
source "$(dirname "$0")/harness.sh"
json() { python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['results'][sys.argv[2]])" "$@"; }

"$bin" pt trace --quiet --no-plot --out "$tmp/pt" --set 'pt.trace_rates=[0.01]' --set pt.trace_samples=4000 \
  --set pt.trace_strain=60 2>/dev/null
"$bin" events --quiet --no-plot --in "$tmp/pt" --out "$tmp/ev" --set events.min_drop=0.1 2>"$tmp/ev.err"; rc=$?
check "events on a pt run folder exits 0" test "$rc" -eq 0
check "events.csv has its header" bash -c "head -1 '$tmp/ev/events.csv' | grep -q '^index,t_start,t_end,duration,sigma_start,sigma_end,drop,size,'"
check "events.csv has rows (the stick-slip drops)" test "$(wc -l <"$tmp/ev/events.csv")" -ge 3
check "run.json counts the events" test "$(json "$tmp/ev/run.json" events)" -eq "$(($(wc -l <"$tmp/ev/events.csv") - 1))"
check "run.json has the rows read" test "$(json "$tmp/ev/run.json" rows)" -eq 4000
check "run.json has the threshold (min_drop over a noiseless floor)" test "$(json "$tmp/ev/run.json" threshold)" = 0.1
check "--no-plot: no events.png" test ! -e "$tmp/ev/events.png"
check "a trace file by name, default --out beside it" bash -c "'$bin' events --quiet --no-plot --in '$tmp/pt/trace_0_noaging.csv' --set events.min_drop=0.1 && test -s '$tmp/pt/trace_0_noaging_events/events.csv'"
stat() { python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(eval(sys.argv[2], {}, {'d': d}))" "$@"; }
check "stats.json has the size fit's fields" test "$(stat "$tmp/ev/stats.json" "sorted(d['sizes'])[:3]")" = "['b', 'b_err', 'b_positive']"
check "stats.json has the waiting-time CV (periodic slips: CV < 0.5)" python3 -c "import json,sys; sys.exit(not json.load(open('$tmp/ev/stats.json'))['waiting']['cv'] < 0.5)"
check "run.json carries the statistics" test "$(json "$tmp/ev/run.json" stats | head -c 1)" = "{"
check "the statistics' tables are written" test -s "$tmp/ev/ccdf.csv" -a -s "$tmp/ev/waiting.csv" -a ! -e "$tmp/ev/omori.csv"
"$bin" events --quiet --no-plot --in "$tmp/pt" --out "$tmp/evo" --set events.min_drop=0.1 --set events.omori=true \
  --set events.omori_start=100 2>/dev/null
check "events.omori writes omori.csv and the fit's block" bash -c "test -s '$tmp/evo/omori.csv' && python3 -c \"import json; d=json.load(open('$tmp/evo/stats.json'))['omori']; assert d['fitted'] and d['t_main'] == 100\""
"$bin" events --quiet --no-plot --in "$tmp/pt" --out "$tmp/evc" --set events.min_drop=0.1 --set events.omori=true \
  --set "events.omori_control='$tmp/pt/trace_0_noaging.csv'" 2>/dev/null
check "events.omori_control counts the control's events in the window" python3 -c "import json; d=json.load(open('$tmp/evc/stats.json'))['omori']['control']; assert d['n'] >= 1, d"
"$bin" events defaults >"$tmp/defaults.toml" 2>&1
check "events defaults prints the [events] keys" grep -q '^k = 5.0' "$tmp/defaults.toml"

# Bad input: exit 2, one line, nothing written.
bad() {  # bad NAME ARGS...
  local name=$1; shift
  rm -rf "$tmp/bad"
  "$bin" events --quiet --no-plot --out "$tmp/bad" "$@" 2>"$tmp/bad.err"; local rc=$?
  check "$name exits 2 with one line" bash -c "test $rc -eq 2 && test \$(wc -l <'$tmp/bad.err') -eq 1 && grep -q '^agingshear: error: ' '$tmp/bad.err'"
  check "$name writes nothing" test ! -e "$tmp/bad"
}
bad "a missing column" --in "$tmp/pt/trace.csv" --set events.sigma_column=sigma_yy
check "the missing-column message names it and the key" grep -q "no column 'sigma_yy' (events.sigma_column)" "$tmp/bad.err"
bad "a missing file" --in "$tmp/none.csv"
printf 't,sigma\n0,1\n1,0.5\n2,0.4\n' >"$tmp/short.csv"
bad "a trace of three rows" --in "$tmp/short.csv"
check "the short-trace message says too few" grep -q "too few" "$tmp/bad.err"
bad "a bad key value" --in "$tmp/pt" --set events.k=-1
check "the bad value message names events.k" grep -q "events.k = -1" "$tmp/bad.err"
bad "an unknown key" --in "$tmp/pt" --set events.kk=3
bad "an unknown threshold method" --in "$tmp/pt" --set events.xmin_method=median
check "the method message names events.xmin_method" grep -q "events.xmin_method" "$tmp/bad.err"
bad "an Omori window ending before it begins" --in "$tmp/pt" --set events.omori=true --set events.omori_start=10 --set events.omori_end=5
bad "rate and state without a schedule" --in "$tmp/pt" --set events.min_drop=0.1 --set events.ratestate=true
check "the rate-and-state message says what is missing" grep -q "schedule" "$tmp/bad.err"
bad "no --in" 
finish
