// grasp-sim PLAN.json [options]: trials of a plan's grasps in a physics engine (Bullet;
// stability/grasp_trial.h). Adds `simulation` to each simulated grasp of the plan and writes
// the plan again; prints one line per grasp.
// Exit codes: 0 simulated, 2 bad input (message on stderr, no output file), 1 internal error.
#include <omp.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "apps/command_line.h"
#include "apps/file_io.h"
#include "apps/grasp_json.h"
#include "apps/isolated_import.h"
#include "apps/plan_json.h"
#include "apps/trial_setup.h"
#include "geometry/mesh_validation.h"
#include "stability/grasp_trial.h"

namespace {

using nlohmann::json;

constexpr double kPi = 3.14159265358979323846;

json OutcomeToJson(const grasp::stability::GraspTrialResult& r, const grasp::stability::TrialOptions& o,
                   double mass) {
  json j;
  j["engine"] = "bullet-3.24-double";
  j["friction"] = o.mu ? json(*o.mu) : json(nullptr);
  j["mass"] = mass;
  j["trials"] = r.trials.size();
  j["successes"] = r.successes;
  json per = json::object();
  for (const auto& t : r.trials) {
    per[t.perturbation] = {{"success", t.success},
                           {"max_translation", t.max_translation},
                           {"max_rotation_deg", t.max_rotation * 180.0 / kPi}};
  }
  j["per_perturbation"] = per;
  j["settle_displacement"] = {{"translation", r.settle_translation}, {"rotation_deg", r.settle_rotation * 180.0 / kPi}};
  j["placement_sigma"] = o.placement_sigma;
  j["tip_mass"] = r.tip_mass;
  j["timestep"] = r.timestep;
  j["seconds"] = r.seconds;
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Trials of a plan's grasps in a physics engine (Bullet 3.24): the object free, each fingertip a "
               "sphere on the hand's springs preloaded to the planned forces; gravity in six directions and "
               "seeded random kicks; success when the object stays within the pose bounds."};
  std::string plan_path, output_path, mesh_override;
  std::optional<double> mass, density;
  double default_density = 500.0;
  int top = 0, threads = 0;
  bool with_friction = false;
  std::string lists = "both";
  grasp::stability::TrialOptions trial;
  double max_rotation_deg = 5.0;
  app.add_option("PLAN", plan_path, "a plan written by grasp-plan (JSON)")->required();
  app.add_option("-o,--output", output_path, "write the plan with each simulated grasp's `simulation` here");
  app.add_option("--mesh", mesh_override, "the object's mesh (default: the plan's mesh.file, at its units_scale)");
  app.add_option("--mass", mass, "object mass (kg); default the plan's request mass, else its density, else "
                                 "--default-density, times the mesh volume")
      ->check(grasp::io::Positive("kg"));
  app.add_option("--default-density", default_density, "kg/m^3 when the plan has neither mass nor density")
      ->check(grasp::io::Positive("kg/m^3"))
      ->capture_default_str();
  app.add_option("--top", top, "simulate the first N grasps of each list (0: all)")
      ->check(grasp::io::NonNegative(""));
  app.add_flag("--with-friction", with_friction,
               "simulate the frictionless list with the hand's friction too (default: without friction, its model)");
  app.add_option("--random-trials", trial.random_trials, "seeded kick + pose-offset trials per grasp")
      ->check(grasp::io::NonNegative(""))
      ->capture_default_str();
  app.add_option("--seed", trial.seed, "seed of the random trials")->capture_default_str();
  app.add_option("--hold-time", trial.hold_time, "s the pose is watched after each perturbation")
      ->check(grasp::io::Positive("s"))
      ->capture_default_str();
  app.add_option("--max-translation", trial.max_translation, "success bound (m) on the centre's displacement")
      ->check(grasp::io::Positive("m"))
      ->capture_default_str();
  app.add_option("--max-rotation-deg", max_rotation_deg, "success bound (deg) on the rotation")
      ->check(grasp::io::Positive("deg"))
      ->capture_default_str();
  app.add_option("--tip-mass", trial.tip_mass, "kg, each fingertip body (default min(0.02, 0.1 x the object's mass))")
      ->check(grasp::io::Positive("kg"));
  app.add_option("--timestep", trial.timestep,
                 "s, the engine's step (default min(0.001, 0.25 / the stiffest servo's frequency))")
      ->check(grasp::io::Positive("s"));
  app.add_option("--placement-sigma", trial.placement_sigma,
                 "m: place each fingertip off its planned contact by a seeded Gaussian tangent offset of this "
                 "sigma per axis, drawn per trial (placement error; 0: exact)")
      ->check(grasp::io::NonNegative("m"))
      ->capture_default_str();
  app.add_option("--lists", lists, "which lists to simulate: grasps, frictional_grasps or both")
      ->check(CLI::IsMember({"grasps", "frictional_grasps", "both"}))
      ->capture_default_str();
  app.add_option("--threads", threads, "grasps simulated at once (OpenMP; 0: the default)")
      ->check(grasp::io::NonNegative(""));
  if (const std::optional<int> code = grasp::io::ParseCommandLine(app, argc, argv, "grasp-sim")) return *code;

