#include "geometry/mesh_loader.h"

#include "geometry/obj_import.h"

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>


#include <algorithm>
#include <cmath>
#include <functional>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace grasp::geometry {
namespace {

[[noreturn]] void Fail(const std::string& name, const std::string& what) {
  throw std::invalid_argument(name + ": " + what);
}

using Soup = TriangleSoup;

void CollectNode(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent, double scale,
                 Soup* soup) {
  const aiMatrix4x4 transform = parent * node.mTransformation;
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[m]];
    ++soup->meshes;
    const int base = static_cast<int>(soup->points.size());
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p = transform * mesh.mVertices[v];
      soup->points.emplace_back(scale * p.x, scale * p.y, scale * p.z);
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) {  // points and lines (polygons were triangulated)
        ++soup->points_and_lines;
        continue;
      }
      soup->faces.emplace_back(base + static_cast<int>(face.mIndices[0]),
                               base + static_cast<int>(face.mIndices[1]),
                               base + static_cast<int>(face.mIndices[2]));
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) {
    CollectNode(scene, *node.mChildren[c], transform, scale, soup);
  }
}

void CheckOptions(const std::string& name, const MeshLoadOptions& options) {
  if (!(options.scale_to_m > 0.0) || !std::isfinite(options.scale_to_m)) {
    std::ostringstream out;
    out << "scale " << options.scale_to_m << " must be positive and finite";
    Fail(name, out.str());
  }
}

constexpr unsigned kImportFlags = aiProcess_Triangulate | aiProcess_SortByPType;

/// The raw triangles of an imported scene (with their node transforms and the scale).
/// @throws std::invalid_argument naming the file when assimp gave no scene or no meshes.
Soup SceneToSoup(const aiScene* scene, const Assimp::Importer& importer, const std::string& name,
                 const MeshLoadOptions& options) {
  if (scene == nullptr) Fail(name, std::string("cannot import: ") + importer.GetErrorString());
  if (scene->mRootNode == nullptr || scene->mNumMeshes == 0) Fail(name, "the scene has no meshes");
  Soup soup;
  CollectNode(*scene, *scene->mRootNode, aiMatrix4x4(), options.scale_to_m, &soup);
  return soup;
}

/// Welds and checks the triangles (MakeMesh()) and reports what loading dropped.
LoadedMesh SoupToMesh(const Soup& soup, const std::string& name) {
  if (soup.faces.empty()) {
    Fail(name, soup.points_and_lines > 0
                   ? "the scene has only points or lines, no triangles"
                   : "the scene has no triangles");
  }
  Eigen::MatrixX3d V(soup.points.size(), 3);
  for (std::size_t i = 0; i < soup.points.size(); ++i) V.row(i) = soup.points[i].transpose();
  Eigen::MatrixX3i F(soup.faces.size(), 3);
  for (std::size_t i = 0; i < soup.faces.size(); ++i) F.row(i) = soup.faces[i].transpose();
  LoadedMesh loaded = MakeMesh(V, F, name);
  MeshLoadReport& report = loaded.report;
  report.warnings.insert(report.warnings.begin(), soup.warnings.begin(), soup.warnings.end());
  report.meshes = soup.meshes;
  report.points_and_lines = soup.points_and_lines;
  if (report.points_and_lines > 0) {
    report.warnings.push_back(std::to_string(report.points_and_lines) +
                              " point and line primitives ignored");
  }
  return loaded;
}

/// Imports with assimp in this process.
Soup Import(const std::string& name, const MeshLoadOptions& options,
            const std::function<const aiScene*(Assimp::Importer&)>& read) {
  Assimp::Importer importer;
  if (options.collada_file_axes) importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  return SceneToSoup(read(importer), importer, name, options);
}

}  // namespace

double MetresPer(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::kMetre: return 1.0;
    case LengthUnit::kCentimetre: return 0.01;
    case LengthUnit::kMillimetre: return 0.001;
    case LengthUnit::kInch: return 0.0254;
  }
  return 1.0;
}

LengthUnit ParseLengthUnit(const std::string& name) {
  if (name == "m") return LengthUnit::kMetre;
  if (name == "cm") return LengthUnit::kCentimetre;
  if (name == "mm") return LengthUnit::kMillimetre;
  if (name == "in") return LengthUnit::kInch;
  throw std::invalid_argument("unknown length unit '" + name + "' (use m, cm, mm or in)");
}

