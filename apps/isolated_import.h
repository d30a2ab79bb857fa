#pragma once
/// @file
/// Mesh import in a child process, for files that may be malformed: assimp 5.2 as Debian
/// builds it crashes on some OFF files and loops forever on a PLY header without end_header
/// (found by fuzzing, docs/bad-inputs.md). The child only imports (ImportTriangleSoup()) and
/// returns the raw triangles through a pipe; welding and checks run in the caller. OBJ
/// files skip the child: tinyobjloader reads them in-process (geometry/obj_import.h, fuzzed
/// in-process). The tools use it; the library does not fork for its callers (a host
/// program decides that).
/// Costs a fork, the child's cold heap and the copy of the triangles: measured 1.60 s
/// against 1.46 s for a first in-process load of a 1M-triangle PLY, 0.12–0.15 s against
/// 0.07–0.10 s for the 16k-triangle mustard bottle.

#include <cstddef>
#include <string>

#include "geometry/mesh_loader.h"

namespace grasp::io {

/// geometry::LoadMesh() with the import in a child process.
/// @param timeout  s the importer may take before it is stopped and the file reported; 0:
///   30 s plus 2 s per MB of the file (assimp reads about 15 MB/s here).
/// @throws std::invalid_argument naming the file for what LoadMesh() refuses, an importer
///   that crashed, or one that did not finish in time.
geometry::LoadedMesh LoadMeshIsolated(const std::string& path, const geometry::MeshLoadOptions& options = {},
                                      double timeout = 0);

/// geometry::LoadMeshFromMemory() with the import in a child process (as above).
geometry::LoadedMesh LoadMeshFromMemoryIsolated(const void* data, std::size_t size, const std::string& format_hint,
                                                const std::string& name, const geometry::MeshLoadOptions& options = {},
                                                double timeout = 0);

}  // namespace grasp::io
