// One prepared object serving plans from several host threads at once (std::thread, each
// with OpenMP inside): the results equal those of the same plans made one after another.
// And a plan cancelled from another thread (GraspPlanRequest::cancel) stops.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <thread>
#include <vector>

#include "apps/file_io.h"
#include "apps/plan_json.h"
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

// A real hand (URDF, posed and collided link by link) shared by host threads as well as the
// object: the hand's link meshes and the object's OBBRSS copy for them (built on first use,
// std::call_once) are read from every thread.
TEST(ConcurrentPlansTest, HostThreadsSharingOneUrdfHandAndObjectGetTheSequentialResults) {
  const std::string file = std::string(GRASP_SOURCE_DIR) + "/hands/barrett_bh282/hand.json";
  HandModel hand = io::ParseHandJson(io::ReadTextFile(file), file);
  ASSERT_TRUE(hand.articulated);
  // The frictionless list only: this test is about threads sharing a hand (its cost counts
  // under TSan); hand plans with friction are checked in urdf_hand_test.
  hand.friction.reset();
  GraspPlanRequest request;
  request.max_candidates = 1500;
  request.top_k = 3;
  request.threads = 2;
  std::vector<GraspPlanResult> sequential, concurrent(4);
  // The first sequential call is on a fresh object: the OBBRSS copy is built inside it.
  std::vector<geometry::TriangleMesh> meshes;
  for (const char* name : {"ycb_025_mug", "ycb_006_mustard_bottle"})
    meshes.push_back(geometry::LoadMesh(std::string(GRASP_SHARED_MESHES) + "/" + name + ".obj").mesh);
  std::vector<std::unique_ptr<ObjectModel>> objects;
  for (const auto& mesh : meshes) objects.push_back(std::make_unique<ObjectModel>(mesh));
  for (std::size_t k = 0; k < concurrent.size(); ++k) {
    GraspPlanRequest r = request;
    r.seed = k;
    sequential.push_back(PlanGrasps(*objects[k % 2], hand, r));
  }
  // Fresh objects again, so that the concurrent calls race to build the copy.
  for (std::size_t m = 0; m < meshes.size(); ++m) objects[m] = std::make_unique<ObjectModel>(meshes[m]);
  std::vector<std::thread> threads;
  for (std::size_t k = 0; k < concurrent.size(); ++k)
    threads.emplace_back([&, k] {
      GraspPlanRequest r = request;
      r.seed = k;
      concurrent[k] = PlanGrasps(*objects[k % 2], hand, r);
    });
  for (std::thread& t : threads) t.join();
  for (std::size_t k = 0; k < concurrent.size(); ++k) {
    SCOPED_TRACE("plan " + std::to_string(k));
    ASSERT_FALSE(sequential[k].grasps.empty());
    ExpectSame(sequential[k], concurrent[k]);
    for (std::size_t g = 0; g < sequential[k].grasps.size(); ++g) {
      ASSERT_TRUE(sequential[k].grasps[g].hand_posture.has_value());
      ASSERT_TRUE(concurrent[k].grasps[g].hand_posture.has_value());
      EXPECT_EQ(sequential[k].grasps[g].hand_posture->q, concurrent[k].grasps[g].hand_posture->q);
      EXPECT_TRUE(sequential[k].grasps[g].hand_posture->X_OP.isApprox(concurrent[k].grasps[g].hand_posture->X_OP, 0));
    }
  }
}