LoadedMesh MakeMesh(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const std::string& name) {
  if (!V.allFinite()) {
    for (Eigen::Index i = 0; i < V.rows(); ++i) {
      if (!V.row(i).allFinite()) Fail(name, "vertex " + std::to_string(i) + " has a non-finite coordinate");
    }
  }
  if (F.rows() == 0) Fail(name, "the mesh has no triangles");
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      if (F(f, k) < 0 || F(f, k) >= V.rows()) {
        Fail(name, "face " + std::to_string(f) + " refers to vertex " + std::to_string(F(f, k)) +
                       ", but there are " + std::to_string(V.rows()));
      }
    }
  }

  // Weld vertices at identical positions (assimp joins only vertices identical in every
  // attribute, so a seam in the texture or normals would otherwise cut the surface). Only
  // vertices that a face uses are kept, in the order faces first use them; equal positions
  // are found by sorting (not a hash map of positions: BENCHMARKS.md, issue 17).
  LoadedMesh out;
  std::vector<int> first_use;  // the used vertices, in the order faces first use them
  {
    std::vector<char> seen(static_cast<std::size_t>(V.rows()), 0);
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
      for (int k = 0; k < 3; ++k) {
        const int v = F(f, k);
        if (!seen[v]) {
          seen[v] = 1;
          first_use.push_back(v);
        }
      }
    }
  }
  const int used = static_cast<int>(first_use.size());
  struct Entry {
    double x, y, z;
    int use;  // index into first_use: among equal positions the first used sorts first
  };
  std::vector<Entry> by_position(static_cast<std::size_t>(used));
  for (int i = 0; i < used; ++i) by_position[i] = {V(first_use[i], 0), V(first_use[i], 1), V(first_use[i], 2), i};
  std::sort(by_position.begin(), by_position.end(), [](const Entry& a, const Entry& b) {
    // (-0.0 and 0.0 compare equal, so they weld together.)
    if (a.x != b.x) return a.x < b.x;
    if (a.y != b.y) return a.y < b.y;
    if (a.z != b.z) return a.z < b.z;
    return a.use < b.use;
  });
  std::vector<int> representative(static_cast<std::size_t>(used));  // the first use of each position
  for (int k = 0, start = 0; k < used; ++k) {
    const Entry& e = by_position[k];
    const Entry& s = by_position[start];
    if (e.x != s.x || e.y != s.y || e.z != s.z) start = k;
    representative[e.use] = by_position[start].use;
  }
  std::vector<int> remap(V.rows(), -1);
  std::vector<int> kept_of_use(static_cast<std::size_t>(used), -1);
  std::vector<Eigen::Vector3d> kept;
  for (int i = 0; i < used; ++i) {
    if (representative[i] == i) {
      kept_of_use[i] = static_cast<int>(kept.size());
      kept.push_back(V.row(first_use[i]).transpose());
    }
    remap[first_use[i]] = kept_of_use[representative[i]];
  }
  out.report.duplicate_vertices = used - static_cast<int>(kept.size());

  Eigen::Vector3d lo = kept.front(), hi = kept.front();
  for (const auto& p : kept) { lo = lo.cwiseMin(p); hi = hi.cwiseMax(p); }
  const double diagonal = (hi - lo).norm();
  // Twice the area below this is rounding: the face is a sliver of zero area.
  const double area_floor = 1e-14 * diagonal * diagonal;

  std::vector<Eigen::Vector3i> faces;
  faces.reserve(F.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3i t(remap[F(f, 0)], remap[F(f, 1)], remap[F(f, 2)]);
    const bool repeated = t[0] == t[1] || t[1] == t[2] || t[0] == t[2];
    if (repeated || (kept[t[1]] - kept[t[0]]).cross(kept[t[2]] - kept[t[0]]).norm() <= area_floor) {
      ++out.report.degenerate_faces;
      continue;
    }
    faces.push_back(t);
  }
  if (faces.empty()) Fail(name, "every face is degenerate (zero area)");

  // Drop vertices that only degenerate faces used.
  std::vector<int> compact(kept.size(), -1);
  int n = 0;
  for (const auto& t : faces) {
    for (int k = 0; k < 3; ++k) {
      if (compact[t[k]] < 0) compact[t[k]] = n++;
    }
  }
  out.mesh.V.resize(n, 3);
  for (std::size_t i = 0; i < kept.size(); ++i) {
    if (compact[i] >= 0) out.mesh.V.row(compact[i]) = kept[i].transpose();
  }
  out.mesh.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (std::size_t f = 0; f < faces.size(); ++f) {
    out.mesh.F.row(f) << compact[faces[f][0]], compact[faces[f][1]], compact[faces[f][2]];
  }

  if (out.report.degenerate_faces > 0) {
    out.report.warnings.push_back(std::to_string(out.report.degenerate_faces) +
                                  " degenerate faces (repeated vertex or zero area) dropped");
  }
  std::ostringstream size;
  size.precision(3);
  if (diagonal > kLargeObjectSize) {
    // Suggest only the units that would make it a graspable size (2 cm to 1 m), taking
    // the coordinates as they are now.
    const double file_units = diagonal;
    size << "the object is " << diagonal << " m across (bounding-box diagonal), large for a grasp: if its "
         << "coordinates are not metres, give their unit or a scale (metres per file unit; --units or "
         << "--scale in the tools, MeshLoadOptions::scale_to_m in the library)";
    std::string fits;
    for (LengthUnit unit : {LengthUnit::kCentimetre, LengthUnit::kMillimetre, LengthUnit::kInch}) {
      const double across = file_units * MetresPer(unit);
      if (across < 0.02 || across > 1.0) continue;
      std::ostringstream one;
      one.precision(3);
      const char* name = unit == LengthUnit::kCentimetre ? "cm" : unit == LengthUnit::kMillimetre ? "mm" : "in";
      one << (fits.empty() ? "" : ", ") << name << " (" << across * 1000 << " mm across)";
      fits += one.str();
    }
    if (!fits.empty()) size << "; units that give a graspable size: " << fits;
    out.report.warnings.push_back(size.str());
  } else if (diagonal < kTinyObjectSize) {
    size << "the object is only " << diagonal * 1000 << " mm across (bounding-box diagonal): "
         << "check the units";
    out.report.warnings.push_back(size.str());
  }
  return out;
}

