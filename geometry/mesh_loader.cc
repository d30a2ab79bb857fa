#include "geometry/mesh_loader.h"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstring>
#include <functional>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

// assimp 5.2 as Debian builds it checks its own invariants with ai_assert, and the
// library's handler for a failed one aborts the process. Malformed files reach them (found
// by fuzz_mesh_import: an OFF face with a garbage vertex count fails an assert in the
// triangulation step), so a bad file would kill grasp-plan instead of being reported. This
// definition takes the place of the library's (ELF symbol interposition: the executable's
// definition wins) and throws instead; Importer::ReadFile() catches it, frees the scene
// and returns none, and LoadMesh() reports the file as one assimp cannot read.
// tests/geometry/mesh_loader_test.cc checks that such a file is an error, not an abort.
namespace Assimp {
void aiAssertViolation(const char* expression, const char* file, int line) {
  throw std::runtime_error(std::string("assimp's check failed: ") + expression + " (" + file + ":" +
                           std::to_string(line) + ")");
}
}  // namespace Assimp

namespace grasp::geometry {
namespace {

[[noreturn]] void Fail(const std::string& name, const std::string& what) {
  throw std::invalid_argument(name + ": " + what);
}

/// Raw geometry gathered from a scene, before welding.
struct Soup {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3i> faces;
  MeshLoadReport report;
};

void CollectNode(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent, double scale,
                 Soup* soup) {
  const aiMatrix4x4 transform = parent * node.mTransformation;
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[m]];
    ++soup->report.meshes;
    const int base = static_cast<int>(soup->points.size());
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p = transform * mesh.mVertices[v];
      soup->points.emplace_back(scale * p.x, scale * p.y, scale * p.z);
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) {  // points and lines (polygons were triangulated)
        ++soup->report.points_and_lines;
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
    Fail(name, soup.report.points_and_lines > 0
                   ? "the scene has only points or lines, no triangles"
                   : "the scene has no triangles");
  }
  Eigen::MatrixX3d V(soup.points.size(), 3);
  for (std::size_t i = 0; i < soup.points.size(); ++i) V.row(i) = soup.points[i].transpose();
  Eigen::MatrixX3i F(soup.faces.size(), 3);
  for (std::size_t i = 0; i < soup.faces.size(); ++i) F.row(i) = soup.faces[i].transpose();
  LoadedMesh loaded = MakeMesh(V, F, name);
  MeshLoadReport& report = loaded.report;
  report.meshes = soup.report.meshes;
  report.points_and_lines = soup.report.points_and_lines;
  if (report.points_and_lines > 0) {
    report.warnings.push_back(std::to_string(report.points_and_lines) +
                              " point and line primitives ignored");
  }
  return loaded;
}

// The child's answer on the pipe: a status byte, then the error text or the soup.
enum : char { kSoupOk = 0, kSoupError = 1 };

