#!/usr/bin/env bash
# tests/cli/cli_test.sh AGINGSHEAR -- end-to-end checks of the command line: help, version,
# exit code 2 with a one-line message on bad input (nothing written), plots optional.
set -u
source "$(dirname "$0")/harness.sh"

"$bin" --help >"$tmp/help" 2>&1
check "help exits 0 and lists tools" grep -q "aging" "$tmp/help"
"$bin" --version >"$tmp/version" 2>&1
check "version names the git revision" grep -q "agingshear .* (git " "$tmp/version"

# Unknown key: exit 2, one line naming the key and the nearest valid one, no output written.
"$bin" aging curve --out "$tmp/bad" --set aging.gmx=3 2>"$tmp/err"; rc=$?
check "unknown key exits 2" test "$rc" -eq 2
check "unknown key message names both keys" grep -q "unknown key 'aging.gmx'.*'aging.gmax'" "$tmp/err"
check "error is one line" test "$(wc -l <"$tmp/err")" -eq 1
check "nothing written on error" test ! -e "$tmp/bad/aging_curve.csv"

# Out-of-range value: exit 2 naming the key and range.
"$bin" aging curve --out "$tmp/bad2" --set aging.gmax=0.5 2>"$tmp/err2"; rc=$?
check "gmax < 1 exits 2" test "$rc" -eq 2
check "gmax message names key and range" grep -q "aging.gmax = 0.5 .*>= 1" "$tmp/err2"
check "nothing written on range error" test ! -e "$tmp/bad2/aging_curve.csv"

# A missing --config file, an unknown option, a missing required one: exit 2, one line, our words.
"$bin" aging curve --out "$tmp/bad4" --config "$tmp/none.toml" 2>"$tmp/err4"; rc=$?
check "missing --config file exits 2" test "$rc" -eq 2
check "missing --config message is one line naming the file" bash -c "test \$(wc -l <'$tmp/err4') -eq 1 && grep -q 'agingshear: error: --config .*none.toml: no such file' '$tmp/err4'"
check "nothing written for a missing --config" test ! -e "$tmp/bad4"
"$bin" aging curve --bogus 2>"$tmp/err5"; rc=$?
check "unknown option exits 2 with one line" bash -c "test $rc -eq 2 && test \$(wc -l <'$tmp/err5') -eq 1 && grep -q '^agingshear: error: ' '$tmp/err5'"
"$bin" md shear --out "$tmp/bad6" 2>"$tmp/err6"; rc=$?
check "missing --from exits 2 with one line" bash -c "test $rc -eq 2 && test \$(wc -l <'$tmp/err6') -eq 1 && grep -q -- '--from' '$tmp/err6'"

# --no-plot: CSV and run.json, no PNG, no python started (quiet about matplotlib too).
"$bin" aging curve --quiet --no-plot --out "$tmp/np" 2>"$tmp/npwarn"; rc=$?
check "--no-plot run exits 0" test "$rc" -eq 0
check "--no-plot writes the CSV" test -s "$tmp/np/aging_curve.csv"
check "--no-plot writes no PNG" test ! -e "$tmp/np/aging_curve.png"
check "--no-plot warns about nothing" test ! -s "$tmp/npwarn"

# Wrong type.
"$bin" aging curve --out "$tmp/bad3" --set curve.points=abc 2>"$tmp/err3"; rc=$?
check "wrong type exits 2" test "$rc" -eq 2

# A good run with the plotting stack missing: a warning, exit 0, the CSV stays.
AGINGSHEAR_PYTHON=/nonexistent/python3 "$bin" aging curve --quiet --out "$tmp/noplot" 2>"$tmp/warn"; rc=$?
check "missing matplotlib is not a failure" test "$rc" -eq 0
check "missing matplotlib warns" grep -q "warning: .*matplotlib" "$tmp/warn"
check "CSV written without plots" test -s "$tmp/noplot/aging_curve.csv"
check "run.json written" test -s "$tmp/noplot/run.json"
check "no PNG without plots" test ! -e "$tmp/noplot/aging_curve.png"

# A config file plus --set, resolved into run.json.
printf '[aging]\nkind = "log"\ntau0 = 5.0\n' >"$tmp/c.toml"
AGINGSHEAR_PYTHON=/nonexistent/python3 "$bin" aging curve --quiet --out "$tmp/cfg" --config "$tmp/c.toml" --set aging.tau0=7 2>/dev/null
check "config + set resolved in run.json" grep -q '"tau0": 7.0' "$tmp/cfg/run.json"
check "config kind used" grep -q '"kind": "log"' "$tmp/cfg/run.json"

