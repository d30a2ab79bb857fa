"""The examples run as a user runs them, from the project root, and say what they should."""
import json
import os
import subprocess
import sys

import numpy as np
import pytest

import grasp_planner as gp
from conftest import SOURCE_DIR, without_timings

EXAMPLES = SOURCE_DIR / "python" / "examples"


def run_example(name, *args, cwd=SOURCE_DIR):
    done = subprocess.run([sys.executable, str(EXAMPLES / name), *map(str, args)], cwd=cwd, capture_output=True,
                          text=True, env=dict(os.environ))
    assert done.returncode == 0, done.stderr
    return done.stdout


def test_quickstart(tmp_path):
    # It writes plan.json in the working directory: run it in a temporary one.
    (tmp_path / "meshes").symlink_to(SOURCE_DIR / "meshes")
    out = run_example("quickstart.py", cwd=tmp_path)
    assert out.startswith("success")
    plan = gp.load_plan(tmp_path / "plan.json")
    assert plan.is_success and plan.best.verdict.startswith("stable")


def test_open3d_mesh_plans_as_the_file_does_in_float():
    o3d = pytest.importorskip("open3d")  # python3-open3d, installed by scripts/install-deps.sh
    path = str(SOURCE_DIR / "meshes" / "ycb_006_mustard_bottle.obj")
    mesh_o3d = o3d.io.read_triangle_mesh(path)
    # Open3D reads an OBJ's coordinates as floats; the planner's reader as doubles (correctly
    # rounded). On this file Open3D's are exactly the planner's rounded to float, with the
    # same triangles, so its mesh plans as the file's rounded to float does.
    mesh = gp.load_mesh(path)
    as_float = np.asarray(mesh.vertices).astype(np.float32).astype(np.float64)
    np.testing.assert_array_equal(np.asarray(mesh_o3d.vertices), as_float)
    np.testing.assert_array_equal(np.asarray(mesh_o3d.triangles), np.asarray(mesh.faces))
    from_open3d = gp.plan(gp.Mesh(np.asarray(mesh_o3d.vertices), np.asarray(mesh_o3d.triangles), name=path),
                          gp.Hand(), top=3)
    from_file = gp.plan(gp.Mesh(as_float, np.asarray(mesh.faces), name=path), gp.Hand(), top=3)
    assert from_open3d.grasps and without_timings(from_open3d.data) == without_timings(from_file.data)
    out = run_example("plan_open3d.py")
    assert "<Plan success" in out and "λ_min" in out


def test_grasp_in_world():
    out = run_example("grasp_in_world.py")
    assert "palm pose in the world (4x4, m)" in out
    mesh = gp.load_mesh(str(SOURCE_DIR / "meshes" / "ycb_006_mustard_bottle.obj"))
    plan = gp.plan(mesh, gp.Hand.from_file(str(SOURCE_DIR / "hands" / "franka_hand" / "hand.json")), top=5,
                   table=gp.Table(mesh.vertices[:, 2].min()))
    best = plan.best
    # The printed world pose is X_WO @ X_OP of the best grasp.
    angle = np.radians(30)
    X_WO = np.eye(4)
    X_WO[:3, :3] = [[np.cos(angle), -np.sin(angle), 0], [np.sin(angle), np.cos(angle), 0], [0, 0, 1]]
    X_WO[:3, 3] = [0.6, -0.1, 0.75]
    printed = json.loads(out.split("palm pose in the world (4x4, m): ")[1].splitlines()[0])
    np.testing.assert_allclose(printed, np.round(X_WO @ best.hand_pose, 6), atol=1e-12)
    # A pre-grasp palm pose is the grasp's backed off along the approach: same rotation.
    np.testing.assert_allclose(best.pregrasp_hand_pose[:3, :3], best.hand_pose[:3, :3], atol=1e-12)
