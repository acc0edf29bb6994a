#!/bin/bash
# bench/md/ab_pairs.sh -- back-to-back timing pairs of md_bench on a machine shared with other work.
#
# usage: bench/md/ab_pairs.sh ab OLD_BENCH NEW_BENCH PAIRS THREADS PACKING.xyz V0 [STEPS=20000]
#        bench/md/ab_pairs.sh scaling BENCH PAIRS PACKING.xyz V0 [STEPS=20000]
#        bench/md/ab_pairs.sh scaling-best BENCH PAIRS PACKING.xyz V0 [STEPS=20000]
# ab: OLD and NEW md_bench binaries back to back (the order alternating), PAIRS pairs, each pair's
#     ratio new / old and their median. scaling: one thread then two threads of one binary, the
#     ratios 2T / 1T. scaling-best: the same with one thread run on CPU 0 and on CPU 1 and the
#     faster of the two taken (the VM's vCPUs often differ in speed for minutes; pinned to a slow
#     one, "one core" would flatter the two-thread ratio).
# One-thread runs are pinned to CPU $PIN_CPU (default 1). A two-thread run counts only if the rest
# of the machine stayed idle during it: another process on one of the two cores makes every
# barrier wait a time slice. The check is from /proc/stat (busy CPU time of the whole machine
# minus the run's own, from its rusage), which costs nothing while the run goes; before each
# two-thread run the script waits (up to 60 s) until no process matches $BUSY_PATTERN (default:
# the other engineer's build directories). A pair with a disturbed run is dropped and repeated
# (at most 3 x PAIRS tries); every pair is printed.
set -uo pipefail
pin=${PIN_CPU:-1}
pattern=${BUSY_PATTERN:-build-lead/|build-stack/}

quiet_run() {  # quiet_run CMD... -> CMD's first stdout line, then "clean" or "dirty"
  for _ in $(seq 120); do pgrep -f "$pattern" >/dev/null || break; sleep 0.5; done
  local a b tf u s out
  read -r _ a1 a2 a3 _ a5 a6 a7 _ < /proc/stat
  tf=$(mktemp)
  out=$(/usr/bin/time -o "$tf" -f "%U %S" "$@" | head -1)
  read -r _ b1 b2 b3 _ b5 b6 b7 _ < /proc/stat
  read -r u s < "$tf"; rm -f "$tf"
  echo "$out"
  python3 -c "busy = ($b1+$b2+$b3+$b5+$b6+$b7 - ($a1+$a2+$a3+$a5+$a6+$a7)) / 100.0
print('clean' if busy - $u - $s < 0.15 else 'dirty')"
}
rate() {  # rate BENCH THREADS XYZ V0 STEPS -> "atom-steps/s status"
  local out a b
  if [[ $2 == best1 ]]; then  # one thread on each CPU in turn, the faster of the two
    a=$(taskset -c 0 "$1" "$3" "$5" 1 "$4" | cut -d, -f6)
    b=$(taskset -c 1 "$1" "$3" "$5" 1 "$4" | cut -d, -f6)
    echo "$(python3 -c "print(max($a, $b))") clean"
  elif [[ $2 == 1 ]]; then
    echo "$(taskset -c "$pin" "$1" "$3" "$5" 1 "$4" | cut -d, -f6) clean"
  else
    out=$(quiet_run "$1" "$3" "$5" "$2" "$4")
    echo "$(echo "$out" | head -1 | cut -d, -f6) $(echo "$out" | tail -1)"
  fi
}
pairs() {  # pairs LABEL_A LABEL_B PAIRS CMD_A... -- CMD_B...  (CMD: arguments of rate)
  local la=$1 lb=$2 np=$3; shift 3
  local -a ca=() cb=(); while [[ $1 != -- ]]; do ca+=("$1"); shift; done; shift; cb=("$@")
  local k=0 tries=0 a b ratios=()
  while (( k < np && tries < 3 * np )); do
    tries=$((tries + 1))
    if (( tries % 2 )); then a=$(rate "${ca[@]}"); b=$(rate "${cb[@]}"); else b=$(rate "${cb[@]}"); a=$(rate "${ca[@]}"); fi
    if [[ ${a#* } == clean && ${b#* } == clean ]]; then
      k=$((k + 1))
      ratios+=("$(python3 -c "print(f'{${b% *} / ${a% *}:.3f}')")")
      python3 -c "print(f'pair $k: $la {${a% *} / 1e6:.1f} M, $lb {${b% *} / 1e6:.1f} M, $lb / $la ${ratios[-1]}')"
    else
      echo "dropped (the machine was busy): $la $a, $lb $b"
    fi
  done
  python3 -c "import statistics, sys; print('median $lb / $la', f'{statistics.median(map(float, sys.argv[1:])):.3f}', 'of', len(sys.argv) - 1)" "${ratios[@]}"
}

case ${1:-} in
  ab) pairs old new "$4" "$2" "$5" "$6" "$7" "${8:-20000}" -- "$3" "$5" "$6" "$7" "${8:-20000}" ;;
  scaling) pairs 1T 2T "$3" "$2" 1 "$4" "$5" "${6:-20000}" -- "$2" 2 "$4" "$5" "${6:-20000}" ;;
  scaling-best) pairs best1T 2T "$3" "$2" best1 "$4" "$5" "${6:-20000}" -- "$2" 2 "$4" "$5" "${6:-20000}" ;;
  *) sed -n '4,7p' "$0"; exit 2 ;;
esac
