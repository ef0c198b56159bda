#!/bin/sh
# Runs every test suite and ends with one line "N passed, N failed" over all of them.
#   tests/run_suites.sh BUILD quick|long
# Suites: cmocka binaries in BUILD/host/tests/, shell suites tests/cli/*.sh (they print
# "ok - name" / "not ok - name" lines), and in "long" mode also tests/long/*.sh.
set -u
build="$1"
mode="${2:-quick}"
export HEVLAB="$build/host/hevlab"
export HEVLAB_BUILD="$build"
logdir="$build/test-logs"
mkdir -p "$logdir"
passed=0
failed=0
failed_suites=""

count_cmocka() { # log -> sets p f
  p=$(sed -n 's/^\[  PASSED  \] \([0-9]*\) test.*/\1/p' "$1" | tail -n 1)
  f=$(sed -n 's/^\[  FAILED  \] \([0-9]*\) test.*/\1/p' "$1" | tail -n 1)
  p=${p:-0}
  f=${f:-0}
}

for t in "$build"/host/tests/test_*; do
  [ -x "$t" ] || continue
  name=$(basename "$t")
  log="$logdir/$name.log"
  "$t" >"$log" 2>&1
  rc=$?
  count_cmocka "$log"
  if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then f=1; fi   # crash or abort counts as a failure
  passed=$((passed + p))
  failed=$((failed + f))
  if [ "$f" -ne 0 ]; then
    failed_suites="$failed_suites $name"
    echo "FAIL $name ($p passed, $f failed) -- log: $log"
    grep -E '^\[  (FAILED|ERROR)|^\[  FAILED|Failure|error' "$log" | head -n 20
  else
    echo "ok   $name ($p passed)"
  fi
done

run_shell_suites() { # dir
  for s in "$1"/*.sh; do
    [ -f "$s" ] || continue
    name=$(basename "$s" .sh)
    log="$logdir/$name.log"
    sh "$s" >"$log" 2>&1
    rc=$?
    p=$(grep -c '^ok - ' "$log")
    f=$(grep -c '^not ok - ' "$log")
    if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then f=1; fi
    passed=$((passed + p))
    failed=$((failed + f))
    if [ "$f" -ne 0 ]; then
      failed_suites="$failed_suites $name"
      echo "FAIL $name ($p passed, $f failed) -- log: $log"
      grep -E '^not ok - ' "$log" | head -n 20
      [ "$rc" -ne 0 ] && tail -n 5 "$log"
    else
      echo "ok   $name ($p passed)"
    fi
  done
}
run_shell_suites tests/cli
[ "$mode" = long ] && run_shell_suites tests/long

[ -n "$failed_suites" ] && echo "failed suites:$failed_suites"
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ] && [ "$passed" -gt 0 ]