# pt flowcurve: the given rates in flowcurve.csv, the rates added around the reentrant minimum in
# minimum.csv, the refined minimum with its errors in run.json and on the console; the plot draws.
"$bin" pt flowcurve --out "$tmp/pt" --set pt.wells=300 --set pt.seeds=1 --set pt.rate_points=7 \
  --set pt.reference=false 2>"$tmp/pt.log"; rc=$?
check "pt flowcurve exits 0" test "$rc" -eq 0
check "pt flowcurve.csv has one row per given rate" test "$(wc -l <"$tmp/pt/flowcurve.csv")" -eq 8
check "pt minimum.csv holds the added rates with their round" bash -c "head -1 '$tmp/pt/minimum.csv' | grep -q ',round\$' && test \$(wc -l <'$tmp/pt/minimum.csv') -gt 4"
check "pt run.json has the refined minimum with errors" bash -c "grep -q '\"sigma_err\"' '$tmp/pt/run.json' && grep -q '\"rate_err\"' '$tmp/pt/run.json' && grep -q '\"converged\"' '$tmp/pt/run.json'"
check "pt console line gives the minimum with errors" grep -q "minimum sigma = .* +- .* at gdot = .* +- " "$tmp/pt.log"
if /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then
  check "pt flowcurve.png drawn" test -s "$tmp/pt/flowcurve.png"
fi
"$bin" pt flowcurve --quiet --no-plot --out "$tmp/pt2" --set pt.wells=100 --set pt.seeds=1 --set pt.rate_points=7 \
  --set pt.reference=false --set pt.refine_minimum=false 2>/dev/null
check "pt.refine_minimum = false adds no rates" test ! -e "$tmp/pt2/minimum.csv"
"$bin" pt flowcurve --out "$tmp/bad7" --set pt.refine_points=0 2>"$tmp/err7"; rc=$?
check "pt.refine_points = 0 exits 2 naming the key" bash -c "test $rc -eq 2 && grep -q 'pt.refine_points' '$tmp/err7'"

# md shear: trace.csv grows by appending at each checkpoint; the result equals one final write.
export AGINGSHEAR_PYTHON=/nonexistent/python3  # no plots needed below
"$bin" md prepare --quiet --out "$tmp/prep" --set md.n=100 2>/dev/null
shear() { "$bin" md shear --quiet --from "$tmp/prep" --set md.rate=0.01 --set md.sample_every=10 "$@" 2>/dev/null; }
shear --out "$tmp/one" --set md.strain=0.3 --set md.checkpoint_every=0
shear --out "$tmp/many" --set md.strain=0.3 --set md.checkpoint_every=700
check "md trace with appends equals one write" cmp -s "$tmp/one/trace.csv" "$tmp/many/trace.csv"
check "md trace has every row" test "$(wc -l <"$tmp/many/trace.csv")" -eq 302
# SIGTERM (SIGINT alike; a background job of a script ignores SIGINT): the run stops at a
# checkpoint, and its trace holds whole lines only.
"$bin" md shear --quiet --from "$tmp/prep" --set md.rate=0.01 --set md.sample_every=10 \
  --out "$tmp/int" --set md.strain=100 --set md.checkpoint_every=500 2>/dev/null &
pid=$!
for _ in $(seq 100); do [ -s "$tmp/int/trace.csv" ] && break; sleep 0.1; done
sleep 0.5
kill -TERM "$pid"
wait "$pid"; rc=$?
check "md shear stops on SIGTERM with exit 0" test "$rc" -eq 0
check "md shear stopped before the end" grep -q '"stopped": true' "$tmp/int/run.json"
check "md trace after SIGTERM ends with a whole line" test "$(tail -c 1 "$tmp/int/trace.csv" | od -An -c | tr -d ' ')" = '\n'
check "md trace rows after SIGTERM have 17 fields" awk -F, 'NF != 17 { bad = 1 } END { exit bad }' "$tmp/int/trace.csv"
unset AGINGSHEAR_PYTHON

# The machine probes' figure scripts draw from the CSV files committed in
# bench/machine_probes/results (where the plotting stack is installed; the probes themselves are
# not run here).
here=$(cd "$(dirname "$0")/../.." && pwd)
probes=bench/machine_probes
if /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then
  for run in placement_pass9 size_scan_pass9 split_probe_pass10 cache_sim_pass10; do
    fig=${run%_pass*}
    /usr/bin/python3 "$here/$probes/md_$fig.py" "$here/$probes/results/md_$run.csv" "$tmp/$fig.png" 2>"$tmp/$fig.err"
    check "$probes/md_$fig.py draws $probes/results/md_$run.csv" test -s "$tmp/$fig.png"
  done
fi

finish
