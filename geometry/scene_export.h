#pragma once
/// @file
/// A scene of the object and the fingers of some grasps, exported through assimp (glTF
/// binary and any other format its exporter writes), for viewing grasps in any viewer.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "geometry/triangle_mesh.h"

namespace grasp::geometry {

/// One finger as placed: a tip sphere and a link capsule along its approach direction.
struct SceneFinger {
  Eigen::Vector3d c_O{Eigen::Vector3d::Zero()};  ///< fingertip centre (m, in O).
  Eigen::Vector3d approach{Eigen::Vector3d::UnitZ()};  ///< unit link direction.
  double tip_radius{0.01}, link_radius{0.007}, link_length{0.1};  ///< m.
  int grasp{0};  ///< which grasp it belongs to (names the node "grasp<k>").
};

/// A posed rigid body of a grasp (a hand link), its triangles already in O (m).
struct SceneBody {
  TriangleMesh mesh;
  std::string name;  ///< names its mesh "grasp<k>_<name>".
  int grasp{0};
};

/// The scene as the bytes of a file in `format_id`, an assimp exporter id ("glb2" for
/// binary glTF 2, "gltf2", "obj", "ply", "stl", ...). The object is node "object"; each
/// grasp's fingers are node "grasp<k>" with meshes "grasp<k>_tip<i>" and
/// "grasp<k>_link<i>", and the bodies of that grasp "grasp<k>_<name>"; materials colour
/// them.
/// @throws std::invalid_argument for an unknown format id; std::runtime_error when
///   assimp fails, with its message.
std::string ExportGraspScene(const TriangleMesh& object, const std::vector<SceneFinger>& fingers,
                             const std::string& format_id, const std::vector<SceneBody>& bodies = {});

}  // namespace grasp::geometry
