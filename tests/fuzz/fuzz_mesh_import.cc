// libFuzzer target: mesh bytes through LoadMeshFromMemoryIsolated() as the command-line
// tools call it: OBJ through tinyobjloader in this process (geometry/obj_import.h), the other
// formats through assimp's ReadFileFromMemory in a child process (the Debian build crashes on
// some malformed files), then validation and orientation, then the surface query and curvature at vertices and face
// centres. The first byte picks the format hint (obj, stl, ply, off, glb, or none:
// assimp's own detection). Bad input may only end in std::invalid_argument; a crash, a
// sanitizer report, another exception or a NaN in a result is a finding.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "apps/isolated_import.h"
#include "geometry/curvature.h"
#include "geometry/mesh_loader.h"
#include "geometry/mesh_validation.h"
#include "geometry/surface_query.h"
#include "tests/fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const char* const kHints[] = {"obj", "stl", "ply", "off", "glb", ""};
  if (size < 2) return 0;
  const std::string hint = kHints[data[0] % 6];
  grasp::geometry::LoadedMesh loaded;
  try {
    // A looping importer is reported at 3 s, well inside libFuzzer's -timeout.
    loaded = grasp::io::LoadMeshFromMemoryIsolated(data + 1, size - 1, hint, "fuzz." + hint, {}, 3.0);
  } catch (const std::invalid_argument&) {
    return 0;
  }
  grasp::geometry::TriangleMesh& mesh = loaded.mesh;
  grasp::fuzz::CheckFinite(mesh.V, "loaded vertices");
  const grasp::geometry::MeshReport report = grasp::geometry::OrientAndValidate(&mesh);
  if (!std::isfinite(report.surface_area)) grasp::fuzz::Finding("surface area");
  grasp::fuzz::CheckFinite(report.centroid, "centroid");
  if (mesh.num_faces() == 0 || !(report.surface_area > 0)) return 0;
  const grasp::geometry::SurfaceQuery query(mesh);
  const grasp::geometry::CurvatureEstimator curvature(mesh);
  const Eigen::Index faces = mesh.num_faces();
  for (Eigen::Index k = 0; k < std::min<Eigen::Index>(faces, 8); ++k) {
    const Eigen::Index f = k * faces / std::min<Eigen::Index>(faces, 8);
    const Eigen::Vector3d centre = (mesh.V.row(mesh.F(f, 0)) + mesh.V.row(mesh.F(f, 1)) + mesh.V.row(mesh.F(f, 2)))
                                       .transpose() / 3.0;
    for (const Eigen::Vector3d& p : {centre, Eigen::Vector3d(mesh.V.row(mesh.F(f, 0)).transpose())}) {
      const grasp::geometry::SurfacePoint s = query.Project(p);
      grasp::fuzz::CheckFinite(s.p_OS, "projection");
      const grasp::geometry::SurfaceCurvature c = curvature.At(s.p_OS);
      if (!c.valid) continue;
      if (!std::isfinite(c.kappa1) || !std::isfinite(c.kappa2)) grasp::fuzz::Finding("curvature");
      grasp::fuzz::CheckFinite(c.nhat, "normal");
      grasp::fuzz::CheckFinite(c.d1, "principal direction");
      query.NearCrease(s.p_OS, 0.01, &c.nhat);
    }
  }
  return 0;
}
