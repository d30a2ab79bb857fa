// The in-process OBJ reader (tinyobjloader for the faces, std::from_chars for the
// coordinates) against assimp, which read OBJ files before it, and strtod: correctly rounded
// double coordinates, the same triangles from polygons, and errors that name the file or face.
#include "geometry/obj_import.h"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <random>
#include <fstream>
#include <set>
#include <sstream>

#include "geometry/mesh_loader.h"
#include "tests/temp_dir.h"

namespace grasp::geometry {
namespace {

using Eigen::Vector3d;
using ::testing::Contains;
using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::ThrowsMessage;

/// The corner positions of every triangle, in face order, as assimp reads the file (what
/// LoadMesh() used for OBJ before tinyobjloader).
std::vector<Vector3d> AssimpCorners(const std::string& text) {
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFileFromMemory(text.data(), text.size(), aiProcess_Triangulate | aiProcess_SortByPType, "obj");
  std::vector<Vector3d> corners;
  if (scene == nullptr) return corners;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh& mesh = *scene->mMeshes[m];
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      if (mesh.mFaces[f].mNumIndices != 3) continue;
      for (int k = 0; k < 3; ++k) {
        const aiVector3D& p = mesh.mVertices[mesh.mFaces[f].mIndices[k]];
        corners.emplace_back(p.x, p.y, p.z);
      }
    }
  }
  return corners;
}

std::vector<Vector3d> Corners(const TriangleSoup& soup) {
  std::vector<Vector3d> corners;
  for (const Eigen::Vector3i& f : soup.faces) {
    for (int k = 0; k < 3; ++k) corners.push_back(soup.points[static_cast<std::size_t>(f[k])]);
  }
  return corners;
}

std::string Read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// Area of a triangle soup (m²): a fan that overlaps itself counts twice.
double Area(const TriangleSoup& soup) {
  double area = 0;
  for (const Eigen::Vector3i& f : soup.faces) {
    area += 0.5 * (soup.points[f[1]] - soup.points[f[0]]).cross(soup.points[f[2]] - soup.points[f[0]]).norm();
  }
  return area;
}

/// Each "v" line's first three fields, as strtod reads them (correctly rounded to double).
std::vector<Vector3d> StrtodVertices(const std::string& text) {
  std::istringstream lines(text);
  std::string line;
  std::vector<Vector3d> v;
  while (std::getline(lines, line)) {
    if (line.rfind("v ", 0) != 0) continue;
    std::istringstream fields(line.substr(2));
    std::string field;
    Vector3d p = Vector3d::Zero();
    for (int k = 0; k < 3 && fields >> field; ++k) p[k] = std::strtod(field.c_str(), nullptr);
    v.push_back(p);
  }
  return v;
}

/// One float ulp at |x|.
double FloatUlp(double x) {
  const float f = std::abs(static_cast<float>(x));
  return static_cast<double>(std::nextafter(f, 2 * f + 1) - f);
}

TEST(ObjImportTest, YcbScansReadAsAssimpReadThemInDouble) {
  for (const char* name : {"ycb_006_mustard_bottle", "ycb_025_mug", "ycb_035_power_drill", "ref_stanford_bunny"}) {
    SCOPED_TRACE(name);
    const std::string text = Read(std::string(GRASP_SHARED_MESHES) + "/" + name + ".obj");
    ASSERT_FALSE(text.empty());
    const TriangleSoup soup = ImportObjSoup(text, name, 1.0);
    EXPECT_EQ(soup.meshes, 1);
    EXPECT_THAT(soup.warnings, IsEmpty());
    // The vertices are strtod's, bit for bit; the triangles are assimp's, in its order, with
    // its float coordinates at most one float ulp from ours rounded to float.
    EXPECT_EQ(soup.points, StrtodVertices(text));
    const std::vector<Vector3d> assimp = AssimpCorners(text), ours = Corners(soup);
    ASSERT_EQ(assimp.size(), ours.size());
    std::size_t beyond = 0;
    for (std::size_t i = 0; i < ours.size(); ++i)
      for (int k = 0; k < 3; ++k)
        beyond += std::abs(static_cast<double>(static_cast<float>(ours[i][k])) - assimp[i][k]) > FloatUlp(ours[i][k]);
    EXPECT_EQ(beyond, 0u);
  }
}

