#!/usr/bin/python3
"""Does the ranking predict holding? grasp-plan, then grasp-sim, over meshes; tables in Markdown.

Usage: bench/sim_experiment.py [--fingers 3 4] [--friction none 0.5] [--top 10] [--jobs 2]
           [--out DIR] [--sim-args "..."] MESH...

For each mesh, finger count and friction setting, plans with `build/apps/grasp-plan --top N`
(frictionless hand, or `--friction MU`, whose frictional list is ranked by H^r), simulates
every reported grasp of the list with `build/apps/grasp-sim` (the frictionless list without
friction, the frictional list with μ), and prints:
  - how many grasps settle (the object within 5 mm of the planned pose before any
    perturbation), the share of trials held (all, gravity, random) and by rank;
  - how well the ranking value predicts it: ROC AUC (Mann-Whitney; a random score has 0.5)
    and Spearman's ρ with the fraction of trials held;
  - the time per trial.
A grasp "holds" when every one of its trials succeeded (grasp-sim's bounds).
"""
import argparse
import json
import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PLAN = os.path.join(ROOT, "build", "apps", "grasp-plan")
SIM = os.path.join(ROOT, "build", "apps", "grasp-sim")


def ranks(values):
    """Average ranks (1-based), ties shared."""
    order = sorted(range(len(values)), key=lambda i: values[i])
    r = [0.0] * len(values)
    i = 0
    while i < len(order):
        j = i
        while j + 1 < len(order) and values[order[j + 1]] == values[order[i]]:
            j += 1
        for k in range(i, j + 1):
            r[order[k]] = (i + j) / 2.0 + 1.0
        i = j + 1
    return r


def auc(scores, labels):
    """P(score of a holding grasp > score of a failing one), ties half: Mann-Whitney U / (n1 n0)."""
    pos = sum(1 for y in labels if y)
    neg = len(labels) - pos
    if pos == 0 or neg == 0:
        return None
    r = ranks(scores)
    return (sum(ri for ri, y in zip(r, labels) if y) - pos * (pos + 1) / 2.0) / (pos * neg)


def spearman(x, y):
    if len(x) < 3:
        return None
    rx, ry = ranks(x), ranks(y)
    mx, my = sum(rx) / len(rx), sum(ry) / len(ry)
    sxy = sum((a - mx) * (b - my) for a, b in zip(rx, ry))
    sxx = sum((a - mx) ** 2 for a in rx)
    syy = sum((b - my) ** 2 for b in ry)
    return sxy / (sxx * syy) ** 0.5 if sxx > 0 and syy > 0 else None


def run_case(mesh, fingers, friction, top, out_dir, sim_args, reuse):
    name = "%s-%df-%s" % (os.path.splitext(os.path.basename(mesh))[0], fingers, friction)
    plan_path = os.path.join(out_dir, name + ".plan.json")
    sim_path = os.path.join(out_dir, name + ".sim.json")
    if reuse and os.path.exists(sim_path):
        with open(sim_path) as f:
            return name, json.load(f), None
    args = [PLAN, mesh, "--fingers", str(fingers), "--top", str(top), "-q", "-o", plan_path]
    if friction != "none":
        args += ["--friction", friction]
    plan = subprocess.run(args, capture_output=True, text=True)
    if plan.returncode not in (0, 3):
        return name, None, "grasp-plan exit %d: %s" % (plan.returncode, plan.stderr.strip())
    sim = subprocess.run([SIM, plan_path, "--threads", "1", "-o", sim_path] + sim_args, capture_output=True, text=True)
    if sim.returncode != 0:
        return name, None, "grasp-sim exit %d: %s" % (sim.returncode, sim.stderr.strip())
    with open(sim_path) as f:
        return name, json.load(f), None


def rows_of(doc, list_name):
    out = []
    for i, g in enumerate(doc.get(list_name, [])):
        s = g.get("simulation")
        if not s:
            continue
        per = s["per_perturbation"]
        gravity = [v["success"] for k, v in per.items() if k.startswith("gravity")]
        random = [v["success"] for k, v in per.items() if k.startswith("random")]
        out.append({
            "rank": i + 1,
            "ranking_value": g.get("ranking_value"),
            "held": s["successes"] == s["trials"],
            "fraction": s["successes"] / s["trials"] if s["trials"] else 0.0,
            "gravity": sum(gravity) / len(gravity) if gravity else None,
            "random": sum(random) / len(random) if random else None,
            "settled": s["settle_displacement"]["translation"] <= 0.005,
            "seconds": s["seconds"],
            "trials": s["trials"],
        })
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("meshes", nargs="+")
    ap.add_argument("--fingers", nargs="+", type=int, default=[3])
    ap.add_argument("--friction", nargs="+", default=["none"], help="'none' or μ values")
    ap.add_argument("--top", type=int, default=10)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default="/tmp/sim_experiment")
    ap.add_argument("--sim-args", default="", help="extra grasp-sim arguments, one string")
    ap.add_argument("--reuse", action="store_true", help="read the simulations already in --out instead of running them")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    cases = [(m, f, mu) for m in a.meshes for f in a.fingers for mu in a.friction]
    with ThreadPoolExecutor(a.jobs) as pool:
        results = list(pool.map(lambda c: run_case(c[0], c[1], c[2], a.top, a.out, a.sim_args.split(), a.reuse), cases))
    by_setting = {}
    for (mesh, fingers, mu), (name, doc, err) in zip(cases, results):
        if err:
            print("skipped %s: %s" % (name, err), file=sys.stderr)
            continue
        list_name = "grasps" if mu == "none" else "frictional_grasps"
        by_setting.setdefault((fingers, mu), []).extend(rows_of(doc, list_name))

    def pct(values):
        values = [v for v in values if v is not None]
        return "%.0f %%" % (100.0 * sum(values) / len(values)) if values else "-"

    def num(v):
        return "-" if v is None else "%.2f" % v

    print("| fingers | friction | grasps | settled (< 5 mm) | trials held: all / gravity / random | "
          "by rank 1-2 / 3-5 / 6-10 | AUC (held all) | AUC (held random) | Spearman ρ | s per trial |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for (fingers, mu), rows in sorted(by_setting.items()):
        if not rows:
            continue
        score = [r["ranking_value"] for r in rows]

        def rate(lo, hi):
            return pct([r["fraction"] for r in rows if lo <= r["rank"] <= hi])

        trials = sum(r["trials"] for r in rows)
        print("| %d | %s | %d | %s | %s / %s / %s | %s / %s / %s | %s | %s | %s | %.3f |" % (
            fingers, mu, len(rows), pct([r["settled"] for r in rows]),
            pct([r["fraction"] for r in rows]), pct([r["gravity"] for r in rows]), pct([r["random"] for r in rows]),
            rate(1, 2), rate(3, 5), rate(6, 10),
            num(auc(score, [r["held"] for r in rows])),
            num(auc(score, [r["random"] == 1.0 for r in rows])),
            num(spearman(score, [r["fraction"] for r in rows])),
            sum(r["seconds"] for r in rows) / max(1, trials)))


if __name__ == "__main__":
    main()
