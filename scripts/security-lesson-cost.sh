#!/usr/bin/env bash
# The lesson with security off and on, side by side in one run (issue 18 item 3,
# docs/security.md "The lesson with security on"): simulated lessons one after the other,
# alternating `dtr-launch lesson` and `dtr-launch lesson --secure` (--repeat N pairs), same
# student (fresh each time), seed and length. For each lesson:
#   over a window while it dances: CPU of every process (% of one core, utime + stime from
#   /proc/PID/stat) and the deadline misses of each executable (dtr/health, read with
#   dtr-monitor, which joins before the window; secured with the lesson's monitor identity);
#   over the whole lesson (its first figure start to its end): figures scored, stop requests
#   by source and reason (data/stops.csv), the health counters at the end, and the gaps of
#   the 1 kHz streams in the lesson's recording (scripts/mcap-stream-gaps.py: the largest gap
#   between source stamps of dtr/ft/wrench and dtr/joints/command, and the command gaps over
#   the servo's 20 ms deadline as the recorder received them).
# Another lesson running on the machine at the same time (another engineer's: SCHED_FIFO
# processes of the same priorities on the same cores) spoils the figures: the script waits
# for one to end before starting each lesson and says when one overlapped.
#   scripts/security-lesson-cost.sh [--seconds S] [--figures N] [--repeat N] [--domain D]
#                                   [--port-offset P] [--build DIR] [--keep] [-- extra options]
# Defaults: a 20 s window, enough figures for it, 1 pair, domains D and D+1 (default 91),
# port offset 61. The run folders are removed unless --keep.
set -euo pipefail
seconds=20
figures=""
repeat=1
domain=91
offset=61
build=build/default
keep=0
extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) seconds="$2"; shift 2 ;;
    --figures) figures="$2"; shift 2 ;;
    --repeat) repeat="$2"; shift 2 ;;
    --domain) domain="$2"; shift 2 ;;
    --port-offset) offset="$2"; shift 2 ;;
    --build) build="$2"; shift 2 ;;
    --keep) keep=1; shift ;;
    --) shift; extra=("$@"); break ;;
    -h|--help) sed -n '2,22p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "security-lesson-cost: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
for v in seconds repeat domain offset; do
  case "${!v}" in ''|*[!0-9]*) echo "security-lesson-cost: --${v/offset/port-offset} must be a whole number, got '${!v}'" >&2; exit 2 ;; esac
done
[ -n "$figures" ] || figures=$(( seconds / 2 + 10 ))
root=$(cd "$(dirname "$0")/.." && pwd)
bin="$root/$build/bin"
for e in dtr-launch dtr-monitor; do
  [ -x "$bin/$e" ] || { echo "security-lesson-cost: $bin/$e not built" >&2; exit 1; }
done
dir=$(mktemp -d /tmp/security-lesson-cost.XXXXXX)
# The measuring steps run SCHED_FIFO 1 when allowed: above every normal process (a loaded
# machine delays them by seconds otherwise), below every process of the lesson (20 and up).
rt=()
chrt -f 1 true 2>/dev/null && rt=(chrt -f 1)
launch=""
echo_pid=""
watch_pid=""
cleanup() {
  [ -n "$echo_pid" ] && kill "$echo_pid" 2>/dev/null || true
  [ -n "$watch_pid" ] && kill "$watch_pid" 2>/dev/null || true
  if [ -n "$launch" ]; then kill -INT "$launch" 2>/dev/null || true; wait "$launch" 2>/dev/null || true; fi
  if [ "$keep" = 0 ]; then rm -rf "$dir"; else echo "(run folders kept: $dir)"; fi
}
trap cleanup EXIT

# pid name ticks of the launcher and every process below it, in one pass over /proc.
snapshot() {
  "${rt[@]}" python3 - "$1" <<'EOF'
import os, sys
root = int(sys.argv[1])
kids, stat = {}, {}
for p in os.listdir("/proc"):
    if not p.isdigit(): continue
    try: s = open("/proc/%s/stat" % p).read()
    except OSError: continue
    name = s[s.index("(") + 1:s.rindex(")")]
    f = s[s.rindex(")") + 2:].split()
    kids.setdefault(int(f[1]), []).append(int(p))
    stat[int(p)] = (name, int(f[11]) + int(f[12]))
todo, seen = [root], []
while todo:
    p = todo.pop()
    if p in stat: seen.append(p)
    todo += kids.get(p, [])
for p in seen: print(p, stat[p][0], stat[p][1])
EOF
}
# Lessons not ours: dtr-sim processes whose launcher is not $1 (empty: any).
foreign_lessons() {
  local p n=0 pp
  for p in $(pgrep -x dtr-sim || true); do
    pp=$(awk '{ s=$0; sub(/^[^)]*\) /, "", s); split(s, f, " "); print f[2] }' "/proc/$p/stat" 2>/dev/null || echo 0)
    [ -n "$1" ] && [ "$pp" = "$1" ] && continue
    n=$((n + 1))
  done
  echo "$n"
}
last_health() {  # JSON lines so far -> the newest sample of each component
  "${rt[@]}" python3 -c 'import json,sys
last={}
for l in open(sys.argv[1], errors="replace"):
    try: h=json.loads(l)
    except ValueError: continue
    last[h["component_name"]]=h
for k in sorted(last): print(json.dumps(last[k]))' "$1"
}

