#include "geometry/surface_query.h"

#include <gtest/gtest.h>

#include <random>

#include "geometry/mesh_loader.h"
#include "geometry/mesh_validation.h"
#include "tests/geometry/analytic_meshes.h"

namespace grasp::geometry {
namespace {

using Eigen::Vector3d;

// Independent formulation: the plane projection when it falls inside, else the nearest of
// the three edges.
Vector3d ReferenceClosest(const Vector3d& p, const Vector3d& a, const Vector3d& b, const Vector3d& c) {
  const Vector3d n = (b - a).cross(c - a).normalized();
  const Vector3d q = p - (p - a).dot(n) * n;
  const bool inside = (b - a).cross(q - a).dot(n) >= 0 && (c - b).cross(q - b).dot(n) >= 0 &&
                      (a - c).cross(q - c).dot(n) >= 0;
  if (inside) return q;
  Vector3d best = ClosestPointOnSegment(p, a, b);
  for (const Vector3d& e : {ClosestPointOnSegment(p, b, c), ClosestPointOnSegment(p, c, a)}) {
    if ((e - p).norm() < (best - p).norm()) best = e;
  }
  return best;
}

// The distance from p to the mesh by every face in turn.
double BruteForceDistance(const TriangleMesh& mesh, const Vector3d& p) {
  double d = 1e300;
  for (Eigen::Index f = 0; f < mesh.num_faces(); ++f)
    d = std::min(d, (ClosestPointOnTriangle(p, mesh.Corner(f, 0), mesh.Corner(f, 1), mesh.Corner(f, 2)) - p).norm());
  return d;
}

TEST(SurfaceQueryTest, ClosestPointOnTriangleMatchesAnIndependentFormulation) {
  std::mt19937_64 rng(1);
  std::normal_distribution<double> g(0, 1);
  for (int i = 0; i < 20000; ++i) {
    const Vector3d a(g(rng), g(rng), g(rng)), b(g(rng), g(rng), g(rng)), c(g(rng), g(rng), g(rng));
    const Vector3d p = 2 * Vector3d(g(rng), g(rng), g(rng));
    EXPECT_NEAR((ClosestPointOnTriangle(p, a, b, c) - p).norm(), (ReferenceClosest(p, a, b, c) - p).norm(), 1e-9);
  }
}

TEST(SurfaceQueryTest, ProjectionIsTheBruteForceNearestPoint) {
  std::mt19937_64 rng(2);
  std::normal_distribution<double> g(0, 1);
  for (TriangleMesh mesh : {testing::MakeIcosphere(0.05, 4), testing::MakeBox(Vector3d(0.1, 0.02, 0.05)),
                            testing::MakeTorus(0.05, 0.02, 60, 30)}) {
    OrientAndValidate(&mesh);
    const SurfaceQuery query(mesh);
    for (int i = 0; i < 300; ++i) {
      const Vector3d p = (i % 3 == 0 ? 0.3 : 0.06) * Vector3d(g(rng), g(rng), g(rng));
      const double brute = BruteForceDistance(mesh, p);
      const SurfacePoint s = query.Project(p);
      EXPECT_EQ(s.distance, brute);
      EXPECT_NEAR((s.p_OS - p).norm(), s.distance, 1e-15);
    }
  }
}

// AnyFaceWithin against the brute-force nearest distance: points near the surface (within a
// few tolerances of it, where the answer changes) and far from it.
TEST(SurfaceQueryTest, AnyFaceWithinAgreesWithTheBruteForceDistance) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0, 1);
  for (TriangleMesh mesh : {testing::MakeIcosphere(0.05, 3), testing::MakeBox(Vector3d(0.1, 0.02, 0.05))}) {
    OrientAndValidate(&mesh);
    const SurfaceQuery query(mesh);
    int inside = 0, outside = 0;
    for (int i = 0; i < 2000; ++i) {
      const Eigen::Index f0 = static_cast<Eigen::Index>(rng() % static_cast<std::uint64_t>(mesh.num_faces()));
      const Vector3d p = (mesh.Corner(f0, 0) + mesh.Corner(f0, 1) + mesh.Corner(f0, 2)) / 3 +
                         (i % 4 == 0 ? 0.05 : 0.001) * Vector3d(g(rng), g(rng), g(rng));
      const double brute = BruteForceDistance(mesh, p);
      const double radius = 5e-4;
      EXPECT_EQ(query.AnyFaceWithin(p, radius), brute <= radius) << "distance " << brute;
      (brute <= radius ? inside : outside)++;
    }
    EXPECT_GT(inside, 100);  // both answers are exercised
    EXPECT_GT(outside, 100);
  }
  // A query far from a tiny mesh (cells of about 1e-151 m, the cell index clamped before its
  // cast to int): no face.
  TriangleMesh tiny = testing::MakeIcosphere(0.05, 1);
  tiny.V *= 1e-150;
  const SurfaceQuery query(tiny);
  EXPECT_FALSE(query.AnyFaceWithin(Vector3d(1, -2, 3), 5e-4));
  EXPECT_TRUE(query.AnyFaceWithin(Vector3d::Zero(), 5e-4));
}

