#!/bin/sh
# Installs the system packages listed in $1 (docs/packages.txt) that are missing; used by make deps.
set -eu
list="$1"
missing=""
for pkg in $(sed -e 's/#.*//' "$list"); do
  status=$(dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null || true)
  case "$status" in
    *"install ok installed"*) ;;
    *) missing="$missing $pkg" ;;
  esac
done
[ -z "$missing" ] && exit 0
echo "hevlab: installing missing system packages:$missing"
if [ "$(id -u)" = 0 ]; then
  as_root=""
elif command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; then
  as_root="sudo -n"
else
  echo "hevlab: cannot install packages: not root and no password-less sudo." >&2
  echo "hevlab: install them by hand: apt-get install --no-install-recommends$missing" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
$as_root apt-get update -qq || { echo "hevlab: apt-get update failed" >&2; exit 1; }
# shellcheck disable=SC2086
$as_root apt-get install -y -qq --no-install-recommends $missing >/dev/null ||
  { echo "hevlab: apt-get install failed for:$missing" >&2; exit 1; }
echo "hevlab: packages installed."
