#pragma once
/// @file
/// The hand and request flags that grasp-plan and grasp-bench share (docs/grasp-plan.md):
/// one definition, so the two tools plan with the same settings for the same flags.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "geometry/mesh_loader.h"
#include "planner/grasp_planner.h"

namespace grasp::io {

/// The flags as given; absent ones keep the hand file's or the defaults' values.
struct PlanOptions {
  std::string hand_path;
  std::optional<int> fingers;
  std::optional<double> tip_radius, force, max_force, friction, table_z, link_radius, link_length, span, min_separation;
  std::vector<double> stiffness;
  std::vector<double> table_normal;  ///< with --table: its up direction (3 numbers; default 0 0 1).
  std::optional<double> mass, density;  ///< the object's weight: kg, or kg/m³ × the mesh's volume.
  std::vector<double> gravity;          ///< m/s², in the mesh's frame (3 numbers).
  int candidates{planner::GraspPlanRequest{}.max_candidates};
  int top{planner::GraspPlanRequest{}.top_k};
  std::uint64_t seed{planner::GraspPlanRequest{}.seed};
  int threads{0};
  double time_limit{0};
  planner::RobustnessSettings robustness;  ///< --robust-samples and the σ flags.
  std::string units;
  std::optional<double> scale;  ///< metres per file unit; LoadMesh() rejects ≤ 0.
};

/// Adds the hand, request and unit flags (--hand, --fingers, ..., --units, --scale) to `app`.
void AddPlanOptions(CLI::App& app, PlanOptions& options);

/// The hand: defaults, then the hand file, then the flags; validated once, after the flags
/// apply (the rules that follow the tip radius are the hand's own, HandModel).
/// @throws std::invalid_argument naming the file, field or flag for an invalid hand.
planner::HandModel MakeHand(const PlanOptions& options);

/// The request from the flags (no progress callback).
/// @throws std::invalid_argument naming the field for an invalid request.
planner::GraspPlanRequest MakeRequest(const PlanOptions& options);

/// How to read the mesh file's units.
/// @throws std::invalid_argument for an unknown unit.
geometry::MeshLoadOptions MakeLoadOptions(const PlanOptions& options);

}  // namespace grasp::io
