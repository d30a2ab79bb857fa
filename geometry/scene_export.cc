#include "geometry/scene_export.h"

#include <assimp/Exporter.hpp>
#include <assimp/material.h>
#include <assimp/scene.h>

#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <memory>
#include <stdexcept>

namespace grasp::geometry {
namespace {

/// A UV sphere (rings × segments) or, with length > 0, a capsule along +z from the origin.
TriangleMesh MakeCapsule(double radius, double length, int rings = 8, int segments = 16) {
  TriangleMesh m;
  const int rows = 2 * rings + 1;  // latitude rows from the south pole to the north pole
  m.V.resize(rows * segments, 3);
  for (int r = 0; r < rows; ++r) {
    const double theta = M_PI * r / (rows - 1) - M_PI / 2;  // -π/2 .. π/2
    const double z = radius * std::sin(theta) + (r >= rings ? length : 0.0);
    for (int s = 0; s < segments; ++s) {
      const double phi = 2 * M_PI * s / segments;
      m.V.row(r * segments + s) << radius * std::cos(theta) * std::cos(phi), radius * std::cos(theta) * std::sin(phi), z;
    }
  }
  m.F.resize(2 * (rows - 1) * segments, 3);
  int f = 0;
  for (int r = 0; r + 1 < rows; ++r)
    for (int s = 0; s < segments; ++s) {
      const int a = r * segments + s, b = r * segments + (s + 1) % segments;
      const int c = a + segments, d = b + segments;
      m.F.row(f++) << a, b, d;
      m.F.row(f++) << a, d, c;
    }
  return m;
}

aiMesh* ToAiMesh(const TriangleMesh& mesh, const std::string& name, unsigned material) {
  auto* out = new aiMesh();
  out->mName = name;
  out->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  out->mMaterialIndex = material;
  out->mNumVertices = static_cast<unsigned>(mesh.num_vertices());
  out->mVertices = new aiVector3D[out->mNumVertices];
  for (unsigned v = 0; v < out->mNumVertices; ++v)
    out->mVertices[v] = aiVector3D(static_cast<ai_real>(mesh.V(v, 0)), static_cast<ai_real>(mesh.V(v, 1)),
                                   static_cast<ai_real>(mesh.V(v, 2)));
  out->mNumFaces = static_cast<unsigned>(mesh.num_faces());
  out->mFaces = new aiFace[out->mNumFaces];
  for (unsigned f = 0; f < out->mNumFaces; ++f) {
    out->mFaces[f].mNumIndices = 3;
    out->mFaces[f].mIndices = new unsigned[3];
    for (int k = 0; k < 3; ++k) out->mFaces[f].mIndices[k] = static_cast<unsigned>(mesh.F(f, k));
  }
  return out;
}

aiMaterial* MakeMaterial(const char* name, float r, float g, float b) {
  auto* material = new aiMaterial();
  const aiString n(name);
  material->AddProperty(&n, AI_MATKEY_NAME);
  const aiColor4D colour(r, g, b, 1.0f);
  material->AddProperty(&colour, 1, AI_MATKEY_COLOR_DIFFUSE);
  material->AddProperty(&colour, 1, AI_MATKEY_BASE_COLOR);
  return material;
}

TriangleMesh Placed(TriangleMesh m, const Eigen::Vector3d& origin, const Eigen::Vector3d& axis) {
  const Eigen::Matrix3d R = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis).toRotationMatrix();
  for (Eigen::Index v = 0; v < m.num_vertices(); ++v) m.V.row(v) = (R * m.V.row(v).transpose() + origin).transpose();
  return m;
}

}  // namespace

std::string ExportGraspScene(const TriangleMesh& object, const std::vector<SceneFinger>& fingers,
                             const std::string& format_id, const std::vector<SceneBody>& bodies) {
  Assimp::Exporter exporter;
  bool known = false;
  for (std::size_t i = 0; i < exporter.GetExportFormatCount(); ++i)
    known = known || format_id == exporter.GetExportFormatDescription(i)->id;
  if (!known) throw std::invalid_argument("unknown scene export format \"" + format_id + "\"");

  std::vector<aiMesh*> meshes{ToAiMesh(object, "object", 0)};
  std::map<int, std::vector<unsigned>> by_grasp;
  std::map<int, int> count;
  for (const SceneFinger& f : fingers) {
    const int i = count[f.grasp]++;
    const std::string prefix = "grasp" + std::to_string(f.grasp);
    by_grasp[f.grasp].push_back(static_cast<unsigned>(meshes.size()));
    meshes.push_back(ToAiMesh(Placed(MakeCapsule(f.tip_radius, 0), f.c_O, f.approach), prefix + "_tip" + std::to_string(i), 1));
    if (f.link_length > 0) {
      by_grasp[f.grasp].push_back(static_cast<unsigned>(meshes.size()));
      meshes.push_back(ToAiMesh(Placed(MakeCapsule(f.link_radius, f.link_length), f.c_O, f.approach),
                                prefix + "_link" + std::to_string(i), 2));
    }
  }

  for (const SceneBody& b : bodies) {
    by_grasp[b.grasp].push_back(static_cast<unsigned>(meshes.size()));
    meshes.push_back(ToAiMesh(b.mesh, "grasp" + std::to_string(b.grasp) + "_" + b.name, 3));
  }

  // The scene owns everything from here on and frees it in its destructor.
  auto scene = std::make_unique<aiScene>();
  scene->mNumMaterials = 4;
  scene->mMaterials = new aiMaterial*[4]{MakeMaterial("object", 0.8f, 0.8f, 0.75f), MakeMaterial("fingertip", 0.85f, 0.2f, 0.15f),
                                         MakeMaterial("link", 0.2f, 0.35f, 0.8f), MakeMaterial("hand", 0.55f, 0.6f, 0.7f)};
  scene->mNumMeshes = static_cast<unsigned>(meshes.size());
  scene->mMeshes = new aiMesh*[meshes.size()];
  for (std::size_t i = 0; i < meshes.size(); ++i) scene->mMeshes[i] = meshes[i];
  scene->mRootNode = new aiNode("scene");
  std::vector<aiNode*> children;
  auto* object_node = new aiNode("object");
  object_node->mNumMeshes = 1;
  object_node->mMeshes = new unsigned[1]{0};
  children.push_back(object_node);
  for (const auto& [grasp, ids] : by_grasp) {
    auto* node = new aiNode("grasp" + std::to_string(grasp));
    node->mNumMeshes = static_cast<unsigned>(ids.size());
    node->mMeshes = new unsigned[ids.size()];
    for (std::size_t i = 0; i < ids.size(); ++i) node->mMeshes[i] = ids[i];
    children.push_back(node);
  }
  scene->mRootNode->addChildren(static_cast<unsigned>(children.size()), children.data());

  const aiExportDataBlob* blob = exporter.ExportToBlob(scene.get(), format_id);
  if (!blob) throw std::runtime_error(std::string("scene export failed: ") + exporter.GetErrorString());
  // glTF 2 writes one blob (glb) or a .gltf with a .bin beside it: keep the first, the file.
  return std::string(static_cast<const char*>(blob->data), blob->size);
}

}  // namespace grasp::geometry
