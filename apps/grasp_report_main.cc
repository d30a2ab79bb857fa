// grasp-report PLAN.json --out plan.html: the self-contained HTML report of a saved plan
// (docs/report.md). It reads the plan's mesh (its `mesh.file` and `units_scale`, or --mesh)
// and, for a URDF hand, the plan's hand file (`hand.hand_file`, or --hand) to draw the posed
// hand. Exit codes: 0 written; 2 bad input (one line on stderr, no file written); 1 internal.
#include <CLI/CLI.hpp>
#include <iostream>

#include "apps/command_line.h"
#include "apps/file_io.h"
#include "apps/isolated_import.h"
#include "apps/plan_json.h"
#include "apps/report_html.h"
#include "geometry/mesh_loader.h"

int main(int argc, char** argv) {
  CLI::App app{"The self-contained HTML report of a plan written by grasp-plan: the object, the grasps of both "
               "lists with their fingertips or posed hand, normals and forces, the weakest modes animated, and the "
               "run's summary. Opens offline in any current browser. See docs/report.md."};
  std::string plan_path, out_path, mesh_path, hand_path;
  app.add_option("PLAN", plan_path, "a plan JSON written by grasp-plan -o")->required();
  app.add_option("--out,-o", out_path, "the HTML file to write (atomically)")->required();
  app.add_option("--mesh", mesh_path, "the mesh the plan was made on (default: the plan's mesh.file, read with its "
                                      "units_scale)");
  app.add_option("--hand", hand_path, "the URDF hand file of the plan (default: the plan's hand.hand_file)");
  if (const std::optional<int> code = grasp::io::ParseCommandLine(app, argc, argv, "grasp-report")) return *code;

  return grasp::io::RunTool("grasp-report", [&]() -> int {
    grasp::io::CheckOutputPath(out_path);
    const nlohmann::json plan = grasp::io::ParsePlanJson(grasp::io::ReadTextFile(plan_path), plan_path);
    grasp::geometry::MeshLoadOptions load;
    const nlohmann::json& mesh_info = plan.at("mesh");  // validated: file a string, units_scale > 0, where present
    if (mesh_path.empty()) {
      if (!mesh_info.contains("file"))
        throw std::invalid_argument(plan_path + ": mesh.file: missing; give the mesh with --mesh");
      mesh_path = mesh_info["file"].get<std::string>();
    }
    if (mesh_info.contains("units_scale")) load.scale_to_m = mesh_info["units_scale"].get<double>();
    const grasp::geometry::LoadedMesh mesh = grasp::io::LoadMeshIsolated(mesh_path, load);
    grasp::planner::HandModel hand;
    const nlohmann::json& hand_info = plan.at("hand");
    if (hand_path.empty() && hand_info.contains("hand_file") && hand_info["hand_file"].is_string())
      hand_path = hand_info["hand_file"].get<std::string>();
    if (!hand_path.empty()) hand = grasp::io::ParseHandJson(grasp::io::ReadTextFile(hand_path), hand_path);
    grasp::io::WriteFileAtomically(out_path, grasp::io::PlanReportHtml(plan, mesh.mesh, hand.articulated.get()));
    return 0;
  });
}
