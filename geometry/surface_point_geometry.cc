#include "geometry/surface_point_geometry.h"

namespace grasp::geometry {

SurfacePointGeometry DescribeSurfaceAt(const SurfaceQuery& query, const CurvatureEstimator& curvature,
                                       const Eigen::Vector3d& p, double fingertip_radius) {
  SurfacePointGeometry g;
  g.projection = query.Project(p);
  g.curvature = curvature.At(g.projection.p_OS);
  g.near_crease = query.NearCrease(g.projection.p_OS, fingertip_radius);
  return g;
}

}  // namespace grasp::geometry