// Loading from host threads: meshes (OBJ in-process) and hand files (urdfdom, whose
// message handler is process-wide, and assimp for the link meshes) give what a lone load gives.
TEST(ConcurrentPlansTest, HostThreadsLoadingMeshesAndHandsGetWhatALoneLoadGets) {
  const std::string mesh_file = std::string(GRASP_SHARED_MESHES) + "/ycb_025_mug.obj";
  const std::vector<std::string> hand_files = {std::string(GRASP_SOURCE_DIR) + "/hands/barrett_bh282/hand.json",
                                               std::string(GRASP_SOURCE_DIR) + "/hands/allegro_right/hand.json"};
  const geometry::TriangleMesh mesh = geometry::LoadMesh(mesh_file).mesh;
  std::vector<HandModel> hands;
  for (const std::string& f : hand_files) hands.push_back(io::ParseHandJson(io::ReadTextFile(f), f));
  constexpr int kThreads = 4;
  std::vector<geometry::TriangleMesh> meshes(kThreads);
  std::vector<HandModel> loaded(kThreads);
  std::vector<std::thread> threads;
  for (int k = 0; k < kThreads; ++k)
    threads.emplace_back([&, k] {
      meshes[k] = geometry::LoadMesh(mesh_file).mesh;
      loaded[k] = io::ParseHandJson(io::ReadTextFile(hand_files[k % 2]), hand_files[k % 2]);
    });
  for (std::thread& t : threads) t.join();
  for (int k = 0; k < kThreads; ++k) {
    SCOPED_TRACE("thread " + std::to_string(k));
    EXPECT_EQ(meshes[k].V, mesh.V);
    EXPECT_EQ(meshes[k].F, mesh.F);
    const ArticulatedHand& a = *hands[k % 2].articulated;
    const ArticulatedHand& b = *loaded[k].articulated;
    ASSERT_EQ(a.links.size(), b.links.size());
    for (std::size_t l = 0; l < a.links.size(); ++l) {
      ASSERT_EQ(a.links[l].bodies.size(), b.links[l].bodies.size());
      for (std::size_t i = 0; i < a.links[l].bodies.size(); ++i) {
        EXPECT_EQ(a.links[l].bodies[i].shape.triangles().V, b.links[l].bodies[i].shape.triangles().V);
        EXPECT_TRUE(a.links[l].bodies[i].X_LS.isApprox(b.links[l].bodies[i].X_LS, 0));
      }
    }
    EXPECT_EQ(hands[k % 2].max_span, loaded[k].max_span);
  }
}

TEST(ConcurrentPlansTest, CancelFromAnotherThreadStopsARunningPlan) {
  // Five fingers on 5000 sites with a budget of 5 million candidates: about 10 million sets
  // proposed and ranked, some 30 s of work uncancelled, which would end with kSuccess.
  const ObjectModel object(geometry::LoadMesh(std::string(GRASP_SHARED_MESHES) + "/ycb_006_mustard_bottle.obj").mesh);
  HandModel hand;
  hand.fingers = 5;
  hand.friction = 0.5;
  GraspPlanRequest request;
  request.target_sites = 5000;
  request.max_candidates = 5000000;
  std::atomic<bool> cancel{true};
  request.cancel = &cancel;
  // Set before the call: no stage runs.
  const GraspPlanResult early = PlanGrasps(object, hand, request);
  EXPECT_EQ(early.status, GraspPlanStatus::kCancelled);
  EXPECT_EQ(early.message, "cancelled by the caller before planning");
  EXPECT_EQ(ToString(early.status), std::string("cancelled"));
  // Set by another thread while it runs: it ends at a stage, with no grasps.
  cancel = false;
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    cancel = true;
  });
  const GraspPlanResult result = PlanGrasps(object, hand, request);
  stopper.join();
  EXPECT_EQ(result.status, GraspPlanStatus::kCancelled) << result.message;
  EXPECT_EQ(result.message.rfind("cancelled by the caller while ", 0), 0u) << result.message;
  EXPECT_TRUE(result.grasps.empty() && result.frictional_grasps.empty() && result.recommended.empty());
  // The same object plans on afterwards.
  request.cancel = nullptr;
  request.target_sites = GraspPlanRequest{}.target_sites;
  request.max_candidates = 2000;
  EXPECT_TRUE(PlanGrasps(object, hand, request).is_success());
}

}  // namespace
}  // namespace grasp::planner
