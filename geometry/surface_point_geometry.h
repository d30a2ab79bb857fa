#pragma once
/// @file
/// Everything a contact needs to know about the surface at one point: where it is, which
/// way it faces, how it curves, and whether a crease is within the fingertip's reach.

#include "geometry/curvature.h"
#include "geometry/surface_query.h"

namespace grasp::geometry {

struct SurfacePointGeometry {
  SurfacePoint projection;     ///< nearest point of the mesh to the query.
  SurfaceCurvature curvature;  ///< at that point; its nhat is the outward normal.
  bool near_crease{false};     ///< a crease lies within the crease reach.
};

/// The unit normal of face f by its winding (outward once oriented).
Eigen::Vector3d FaceNormal(const TriangleMesh& mesh, Eigen::Index f);

/// Projects p onto the surface, and estimates the curvature and the crease flag there.
/// @param crease_reach  m, > 0: the reach of the crease test (the far side of a thin wall
///   within it is not a crease: SurfaceQuery::NearCrease() with the fitted normal); the
///   planner's is planner::HandModel::crease_reach().
SurfacePointGeometry DescribeSurfaceAt(const SurfaceQuery& query, const CurvatureEstimator& curvature,
                                       const Eigen::Vector3d& p, double crease_reach);

}  // namespace grasp::geometry
