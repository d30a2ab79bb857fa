#include "apps/plan_scene.h"

#include "geometry/scene_export.h"

namespace grasp::io {

std::string PlanSceneFile(const planner::GraspPlanResult& result, const planner::HandModel& hand,
                          const geometry::TriangleMesh& object, const std::string& format_id,
                          double metres_per_unit) {
  using geometry::SceneBody;
  using geometry::SceneMaterial;
  std::vector<geometry::SceneFinger> fingers;
  std::vector<SceneBody> bodies;
  const double r = hand.tip_radius;
  for (const auto& [list, prefix] : {std::pair{&result.grasps, "grasp"}, std::pair{&result.frictional_grasps, "frictional"}})
    for (std::size_t g = 0; g < list->size(); ++g) {
      const planner::PlannedGrasp& grasp = (*list)[g];
      const std::string group = prefix + std::to_string(g + 1);
      if (grasp.hand_posture && hand.articulated) {  // the posed hand, link by link
        for (planner::PosedLinkMesh& m : planner::PosedHandMeshes(*hand.articulated, *grasp.hand_posture))
          bodies.push_back({std::move(m.mesh), m.link, group, SceneMaterial::kHand});
      } else {
        for (std::size_t i = 0; i < grasp.contacts.size(); ++i)
          // The link runs from the tip centre out of the object: against the approach.
          fingers.push_back({grasp.fingertip_centers[i], -grasp.approach[i], r, hand.finger_link_radius(),
                             hand.link_length, group});
      }
      for (std::size_t i = 0; i < grasp.contacts.size(); ++i) {
        const stability::Contact& c = grasp.contacts[i];
        const std::string n = std::to_string(i);
        bodies.push_back({geometry::MakeArrowMesh(c.p_OC, c.p_OC + 3 * r * c.nhat_C, 0.06 * r), "normal" + n, group,
                          SceneMaterial::kNormal});
        // The force on the object, ending at the contact.
        const Eigen::Vector3d f = c.f_C * (3 * r / hand.grip_force);
        bodies.push_back({geometry::MakeArrowMesh(c.p_OC - f, c.p_OC, 0.06 * r), "force" + n, group, SceneMaterial::kForce});
      }
    }
  if (hand.table) {
    const Eigen::Vector3d lo = object.V.colwise().minCoeff(), hi = object.V.colwise().maxCoeff();
    bodies.push_back({geometry::MakeTableMesh(hand.table->nhat, hand.table->offset, 0.5 * (lo + hi), (hi - lo).norm()),
                      "plane", "table", SceneMaterial::kTable});
  }
  return geometry::ExportGraspScene(object, fingers, format_id, bodies, metres_per_unit);
}

}  // namespace grasp::io