  return grasp::io::RunTool("grasp-sim", [&]() -> int {
    json plan = grasp::io::ParsePlanJson(grasp::io::ReadTextFile(plan_path), plan_path);
    const grasp::planner::HandModel hand = grasp::io::ParseHandJson(plan.at("hand").dump(), plan_path + ": hand");
    trial.tip_radius = hand.tip_radius;
    trial.max_rotation = max_rotation_deg * kPi / 180.0;

    grasp::geometry::MeshLoadOptions load;
    std::string mesh_path = mesh_override;
    if (mesh_path.empty()) {
      const json& mesh = plan.at("mesh");  // validated: file a string, units_scale > 0, where present
      if (!mesh.contains("file")) throw std::invalid_argument(plan_path + ": mesh.file: missing (give --mesh)");
      mesh_path = mesh["file"].get<std::string>();
      if (mesh.contains("units_scale")) load.scale_to_m = mesh["units_scale"].get<double>();
    }
    const json& request = plan.at("request");
    if (!mass && request.contains("mass") && request["mass"].is_number()) mass = request["mass"].get<double>();
    if (request.contains("density") && request["density"].is_number()) density = request["density"].get<double>();
    const grasp::io::TrialSetup setup = grasp::io::MakeTrialObject(grasp::io::LoadMeshIsolated(mesh_path, load).mesh,
                                                                   mass, density, default_density);
    if (!setup.report.watertight)
      std::cerr << "grasp-sim: warning: " << mesh_path << ": not watertight: its volume and inertia are estimates\n";
    const grasp::stability::TrialObject& object = setup.object;
    const double m = object.mass;

    // Every grasp to simulate, both lists, in order: read first, so bad input fails before any trial.
    struct Where {
      const char* list;
      std::size_t index;
    };
    std::vector<Where> where;
    std::vector<grasp::io::TrialJob> jobs;
    for (const char* list : {"grasps", "frictional_grasps"}) {
      if (lists != "both" && lists != list) continue;
      const json& grasps = plan.at(list);
      const std::size_t n = top > 0 ? std::min<std::size_t>(grasps.size(), static_cast<std::size_t>(top)) : grasps.size();
      for (std::size_t i = 0; i < n; ++i) {
        const std::string field = std::string(list) + "[" + std::to_string(i) + "].contacts";
        grasp::io::TrialJob job{grasp::io::ReadContactsJson(grasps[i].at("contacts"), plan_path, field), trial};
        const bool frictional = std::string(list) == "frictional_grasps";
        if ((frictional || with_friction) && hand.friction) job.options.mu = *hand.friction;
        jobs.push_back(std::move(job));
        where.push_back({list, i});
      }
    }
    if (threads > 0) omp_set_num_threads(threads);
    std::vector<std::string> failures;
    const std::vector<grasp::stability::GraspTrialResult> results = grasp::io::RunTrialJobs(object, jobs, &failures);
    for (std::size_t k = 0; k < jobs.size(); ++k) {
      if (!failures[k].empty())
        throw std::invalid_argument(plan_path + ": " + where[k].list + "[" + std::to_string(where[k].index) +
                                    "]: " + failures[k]);
    }

    std::printf("object %s: %.4g kg, volume %.4g m^3; %zu grasps, %d trials each\n", mesh_path.c_str(), m,
                setup.volume, jobs.size(), jobs.empty() ? 0 : static_cast<int>(results[0].trials.size()));
    std::printf("%-18s %4s %10s %10s %9s\n", "list", "rank", "ranking", "successes", "seconds");
    for (std::size_t k = 0; k < jobs.size(); ++k) {
      json& g = plan[where[k].list][where[k].index];
      g["simulation"] = OutcomeToJson(results[k], jobs[k].options, m);
      std::printf("%-18s %4zu %10.3f %6d/%-3zu %9.2f\n", where[k].list, where[k].index + 1,
                  g.value("ranking_value", std::nan("")), results[k].successes, results[k].trials.size(),
                  results[k].seconds);
    }
    if (!output_path.empty()) grasp::io::WriteFileAtomically(output_path, plan.dump(2) + "\n");
    return 0;
  });
}
