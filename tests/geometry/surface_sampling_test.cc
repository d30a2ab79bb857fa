#include "geometry/surface_sampling.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "geometry/mesh_loader.h"
#include "geometry/mesh_validation.h"
#include "geometry/surface_query.h"
#include "tests/geometry/analytic_meshes.h"

namespace grasp::geometry {
namespace {

using Eigen::Vector3d;

TEST(SurfaceSamplingTest, UniformSamplesLieOnTheSurfaceInProportionToArea) {
  // A box with faces of 0.02, 0.03 and 0.06 m² (two each): the share of samples per face
  // axis must match its share of the area within 4 standard deviations.
  TriangleMesh box = testing::MakeBox(Vector3d(0.05, 0.1, 0.15));
  OrientAndValidate(&box);
  const int n = 20000;
  const auto samples = SampleSurfaceUniform(box, n, 7);
  ASSERT_EQ(samples.size(), static_cast<std::size_t>(n));
  const SurfaceQuery query(box);
  Eigen::Vector3d count = Vector3d::Zero();
  for (const auto& s : samples) {
    EXPECT_LT(query.Project(s.p_OS).distance, 1e-15);
    const Vector3d q = s.p_OS.cwiseAbs().cwiseQuotient(Vector3d(0.05, 0.1, 0.15));
    int axis;
    q.maxCoeff(&axis);  // the face the sample is on: |x| = 0.05, |y| = 0.1 or |z| = 0.15
    count[axis] += 1;
  }
  const Vector3d area(2 * 0.2 * 0.3, 2 * 0.1 * 0.3, 2 * 0.1 * 0.2);
  for (int axis = 0; axis < 3; ++axis) {
    const double p = area[axis] / area.sum();
    EXPECT_NEAR(count[axis] / n, p, 4 * std::sqrt(p * (1 - p) / n)) << "axis " << axis;
  }
}

TEST(SurfaceSamplingTest, SamplingIsDeterministicForASeed) {
  TriangleMesh sphere = testing::MakeIcosphere(0.05, 3);
  const auto a = SampleSurfaceUniform(sphere, 100, 42), b = SampleSurfaceUniform(sphere, 100, 42);
  const auto c = SampleSurfaceUniform(sphere, 100, 43);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a[i].p_OS, b[i].p_OS);
  EXPECT_NE(a[0].p_OS, c[0].p_OS);
  const auto p = SampleSurfacePoissonDisk(sphere, 0.01, 42), q = SampleSurfacePoissonDisk(sphere, 0.01, 42);
  ASSERT_EQ(p.size(), q.size());
  for (std::size_t i = 0; i < p.size(); ++i) EXPECT_EQ(p[i].p_OS, q[i].p_OS);
}

TEST(SurfaceSamplingTest, PoissonDiskSamplesAreSpacedAndCoverTheSurface) {
  auto loaded = LoadMesh(std::string(GRASP_SHARED_MESHES) + "/ycb_006_mustard_bottle.obj");
  OrientAndValidate(&loaded.mesh);
  const double d = 0.01;  // a 10 mm fingertip
  const auto samples = SampleSurfacePoissonDisk(loaded.mesh, d, 3);
  ASSERT_GT(samples.size(), 100u);
  double closest = 1e300;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    for (std::size_t j = i + 1; j < samples.size(); ++j) {
      closest = std::min(closest, (samples[i].p_OS - samples[j].p_OS).norm());
    }
  }
  EXPECT_GE(closest, d);
  // Maximal in practice: almost every point of the surface has a sample within 2 d.
  int covered = 0;
  const auto probes = SampleSurfaceUniform(loaded.mesh, 2000, 9);
  for (const auto& probe : probes) {
    for (const auto& s : samples) {
      if ((s.p_OS - probe.p_OS).norm() < 2 * d) { ++covered; break; }
    }
  }
  EXPECT_GE(covered, 0.99 * probes.size());
  EXPECT_THAT([&] { SampleSurfacePoissonDisk(loaded.mesh, 0.0, 1); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("must be positive")));
}

}  // namespace
}  // namespace grasp::geometry
