#!/usr/bin/python3
"""Does the ranking predict holding? grasp-plan, then grasp-sim, over meshes; tables in Markdown.

Usage: bench/sim_experiment.py [--fingers 3 4] [--mu 0.5] [--top 20] [--robust-samples 25]
           [--jobs 2] [--out DIR] [--reuse] [--sim-args "..."] [--settings S,...] MESH...

For each mesh and finger count, one plan: `grasp-plan MESH --fingers F --friction MU --top N
--robust-samples S` (its frictionless list is ranked by lambda_min(H^s), its frictional list by
lambda_min(H^r); every grasp carries epsilon and the robust metrics). Then `grasp-sim` runs the
trials of three settings (docs/validation.md):
  - frictionless list, no friction in the engine (the frictionless model's own claim);
  - frictionless list, with friction MU (the seed's claim: H^s-stable holds with or without);
  - frictional list, with friction MU.
A grasp "holds" when all its trials succeed (grasp-sim's bounds). For each setting it prints:
  - the share of grasps that settle (< 5 mm before any perturbation) and of trials held;
  - success (the fraction of trials held) by rank decile;
  - how well each score predicts holding: ROC AUC (Mann-Whitney, ties half) over all grasps of
    the setting, and the mean of the per-mesh AUCs (meshes with grasps that hold and that fail:
    does the score order one object's grasps?), Spearman's rho with the fraction held, and a
    random score's AUC (mean and 5-95 % range over 200 seeded permutations);
  - the H^s-stable grasps against the others;
  - the time per trial.
--reuse reads the plans and simulations already in --out (to re-tabulate without re-running);
with plans of a longer --top copied there, their first --top grasps are simulated. --settings
runs some of the three only (e.g. frictional/mu); --sim-args passes grasp-sim options to all,
e.g. "--placement-sigma 0.005" for placement error in every trial.
"""
import argparse
import json
import os
import random
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PLAN = os.path.join(ROOT, "build", "apps", "grasp-plan")
SIM = os.path.join(ROOT, "build", "apps", "grasp-sim")
NEG_INF = float("-inf")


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


def run(args):
    p = subprocess.run(args, capture_output=True, text=True)
    return p.returncode, p.stderr.strip()


SETTINGS = ["frictionless/none", "frictionless/mu", "frictional/mu"]


def run_case(mesh, fingers, a):
    """Plans one mesh and simulates its three settings; returns (name, {setting: doc}, error)."""
    name = "%s-%df" % (os.path.splitext(os.path.basename(mesh))[0], fingers)
    plan_path = os.path.join(a.out, name + ".plan.json")
    sims = {"frictionless/none": (["--lists", "grasps"], "grasps"),
            "frictionless/mu": (["--lists", "grasps", "--with-friction"], "grasps"),
            "frictional/mu": (["--lists", "frictional_grasps"], "frictional_grasps")}
    sims = {k: v for k, v in sims.items() if k in a.settings}
    docs = {}
    if not (a.reuse and os.path.exists(plan_path)):
        code, err = run([PLAN, mesh, "--fingers", str(fingers), "--friction", str(a.mu), "--top", str(a.top),
                         "--robust-samples", str(a.robust_samples), "--threads", "1", "-q", "-o", plan_path])
        if code not in (0, 3):
            return name, None, "grasp-plan exit %d: %s" % (code, err)
    for setting, (extra, list_name) in sims.items():
        sim_path = os.path.join(a.out, "%s.%s.sim.json" % (name, setting.replace("/", "-")))
        if not (a.reuse and os.path.exists(sim_path)):
            code, err = run([SIM, plan_path, "--threads", "1", "--top", str(a.top), "-o", sim_path] + extra +
                            a.sim_args.split())
            if code != 0:
                return name, None, "grasp-sim exit %d: %s" % (code, err)
        with open(sim_path) as f:
            docs[setting] = (json.load(f), list_name)
    return name, docs, None


