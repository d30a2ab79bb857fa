#!/usr/bin/env python3
"""Summary of bench/hand_bench.sh: per hand, the meshes with at least 10 distinct recommended
grasps (issue 32's count: in `recommended`, planned with the hand file's friction, stable with
or without friction or stable with friction), the same count by H^s alone (stable with or
without friction; for the two-jaw Franka hand, either), the rejections by reason summed over
the meshes, and the plan time against the fingertip-only plan of the same mesh (median and
range of the per-mesh ratios), and the throughput: distinct recommended grasps (stable with
friction counted) per second of plan time, over all meshes and per mesh (issue 32 asks it at
--top 100, against BODex's 49 grasps/s for the Allegro hand on an RTX 3090)."""
import glob, json, os, statistics, sys

out = sys.argv[1]
def StableCount(plan, want, any_stable):
    """Recommended grasps stable by `want` (or, with any_stable, by either criterion), and
    those stable by either."""
    stable = with_friction = 0
    for ref in plan["recommended"]:
        g = plan[ref["list"]][ref["rank"] - 1]
        # The verdict the ranking reads: for two fingers, apart from the spin about their line.
        verdict = g["verdict_excluding_spin"] if g.get("spin_mode") and g.get("verdict_excluding_spin") else g["verdict"]
        stable += verdict == want or (any_stable and verdict.startswith("stable"))
        with_friction += verdict.startswith("stable")
    return stable, with_friction


HAND_REASONS = {"hand_unreachable", "hand_self_collision", "hand_below_table", "hand_hits_object",
                "hand_effort_limit", "hand_pregrasp_blocked"}
hands = ["allegro_right", "barrett_bh282", "robotiq_3f", "franka_hand"]
for hand in hands:
    plans = sorted(glob.glob(os.path.join(out, "*__%s.json" % hand)))
    good, good_with_friction, ratios, statuses, rejected, times, counts = 0, 0, [], {}, {}, [], []
    baseline_good = baseline_good_either = 0
    for path in plans:
        p = json.load(open(path))
        tips = json.load(open(path.replace(".json", ".tips.json")))
        want = "stable with friction" if hand == "franka_hand" else "stable with or without friction"
        stable, with_friction = StableCount(p, want, hand == "franka_hand")
        good += stable >= 10
        good_with_friction += with_friction >= 10
        counts.append(with_friction)
        statuses[p["status"]] = statuses.get(p["status"], 0) + 1
        for stats_key in ("candidates_rejected", "frictional_candidates_rejected"):
            for k, v in p["stats"][stats_key].items():
                if k in HAND_REASONS:
                    rejected[k] = rejected.get(k, 0) + v
        tips_stable, tips_either = StableCount(tips, want, hand == "franka_hand")
        baseline_good += tips_stable >= 10
        baseline_good_either += tips_either >= 10
        t, t0 = p["stats"]["seconds"]["total"], tips["stats"]["seconds"]["total"]
        times.append(t)
        ratios.append(t / t0)
    if not plans:
        continue
    print("%s: %d meshes; %d with >= 10 distinct recommended grasps (stable with friction counted); %d by H^s "
          "alone; statuses %s" % (hand, len(plans), good_with_friction, good, statuses))
    print("  recommended grasps per mesh (sorted): %s" % sorted(counts))
    print("  the fingertip-only plans of the same meshes: %d with >= 10 recommended (%d by H^s alone)" %
          (baseline_good_either, baseline_good))
    print("  hand rejections: %s" % dict(sorted(rejected.items())))
    print("  plan time / fingertip-only plan: median %.2fx (range %.2f-%.2fx); hand plan median %.2f s" %
          (statistics.median(ratios), min(ratios), max(ratios), statistics.median(times)))
    rates = sorted(c / t for c, t in zip(counts, times))
    print("  throughput: %.1f recommended grasps/s over all meshes (%d in %.1f s); per mesh median %.1f/s "
          "(range %.1f-%.1f)" % (sum(counts) / sum(times), sum(counts), sum(times), statistics.median(rates),
                                 rates[0], rates[-1]))
