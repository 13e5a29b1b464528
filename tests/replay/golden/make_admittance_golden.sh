#!/bin/sh
# Makes the golden lesson of the admittance + coach regression test out of a simulated
# lesson (dtr-launch lesson: every executable a process on loopback, recorded by dtr-record):
# the topics the two cores read (their recorded inputs: dtr/admittance/inputs, dtr/coach/inputs)
# and write, from the start of the recording to just after the
# first scored figure (15 s: the controller starts ~2-4 s into the recording on a loaded machine, the count-in
# takes one bar, the first figure ~7.4 s), zstd level 19 (~2 MB), with the lesson plan
# attached (dtr-replay --regression takes the admittance core's lesson from it).
#   tests/replay/golden/make_admittance_golden.sh BUILD_DIR [OUT.mcap]
# BUILD_DIR needs bin/dtr-launch (the whole project) and tests/dtr_test_mcap_cut.
set -eu
build=${1:?usage: make_admittance_golden.sh BUILD_DIR [OUT.mcap]}
here=$(cd "$(dirname "$0")" && pwd)
out=${2:-$here/admittance_lesson.mcap}
tmp=$(mktemp -d /tmp/dtr-golden-adm-XXXXXX)
trap 'rm -rf "$tmp"' EXIT
"$build/bin/dtr-launch" lesson --figures 1 --out "$tmp/run" --students-dir "$tmp/students" \
  --port-offset ${DTR_GOLDEN_PORT_OFFSET:-100} --domain ${DTR_GOLDEN_DOMAIN:-$((30 + $$ % 150))}
"$build/tests/dtr_test_mcap_cut" "$tmp/run/lesson.mcap" "$out" \
  --topics 'dtr/admittance/inputs,dtr/joints/command,dtr/coach/*,dtr/safety/stop,dtr/couple/state,dtr/lesson/figure' \
  --end-offset 15 --attach "$tmp/run/lesson.yaml"
# Every run replays exactly (the cores' inputs are recorded as they used them).
"$build/bin/dtr-replay" "$out" --regression
echo "golden: $out"
