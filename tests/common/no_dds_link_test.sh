#!/usr/bin/env bash
# no_dds_link_test.sh PURE_BINARY... --links-dds DDS_BINARY...
# Fails when a PURE_BINARY loads libfastrtps (Fast DDS; ldd: directly or through a shared
# library), or when a DDS_BINARY does not (the check itself would be broken).
set -u
status=0
mode=pure
checked=0
for f in "$@"; do
  if [ "$f" = "--links-dds" ]; then mode=dds; continue; fi
  if [ ! -x "$f" ]; then echo "FAIL: $f is missing (build every target first)"; status=1; continue; fi
  libs=$(ldd "$f") || { echo "FAIL: ldd $f failed"; status=1; continue; }
  if grep -q 'libfastrtps' <<<"$libs"; then
    if [ $mode = pure ]; then
      echo "FAIL: $(basename "$f") loads Fast DDS: $(grep libfastrtps <<<"$libs" | xargs)"
      status=1
    fi
  elif [ $mode = dds ]; then
    echo "FAIL: $(basename "$f") links dtr::dds but ldd shows no libfastrtps: the check is broken"
    status=1
  fi
  checked=$((checked + 1))
done
echo "$checked binaries checked"
exit $status
