#pragma once
/// @file
/// Principal curvatures and directions at any point of a mesh surface, from a weighted
/// polynomial fit of the surface as a height field over its local tangent plane.
///
/// The fit: vertices within a radius ρ, weighted (1 - d²/ρ²)², a bivariate polynomial of
/// degree 4 in the tangent frame of the weighted vertex normal. ρ is chosen
/// per query: as large as radius_in_edges mean edges (to average noise), but small enough
/// that ρ max|κ| ≤ max_bend (to follow the shape), from a first guess of |κ| that the vertex
/// normals give, checked against the fit. Evaluated in tests/geometry/curvature_test.cc.

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "geometry/triangle_mesh.h"
#include "geometry/point_grid.h"

namespace grasp::geometry {

/// Principal curvatures at a surface point; sign convention of the seed: convex > 0.
struct SurfaceCurvature {
  Eigen::Vector3d p_OS{Eigen::Vector3d::Zero()};  ///< the fitted surface point (m, in O).
  Eigen::Vector3d nhat{Eigen::Vector3d::UnitZ()};  ///< outward unit normal of the fit.
  double kappa1{0};  ///< larger principal curvature (1/m).
  double kappa2{0};  ///< smaller principal curvature (1/m); kappa1 ≥ kappa2.
  Eigen::Vector3d d1{Eigen::Vector3d::UnitX()};  ///< unit direction of kappa1, ⊥ nhat.
  Eigen::Vector3d d2{Eigen::Vector3d::UnitY()};  ///< nhat × d1.
  int neighbours{0};  ///< vertices the fit used.
  bool valid{false};  ///< false when the neighbourhood was too sparse to fit (isolated point).
};

struct CurvatureOptions {
  /// Fit radius (m). 0 chooses radius_in_edges × the mean edge length. A caller fitting at
  /// a fingertip's scale passes max(that, the contact patch radius).
  double radius{0.0};
  /// The default radius in mean edge lengths: the number of vertices a fit averages grows
  /// as its square, and the error that vertex noise causes falls as its cube.
  double radius_in_edges{7.0};
  /// Where the surface bends faster than this over the radius (ρ max|κ| > max_bend), the fit
  /// is repeated with ρ = max_bend / max|κ|: a height field cannot follow a neighbourhood
  /// that wraps round (a thin tube), and the bias of a polynomial grows with ρ κ.
  double max_bend{0.4};
  /// ... but never below this many mean edge lengths, so that the 15 coefficients of the
  /// fit stay well determined.
  double min_radius_in_edges{2.5};
};

/// Estimates curvature on one mesh; built once, queried many times (thread-safe queries).
class CurvatureEstimator {
 public:
  /// @param mesh  oriented outward (OrientAndValidate()); kept by reference.
  explicit CurvatureEstimator(const TriangleMesh& mesh, const CurvatureOptions& options = {});

  /// Curvature at the surface near p_OS (m, in O), typically a point on a face.
  /// @param facing  the normal of the face p_OS lies on, when known: vertices whose normals
  ///   are turned more than 90° from it belong to another sheet of the surface (the far
  ///   side of a wall thinner than the fit radius, as in a bowl) and are left out; without
  ///   it such a fit averages both sides and its normal may point inward.
  SurfaceCurvature At(const Eigen::Vector3d& p_OS, const Eigen::Vector3d* facing = nullptr) const;

  double radius() const { return radius_; }
  double mean_edge_length() const { return mean_edge_; }

 private:
  /// Vertices near a query point, with their normals and squared distances.
  struct Neighbourhood {
    std::vector<Eigen::Vector3d> points, normals;
    std::vector<double> d2;
  };
  SurfaceCurvature Fit(const Eigen::Vector3d& p_OS, const Neighbourhood& hood, double radius) const;
  /// A cheap first guess of max |κ| near p (1/m) from how the vertex normals turn.
  double EstimateLargestCurvature(const Eigen::Vector3d& p_OS, const Neighbourhood& hood, double radius) const;

  const TriangleMesh& mesh_;
  Eigen::MatrixX3d vertex_normals_;  // area-weighted, unit
  double mean_edge_{0};
  double radius_{0};
  CurvatureOptions options_;
  std::unique_ptr<PointGrid> grid_;
};

}  // namespace grasp::geometry
