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
  /// Run assimp's importer in a child process (fork), so that a crash inside it on a
  /// malformed file (the Debian 12 build has such bugs: docs/bad-inputs.md) becomes
  /// std::invalid_argument naming the file instead of the end of the caller. The child
  /// only imports and returns the raw triangles through a pipe; welding and checks run
  /// here. For untrusted files; the command-line tools set it. Costs a fork, the child's
  /// cold heap and the copy of the triangles: measured 1.60 s against 1.46 s for a first
  /// in-process load of a 1M-triangle PLY, 0.12–0.15 s against 0.07–0.10 s for the
  /// 16k-triangle mustard bottle.
  bool isolate_import{false};
  /// With isolate_import: how long the importer may take (s) before it is stopped and the
  /// file reported (assimp loops forever on some truncated files, e.g. a PLY header without
  /// end_header). 0: 30 s plus 2 s per MB of the file (assimp reads about 15 MB/s here).
  double import_timeout{0};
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

/// Loads the file at `path`.
/// @throws std::invalid_argument naming the file when it is missing, a directory,
///   unreadable, of a format assimp does not import, or when the scene has no triangles
///   or a non-finite coordinate, or when the options are invalid.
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
