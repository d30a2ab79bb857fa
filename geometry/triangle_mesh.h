#pragma once
/// @file
/// The in-memory triangle mesh that the geometry module and the library API take.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace grasp::geometry {

/// A triangle mesh: #V by 3 vertex positions (m, in the object frame O) and #F by 3
/// zero-based vertex indices. Once oriented (OrientMesh()), each face is counter-clockwise
/// seen from outside the object.
struct TriangleMesh {
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;

  Eigen::Index num_vertices() const { return V.rows(); }
  Eigen::Index num_faces() const { return F.rows(); }
  /// Vertex k (0..2) of face f.
  Eigen::Vector3d Corner(Eigen::Index f, int k) const { return V.row(F(f, k)).transpose(); }
};

}  // namespace grasp::geometry