bool WriteAll(int fd, const void* data, std::size_t size) {
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = write(fd, p, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

template <typename T>
bool Take(const std::string& bytes, std::size_t* at, T* out, std::size_t count = 1) {
  if (count == 0) return true;  // (an empty vector's data() may be null: no memcpy)
  if (bytes.size() - *at < sizeof(T) * count) return false;
  std::memcpy(static_cast<void*>(out), bytes.data() + *at, sizeof(T) * count);  // fixed-size Eigen vectors are plain doubles/ints
  *at += sizeof(T) * count;
  return true;
}

/// Runs `import` (assimp + SceneToSoup()) in a forked child and returns its soup.
/// @throws std::invalid_argument naming the file for an import error or a crashed child.
Soup ImportIsolated(const std::string& name, double timeout, const std::function<Soup()>& import) {
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error(name + ": cannot create a pipe: " + std::strerror(errno));
  const pid_t pid = fork();
  if (pid < 0) {
    close(fds[0]);
    close(fds[1]);
    throw std::runtime_error(name + ": cannot start the import process: " + std::strerror(errno));
  }
  if (pid == 0) {  // the child: import, send, exit without running the parent's cleanup
    close(fds[0]);
    // Die of a fault plainly, for the parent to report: handlers the parent installed (a
    // fuzzer's, a sanitizer's, a crash reporter's) are not for the importer's faults.
    for (int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) signal(sig, SIG_DFL);
    std::string message;
    try {
      const Soup soup = import();
      const char status = kSoupOk;
      const std::uint64_t counts[4] = {static_cast<std::uint64_t>(soup.report.meshes),
                                       static_cast<std::uint64_t>(soup.report.points_and_lines),
                                       soup.points.size(), soup.faces.size()};
      const bool sent = WriteAll(fds[1], &status, 1) && WriteAll(fds[1], counts, sizeof counts) &&
                        WriteAll(fds[1], soup.points.data(), soup.points.size() * sizeof(Eigen::Vector3d)) &&
                        WriteAll(fds[1], soup.faces.data(), soup.faces.size() * sizeof(Eigen::Vector3i));
      _exit(sent ? 0 : 4);
    } catch (const std::exception& e) {
      message = e.what();
    } catch (...) {
      message = name + ": cannot import: unknown error";
    }
    const char status = kSoupError;
    const std::uint64_t length = message.size();
    const bool sent = WriteAll(fds[1], &status, 1) && WriteAll(fds[1], &length, sizeof length) &&
                      WriteAll(fds[1], message.data(), message.size());
    _exit(sent ? 0 : 4);
  }
  close(fds[1]);
  std::string bytes;
  char buffer[1 << 16];
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                          std::chrono::duration<double>(timeout));
  bool timed_out = false;
  for (;;) {
    const double left = std::chrono::duration<double>(end - std::chrono::steady_clock::now()).count();
    pollfd ready{fds[0], POLLIN, 0};
    const int polled = left > 0 ? poll(&ready, 1, static_cast<int>(std::ceil(1000 * left))) : 0;
    if (polled < 0 && errno == EINTR) continue;
    if (polled == 0) {
      timed_out = true;
      kill(pid, SIGKILL);
      break;
    }
    const ssize_t n = read(fds[0], buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    bytes.append(buffer, static_cast<std::size_t>(n));
  }
  close(fds[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (timed_out) {
    std::ostringstream out;
    out << "cannot import: assimp's importer did not finish in " << timeout
        << " s and was stopped (a malformed file can make it loop forever)";
    Fail(name, out.str());
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::string how = WIFSIGNALED(status) ? "signal " + std::to_string(WTERMSIG(status)) : "exit code " +
                                                std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1);
    if (WIFSIGNALED(status)) {
      if (const char* what = sigdescr_np(WTERMSIG(status))) how += std::string(" (") + what + ")";
    }
    Fail(name, "cannot import: assimp's importer crashed on this file (" + how +
                   "): it is malformed, or a variant the importer mishandles");
  }
  std::size_t at = 0;
  char kind = 0;
  if (!Take(bytes, &at, &kind)) Fail(name, "cannot import: the import process sent nothing");
  if (kind == kSoupError) {
    std::uint64_t length = 0;
    Take(bytes, &at, &length);
    throw std::invalid_argument(bytes.substr(at, static_cast<std::size_t>(length)));
  }
  std::uint64_t counts[4] = {0, 0, 0, 0};
  Soup soup;
  bool whole = Take(bytes, &at, counts, 4);
  soup.report.meshes = static_cast<int>(counts[0]);
  soup.report.points_and_lines = static_cast<int>(counts[1]);
  soup.points.resize(whole ? counts[2] : 0);
  soup.faces.resize(whole ? counts[3] : 0);
  whole = whole && Take(bytes, &at, soup.points.data(), soup.points.size()) &&
          Take(bytes, &at, soup.faces.data(), soup.faces.size()) && at == bytes.size();
  if (!whole) Fail(name, "cannot import: the import process sent a short answer");
  return soup;
}

/// Imports with assimp (in a child process with options.isolate_import) and builds the mesh.
LoadedMesh Import(const std::string& name, const MeshLoadOptions& options, std::size_t bytes,
                  const std::function<const aiScene*(Assimp::Importer&)>& read) {
  auto import = [&]() {
    Assimp::Importer importer;
    return SceneToSoup(read(importer), importer, name, options);
  };
  if (!options.isolate_import) return SoupToMesh(import(), name);
  const double timeout = options.import_timeout > 0 ? options.import_timeout : 30.0 + 2.0 * static_cast<double>(bytes) / 1e6;
  return SoupToMesh(ImportIsolated(name, timeout, import), name);
}

struct PositionHash {
  std::size_t operator()(const Eigen::Vector3d& p) const {
    std::size_t h = 0;
    for (int i = 0; i < 3; ++i) {
      const double x = p[i] + 0.0;  // -0.0 and 0.0 weld together
      std::uint64_t bits;
      std::memcpy(&bits, &x, sizeof bits);
      h ^= std::hash<std::uint64_t>()(bits) + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
    }
    return h;
  }
};

struct PositionEqual {
  bool operator()(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const { return a == b; }
};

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
  // vertices that a face uses are kept.
  LoadedMesh out;
  std::unordered_map<Eigen::Vector3d, int, PositionHash, PositionEqual> index_of;
  std::vector<int> remap(V.rows(), -1);
  std::vector<Eigen::Vector3d> kept;
  int used = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int v = F(f, k);
      if (remap[v] >= 0) continue;
      ++used;
      const Eigen::Vector3d p = V.row(v).transpose();
      const auto [it, inserted] = index_of.emplace(p, static_cast<int>(kept.size()));
      if (inserted) kept.push_back(p);
      remap[v] = it->second;
    }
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

LoadedMesh LoadMesh(const std::string& path, const MeshLoadOptions& options) {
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
  Assimp::Importer importer;
  const std::string extension = fs::path(path).extension().string();
  if (extension.empty() || !importer.IsExtensionSupported(extension)) {
    Fail(path, "unsupported format '" + extension + "' (assimp imports obj, stl, ply, off, gltf, glb, dae, 3mf, fbx and more)");
  }
  const std::size_t bytes = static_cast<std::size_t>(fs::file_size(path, ec));
  return Import(path, options, ec ? 0 : bytes, [&](Assimp::Importer& i) { return i.ReadFile(path, kImportFlags); });
}

LoadedMesh LoadMeshFromMemory(const void* data, std::size_t size, const std::string& format_hint,
                              const std::string& name, const MeshLoadOptions& options) {
  CheckOptions(name, options);
  if (data == nullptr || size == 0) Fail(name, "is empty");
  return Import(name, options, size, [&](Assimp::Importer& i) {
    return i.ReadFileFromMemory(data, size, kImportFlags, format_hint.c_str());
  });
}

bool IsImportableMeshFile(const std::string& path) {
  const std::string extension = std::filesystem::path(path).extension().string();
  if (extension.empty()) return false;
  static const Assimp::Importer importer;  // IsExtensionSupported() only reads its importer list
  return importer.IsExtensionSupported(extension);
}

}  // namespace grasp::geometry
