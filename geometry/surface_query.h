#pragma once
/// @file
/// Point queries on a mesh surface: the nearest surface point, and creases nearby.

#include <Eigen/Core>
#include <memory>
#include <unordered_map>
#include <vector>

#include "geometry/triangle_mesh.h"
#include "geometry/point_grid.h"

namespace grasp::geometry {

/// The closest point to p on triangle (a, b, c) (Ericson, Real-Time Collision Detection §5.1.5).
Eigen::Vector3d ClosestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c);

/// The closest point to p on the segment [a, b].
Eigen::Vector3d ClosestPointOnSegment(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b);

/// The crease test at fingertip scale (NearCrease()): the faces within the fingertip radius
/// of a point are split into two groups by their normals (area-weighted 2-means on the
/// sphere); the point is near a crease when each group holds at least kCreaseMinShare of
/// the area and their mean normals differ by more than kCreaseAngleDeg. A box edge or a
/// can's rim gives two groups about 90° apart. A smooth patch whose normals fill a cone of
/// half-angle α separates by only about 0.85 α, so it stays clear of the threshold until
/// the fingertip is nearly as large as the surface's radius of curvature, where the
/// curvature model of the contact fails too. Area weights keep the slivers of decimated
/// scans, whose single-edge dihedral angles often exceed 60°, from counting.
inline constexpr double kCreaseAngleDeg = 45.0;
inline constexpr double kCreaseMinShare = 0.15;
/// Faces turned further than this from the normal at the query point are another sheet of
/// the surface (the back of a thin wall), not a crease of the sheet the point is on.
inline constexpr double kBackFaceAngleDeg = 120.0;

struct SurfacePoint {
  Eigen::Vector3d p_OS{Eigen::Vector3d::Zero()};  ///< closest surface point (m, in O).
  Eigen::Index face{-1};  ///< the face it lies on.
  double distance{0};     ///< from the query (m).
};

/// Built once per mesh; queries are const and thread-safe.
class SurfaceQuery {
 public:
  /// @param mesh  kept by reference; it must outlive the query object.
  explicit SurfaceQuery(const TriangleMesh& mesh);
  SurfaceQuery(const SurfaceQuery&) = delete;  // its grids refer to its own arrays
  SurfaceQuery& operator=(const SurfaceQuery&) = delete;

  /// The closest point of the surface to p (exact: every face that could hold it is checked).
  SurfacePoint Project(const Eigen::Vector3d& p) const;

  /// True when the surface within `radius` (m, the fingertip's reach) of p has a crease (see
  /// kCreaseAngleDeg); boundary edges within the radius count as one too.
  /// @param facing  the outward normal at p, when known: faces turned more than
  ///   kBackFaceAngleDeg from it are the far side of a thin wall (a bowl, a plate), not
  ///   part of the surface the fingertip touches, and are ignored.
  bool NearCrease(const Eigen::Vector3d& p, double radius, const Eigen::Vector3d* facing = nullptr) const;

  const TriangleMesh& mesh() const { return mesh_; }

  /// The faces with a point within `radius` of p (exact).
  std::vector<int> FacesWithin(const Eigen::Vector3d& p, double radius) const;
  /// Whether any face has a point within `radius` of p (exact; FacesWithin() non-empty).
  bool AnyFaceWithin(const Eigen::Vector3d& p, double radius) const;


 private:
  /// Calls visit(face) for every face whose bounding box overlaps the box p ± radius
  /// (a face may be visited more than once), until visit returns false.
  template <typename Visit>
  void ForEachFaceNear(const Eigen::Vector3d& p, double radius, Visit&& visit) const;

  const TriangleMesh& mesh_;
  // The faces using vertex v, ascending: faces_of_vertex_[vertex_face_begin_[v] ..
  // vertex_face_begin_[v + 1]) (one array, not a vector per vertex: 37 MiB less at 1M
  // triangles, BENCHMARKS.md issue 17).
  std::vector<int> vertex_face_begin_;
  std::vector<int> faces_of_vertex_;
  double max_edge_{0};
  std::unique_ptr<PointGrid> vertex_grid_;
  // Faces filed under every cell (edge face_cell_) that their bounding box overlaps, so
  // that a query near p touches only faces near p, however long their edges.
  double face_cell_{0};
  Eigen::Vector3i face_lo_{Eigen::Vector3i::Zero()}, face_hi_{-Eigen::Vector3i::Ones()};
  std::unordered_map<long long, std::vector<int>> face_cells_;
  Eigen::MatrixX3d face_normals_;  // unit
  std::vector<double> face_areas_;
  std::vector<char> face_on_boundary_;  // has an edge with one face
};

}  // namespace grasp::geometry
