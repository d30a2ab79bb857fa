"""The same plan through Python and through grasp-plan gives the same JSON, and the JSON
goes both ways (plan_from_json, to_json, grasp-stability on a planned grasp)."""
import json

import numpy as np
import pytest

import grasp_planner as gp
from conftest import MUSTARD, SHARED_MESHES, SOURCE_DIR, run_tool, without_timings


@pytest.mark.parametrize("flags,hand_kwargs,plan_kwargs", [
    (["--fingers", "3", "--top", "5"], {"fingers": 3}, {"top": 5}),
    (["--fingers", "4", "--friction", "0.5", "--top", "4", "--seed", "7", "--table", "0.0", "--tip-radius", "0.012"],
     {"fingers": 4, "friction": 0.5, "tip_radius": 0.012}, {"top": 4, "seed": 7, "table": gp.Table(0.0)}),
    (["--friction", "0.5", "--top", "2", "--candidates", "2000", "--mass", "0.3", "--gravity", "0", "-9.81", "0"],
     {"friction": 0.5}, {"top": 2, "candidates": 2000, "mass": 0.3, "gravity": (0, -9.81, 0)}),
    (["--friction", "0.5", "--top", "3", "--robust-samples", "8", "--robust-position-sigma", "0.004",
      "--robust-normal-sigma-deg", "1", "--robust-curvature-sigma", "0.1", "--robust-friction-sigma", "0.05"],
     {"friction": 0.5}, {"top": 3, "robust_samples": 8, "robust_position_sigma": 0.004, "robust_normal_sigma_deg": 1,
                         "robust_curvature_sigma": 0.1, "robust_friction_sigma": 0.05}),
])
def test_python_plan_equals_cli_plan(tmp_path, mustard, flags, hand_kwargs, plan_kwargs):
    out = tmp_path / "cli.json"
    run_tool("grasp-plan", MUSTARD, *flags, "--threads", "2", "-o", out)
    cli = json.loads(out.read_text())
    plan = gp.plan(mustard, gp.Hand(**hand_kwargs), threads=2, **plan_kwargs)
    assert plan.status == cli["status"] == "success"
    assert without_timings(plan.data) == without_timings(cli)
    assert len(plan.grasps) > 0
    if "friction" in hand_kwargs:
        assert len(plan.frictional_grasps) > 0
    for g in plan.grasps + plan.frictional_grasps:
        if "robust_samples" in plan_kwargs:
            assert g.robustness["samples"] == 8 and 0 <= g.robustness["stable"] <= g.robustness["in_equilibrium"] <= 8
        else:
            assert g.robustness is None


def test_urdf_hand_plan_equals_cli_plan(tmp_path):
    hand_file = SOURCE_DIR / "hands" / "franka_hand" / "hand.json"
    mesh = SHARED_MESHES / "ycb_009_gelatin_box.obj"
    out = tmp_path / "cli.json"
    run_tool("grasp-plan", mesh, "--hand", hand_file, "--friction", "0.3", "--top", "3", "-o", out)
    plan = gp.plan(gp.load_mesh(str(mesh)), gp.Hand.from_file(str(hand_file), friction=0.3), top=3)
    assert plan.hand["friction"] == 0.3
    assert without_timings(plan.data) == without_timings(json.loads(out.read_text()))
    assert plan.grasps, plan.message
    g = plan.grasps[0]
    # The palm pose is a rigid transform; the joints are the URDF's moving ones.
    R = g.hand_pose[:3, :3]
    np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-9)
    assert abs(np.linalg.det(R) - 1) < 1e-9 and np.all(g.hand_pose[3] == [0, 0, 0, 1])
    assert set(g.joint_positions) == {"panda_finger_joint1", "panda_finger_joint2"}
    assert g.pregrasp_hand_pose.shape == (4, 4) and len(g.finger_links) == 2
    # World pose of the palm for an object pose: X_WO @ X_OP.
    X_WO = np.eye(4)
    X_WO[:3, 3] = [0.5, 0.0, 0.1]
    np.testing.assert_allclose(g.world_pose(X_WO)[:3, 3], g.hand_pose[:3, 3] + [0.5, 0.0, 0.1])


