#include "geometry/clearance.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <cstdio>
#include <random>
#include <thread>

#include "geometry/collision_shape_impl.h"
#include "geometry/curvature.h"
#include "geometry/mesh_loader.h"
#include "geometry/mesh_validation.h"
#include "geometry/surface_query.h"
#include "geometry/surface_sampling.h"
#include "tests/geometry/analytic_meshes.h"

namespace grasp::geometry {
namespace {

using Eigen::Vector3d;

double BruteDistance(const TriangleMesh& m, const Vector3d& p) {
  double best = 1e300;
  for (Eigen::Index f = 0; f < m.num_faces(); ++f) {
    best = std::min(best, (ClosestPointOnTriangle(p, m.Corner(f, 0), m.Corner(f, 1), m.Corner(f, 2)) - p).norm());
  }
  return best;
}

// Segment–segment distance (Ericson, Real-Time Collision Detection §5.1.9).
double SegmentSegment(const Vector3d& p1, const Vector3d& q1, const Vector3d& p2, const Vector3d& q2) {
  const Vector3d d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s, t;
  if (a <= 1e-30 && e <= 1e-30) return r.norm();
  if (a <= 1e-30) {
    s = 0;
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= 1e-30) {
      t = 0;
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom != 0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) { t = 0; s = std::clamp(-c / a, 0.0, 1.0); }
      else if (t > 1) { t = 1; s = std::clamp((b - c) / a, 0.0, 1.0); }
    }
  }
  return ((p1 + d1 * s) - (p2 + d2 * t)).norm();
}

// Segment–triangle distance: zero if the segment pierces it, else the least of the
// endpoint–triangle and segment–edge distances.
double SegmentTriangle(const Vector3d& a, const Vector3d& b, const Vector3d& p0, const Vector3d& p1, const Vector3d& p2) {
  const Vector3d n = (p1 - p0).cross(p2 - p0);
  const double da = (a - p0).dot(n), db = (b - p0).dot(n);
  if ((da <= 0 && db >= 0) || (da >= 0 && db <= 0)) {
    if (da != db) {
      const Vector3d x = a + (da / (da - db)) * (b - a);
      if ((p1 - p0).cross(x - p0).dot(n) >= 0 && (p2 - p1).cross(x - p1).dot(n) >= 0 &&
          (p0 - p2).cross(x - p2).dot(n) >= 0) {
        return 0.0;
      }
    }
  }
  double best = std::min((ClosestPointOnTriangle(a, p0, p1, p2) - a).norm(), (ClosestPointOnTriangle(b, p0, p1, p2) - b).norm());
  best = std::min({best, SegmentSegment(a, b, p0, p1), SegmentSegment(a, b, p1, p2), SegmentSegment(a, b, p2, p0)});
  return best;
}

double BruteSegmentDistance(const TriangleMesh& m, const Vector3d& a, const Vector3d& b) {
  double best = 1e300;
  for (Eigen::Index f = 0; f < m.num_faces(); ++f) best = std::min(best, SegmentTriangle(a, b, m.Corner(f, 0), m.Corner(f, 1), m.Corner(f, 2)));
  return best;
}

std::vector<TriangleMesh> TestMeshes() {
  std::vector<TriangleMesh> meshes;
  meshes.push_back(testing::MakeIcosphere(0.04, 3));
  meshes.push_back(testing::MakeTorus(0.05, 0.02, 60, 30));
  meshes.push_back(testing::MakeBox(Vector3d(0.05, 0.03, 0.02)));
  auto mug = LoadMesh(std::string(GRASP_SHARED_MESHES) + "/ycb_025_mug.obj");
  meshes.push_back(mug.mesh);
  for (auto& m : meshes) OrientAndValidate(&m);
  return meshes;
}