def score_of(g, key):
    """A grasp's score by name; None when it has none (-inf in the AUCs: it ranks last)."""
    rob = g.get("robustness") or {}
    if key == "lambda_Hs":
        fl = g.get("frictionless") or {}
        return fl.get("ranking_value") if fl.get("defined") else None
    if key == "lambda_Hr":
        fr = g.get("frictional") or {}
        return fr.get("ranking_value") if fr.get("defined") else None
    if key == "epsilon":
        return g.get("ferrari_canny_epsilon")
    if key == "robust_stable":
        return rob.get("stable_fraction")
    if key == "robust_lambda_q10":
        return rob.get("ranking_value_q10")
    if key == "robust_epsilon_mean":
        return rob.get("ferrari_canny_mean")
    if key == "robust_epsilon_q10":
        return rob.get("ferrari_canny_q10")
    if key == "lambda_per_weight":
        # The list's own ranking value over the object's weight (1/m): its inverse is the model's deflection
        # of the weakest mode under the weight, and a kick of speed v moves it by v sqrt(m / lambda): the same
        # order. Within one mesh the list's order; across meshes it tells a heavy object from a light one.
        m = (g.get("simulation") or {}).get("mass")
        v = g.get("ranking_value")
        return v / (m * 9.81) if m and v is not None else None
    if key == "list_order":
        return -g["rank"]  # the list's own order (its ranking value, placed and blocked)
    raise KeyError(key)


SCORES = ["list_order", "lambda_per_weight", "lambda_Hs", "lambda_Hr", "epsilon", "robust_stable", "robust_lambda_q10",
          "robust_epsilon_mean", "robust_epsilon_q10"]


def rows_of(mesh, doc, list_name, top):
    out = []
    for g in doc.get(list_name, []):
        s = g.get("simulation")
        if not s or g["rank"] > top:  # --reuse of a longer plan: its first `top` are this plan's (top-k prefix)
            continue
        per = s["per_perturbation"]
        gravity = [v["success"] for k, v in per.items() if k.startswith("gravity")]
        rand = [v["success"] for k, v in per.items() if k.startswith("random")]
        row = {
            "mesh": mesh,
            "rank": g["rank"],
            "held": s["successes"] == s["trials"],
            "held_random": bool(rand) and all(rand),
            "fraction": s["successes"] / s["trials"] if s["trials"] else 0.0,
            "gravity": sum(gravity) / len(gravity) if gravity else None,
            "random": sum(rand) / len(rand) if rand else None,
            "settled": s["settle_displacement"]["translation"] <= 0.005,
            "seconds": s["seconds"],
            "trials": s["trials"],
            "hs_stable": bool((g.get("frictionless") or {}).get("stable")),
        }
        for k in SCORES:
            row[k] = score_of(g, k)
        out.append(row)
    return out


def pct(values):
    values = [v for v in values if v is not None]
    return "%.0f %%" % (100.0 * sum(values) / len(values)) if values else "-"


def num(v):
    return "-" if v is None else "%.2f" % v


def scores(rows, key):
    return [NEG_INF if r[key] is None else r[key] for r in rows]


def per_mesh_auc(rows, key, label):
    values = []
    for mesh in sorted({r["mesh"] for r in rows}):
        sub = [r for r in rows if r["mesh"] == mesh]
        v = auc(scores(sub, key), [r[label] for r in sub])
        if v is not None:
            values.append(v)
    return (sum(values) / len(values), len(values)) if values else (None, 0)


def random_auc(rows, label, seed=1, draws=200):
    rng = random.Random(seed)
    labels = [r[label] for r in rows]
    values = []
    for _ in range(draws):
        v = auc([rng.random() for _ in rows], labels)
        if v is not None:
            values.append(v)
    if not values:
        return None
    values.sort()
    return sum(values) / len(values), values[int(0.05 * len(values))], values[int(0.95 * len(values)) - 1]


