// Geometry per-point costs on a real 16k-triangle YCB scan, each against a baseline.
// Run from the project root: build/bench/geometry_benchmark --benchmark_repetitions=5 --benchmark_report_aggregates_only
#include <benchmark/benchmark.h>

#include <random>

#include <fcl/fcl.h>

#include "geometry/clearance.h"
#include "geometry/curvature.h"
#include "geometry/mesh_loader.h"
#include "geometry/mesh_validation.h"

namespace {

using grasp::geometry::TriangleMesh;

const char* kMesh = GRASP_SHARED_MESHES "/ycb_006_mustard_bottle.obj";

const TriangleMesh& Mesh() {
  static const TriangleMesh mesh = [] {
    auto loaded = grasp::geometry::LoadMesh(kMesh);
    grasp::geometry::OrientAndValidate(&loaded.mesh);
    return loaded.mesh;
  }();
  return mesh;
}

/// Random points on the faces of the mesh.
std::vector<Eigen::Vector3d> SurfacePoints(int n) {
  const TriangleMesh& m = Mesh();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(0, 1);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < n; ++i) {
    const Eigen::Index f = static_cast<Eigen::Index>(rng() % m.num_faces());
    double a = unit(rng), b = unit(rng);
    if (a + b > 1) { a = 1 - a; b = 1 - b; }
    points.push_back(m.Corner(f, 0) + a * (m.Corner(f, 1) - m.Corner(f, 0)) + b * (m.Corner(f, 2) - m.Corner(f, 0)));
  }
  return points;
}

// Baseline: gathering the fit's neighbourhood (the grid query at the default radius).
void BM_NeighbourQuery(benchmark::State& state) {
  const grasp::geometry::CurvatureEstimator estimator(Mesh());
  const grasp::geometry::PointGrid grid(Mesh().V, estimator.radius());
  const auto points = SurfacePoints(1024);
  std::size_t i = 0;
  for (auto _ : state) {
    double sum = 0;
    grid.ForEachWithin(points[i++ % points.size()], estimator.radius(), [&](int, double d2) { sum += d2; });
    benchmark::DoNotOptimize(sum);
  }
}
BENCHMARK(BM_NeighbourQuery);

// Principal curvatures and directions at one surface point.
void BM_CurvaturePerPoint(benchmark::State& state) {
  const grasp::geometry::CurvatureEstimator estimator(Mesh());
  const auto points = SurfacePoints(1024);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(estimator.At(points[i++ % points.size()]));
  }
}
BENCHMARK(BM_CurvaturePerPoint);

// Building the estimator (vertex normals, grid) once per mesh.
void BM_CurvatureEstimatorBuild(benchmark::State& state) {
  for (auto _ : state) {
    benchmark::DoNotOptimize(grasp::geometry::CurvatureEstimator(Mesh()));
  }
}
BENCHMARK(BM_CurvatureEstimatorBuild)->Unit(benchmark::kMillisecond);

/// Fingertip centres 10 mm out along the fitted normal of random surface points.
struct Contacts {
  std::vector<Eigen::Vector3d> points, normals;
};
const Contacts& SampleContacts() {
  static const Contacts contacts = [] {
    const grasp::geometry::CurvatureEstimator curvature(Mesh());
    Contacts c;
    for (const auto& p : SurfacePoints(1024)) {
      const auto k = curvature.At(p);
      c.points.push_back(k.p_OS);
      c.normals.push_back(k.nhat);
    }
    return c;
  }();
  return contacts;
}
constexpr double kTip = 0.01, kDelta = 1e-4;

// Baseline: the naive test, FCL collide of the full fingertip sphere with the mesh near
// tangency (and wrong there: faceting makes most tangent spheres "collide").
void BM_NaiveFingertipCollide(benchmark::State& state) {
  auto bvh = std::make_shared<fcl::BVHModel<fcl::RSSd>>();
  std::vector<fcl::Vector3d> V;
  std::vector<fcl::Triangle> T;
  for (Eigen::Index v = 0; v < Mesh().num_vertices(); ++v) V.push_back(Mesh().V.row(v).transpose());
  for (Eigen::Index f = 0; f < Mesh().num_faces(); ++f) T.emplace_back(Mesh().F(f, 0), Mesh().F(f, 1), Mesh().F(f, 2));
  bvh->beginModel();
  bvh->addSubModel(V, T);
  bvh->endModel();
  const fcl::CollisionObjectd object(bvh, fcl::Transform3d::Identity());
  const auto sphere = std::make_shared<fcl::Sphered>(kTip);
  const Contacts& c = SampleContacts();
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % c.points.size();
    fcl::Transform3d X = fcl::Transform3d::Identity();
    X.translation() = c.points[k] + kTip * c.normals[k];
    const fcl::CollisionObjectd tip(sphere, X);
    fcl::CollisionRequestd request;
    fcl::CollisionResultd result;
    fcl::collide(&tip, &object, request, result);
    benchmark::DoNotOptimize(result.isCollision());
  }
}
BENCHMARK(BM_NaiveFingertipCollide);

// The fingertip test: one FCL point distance query (ClearanceChecker::FingertipPenetrates).
void BM_FingertipClearancePerPoint(benchmark::State& state) {
  const grasp::geometry::ClearanceChecker checker(Mesh());
  const Contacts& c = SampleContacts();
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % c.points.size();
    benchmark::DoNotOptimize(checker.FingertipPenetrates(c.points[k], c.normals[k], kTip, kDelta));
  }
}
BENCHMARK(BM_FingertipClearancePerPoint);

// The link test: a 5 mm × 80 mm capsule straight out along the normal.
void BM_LinkClearancePerPoint(benchmark::State& state) {
  const grasp::geometry::ClearanceChecker checker(Mesh());
  const Contacts& c = SampleContacts();
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % c.points.size();
    benchmark::DoNotOptimize(checker.LinkHits(c.points[k] + kTip * c.normals[k], c.normals[k], 0.005, 0.08));
  }
}
BENCHMARK(BM_LinkClearancePerPoint);

// Building the BVH, once per mesh.
void BM_ClearanceCheckerBuild(benchmark::State& state) {
  for (auto _ : state) {
    benchmark::DoNotOptimize(grasp::geometry::ClearanceChecker(Mesh()));
  }
}
BENCHMARK(BM_ClearanceCheckerBuild)->Unit(benchmark::kMillisecond);

// Validation of a copy of the (already oriented) mesh: edge topology, winding, components,
// mass; serial work before the object's threads start. The copy alone is BM_MeshCopy.
void BM_OrientAndValidate(benchmark::State& state) {
  for (auto _ : state) {
    TriangleMesh copy = Mesh();
    benchmark::DoNotOptimize(grasp::geometry::OrientAndValidate(&copy));
  }
}
BENCHMARK(BM_OrientAndValidate)->Unit(benchmark::kMillisecond);

void BM_MeshCopy(benchmark::State& state) {
  for (auto _ : state) {
    TriangleMesh copy = Mesh();
    benchmark::DoNotOptimize(copy.F.data());
  }
}
BENCHMARK(BM_MeshCopy)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
