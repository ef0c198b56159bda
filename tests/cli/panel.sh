#!/bin/sh
# hevlab panel: API tests of every endpoint over 127.0.0.1 (bad requests included), the logs, startup
# errors, the command-parser corpus (tests/panel/api_test.py; docs/panel.md).
. tests/cli/lib/common.sh
if ! "$H" panel --help >/dev/null 2>&1; then
  no "hevlab panel exists ($H)"
  exit 0
fi
ok "hevlab panel --help"
python3 tests/panel/api_test.py "$H" "$T" || no "api_test.py ran to its end"
