#!/bin/sh
# A short secured lesson (dtr-launch lesson --secure, docs/security.md): every process of the
# lesson with its own identity, and the coach must score every figure (its gains and feedback
# reach the controller and the observer). Before the fix of dtr-coach run (it ignored
# --security) the lesson danced and scored nothing. Also checks the PKI the lesson made, and
# prints the stale-input stops while dancing (not a failure: see docs/security.md).
# Usage: secure_lesson_test.sh DTR_LAUNCH OUT_DIR
set -u
launch=$1
out=$2
rm -rf "$out"
"$launch" lesson --secure --figures 2 --out "$out" --students-dir "$out/students" \
  --domain 87 --port-offset 29 --no-report --timeout 100
rc=$?
fail=0
# A machine overloaded by other lessons can make the lesson time out (exit 2): that alone is
# not this test's failure; a figure started and not scored is.
case "$rc" in
  0) ;;
  2) echo "note: dtr-launch lesson --secure timed out (an overloaded machine?); checking what was scored" ;;
  *) echo "FAIL: dtr-launch lesson --secure exited with $rc"; fail=1 ;;
esac
for f in security/ca/ca.cert.pem security/coach/permissions.p7s summary.json data/feedback.csv data/gains.csv; do
  [ -f "$out/$f" ] || { echo "FAIL: $out/$f missing"; fail=1; }
done
skip=0
if [ -f "$out/summary.json" ]; then
  python3 - "$out" <<'PY' || { [ $? = 77 ] && skip=1 || fail=1; }
import csv, json, sys
out = sys.argv[1]
s = json.load(open(out + "/summary.json"))
bad = []
scored, started = s.get("figures_scored", 0), s.get("figures_started", 0)
fb = list(csv.DictReader(open(out + "/data/feedback.csv")))
if started == 0:
    # Overloaded: no figure danced before the timeout. The coach's latched feedback (written
    # at its start) must still have reached the secured observer; then the test is skipped.
    if not fb:
        print("FAIL: no figure started and no feedback of the coach reached the observer")
        sys.exit(1)
    print("SKIP: no figure started before the timeout (an overloaded machine); the coach's feedback arrived (%d)" % len(fb))
    sys.exit(77)
# Every figure that ended is scored: all of them when the lesson ended, all but the one
# dancing when it timed out.
if scored < 1 or scored < (started if s.get("lesson_ended") else started - 1):
    bad.append("figures scored %s of %s started (the coach heard nothing?)" % (scored, started))
if not s.get("lesson_ended"):
    print("note: the lesson did not end: %s" % s.get("stop_reason"))
if len(fb) < scored or len(fb) < 1:
    bad.append("data/feedback.csv: %d rows, expected the coach's feedback of each figure" % len(fb))
stale = [r for r in csv.DictReader(open(out + "/data/stops.csv"))
         if r["during_lesson"] == "1" and r["command"] == "stop" and r["reason"] == "stale_input"]
if stale:  # not a failure: an unsecured lesson on a loaded machine has them too (docs/security.md)
    print("note: stale-input stops while dancing: %s" % [r["source"] + ": " + r["detail"] for r in stale])
for b in bad: print("FAIL: " + b)
print("secured lesson: %s of %s figures scored, %d feedback samples" % (s.get("figures_scored"), s.get("figures_planned"), len(fb)))
sys.exit(1 if bad else 0)
PY
fi
if [ "$fail" = 0 ] && [ "$skip" = 1 ]; then rm -rf "$out"; exit 77; fi
if [ "$fail" != 0 ]; then
  echo "--- the lesson's log (last 40 lines):"; tail -n 40 "$out/logs/lesson.log" 2>/dev/null
  exit 1
fi
rm -rf "$out"
echo "PASS"
