#!/usr/bin/env python3
"""Prints the markdown tables of docs/PERFORMANCE.md from results.json: the bus table by
default, the whole-graph table with `report.py results.json graph`."""
import json
import sys

import statistics

results = [json.loads(l) for l in open(sys.argv[1]) if l.strip().startswith("{")]
section = sys.argv[2] if len(sys.argv) > 2 else "bus"
# The graph section measures its own raw floors (and pinned ones, "graph_pinned_<cpus>"); each
# table uses those of its section.
sections = {}
for r in results:
    if "one_way_us" in r:
        groups = sections.setdefault(r.get("section", "bus"), {})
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


floors = {name: {k: median_run(v) for k, v in g.items()} for name, g in sections.items()}
by = floors.get(section, {})
raw = {"fastdds": by.get(("fastdds_raw", "fastdds")), "cyclonedds": by.get(("ddsperf", "cyclonedds"))}
raw_name = {"fastdds": "bare Fast DDS ping-pong", "cyclonedds": "ddsperf ping/pong"}



def row_label(backend, cpus):
    return f"{backend}, pinned to CPU {cpus}" if cpus else backend


def floor_section(cpus):
    """The section of raw floors a row is held against. Pinned runs are held against floors
    pinned the same way, in the same rounds (graph_pinned_<cpus>; plain graph_pinned in files
    from before the CPU was named)."""
    if not cpus:
        return "graph"
    named = f"graph_pinned_{cpus}"
    return named if named in sections else "graph_pinned"


def graph_table():
    """The whole graph against four raw one-way hops (the floor of one loop), and its CPU and
    lockstep speed; medians over the rounds."""
    runs = {}
    failed = {}
    for r in results:
        if r.get("name", "").startswith("graph_"):
            # A run with every service pinned (omni-bench-graph --cpus) is a row of its own.
            key = (r["name"], r["backend"], r.get("cpus", ""))
            if "error" in r:
                failed.setdefault(key, []).append(r["error"])
            else:
                runs.setdefault(key, []).append(r)
    pinned_cpus = sorted({k[2] for k in list(runs) + list(failed) if k[2]})
    med = statistics.median
    # The HAL times each accepted actuator_command from the publication of the imu it answers
    # (services/hal/sim imu_publications.hpp), so its figure is the pipeline: imu published ->
    # actuator_command received. The stamp lag (how far an imu's stamp trails its publication:
    # the graph bench's probe p50, receipt - stamp at a reader, less the raw one-way p50) is
    # shown beside it and no longer taken off. Before that change the HAL timed from the stamp
    # and this table took the lag's median off; results.json files from then read too low here.
    print("| backend | runs real time / lockstep | stamp lag µs | pipeline p50 µs | p99 µs "
          "| worst-second p99 µs | max µs | raw one-way p50 µs | pipeline p50 / (4 × raw) "
          "| CPU, fraction of one core | lockstep realtime factor | lockstep ceiling |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    rows = [(b, "") for b in ("fastdds", "cyclonedds")]
    rows += [(b, c) for c in pinned_cpus for b in ("fastdds", "cyclonedds")]
    for backend, cpus in rows:
        rt = runs.get(("graph_realtime", backend, cpus), [])
        ls = runs.get(("graph_lockstep", backend, cpus), [])
        ref = floors.get(floor_section(cpus), {}).get((raw_key[backend], backend))
        if not rt and not ls:
            continue
        raw_p50 = ref["one_way_us"]["p50"] if ref else 0.0
        cells = ["", "", "", "", ""]
        ratio = ""
        if rt:
            lag = [r["stamp_lag_us"]["p50"] - raw_p50 for r in rt]
            pipe = {k: med(r["latency_us"][k] for r in rt) for k in ("p50", "p99", "max")}
            worst = max(r["latency_us"]["p99_worst_second"] for r in rt)
            cells = [f"{med(lag):.0f}", f"{pipe['p50']:.0f}", f"{pipe['p99']:.0f}", f"{worst:.0f}", f"{pipe['max']:.0f}"]
            if raw_p50:
                ratio = f"{pipe['p50'] / (4 * raw_p50):.2f}"
        cpu = f"{med(r['cpu_fraction_of_core'] for r in rt):.1%}" if rt else ""
        rtf = f"{med(r['realtime_factor'] for r in ls):.2f}×" if ls else ""
        # A lockstep step is four hops in a row, so with the backend's own closed-loop lockstep
        # hop (nothing else in the step costing anything) 1 kHz steps run at most this fast.
        hop = by.get((closed_loop_key[backend], backend)) if ls else None
        ceiling = f"{1e6 / (4 * hop['one_way_us']['p50']) / 1000:.1f}×" if hop else ""
        n = f"{len(rt)} / {len(ls)}"
        raw_cell = f"{raw_p50:.1f}" if raw_p50 else ""
        print(f"| {row_label(backend, cpus)} | {n} | {' | '.join(cells)} | {raw_cell} | {ratio} | {cpu} | {rtf} "
              f"| {ceiling} |")
    for backend, cpus in rows:
        rt = runs.get(("graph_realtime", backend, cpus), [])
        if rt:
            per = {k: med(r["cpu"][k] for r in rt) for k in rt[0]["cpu"]}
            print(f"\nCPU per process, {row_label(backend, cpus)}: " +
                  ", ".join(f"{k} {v:.1%}" for k, v in sorted(per.items())) +
                  f"; omni-launch {med(r['launcher_cpu'] for r in rt):.1%}")
            # Each round's run against the floor of the same round: the table's ratio divides
            # medians taken over different rounds, and a floor that moves between rounds moves
            # it; these show by how much.
            round_floors = sections.get(floor_section(cpus), {}).get((raw_key[backend], backend), [])
            if len(round_floors) == len(rt):
                print(f"Per round, {row_label(backend, cpus)}: pipeline p50 / (4 × that round's raw) " +
                      ", ".join(f"{r['latency_us']['p50']:.0f} / (4 × {f['one_way_us']['p50']:.1f}) = "
                                f"{r['latency_us']['p50'] / (4 * f['one_way_us']['p50']):.2f}"
                                for r, f in zip(rt, round_floors)))
            else:
                print(f"Per round, {row_label(backend, cpus)}: not paired ({len(rt)} runs counted "
                      f"against {len(round_floors)} floors: a run that failed leaves its round out)")
        ls = runs.get(("graph_lockstep", backend, cpus), [])
        if ls:
            print(f"Lockstep {backend}: realtime factors " +
                  ", ".join(f"{r['realtime_factor']:.2f}" for r in ls) +
                  f"; CPU {med(r['cpu_fraction_of_core'] for r in ls):.0%} of one core")
    for (name, backend, cpus), why in failed.items():
        print(f"\n{name} {row_label(backend, cpus)}: {len(why)} failed round(s): {'; '.join(why)}")


raw_key = {"fastdds": "fastdds_raw", "cyclonedds": "ddsperf"}
closed_loop_key = {"fastdds": "fastdds_raw_closed_loop", "cyclonedds": "ddsperf_closed_loop"}
if section == "graph":
    graph_table()
    sys.exit(0)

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
