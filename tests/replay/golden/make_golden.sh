#!/bin/sh
# Records the golden coach lesson of the replay regression test: dtr-coach run scoring a
# fresh student, fed by dtr_test_lesson (the controller's part: 6 figures of couple states
# and figure events), recorded by dtr-record with config/coach.yaml attached, all on a
# private loopback DDS domain. Re-run it (and commit the file) when the coach's decisions
# change on purpose; the test then checks the new behaviour stays put.
#   tests/replay/golden/make_golden.sh BUILD_DIR [OUT.mcap]
set -eu
build=${1:?usage: make_golden.sh BUILD_DIR [OUT.mcap]}
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../../.." && pwd)
out=${2:-$here/coach_lesson.mcap}
domain=${DTR_GOLDEN_DOMAIN:-$((30 + $$ % 150))}
qos=$root/config/qos/loopback.xml
tmp=$(mktemp -d /tmp/dtr-golden-XXXXXX)
trap 'kill $rec $coach 2>/dev/null || true; rm -rf "$tmp"' EXIT
"$build/bin/dtr-record" --domain $domain --qos "$qos" -o "$tmp/lesson.mcap" --log-level warn \
  --topics 'dtr/couple/state,dtr/lesson/figure,dtr/coach/*' --attach "$root/config/coach.yaml" &
rec=$!
"$build/bin/dtr-coach" run --domain $domain --qos "$qos" --student golden --db "$tmp/coach.sqlite" \
  --config "$root/config/coach.yaml" --log-level ${DTR_GOLDEN_COACH_LOG:-warn} &
coach=$!
"$build/tests/dtr_test_lesson" --domain $domain --qos "$qos" --figures 6 --samples 60 --wait-readers 2
sleep 1
kill -INT $coach; wait $coach || true
kill -INT $rec; wait $rec
cp "$tmp/lesson.mcap" "$out"
"$build/bin/dtr-replay" "$out" --regression
echo "golden: $out"
