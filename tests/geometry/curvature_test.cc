// Accuracy of CurvatureEstimator on analytic meshes at random surface points (not vertices),
// against the exact curvature of each shape's implicit function at the query point.
#include "geometry/curvature.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <functional>
#include <random>

#include "geometry/mesh_loader.h"
#include "geometry/mesh_validation.h"
#include "tests/geometry/analytic_meshes.h"

namespace grasp::geometry {
namespace {

using Eigen::Vector3d;
using Implicit = std::function<double(const Vector3d&)>;  // < 0 inside, > 0 outside

struct Exact {
  Vector3d point, normal, d1;
  double k1, k2;
};

/// Projects x onto F = 0 along the gradient, and takes the curvature there: the eigenvalues
/// of P ∇²F P / |∇F| on the tangent plane (outward normal ∇F/|∇F|, convex > 0).
Exact ExactCurvature(const Implicit& F, Vector3d x, double size) {
  const double h = 1e-4 * size;
  auto grad = [&](const Vector3d& p) {
    Vector3d g;
    for (int i = 0; i < 3; ++i) {
      Vector3d e = Vector3d::Zero();
      e[i] = h;
      g[i] = (F(p + e) - F(p - e)) / (2 * h);
    }
    return g;
  };
  for (int it = 0; it < 5; ++it) {
    const Vector3d g = grad(x);
    x -= F(x) * g / g.squaredNorm();
  }
  Eigen::Matrix3d H;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      Vector3d ei = Vector3d::Zero(), ej = Vector3d::Zero();
      ei[i] = h;
      ej[j] = h;
      H(i, j) = (F(x + ei + ej) - F(x + ei - ej) - F(x - ei + ej) + F(x - ei - ej)) / (4 * h * h);
    }
  }
  const Vector3d g = grad(x);
  const Vector3d n = g.normalized();
  const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - n * n.transpose();
  const Eigen::Matrix3d S = P * H * P / g.norm();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(0.5 * (S + S.transpose()));
  // Drop the eigenvector along n (eigenvalue 0).
  int drop = 0;
  for (int i = 1; i < 3; ++i) {
    if (std::abs(es.eigenvectors().col(i).dot(n)) > std::abs(es.eigenvectors().col(drop).dot(n))) drop = i;
  }
  std::vector<int> keep;
  for (int i = 0; i < 3; ++i) if (i != drop) keep.push_back(i);
  const int i1 = es.eigenvalues()[keep[0]] >= es.eigenvalues()[keep[1]] ? keep[0] : keep[1];
  const int i2 = i1 == keep[0] ? keep[1] : keep[0];
  return {x, n, es.eigenvectors().col(i1), es.eigenvalues()[i1], es.eigenvalues()[i2]};
}

double Quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1) + 0.5))];
}

struct Shape {
  const char* name;
  TriangleMesh mesh;
  Implicit F;
  std::function<bool(const Vector3d&)> usable;  // e.g. away from a tube's open ends
};

struct Accuracy {
  double k_median, k_p95, angle_median_deg;
  int directions;
  double normal_median_deg;
};

Accuracy Measure(Shape shape, int queries, std::uint64_t seed) {
  const MeshReport report = OrientAndValidate(&shape.mesh);
  const double diagonal = report.bounds.diagonal().norm();
  const CurvatureEstimator estimator(shape.mesh);
  std::mt19937_64 rng(seed);
  std::vector<double> area(shape.mesh.num_faces());
  for (Eigen::Index f = 0; f < shape.mesh.num_faces(); ++f) {
    area[f] = (shape.mesh.Corner(f, 1) - shape.mesh.Corner(f, 0)).cross(shape.mesh.Corner(f, 2) - shape.mesh.Corner(f, 0)).norm();
  }
  std::discrete_distribution<Eigen::Index> pick(area.begin(), area.end());
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<double> errors, angles, normal_errors;
  while (static_cast<int>(errors.size()) < 2 * queries) {
    const Eigen::Index f = pick(rng);
    double a = unit(rng), b = unit(rng);
    if (a + b > 1) { a = 1 - a; b = 1 - b; }
    const Vector3d q = shape.mesh.Corner(f, 0) + a * (shape.mesh.Corner(f, 1) - shape.mesh.Corner(f, 0)) +
                       b * (shape.mesh.Corner(f, 2) - shape.mesh.Corner(f, 0));
    if (!shape.usable(q)) continue;
    const SurfaceCurvature c = estimator.At(q);
    EXPECT_TRUE(c.valid);
    const Exact e = ExactCurvature(shape.F, q, diagonal);
    const double floor = 1.0 / diagonal;
    errors.push_back(std::abs(c.kappa1 - e.k1) / std::max(std::abs(e.k1), floor));
    errors.push_back(std::abs(c.kappa2 - e.k2) / std::max(std::abs(e.k2), floor));
    normal_errors.push_back(std::acos(std::min(1.0, c.nhat.dot(e.normal))) * 180 / M_PI);
    if (std::abs(e.k1 - e.k2) > 0.1 * std::abs(e.k1)) {
      angles.push_back(std::acos(std::min(1.0, std::abs(c.d1.dot(e.d1)))) * 180 / M_PI);
    }
  }
  Accuracy acc{Quantile(errors, 0.5), Quantile(errors, 0.95), angles.empty() ? 0 : Quantile(angles, 0.5),
               static_cast<int>(angles.size()), Quantile(normal_errors, 0.5)};
  std::printf("[ figures  ] %-22s %6ld faces  k median %.3f%%  p95 %.3f%%  direction median %.3f deg (%d)  "
              "normal median %.4f deg\n",
              shape.name, static_cast<long>(shape.mesh.num_faces()), 100 * acc.k_median, 100 * acc.k_p95,
              acc.angle_median_deg, acc.directions, acc.normal_median_deg);
  EXPECT_LE(acc.normal_median_deg, 0.5);  // the normal a fingertip feels, not a facet's
  if (acc.directions > 0) {
    EXPECT_LE(acc.angle_median_deg, 1.0);  // principal direction, where |k1 - k2| > 0.1 |k1|
  }
  return acc;
}

