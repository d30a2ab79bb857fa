#include "geometry/mesh_validation.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include "geometry/radix_sort.h"
#include "tests/geometry/analytic_meshes.h"

namespace grasp::geometry {
namespace {

using Eigen::Vector3d;
using ::testing::Contains;
using ::testing::HasSubstr;
using testing::MakeBox;

/// Every face's normal points away from `inside`.
bool AllFacesOutward(const TriangleMesh& m, const Vector3d& inside) {
  for (Eigen::Index f = 0; f < m.num_faces(); ++f) {
    const Vector3d a = m.Corner(f, 0), b = m.Corner(f, 1), c = m.Corner(f, 2);
    if ((b - a).cross(c - a).dot((a + b + c) / 3 - inside) <= 0) return false;
  }
  return true;
}

TEST(RadixSortTest, SortsStablyByKeysOfEveryWidthAsAStableComparisonSortDoes) {
  // (key, position) pairs with few distinct keys (so equal keys are common and stability
  // shows) and keys of 1 to 64 bits (one pass, a partial last pass, six passes).
  std::mt19937_64 rng(3);
  for (const int bits : {1, 11, 12, 26, 33, 64}) {
    std::vector<std::pair<std::uint64_t, int>> items;
    std::vector<std::uint64_t> distinct(300);
    for (std::uint64_t& k : distinct) k = bits == 64 ? rng() : rng() & ((std::uint64_t{1} << bits) - 1);
    for (int i = 0; i < 5000; ++i) items.emplace_back(distinct[rng() % distinct.size()], i);
    std::vector<std::pair<std::uint64_t, int>> expected = items;
    std::stable_sort(expected.begin(), expected.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    RadixSortBy(&items, bits, [](const std::pair<std::uint64_t, int>& item) { return item.first; });
    EXPECT_EQ(items, expected) << bits << " bits";
  }
  std::vector<std::uint64_t> none;
  RadixSortBy(&none, 20, [](std::uint64_t k) { return k; });
  EXPECT_TRUE(none.empty());
  EXPECT_EQ(BitsFor(0), 1);
  EXPECT_EQ(BitsFor(1), 1);
  EXPECT_EQ(BitsFor(2), 2);
  EXPECT_EQ(BitsFor(4095), 12);
  EXPECT_EQ(BitsFor(4096), 13);
  EXPECT_EQ(BitsFor(~std::uint64_t{0}), 64);
}

TEST(MeshValidationTest, BoxMassPropertiesAreExactUnderARigidMotion) {
  TriangleMesh m = MakeBox(Vector3d(0.05, 0.1, 0.15));
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Vector3d t(1.0, -2.0, 3.0);
  for (Eigen::Index v = 0; v < m.num_vertices(); ++v) m.V.row(v) = (R * m.V.row(v).transpose() + t).transpose();
  const MeshReport r = OrientAndValidate(&m);
  ASSERT_TRUE(r.mass.has_value());
  const double a = 0.1, b = 0.2, c = 0.3, V = a * b * c;
  EXPECT_NEAR(r.mass->volume, V, 1e-15);
  EXPECT_LT((r.mass->centroid - t).norm(), 1e-14);
  const Eigen::Matrix3d I_box = Eigen::Vector3d(b * b + c * c, a * a + c * c, a * a + b * b).asDiagonal() * (V / 12);
  EXPECT_LT((r.mass->inertia_per_density - R * I_box * R.transpose()).norm(), 1e-12 * I_box.norm());
  EXPECT_NEAR(r.surface_area, 2 * (a * b + b * c + a * c), 1e-14);
  EXPECT_TRUE(r.watertight);
  EXPECT_EQ(r.components, 1);
  EXPECT_EQ(r.faces_flipped, 0);
  EXPECT_EQ(r.components_turned_outward, 0);
  EXPECT_TRUE(r.warnings.empty());
}

TEST(MeshValidationTest, SphereAndTorusVolumesConverge) {
  // Case: an icosphere (inscribed polyhedron, 20480 faces) approaches 4/3 π r³ and 8/15 π r⁵.
  TriangleMesh sphere = testing::MakeIcosphere(0.04, 5);
  const MeshReport s = OrientAndValidate(&sphere);
  ASSERT_TRUE(s.mass.has_value());
  const double r = 0.04;
  EXPECT_NEAR(s.mass->volume / (4.0 / 3 * M_PI * r * r * r), 1.0, 2e-3);
  EXPECT_NEAR(s.mass->inertia_per_density(0, 0) / (8.0 / 15 * M_PI * std::pow(r, 5)), 1.0, 4e-3);
  EXPECT_LT(s.mass->centroid.norm(), 1e-15);
  // Case: a torus, genus 1: one watertight component of volume 2 π² R r².
  TriangleMesh torus = testing::MakeTorus(0.05, 0.02, 200, 100);
  const MeshReport t = OrientAndValidate(&torus);
  EXPECT_TRUE(t.watertight);
  EXPECT_EQ(t.components, 1);
  EXPECT_NEAR(t.mass->volume / (2 * M_PI * M_PI * 0.05 * 0.02 * 0.02), 1.0, 2e-3);
}

TEST(MeshValidationTest, InconsistentWindingIsMadeConsistentAndOutward) {
  for (const std::vector<int>& flipped : {std::vector<int>{0}, std::vector<int>{0, 3, 7, 8},
                                          std::vector<int>{1, 2, 5, 6, 9, 10, 11}}) {
    TriangleMesh m = MakeBox(Vector3d(1, 2, 3));
    for (int f : flipped) std::swap(m.F(f, 1), m.F(f, 2));
    const MeshReport r = OrientAndValidate(&m);
    EXPECT_TRUE(AllFacesOutward(m, Vector3d::Zero()));
    EXPECT_NEAR(r.mass->volume, 48.0, 1e-12);
    EXPECT_GT(r.faces_flipped + r.components_turned_outward, 0);
    EXPECT_FALSE(r.warnings.empty());
  }
}

TEST(MeshValidationTest, InsideOutMeshIsTurnedOutward) {
  TriangleMesh m = MakeBox(Vector3d(1, 1, 1));
  m.F.col(1).swap(m.F.col(2));
  const MeshReport r = OrientAndValidate(&m);
  EXPECT_EQ(r.faces_flipped, 0);
  EXPECT_EQ(r.components_turned_outward, 1);
  EXPECT_TRUE(AllFacesOutward(m, Vector3d::Zero()));
  EXPECT_THAT(r.warnings, Contains(HasSubstr("inside out")));
}

TEST(MeshValidationTest, OpenMeshUsesTheAreaWeightedCentroidAndWarns) {
  TriangleMesh m = MakeBox(Vector3d(1, 1, 1));
  TriangleMesh open;
  open.V = m.V;
  open.F = m.F.bottomRows(11);  // the z- face loses one triangle
  const MeshReport r = OrientAndValidate(&open);
  EXPECT_EQ(r.boundary_edges, 3);
  EXPECT_FALSE(r.watertight);
  EXPECT_FALSE(r.mass.has_value());
  EXPECT_FALSE(r.centroid_is_volumetric);
  EXPECT_NEAR(r.surface_area, 22.0, 1e-12);
  // The missing triangle (area 2) was at z = -1: the area centroid moves up.
  EXPECT_GT(r.centroid.z(), 0.0);
  EXPECT_THAT(r.warnings, Contains(HasSubstr("open mesh: 3 boundary edges")));
}

TEST(MeshValidationTest, ClosedSheetWithoutVolumeHasAFiniteSurfaceCentroid) {
  // A triangle and its reverse: every edge has two faces (watertight), but no volume, so
  // the volume centroid would be 0/0 (found by fuzz_mesh_import).
  TriangleMesh sheet;
  sheet.V.resize(3, 3);
  sheet.V << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  sheet.F.resize(2, 3);
  sheet.F << 0, 1, 2, 0, 2, 1;
  const MeshReport r = OrientAndValidate(&sheet);
  EXPECT_TRUE(r.watertight);
  EXPECT_FALSE(r.mass.has_value());
  EXPECT_FALSE(r.centroid_is_volumetric);
  EXPECT_TRUE(r.centroid.allFinite());
  EXPECT_NEAR((r.centroid - Vector3d(1.0 / 3, 1.0 / 3, 0)).norm(), 0.0, 1e-12);
  EXPECT_THAT(r.warnings, Contains(HasSubstr("encloses no volume")));
}

TEST(MeshValidationTest, NonManifoldEdgesComponentsAndNonOrientableSurfacesAreReported) {
  // Case: a fin on a box edge: three faces on one edge.
  TriangleMesh box = MakeBox(Vector3d(1, 1, 1));
  TriangleMesh fin;
  fin.V.resize(9, 3);
  fin.V << box.V, Eigen::RowVector3d(-3, -3, -1);
  fin.F.resize(13, 3);
  fin.F << box.F, Eigen::RowVector3i(0, 1, 8);  // edge 0-1 now has three faces
  const MeshReport a = OrientAndValidate(&fin);
  EXPECT_EQ(a.non_manifold_edges, 1);
  EXPECT_FALSE(a.watertight);
  EXPECT_THAT(a.warnings, Contains(HasSubstr("non-manifold")));

  // Case: two separate boxes.
  TriangleMesh two = testing::Append(MakeBox(Vector3d(1, 1, 1)), MakeBox(Vector3d(1, 1, 1)), Vector3d(5, 0, 0));
  const MeshReport b = OrientAndValidate(&two);
  EXPECT_EQ(b.components, 2);
  EXPECT_NEAR(b.mass->volume, 16.0, 1e-12);
  EXPECT_NEAR(b.mass->centroid.x(), 2.5, 1e-12);

  // Case: a Möbius strip has no consistent winding.
  TriangleMesh strip = testing::MakeMoebiusStrip(40);
  const MeshReport c = OrientAndValidate(&strip);
  EXPECT_FALSE(c.orientable);
  EXPECT_EQ(c.boundary_edges, 80);
  EXPECT_THAT(c.warnings, Contains(HasSubstr("not orientable")));
}

}  // namespace
}  // namespace grasp::geometry
