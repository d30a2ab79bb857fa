#include "geometry/scene_export.h"

#include <assimp/Exporter.hpp>
#include <assimp/material.h>
#include <assimp/scene.h>

#include <Eigen/Geometry>
#include <cmath>
#include <algorithm>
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

/// A closed cone-capped cylinder along +z from 0: radius r up to z0, then a cone of radius
/// r_cone from z0 to z1.
TriangleMesh MakeShaftAndCone(double r, double z0, double r_cone, double z1, int segments = 12) {
  TriangleMesh m;
  // rings: shaft bottom, shaft top, cone base; then the bottom centre and the apex
  m.V.resize(3 * segments + 2, 3);
  for (int s = 0; s < segments; ++s) {
    const double phi = 2 * M_PI * s / segments, c = std::cos(phi), sn = std::sin(phi);
    m.V.row(s) << r * c, r * sn, 0.0;
    m.V.row(segments + s) << r * c, r * sn, z0;
    m.V.row(2 * segments + s) << r_cone * c, r_cone * sn, z0;
  }
  const int bottom = 3 * segments, apex = 3 * segments + 1;
  m.V.row(bottom) << 0.0, 0.0, 0.0;
  m.V.row(apex) << 0.0, 0.0, z1;
  m.F.resize(6 * segments, 3);
  int f = 0;
  for (int s = 0; s < segments; ++s) {
    const int a = s, b = (s + 1) % segments;
    m.F.row(f++) << bottom, b, a;                                    // bottom cap
    m.F.row(f++) << a, b, segments + b;                              // shaft
    m.F.row(f++) << a, segments + b, segments + a;
    m.F.row(f++) << segments + a, segments + b, 2 * segments + b;    // the cone's base ring
    m.F.row(f++) << segments + a, 2 * segments + b, 2 * segments + a;
    m.F.row(f++) << 2 * segments + a, 2 * segments + b, apex;        // cone
  }
  return m;
}

}  // namespace

TriangleMesh MakeArrowMesh(const Eigen::Vector3d& tail, const Eigen::Vector3d& head, double radius) {
  const Eigen::Vector3d d = head - tail;
  const double length = d.norm();
  if (!(length > 0)) return {};
  const double cone = std::min(0.25 * length, 8 * radius);
  return Placed(MakeShaftAndCone(radius, length - cone, 2 * radius, length), tail, d / length);
}

TriangleMesh MakeTableMesh(const Eigen::Vector3d& nhat, double offset, const Eigen::Vector3d& centre, double half_size) {
  const Eigen::Vector3d c = centre + (offset - nhat.dot(centre)) * nhat;
  const Eigen::Vector3d u = nhat.unitOrthogonal(), v = nhat.cross(u);
  const double t = 0.02 * half_size;
  TriangleMesh m;
  m.V.resize(8, 3);
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d p = c + ((k & 1) ? half_size : -half_size) * u + ((k & 2) ? half_size : -half_size) * v -
                              ((k & 4) ? t : 0.0) * nhat;
    m.V.row(k) = p.transpose();
  }
  // top (k & 4 == 0) facing +nhat, bottom facing -nhat, and the four sides
  m.F.resize(12, 3);
  m.F << 0, 1, 3, 0, 3, 2, 4, 7, 5, 4, 6, 7, 0, 4, 5, 0, 5, 1, 2, 3, 7, 2, 7, 6, 0, 2, 6, 0, 6, 4, 1, 5, 7, 1, 7, 3;
  return m;
}

