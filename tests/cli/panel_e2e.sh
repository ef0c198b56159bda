#!/bin/sh
# hevlab panel in headless Chromium (Debian's /usr/bin/chromium) driven by playwright-core from the
# npm registry, against sim:hev and sim:bench: load, charts, start, dial, stop, log download
# (tests/panel/e2e.cjs). Screenshots and logs stay in $HEVLAB_BUILD/panel-e2e/. Without the browser or
# npm the suite says so with a "not ok" line: never a silent pass.
. tests/cli/lib/common.sh
B=${HEVLAB_BUILD:-build}/panel-e2e
PW_VERSION=1.64.1
mkdir -p "$B/shots"
if [ ! -x /usr/bin/chromium ]; then
  no "browser test: /usr/bin/chromium is missing (make deps installs Debian's chromium)"
  exit 0
fi
if [ ! -f "$B/node_modules/playwright-core/package.json" ] ||
   ! grep -q "\"version\": \"$PW_VERSION\"" "$B/node_modules/playwright-core/package.json"; then
  if ! command -v npm >/dev/null 2>&1; then
    no "browser test: npm is missing (playwright-core@$PW_VERSION cannot be installed)"
    exit 0
  fi
  if ! npm install --prefix "$B" --no-audit --no-fund --no-save "playwright-core@$PW_VERSION" >"$B/npm.log" 2>&1; then
    no "browser test: npm install playwright-core@$PW_VERSION failed: $(tail -n 2 "$B/npm.log" | tr '\n' ' ')"
    exit 0
  fi
fi
ok "playwright-core $PW_VERSION in $B"
for src in hev bench; do
  runs="$T/runs-$src"
  "$H" panel --source "sim:$src" --listen 127.0.0.1:0 --runs "$runs" --seconds 100 >"$T/$src.out" 2>"$T/$src.err" &
  pid=$!
  url=""
  for i in $(seq 1 100); do
    url=$(sed -n 's|^panel: \(http://127\.0\.0\.1:[0-9]*/\) .*|\1|p' "$T/$src.out")
    [ -n "$url" ] && break
    sleep 0.05
  done
  if [ -z "$url" ]; then
    no "sim:$src: the panel started ($(head -c 200 "$T/$src.err"))"
    kill "$pid" 2>/dev/null
    continue
  fi
  timeout 240 node tests/panel/e2e.cjs "$B" "$url" "$src" "$B/shots" ${PANEL_DOCS_IMG:+"$PANEL_DOCS_IMG"} >"$B/$src.txt" 2>&1
  rc=$?
  cat "$B/$src.txt"
  grep -q "^ok - $src: no script errors" "$B/$src.txt" ||
    no "sim:$src: the browser test ran to its end (exit $rc; $B/$src.txt)"
  kill "$pid" 2>/dev/null
  wait "$pid" 2>/dev/null
done
