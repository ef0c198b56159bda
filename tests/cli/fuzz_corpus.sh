#!/bin/sh
# Corpus replay suite: every fuzz target's seeds and regressions (tests/fuzz/corpus/<target>/) go through the target built with the host compiler.
# Prints "ok - name" / "not ok - name"; run by tests/run_suites.sh ($HEVLAB_BUILD = the build
# directory, whose host/fuzz/replay_<target> `make` builds). A target without its replay binary or
# without a corpus fails, so a new target cannot be skipped silently. docs/reliability.md.
set -u
. "$(dirname "$0")/lib/common.sh"
B=${HEVLAB_BUILD:-build}
found=0
for src in tests/fuzz/fuzz_*.c; do
  [ -f "$src" ] || continue
  found=$((found + 1))
  name=$(basename "$src" .c)
  name=${name#fuzz_}
  bin="$B/host/fuzz/replay_$name"
  dir="tests/fuzz/corpus/$name"
  n=$(find "$dir" -type f 2>/dev/null | wc -l)
  if [ ! -x "$bin" ]; then
    no "fuzz corpus $name: no replay binary $bin"
  elif [ "$n" -eq 0 ]; then
    no "fuzz corpus $name: no inputs in $dir"
  elif out=$(timeout 120 "$bin" "$dir" 2>"$T/err") && [ "$out" = "replayed $n inputs" ]; then
    ok "fuzz corpus $name replays ($n inputs)"
  else
    no "fuzz corpus $name (${out:-no output}; $(tail -n 3 "$T/err" | tr '\n' ' '))"
  fi
done
[ "$found" -gt 0 ] && ok "fuzz targets found ($found)" || no "fuzz targets found (none in tests/fuzz/)"