std::string ExportGraspScene(const TriangleMesh& object, const std::vector<SceneFinger>& fingers,
                             const std::string& format_id, const std::vector<SceneBody>& bodies,
                             double metres_per_unit) {
  Assimp::Exporter exporter;
  bool known = false;
  for (std::size_t i = 0; i < exporter.GetExportFormatCount(); ++i)
    known = known || format_id == exporter.GetExportFormatDescription(i)->id;
  if (!known) throw std::invalid_argument("unknown scene export format \"" + format_id + "\"");
  if (!(metres_per_unit > 0) || !std::isfinite(metres_per_unit))
    throw std::invalid_argument("scene export: metres per unit " + std::to_string(metres_per_unit) + " must be > 0");
  const double scale = 1.0 / metres_per_unit;
  auto in_units = [scale](TriangleMesh m) {
    m.V *= scale;
    return m;
  };

  std::vector<aiMesh*> meshes{ToAiMesh(in_units(object), "object", 0)};
  // The groups in the order they first appear, each with its parts (a child node each, so
  // that a viewer toggles a grasp's normals or forces apart from its fingers) and their meshes.
  using Part = std::pair<std::string, std::vector<unsigned>>;
  std::vector<std::pair<std::string, std::vector<Part>>> groups;
  auto part = [&groups](const std::string& name, const std::string& part_name) -> std::vector<unsigned>& {
    auto g = std::find_if(groups.begin(), groups.end(), [&](const auto& x) { return x.first == name; });
    if (g == groups.end()) g = groups.insert(groups.end(), {name, {}});
    auto p = std::find_if(g->second.begin(), g->second.end(), [&](const Part& x) { return x.first == part_name; });
    if (p == g->second.end()) p = g->second.insert(g->second.end(), {part_name, {}});
    return p->second;
  };
  auto group = [&part](const std::string& name) -> std::vector<unsigned>& { return part(name, "fingers"); };
  static const char* const kPartOf[] = {"object", "fingers", "fingers", "hand", "normals", "forces", "plane"};
  std::map<std::string, int> count;
  for (const SceneFinger& f : fingers) {
    const int i = count[f.group]++;
    group(f.group).push_back(static_cast<unsigned>(meshes.size()));
    meshes.push_back(ToAiMesh(in_units(Placed(MakeCapsule(f.tip_radius, 0), f.c_O, f.approach)),
                              f.group + "_tip" + std::to_string(i), 1));
    if (f.link_length > 0) {
      group(f.group).push_back(static_cast<unsigned>(meshes.size()));
      meshes.push_back(ToAiMesh(in_units(Placed(MakeCapsule(f.link_radius, f.link_length), f.c_O, f.approach)),
                                f.group + "_link" + std::to_string(i), 2));
    }
  }
  for (const SceneBody& b : bodies) {
    if (b.mesh.num_faces() == 0) continue;
    part(b.group, kPartOf[static_cast<int>(b.material)]).push_back(static_cast<unsigned>(meshes.size()));
    meshes.push_back(ToAiMesh(in_units(b.mesh), b.group + "_" + b.name, static_cast<unsigned>(b.material)));
  }

  // The scene owns everything from here on and frees it in its destructor.
  auto scene = std::make_unique<aiScene>();
  // In the order of SceneMaterial.
  scene->mNumMaterials = 7;
  scene->mMaterials = new aiMaterial*[7]{MakeMaterial("object", 0.8f, 0.8f, 0.75f), MakeMaterial("fingertip", 0.85f, 0.2f, 0.15f),
                                         MakeMaterial("link", 0.2f, 0.35f, 0.8f), MakeMaterial("hand", 0.55f, 0.6f, 0.7f),
                                         MakeMaterial("normal", 0.12f, 0.62f, 0.33f), MakeMaterial("force", 0.75f, 0.22f, 0.17f),
                                         MakeMaterial("table", 0.66f, 0.54f, 0.38f)};
  scene->mNumMeshes = static_cast<unsigned>(meshes.size());
  scene->mMeshes = new aiMesh*[meshes.size()];
  for (std::size_t i = 0; i < meshes.size(); ++i) scene->mMeshes[i] = meshes[i];
  scene->mRootNode = new aiNode(metres_per_unit == 1.0 ? std::string("scene (m)")
                                                       : "scene (units of " + std::to_string(metres_per_unit) + " m)");
  std::vector<aiNode*> children;
  auto* object_node = new aiNode("object");
  object_node->mNumMeshes = 1;
  object_node->mMeshes = new unsigned[1]{0};
  children.push_back(object_node);
  for (const auto& [name, parts] : groups) {
    auto* node = new aiNode(name);
    std::vector<aiNode*> part_nodes;
    for (const auto& [part_name, ids] : parts) {
      auto* part_node = new aiNode(name + "_" + part_name);
      part_node->mNumMeshes = static_cast<unsigned>(ids.size());
      part_node->mMeshes = new unsigned[ids.size()];
      for (std::size_t i = 0; i < ids.size(); ++i) part_node->mMeshes[i] = ids[i];
      part_nodes.push_back(part_node);
    }
    node->addChildren(static_cast<unsigned>(part_nodes.size()), part_nodes.data());
    children.push_back(node);
  }
  scene->mRootNode->addChildren(static_cast<unsigned>(children.size()), children.data());

  const aiExportDataBlob* blob = exporter.ExportToBlob(scene.get(), format_id);
  if (!blob) throw std::runtime_error(std::string("scene export failed: ") + exporter.GetErrorString());
  // glTF 2 writes one blob (glb) or a .gltf with a .bin beside it: keep the first, the file.
  return std::string(static_cast<const char*>(blob->data), blob->size);
}

}  // namespace grasp::geometry
