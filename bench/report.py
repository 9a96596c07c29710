#!/usr/bin/env python3
"""Prints the markdown tables of docs/PERFORMANCE.md from results.json."""
import json
import sys

import statistics

results = [json.loads(l) for l in open(sys.argv[1]) if l.strip().startswith("{")]
groups = {}
for r in results:
    if "one_way_us" in r:
        groups.setdefault((r["name"], r["backend"]), []).append(r)


def median_run(runs):
    """One row from repeated runs: the median of each figure."""
    out = dict(runs[0])
    out["one_way_us"] = {k: statistics.median(r["one_way_us"][k] for r in runs)
                         for k in ("p50", "p99", "max")}
    out["received"] = sum(r["received"] for r in runs)
    out["sent"] = sum(r.get("sent", 0) for r in runs) or None
    out["runs"] = len(runs)
    return out


by = {k: median_run(v) for k, v in groups.items()}
raw = {"fastdds": by.get(("fastdds_raw", "fastdds")), "cyclonedds": by.get(("ddsperf", "cyclonedds"))}
raw_name = {"fastdds": "bare Fast DDS ping-pong", "cyclonedds": "ddsperf ping/pong"}

print("| backend | path | runs | one-way p50 µs | one-way p99 µs | one-way max µs | received/sent | p50 vs raw |")
print("|---|---|---:|---:|---:|---:|---:|---:|")
for backend in ("fastdds", "cyclonedds"):
    ref = raw[backend]
    rows = [(raw_name[backend], ref)] if ref else []
    rows += [("lib/bus, inline dispatch", by.get(("bus", backend))),
             ("lib/bus, spin-thread dispatch", by.get(("bus_spin_thread", backend)))]
    for label, r in rows:
        if not r or "one_way_us" not in r:
            continue
        ow = r["one_way_us"]
        sent = r.get("sent")
        ratio = ""
        if ref and r is not ref:
            ratio = f"{ow['p50'] / ref['one_way_us']['p50'] - 1:+.0%}"
        got = f"{r['received']}/{sent}" if sent else f"{r['received']}"
        print(f"| {backend} | {label} | {r['runs']} | {ow['p50']:.1f} | {ow['p99']:.1f} | {ow['max']:.0f} | {got} | {ratio} |")
