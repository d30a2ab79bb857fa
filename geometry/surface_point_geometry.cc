#include "geometry/surface_point_geometry.h"

namespace grasp::geometry {

Eigen::Vector3d FaceNormal(const TriangleMesh& mesh, Eigen::Index f) {
  const Eigen::Vector3d a = mesh.Corner(f, 0);
  return (mesh.Corner(f, 1) - a).cross(mesh.Corner(f, 2) - a).normalized();
}

SurfacePointGeometry DescribeSurfaceAt(const SurfaceQuery& query, const CurvatureEstimator& curvature,
                                       const Eigen::Vector3d& p, double crease_reach) {
  SurfacePointGeometry g;
  g.projection = query.Project(p);
  const Eigen::Vector3d facing = FaceNormal(query.mesh(), g.projection.face);
  g.curvature = curvature.At(g.projection.p_OS, &facing);
  g.near_crease = query.NearCrease(g.projection.p_OS, crease_reach, &g.curvature.nhat);
  return g;
}

}  // namespace grasp::geometry
