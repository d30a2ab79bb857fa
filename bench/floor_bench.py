#!/usr/bin/env python3
"""grasp-plan against the floor (issue 17): each round runs, in fresh processes and in turn,
mesh_floor (an OBJ read with tinyobjloader + FCL's BVHModel<RSS> build, nothing of the
planner) and grasp-plan with each binary given, on each mesh and finger count. Reports the
median wall time of each and the median of the per-round ratios to the floor (paired, so a
slow moment of this shared machine lands on both), and each one's peak resident memory.
With --floor-heap, each round also runs `mesh_floor --process-heap` (the floor under the heap
policy grasp-plan sets for itself, apps/process_heap.h) and reports the ratios to it as well.

Usage (from the project root, after scripts/build.sh):
  bench/floor_bench.py [--rounds N] [--fingers 3 4] [--floor-heap] [--plan NAME=BINARY ...] MESH.obj ...
Default: 7 rounds, 3 and 4 fingers, build/apps/grasp-plan as "plan".
"""
import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time


def run(command):
    """Wall seconds and peak resident MiB of one fresh process (its output discarded)."""
    start = time.perf_counter()
    child = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, status, usage = os.wait4(child.pid, 0)
    wall = time.perf_counter() - start
    code = os.waitstatus_to_exitcode(status)
    if code not in (0, 3):  # 3: grasp-plan's "no stable grasp", still a full plan
        sys.exit(f"floor_bench: {' '.join(command)} exited with {code}")
    return wall, usage.ru_maxrss / 1024.0


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("meshes", nargs="+")
    parser.add_argument("--rounds", type=int, default=7)
    parser.add_argument("--fingers", type=int, nargs="+", default=[3, 4])
    parser.add_argument("--floor", default="build/bench/mesh_floor")
    parser.add_argument("--plan", action="append", default=[], metavar="NAME=BINARY")
    parser.add_argument("--floor-heap", action="store_true", help="also the floor under grasp-plan's heap policy")
    args = parser.parse_args()
    plans = [p.split("=", 1) for p in args.plan] or [["plan", "build/apps/grasp-plan"]]
    out = os.path.join(tempfile.mkdtemp(prefix="floor_bench_"), "plan.json")
    floors = [("floor", [args.floor])] + ([("floor-heap", [args.floor, "--process-heap"])] if args.floor_heap else [])
    print("| mesh | fingers | " + " | ".join(f"{f}" for f, _ in floors) + " | "
          + " | ".join(" | ".join([n] + [f"{n} / {f}" for f, _ in floors] + [f"{n} peak"]) for n, _ in plans) + " |")
    print("|---|---|" + "---|" * len(floors) + ("---|" * (len(floors) + 2)) * len(plans))
    for mesh in args.meshes:
        for fingers in args.fingers:
            floor = {f: [] for f, _ in floors}
            walls = {n: [] for n, _ in plans}
            ratios = {(n, f): [] for n, _ in plans for f, _ in floors}
            peaks = {n: 0.0 for n, _ in plans}
            for _ in range(args.rounds):
                this_round = {}
                for name, command in floors:
                    this_round[name], _ = run(command + [mesh])
                    floor[name].append(this_round[name])
                for name, binary in plans:
                    w, peak = run([binary, mesh, "--fingers", str(fingers), "-o", out])
                    walls[name].append(w)
                    for f, _ in floors:
                        ratios[(name, f)].append(w / this_round[f])
                    peaks[name] = max(peaks[name], peak)
            cells = [" | ".join([f"{1000 * statistics.median(walls[n]):.0f} ms"]
                                + [f"{statistics.median(ratios[(n, f)]):.2f}×" for f, _ in floors]
                                + [f"{peaks[n]:.0f} MiB"]) for n, _ in plans]
            print(f"| {os.path.basename(mesh)} | {fingers} | "
                  + " | ".join(f"{1000 * statistics.median(floor[f]):.0f} ms" for f, _ in floors) + " | "
                  + " | ".join(cells) + " |", flush=True)


if __name__ == "__main__":
    main()
