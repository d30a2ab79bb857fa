#include "apps/trial_setup.h"

#include <algorithm>
#include <exception>
#include <vector>

namespace grasp::io {

TrialSetup MakeTrialObject(geometry::TriangleMesh mesh, std::optional<double> mass, std::optional<double> density,
                           double default_density) {
  TrialSetup setup;
  setup.report = geometry::OrientAndValidate(&mesh);
  setup.volume = geometry::CalcMassProperties(mesh).volume;
  setup.object.mass = mass ? *mass : density.value_or(default_density) * setup.volume;
  setup.object.mesh = std::move(mesh);
  return setup;
}

std::pair<ListTrials, ListTrials> SimulateTopGrasps(const stability::TrialObject& object,
                                                    const planner::GraspPlanResult& result,
                                                    const planner::HandModel& hand, int top,
                                                    stability::TrialOptions options) {
  options.tip_radius = hand.tip_radius;
  struct Job {
    const planner::PlannedGrasp* grasp;
    bool frictional;
  };
  std::vector<Job> jobs;
  for (int i = 0; i < std::min<int>(top, static_cast<int>(result.grasps.size())); ++i)
    jobs.push_back({&result.grasps[i], false});
  for (int i = 0; i < std::min<int>(top, static_cast<int>(result.frictional_grasps.size())); ++i)
    jobs.push_back({&result.frictional_grasps[i], true});
  std::vector<stability::GraspTrialResult> outcomes(jobs.size());
  std::vector<std::exception_ptr> failure(jobs.size());
  const long n = static_cast<long>(jobs.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (long k = 0; k < n; ++k) {
    try {
      stability::TrialOptions o = options;
      o.mu = jobs[k].frictional ? hand.friction : std::nullopt;
      outcomes[k] = stability::RunGraspTrials(object, jobs[k].grasp->contacts, o);
    } catch (...) {
      failure[k] = std::current_exception();
    }
  }
  for (const std::exception_ptr& e : failure)
    if (e) std::rethrow_exception(e);
  std::pair<ListTrials, ListTrials> out;
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    ListTrials& t = jobs[k].frictional ? out.second : out.first;
    const stability::GraspTrialResult& r = outcomes[k];
    ++t.grasps;
    const int trials = static_cast<int>(r.trials.size());
    t.grasps_held += r.successes == trials ? 1 : 0;
    t.trials += trials;
    t.trials_held += r.successes;
    t.seconds += r.seconds;
  }
  return out;
}

}  // namespace grasp::io