run_one() {  # run_one NAME MODE(off|on) DOMAIN
  local name=$1 mode=$2 dom=$3 out="$dir/$1" sec=() secarg=()
  [ "$mode" = on ] && sec=(--secure) && secarg=(--security "$out/security")
  for _ in $(seq 1 300); do [ "$(foreign_lessons "")" = 0 ] && break; sleep 1; done
  "$bin/dtr-launch" lesson "${sec[@]}" --figures "$figures" --out "$out" --students-dir "$dir/students-$name" \
    --domain "$dom" --port-offset "$offset" --no-report "${extra[@]}" >"$dir/$name.log" 2>&1 &
  launch=$!
  ( while kill -0 "$launch" 2>/dev/null; do foreign_lessons "$launch"; sleep 1; done ) >"$dir/$name.foreign" 2>/dev/null &
  watch_pid=$!
  for _ in $(seq 1 900); do  # until it dances (the second figure started)
    grep -q "^figure [2-9]\|^figure [1-9][0-9]" "$dir/$name.log" 2>/dev/null && break
    kill -0 "$launch" 2>/dev/null || { echo "security-lesson-cost: the lesson $name stopped:" >&2; tail -5 "$dir/$name.log" >&2; exit 1; }
    sleep 0.2
  done
  "$bin/dtr-monitor" echo dtr/health --json --domain "$dom" "${secarg[@]}" >"$dir/$name.health" 2>"$dir/$name.health.err" &
  echo_pid=$!
  sleep 3
  last_health "$dir/$name.health" >"$dir/$name.h0"
  snapshot "$launch" >"$dir/$name.p0"
  local t0 load0
  t0=$(date +%s.%N)
  load0=$(cut -d' ' -f1 /proc/loadavg)
  sleep "$seconds"
  snapshot "$launch" >"$dir/$name.p1"
  echo "$load0 $(cut -d' ' -f1 /proc/loadavg) $t0 $(date +%s.%N)" >"$dir/$name.load"
  last_health "$dir/$name.health" >"$dir/$name.h1"
  if grep -q "stopping:" "$dir/$name.log"; then
    echo "security-lesson-cost: warning: lesson $name ended inside the window (use more --figures)" >&2
  fi
  # The end of the lesson (before the processes stop: their shutdown is not the lesson's).
  while kill -0 "$launch" 2>/dev/null && ! grep -q "stopping:" "$dir/$name.log"; do sleep 0.1; done
  last_health "$dir/$name.health" >"$dir/$name.h2"
  wait "$launch" || true
  launch=""
  kill "$echo_pid" "$watch_pid" 2>/dev/null || true
  wait "$echo_pid" "$watch_pid" 2>/dev/null || true
  echo_pid=""
  watch_pid=""
  "${rt[@]}" python3 "$root/scripts/mcap-stream-gaps.py" "$out/lesson.mcap" --json --lesson \
    >"$dir/$name.gaps" 2>"$dir/$name.gaps.err" || true
  [ "$keep" = 1 ] || rm -f "$out/lesson.mcap" "$out/face.avi"
}

runs=()
echo "DDS Security, lesson cost: ${figures} figures per lesson, a ${seconds} s window while dancing, $repeat pair(s); $(nproc) CPUs; $(uptime)"
for i in $(seq 1 "$repeat"); do
  run_one "off$i" off "$domain"; runs+=("off$i")
  run_one "on$i" on $((domain + 1)); runs+=("on$i")
done
echo "$(uptime)"
"${rt[@]}" python3 - "$dir" "$seconds" "$(getconf CLK_TCK)" "${runs[@]}" <<'EOF'
import csv, json, sys
d, secs, hz, runs = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), sys.argv[4:]
def cpu(r):
    def rows(f):
        out = {}
        for l in open(f):
            p = l.split()
            if len(p) == 3: out[p[0]] = (p[1], int(p[2]))
        return out
    a, b = rows("%s/%s.p0" % (d, r)), rows("%s/%s.p1" % (d, r))
    out = {}
    for pid, (name, t) in b.items():
        if pid in a: out[name] = out.get(name, 0.0) + 100.0 * (t - a[pid][1]) / hz / secs
    return out
