// grasp-bench's per-mesh run: a row that agrees with PlanGrasps(), failures as rows.
#include "apps/bench_runner.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace grasp::io {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const std::string kMustard = std::string(GRASP_SOURCE_DIR) + "/meshes/ycb_006_mustard_bottle.obj";

TEST(BenchRunnerTest, RowAgreesWithPlanGraspsOnTheSameMesh) {
  BenchSettings settings;
  settings.request.max_candidates = 800;
  settings.request.top_k = 3;
  settings.measure_bvh = true;
  const BenchRow row = RunMesh(4, {"mustard.obj", kMustard}, settings);
  const geometry::LoadedMesh loaded = geometry::LoadMesh(kMustard);
  const planner::GraspPlanResult plan = planner::PlanGrasps(loaded.mesh, settings.hand, settings.request);
  EXPECT_EQ(row["index"], 4);
  EXPECT_EQ(row["status"], "success");
  EXPECT_EQ(row["triangles"], loaded.mesh.num_faces());
  EXPECT_EQ(row["watertight"], plan.mesh_report.watertight);
  EXPECT_EQ(row["sites_usable"], plan.stats.sites_usable);
  EXPECT_EQ(row["candidates_generated"], plan.stats.proposals);
  EXPECT_EQ(row["equilibrium_kept"], plan.stats.candidates_ranked);
  EXPECT_EQ(row["stable_with_or_without_friction"], plan.stats.candidates_stable);
  EXPECT_EQ(row["grasps"], plan.grasps.size());
  EXPECT_EQ(row["best_ranking_value"].get<double>(), plan.grasps.front().ranking_value);
  long rejected = 0;
  for (const auto& [reason, count] : plan.stats.candidates_rejected) {
    EXPECT_EQ(row["rejected_" + reason], count) << reason;
    rejected += count;
  }
  EXPECT_GT(rejected, 0);
  EXPECT_GT(row["bvh_seconds"].get<double>(), 0);
  EXPECT_TRUE(row["stable_with_friction"].is_null());  // no friction coefficient
  // With a friction coefficient, the frictional counts are the planner's.
  BenchSettings with_friction = settings;
  with_friction.hand.friction = 0.5;
  const BenchRow frictional = RunMesh(4, {"mustard.obj", kMustard}, with_friction);
  const planner::GraspPlanResult frictional_plan =
      planner::PlanGrasps(loaded.mesh, with_friction.hand, with_friction.request);
  EXPECT_EQ(frictional["frictional_kept"], frictional_plan.stats.frictional_candidates_ranked);
  EXPECT_EQ(frictional["stable_with_friction"], frictional_plan.stats.frictional_candidates_stable);
  EXPECT_GT(frictional["stable_with_friction"].get<long>(), 0);
  EXPECT_EQ(frictional["frictional_grasps"], frictional_plan.frictional_grasps.size());
  // Every column is present and the row survives its CSV.
  EXPECT_EQ(ParseBenchCsv(CsvHeader() + RowToCsv(row), "r.csv").rows[0], row);
}

TEST(BenchRunnerTest, UnreadableMeshIsAnErrorRowNotAnException) {
  const fs::path dir = fs::path(::testing::TempDir()) / "grasp_bench_runner_test";
  fs::create_directories(dir);
  std::ofstream(dir / "garbage.obj") << "v 1 2\nf 1 2 banana\n\x01\x02";
  const BenchRow row = RunMesh(0, {"garbage.obj", (dir / "garbage.obj").string()}, BenchSettings{});
  EXPECT_EQ(row["status"], "load_error");
  EXPECT_THAT(row["message"].get<std::string>(), HasSubstr("garbage.obj"));
  EXPECT_TRUE(row["total_seconds"].is_null());
}

}  // namespace
}  // namespace grasp::io
