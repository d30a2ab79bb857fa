#include "apps/trial_setup.h"

#include <algorithm>
#include <exception>
#include <stdexcept>
#include <string>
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

std::vector<stability::GraspTrialResult> RunTrialJobs(const stability::TrialObject& object,
                                                      const std::vector<TrialJob>& jobs,
                                                      std::vector<std::string>* errors) {
  std::vector<stability::GraspTrialResult> results(jobs.size());
  errors->assign(jobs.size(), std::string());
  const long n = static_cast<long>(jobs.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (long k = 0; k < n; ++k) {
    try {
      results[k] = stability::RunGraspTrials(object, jobs[k].contacts, jobs[k].options);
    } catch (const std::exception& e) {
      (*errors)[k] = e.what();
    }
  }
  return results;
}

std::pair<ListTrials, ListTrials> SimulateTopGrasps(const stability::TrialObject& object,
                                                    const planner::GraspPlanResult& result,
                                                    const planner::HandModel& hand, int top,
                                                    stability::TrialOptions options) {
  options.tip_radius = hand.tip_radius;
  std::vector<TrialJob> jobs;
  std::vector<bool> frictional;
  for (const bool f : {false, true}) {
    const std::vector<planner::PlannedGrasp>& list = f ? result.frictional_grasps : result.grasps;
    options.mu = f ? hand.friction : std::nullopt;  // each list in its own model
    for (int i = 0; i < std::min<int>(top, static_cast<int>(list.size())); ++i) {
      jobs.push_back({list[i].contacts, options});
      frictional.push_back(f);
    }
  }
  std::vector<std::string> errors;
  const std::vector<stability::GraspTrialResult> outcomes = RunTrialJobs(object, jobs, &errors);
  for (const std::string& e : errors)
    if (!e.empty()) throw std::invalid_argument(e);
  std::pair<ListTrials, ListTrials> out;
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    ListTrials& t = frictional[k] ? out.second : out.first;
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
