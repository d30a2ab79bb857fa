// grasp-plan MESH [options]: ranked, collision-free equilibrium grasps of a mesh.
// Exit codes: 0 a stable grasp found; 3 none found, none stable, or the time limit (the
// output says why); 2 bad input (one line on stderr, nothing on stdout, no output file);
// 1 internal error.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <mutex>
#include <sstream>
#include <thread>

#include "apps/command_line.h"
#include "apps/file_io.h"
#include "apps/isolated_import.h"
#include "apps/plan_json.h"
#include "apps/process_heap.h"
#include "apps/plan_options.h"
#include "apps/plan_scene.h"
#include "apps/report_html.h"
#include "geometry/mesh_loader.h"

namespace {

constexpr int kExitNoGrasp = 3;

/// A load and plan, done here or on a worker thread.
struct Run {
  grasp::geometry::LoadedMesh loaded;
  grasp::planner::GraspPlanResult result;
  std::exception_ptr error;
  bool done{false};
  bool abandoned{false};  ///< the time limit passed first: `result` is a stand-in.
  std::string stage{"loading the mesh"};
  std::mutex mutex;
  std::condition_variable finished;
};

/// Loads and plans into `run` (which outlives the call: the worker of RunWithTimeLimit()
/// holds it), recording the stage for a time-limit message. `start` is the run's start.
void LoadAndPlan(Run* run, const std::string& path, const grasp::geometry::MeshLoadOptions& load,
                 const grasp::planner::HandModel& hand, grasp::planner::GraspPlanRequest request, bool show_progress,
                 std::chrono::steady_clock::time_point start) {
  request.on_stage = [run, show_progress](grasp::planner::PlanStage stage) {
    const std::string name = grasp::planner::ToString(stage);
    {
      const std::lock_guard<std::mutex> lock(run->mutex);
      run->stage = stage == grasp::planner::PlanStage::kPrepare ? "preparing the mesh" : "in stage " + name;
    }
    if (show_progress) std::cerr << "\rgrasp-plan: " << name << "...      " << std::flush;
  };
  if (request.time_limit > 0)  // the limit covers loading too
    request.deadline = start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                   std::chrono::duration<double>(request.time_limit));
  run->loaded = grasp::io::LoadMeshIsolated(path, load);  // a file that crashes assimp is bad input
  run->result = grasp::planner::PlanGrasps(run->loaded.mesh, hand, request);
}

/// With --time-limit T the whole run (load and plan) gets T seconds: the planner ranks what
/// it has found by then, and checks the limit between and inside its stages, but loading
/// and the FCL BVH build cannot be interrupted. So the work runs on a thread, and if it
/// has not finished by T + a grace of 0.5 s + 10 %, the result is "no grasp: time limit
/// reached while <stage>" and the process ends without waiting for it.
std::shared_ptr<Run> RunWithTimeLimit(const std::string& path, const grasp::geometry::MeshLoadOptions& load,
                                      const grasp::planner::HandModel& hand,
                                      const grasp::planner::GraspPlanRequest& request, double seconds,
                                      bool show_progress) {
  const auto start = std::chrono::steady_clock::now();
  auto run = std::make_shared<Run>();
  std::thread([run, path, load, hand, request, show_progress, start]() {
    try {
      LoadAndPlan(run.get(), path, load, hand, request, show_progress, start);
    } catch (...) {
      run->error = std::current_exception();
    }
    const std::lock_guard<std::mutex> lock(run->mutex);
    run->done = true;
    run->finished.notify_all();
  }).detach();
  const auto hard_stop = start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                     std::chrono::duration<double>(seconds * 1.1 + 0.5));
  std::unique_lock<std::mutex> lock(run->mutex);
  if (run->finished.wait_until(lock, hard_stop, [&] { return run->done; })) {
    if (run->error) std::rethrow_exception(run->error);
    return run;
  }
  // The worker keeps `run` alive; the caller gets a stand-in and ends the process.
  auto stand_in = std::make_shared<Run>();
  stand_in->abandoned = true;
  stand_in->result.status = grasp::planner::GraspPlanStatus::kTimeLimit;
  stand_in->result.stats.time_limit_reached = true;
  std::ostringstream message;
  message << "time limit (" << seconds << " s) reached while " << run->stage
          << " (loading and the collision-model build cannot be interrupted)";
  stand_in->result.message = message.str();
  return stand_in;
}

/// The assimp exporter id for a scene file's extension.
std::string SceneFormatFor(const std::string& path) {
  const std::string ext = path.substr(path.find_last_of('.') + 1);
  if (ext == "glb") return "glb2";
  if (ext == "ply" || ext == "stl" || ext == "obj") return ext == "stl" ? "stlb" : ext;
  throw std::invalid_argument(path + ": --export-scene writes .glb (binary glTF 2), .ply, .stl or .obj");
}

}  // namespace

