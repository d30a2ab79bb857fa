"""The example of docs/python.md: plan grasps of a YCB mesh and look at the best one."""
import grasp_planner as gp

mesh = gp.load_mesh("meshes/ycb_006_mustard_bottle.obj")  # any format assimp reads; units="mm" etc.
hand = gp.Hand(fingers=3, tip_radius=0.01, friction=0.5)    # or gp.Hand.from_file("hands/allegro_right/hand.json")
plan = gp.plan(mesh, hand, top=5, threads=2)
print(plan.status, plan.message)

best = plan.best                       # the first recommended grasp (stable), or None
print(best)                            # list, rank, family, verdict, λ_min
print(best.contact_positions)          # (3, 3) m, object frame
print(best.forces)                     # (3, 3) N, balanced (Σ f = 0, Σ p × f = 0)
print(best.frictionless.eigenvalues)   # (6,) of H^s (N/m, N, N·m)
print(best.force_range)                # the stable grip-force range and its optimum
plan.save("plan.json")                 # the same file as grasp-plan -o plan.json
