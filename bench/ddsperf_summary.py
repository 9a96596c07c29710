#!/usr/bin/env python3
"""Turns ddsperf ping output into one JSON line comparable with the bus
benchmark. ddsperf prints per-second one-way figures (half the round trip);
the first second is dropped as warm-up, and the per-second percentiles are
summarised by their median (p50, p99) and the overall maximum. An optional second argument
names the line (ddsperf_closed_loop for a ping without a rate, whose rate is then what it
reached: the median count per second)."""
import json
import re
import statistics
import sys

name = sys.argv[2] if len(sys.argv) > 2 else "ddsperf"
rows = []
for line in open(sys.argv[1]):
    m = re.search(r"size (\d+) mean ([\d.]+)us min ([\d.]+)us 50% ([\d.]+)us 90% ([\d.]+)us "
                  r"99% ([\d.]+)us max ([\d.]+)us cnt (\d+)", line)
    if m:
        rows.append([float(x) for x in m.groups()])
rows = rows[1:] if len(rows) > 1 else rows
if not rows:
    print(json.dumps({"name": name, "backend": "cyclonedds", "error": "no samples"}))
    sys.exit(0)
p50 = statistics.median(r[3] for r in rows)
p99 = statistics.median(r[5] for r in rows)
mx = max(r[6] for r in rows)
print(json.dumps({
    "name": name, "backend": "cyclonedds",
    "rate_hz": 1000 if name == "ddsperf" else round(statistics.median(r[7] for r in rows)), "sample_bytes": int(rows[0][0]),
    "received": int(sum(r[7] for r in rows)),
    "rtt_us": {"p50": round(2 * p50, 2), "p99": round(2 * p99, 2), "max": round(2 * mx, 2)},
    "one_way_us": {"p50": p50, "p99": p99, "max": mx}}))
