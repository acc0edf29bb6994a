# tests/cli/harness.sh -- sourced by the end-to-end scripts: $bin (the executable, $1), a
# temporary folder $tmp removed at exit, check NAME CONDITION... counting passes and failures,
# and finish, which prints the count and fails if any check did.
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
pass=0
check() {  # check NAME CONDITION...
  local name=$1; shift
  if "$@"; then echo "ok   $name"; pass=$((pass + 1)); else echo "FAIL $name"; fail=$((fail + 1)); fi
}
finish() {
  echo "$pass passed, $fail failed"
  [ "$fail" -eq 0 ]
}