TEST(ObjImportTest, CoordinatesAreCorrectlyRoundedDoubles) {
  // The coordinate, read as a float before: -0.06286511570215225.
  const TriangleSoup one = ImportObjSoup("v -0.062865114925476906 1e-320 +2.5E3\n", "one", 1.0);
  ASSERT_EQ(one.points.size(), 1u);
  EXPECT_EQ(one.points[0], Vector3d(-0.062865114925476906, std::strtod("1e-320", nullptr), 2500.0));
  // Seeded doubles of every magnitude a mesh has, written with 17 significant digits (which
  // round-trip), read back bit for bit, and equal to strtod's.
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-12, 6);
  std::vector<double> values;
  std::string text;
  char buffer[64];
  for (int i = 0; i < 3000; ++i) {
    values.push_back(std::ldexp(mantissa(random), 3 * exponent(random)));
    std::snprintf(buffer, sizeof buffer, "%.17g", values.back());
    text += (i % 3 == 0 ? "v " : " ") + std::string(buffer) + (i % 3 == 2 ? "\n" : "");
  }
  const TriangleSoup soup = ImportObjSoup(text, "seeded", 1.0);
  ASSERT_EQ(soup.points.size(), 1000u);
  const std::vector<Vector3d> strtod = StrtodVertices(text);
  for (std::size_t v = 0; v < 1000; ++v)
    for (int k = 0; k < 3; ++k) {
      ASSERT_EQ(soup.points[v][k], values[3 * v + static_cast<std::size_t>(k)]) << v;
      ASSERT_EQ(soup.points[v][k], strtod[v][k]) << v;
    }
  // Spot the cow: assimp's fast_atof rounds 40 of its 8790 coordinates one float ulp off the
  // correctly rounded float (strtof), so assimp's reading is no reference to within an ulp.
  const std::string cow = Read(std::string(GRASP_SHARED_MESHES) + "/ref_spot.obj");
  const TriangleSoup spot = ImportObjSoup(cow, "spot", 1.0);
  EXPECT_EQ(spot.points, StrtodVertices(cow));
  const std::vector<Vector3d> assimp = AssimpCorners(cow), ours = Corners(spot);
  ASSERT_EQ(assimp.size(), ours.size());
  std::size_t assimp_off = 0;
  for (std::size_t i = 0; i < ours.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      const float a = static_cast<float>(assimp[i][k]), b = static_cast<float>(ours[i][k]);
      EXPECT_LE(std::abs(a - b), std::abs(std::nextafter(b, 2 * b + 1) - b)) << i;
      assimp_off += a != b;
    }
  }
  EXPECT_GT(assimp_off, 0u);  // the two parsers do differ here, by an ulp
}

TEST(ObjImportTest, PolygonsAreTriangulatedAsAssimpDoes) {
  struct Case {
    const char* name;
    std::string text;
    std::size_t triangles;
    double area;
  };
  const Case cases[] = {
      {"convex quad", "v 0 0 0\nv 2 0 0\nv 2 1 0\nv 0 1 0\nf 1 2 3 4\n", 2, 2.0},
      // A dart: corner 3 is reflex; a fan from corner 1 would cover area outside it.
      {"concave quad", "v 0 0 0\nv 2 1 0\nv 0 2 0\nv 1 1 0\nf 1 2 3 4\n", 2, 1.0},
      {"convex hexagon", "v 1 0 0\nv 2 0 0\nv 3 1 0\nv 2 2 0\nv 1 2 0\nv 0 1 0\nf 1 2 3 4 5 6\n", 4, 4.0},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const TriangleSoup soup = ImportObjSoup(c.text, c.name, 1.0);
    EXPECT_EQ(soup.faces.size(), c.triangles);
    EXPECT_NEAR(Area(soup), c.area, 1e-12);
    EXPECT_THAT(soup.warnings, IsEmpty());
    // The same triangles as assimp's (as sets of corners; the order within may differ).
    const std::vector<Vector3d> ours = Corners(soup), theirs = AssimpCorners(c.text);
    ASSERT_EQ(ours.size(), theirs.size());
    auto as_set = [](const std::vector<Vector3d>& corners) {
      std::multiset<std::set<std::vector<double>>> triangles;
      for (std::size_t t = 0; t < corners.size(); t += 3) {
        std::set<std::vector<double>> tri;
        for (int k = 0; k < 3; ++k) tri.insert({corners[t + k].x(), corners[t + k].y(), corners[t + k].z()});
        triangles.insert(tri);
      }
      return triangles;
    };
    if (std::string(c.name) != "convex hexagon") {  // assimp ear-clips n-gons
      EXPECT_EQ(as_set(ours), as_set(theirs));
    }
  }
  // An L-shaped hexagon has a reflex corner: fanned, and said so.
  const TriangleSoup l_shape = ImportObjSoup("v 0 0 0\nv 2 0 0\nv 2 1 0\nv 1 1 0\nv 1 2 0\nv 0 2 0\nf 1 2 3 4 5 6\n", "l", 1.0);
  EXPECT_EQ(l_shape.faces.size(), 4u);
  EXPECT_THAT(l_shape.warnings, Contains(HasSubstr("1 non-convex polygons fan-triangulated")));
}

