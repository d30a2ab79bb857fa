"""The best grasp of a URDF hand as poses a motion planner takes: the palm's pose and its
pre-grasp in the world frame, from the object's pose in the world (e.g. from perception).

    python3 python/examples/grasp_in_world.py [MESH] [HAND_FILE]
"""
import json
import sys

import numpy as np

import grasp_planner as gp

mesh_path = sys.argv[1] if len(sys.argv) > 1 else "meshes/ycb_006_mustard_bottle.obj"
hand_path = sys.argv[2] if len(sys.argv) > 2 else "hands/franka_hand/hand.json"

# The object's pose in the world, X_WO (4×4): here on a table 0.75 m up, turned 30° about z.
angle = np.radians(30)
X_WO = np.eye(4)
X_WO[:3, :3] = [[np.cos(angle), -np.sin(angle), 0], [np.sin(angle), np.cos(angle), 0], [0, 0, 1]]
X_WO[:3, 3] = [0.6, -0.1, 0.75]

mesh = gp.load_mesh(mesh_path)
bottom = mesh.vertices[:, 2].min()  # the object stands on the table: its lowest point
plan = gp.plan(mesh, gp.Hand.from_file(hand_path), top=5, table=gp.Table(bottom))
best = plan.best
if best is None:
    sys.exit("%s: %s" % (mesh_path, plan.message))
X_WP = best.world_pose(X_WO)                  # the palm link in the world
X_WP_pre = X_WO @ best.pregrasp_hand_pose     # where the approach starts
print("grasp %s #%d (%s)" % (best.list, best.rank, best.ranked_verdict))
print("palm pose in the world (4x4, m):", json.dumps(np.round(X_WP, 6).tolist()))
print("pre-grasp palm pose in the world (4x4, m):", json.dumps(np.round(X_WP_pre, 6).tolist()))
print("joint positions:", best.joint_positions)
print("pre-grasp joint positions:", best.pregrasp_joint_positions)
# The contacts in the world frame, for a check or a picture.
contacts_W = (X_WO[:3, :3] @ best.contact_positions.T).T + X_WO[:3, 3]
print("contacts in the world (m):", np.round(contacts_W, 4).tolist())
