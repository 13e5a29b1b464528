#!/usr/bin/env python3
"""Gaps of the robot's streams in a dtr-record MCAP (used by scripts/security-lesson-cost.sh).

    scripts/mcap-stream-gaps.py FILE.mcap [--topics T,T] [--from S] [--to S] [--lesson]
                                [--gap MS] [--json]

For each topic: samples, the largest gaps between consecutive samples by source stamp
(header.stamp_ns, the first field of every DTR type) and by the recorder's receive time
(log_time), p99 of the receive gaps, and how many receive gaps exceed --gap ms (default 20,
the servo's command deadline). --from/--to: seconds from the first message of the file;
--lesson: from the first figure start to the lesson end on dtr/lesson/figure (the dancing,
without start-up and shutdown). --json: one JSON object (topic -> figures) instead of a table.
Reads the MCAP directly (chunks uncompressed with the zstd or lz4 command-line tools when
compressed); no Python package needed.
"""
import argparse
import json
import struct
import subprocess
import sys


def read_records(buf, off, end):
    while off + 9 <= end:
        op = buf[off]
        (n,) = struct.unpack_from("<Q", buf, off + 1)
        yield op, off + 9, off + 9 + n
        off += 9 + n


def mstr(buf, off):
    (n,) = struct.unpack_from("<I", buf, off)
    return buf[off + 4:off + 4 + n].decode("utf-8", "replace"), off + 4 + n


def decompress(kind, data, size):
    if kind == "":
        return data
    tool = {"zstd": ["zstd", "-d", "-c", "-q"], "lz4": ["lz4", "-d", "-c", "-q"]}.get(kind)
    if tool is None:
        raise SystemExit("mcap-stream-gaps: chunk compression '%s' not supported" % kind)
    out = subprocess.run(tool, input=data, stdout=subprocess.PIPE, check=True).stdout
    if len(out) != size:
        raise SystemExit("mcap-stream-gaps: a %s chunk gave %d bytes, %d expected" % (kind, len(out), size))
    return out


def messages(path):
    buf = open(path, "rb").read()
    if buf[:8] != b"\x89MCAP0\r\n":
        raise SystemExit("mcap-stream-gaps: %s is not an MCAP file" % path)
    channels = {}

    def walk(b, off, end):
        for op, a, z in read_records(b, off, end):
            if op == 0x04:  # Channel
                cid, _sid = struct.unpack_from("<HH", b, a)
                topic, _ = mstr(b, a + 4)
                channels[cid] = topic
            elif op == 0x05:  # Message
                cid, _seq, log_time, _pub = struct.unpack_from("<HIQQ", b, a)
                data = b[a + 22:z]
                stamp = struct.unpack_from("<q", data, 4)[0] if len(data) >= 12 else 0
                yield channels.get(cid, "?"), log_time, stamp, data
            elif op == 0x06:  # Chunk
                _s, _e, size, _crc = struct.unpack_from("<QQQI", b, a)
                kind, p = mstr(b, a + 28)
                (n,) = struct.unpack_from("<Q", b, p)
                inner = decompress(kind, b[p + 8:p + 8 + n], size)
                yield from walk(inner, 0, len(inner))
            elif op == 0x0F:  # Data End
                return

    yield from walk(buf, 8, len(buf) - 8)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("file")
    ap.add_argument("--topics", default="dtr/ft/wrench,dtr/joints/command,dtr/joints/state,dtr/couple/state")
    ap.add_argument("--from", dest="t0", type=float, default=0.0)
    ap.add_argument("--to", dest="t1", type=float, default=float("inf"))
    ap.add_argument("--lesson", action="store_true")
    ap.add_argument("--gap", type=float, default=20.0)
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    want = a.topics.split(",")
    per = {t: [] for t in want}
    first = None
    begin, end = None, None  # the lesson: FIGURE_START (0) .. LESSON_END (3), by stamp
    for topic, log_time, stamp, data in messages(a.file):
        if first is None:
            first = log_time
        t = (log_time - first) / 1e9
        if topic == "dtr/lesson/figure" and len(data) >= 24:
            (n,) = struct.unpack_from("<I", data, 20)
            kind = data[24 + n] if len(data) > 24 + n else None
            if kind == 0 and begin is None:
                begin = stamp
            if kind == 3:
                end = stamp
        if topic in per and a.t0 <= t <= a.t1:
            per[topic].append((log_time, stamp))
    if a.lesson:
        if begin is None:
            raise SystemExit("mcap-stream-gaps: --lesson: no figure start on dtr/lesson/figure")
        last = end if end is not None else float("inf")
        for topic in want:
            per[topic] = [x for x in per[topic] if begin <= x[1] <= last]
    res = {}
    for topic in want:
        s = per[topic]
        if len(s) < 2:
            continue
        by_stamp = sorted(x[1] for x in s)
        rx = sorted(x[0] for x in s)
        g_rx = sorted((b - a_) / 1e6 for a_, b in zip(rx, rx[1:]))
        res[topic] = {"samples": len(s),
                      "max_stamp_gap_ms": max(b - a_ for a_, b in zip(by_stamp, by_stamp[1:])) / 1e6,
                      "max_receive_gap_ms": g_rx[-1],
                      "p99_receive_gap_ms": g_rx[min(len(g_rx) - 1, int(0.99 * len(g_rx)))],
                      "gaps_over": sum(1 for g in g_rx if g > a.gap)}
    if a.json:
        print(json.dumps(res))
        return 0
    print("| topic | samples | max gap by stamp ms | max gap at the recorder ms | p99 gap at the recorder ms | gaps > %g ms |" % a.gap)
    print("|---|---|---|---|---|---|")
    for topic in want:
        r = res.get(topic)
        if r is None:
            print("| %s | %d | - | - | - | - |" % (topic, len(per[topic])))
            continue
        print("| %s | %d | %.1f | %.1f | %.2f | %d |" % (topic, r["samples"], r["max_stamp_gap_ms"],
              r["max_receive_gap_ms"], r["p99_receive_gap_ms"], r["gaps_over"]))


if __name__ == "__main__":
    sys.exit(main())