TriangleMesh Scaled(TriangleMesh m, const Vector3d& s) {
  m.V = m.V * s.asDiagonal();
  return m;
}

const Vector3d kAxes(0.05, 0.035, 0.025);  // ellipsoid semi-axes (m)

Shape Ellipsoid(int n) {
  return {"ellipsoid", Scaled(testing::MakeCubeSphere(n), kAxes),
          [](const Vector3d& p) { return p.cwiseQuotient(kAxes).squaredNorm() - 1.0; },
          [](const Vector3d&) { return true; }};
}

std::vector<Shape> CleanShapes(bool fine) {
  const int n = fine ? 58 : 20;                 // cube-sphere: 40368 or 4800 faces
  const int around = fine ? 200 : 70, along = fine ? 100 : 36;  // 40000 or 5040 faces
  return {
      {"sphere", Scaled(testing::MakeCubeSphere(n), Vector3d::Constant(0.04)),
       [](const Vector3d& p) { return p.squaredNorm() - 0.04 * 0.04; }, [](const Vector3d&) { return true; }},
      {"cylinder", testing::MakeTube(0.03, 0.12, around, along),
       [](const Vector3d& p) { return p.head<2>().squaredNorm() - 0.03 * 0.03; },
       [](const Vector3d& p) { return std::abs(p.z()) < 0.03; }},
      Ellipsoid(n),
      {"torus", testing::MakeTorus(0.05, 0.02, around, along),
       [](const Vector3d& p) {
         const double rho = p.head<2>().norm() - 0.05;
         return rho * rho + p.z() * p.z() - 0.02 * 0.02;
       },
       [](const Vector3d&) { return true; }},
  };
}

TEST(CurvatureTest, CleanMeshesOf40kTrianglesMeetTheTargets) {
  for (Shape& shape : CleanShapes(/*fine=*/true)) {
    SCOPED_TRACE(shape.name);
    const Accuracy a = Measure(shape, 400, 1);
    EXPECT_LE(a.k_median, 0.005);
    EXPECT_LE(a.k_p95, 0.02);
  }
}

TEST(CurvatureTest, CleanMeshesOf5kTrianglesMeetTheTargets) {
  for (Shape& shape : CleanShapes(/*fine=*/false)) {
    SCOPED_TRACE(shape.name);
    const Accuracy a = Measure(shape, 400, 2);
    EXPECT_LE(a.k_median, 0.02);
    EXPECT_LE(a.k_p95, 0.06);
  }
}

TEST(CurvatureTest, NoisyEllipsoidMeetsTheTargets) {
  // Vertex noise along the normal, σ = 0.5% of the mean edge length.
  Shape shape = Ellipsoid(58);
  shape.name = "noisy ellipsoid";
  TriangleMesh& m = shape.mesh;
  OrientAndValidate(&m);
  double edges = 0;
  for (Eigen::Index f = 0; f < m.num_faces(); ++f) edges += (m.Corner(f, 1) - m.Corner(f, 0)).norm();
  const double sigma = 0.005 * edges / static_cast<double>(m.num_faces());
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, sigma);
  for (Eigen::Index v = 0; v < m.num_vertices(); ++v) {
    const Vector3d p = m.V.row(v).transpose();
    const Vector3d n = p.cwiseQuotient(kAxes.cwiseProduct(kAxes)).normalized();  // ∇F direction
    m.V.row(v) = (p + noise(rng) * n).transpose();
  }
  const Accuracy a = Measure(shape, 400, 4);
  EXPECT_LE(a.k_median, 0.02);
  EXPECT_LE(a.k_p95, 0.08);
}

}  // namespace
}  // namespace grasp::geometry

