#include "geometry/mesh_loader.h"

#include <assimp/Exporter.hpp>
#include <assimp/scene.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/temp_dir.h"

#include <filesystem>
#include <fstream>

#include "geometry/mesh_validation.h"
#include "tests/geometry/analytic_meshes.h"

namespace grasp::geometry {
namespace {

using Eigen::Vector3d;
using ::testing::Contains;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

/// A directory for the test's files.
struct TempDir : grasp::testing::TempDir {
  TempDir() : grasp::testing::TempDir("mesh_loader_test") {}
};

// A unit cube with a vertex per face corner (24 for 8 positions), as OBJ exporters write
// when normals differ per face.
std::string CubeObj(double size) {
  std::string s;
  const TriangleMesh box = testing::MakeBox(Vector3d::Constant(size / 2));
  for (Eigen::Index f = 0; f < box.num_faces(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const Vector3d p = box.Corner(f, k);
      s += "v " + std::to_string(p.x()) + " " + std::to_string(p.y()) + " " + std::to_string(p.z()) + "\n";
    }
  }
  for (Eigen::Index f = 0; f < box.num_faces(); ++f) {
    s += "f " + std::to_string(3 * f + 1) + " " + std::to_string(3 * f + 2) + " " + std::to_string(3 * f + 3) + "\n";
  }
  return s;
}

TEST(MeshLoaderTest, ObjIsWeldedScaledAndValid) {
  TempDir dir;
  const LoadedMesh m = LoadMesh(dir.Write("cube.obj", CubeObj(100.0)), {MetresPer(LengthUnit::kMillimetre)});
  EXPECT_EQ(m.mesh.num_faces(), 12);
  EXPECT_EQ(m.mesh.num_vertices(), 8);
  EXPECT_EQ(m.report.duplicate_vertices, 28);  // 36 corners, 8 positions
  EXPECT_EQ(m.report.meshes, 1);
  EXPECT_NEAR(m.mesh.V.maxCoeff(), 0.05, 1e-12);
  TriangleMesh mesh = m.mesh;
  const MeshReport r = OrientAndValidate(&mesh);
  EXPECT_TRUE(r.watertight);
  EXPECT_NEAR(r.mass->volume, 1e-3, 1e-15);
  EXPECT_TRUE(m.report.warnings.empty());
}

TEST(MeshLoaderTest, SuspiciousSizesWarn) {
  TempDir dir;
  const std::string path = dir.Write("cube.obj", CubeObj(100.0));
  EXPECT_THAT(LoadMesh(path).report.warnings, Contains(HasSubstr("units that give a graspable size: mm (173 mm across)")));
  EXPECT_THAT(LoadMesh(path, {1e-6}).report.warnings, Contains(HasSubstr("check the units")));
}

TEST(MeshLoaderTest, DegenerateFacesAreDroppedAndCounted) {
  TempDir dir;
  const std::string text = CubeObj(0.1) +
                           "v 0 0 0\nv 0.01 0 0\nv 0.02 0 0\n"  // collinear
                           "f 37 38 39\nf 1 1 2\n";            // zero area, repeated vertex
  const LoadedMesh m = LoadMesh(dir.Write("cube.obj", text));
  EXPECT_EQ(m.report.degenerate_faces, 2);
  EXPECT_EQ(m.mesh.num_faces(), 12);
  EXPECT_EQ(m.mesh.num_vertices(), 8);  // the sliver's vertices go with it
  EXPECT_THAT(m.report.warnings, Contains(HasSubstr("2 degenerate faces")));
}


TEST(MeshLoaderTest, BadFilesAreNamedErrors) {
  TempDir dir;
  std::filesystem::create_directories(dir.Path("folder.obj"));
  struct Case {
    const char* name;
    std::string path;
    const char* message;
  };
  const Case cases[] = {
      {"missing", dir.Path("nope.obj"), "nope.obj: no such file"},
      {"directory", dir.Path("folder.obj"), "is a directory"},
      {"empty", dir.Write("empty.obj", ""), "empty.obj: is empty"},
      {"unsupported", dir.Write("mesh.xyz123", "v 0 0 0\n"), "unsupported format '.xyz123'"},
      {"no extension", dir.Write("mesh", "v 0 0 0\n"), "unsupported format ''"},
      {"garbage obj", dir.Write("garbage.obj", std::string("\x01\x02\x03 not a mesh\n")), "garbage.obj: "},
      {"truncated stl", dir.Write("bad.stl", "solid x\n facet normal 0 0 1\n  outer loop\n   vertex 0 0"), "bad.stl: "},
      {"garbage ply", dir.Write("bad.ply", "ply\nformat ascii 1.0\nelement vertex 3\nend_header\n1 2\n"), "bad.ply: "},
      {"only lines", dir.Write("lines.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\nl 2 3\n"), "no triangles"},
      {"all degenerate", dir.Write("flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n"), "every face is degenerate"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    EXPECT_THAT([&] { LoadMesh(c.path); }, ThrowsMessage<std::invalid_argument>(HasSubstr(c.message)));
  }
  EXPECT_THAT([&] { LoadMesh(dir.Write("ok.obj", CubeObj(0.1)), {-1.0}); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("scale -1 must be positive")));
}

TEST(MeshLoaderTest, InMemoryArraysAreChecked) {
  const TriangleMesh box = testing::MakeBox(Vector3d(0.1, 0.1, 0.1));
  EXPECT_EQ(MakeMesh(box.V, box.F).mesh.num_faces(), 12);
  Eigen::MatrixX3d V = box.V;
  V(3, 1) = std::nan("");
  EXPECT_THAT([&] { MakeMesh(V, box.F, "arrays"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("arrays: vertex 3 has a non-finite coordinate")));
  Eigen::MatrixX3i F = box.F;
  F(5, 2) = 8;
  EXPECT_THAT([&] { MakeMesh(box.V, F, "arrays"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("face 5 refers to vertex 8, but there are 8")));
  EXPECT_THAT([&] { MakeMesh(box.V, Eigen::MatrixX3i(0, 3), "arrays"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("no triangles")));
}

/// A scene of two boxes under child nodes that translate them, built for assimp's exporter.
std::unique_ptr<aiScene> TwoBoxScene() {
  auto scene = std::make_unique<aiScene>();
  scene->mMaterials = new aiMaterial*[1]{new aiMaterial};
  scene->mNumMaterials = 1;
  scene->mNumMeshes = 2;
  scene->mMeshes = new aiMesh*[2];
  const TriangleMesh box = testing::MakeBox(Vector3d(0.01, 0.02, 0.03));
  for (int i = 0; i < 2; ++i) {
    aiMesh* mesh = new aiMesh;
    mesh->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
    mesh->mNumVertices = static_cast<unsigned>(box.num_vertices());
    mesh->mVertices = new aiVector3D[mesh->mNumVertices];
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      mesh->mVertices[v] = aiVector3D(box.V(v, 0), box.V(v, 1), box.V(v, 2));
    }
    mesh->mNumFaces = static_cast<unsigned>(box.num_faces());
    mesh->mFaces = new aiFace[mesh->mNumFaces];
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      mesh->mFaces[f].mNumIndices = 3;
      mesh->mFaces[f].mIndices = new unsigned[3]{unsigned(box.F(f, 0)), unsigned(box.F(f, 1)), unsigned(box.F(f, 2))};
    }
    scene->mMeshes[i] = mesh;
  }
  scene->mRootNode = new aiNode("root");
  scene->mRootNode->mNumChildren = 2;
  scene->mRootNode->mChildren = new aiNode*[2];
  for (int i = 0; i < 2; ++i) {
    aiNode* child = new aiNode(i == 0 ? "left" : "right");
    child->mParent = scene->mRootNode;
    child->mNumMeshes = 1;
    child->mMeshes = new unsigned[1]{unsigned(i)};
    aiMatrix4x4::Translation(aiVector3D(i == 0 ? -0.1f : 0.2f, 0, 0.05f), child->mTransformation);
    scene->mRootNode->mChildren[i] = child;
  }
  return scene;
}

TEST(MeshLoaderTest, SceneMeshesAreMergedWithTheirNodeTransforms) {
  const auto scene = TwoBoxScene();
  Assimp::Exporter exporter;
  for (const char* format : {"collada", "glb2"}) {
    SCOPED_TRACE(format);
    const aiExportDataBlob* blob = exporter.ExportToBlob(scene.get(), format);
    ASSERT_NE(blob, nullptr) << exporter.GetErrorString();
    const LoadedMesh m = LoadMeshFromMemory(blob->data, blob->size, std::string(format) == "collada" ? "dae" : "glb",
                                            "scene");
    EXPECT_EQ(m.report.meshes, 2);
    EXPECT_EQ(m.mesh.num_faces(), 24);
    TriangleMesh mesh = m.mesh;
    const MeshReport r = OrientAndValidate(&mesh);
    EXPECT_EQ(r.components, 2);
    EXPECT_NEAR(r.bounds.min().x(), -0.11, 1e-6);
    EXPECT_NEAR(r.bounds.max().x(), 0.21, 1e-6);
    EXPECT_NEAR(r.bounds.min().z(), 0.02, 1e-6);
    EXPECT_NEAR(r.mass->volume, 2 * 0.02 * 0.04 * 0.06, 1e-9);
  }
}

TEST(MeshLoaderTest, StlAndPlyRoundTripThroughAssimp) {
  const auto scene = TwoBoxScene();
  Assimp::Exporter exporter;
  for (const auto& [format, hint] : {std::pair{"stl", "stl"}, {"stlb", "stl"}, {"ply", "ply"}, {"plyb", "ply"}, {"obj", "obj"}}) {
    SCOPED_TRACE(format);
    const aiExportDataBlob* blob = exporter.ExportToBlob(scene.get(), format);
    ASSERT_NE(blob, nullptr) << exporter.GetErrorString();
    const LoadedMesh m = LoadMeshFromMemory(blob->data, blob->size, hint, format);
    EXPECT_EQ(m.mesh.num_faces(), 24);
    EXPECT_EQ(m.mesh.num_vertices(), 16);  // STL stores corners per face: welded back
  }
}

}  // namespace
}  // namespace grasp::geometry
