// Geometry per-point costs on a real 16k-triangle YCB scan, each against a baseline.
// Run from the project root: build/bench/geometry_benchmark --benchmark_repetitions=5 --benchmark_report_aggregates_only
#include <benchmark/benchmark.h>

#include <random>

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

}  // namespace

BENCHMARK_MAIN();
