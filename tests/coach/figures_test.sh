#!/usr/bin/env bash
# Fig. 4(b) and Fig. 5 as docs/paper-map.md reproduces them: tools/coach/reproduce.sh (dtr-coach
# CSV, matplotlib PNG); and plot_coach.py refuses a CSV that is not the coach's, naming it.
#   figures_test.sh BUILD_DIR
set -uo pipefail
BUILD=$1
SRC=$(cd "$(dirname "$0")/../.." && pwd)
TMP=$(mktemp -d /tmp/dtr-coach-figures.XXXXXX)
trap 'rm -rf "$TMP"' EXIT
fail=0
if ! "$SRC/tools/coach/reproduce.sh" "$BUILD" "$TMP/out" > "$TMP/log" 2>&1; then
  echo "FAIL: reproduce.sh exited non-zero"; cat "$TMP/log"; exit 1
fi
for f in fig4b_zones fig5_cps; do
  png=$TMP/out/$f.png
  if [ ! -s "$png" ] || [ "$(head -c 8 "$png" | od -An -tx1 | tr -d ' \n')" != "89504e470d0a1a0a" ]; then
    echo "FAIL: $f.png is not a PNG"; fail=1
  elif [ "$(stat -c %s "$png")" -lt 20000 ]; then
    echo "FAIL: $f.png has $(stat -c %s "$png") bytes: an empty plot"; fail=1
  else
    echo "ok: $f.png ($(stat -c %s "$png") bytes)"
  fi
done
python=python3; [ -x /usr/bin/python3 ] && python=/usr/bin/python3
printf 'a,b\n1,2\n' > "$TMP/bad.csv"
if out=$("$python" "$SRC/tools/coach/plot_coach.py" fig4b "$TMP/bad.csv" "$TMP/bad.png" 2>&1); then
  echo "FAIL: plot_coach.py accepted a CSV without the zone limits"; fail=1
elif ! grep -q "n,L1..L4" <<<"$out"; then
  echo "FAIL: the refusal does not name the columns: $out"; fail=1
else
  echo "ok: refused: $out"
fi
exit $fail
