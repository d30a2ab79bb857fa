#!/usr/bin/python3
"""Thread scaling of whole plans: grasp-plan on one mesh with OMP_NUM_THREADS 1 and 2, in
fresh processes, binaries and thread counts alternated round by round (the machines are
shared and noisy), timed by the planner's own stage clock (the JSON's stats.seconds).

Prints, per binary, the median of each stage at 1 and 2 threads and the median of the paired
ratios (round by round, 1 thread over 2). Run from the project root:

  bench/thread_ratio.py --rounds 12 --plan before=/tmp/before/grasp-plan --plan after=build/apps/grasp-plan \\
      ../shared/meshes/ycb_006_mustard_bottle.obj

Arguments after `--` are passed to every grasp-plan (default: the default request).
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

STAGES = ["prepare", "sites", "generate", "rank", "analyse", "total"]


def plan_seconds(binary, mesh, threads, extra, out):
    env = dict(os.environ, OMP_NUM_THREADS=str(threads))
    run = subprocess.run([binary, mesh, *extra, "-o", out], env=env, stdout=subprocess.DEVNULL,
                         stderr=subprocess.PIPE, text=True)
    if run.returncode != 0:
        sys.exit(f"{binary} {mesh}: exit {run.returncode}: {run.stderr.strip()[-300:]}")
    with open(out) as f:
        return json.load(f)["stats"]["seconds"]


def main():
    argv = sys.argv[1:]
    extra = argv[argv.index("--") + 1:] if "--" in argv else []
    argv = argv[:argv.index("--")] if "--" in argv else argv
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("mesh")
    parser.add_argument("--rounds", type=int, default=12)
    parser.add_argument("--plan", action="append", default=[], metavar="NAME=BINARY",
                        help="a grasp-plan to time (repeatable; default after=build/apps/grasp-plan)")
    args = parser.parse_args(argv)
    if args.rounds < 1:
        sys.exit(f"--rounds {args.rounds}: must be at least 1")
    plans = [p.split("=", 1) for p in (args.plan or ["after=build/apps/grasp-plan"])]
    for p in plans:
        if len(p) != 2 or not os.access(p[1], os.X_OK):
            sys.exit(f"--plan {'='.join(p)}: expected NAME=BINARY, an executable file")
    if not os.path.isfile(args.mesh):
        sys.exit(f"{args.mesh}: no such file")
    runs = {(name, t): [] for name, _ in plans for t in (1, 2)}
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "plan.json")
        for r in range(args.rounds):
            order = plans if r % 2 == 0 else plans[::-1]
            for name, binary in order:
                for t in ((1, 2) if r % 2 == 0 else (2, 1)):
                    runs[(name, t)].append(plan_seconds(binary, args.mesh, t, extra, out))
    print(f"{args.mesh}, {args.rounds} rounds; medians (ms) and the median of the paired ratios")
    for name, _ in plans:
        print(f"\n{name}:\n  stage       1 thread  2 threads  ratio")
        for s in STAGES:
            one = [x[s] for x in runs[(name, 1)]]
            two = [x[s] for x in runs[(name, 2)]]
            ratio = statistics.median(a / b for a, b in zip(one, two))
            print(f"  {s:9s} {1e3 * statistics.median(one):9.1f} {1e3 * statistics.median(two):10.1f}  {ratio:5.2f}x")


if __name__ == "__main__":
    main()
