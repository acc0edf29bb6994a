#!/bin/bash
# bench/md/shear_bitcheck.sh -- are two agingshear builds the same trajectory, bit for bit?
#
# usage: bench/md/shear_bitcheck.sh OLD_AGINGSHEAR NEW_AGINGSHEAR PACKING.xyz
# `md shear` of the packing, 3000 steps (gdot = 0.002, strain 0.06), with aging off and on (log
# law), barostat none and normal, 1 and 2 threads, with both binaries: every trace.csv and
# last.xyz must be the same bytes as the old binary's one-thread run. Then the new binary on
# 2 threads runs half the strain and resumes from its checkpoint to the end: last.xyz must again
# be the same bytes. Prints the differences and "ALL IDENTICAL" or "DIFFERENCES FOUND" (exit 1).
set -uo pipefail
old=$1 new=$2 packing=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export AGINGSHEAR_PYTHON=/nonexistent/python3  # no plots
common=(--quiet --set md.rate=0.002 --set md.sample_every=10 --set md.snapshot_every=0
        --set md.checkpoint_every=1000)
fail=0
for aging in off log; do
  if [[ $aging == off ]]; then ag=(--set md.v0=0); else ag=(--set md.v0=0.01 --set aging.kind=log); fi
  for baro in none normal; do
    for th in 1 2; do
      for which in old new; do
        bin=$old; [[ $which == new ]] && bin=$new
        "$bin" md shear --from "$packing" --out "$work/$aging-$baro-$th-$which" "${common[@]}" "${ag[@]}" \
          --set md.barostat=$baro --threads $th --set md.strain=0.06 2>/dev/null || { echo "run failed"; fail=1; }
      done
    done
    ref=$work/$aging-$baro-1-old
    for d in "$work/$aging-$baro"-[12]-*; do
      for f in trace.csv last.xyz; do
        cmp -s "$ref/$f" "$d/$f" || { echo "DIFF $f: $(basename "$d") against $(basename "$ref")"; fail=1; }
      done
    done
    "$new" md shear --from "$packing" --out "$work/$aging-$baro-half" "${common[@]}" "${ag[@]}" \
      --set md.barostat=$baro --threads 2 --set md.strain=0.03 2>/dev/null
    "$new" md shear --from "$work/$aging-$baro-half/checkpoint.bin" --out "$work/$aging-$baro-resumed" \
      "${common[@]}" "${ag[@]}" --set md.barostat=$baro --threads 2 --set md.strain=0.06 2>/dev/null
    cmp -s "$ref/last.xyz" "$work/$aging-$baro-resumed/last.xyz" || { echo "DIFF resumed last.xyz ($aging, $baro)"; fail=1; }
    echo "aging $aging, barostat $baro: $(($(wc -l < "$ref/trace.csv") - 1)) trace rows compared"
  done
done
if [[ $fail == 0 ]]; then echo "ALL IDENTICAL"; else echo "DIFFERENCES FOUND"; exit 1; fi