TEST(ClearanceTest, FingertipTestAgreesWithBruteForce) {
  const double delta = 1e-4;
  int checked = 0, penetrating = 0;
  for (const TriangleMesh& mesh : TestMeshes()) {
    const ClearanceChecker checker(mesh);
    const CurvatureEstimator curvature(mesh);
    for (const auto& s : SampleSurfaceUniform(mesh, 150, 11)) {
      const Vector3d n = curvature.At(s.p_OS).nhat;
      for (double r : {0.005, 0.015, 0.03}) {
        const double brute = BruteDistance(mesh, s.p_OS + r * n);
        EXPECT_NEAR(checker.DistanceToSurface(s.p_OS + r * n), brute, 1e-9);
        if (std::abs(brute - (r - delta)) < 1e-9) continue;  // on the threshold itself
        const bool expected = brute < r - delta;
        EXPECT_EQ(checker.FingertipPenetrates(s.p_OS, n, r, delta), expected);
        ++checked;
        penetrating += expected;
      }
    }
  }
  EXPECT_GT(checked, 1700);
  EXPECT_GT(penetrating, 50);  // concave regions (torus hole, mug inside and handle) are exercised
  EXPECT_LT(penetrating, checked - 50);
}

TEST(ClearanceTest, FingertipMeaning) {
  // Case: any tip on a convex sphere fits; on the inside of the torus hole (radius 30 mm
  // around the axis) a 40 mm tip does not, a 5 mm one does.
  TriangleMesh sphere = testing::MakeIcosphere(0.04, 4);
  const ClearanceChecker s(sphere);
  EXPECT_FALSE(s.FingertipPenetrates(Vector3d(0, 0, 0.04), Vector3d::UnitZ(), 0.1, 1e-4));
  TriangleMesh torus = testing::MakeTorus(0.05, 0.02, 200, 100);
  const ClearanceChecker t(torus);
  const Vector3d inner(0.03, 0, 0), inward(-1, 0, 0);  // outward normal of the surface there
  EXPECT_TRUE(t.FingertipPenetrates(inner, inward, 0.04, 1e-4));
  EXPECT_FALSE(t.FingertipPenetrates(inner, inward, 0.005, 1e-4));
}

TEST(ClearanceTest, LinkCapsuleAgreesWithBruteForce) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0, 1);
  int checked = 0, hits = 0;
  for (const TriangleMesh& mesh : TestMeshes()) {
    const ClearanceChecker checker(mesh);
    const MeshReport report = [&] { TriangleMesh copy = mesh; return OrientAndValidate(&copy); }();
    const double size = report.bounds.diagonal().norm();
    for (int i = 0; i < 120; ++i) {
      const Vector3d c = report.bounds.center() + 0.5 * size * Vector3d(g(rng), g(rng), g(rng));
      const Vector3d approach = Vector3d(g(rng), g(rng), g(rng)).normalized();
      const double radius = 0.004 + 0.004 * (i % 3), length = 0.05;
      const double brute = BruteSegmentDistance(mesh, c, c + length * approach);
      if (std::abs(brute - radius) < 1e-6) continue;  // on the threshold itself
      EXPECT_EQ(checker.LinkHits(c, approach, radius, length), brute < radius) << "distance " << brute;
      ++checked;
      hits += brute < radius;
    }
  }
  EXPECT_GT(checked, 400);
  EXPECT_GT(hits, 40);
}

// A link mesh collides with the object through the object's second (OBBRSS) tree, built on
// first use: it must answer as the same body given as a primitive, from several threads at
// once (the first queries race to build it).
TEST(ClearanceTest, LinkMeshAgreesWithItsPrimitive) {
  std::mt19937_64 rng(8);
  std::normal_distribution<double> g(0, 1);
  const Vector3d size(0.03, 0.012, 0.05);
  const CollisionShape primitive = CollisionShape::Box(size);
  const CollisionShape grown = CollisionShape::Box(size + Vector3d::Constant(2e-4));
  const CollisionShape shrunk = CollisionShape::Box(size - Vector3d::Constant(2e-4));
  const CollisionShape mesh_body = CollisionShape::Mesh(testing::MakeBox(size / 2));
  for (const TriangleMesh& mesh : TestMeshes()) {
    const ClearanceChecker checker(mesh);
    const MeshReport report = [&] { TriangleMesh copy = mesh; return OrientAndValidate(&copy); }();
    const double spread = 0.4 * report.bounds.diagonal().norm();
    std::vector<Eigen::Isometry3d> poses;
    for (int i = 0; i < 200; ++i) {
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.linear() = Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix();
      X.translation() = report.bounds.center() + spread * Vector3d(g(rng), g(rng), g(rng));
      poses.push_back(X);
    }
    std::vector<int> mesh_hits(poses.size());
    auto run = [&](std::size_t first) {
      for (std::size_t i = first; i < poses.size(); i += 2) {
        mesh_hits[i] = checker.BodyHits(mesh_body, poses[i]);
      }
    };
    std::thread other(run, 1);
    run(0);
    other.join();
    int checked = 0, hits = 0;
    for (std::size_t i = 0; i < poses.size(); ++i) {
      const bool hit = checker.BodyHits(primitive, poses[i]);
      if (checker.BodyHits(grown, poses[i]) != checker.BodyHits(shrunk, poses[i])) continue;  // grazing
      EXPECT_EQ(mesh_hits[i] != 0, hit) << i;
      ++checked;
      hits += hit;
    }
    EXPECT_GT(checked, 150);
    EXPECT_GT(hits, 10);
  }
}

