#!/usr/bin/env python3
"""The cost of `grasp-bench merge` on a large table (BENCHMARKS.md, "A dataset at scale").

Takes the rows of a real grasp-bench CSV, repeats them into ROWS rows of one made-up dataset
(each copy a new index and file name, the dataset id the same for all), splits them into
SHARDS shard files as `--shard K/N` would (index mod N), and times `grasp-bench merge` over
them in fresh processes (median of --rounds), with its peak memory (/usr/bin/time).

Usage: merge_bench.py GRASP_BENCH SOURCE.csv [--rows 10000] [--shards 16] [--rounds 5]
"""
import argparse
import csv
import os
import statistics
import subprocess
import sys
import tempfile
import time


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("grasp_bench")
    ap.add_argument("source_csv")
    ap.add_argument("--rows", type=int, default=10000)
    ap.add_argument("--shards", type=int, default=16)
    ap.add_argument("--rounds", type=int, default=5)
    args = ap.parse_args()
    with open(args.source_csv, newline="") as f:
        reader = csv.DictReader(f)
        header = reader.fieldnames
        source = list(reader)
    if not source:
        sys.exit(f"merge_bench: {args.source_csv} has no rows")
    dataset = f"{args.rows}:merge-bench"
    with tempfile.TemporaryDirectory() as tmp:
        writers, files = [], []
        for k in range(args.shards):
            f = open(os.path.join(tmp, f"shard-{k + 1}.csv"), "w", newline="")
            files.append(f)
            w = csv.DictWriter(f, fieldnames=header, lineterminator="\n")
            w.writeheader()
            writers.append(w)
        for i in range(args.rows):
            row = dict(source[i % len(source)])
            row["index"] = str(i)
            row["file"] = f"copy{i // len(source)}/{row['file']}"
            row["dataset"] = dataset
            writers[i % args.shards].writerow(row)
        for f in files:
            f.close()
        shards = [os.path.join(tmp, f"shard-{k + 1}.csv") for k in range(args.shards)]
        size = sum(os.path.getsize(s) for s in shards)
        walls, peaks = [], []
        for r in range(args.rounds):
            out = os.path.join(tmp, "all.csv")
            for p in (out, out + ".json"):
                if os.path.exists(p):
                    os.remove(p)
            start = time.perf_counter()
            done = subprocess.run(["/usr/bin/time", "-f", "%M", args.grasp_bench, "merge", *shards, "--out", out,
                                   "--json", out + ".json"], capture_output=True, text=True)
            walls.append(time.perf_counter() - start)
            if done.returncode != 0:
                sys.exit(f"merge_bench: merge failed: {done.stderr}")
            peaks.append(int(done.stderr.strip().splitlines()[-1]) / 1024)
            with open(out) as f:
                merged = sum(1 for _ in f) - 1
            if merged != args.rows:
                sys.exit(f"merge_bench: merged {merged} rows, expected {args.rows}")
        print(f"{args.rows} rows in {args.shards} shards ({size / 2**20:.1f} MiB of CSV): merge to CSV + JSON "
              f"median {statistics.median(walls):.3f} s (min {min(walls):.3f}, max {max(walls):.3f}, "
              f"{args.rounds} rounds), peak {statistics.median(peaks):.1f} MiB")


if __name__ == "__main__":
    main()
