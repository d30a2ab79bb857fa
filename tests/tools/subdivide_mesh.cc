// subdivide-mesh IN OUT LEVELS: a test helper that splits every face of a mesh into four,
// LEVELS times (geometry::SubdivideMidpoint()), and writes the result with assimp's
// exporter (by OUT's extension: .ply binary PLY, .stl binary STL, .obj). It makes the
// large meshes (16k → 65k → 262k → 1M triangles from a YCB scan) of the memory and time
// benchmarks in BENCHMARKS.md; the surface is the input's, only finer.
#include <fstream>
#include <iostream>
#include <string>

#include "geometry/mesh_loader.h"
#include "geometry/mesh_subdivision.h"
#include "geometry/scene_export.h"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: subdivide-mesh IN OUT LEVELS\n";
    return 2;
  }
  try {
    const std::string out = argv[2];
    const int levels = std::stoi(argv[3]);
    if (levels < 0 || levels > 6) throw std::invalid_argument("LEVELS must be 0 to 6");
    grasp::geometry::TriangleMesh mesh = grasp::geometry::LoadMesh(argv[1]).mesh;
    for (int i = 0; i < levels; ++i) mesh = grasp::geometry::SubdivideMidpoint(mesh);
    const std::string ext = out.substr(out.find_last_of('.') + 1);
    const std::string format = ext == "ply" ? "plyb" : ext == "stl" ? "stlb" : ext;
    std::ofstream(out, std::ios::binary) << grasp::geometry::ExportGraspScene(mesh, {}, format);
    std::cout << out << ": " << mesh.num_faces() << " triangles\n";
  } catch (const std::exception& e) {
    std::cerr << "subdivide-mesh: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
