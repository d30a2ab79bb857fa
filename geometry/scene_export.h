#pragma once
/// @file
/// A scene of the object and the fingers of some grasps, exported through assimp (glTF
/// binary and any other format its exporter writes), for viewing grasps in any viewer.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "geometry/triangle_mesh.h"

namespace grasp::geometry {

/// What colours a scene mesh (one material each).
enum class SceneMaterial { kObject, kFingertip, kLink, kHand, kNormal, kForce, kTable };

/// One finger as placed: a tip sphere and a link capsule along its approach direction.
struct SceneFinger {
  Eigen::Vector3d c_O{Eigen::Vector3d::Zero()};  ///< fingertip centre (m, in O).
  Eigen::Vector3d approach{Eigen::Vector3d::UnitZ()};  ///< unit link direction.
  double tip_radius{0.01}, link_radius{0.007}, link_length{0.1};  ///< m.
  std::string group{"grasp1"};  ///< the node it belongs to ("grasp1", "frictional2", ...).
};

/// A rigid body of the scene, its triangles already in O (m): a posed hand link, an arrow,
/// the table.
struct SceneBody {
  TriangleMesh mesh;
  std::string name;  ///< names its mesh "<group>_<name>".
  std::string group{"grasp1"};
  SceneMaterial material{SceneMaterial::kHand};
};

/// An arrow from `tail` to `head` (m): a cylinder of `radius` and a cone of twice that radius
/// over the last quarter of the length (at most 8 radii long).
TriangleMesh MakeArrowMesh(const Eigen::Vector3d& tail, const Eigen::Vector3d& head, double radius);

/// A square slab of the plane nhat · x = offset (nhat unit): side 2 half_size (m), centred
/// at the point of the plane nearest `centre`, thickness 1 % of the side, below the plane.
TriangleMesh MakeTableMesh(const Eigen::Vector3d& nhat, double offset, const Eigen::Vector3d& centre, double half_size);

/// The scene as the bytes of a file in `format_id`, an assimp exporter id ("glb2" for
/// binary glTF 2, "gltf2", "obj", "ply", "stl", ...). The object is node "object"; each
/// group is a node of that name whose child nodes hold its parts: "<group>_fingers" (meshes
/// "<group>_tip<i>", "<group>_link<i>"), and by the bodies' materials "<group>_hand",
/// "<group>_normals", "<group>_forces", "<group>_plane" (meshes "<group>_<name>");
/// materials colour them. Coordinates
/// are divided by `metres_per_unit` (1: metres); the root node is named "scene (m)" or
/// "scene (units of <metres_per_unit> m)", so a viewer shows the unit.
/// @throws std::invalid_argument for an unknown format id or metres_per_unit ≤ 0;
///   std::runtime_error when assimp fails, with its message.
std::string ExportGraspScene(const TriangleMesh& object, const std::vector<SceneFinger>& fingers,
                             const std::string& format_id, const std::vector<SceneBody>& bodies = {},
                             double metres_per_unit = 1.0);

}  // namespace grasp::geometry
