#!/usr/bin/env python3
"""Where one lockstep step's time goes, stage by stage and hop by hop.

Runs `omni-bench-graph lockstep` and, once the vehicle hovers, records the
exits of the services' send and receive syscalls for a short window (`perf record -a`;
needs root or perf_event_paranoid <= -1). Then, from the trace:

- a stage is one service's receive (the return of `recvfrom`/`recvmsg` in
  its DDS thread) up to the return of its next send (`sendto`/`sendmsg`):
  the DDS library's receive, take and write, the service's own work, and the
  send itself;
- a hop is a send of N bytes in one process up to the next return of a
  receive of N bytes in another: the kernel's loopback and the wake-up of
  the reader, split by whether the reader ran on the writer's CPU.

Tracing slows the step (each event costs the kernel), so the absolute figures
are above an untraced run's; their proportions are what to read.

Usage: bench/lockstep_path.py BUILD_DIR [--dds fastdds|cyclonedds] [--domain N]
                              [--window S]
"""
import argparse
import json
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

# Fast DDS sends with sendto and receives with recvfrom, Cyclone with sendmsg and recvmsg. Each is
# taken at its exit, where its return value is the datagram's length, so that a send's own time
# (on loopback, the delivery into the reader's socket) counts in the stage on both backends.
EVENTS = ("syscalls:sys_exit_sendto,syscalls:sys_exit_sendmsg,syscalls:sys_exit_recvfrom,"
          "syscalls:sys_exit_recvmsg")
SENDS = ("syscalls:sys_exit_sendto", "syscalls:sys_exit_sendmsg")
RECEIVES = ("syscalls:sys_exit_recvfrom", "syscalls:sys_exit_recvmsg")
LINE = re.compile(r"\s*(\S+)\s+(\d+)/(\d+)\s+\[(\d+)\]\s+([\d.]+):\s+(\S+):\s*(.*)")
SERVICES = ("omni-hal-sim", "omni-estimator", "omni-controller", "omni-allocator")


def parse(lines, names):
    """Events of the services' processes, named by process: Cyclone names its threads."""
    for line in lines:
        m = LINE.match(line)
        if m:
            _, pid, tid, cpu, t, event, rest = m.groups()
            if int(pid) in names:
                yield float(t) * 1e6, names[int(pid)], int(tid), int(cpu), event, rest


def service_pids():
    names = {}
    for service in SERVICES:
        found = subprocess.run(["pgrep", "-x", service[:15]], capture_output=True, text=True)
        for pid in found.stdout.split():
            names[int(pid)] = service
    return names


def summarise(samples):
    s = sorted(samples)
    return {"n": len(s), "p50_us": statistics.median(s), "p90_us": s[int(0.9 * (len(s) - 1))]}


def analyse(events, min_count=300):
    """Stages and hops; a route seen fewer than min_count times in the window is left out."""
    last_receive = {}  # tid -> time of its last recvfrom return
    pending = {}  # datagram length -> (time, comm, cpu) of its sendto
    stages, hops = {}, {}
    for t, comm, tid, cpu, event, rest in events:
        if event in SENDS:
            try:
                length = int(rest.strip(), 16)
            except ValueError:
                continue
            if length <= 0 or length > 65536:
                continue  # a failed send (an error code)
            pending[length] = (t, comm, cpu)
            if tid in last_receive:
                stages.setdefault(comm, []).append(t - last_receive.pop(tid))
        elif event in RECEIVES:
            try:
                length = int(rest.strip(), 16)
            except ValueError:
                continue
            if length <= 0 or length > 65536:
                continue  # a receive that timed out or was interrupted
            last_receive[tid] = t
            sent = pending.get(length)
            if sent and sent[1] != comm:
                del pending[length]
                where = "same CPU" if sent[2] == cpu else "other CPU"
                hops.setdefault(f"{sent[1]} -> {comm} ({where})", []).append(t - sent[0])
    return {
        "stages": {k: summarise(v) for k, v in stages.items() if len(v) >= min_count},
        "hops": {k: summarise(v) for k, v in hops.items() if len(v) >= min_count},
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("build_dir")
    ap.add_argument("--dds", default="fastdds", choices=["fastdds", "cyclonedds"])
    ap.add_argument("--domain", type=int, default=45)
    ap.add_argument("--window", type=float, default=0.5, help="seconds traced")
    args = ap.parse_args()
    tool = Path(args.build_dir) / "bench" / "omni-bench-graph"
    # The tool's own window starts after take-off and a 2 s hover; trace inside it.
    graph = subprocess.Popen(
        [str(tool), "lockstep", "--dds", args.dds, "--domain", str(args.domain), "--seconds", "10"],
        stdout=subprocess.PIPE, text=True)
    try:
        time.sleep(8.0)
        names = service_pids()
        with tempfile.TemporaryDirectory() as tmp:
            data = Path(tmp) / "perf.data"
            subprocess.run(["perf", "record", "-q", "-a", "-o", str(data), "-e", EVENTS, "--",
                            "sleep", str(args.window)], check=True, stderr=subprocess.DEVNULL)
            script = subprocess.run(
                ["perf", "script", "-i", str(data), "-F", "comm,pid,tid,cpu,time,event,trace"],
                check=True, capture_output=True, text=True)
        result = analyse(parse(script.stdout.splitlines(), names))
        out, _ = graph.communicate(timeout=60)
    finally:
        if graph.poll() is None:
            graph.terminate()
            graph.wait()
    result["dds"] = args.dds
    result["traced_window_s"] = args.window
    # The tool measures its own window, which the trace falls inside: its factor is slowed too.
    result["graph_run"] = json.loads(out.strip().splitlines()[-1]) if out.strip() else None
    json.dump(result, sys.stdout, indent=1)
    print()


if __name__ == "__main__":
    main()