int main(int argc, char** argv) {
  grasp::io::ConfigureProcessHeap();  // first: before any allocation worth the name, any thread
  using grasp::planner::HandModel;
  CLI::App app{"Ranked, collision-free grasps of an object mesh for a multifingered hand: contact sets "
               "in frictionless equilibrium, ranked by the smallest eigenvalue of the frictionless grasp "
               "stiffness H^s (Yamada et al.'s 3D spring model) about the volume centroid. See "
               "docs/grasp-plan.md."};
  grasp::io::PlanOptions plan;
  std::string mesh_path, output_path, format = "json";
  bool quiet = false;
  std::string scene_path;
  app.add_option("MESH", mesh_path, "object mesh, any format assimp reads (OBJ, STL, PLY, glTF, ...)")->required();
  grasp::io::AddPlanOptions(app, plan);
  app.add_option("--output,-o", output_path, "write the whole plan to this file (written atomically)");
  app.add_option("--format", format, "format of --output (or of stdout without it): json or csv")
      ->check(CLI::IsMember({"json", "csv"}));
  app.add_option("--export-scene", scene_path,
                 "write the mesh, the table, and every reported grasp of both lists (nodes grasp1, ..., frictional1, "
                 "...: fingertips and links or the posed hand, contact normals and forces) as .glb (any glTF viewer), "
                 ".ply, .stl or .obj; in the input's units with --units or --scale, else metres (the root node says)");
  std::string report_path;
  app.add_option("--report", report_path,
                 "write the self-contained HTML report of the plan (open it in a browser; docs/report.md)");
  std::string object_pose_path;
  app.add_option("--object-pose", object_pose_path,
                 "the object's pose in the world, a JSON file {\"rotation\": 9 numbers row-major or 3 rows of 3, "
                 "\"translation\": [x, y, z]} (m): each hand grasp also gets its poses in the world frame");
  app.add_flag("--quiet,-q", quiet, "no progress on stderr");
  app.footer("Exit codes: 0 a stable grasp found (status success); 3 none found, none stable, or the time "
             "limit (status no_grasp, no_stable_grasp, time_limit; stderr and the output say why, and any grasps "
             "found are written); 2 bad input (one line on stderr, nothing on stdout, no file written); 1 internal "
             "error.");
  if (const std::optional<int> code = grasp::io::ParseCommandLine(app, argc, argv, "grasp-plan")) return *code;

  const bool show_progress = !quiet && isatty(STDERR_FILENO);
  return grasp::io::RunTool("grasp-plan", [&]() -> int {
    if (!output_path.empty()) grasp::io::CheckOutputPath(output_path);
    if (!scene_path.empty()) grasp::io::CheckOutputPath(scene_path);
    if (!report_path.empty()) grasp::io::CheckOutputPath(report_path);
    const HandModel hand = grasp::io::MakeHand(plan);
    std::optional<Eigen::Isometry3d> X_WO;
    if (!object_pose_path.empty())
      X_WO = grasp::io::ParsePoseJson(grasp::io::ReadTextFile(object_pose_path), object_pose_path);
    grasp::planner::GraspPlanRequest request = grasp::io::MakeRequest(plan);
    const std::string scene_format = scene_path.empty() ? "" : SceneFormatFor(scene_path);
    const grasp::geometry::MeshLoadOptions load = grasp::io::MakeLoadOptions(plan);
    if (show_progress) std::cerr << "grasp-plan: loading " << mesh_path << std::flush;
    std::shared_ptr<Run> run;
    if (plan.time_limit > 0) {
      run = RunWithTimeLimit(mesh_path, load, hand, request, plan.time_limit, show_progress);
    } else {
      run = std::make_shared<Run>();
      LoadAndPlan(run.get(), mesh_path, load, hand, request, show_progress, std::chrono::steady_clock::now());
    }
    const grasp::geometry::LoadedMesh& loaded = run->loaded;
    const grasp::planner::GraspPlanResult& result = run->result;
    if (show_progress) std::cerr << "\r" << std::string(40, ' ') << "\r";
    for (const std::string& w : loaded.report.warnings) std::cerr << "grasp-plan: warning: " << mesh_path << ": " << w << "\n";
    for (const std::string& w : result.mesh_report.warnings)
      std::cerr << "grasp-plan: warning: " << mesh_path << ": " << w << "\n";
    for (const std::string& w : result.warnings) std::cerr << "grasp-plan: warning: " << mesh_path << ": " << w << "\n";

    const grasp::io::PlannedMeshInfo info{mesh_path, load.scale_to_m, static_cast<long>(loaded.mesh.num_faces()),
                                          loaded.report.warnings};
    nlohmann::json plan_json;
    if (format != "csv" || !report_path.empty()) {
      plan_json = grasp::io::PlanToJson(result, info, hand, request);
      if (X_WO) grasp::io::AddWorldPoses(*X_WO, &plan_json);
    }
    const std::string document = format == "csv" ? grasp::io::PlanToCsv(result) : plan_json.dump(2) + "\n";
    if (!scene_path.empty() && !run->abandoned)
      grasp::io::WriteFileAtomically(scene_path, grasp::io::PlanSceneFile(result, hand, loaded.mesh, scene_format,
                                                                          load.scale_to_m));
    if (!report_path.empty() && !run->abandoned)
      grasp::io::WriteFileAtomically(report_path,
                                     grasp::io::PlanReportHtml(plan_json, loaded.mesh, hand.articulated.get()));
    if (!output_path.empty()) {
      grasp::io::WriteFileAtomically(output_path, document);
      std::cout << grasp::io::FormatPlanTable(result, plan.top);
    } else if (app.count("--format") > 0) {
      std::cout << document;
    } else {
      std::cout << grasp::io::FormatPlanTable(result, plan.top);
    }
    if (!result.is_success()) {
      std::cerr << "grasp-plan: " << mesh_path << ": " << result.message << "\n";
      if (run->abandoned) {
        // The worker is still loading or preparing: end the process here, without
        // waiting for it or destroying what it uses.
        std::cout << std::flush;
        std::cerr << std::flush;
        std::_Exit(kExitNoGrasp);
      }
      return kExitNoGrasp;
    }
    return 0;
  });
}
