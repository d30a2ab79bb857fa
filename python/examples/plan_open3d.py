"""Plans grasps of an Open3D TriangleMesh (Debian's python3-open3d): the mesh a perception
pipeline has, handed over as numpy arrays without a file.

    python3 python/examples/plan_open3d.py [MESH]   (default: the bundled mustard bottle)
"""
import sys

import numpy as np
import open3d as o3d

import grasp_planner as gp

path = sys.argv[1] if len(sys.argv) > 1 else "meshes/ycb_006_mustard_bottle.obj"
mesh_o3d = o3d.io.read_triangle_mesh(path)  # or any TriangleMesh: a reconstruction, a primitive
if not mesh_o3d.has_triangles():
    sys.exit("%s: Open3D read no triangles" % path)
# np.asarray views Open3D's buffers (float64 vertices, int32 triangles) without a copy; the
# planner reads them once.
mesh = gp.Mesh(np.asarray(mesh_o3d.vertices), np.asarray(mesh_o3d.triangles), name=path)
plan = gp.plan(mesh, gp.Hand(fingers=3, friction=0.5), top=5)
print(plan)
for g in plan.recommended[:3]:
    print("%s #%d: %s, λ_min %.1f N/m" % (g.list, g.rank, g.ranked_verdict, g.ranking_value))
    print("  contacts (m):", np.round(g.contact_positions, 4).tolist())