def test_json_round_trips_byte_for_byte(tmp_path, mustard):
    out = tmp_path / "cli.json"
    run_tool("grasp-plan", MUSTARD, "--top", "3", "--friction", "0.4", "-o", out)
    text = out.read_text()
    plan = gp.load_plan(out)
    assert plan.to_json() == text
    assert gp.plan_from_json(plan.to_json()).to_json() == text
    assert [g.rank for g in plan.grasps] == [1, 2, 3]
    # A saved Python plan is a file grasp-plan's readers take.
    plan.save(tmp_path / "again.json")
    assert (tmp_path / "again.json").read_text() == text


def test_prepared_object_plans_as_the_mesh_does(mustard):
    hand3, hand4 = gp.Hand(fingers=3), gp.Hand(fingers=4, friction=0.3)
    obj = gp.Object(mustard, tip_radius=hand3.tip_radius)
    np.testing.assert_allclose(obj.reference_point, gp.plan(obj, hand3, top=1).reference_point)
    for hand in (hand3, hand4):
        from_mesh = without_timings(gp.plan(mustard, hand, top=3).data)
        from_object = without_timings(gp.plan(obj, hand, top=3).data)
        assert from_object == from_mesh
    # Another table on the same object: the plan's hand says so, and no fingertip centre is
    # below the table by more than its radius.
    tabled = gp.plan(obj, hand3, top=3, table=gp.Table(0.02))
    assert tabled.hand["table"]["offset"] == 0.02
    for g in tabled.grasps:
        assert np.all(g.fingertip_centers[:, 2] >= 0.02 + hand3.tip_radius - 1e-9)


def test_analyze_grasp_equals_grasp_stability(tmp_path, mustard):
    plan = gp.plan(mustard, gp.Hand(fingers=3, friction=0.5), top=2)
    for g in plan.grasps + plan.frictional_grasps:
        path = tmp_path / "grasp.json"
        path.write_text(json.dumps(g.grasp_file()))
        cli = run_tool("grasp-stability", path, "--json").stdout
        assert gp.analyze_grasp(g).to_json() == cli
        # The same contacts as arrays give the same analysis.
        arrays = gp.analyze_grasp(positions=g.contact_positions, normals=g.normals,
                                  principal_directions=g.principal_directions, curvatures=g.curvatures,
                                  forces=g.forces, stiffness=g.stiffness,
                                  stiffness_matrices=None if g.stiffness is not None else g.stiffness_matrices,
                                  fingertip_curvature=g.fingertip_curvatures, reference_point=g.reference_point,
                                  characteristic_length=g.characteristic_length,
                                  max_normal_force=g.data["max_normal_force"])
        assert arrays.to_json() == cli
        # and agree with what the plan reported
        np.testing.assert_array_equal(arrays.frictionless.hessian if g.list == "grasps" else arrays.frictional.hessian,
                                      g.frictionless.hessian if g.list == "grasps" else g.frictional.hessian)


def test_grasps_of_a_plan_with_a_mass_carry_it(mustard):
    """plan(mass=...): every frictional grasp holds the weight, and fed back (Grasp.grasp_file()
    carries external_load and friction) it is in equilibrium with it."""
    plan = gp.plan(mustard, gp.Hand(friction=0.5), top=2, candidates=2000, mass=0.3)
    assert plan.load["mass"] == 0.3
    assert plan.frictional_grasps
    for g in plan.frictional_grasps:
        assert g.holds["holds_the_weight"]
        analysis = gp.analyze_grasp(g)
        assert analysis.data["equilibrium_residual"]["in_equilibrium"]
        assert analysis.data["load_capacity"]["frictional"]["max_load_factor"] >= 1
