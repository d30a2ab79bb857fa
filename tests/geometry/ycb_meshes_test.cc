// The real scans in ../shared/meshes (see its README.md and meshes.csv).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>

#include <Eigen/Eigenvalues>

#include "geometry/mesh_loader.h"
#include "geometry/mesh_validation.h"

namespace grasp::geometry {
namespace {

using ::testing::Contains;
using ::testing::HasSubstr;

const std::string kMeshes = GRASP_SHARED_MESHES;

/// The rows of meshes.csv as column name → value (fields may be quoted and hold commas).
std::vector<std::map<std::string, std::string>> ReadMeshTable() {
  std::ifstream in(kMeshes + "/meshes.csv");
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> fields(1);
    bool quoted = false;
    for (char ch : line) {
      if (ch == '"') quoted = !quoted;
      else if (ch == ',' && !quoted) fields.emplace_back();
      else fields.back() += ch;
    }
    if (header.empty()) { header = fields; continue; }
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < header.size() && i < fields.size(); ++i) row[header[i]] = fields[i];
    rows.push_back(row);
  }
  return rows;
}

TEST(YcbMeshesTest, EveryScanLoadsWatertightOutwardWithItsListedVolume) {
  const auto rows = ReadMeshTable();
  int ycb = 0;
  for (const auto& row : rows) {
    const std::string file = row.at("file");
    if (file.rfind("ycb_", 0) != 0) continue;
    SCOPED_TRACE(file);
    ++ycb;
    LoadedMesh m = LoadMesh(kMeshes + "/" + file);
    EXPECT_EQ(m.report.degenerate_faces, 0);
    EXPECT_TRUE(m.report.warnings.empty());
    EXPECT_EQ(m.mesh.num_faces(), std::stoi(row.at("triangles")));
    EXPECT_EQ(m.mesh.num_vertices(), std::stoi(row.at("vertices")));
    const MeshReport r = OrientAndValidate(&m.mesh);
    EXPECT_TRUE(r.watertight);
    EXPECT_TRUE(r.orientable);
    EXPECT_EQ(r.components, 1);
    EXPECT_EQ(r.faces_flipped, 0);              // consistent as shipped
    EXPECT_EQ(r.components_turned_outward, 0);  // and outward
    ASSERT_TRUE(r.mass.has_value());
    const double listed = std::stod(row.at("volume"));
    EXPECT_NEAR(r.mass->volume / listed, 1.0, 1e-5);  // meshes.csv prints 6 digits
    // Plausible for a household object: 1 cm³ to 10 litres, centroid inside the box.
    EXPECT_GT(r.mass->volume, 1e-6);
    EXPECT_LT(r.mass->volume, 1e-2);
    EXPECT_TRUE(r.bounds.contains(r.mass->centroid));
    EXPECT_GT(r.mass->inertia_per_density.eigenvalues().real().minCoeff(), 0.0);
  }
  EXPECT_EQ(ycb, 36);
}

TEST(YcbMeshesTest, StanfordBunnyIsOpenWithAWarning) {
  LoadedMesh m = LoadMesh(kMeshes + "/ref_stanford_bunny.obj");
  const MeshReport r = OrientAndValidate(&m.mesh);
  EXPECT_EQ(r.boundary_edges, 223);  // its five holes in the base (README.md)
  EXPECT_FALSE(r.watertight);
  EXPECT_FALSE(r.mass.has_value());
  EXPECT_FALSE(r.centroid_is_volumetric);
  EXPECT_TRUE(r.bounds.contains(r.centroid));
  EXPECT_THAT(r.warnings, Contains(HasSubstr("open mesh: 223 boundary edges")));
}

}  // namespace
}  // namespace grasp::geometry