namespace grasp::geometry {
namespace {

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

TEST(CurvatureTest, RealScansOfACanAndABallHaveTheirRadii) {
  const std::string dir = GRASP_SHARED_MESHES;
  // Case: the tomato soup can's side: k1 = 1/r around it, k2 = 0 along it.
  {
    auto loaded = grasp::geometry::LoadMesh(dir + "/ycb_005_tomato_soup_can.obj");
    const MeshReport r = OrientAndValidate(&loaded.mesh);
    const double radius = 0.25 * (r.bounds.sizes().x() + r.bounds.sizes().y());
    const CurvatureEstimator estimator(loaded.mesh);
    std::vector<double> k1, k2;
    for (Eigen::Index v = 0; v < loaded.mesh.num_vertices(); v += 7) {
      const Vector3d p = loaded.mesh.V.row(v).transpose();
      const double z = (p.z() - r.bounds.min().z()) / r.bounds.sizes().z();
      if (z < 0.3 || z > 0.7) continue;  // away from the rims and lids
      const SurfaceCurvature c = estimator.At(p);
      if (std::abs(c.nhat.z()) > 0.1) continue;
      k1.push_back(c.kappa1);
      k2.push_back(c.kappa2);
    }
    ASSERT_GT(k1.size(), 100u);
    EXPECT_NEAR(Median(k1) * radius, 1.0, 0.05);
    EXPECT_LT(std::abs(Median(k2)) * radius, 0.05);
  }
  // Case: the tennis ball: mean curvature 1/r. Its seams and felt split k1 and k2 by
  // about ±20% at the fit's scale (measured: 1.21/r and 0.76/r), so only their mean is
  // held to the sphere's, and both must be convex.
  {
    auto loaded = grasp::geometry::LoadMesh(dir + "/ycb_056_tennis_ball.obj");
    const MeshReport r = OrientAndValidate(&loaded.mesh);
    const double radius = r.bounds.sizes().mean() / 2;
    const CurvatureEstimator estimator(loaded.mesh);
    std::vector<double> k1, k2;
    for (Eigen::Index v = 0; v < loaded.mesh.num_vertices(); v += 13) {
      const SurfaceCurvature c = estimator.At(loaded.mesh.V.row(v).transpose());
      k1.push_back(c.kappa1);
      k2.push_back(c.kappa2);
    }
    std::vector<double> mean(k1.size());
    for (std::size_t i = 0; i < k1.size(); ++i) mean[i] = 0.5 * (k1[i] + k2[i]);
    EXPECT_NEAR(Median(mean) * radius, 1.0, 0.05);
    EXPECT_GT(Median(k2) * radius, 0.5);
  }
}

TEST(CurvatureTest, DegenerateFitsAreInvalidNotUncomputed) {
  // Case: the fuzz findings of issue 19, coarse spheres of 15 and 51 vertices (with bytes
  // garbled) on which the 15-coefficient fits are singular. The shape operator's
  // decomposition failed there and its eigenvectors were read uncomputed (an Eigen
  // assertion with NDEBUG off). Each fit must now be invalid, or valid with finite
  // curvatures and an orthonormal frame.
  int points = 0, valid = 0;
  for (const char* name : {"finding-curvature-eigenvectors-1.bin", "finding-curvature-eigenvectors-2.bin"}) {
    SCOPED_TRACE(name);
    std::ifstream in(std::string(GRASP_SOURCE_DIR) + "/tests/fuzz/corpus/mesh_import/" + name, std::ios::binary);
    ASSERT_TRUE(in) << name;
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    // Byte 0 is the fuzzer's hint. Read by assimp (no hint: its own detection), as when they
    // were found: the OBJ reader refuses their garbled coordinates.
    LoadedMesh loaded = LoadMeshFromMemory(bytes.data() + 1, bytes.size() - 1, "", name);
    TriangleMesh& mesh = loaded.mesh;
    OrientAndValidate(&mesh);
    const CurvatureEstimator curvature(mesh);
    for (Eigen::Index v = 0; v < mesh.num_vertices(); ++v) {
      const SurfaceCurvature c = curvature.At(mesh.V.row(v).transpose());
      ++points;
      if (!c.valid) continue;
      ++valid;
      EXPECT_TRUE(std::isfinite(c.kappa1) && std::isfinite(c.kappa2));
      EXPECT_GE(c.kappa1, c.kappa2);
      EXPECT_NEAR(c.nhat.norm(), 1.0, 1e-12);
      EXPECT_NEAR(c.d1.norm(), 1.0, 1e-12);
      EXPECT_NEAR(c.d1.dot(c.nhat), 0.0, 1e-12);
      EXPECT_LT((c.d2 - c.nhat.cross(c.d1)).norm(), 1e-12);
    }
  }
  EXPECT_EQ(points, 15 + 51);
  EXPECT_EQ(valid, 0);  // too few independent vertices for any fit on either
}

}  // namespace
}  // namespace grasp::geometry
