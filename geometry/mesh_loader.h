#pragma once
/// @file
/// Loading meshes with assimp: any format it imports, all meshes of a scene merged with
/// their node transforms, triangulated, welded, with degenerate faces dropped and units
/// converted to metres.

#include <cstddef>
#include <string>
#include <vector>

#include "geometry/triangle_mesh.h"

namespace grasp::geometry {

/// Length units a mesh file may be written in.
enum class LengthUnit { kMetre, kCentimetre, kMillimetre, kInch };

/// Metres per unit: 1, 0.01, 0.001, 0.0254.
double MetresPer(LengthUnit unit);

/// "m", "cm", "mm" or "in".
/// @throws std::invalid_argument naming the value otherwise.
LengthUnit ParseLengthUnit(const std::string& name);

struct MeshLoadOptions {
  /// Multiplies every coordinate of the file to give metres (MetresPer() of its unit).
  double scale_to_m{1.0};
  /// Keep a COLLADA file's coordinates as written instead of turning its declared up axis
  /// to +y (assimp's default): what URDF tools expect of a link's mesh.
  bool collada_file_axes{false};
};

/// What loading did to the file's geometry; everything here is about the input, not errors.
struct MeshLoadReport {
  int meshes{0};               ///< assimp meshes merged (with their node transforms).
  int points_and_lines{0};     ///< point and line primitives dropped.
  int duplicate_vertices{0};   ///< vertices at the same position, joined into one.
  int degenerate_faces{0};     ///< faces with a repeated vertex or zero area, dropped.
  std::vector<std::string> warnings;  ///< for the user: suspicious units, dropped faces.
};

struct LoadedMesh {
  TriangleMesh mesh;  ///< in metres.
  MeshLoadReport report;
};

/// A graspable object larger than this across (bounding-box diagonal, m) suggests a file in
/// millimetres read as metres; smaller than kTinyObjectSize suggests the opposite.
inline constexpr double kLargeObjectSize = 2.0;
inline constexpr double kTinyObjectSize = 0.005;

/// The triangles of a file as the importer gives them (in metres, with the node
/// transforms), before welding and checks: what LoadMesh() builds its mesh from.
struct TriangleSoup {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3i> faces;  ///< indices into points.
  int meshes{0};            ///< assimp meshes merged.
  int points_and_lines{0};  ///< point and line primitives dropped.
  std::vector<std::string> warnings;  ///< the reader's, for MeshLoadReport::warnings (OBJ only).
};

/// Imports the file at `path` in this process: an OBJ file with tinyobjloader
/// (ImportObjSoup(), geometry/obj_import.h), any other format with assimp. assimp 5.2 as Debian builds it
/// crashes, aborts or loops forever on some malformed files (docs/bad-inputs.md): a program
/// that reads untrusted files runs this in a child process, as the command-line tools do
/// (apps/isolated_import.h; OBJ files it reads in-process), and turns assimp's assert into an
/// exception (apps/assimp_assert.cc).
/// @throws std::invalid_argument naming the file when it is missing, a directory,
///   unreadable, of a format assimp does not import, or has no meshes, or for bad options.
TriangleSoup ImportTriangleSoup(const std::string& path, const MeshLoadOptions& options = {});
/// As ImportTriangleSoup(), from a buffer (see LoadMeshFromMemory()).
TriangleSoup ImportTriangleSoupFromMemory(const void* data, std::size_t size, const std::string& format_hint,
                                          const std::string& name, const MeshLoadOptions& options = {});
/// Welds and checks a soup's triangles (MakeMesh()) and reports what loading dropped.
/// @throws std::invalid_argument naming `name` when there are no triangles, as MakeMesh().
LoadedMesh MeshFromTriangleSoup(const TriangleSoup& soup, const std::string& name);

/// Loads the file at `path`: MeshFromTriangleSoup(ImportTriangleSoup()).
/// @throws std::invalid_argument naming the file when it is missing, a directory,
///   unreadable, of a format assimp does not import, or when the scene has no triangles
///   or a non-finite coordinate, or when the options are invalid.
/// Thread-safe: each call has its own importer (tests/planner/concurrent_plans_test.cc).
LoadedMesh LoadMesh(const std::string& path, const MeshLoadOptions& options = {});

/// Loads a mesh from a buffer, as LoadMesh() does from a file.
/// @param format_hint  the file extension without the dot ("obj", "stl", "ply", ...).
/// @param name  used in messages in place of a path.
LoadedMesh LoadMeshFromMemory(const void* data, std::size_t size, const std::string& format_hint,
                              const std::string& name, const MeshLoadOptions& options = {});

/// Builds a mesh from vertex and face arrays the caller has (the library entry point for
/// in-memory meshes): checks indices and coordinates, welds, drops degenerate faces.
/// @throws std::invalid_argument for an index out of range or a non-finite coordinate.
LoadedMesh MakeMesh(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const std::string& name = "mesh");

/// Whether assimp imports files named like `path` (by extension, case-insensitive): how a
/// directory of meshes is told from the textures and notes beside them.
bool IsImportableMeshFile(const std::string& path);

}  // namespace grasp::geometry
