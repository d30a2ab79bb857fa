// grasp-plan MESH [options]: ranked, collision-free equilibrium grasps of a mesh.
// Exit codes: 0 grasps found; 3 none found (the output says why); 2 bad input (one line on
// stderr, nothing on stdout, no output file); 1 internal error.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <iostream>

#include "apps/command_line.h"
#include "apps/file_io.h"
#include "apps/plan_json.h"
#include "geometry/mesh_loader.h"
#include "geometry/scene_export.h"

namespace {

constexpr int kExitNoGrasp = 3;

/// The assimp exporter id for a scene file's extension.
std::string SceneFormatFor(const std::string& path) {
  const std::string ext = path.substr(path.find_last_of('.') + 1);
  if (ext == "glb") return "glb2";
  if (ext == "ply" || ext == "stl" || ext == "obj") return ext == "stl" ? "stlb" : ext;
  throw std::invalid_argument(path + ": --export-scene writes .glb (binary glTF 2), .ply, .stl or .obj");
}

}  // namespace

int main(int argc, char** argv) {
  using grasp::planner::HandModel;
  CLI::App app{"Ranked, collision-free grasps of an object mesh for a multifingered hand: contact sets "
               "in frictionless equilibrium, ranked by the smallest eigenvalue of the frictionless grasp "
               "stiffness H^s (Yamada et al.'s 3D spring model) about the volume centroid. See "
               "docs/grasp-plan.md."};
  const HandModel defaults;
  const grasp::planner::GraspPlanRequest request_defaults;
  std::string mesh_path, hand_path, output_path, format = "json", units;
  double scale = 0;
  std::optional<int> fingers;
  std::optional<double> tip_radius, force, friction, table_z, link_radius, link_length, span;
  std::vector<double> stiffness;
  int candidates = request_defaults.max_candidates, top = request_defaults.top_k, threads = 0;
  std::uint64_t seed = request_defaults.seed;
  double time_limit = 0;
  bool quiet = false;
  std::string scene_path;
  app.add_option("MESH", mesh_path, "object mesh, any format assimp reads (OBJ, STL, PLY, glTF, ...)")->required();
  app.add_option("--hand", hand_path, "hand file (JSON, docs/grasp-plan.md); flags below override it");
  app.add_option("--fingers", fingers, "number of fingers, 2 to 5 (default 3)");
  app.add_option("--tip-radius", tip_radius, "fingertip sphere radius, m (default 0.01)");
  app.add_option("--stiffness", stiffness, "contact springs k_n [k_1 k_2], N/m (default 1000 1000 1000)")
      ->expected(1, 3);
  app.add_option("--force", force, "grip force: the mean normal force, N (default 5)");
  app.add_option("--link-radius", link_radius, "finger link capsule radius, m (default 0.007)");
  app.add_option("--link-length", link_length, "finger link length behind the tip, m (default 0.1)");
  app.add_option("--span", span, "largest distance between fingertip centres, m (default 0.25)");
  app.add_option("--friction", friction, "friction coefficient mu >= 0, reported with the hand (default none)");
  app.add_option("--table", table_z, "a table at z = Z (m, +z up) that fingers must stay above");
  app.add_option("--candidates", candidates, "equilibrium candidates to rank (default 20000)");
  app.add_option("--top", top, "grasps to report (default 10)");
  app.add_option("--seed", seed, "random seed (default 1); the same seed gives the same output");
  app.add_option("--threads", threads, "OpenMP threads (default: all); the output does not depend on it");
  app.add_option("--time-limit", time_limit, "wall-clock limit, s (default none)");
  auto* units_option = app.add_option("--units", units, "length unit of the mesh file: m, cm, mm or in (default m)");
  app.add_option("--scale", scale, "metres per mesh file unit, instead of --units")->excludes(units_option);
  app.add_option("--output,-o", output_path, "write the whole plan to this file (written atomically)");
  app.add_option("--format", format, "format of --output (or of stdout without it): json or csv")
      ->check(CLI::IsMember({"json", "csv"}));
  app.add_option("--export-scene", scene_path,
                 "write the mesh with every reported grasp's fingertips and links (nodes grasp1, grasp2, ...) "
                 "as .glb (any glTF viewer), .ply, .stl or .obj");
  app.add_flag("--quiet,-q", quiet, "no progress on stderr");
  app.footer("Exit codes: 0 grasps found; 3 none found (stderr and the output say why); 2 bad input (one line "
             "on stderr, nothing on stdout, no file written); 1 internal error.");
  if (const std::optional<int> code = grasp::io::ParseCommandLine(app, argc, argv, "grasp-plan")) return *code;

  const bool show_progress = !quiet && isatty(STDERR_FILENO);
  return grasp::io::RunTool("grasp-plan", [&]() -> int {
    HandModel hand = defaults;
    if (!hand_path.empty()) hand = grasp::io::ParseHandJson(grasp::io::ReadTextFile(hand_path), hand_path);
    if (fingers) hand.fingers = *fingers;
    if (tip_radius) {
      hand.tip_radius = *tip_radius;
      // Keep the default link and spacing proportionate to a changed tip.
      if (hand_path.empty() && !link_radius) hand.link_radius = 0.7 * *tip_radius;
      if (hand_path.empty()) hand.min_spacing = std::max(hand.min_spacing, 2.5 * *tip_radius);
    }
    if (!stiffness.empty()) {
      hand.stiffness.setConstant(stiffness[0]);
      for (std::size_t i = 1; i < stiffness.size(); ++i) hand.stiffness[i] = stiffness[i];
    }
    if (force) hand.grip_force = *force;
    if (link_radius) hand.link_radius = *link_radius;
    if (link_length) hand.link_length = *link_length;
    if (span) hand.max_span = *span;
    if (friction) hand.friction = *friction;
    if (table_z) hand.table = grasp::planner::TablePlane{Eigen::Vector3d::UnitZ(), *table_z};
    grasp::planner::ValidateHand(hand);

    grasp::planner::GraspPlanRequest request;
    request.max_candidates = candidates;
    request.top_k = top;
    request.seed = seed;
    request.threads = threads;
    request.time_limit = time_limit;
    grasp::planner::ValidateRequest(request);
    if (show_progress) {
      request.on_stage = [](const std::string& stage) { std::cerr << "\rgrasp-plan: " << stage << "...      " << std::flush; };
    }

    const std::string scene_format = scene_path.empty() ? "" : SceneFormatFor(scene_path);
    grasp::geometry::MeshLoadOptions load;
    if (!units.empty()) load.scale_to_m = grasp::geometry::MetresPer(grasp::geometry::ParseLengthUnit(units));
    if (scale != 0) load.scale_to_m = scale;
    if (show_progress) std::cerr << "grasp-plan: loading " << mesh_path << std::flush;
    const grasp::geometry::LoadedMesh loaded = grasp::geometry::LoadMesh(mesh_path, load);
    const grasp::planner::GraspPlanResult result = grasp::planner::PlanGrasps(loaded.mesh, hand, request);
    if (show_progress) std::cerr << "\r" << std::string(40, ' ') << "\r";
    for (const std::string& w : loaded.report.warnings) std::cerr << "grasp-plan: warning: " << mesh_path << ": " << w << "\n";
    for (const std::string& w : result.mesh_report.warnings)
      std::cerr << "grasp-plan: warning: " << mesh_path << ": " << w << "\n";

    const grasp::io::PlannedMeshInfo info{mesh_path, load.scale_to_m, static_cast<long>(loaded.mesh.num_faces())};
    const std::string document = format == "csv" ? grasp::io::PlanToCsv(result)
                                                 : grasp::io::PlanToJson(result, info, hand, request).dump(2) + "\n";
    if (!scene_path.empty()) {
      std::vector<grasp::geometry::SceneFinger> fingers;
      for (std::size_t g = 0; g < result.grasps.size(); ++g)
        for (std::size_t i = 0; i < result.grasps[g].contacts.size(); ++i)
          fingers.push_back({result.grasps[g].fingertip_centers[i], result.grasps[g].approach[i], hand.tip_radius,
                             hand.link_radius, hand.link_length, static_cast<int>(g + 1)});
      grasp::io::WriteFileAtomically(scene_path, grasp::geometry::ExportGraspScene(loaded.mesh, fingers, scene_format));
    }
    if (!output_path.empty()) {
      grasp::io::WriteFileAtomically(output_path, document);
      std::cout << grasp::io::FormatPlanTable(result, top);
    } else if (app.count("--format") > 0) {
      std::cout << document;
    } else {
      std::cout << grasp::io::FormatPlanTable(result, top);
    }
    if (!result.is_success()) {
      std::cerr << "grasp-plan: " << mesh_path << ": " << result.message << "\n";
      return kExitNoGrasp;
    }
    return 0;
  });
}