// A mesh of 100k triangles or more is checked in parts (one tree per quarter, built in
// parallel) in float: every query must still answer as brute force over all triangles in
// double, to float's rounding at the object's size (0.07 m × 2^-24 = 4e-9 m per rounded
// coordinate), and a body that hits must be found whichever part it hits.
TEST(ClearanceTest, ALargeMeshInPartsAnswersAsBruteForce) {
  TriangleMesh torus = testing::MakeTorus(0.05, 0.02, 400, 150);  // 120 000 triangles
  OrientAndValidate(&torus);
  ASSERT_GE(torus.num_faces(), 100000);
  const ClearanceChecker checker(torus);
  const CurvatureEstimator curvature(torus);
  const double tolerance = 2e-8;  // m
  int checked = 0, penetrating = 0;
  double worst = 0;
  for (const auto& s : SampleSurfaceUniform(torus, 80, 12)) {
    const Vector3d n = curvature.At(s.p_OS).nhat;
    for (double r : {0.005, 0.02, 0.04}) {
      const double brute = BruteDistance(torus, s.p_OS + r * n);
      const double distance = checker.DistanceToSurface(s.p_OS + r * n);
      EXPECT_NEAR(distance, brute, tolerance);
      worst = std::max(worst, std::abs(distance - brute));
      if (std::abs(brute - (r - 1e-4)) < tolerance) continue;
      EXPECT_EQ(checker.FingertipPenetrates(s.p_OS, n, r, 1e-4), brute < r - 1e-4);
      ++checked;
      penetrating += brute < r - 1e-4;
    }
  }
  EXPECT_GT(worst, 1e-9);  // the trees are in float: in double every distance here is within 1e-9
  std::printf("large mesh: worst distance error %.3g m\n", worst);
  EXPECT_GT(checked, 200);
  EXPECT_GT(penetrating, 5);  // tips in the hole reach across it
  std::mt19937_64 rng(13);
  std::normal_distribution<double> g(0, 1);
  const CollisionShape box = CollisionShape::Box(Vector3d(0.03, 0.012, 0.05));
  const CollisionShape box_mesh = CollisionShape::Mesh(testing::MakeBox(Vector3d(0.015, 0.006, 0.025)));
  int hits = 0, links = 0;
  for (int i = 0; i < 60; ++i) {
    const Vector3d c = 0.05 * Vector3d(g(rng), g(rng), 0.4 * g(rng));
    const Vector3d approach = Vector3d(g(rng), g(rng), g(rng)).normalized();
    const double brute = BruteSegmentDistance(torus, c, c + 0.05 * approach);
    if (std::abs(brute - 0.006) > 1e-6) {
      EXPECT_EQ(checker.LinkHits(c, approach, 0.006, 0.05), brute < 0.006) << "distance " << brute;
      links += brute < 0.006;
    }
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix();
    X.translation() = c;
    const bool hit = checker.BodyHits(box, X);
    EXPECT_EQ(checker.BodyHits(box_mesh, X), hit) << i;
    hits += hit;
  }
  EXPECT_GT(links, 5);
  EXPECT_GT(hits, 5);
  EXPECT_LT(hits, 55);
}

