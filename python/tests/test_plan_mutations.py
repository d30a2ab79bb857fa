"""A property of plan_from_json (docs/python.md): whatever a plan file holds, reading it and
then using it as a user would ends in a Plan or in ValueError / TypeError, never in
KeyError, AttributeError, IndexError or a crash. Random mutations of real plans (the fuzz
target's seeds: fingertips with friction, a load and robust metrics, simulated, and the
four bundled hands), seeded so that a failure repeats."""
import json
import math
import random

import numpy as np
import pytest

import grasp_planner as gp
from conftest import SOURCE_DIR

SEEDS = sorted((SOURCE_DIR / "tests" / "fuzz" / "corpus" / "plan_json").glob("*.json"))
VALUES = [None, math.nan, math.inf, 1e308, -1e308, 2 ** 63, -1, 0, 0.5, True, "x", "", [], {}, [0, 0, 0], [[]]]


def paths(node, path=()):
    """Every (container path, key) of the document, depth first."""
    items = node.items() if isinstance(node, dict) else enumerate(node) if isinstance(node, list) else ()
    for key, value in items:
        yield path, key
        yield from paths(value, path + (key,))


def mutate(document, rng):
    """One to three random edits: delete a field or element, or set it to one of VALUES."""
    doc = json.loads(json.dumps(document))
    for _ in range(rng.randint(1, 3)):
        where = list(paths(doc))
        container_path, key = where[rng.randrange(len(where))]
        container = doc
        for k in container_path:
            container = container[k]
        if rng.random() < 0.3:
            del container[key]
        else:
            container[key] = json.loads(json.dumps(rng.choice(VALUES)))
    return json.dumps(doc)  # NaN and Infinity as Python writes them: not JSON


def use(plan):
    """What a user of a plan reads, all of it."""
    repr(plan), plan.best, plan.is_success, plan.to_json()
    for g in plan.grasps + plan.frictional_grasps:
        repr(g)
        for array in (g.contact_positions, g.normals, g.forces, g.curvatures, g.fingertip_curvatures,
                      g.stiffness_matrices, g.fingertip_centers, g.approach_directions, g.reference_point):
            assert isinstance(array, np.ndarray)
        for model in (g.frictionless, g.frictional):
            repr(model), model.hessian, model.eigenvalues, model.stable, model.force_range
        g.grasp_file()
        if g.hand_pose is not None:
            assert g.world_pose(np.eye(4)).shape == (4, 4)
            assert set(g.joint_positions) == set(g.pregrasp_joint_positions)
            assert len(g.finger_names) == len(g.finger_links) == len(g.contact_positions)
    for g in plan.recommended:
        assert g in (plan.grasps if g.list == "grasps" else plan.frictional_grasps)


@pytest.mark.parametrize("seed", SEEDS, ids=lambda p: p.stem)
def test_random_mutations_raise_only_value_or_type_errors(seed):
    document = json.loads(seed.read_text())
    use(gp.plan_from_json(json.dumps(document), str(seed)))  # the seed itself reads
    rng = random.Random(seed.stem)
    counts = {"read": 0, "refused": 0}
    for _ in range(150):
        text = mutate(document, rng)
        try:
            plan = gp.plan_from_json(text, "mutated.json")
        except (ValueError, TypeError) as e:
            assert str(e).startswith("mutated.json: "), str(e)
            counts["refused"] += 1
            continue
        use(plan)
        counts["read"] += 1
    assert counts["refused"] > 0 and counts["read"] > 0, counts
