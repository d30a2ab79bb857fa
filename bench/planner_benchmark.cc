// The planner's end-to-end cost against its baseline in the same binary: loading the same
// mesh with assimp and building its FCL BVH (the least any collision-checked planner does).
// Also re-planning a prepared object, the ranking stage's thread scaling and the cost per
// ranked candidate.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <map>
#include <string>

#include "apps/file_io.h"
#include "apps/plan_json.h"
#include "geometry/clearance.h"
#include "geometry/mesh_loader.h"
#include "planner/grasp_planner.h"

namespace {

using namespace grasp;

const std::string kMesh = std::string(GRASP_SHARED_MESHES) + "/ycb_006_mustard_bottle.obj";

double StageSeconds(const planner::GraspPlanResult& r, const std::string& stage) {
  for (const auto& [name, s] : r.stats.seconds)
    if (name == stage) return s;
  return 0;
}

// Baseline: assimp load + FCL BVH build of the same 16k-triangle mesh.
void BM_LoadAndBuildBvh(benchmark::State& state) {
  for (auto _ : state) {
    const geometry::LoadedMesh loaded = geometry::LoadMesh(kMesh);
    const geometry::ClearanceChecker clearance(loaded.mesh);
    benchmark::DoNotOptimize(&clearance);
  }
}
BENCHMARK(BM_LoadAndBuildBvh)->Unit(benchmark::kMillisecond)->UseRealTime();

// Loading a URDF hand (hands/NAME/hand.json): urdfdom, the link meshes by assimp, their FCL
// BVHs, the self-collision pairs and each finger's contact map. Against BM_LoadAndBuildBvh.
void BM_LoadUrdfHand(benchmark::State& state, const std::string& name) {
  const std::string file = std::string(GRASP_HANDS) + "/" + name + "/hand.json";
  const std::string text = io::ReadTextFile(file);
  for (auto _ : state) {
    const planner::HandModel hand = io::ParseHandJson(text, file);
    benchmark::DoNotOptimize(&hand);
  }
}
BENCHMARK_CAPTURE(BM_LoadUrdfHand, allegro, std::string("allegro_right"))->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_LoadUrdfHand, barrett, std::string("barrett_bh282"))->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_LoadUrdfHand, robotiq, std::string("robotiq_3f"))->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_LoadUrdfHand, franka, std::string("franka_hand"))->Unit(benchmark::kMillisecond)->UseRealTime();

// What `grasp-plan MESH --candidates 10000` does: load, plan, analyse the top 10.
void BM_PlanEndToEnd(benchmark::State& state) {
  planner::HandModel hand;
  hand.fingers = static_cast<int>(state.range(0));
  planner::GraspPlanRequest request;
  request.max_candidates = 10000;
  long ranked = 0;
  double per_candidate_us = 0;
  std::map<std::string, double> stage_ms;
  for (auto _ : state) {
    const geometry::LoadedMesh loaded = geometry::LoadMesh(kMesh);
    const planner::GraspPlanResult result = planner::PlanGrasps(loaded.mesh, hand, request);
    for (const auto& [name, seconds] : result.stats.seconds) stage_ms[name] += 1e3 * seconds;
    ranked = result.stats.candidates_ranked;
    per_candidate_us = 1e6 * (StageSeconds(result, "generate") + StageSeconds(result, "rank")) /
                       static_cast<double>(std::max<long>(1, ranked));
    benchmark::DoNotOptimize(result.grasps.data());
  }
  state.counters["candidates_ranked"] = static_cast<double>(ranked);
  // Candidate generation per ranked candidate: proposing, refining, balancing, fitting
  // and ranking (the generate and rank stages) over the candidates they produced.
  state.counters["generation_us_per_candidate"] = per_candidate_us;
  // Milliseconds per stage, averaged over the iterations.
  for (const auto& [name, ms] : stage_ms)
    state.counters[name + "_ms"] = ms / static_cast<double>(state.iterations());
}
BENCHMARK(BM_PlanEndToEnd)->Arg(3)->Arg(4)->Unit(benchmark::kMillisecond)->UseRealTime();

