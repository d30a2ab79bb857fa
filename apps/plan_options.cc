#include "apps/plan_options.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <string>

#include "apps/file_io.h"
#include "apps/plan_json.h"

namespace grasp::io {

void AddPlanOptions(CLI::App& app, PlanOptions& o) {
  app.add_option("--hand", o.hand_path, "hand file (JSON, docs/grasp-plan.md); flags below override it");
  app.add_option("--fingers", o.fingers, "number of fingers, 2 to 5 (default 3)");
  app.add_option("--tip-radius", o.tip_radius, "fingertip sphere radius, m (default 0.01)");
  app.add_option("--stiffness", o.stiffness,
                 "contact springs, N/m: k_n k_1 k_2, or one value for all three (default 1000 1000 1000)")
      ->expected(1, 3);
  app.add_option("--force", o.force, "grip force: the mean normal force, N (default 5)");
  app.add_option("--max-grip-force", o.max_force,
                 "the largest normal force one fingertip presses with, N: contact sets (and weights) that need more "
                 "are rejected (default 4 x the grip force; a URDF hand: its joints' effort limits)");
  app.add_option("--link-radius", o.link_radius, "finger link capsule radius, m (default 0.7 x the tip radius)");
  app.add_option("--link-length", o.link_length, "finger link length behind the tip, m (default 0.1)");
  app.add_option("--span", o.span, "largest distance between fingertip centres, m (default 0.25)");
  app.add_option("--friction", o.friction, "friction coefficient mu >= 0, reported with the hand (default none)");
  auto* table = app.add_option("--table", o.table_z,
                               "a table the fingers must stay above: the plane n . x = OFFSET (m), n from "
                               "--table-normal (default +z up)");
  app.add_option("--table-normal", o.table_normal, "the table's up direction in the mesh's frame (3 numbers; "
                                                   "normalised), e.g. 0 1 0 for a y-up mesh")
      ->expected(3)
      ->needs(table);
  auto* mass = app.add_option("--mass", o.mass,
                              "the object's mass, kg: the grasp must hold its weight at the volume centroid "
                              "(docs/stability-model.md, External load)");
  app.add_option("--density", o.density, "instead of --mass: density, kg/m^3, times the closed mesh's volume")
      ->excludes(mass);
  app.add_option("--gravity", o.gravity,
                 "gravity in the mesh's frame, m/s^2 (3 numbers; default 0 0 -9.81, or -9.81 x the table normal)")
      ->expected(3);
  app.add_option("--candidates", o.candidates, "equilibrium candidates to rank (default 20000)");
  app.add_option("--top", o.top, "grasps to report per list (default 10); the first k are the same for any --top");
  app.add_option("--min-separation", o.min_separation,
                 "no two reported grasps have all contacts closer than this, m (default: the tip radius; 0 allows "
                 "near-duplicates)");
  app.add_option("--seed", o.seed, "random seed >= 0 (default 1); the same seed gives the same output")
      ->check(CLI::Validator(
          [](std::string& text) { return text.empty() || text[0] == '-' ? std::string("must be an integer >= 0") : ""; },
          "INT >= 0"));
  app.add_option("--robust-samples", o.robustness.samples,
                 "per reported grasp: perturbed copies for the robust metrics (default 0: none; Dex-Net uses 25)");
  app.add_option("--robust-position-sigma", o.robustness.position_sigma,
                 "robust samples: each contact moved along the surface by N(0, s^2) per tangent axis, m (default 0.005)");
  app.add_option("--robust-normal-sigma-deg", o.robustness.normal_sigma_deg,
                 "robust samples: the refitted normal turned further, deg (default 0)");
  app.add_option("--robust-curvature-sigma", o.robustness.curvature_sigma,
                 "robust samples: each curvature times 1 + N(0, s^2) (default 0)");
  app.add_option("--robust-friction-sigma", o.robustness.friction_sigma,
                 "robust samples: mu + N(0, s^2), at least 0 (default 0.1)");
  app.add_option("--threads", o.threads, "OpenMP threads (default: all); the output does not depend on it");
  app.add_option("--time-limit", o.time_limit, "wall-clock limit, s (default none)");
  auto* units = app.add_option("--units", o.units, "length unit of the mesh file: m, cm, mm or in (default m)");
  app.add_option("--scale", o.scale, "metres per mesh file unit, instead of --units")->excludes(units);
}

planner::HandModel MakeHand(const PlanOptions& o) {
  planner::HandModel hand;
  if (!o.hand_path.empty()) hand = ParseHandJson(ReadTextFile(o.hand_path), o.hand_path, hand, /*validate=*/false);
  if (hand.articulated) {
    // The real hand's geometry comes from its URDF and hand file.
    const std::pair<bool, const char*> fixed[] = {{o.fingers.has_value(), "--fingers"},
                                                  {o.tip_radius.has_value(), "--tip-radius"},
                                                  {o.link_radius.has_value(), "--link-radius"},
                                                  {o.link_length.has_value(), "--link-length"},
                                                  {o.span.has_value(), "--span"}};
    for (const auto& [given, flag] : fixed)
      if (given)
        throw std::invalid_argument(o.hand_path + ": " + flag +
                                    " does not apply to a URDF hand (its fingers come from the URDF and the hand file)");
  }
  if (o.fingers) hand.fingers = *o.fingers;
  if (o.tip_radius) hand.tip_radius = *o.tip_radius;
  if (o.stiffness.size() == 1) hand.stiffness.setConstant(o.stiffness[0]);
  if (o.stiffness.size() == 3) hand.stiffness = Eigen::Vector3d(o.stiffness[0], o.stiffness[1], o.stiffness[2]);
  if (o.stiffness.size() == 2) {  // CLI11 takes 1 to 3; two would leave k_2 to a guess
    std::ostringstream given;
    given << o.stiffness[0] << " " << o.stiffness[1];
    throw std::invalid_argument("--stiffness " + given.str() +
                                ": give k_n k_1 k_2 (3 values) or one value for all three, not 2");
  }
  if (o.force) hand.grip_force = *o.force;
  if (o.max_force) hand.max_grip_force = *o.max_force;
  if (o.link_radius) hand.link_radius = *o.link_radius;
  if (o.link_length) hand.link_length = *o.link_length;
  if (o.span) hand.max_span = *o.span;
  if (o.friction) hand.friction = *o.friction;
  if (o.table_z) {
    Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
    if (!o.table_normal.empty()) {
      up = Eigen::Vector3d(o.table_normal[0], o.table_normal[1], o.table_normal[2]);
      if (!up.allFinite() || !(up.norm() > 0))
        throw std::invalid_argument("--table-normal " + std::to_string(up.x()) + " " + std::to_string(up.y()) + " " +
                                    std::to_string(up.z()) + ": must be a finite, non-zero direction");
      up.normalize();
    }
    hand.table = planner::TablePlane{up, *o.table_z};
  }
  try {
    planner::ValidateHand(hand);
  } catch (const std::invalid_argument& e) {
    if (o.hand_path.empty()) throw;
    throw std::invalid_argument(o.hand_path + " (with the command-line flags): " + e.what());
  }
  return hand;
}

planner::GraspPlanRequest MakeRequest(const PlanOptions& o) {
  planner::GraspPlanRequest request;
  request.max_candidates = o.candidates;
  request.top_k = o.top;
  request.min_separation = o.min_separation;
  request.seed = o.seed;
  request.threads = o.threads;
  request.time_limit = o.time_limit;
  request.mass = o.mass;
  request.density = o.density;
  request.robustness = o.robustness;
  if (!o.gravity.empty()) {
    if (!o.mass && !o.density) throw std::invalid_argument("--gravity needs --mass or --density");
    request.gravity = Eigen::Vector3d(o.gravity[0], o.gravity[1], o.gravity[2]);
  }
  planner::ValidateRequest(request);
  return request;
}

geometry::MeshLoadOptions MakeLoadOptions(const PlanOptions& o) {
  geometry::MeshLoadOptions load;
  if (!o.units.empty()) load.scale_to_m = geometry::MetresPer(geometry::ParseLengthUnit(o.units));
  if (o.scale) load.scale_to_m = *o.scale;
  return load;
}

}  // namespace grasp::io
