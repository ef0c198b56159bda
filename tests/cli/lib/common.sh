# Shared helpers of the shell test suites (sourced, not run): results as "ok - name" /
# "not ok - name" lines that tests/run_suites.sh counts. Sets H (the hevlab binary) and T (a
# scratch directory removed on exit).
H=${HEVLAB:-build/host/hevlab}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT

ok() { echo "ok - $1"; }
no() { echo "not ok - $1"; }

# check NAME cmd...: passes when the command exits 0.
check() {
  name=$1; shift
  if "$@" >"$T/out" 2>"$T/err"; then ok "$name"; else no "$name"; sed 's/^/    /' "$T/err" | head -5; fi
}

# expect_exit NAME STATUS PATTERN cmd...: the command exits with STATUS within 60 s, prints
# nothing on stdout and exactly one line on stderr that contains PATTERN.
expect_exit() {
  name=$1; want=$2; pat=$3; shift 3
  timeout 60 "$@" >"$T/out" 2>"$T/err"
  rc=$?
  lines=$(wc -l <"$T/err")
  if [ "$rc" -eq "$want" ] && [ ! -s "$T/out" ] && [ "$lines" -eq 1 ] && grep -q -- "$pat" "$T/err"; then
    ok "$name"
  else
    no "$name (rc=$rc, stdout $(wc -c <"$T/out") bytes, stderr: $(head -c 300 "$T/err"))"
  fi
}

# json_ok FILE KEY...: FILE is one JSON object holding every KEY.
json_ok() { python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); [d[k] for k in sys.argv[2:]]' "$@"; }
