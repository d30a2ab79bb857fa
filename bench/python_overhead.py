#!/usr/bin/env python3
"""The overhead of the Python API (BENCHMARKS.md, "Python API"): grasp_planner.plan() on a
prepared Object, the whole call as a user makes it (arguments, the plan, its JSON document,
the dict and the Grasp objects with numpy arrays), against the bare C++ PlanGrasps() on the
same object in the same process (grasp_planner._core.plan_seconds: the call alone, timed in
C++). Alternated, ABAB..., so that both see the same machine; medians of the pairs.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_overhead.py [REPEATS]
"""
import os
import statistics
import sys
import time

import grasp_planner as gp
from grasp_planner import _core

MESHES = ["ycb_006_mustard_bottle", "ycb_025_mug", "ycb_035_power_drill"]
repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 15
root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "shared", "meshes")
print("| mesh | fingers | C++ PlanGrasps, median (s) | Python plan(), median (s) | ratio, median of pairs (range) |")
print("|---|---|---|---|---|")
for name in MESHES:
    obj = gp.Object(gp.load_mesh(os.path.join(root, name + ".obj")))
    for fingers in (3, 4):
        hand = gp.Hand(fingers=fingers)
        gp.plan(obj, hand, threads=2)  # warm: the object's kept surface samples, caches
        cpp, py, ratios = [], [], []
        for _ in range(repeats):
            c = _core.plan_seconds(obj, hand, threads=2)
            start = time.perf_counter()
            plan = gp.plan(obj, hand, threads=2)
            p = time.perf_counter() - start
            assert plan.grasps
            cpp.append(c)
            py.append(p)
            ratios.append(p / c)
        print("| %s | %d | %.4f | %.4f | %.3f (%.3f-%.3f) |" % (name[4:], fingers, statistics.median(cpp),
                                                           statistics.median(py), statistics.median(ratios),
                                                           min(ratios), max(ratios)))