TEST(ClearanceTest, SupportPlaneMatchesItsHalfSpace) {
  const SupportPlane table(Vector3d(0, 0, 1), 0.01);  // z ≤ 0.01 is the table
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  for (int i = 0; i < 500; ++i) {
    const Vector3d a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng));
    const double r = 0.002 + 0.01 * std::abs(u(rng));
    if (std::abs(a.z() - r - 0.01) > 1e-9) {
      EXPECT_EQ(table.SphereHits(a, r), a.z() - r < 0.01);
    }
    const double lowest = std::min(a.z(), b.z()) - r;
    if (std::abs(lowest - 0.01) > 1e-9) {
      EXPECT_EQ(table.CapsuleHits(a, b, r), lowest < 0.01);
    }
  }
  EXPECT_THROW(SupportPlane(Vector3d(0, 0, 2), 0.0), std::invalid_argument);
}

TEST(ClearanceTest, PosedBodiesMeetTheTableExactlyWhenAPointOfThemIsBelowIt) {
  // SupportPlane::BodyHits() answers from the body's bounding sphere when it lies wholly on one
  // side and from its lowest point otherwise; against the brute force of every posed vertex (a
  // mesh, a box, whose lowest point is a vertex), the primitives' own lowest points, and FCL's
  // collision of the body with the half-space, for bodies posed across, above and below a
  // tilted plane.
  const Vector3d nhat = Vector3d(0.2, -0.3, 1).normalized();
  const double offset = 0.004;
  const SupportPlane table(nhat, offset);
  const TriangleMesh torus = testing::MakeTorus(0.02, 0.006, 32, 12);
  const CollisionShape mesh = CollisionShape::Mesh(torus), box = CollisionShape::Box(Vector3d(0.03, 0.01, 0.02));
  const CollisionShape sphere = CollisionShape::Sphere(0.01), cylinder = CollisionShape::Cylinder(0.008, 0.04);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-1, 1);
  int hits = 0, misses = 0;
  for (int i = 0; i < 400; ++i) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
    X.translation() = Vector3d(0.05 * u(rng), 0.05 * u(rng), offset + 0.04 * u(rng));
    auto lowest_vertex = [&](const CollisionShape& body) {
      double lowest = std::numeric_limits<double>::infinity();
      for (Eigen::Index v = 0; v < body.triangles().num_vertices(); ++v)
        lowest = std::min(lowest, nhat.dot(X * Vector3d(body.triangles().V.row(v))) - offset);
      return lowest;
    };
    const Vector3d axis = X.linear().col(2);  // the cylinder's
    const double sphere_low = nhat.dot(X.translation()) - offset - 0.01;
    const double cylinder_low = nhat.dot(X.translation()) - offset - 0.02 * std::abs(nhat.dot(axis)) -
                                0.008 * std::sqrt(std::max(0.0, 1 - nhat.dot(axis) * nhat.dot(axis)));
    for (const auto& [body, low] : {std::pair<const CollisionShape*, double>{&mesh, lowest_vertex(mesh)},
                                    {&box, lowest_vertex(box)}, {&sphere, sphere_low}, {&cylinder, cylinder_low}}) {
      if (std::abs(low) < 1e-7) continue;  // on the plane: either answer
      const bool hit = table.BodyHits(*body, X);
      EXPECT_EQ(hit, low < 0) << "pose " << i << ", lowest point " << low << " m from the plane";
      const fcl::Halfspaced solid(nhat, offset);
      fcl::CollisionRequestd request;
      fcl::CollisionResultd result;
      fcl::collide(body->impl().fcl.get(), fcl::Transform3d(X.matrix()), &solid, fcl::Transform3d::Identity(), request,
                   result);
      EXPECT_EQ(hit, result.isCollision()) << "pose " << i << ": FCL's half-space, lowest point " << low << " m";
      (hit ? hits : misses) += 1;
    }
  }
  EXPECT_GT(hits, 300);
  EXPECT_GT(misses, 300);
}

}  // namespace
}  // namespace grasp::geometry