TEST(ObjImportTest, IndicesGroupsLinesAndScale) {
  const std::string text =
      "mtllib missing.mtl\n"  // not read: no error for a material file that is not there
      "o first\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"
      "o second\nv 0 0 1\nv 1 0 1\nv 0 1 1\nf -3 -2 -1\nl 1 4\np 2\n";
  const TriangleSoup soup = ImportObjSoup(text, "groups.obj", 0.001);
  EXPECT_EQ(soup.meshes, 2);
  ASSERT_EQ(soup.faces.size(), 2u);
  EXPECT_EQ(soup.faces[1], Eigen::Vector3i(3, 4, 5));  // relative indices
  EXPECT_EQ(soup.points[4], Vector3d(0.001, 0, 0.001));
  EXPECT_EQ(soup.points_and_lines, 2);
}

TEST(ObjImportTest, BadIndicesAreNamedErrors) {
  grasp::testing::TempDir dir("obj_import_test");
  // Out of range (also beyond the start by a relative index): MakeMesh() names the face.
  EXPECT_THAT([&] { LoadMesh(dir.Write("far.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 9\n")); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("far.obj: face 1 refers to vertex 8, but there are 3")));
  EXPECT_THAT([&] { LoadMesh(dir.Write("rel.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n")); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("rel.obj: face 0 refers to vertex -1")));
  // tinyobjloader reads these as 0 (or "1.5abc" as 1.5); they are errors naming the vertex
  // (zeros that are zeros are fine, "+0" included).
  for (const auto& [coordinate, message] : {std::pair{"nan", "vertex 2 has a non-finite coordinate ('nan')"},
                                            {"-inf", "vertex 2 has a non-finite coordinate ('-inf')"},
                                            {"1e999", "vertex 2 has a non-finite coordinate ('1e999')"},
                                            {"zero", "vertex 2 has a coordinate that is not a number ('zero')"},
                                            {"0x", "vertex 2 has a coordinate that is not a number ('0x')"},
                                            {"1.5abc", "vertex 2 has a coordinate that is not a number ('1.5abc')"},
                                            {"", "vertex 2 has 2 coordinates, not 3"}}) {
    SCOPED_TRACE(coordinate);
    const std::string text = std::string("v 0 0 0\n v\t1 +0 0.0\r\nv 0 1 ") + coordinate + "\nf 1 2 3\n";
    EXPECT_THAT([&] { LoadMesh(dir.Write("bad.obj", text)); }, ThrowsMessage<std::invalid_argument>(HasSubstr(message)));
  }
  // Old Mac line ends (CR only) split lines too.
  EXPECT_THAT([&] { LoadMesh(dir.Write("cr.obj", "v 0 0 0\rv 1 0 0\rv 0 1 nan\rf 1 2 3\r")); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("vertex 2 has a non-finite coordinate ('nan')")));
  EXPECT_EQ(LoadMesh(dir.Write("zeros.obj", "v 0 0 0\n v\t1 +0 0.0\r\nv 0 1 -0e5\nf 1 2 3\n")).mesh.num_faces(), 1);
  // A quad with a bad index is not looked at for its reflex corner (no out-of-range read).
  EXPECT_THAT([&] { LoadMesh(dir.Write("quad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3 7\n")); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("quad.obj: face 1 refers to vertex 6")));
}

TEST(ObjImportTest, FileAndMemoryAndFormatNames) {
  grasp::testing::TempDir dir("obj_import_test");
  const std::string text = "v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nv 0 0 0.1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
  const LoadedMesh file = LoadMesh(dir.Write("tetra.OBJ", text));
  const LoadedMesh memory = LoadMeshFromMemory(text.data(), text.size(), "obj", "tetra");
  EXPECT_EQ(file.mesh.V, memory.mesh.V);
  EXPECT_EQ(file.mesh.F, memory.mesh.F);
  EXPECT_TRUE(IsObjFormat(".OBJ"));
  EXPECT_TRUE(IsObjFormat("obj"));
  EXPECT_FALSE(IsObjFormat("objx"));
  EXPECT_FALSE(IsObjFormat(""));
}

}  // namespace
}  // namespace grasp::geometry