TEST(SurfaceQueryTest, CreasesAreFoundAtFingertipScale) {
  // Case: a box: its edges are creases, the middle of a face is not.
  TriangleMesh box = testing::MakeBox(Vector3d(1, 1, 1));
  OrientAndValidate(&box);
  const SurfaceQuery q(box);
  EXPECT_FALSE(q.NearCrease(Vector3d(0, 0, 1), 0.99));  // only the top face is within reach
  EXPECT_TRUE(q.NearCrease(Vector3d(0, 0, 1), 1.01));   // the sides are too
  EXPECT_TRUE(q.NearCrease(Vector3d(0.9, 0.2, 1), 0.15));

  // Case: smooth shapes have none while the fingertip is small against the radius of
  // curvature: a 40 mm sphere and the saddle of a torus (r = 20 mm) under a 10 mm tip.
  TriangleMesh sphere = testing::MakeCubeSphere(58);
  sphere.V *= 0.04;
  OrientAndValidate(&sphere);
  TriangleMesh torus = testing::MakeTorus(0.05, 0.02, 200, 100);
  OrientAndValidate(&torus);
  const SurfaceQuery s(sphere), t(torus);
  std::mt19937_64 rng(3);
  for (int i = 0; i < 200; ++i) {
    EXPECT_FALSE(s.NearCrease(sphere.V.row(rng() % sphere.num_vertices()).transpose(), 0.01));
    EXPECT_FALSE(t.NearCrease(torus.V.row(rng() % torus.num_vertices()).transpose(), 0.01));
  }

  // Case: an open tube: its open ends are boundaries, which count as creases.
  TriangleMesh tube = testing::MakeTube(0.03, 0.12, 100, 50);
  OrientAndValidate(&tube);
  const SurfaceQuery u(tube);
  EXPECT_TRUE(u.NearCrease(Vector3d(0.03, 0, 0.059), 0.005));
  EXPECT_FALSE(u.NearCrease(Vector3d(0.03, 0, 0.0), 0.005));
}

TEST(SurfaceQueryTest, RealScansHaveCreasesAtRimsAndEdgesOnly) {
  const std::string dir = GRASP_SHARED_MESHES;
  // Case: the soup can: the rims are creases, the middle of its side is not.
  auto can = LoadMesh(dir + "/ycb_005_tomato_soup_can.obj");
  const MeshReport r = OrientAndValidate(&can.mesh);
  const SurfaceQuery c(can.mesh);
  int near_side = 0, near_rim = 0, side = 0, rim = 0;
  for (Eigen::Index v = 0; v < can.mesh.num_vertices(); v += 3) {
    const Vector3d p = can.mesh.V.row(v).transpose();
    const double z = (p.z() - r.bounds.min().z()) / r.bounds.sizes().z();
    if (z > 0.3 && z < 0.7) { ++side; near_side += c.NearCrease(p, 0.005); }
    if (z > 0.99) { ++rim; near_rim += c.NearCrease(p, 0.005); }
  }
  EXPECT_EQ(near_side, 0) << "of " << side;
  EXPECT_GT(near_rim, rim / 4) << "of " << rim;
  // Case: the cracker box: the middle of its large faces is not near a crease, its
  // corners are.
  auto box = LoadMesh(dir + "/ycb_003_cracker_box.obj");
  const MeshReport b = OrientAndValidate(&box.mesh);
  const SurfaceQuery q(box.mesh);
  EXPECT_TRUE(q.NearCrease(q.Project(b.bounds.corner(Eigen::AlignedBox3d::TopRightCeil)).p_OS, 0.01));
  const Vector3d centre = b.bounds.center();
  const Vector3d face_centre = q.Project(Vector3d(centre.x(), centre.y(), b.bounds.max().z() + 0.05)).p_OS;
  EXPECT_FALSE(q.NearCrease(face_centre, 0.01));
}

}  // namespace
}  // namespace grasp::geometry
