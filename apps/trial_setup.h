#pragma once
/// @file
/// What grasp-sim and grasp-bench --simulate share: a plan's object made ready for the
/// trials (stability/grasp_trial.h), and the trials of a plan's first grasps summarised.

#include <optional>
#include <string>
#include <vector>

#include "geometry/mesh_validation.h"
#include "geometry/triangle_mesh.h"
#include "planner/grasp_planner.h"
#include "stability/grasp_trial.h"

namespace grasp::io {

/// The object of a plan's trials and what was found on the way.
struct TrialSetup {
  stability::TrialObject object;  ///< the mesh oriented outward, and its mass (kg)
  geometry::MeshReport report;    ///< of the oriented mesh
  double volume{0};               ///< m³
};

/// Orients and validates `mesh` (m) and gives it a mass: `mass` (kg), else `density`
/// (kg/m³) × its volume, else `default_density` × its volume.
TrialSetup MakeTrialObject(geometry::TriangleMesh mesh, std::optional<double> mass, std::optional<double> density,
                           double default_density);

/// One grasp's trials to run: its contacts (object frame O) and the options (μ among them).
struct TrialJob {
  std::vector<stability::Contact> contacts;
  stability::TrialOptions options;
};

/// Runs stability::RunGraspTrials() for every job, OpenMP over jobs; the results are in job
/// order and do not depend on the thread count. A job that throws leaves an empty result and
/// its message in (*errors)[k]; the others' messages are empty.
std::vector<stability::GraspTrialResult> RunTrialJobs(const stability::TrialObject& object,
                                                      const std::vector<TrialJob>& jobs,
                                                      std::vector<std::string>* errors);

/// The trials of one list's first grasps, summed.
struct ListTrials {
  int grasps{0};         ///< simulated
  int grasps_held{0};    ///< of those, every trial succeeded
  int trials{0};
  int trials_held{0};
  double seconds{0};     ///< wall time of their trials (summed over grasps)
};

/// Runs the trials of the first `top` grasps of each list of `result` on `object` (OpenMP over
/// grasps; the result does not depend on the thread count): the frictionless list without
/// friction (its model), the frictional list with the hand's μ.
/// @throws std::invalid_argument from stability::RunGraspTrials() (an open mesh, a bad option).
std::pair<ListTrials, ListTrials> SimulateTopGrasps(const stability::TrialObject& object,
                                                    const planner::GraspPlanResult& result,
                                                    const planner::HandModel& hand, int top,
                                                    stability::TrialOptions options = {});

}  // namespace grasp::io
