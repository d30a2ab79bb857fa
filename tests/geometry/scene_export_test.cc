// The scene's own meshes: arrows (contact normals and forces) and the table slab.
#include "geometry/scene_export.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

namespace grasp::geometry {
namespace {

TEST(SceneExportTest, AnArrowRunsFromItsTailToItsHeadWithinTwiceItsRadius) {
  const Eigen::Vector3d tail(0.01, -0.02, 0.03), head(0.04, 0.02, 0.03);
  const double radius = 0.001;
  const TriangleMesh arrow = MakeArrowMesh(tail, head, radius);
  ASSERT_GT(arrow.num_faces(), 0);
  const Eigen::Vector3d axis = (head - tail).normalized();
  double lo = 1, hi = -1, widest = 0;
  for (Eigen::Index v = 0; v < arrow.num_vertices(); ++v) {
    const Eigen::Vector3d d = Eigen::Vector3d(arrow.V.row(v)) - tail;
    lo = std::min(lo, d.dot(axis));
    hi = std::max(hi, d.dot(axis));
    widest = std::max(widest, (d - d.dot(axis) * axis).norm());
  }
  EXPECT_NEAR(lo, 0, 1e-12);
  EXPECT_NEAR(hi, (head - tail).norm(), 1e-12);  // the apex is the head
  EXPECT_NEAR(widest, 2 * radius, 1e-12);        // the cone's base
  EXPECT_EQ(MakeArrowMesh(tail, tail, radius).num_faces(), 0);  // no length, no arrow
}

TEST(SceneExportTest, TheTableSlabLiesUnderItsPlaneAroundTheObject) {
  const Eigen::Vector3d n = Eigen::Vector3d(0, 1, 1).normalized(), centre(0.1, 0.2, 0.3);
  const double offset = 0.05, half = 0.2;
  const TriangleMesh slab = MakeTableMesh(n, offset, centre, half);
  ASSERT_EQ(slab.num_vertices(), 8);
  ASSERT_EQ(slab.num_faces(), 12);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (Eigen::Index v = 0; v < 8; ++v) {
    const Eigen::Vector3d p = slab.V.row(v);
    EXPECT_LE(n.dot(p), offset + 1e-12);          // nothing above the plane
    EXPECT_GE(n.dot(p), offset - 0.02 * half - 1e-12);
    mean += p / 8;
  }
  // Centred under the object: at the centre's projection, half its thickness down.
  EXPECT_NEAR((mean - (centre + (offset - n.dot(centre) - 0.01 * half) * n)).norm(), 0, 1e-12);
  // The top face (the first two triangles) faces up, along n.
  const Eigen::Vector3d a = slab.V.row(slab.F(0, 0)), b = slab.V.row(slab.F(0, 1)), c = slab.V.row(slab.F(0, 2));
  EXPECT_GT((b - a).cross(c - a).dot(n), 0);
}

TEST(SceneExportTest, AnInvalidUnitIsRefused) {
  EXPECT_THROW(ExportGraspScene(MakeTableMesh(Eigen::Vector3d::UnitZ(), 0, Eigen::Vector3d::Zero(), 1), {}, "glb2", {}, 0),
               std::invalid_argument);
}

}  // namespace
}  // namespace grasp::geometry
