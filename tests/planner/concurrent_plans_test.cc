// One prepared object serving plans from several host threads at once (std::thread, each
// with OpenMP inside): the results equal those of the same plans made one after another.
#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "geometry/mesh_loader.h"
#include "planner/grasp_planner.h"

namespace grasp::planner {
namespace {

/// The parts of a result that must not depend on what else runs: every contact, value and
/// verdict, and the counts.
void ExpectSame(const GraspPlanResult& a, const GraspPlanResult& b) {
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.stats.candidates_ranked, b.stats.candidates_ranked);
  EXPECT_EQ(a.stats.candidates_rejected, b.stats.candidates_rejected);
  ASSERT_EQ(a.grasps.size(), b.grasps.size());
  for (std::size_t g = 0; g < a.grasps.size(); ++g) {
    EXPECT_EQ(a.grasps[g].ranking_value, b.grasps[g].ranking_value);
    EXPECT_EQ(a.grasps[g].analysis.verdict, b.grasps[g].analysis.verdict);
    ASSERT_EQ(a.grasps[g].contacts.size(), b.grasps[g].contacts.size());
    for (std::size_t i = 0; i < a.grasps[g].contacts.size(); ++i) {
      EXPECT_EQ(a.grasps[g].contacts[i].p_OC, b.grasps[g].contacts[i].p_OC);
      EXPECT_EQ(a.grasps[g].contacts[i].f_C, b.grasps[g].contacts[i].f_C);
    }
  }
}

TEST(ConcurrentPlansTest, HostThreadsSharingOneObjectGetTheSequentialResults) {
  const ObjectModel object(geometry::LoadMesh(std::string(GRASP_SHARED_MESHES) + "/ycb_025_mug.obj").mesh);
  std::vector<HandModel> hands(4);
  hands[1].fingers = 4;
  hands[2].friction = 0.5;
  hands[3].table = TablePlane{Eigen::Vector3d::UnitZ(), 0.005};
  GraspPlanRequest request;
  request.max_candidates = 3000;
  request.threads = 2;
  std::vector<GraspPlanResult> sequential, concurrent(hands.size());
  for (const HandModel& hand : hands) sequential.push_back(PlanGrasps(object, hand, request));
  std::vector<std::thread> threads;
  for (std::size_t k = 0; k < hands.size(); ++k)
    threads.emplace_back([&, k] { concurrent[k] = PlanGrasps(object, hands[k], request); });
  for (std::thread& t : threads) t.join();
  for (std::size_t k = 0; k < hands.size(); ++k) {
    SCOPED_TRACE("hand " + std::to_string(k));
    ASSERT_FALSE(sequential[k].grasps.empty());
    ExpectSame(sequential[k], concurrent[k]);
  }
}

TEST(ConcurrentPlansTest, HostThreadsWithTheirOwnObjectsGetTheSequentialResults) {
  const geometry::TriangleMesh mesh =
      geometry::LoadMesh(std::string(GRASP_SHARED_MESHES) + "/ycb_006_mustard_bottle.obj").mesh;
  GraspPlanRequest request;
  request.max_candidates = 3000;
  request.threads = 2;
  const GraspPlanResult reference = PlanGrasps(mesh, HandModel{}, request);
  std::vector<GraspPlanResult> results(4);
  std::vector<std::thread> threads;
  for (std::size_t k = 0; k < results.size(); ++k)
    threads.emplace_back([&, k] { results[k] = PlanGrasps(mesh, HandModel{}, request); });
  for (std::thread& t : threads) t.join();
  for (const GraspPlanResult& r : results) ExpectSame(reference, r);
}

}  // namespace
}  // namespace grasp::planner
