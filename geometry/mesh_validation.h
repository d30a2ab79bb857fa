#pragma once
/// @file
/// Mesh checks and repairs: counts, defects, consistent outward winding, mass properties.

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "geometry/triangle_mesh.h"

namespace grasp::geometry {

/// Mass properties of a closed mesh at uniform density.
struct MassProperties {
  double volume{0};  ///< m³.
  Eigen::Vector3d centroid{Eigen::Vector3d::Zero()};  ///< volume centroid (m, in O).
  /// Inertia tensor about the centroid per unit density (m⁵): multiply by the density
  /// (kg/m³) for kg·m².
  Eigen::Matrix3d inertia_per_density{Eigen::Matrix3d::Zero()};
};

/// The validation report of a mesh.
struct MeshReport {
  int triangles{0};
  int vertices{0};
  int components{0};          ///< connected through shared edges.
  int boundary_edges{0};      ///< edges with one face: the mesh is open.
  int non_manifold_edges{0};  ///< edges with three or more faces.
  bool watertight{false};     ///< no boundary and no non-manifold edge.
  bool orientable{true};      ///< a consistent winding exists (false for a Möbius strip).
  int faces_flipped{0};       ///< faces whose winding was turned to agree with their neighbours.
  int components_turned_outward{0};  ///< components turned inside out by signed volume.
  double surface_area{0};     ///< m².
  Eigen::AlignedBox3d bounds;  ///< bounding box (m).
  std::optional<MassProperties> mass;  ///< when watertight.
  /// For an open mesh whose boundary is simple loops (each boundary vertex on one loop): the
  /// mass properties with every hole closed by a fan about its loop's centroid
  /// (CloseHolesForMass()); `holes` says how many. A scan's few small holes (the bunny's base)
  /// barely change them; they stand for the object's weight and centre of mass.
  std::optional<MassProperties> mass_holes_closed;
  int holes{0};
  /// The volume centroid when watertight, else the area-weighted surface centroid.
  Eigen::Vector3d centroid{Eigen::Vector3d::Zero()};
  bool centroid_is_volumetric{false};
  std::vector<std::string> warnings;  ///< open, non-manifold, non-orientable, and what was fixed.
};

/// Makes the winding consistent within each component and outward (positive signed volume),
/// in place, and reports counts, defects, area and mass properties.
/// Components are oriented independently, so a hollow shell's inner wall is turned outward
/// too: such objects need their shells split by the caller.
MeshReport OrientAndValidate(TriangleMesh* mesh);

/// The triangles that close every hole of an outward-wound mesh: per boundary loop, a fan
/// from the loop's vertex centroid, wound against the loop (so the closed surface stays
/// outward). std::nullopt when a boundary vertex starts two loops (a pinched boundary), and
/// an empty mesh when there is no hole. The fan's vertices are appended after the mesh's.
std::optional<TriangleMesh> CloseHolesForMass(const TriangleMesh& mesh, int* holes = nullptr);

/// Volume, centroid and inertia of a closed, outward-wound mesh (exact for the polyhedron:
/// the sum over the signed tetrahedra of each face with a common apex).
MassProperties CalcMassProperties(const TriangleMesh& mesh);

}  // namespace grasp::geometry
