#include "geometry/collision_shape.h"

#include <fcl/fcl.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "geometry/collision_shape_impl.h"

namespace grasp::geometry {
namespace {

void CheckSize(double value, const char* what) {
  if (!std::isfinite(value) || value <= 0)
    throw std::invalid_argument(std::string("collision shape: ") + what + " = " + std::to_string(value) +
                                ": must be finite and > 0 m");
}

/// A latitude-longitude sphere (or, with `cylinder`, a closed prism) of `segments` sides.
TriangleMesh Revolved(double radius, double length, bool cylinder, int segments = 16, int rings = 8) {
  TriangleMesh m;
  std::vector<Eigen::Vector3d> v;
  std::vector<Eigen::Vector3i> f;
  if (cylinder) {
    for (int z = 0; z < 2; ++z)
      for (int s = 0; s < segments; ++s) {
        const double a = 2 * M_PI * s / segments;
        v.emplace_back(radius * std::cos(a), radius * std::sin(a), (z - 0.5) * length);
      }
    v.emplace_back(0, 0, -0.5 * length);
    v.emplace_back(0, 0, 0.5 * length);
    const int bottom = 2 * segments, top = bottom + 1;
    for (int s = 0; s < segments; ++s) {
      const int a = s, b = (s + 1) % segments;
      f.emplace_back(a, b, segments + b);
      f.emplace_back(a, segments + b, segments + a);
      f.emplace_back(bottom, b, a);
      f.emplace_back(top, segments + a, segments + b);
    }
  } else {
    v.emplace_back(0, 0, -radius);
    for (int r = 1; r < rings; ++r) {
      const double polar = M_PI * r / rings;
      for (int s = 0; s < segments; ++s) {
        const double a = 2 * M_PI * s / segments;
        v.emplace_back(radius * std::sin(polar) * std::cos(a), radius * std::sin(polar) * std::sin(a),
                       -radius * std::cos(polar));
      }
    }
    v.emplace_back(0, 0, radius);
    const int last = static_cast<int>(v.size()) - 1;
    auto at = [&](int ring, int s) { return 1 + (ring - 1) * segments + (s % segments); };
    for (int s = 0; s < segments; ++s) {
      f.emplace_back(0, at(1, s + 1), at(1, s));
      f.emplace_back(last, at(rings - 1, s), at(rings - 1, s + 1));
      for (int r = 1; r + 1 < rings; ++r) {
        f.emplace_back(at(r, s), at(r, s + 1), at(r + 1, s + 1));
        f.emplace_back(at(r, s), at(r + 1, s + 1), at(r + 1, s));
      }
    }
  }
  m.V.resize(static_cast<Eigen::Index>(v.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i) m.V.row(static_cast<Eigen::Index>(i)) = v[i].transpose();
  m.F.resize(static_cast<Eigen::Index>(f.size()), 3);
  for (std::size_t i = 0; i < f.size(); ++i) m.F.row(static_cast<Eigen::Index>(i)) = f[i].transpose();
  return m;
}

TriangleMesh BoxTriangles(const Eigen::Vector3d& size) {
  TriangleMesh m;
  m.V.resize(8, 3);
  for (int i = 0; i < 8; ++i)
    m.V.row(i) << ((i & 1) ? 0.5 : -0.5) * size.x(), ((i & 2) ? 0.5 : -0.5) * size.y(), ((i & 4) ? 0.5 : -0.5) * size.z();
  m.F.resize(12, 3);
  m.F << 0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4, 2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5;
  return m;
}

/// An FCL primitive with its local AABB computed once, here: queries only read it (FCL would
/// otherwise write it into the shared geometry per query; collision_shape_impl.h, Placed).
template <typename S>
std::shared_ptr<fcl::CollisionGeometry<S>> Primitive(std::shared_ptr<fcl::CollisionGeometry<S>> shape) {
  shape->computeLocalAABB();
  return shape;
}

}  // namespace

CollisionShape CollisionShape::Sphere(double radius) {
  CheckSize(radius, "sphere radius");
  auto impl = std::make_shared<Impl>();
  impl->kind = Kind::kSphere;
  impl->fcl = Primitive<double>(std::make_shared<fcl::Sphered>(radius));
  impl->fcl_float = Primitive<float>(std::make_shared<fcl::Spheref>(static_cast<float>(radius)));
  impl->triangles = Revolved(radius, 0, false);
  impl->bound_radius = radius;
  return CollisionShape(std::move(impl));
}

CollisionShape CollisionShape::Box(const Eigen::Vector3d& size) {
  for (int i = 0; i < 3; ++i) CheckSize(size[i], "box size");
  auto impl = std::make_shared<Impl>();
  impl->kind = Kind::kBox;
  impl->fcl = Primitive<double>(std::make_shared<fcl::Boxd>(size));
  impl->fcl_float = Primitive<float>(std::make_shared<fcl::Boxf>(size.cast<float>()));
  impl->triangles = BoxTriangles(size);
  impl->bound_radius = 0.5 * size.norm();
  return CollisionShape(std::move(impl));
}

CollisionShape CollisionShape::Cylinder(double radius, double length) {
  CheckSize(radius, "cylinder radius");
  CheckSize(length, "cylinder length");
  auto impl = std::make_shared<Impl>();
  impl->kind = Kind::kCylinder;
  impl->fcl = Primitive<double>(std::make_shared<fcl::Cylinderd>(radius, length));
  impl->fcl_float =
      Primitive<float>(std::make_shared<fcl::Cylinderf>(static_cast<float>(radius), static_cast<float>(length)));
  impl->triangles = Revolved(radius, length, true);
  impl->bound_radius = std::hypot(radius, 0.5 * length);
  return CollisionShape(std::move(impl));
}

CollisionShape CollisionShape::Mesh(const TriangleMesh& mesh) {
  if (mesh.num_faces() == 0 || mesh.num_vertices() == 0 || !mesh.V.allFinite())
    throw std::invalid_argument("collision shape: the mesh has no triangles or a non-finite vertex");
  auto impl = std::make_shared<Impl>();
  impl->kind = Kind::kMesh;
  impl->fcl = BuildBvh<BodyBvh>(mesh);
  impl->triangles = mesh;
  impl->bound_centre = 0.5 * (mesh.V.colwise().minCoeff() + mesh.V.colwise().maxCoeff()).transpose();
  for (Eigen::Index v = 0; v < mesh.num_vertices(); ++v)
    impl->bound_radius = std::max(impl->bound_radius, (mesh.V.row(v).transpose() - impl->bound_centre).norm());
  return CollisionShape(std::move(impl));
}

CollisionShape::Kind CollisionShape::kind() const { return impl_->kind; }
const TriangleMesh& CollisionShape::triangles() const { return impl_->triangles; }

bool BodiesCollide(const CollisionShape& a, const Eigen::Isometry3d& X_a, const CollisionShape& b,
                   const Eigen::Isometry3d& X_b) {
  return Collide(Placed{a.impl().fcl.get(), ToFcl(X_a)}, Placed{b.impl().fcl.get(), ToFcl(X_b)});
}

}  // namespace grasp::geometry