// Re-planning a prepared object (a second hand, the same object): PlanGrasps() on an
// ObjectModel built once outside the loop, so neither the load nor the FCL BVH build nor the
// surface tools are paid again. Against BM_PlanEndToEnd/F in the same run.
void BM_ReplanPreparedObject(benchmark::State& state) {
  const planner::ObjectModel object(geometry::LoadMesh(kMesh).mesh);
  planner::HandModel hand;
  hand.fingers = static_cast<int>(state.range(0));
  planner::GraspPlanRequest request;
  request.max_candidates = 10000;
  for (auto _ : state) {
    const planner::GraspPlanResult result = planner::PlanGrasps(object, hand, request);
    benchmark::DoNotOptimize(result.grasps.data());
  }
}
BENCHMARK(BM_ReplanPreparedObject)->Arg(3)->Arg(4)->Unit(benchmark::kMillisecond)->UseRealTime();

// The ranking stage alone (balance, fit, rank 10k candidates) with 1 and 2 threads,
// timed by the planner's own stage clock; the rest of the plan is not counted.
void BM_RankingStage(benchmark::State& state) {
  const geometry::LoadedMesh loaded = geometry::LoadMesh(kMesh);
  planner::HandModel hand;
  planner::GraspPlanRequest request;
  request.max_candidates = 10000;
  request.threads = static_cast<int>(state.range(0));
  long ranked = 0;
  for (auto _ : state) {
    const planner::GraspPlanResult result = planner::PlanGrasps(loaded.mesh, hand, request);
    state.SetIterationTime(StageSeconds(result, "rank"));
    ranked = result.stats.candidates_ranked;
  }
  state.counters["candidates_ranked"] = static_cast<double>(ranked);
}
BENCHMARK(BM_RankingStage)->Arg(1)->Arg(2)->UseManualTime()->Unit(benchmark::kMillisecond);

// Baseline for the cost per candidate: one 6×6 self-adjoint eigen-solve (eigenvectors
// included), the least a candidate ranked by a stiffness eigenvalue costs.
void BM_BareEigenSolve6x6(benchmark::State& state) {
  using Matrix6d = Eigen::Matrix<double, 6, 6>;
  const Matrix6d A = Matrix6d::Random();
  const Matrix6d H = A * A.transpose() + Matrix6d::Identity();
  Eigen::SelfAdjointEigenSolver<Matrix6d> solver;
  for (auto _ : state) benchmark::DoNotOptimize(solver.compute(H));
}
BENCHMARK(BM_BareEigenSolve6x6);

// Candidate generation per grasp, on one thread: the generate and rank stages (propose,
// slide to equilibrium, balance the forces, fit the fingers, rank) by the planner's stage
// clock, over the candidates they produced.
void BM_CandidateGenerationPerGrasp(benchmark::State& state) {
  const geometry::LoadedMesh loaded = geometry::LoadMesh(kMesh);
  planner::HandModel hand;
  hand.fingers = static_cast<int>(state.range(0));
  planner::GraspPlanRequest request;
  request.max_candidates = 10000;
  request.threads = 1;
  for (auto _ : state) {
    const planner::GraspPlanResult result = planner::PlanGrasps(loaded.mesh, hand, request);
    const double ranked = static_cast<double>(std::max<long>(1, result.stats.candidates_ranked));
    state.SetIterationTime((StageSeconds(result, "generate") + StageSeconds(result, "rank")) / ranked);
  }
}
// A fixed count: the manual time (µs per candidate) is far below the plan's own, so Google
// Benchmark's time-based count would run thousands of plans.
BENCHMARK(BM_CandidateGenerationPerGrasp)->Arg(3)->Arg(4)->UseManualTime()->Iterations(3)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