def print_tables(by_setting, top):
    print("### Holding by setting\n")
    print("| fingers | list / engine friction | grasps | settled | trials held: all / gravity / random | "
          "grasps held | H^s-stable grasps held (others) | s per trial |")
    print("|---|---|---|---|---|---|---|---|")
    for (fingers, setting), rows in sorted(by_setting.items()):
        trials = sum(r["trials"] for r in rows)
        hs = [r for r in rows if r["hs_stable"]]
        other = [r for r in rows if not r["hs_stable"]]
        print("| %d | %s | %d | %s | %s / %s / %s | %s | %s of %d (%s of %d) | %.3f |" % (
            fingers, setting, len(rows), pct([r["settled"] for r in rows]),
            pct([r["fraction"] for r in rows]), pct([r["gravity"] for r in rows]), pct([r["random"] for r in rows]),
            pct([r["held"] for r in rows]), pct([r["held"] for r in hs]), len(hs), pct([r["held"] for r in other]),
            len(other), sum(r["seconds"] for r in rows) / max(1, trials)))

    print("\n### The model's own prediction: deflection of the weakest mode under the weight\n")
    print("m g / lambda (lambda: the list's ranking value, N/m) against the trials' 5 mm bound: the linear model's "
          "static deflection under the object's weight along its weakest direction (an upper bound for a weight "
          "along any other). Gravity trials held, and all ten trials held, for grasps predicted within the bound "
          "and beyond it.\n")
    print("| fingers | list / engine friction | within 5 mm: grasps | gravity trials held | grasps held | "
          "beyond: grasps | gravity trials held | grasps held |")
    print("|---|---|---|---|---|---|---|---|")
    for (fingers, setting), rows in sorted(by_setting.items()):
        def deflection(r):
            lpw = r["lambda_per_weight"]
            return None if lpw is None or lpw <= 0 else 1.0 / lpw
        within = [r for r in rows if deflection(r) is not None and deflection(r) <= 0.005]
        beyond = [r for r in rows if r not in within]
        print("| %d | %s | %d | %s | %s | %d | %s | %s |" % (
            fingers, setting, len(within), pct([r["gravity"] for r in within]), pct([r["held"] for r in within]),
            len(beyond), pct([r["gravity"] for r in beyond]), pct([r["held"] for r in beyond])))

    size = max(1, top // 10)
    print("\n### Trials held by rank decile (ranks %d per decile)\n" % size)
    print("| fingers | list / engine friction | " + " | ".join("%d-%d" % (1 + k * size, (k + 1) * size)
                                                        for k in range(10)) + " |")
    print("|---|---|" + "---|" * 10)
    for (fingers, setting), rows in sorted(by_setting.items()):
        cells = [pct([r["fraction"] for r in rows if k * size < r["rank"] <= (k + 1) * size]) for k in range(10)]
        print("| %d | %s | %s |" % (fingers, setting, " | ".join(cells)))

    for label, title in (("held", "all ten trials held"), ("held_random", "the four random (kick) trials held")):
        print("\n### How well each score predicts holding: %s\n" % title)
        print("AUC over all grasps of the setting / mean per-mesh AUC (meshes with both outcomes) / Spearman rho"
              " with the fraction of trials held. '-': the score is undefined for the list, or one outcome only.\n")
        print("| fingers | list / engine friction | held | random score: AUC (5-95 %) | " + " | ".join(SCORES) + " |")
        print("|---|---|---|---|" + "---|" * len(SCORES))
        for (fingers, setting), rows in sorted(by_setting.items()):
            labels = [r[label] for r in rows]
            cells = []
            for k in SCORES:
                if all(r[k] is None for r in rows):
                    cells.append("-")
                    continue
                s = scores(rows, k)
                pm, n = per_mesh_auc(rows, k, label)
                cells.append("%s / %s (%d) / %s" % (num(auc(s, labels)), num(pm), n,
                                                      num(spearman(s, [r["fraction"] for r in rows]))))
            ra = random_auc(rows, label)
            print("| %d | %s | %s | %s | %s |" % (fingers, setting, pct(labels),
                                                  "-" if ra is None else "%.2f (%.2f-%.2f)" % ra, " | ".join(cells)))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("meshes", nargs="+")
    ap.add_argument("--fingers", nargs="+", type=int, default=[3])
    ap.add_argument("--mu", type=float, default=0.5)
    ap.add_argument("--top", type=int, default=20)
    ap.add_argument("--robust-samples", type=int, default=25)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default="/tmp/sim_experiment")
    ap.add_argument("--sim-args", default="", help="extra grasp-sim arguments, one string")
    ap.add_argument("--reuse", action="store_true", help="read the plans and simulations already in --out")
    ap.add_argument("--settings", default=",".join(SETTINGS),
                    help="which of the three settings to simulate, comma-separated (default all)")
    a = ap.parse_args()
    a.settings = a.settings.split(",")
    for setting in a.settings:
        if setting not in SETTINGS:
            ap.error("--settings: %r is not one of %s" % (setting, ", ".join(SETTINGS)))
    os.makedirs(a.out, exist_ok=True)
    cases = [(m, f) for m in a.meshes for f in a.fingers]
    with ThreadPoolExecutor(a.jobs) as pool:
        results = list(pool.map(lambda c: run_case(c[0], c[1], a), cases))
    by_setting = {}
    for (mesh, fingers), (name, docs, err) in zip(cases, results):
        if err:
            print("skipped %s: %s" % (name, err), file=sys.stderr)
            continue
        for setting, (doc, list_name) in docs.items():
            by_setting.setdefault((fingers, setting), []).extend(rows_of(mesh, doc, list_name, a.top))
    print_tables(by_setting, a.top)


if __name__ == "__main__":
    main()
