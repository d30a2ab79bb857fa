#!/usr/bin/env bash
# Issue 13's measurement: do the top grasps surround the centre of mass once the planner
# balances the object's weight? For the bunny (--density 500) and the power drill (--mass 1.5),
# plans with and without the weight; per list, the distance of the centre of mass from the
# centroid of each top-10 grasp's contacts, and how many of them hold the weight.
# Usage: bench/load_bench.sh [BUILD_DIR]   (from the project root; prints a Markdown table)
set -eu
build=${1:-build}
plan=$build/apps/grasp-plan
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
meshes=../shared/meshes
run() {  # run NAME MESH FORCE LOAD_FLAGS...
  local name=$1 mesh=$2 force=$3
  shift 3
  "$plan" "$mesh" --friction 0.5 --force "$force" --threads 2 -q -o "$tmp/$name-none.json" >/dev/null 2>&1 || true
  "$plan" "$mesh" --friction 0.5 --force "$force" --threads 2 -q "$@" -o "$tmp/$name-load.json" >/dev/null 2>&1 || true
  /usr/bin/python3 - "$name" "$*" "$force" "$tmp/$name-none.json" "$tmp/$name-load.json" <<'PY'
import json, sys
import numpy as np
name, flags, force, none_path, load_path = sys.argv[1:]
loaded = json.load(open(load_path))
com = np.array(loaded["load"]["point"])
weight = np.linalg.norm(loaded["load"]["force"])
for label, path in (("no load", none_path), (flags, load_path)):
    plan = json.load(open(path))
    for key in ("grasps", "frictional_grasps"):
        top = plan[key][:10]
        if not top:
            print("| %s | %s | %s | 0 | - | - | - | - |" % (name, label, key))
            continue
        d = [1000 * np.linalg.norm(np.mean([c["position"] for c in g["contacts"]], axis=0) - com) for g in top]
        holds = [g.get("holds") for g in top]
        held = "-" if holds[0] is None else "%d" % sum(1 for h in holds if h and h["holds_the_weight"])
        # stable by the list's own model: H^s for grasps, H^r for frictional_grasps
        wanted = ("stable with or without friction",) if key == "grasps" else ("stable with or without friction", "stable with friction")
        stable = sum(1 for g in top if (g["verdict_excluding_spin"] or g["verdict"]) in wanted)
        print("| %s | %s | %s | %d | %.1f | %.1f | %s | %d |" % (name, label, key, len(top), np.median(d), max(d), held, stable))
print("| %s | | weight %.2f N (%.3f kg), grip %s N, mu 0.5 | | | | | |" % (name, weight, loaded["load"]["mass"], force))
PY
}
echo "| mesh | load | list | top | median d_CoM (mm) | max d_CoM (mm) | hold the weight | stable by the list's model |"
echo "|---|---|---|---|---|---|---|---|"
run bunny "$meshes/ref_stanford_bunny.obj" 10 --density 500
run drill "$meshes/ycb_035_power_drill.obj" 20 --mass 1.5