TriangleSoup ImportTriangleSoup(const std::string& path, const MeshLoadOptions& options) {
  namespace fs = std::filesystem;
  CheckOptions(path, options);
  std::error_code ec;
  if (!fs::exists(path, ec)) Fail(path, "no such file");
  if (fs::is_directory(path, ec)) Fail(path, "is a directory, not a mesh file");
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) Fail(path, "cannot open for reading (permissions?)");
    if (probe.peek() == std::ifstream::traits_type::eof()) Fail(path, "is empty");
  }
  const std::string extension = fs::path(path).extension().string();
  if (IsObjFormat(extension)) {
    std::ifstream file(path, std::ios::binary | std::ios::ate);
    std::string text(static_cast<std::size_t>(std::max<std::streamoff>(0, file.tellg())), '\0');
    file.seekg(0);
    if (!file.read(text.data(), static_cast<std::streamsize>(text.size()))) Fail(path, "cannot read the file");
    return ImportObjSoup(text, path, options.scale_to_m);
  }
  Assimp::Importer importer;
  if (extension.empty() || !importer.IsExtensionSupported(extension)) {
    Fail(path, "unsupported format '" + extension + "' (assimp imports obj, stl, ply, off, gltf, glb, dae, 3mf, fbx and more)");
  }
  return Import(path, options, [&](Assimp::Importer& i) { return i.ReadFile(path, kImportFlags); });
}

TriangleSoup ImportTriangleSoupFromMemory(const void* data, std::size_t size, const std::string& format_hint,
                                          const std::string& name, const MeshLoadOptions& options) {
  CheckOptions(name, options);
  if (data == nullptr || size == 0) Fail(name, "is empty");
  if (IsObjFormat(format_hint)) {
    return ImportObjSoup(std::string_view(static_cast<const char*>(data), size), name, options.scale_to_m);
  }
  return Import(name, options, [&](Assimp::Importer& i) {
    return i.ReadFileFromMemory(data, size, kImportFlags, format_hint.c_str());
  });
}

LoadedMesh MeshFromTriangleSoup(const TriangleSoup& soup, const std::string& name) { return SoupToMesh(soup, name); }

LoadedMesh LoadMesh(const std::string& path, const MeshLoadOptions& options) {
  return SoupToMesh(ImportTriangleSoup(path, options), path);
}

LoadedMesh LoadMeshFromMemory(const void* data, std::size_t size, const std::string& format_hint,
                              const std::string& name, const MeshLoadOptions& options) {
  return SoupToMesh(ImportTriangleSoupFromMemory(data, size, format_hint, name, options), name);
}

bool IsImportableMeshFile(const std::string& path) {
  const std::string extension = std::filesystem::path(path).extension().string();
  if (extension.empty()) return false;
  static const Assimp::Importer importer;  // IsExtensionSupported() only reads its importer list
  return importer.IsExtensionSupported(extension);
}

}  // namespace grasp::geometry
