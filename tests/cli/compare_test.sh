#!/usr/bin/env bash
# tests/cli/compare_test.sh AGINGSHEAR -- `agingshear compare` end to end: a small PT flow curve against
# the committed N = 3000 MD flow curve (files, the map, the lever rule), a curve against itself (the
# identity), bad input (exit 2, one line naming the file and column, nothing written).
set -u
source "$(dirname "$0")/harness.sh"
src=$(cd "$(dirname "$0")/../.." && pwd)
md="$src/docs/figures/md_flowcurve"
json() { python3 -c "import json,sys; d=json.load(open(sys.argv[1]))['results']; exec('print('+sys.argv[2]+')')" "$@"; }

"$bin" pt flowcurve --quiet --no-plot --out "$tmp/pt" --set pt.wells=300 --set pt.seeds=2 --set pt.rate_points=13 2>/dev/null
"$bin" compare --quiet --no-plot "$tmp/pt" "$md" --out "$tmp/cmp" 2>"$tmp/cmp.err"; rc=$?
check "compare pt md exits 0" test "$rc" -eq 0
for f in report.md compare.csv observables.csv maps.csv residuals.csv curves.csv lever.csv run.json; do
  check "compare writes $f" test -s "$tmp/cmp/$f"
done
check "--no-plot: no compare_curves.png" test ! -e "$tmp/cmp/compare_curves.png"
check "the reference is md" test "$(json "$tmp/cmp/run.json" "d['reference']")" = md
check "pt is mapped onto md with a < 1 (md stresses are smaller)" \
  python3 -c "import json;d=json.load(open('$tmp/cmp/run.json'))['results'];m=d['inputs'][0]['map'];assert 0<m['a']<1 and m['points']>=3"
check "report.md has the table and verdicts" bash -c "grep -q '^| observable | pt | md | verdict | why |' '$tmp/cmp/report.md' && grep -q 'mean field' '$tmp/cmp/report.md'"
check "lever.csv holds the md band shares" bash -c "grep -c '^md,md,' '$tmp/cmp/lever.csv' | grep -q '^8$'"
check "run.json has the predicted and measured gdot_0" \
  python3 -c "import json;l=json.load(open('$tmp/cmp/run.json'))['results']['lever'][0];assert l['gdot_0_predicted']>0 and l['gdot_0_measured']>0"

# A curve with itself: the identity.
"$bin" compare --quiet --no-plot "$md/flowcurve.csv" "$md/flowcurve.csv" --out "$tmp/self" --set compare.reference=md-2 2>"$tmp/self.err"
check "a curve against itself maps to the identity" python3 -c "
import json; m=json.load(open('$tmp/self/run.json'))['results']['inputs'][0]['map']
assert abs(m['a']-1)<1e-6 and abs(m['b'])<1e-6 and abs(m['c']-1)<1e-6, m"
"$bin" compare defaults >"$tmp/defaults.toml" 2>&1
check "compare defaults prints the [compare] keys" grep -q '^reference = "auto"' "$tmp/defaults.toml"

# Bad input: exit 2, one line, nothing written.
bad() {  # bad NAME ARGS...
  local name=$1; shift
  rm -rf "$tmp/bad"
  "$bin" compare --quiet --no-plot --out "$tmp/bad" "$@" 2>"$tmp/bad.err"; local rc=$?
  check "$name exits 2 with one line" bash -c "test $rc -eq 2 && test \$(wc -l <'$tmp/bad.err') -eq 1 && grep -q '^agingshear: error: ' '$tmp/bad.err'"
  check "$name writes nothing" test ! -e "$tmp/bad"
}
mkdir -p "$tmp/files"
printf 't,sigma\n0,1\n1,2\n' >"$tmp/files/trace.csv"
bad "a file that is not a flow curve" "$tmp/files/trace.csv"
check "the message names the file and the column" grep -q "trace.csv: no column 'rate'" "$tmp/bad.err"
printf 'rate,sigma_mean,sigma_std,sigma_sem\n0.1,1,0.1,0.01\n' >"$tmp/files/one.csv"
bad "one rate only" "$tmp/files/one.csv"
check "the one-rate message names the file" grep -q "one.csv: 1 rate only" "$tmp/bad.err"
printf 'rate,sigma_mean,sigma_std,sigma_sem\n0.1,1,0.1,0.01\n1,nan,0.1,0.01\n' >"$tmp/files/nan.csv"
bad "a NaN" "$tmp/files/nan.csv"
check "the NaN message names the line and column" grep -q "nan.csv:3: column 'sigma_mean' is not a finite number" "$tmp/bad.err"
bad "a missing folder" "$tmp/none"
bad "no input"
bad "an unknown key" "$md" --set compare.referenc=md
bad "a bad value" "$md" --set compare.tolerance=-1
check "the bad value names the key" grep -q "compare.tolerance = -1" "$tmp/bad.err"
bad "an unknown reference" "$md" --set compare.reference=stack
finish
