#!/usr/bin/env bash
# check_version.sh BINARY EXPECTED_LINE [ARGS...]: runs BINARY [ARGS...] --version; passes
# when it exits 0 and prints exactly EXPECTED_LINE on stdout.
set -u
bin=$1
expected=$2
shift 2
out=$("$bin" "$@" --version 2>/tmp/dtr-version-err.$$)
rc=$?
err=$(cat /tmp/dtr-version-err.$$)
rm -f /tmp/dtr-version-err.$$
if [ "$rc" -ne 0 ]; then
  echo "FAIL: $bin $* --version exited $rc (stderr: $err)"
  exit 1
fi
if [ "$out" != "$expected" ]; then
  echo "FAIL: $bin $* --version printed '$out', expected '$expected'"
  exit 1
fi
echo "ok: $out"
