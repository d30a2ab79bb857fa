// Plans grasps of an in-memory box (8 vertices, 12 faces) through the installed package, as
// a pick pipeline would: headers under the project's prefix, a hand file read and the plan
// written in the CLI's JSON schema with grasp::io.
#include <grasp_planner/apps/plan_json.h>
#include <grasp_planner/planner/grasp_planner.h>

#include <iostream>

int main() {
  Eigen::MatrixX3d V(8, 3);
  Eigen::MatrixX3i F(12, 3);
  for (int i = 0; i < 8; ++i) V.row(i) << (i & 1 ? 0.03 : -0.03), (i & 2 ? 0.04 : -0.04), (i & 4 ? 0.05 : -0.05);
  F << 0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4, 2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5;
  const grasp::planner::HandModel hand = grasp::io::ParseHandJson(R"({"fingers": 4})", "inline hand");
  const grasp::planner::ObjectModel object(V, F);
  const grasp::planner::GraspPlanRequest request;
  const grasp::planner::GraspPlanResult result = grasp::planner::PlanGrasps(object, hand, request);
  if (!result.is_success()) {
    std::cerr << "consumer: " << result.message << "\n";
    return 1;
  }
  const nlohmann::json plan = grasp::io::PlanToJson(result, {"box", 1.0, 12, {}}, hand, request);
  std::cout << result.grasps.size() << " grasps, best ranking value " << result.grasps.front().ranking_value
            << " N/m; JSON status " << plan["status"] << "\n";
  return result.grasps.front().ranking_value > 0 && plan["status"] == "success" ? 0 : 1;
}
