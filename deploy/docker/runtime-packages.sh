#!/bin/sh
# runtime-packages.sh BINARY...: the Debian packages holding the shared libraries that the
# binaries load (as ldd resolves them here), one per line, sorted. The image's build stage runs
# it on the built executables, and the runtime stage installs exactly these packages, so the
# list follows the project's dependencies without being kept by hand.
set -eu
libs=$(mktemp)
pkgs=$(mktemp)
trap 'rm -f "$libs" "$pkgs"' EXIT
for bin in "$@"; do
  if [ ! -f "$bin" ]; then
    echo "runtime-packages: $bin: no such file" >&2
    exit 1
  fi
  if ldd "$bin" | grep -q 'not found'; then
    echo "runtime-packages: $bin has unresolved libraries:" >&2
    ldd "$bin" | grep 'not found' >&2
    exit 1
  fi
  ldd "$bin" | awk '$2 == "=>" && $3 ~ /^\// {print $3}' >>"$pkgs"
done
sort -u "$pkgs" >"$libs"
: >"$pkgs"
# dpkg knows a library under the path its package installed it to: /lib/... or /usr/lib/...
# (merged /usr), possibly behind a symlink.
while read -r lib; do
  real=$(readlink -f "$lib")
  pkg=""
  for path in "$lib" "$real" "/usr$lib" "${lib#/usr}" "/usr$real" "${real#/usr}"; do
    pkg=$(dpkg-query -S "$path" 2>/dev/null | head -n 1 | cut -d: -f1) || pkg=""
    [ -n "$pkg" ] && break
  done
  if [ -z "$pkg" ]; then
    echo "runtime-packages: no Debian package holds $lib" >&2
    exit 1
  fi
  echo "$pkg" >>"$pkgs"
done <"$libs"
sort -u "$pkgs"