def health(r, k):
    out = {}
    try:
        for l in open("%s/%s.h%d" % (d, r, k)):
            h = json.loads(l)
            out[h["component_name"]] = h
    except OSError:
        pass
    return out
def counters(h):
    return {c["name"]: c["value"] for c in h.get("counters", [])}
def comp(n):
    return {"dtr-record": "recorder", "dtr-launch": "launcher"}.get(n, n[4:].replace("-", "_") if n.startswith("dtr-") else n)
info = {}
for r in runs:
    s = json.load(open("%s/%s/summary.json" % (d, r)))
    stops = {}
    for row in csv.DictReader(open("%s/%s/data/stops.csv" % (d, r))):
        if row["during_lesson"] == "1" and row["command"] == "stop":
            k = row["source"] + ":" + row["reason"]
            stops[k] = stops.get(k, 0) + 1
    try: gaps = json.load(open("%s/%s.gaps" % (d, r)))
    except (OSError, ValueError): gaps = {}
    foreign = max([int(x) for x in open("%s/%s.foreign" % (d, r)).read().split()] or [0])
    load = open("%s/%s.load" % (d, r)).read().split()
    info[r] = dict(s=s, stops=stops, gaps=gaps, foreign=foreign, load=load, cpu=cpu(r),
                   h0=health(r, 0), h1=health(r, 1), h2=health(r, 2))
print()
print("| lesson | security | figures scored | stop requests while dancing | wrench max stamp gap ms | command max stamp gap ms | command gaps > 20 ms (recorder) | load | another lesson ran |")
print("|---|---|---|---|---|---|---|---|---|")
for r in runs:
    i = info[r]; g = i["gaps"]
    w = g.get("dtr/ft/wrench", {}); c = g.get("dtr/joints/command", {})
    print("| %s | %s | %d/%d | %s | %s | %s | %s | %s-%s | %s |" % (
        r, "on" if r.startswith("on") else "off", i["s"]["figures_scored"], i["s"]["figures_planned"],
        ", ".join("%s x%d" % kv for kv in sorted(i["stops"].items())) or "none",
        "%.1f" % w["max_stamp_gap_ms"] if w else "-", "%.1f" % c["max_stamp_gap_ms"] if c else "-",
        c.get("gaps_over", "-") if c else "-", i["load"][0], i["load"][1], "yes" if i["foreign"] else "no"))
names = []
for r in runs:
    for n in info[r]["cpu"]:
        if n not in names and n != "python3" and n != "chrt": names.append(n)
names.sort(key=lambda n: -sum(info[r]["cpu"].get(n, 0) for r in runs))
print()
print("CPU (% of one core over the window) and deadline misses (in the window / since start, start-up included) per process:")
print()
print("| process | " + " | ".join("%s CPU %%" % r for r in runs) + " | " + " | ".join("%s misses" % r for r in runs) + " |")
print("|---|" + "---|" * (2 * len(runs)))
for n in names:
    k = comp(n)
    cells = ["%.1f" % info[r]["cpu"].get(n, 0) for r in runs]
    for r in runs:
        i = info[r]
        if k in i["h2"]:
            win = ("%d" % (i["h1"][k]["deadline_misses"] - i["h0"][k]["deadline_misses"])) if k in i["h0"] and k in i["h1"] else "-"
            cells.append("%s / %d" % (win, i["h2"][k]["deadline_misses"]))
        else:
            cells.append("-")
    print("| %s | %s |" % (n, " | ".join(cells)))
robot = lambda r: sum(v for n, v in info[r]["cpu"].items() if n not in ("dtr-launch", "dtr-monitor", "python3", "chrt") and not n.startswith("dtr-sim"))
print("| robot's executables (no simulator, launcher, monitor) | " + " | ".join("%.1f" % robot(r) for r in runs) + " |" + " |" * len(runs))
print()
print("Health counters at the end of each lesson (cumulative since each process started, start-up included):")
watch = ["inputs_late_or_lost", "own_stops", "couple_states_missed", "events_late", "stops", "tpdo_missed", "timeouts",
         "faults", "joint_state_faults", "skipped_stale", "latency_p99_us", "latency_max_us", "stale_scans",
         "step_us_max", "overruns", "lost"]
for k in sorted({k for r in runs for k in info[r]["h2"]}):
    parts = []
    for n in watch:
        vals = [counters(info[r]["h2"].get(k, {})).get(n) for r in runs]
        if all(v is None for v in vals): continue
        parts.append("%s %s" % (n, "/".join("-" if v is None else "%g" % round(v, 1) for v in vals)))
    if parts: print("  %-12s (%s): %s" % (k, "/".join(runs), "; ".join(parts)))
EOF
