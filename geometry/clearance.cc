#include "geometry/clearance.h"

#include "geometry/collision_shape_impl.h"

#include <fcl/fcl.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <vector>

namespace grasp::geometry {
namespace {

/// The pose of an FCL capsule (centred, along its local z) for an axis from a to b.
fcl::Transform3d CapsulePose(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  fcl::Transform3d X = fcl::Transform3d::Identity();
  X.translation() = 0.5 * (a + b);
  const Eigen::Vector3d axis = b - a;
  if (axis.norm() > 0.0) {
    X.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis.normalized()).toRotationMatrix();
  }
  return X;
}

fcl::Transform3d At(const Eigen::Vector3d& p) {
  fcl::Transform3d X = fcl::Transform3d::Identity();
  X.translation() = p;
  return X;
}

}  // namespace

/// The object's RSS tree, for a large mesh in parts and in float: its triangles split in
/// space into kParts groups (by the median of their centroids along the longest side of their
/// box, recursively), each with a BVHModel of its own, built in parallel (OpenMP tasks). FCL's
/// build is serial and was most of preparing a 1M-triangle mesh (4-5 s of 6-7). A query
/// visits every part; its answer is a single tree's, since distances and hits are decided
/// triangle by triangle and each triangle is in one part (plans compared, BENCHMARKS.md
/// issue 17; clearance_test.cc). The parts' trees are in float: 72-byte nodes instead of
/// 136, 2n - 1 of them, the largest block of a large plan's memory (285 of 538 MB at 1M
/// triangles); distances then carry float's rounding, about 1e-8 m on an object of 0.1 m
/// (tested against brute force). A mesh under kLargeMesh triangles stays one tree in double,
/// its answers exact to double: at 16k triangles four parts made the fingertip and link
/// queries 1.2× and 1.9× slower and saved nothing (the surface tools, built beside the tree,
/// take as long).
struct ClearanceChecker::Fcl {
  static constexpr int kParts = 4;
  static constexpr Eigen::Index kLargeMesh = 100000;

  template <typename S>
  struct Part {
    std::shared_ptr<ObjectBvh<S>> bvh;  // in O: every query's pose is in O
    // The mesh's face index of each of its triangles (ascending) and vertex index of each of
    // its vertices; both empty for a mesh left whole, whose tree holds them in the mesh's order.
    std::vector<int> faces;
    std::vector<int> vertices;
  };
  // One of the two is filled: the whole tree in double, or the large mesh's parts in float.
  std::vector<Part<double>> parts;
  std::vector<Part<float>> float_parts;
  int num_faces{0};
  int num_vertices{0};
  // The object as one OBBRSS tree of the whole mesh in its own face order (in double, of the
  // trees' vertices), built on the first query of a link mesh (BodyBvh).
  std::once_flag body_tree_once;
  std::shared_ptr<BodyBvh> body_tree;
  fcl::Sphered point{0.0};
  fcl::Spheref float_point{0.0f};

  /// `faces` split in space into `count` groups of about equal size, appended to `groups`.
  static void Split(const Eigen::MatrixX3d& centroid, std::vector<int> faces, int count,
                    std::vector<std::vector<int>>* groups) {
    if (count <= 1) {
      groups->push_back(std::move(faces));
      return;
    }
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (const int f : faces) {
      lo = lo.cwiseMin(centroid.row(f).transpose());
      hi = hi.cwiseMax(centroid.row(f).transpose());
    }
    Eigen::Index axis = 0;
    (hi - lo).maxCoeff(&axis);
    const auto half = static_cast<std::ptrdiff_t>(faces.size() * static_cast<std::size_t>(count / 2) /
                                                  static_cast<std::size_t>(count));
    // Ties by face index: the split does not depend on the library's nth_element.
    std::nth_element(faces.begin(), faces.begin() + half, faces.end(), [&](int a, int b) {
      return centroid(a, axis) < centroid(b, axis) || (centroid(a, axis) == centroid(b, axis) && a < b);
    });
    std::vector<int> upper(faces.begin() + half, faces.end());
    faces.resize(static_cast<std::size_t>(half));
    Split(centroid, std::move(faces), count / 2, groups);
    Split(centroid, std::move(upper), count - count / 2, groups);
  }

  /// The tree of a group of faces, over its own vertices, in the mesh's face order.
  template <typename S>
  static Part<S> Build(const TriangleMesh& mesh, std::vector<int> faces) {
    Part<S> part;
    std::sort(faces.begin(), faces.end());
    std::vector<int> local(static_cast<std::size_t>(mesh.num_vertices()), -1);
    std::vector<fcl::Vector3<S>> vertices;
    std::vector<fcl::Triangle> triangles;
    triangles.reserve(faces.size());
    for (const int f : faces) {
      int corner[3];
      for (int k = 0; k < 3; ++k) {
        const int v = mesh.F(f, k);
        if (local[v] < 0) {
          local[v] = static_cast<int>(part.vertices.size());
          part.vertices.push_back(v);
          vertices.emplace_back(mesh.V.row(v).transpose().template cast<S>());
        }
        corner[k] = local[v];
      }
      triangles.emplace_back(corner[0], corner[1], corner[2]);
    }
    part.bvh = BuildBvh<ObjectBvh<S>>(std::move(vertices), std::move(triangles));
    part.faces = std::move(faces);
    return part;
  }

  explicit Fcl(const TriangleMesh& mesh)
      : num_faces(static_cast<int>(mesh.num_faces())), num_vertices(static_cast<int>(mesh.num_vertices())) {
    point.computeLocalAABB();
    float_point.computeLocalAABB();
    if (mesh.num_faces() < kLargeMesh) {
      Part<double> whole;
      whole.bvh = BuildBvh<ObjectBvh<double>>(mesh);
      parts.push_back(std::move(whole));
      return;
    }
    std::vector<std::vector<int>> groups;
    {
      Eigen::MatrixX3d centroid(mesh.num_faces(), 3);  // freed before the trees are built
      for (Eigen::Index f = 0; f < mesh.num_faces(); ++f)
        centroid.row(f) = (mesh.V.row(mesh.F(f, 0)) + mesh.V.row(mesh.F(f, 1)) + mesh.V.row(mesh.F(f, 2))) / 3.0;
      std::vector<int> all(static_cast<std::size_t>(mesh.num_faces()));
      for (std::size_t f = 0; f < all.size(); ++f) all[f] = static_cast<int>(f);
      Split(centroid, std::move(all), kParts, &groups);
    }
    float_parts.resize(groups.size());
    // Tasks: inside a parallel region (ObjectModel's) the team's idle threads take them;
    // outside one they run in turn. An exception must not leave a task: each keeps its own.
    // Named shared: a task would otherwise get its own copies of these locals (and of the
    // mesh), as firstprivate.
    std::vector<std::exception_ptr> failure(groups.size());
#pragma omp taskloop grainsize(1) shared(mesh, groups, failure)
    for (std::size_t k = 0; k < groups.size(); ++k) {
      try {
        float_parts[k] = Build<float>(mesh, std::move(groups[k]));
      } catch (...) {
        failure[k] = std::current_exception();
      }
    }
    for (const std::exception_ptr& e : failure)
      if (e) std::rethrow_exception(e);
  }

  /// The smallest distance from the point sphere at X to the parts' triangles, lowered from
  /// `*best`: FCL keeps the result's preset distance and prunes what is farther, so each part
  /// after the first starts from the best so far.
  template <typename S>
  static void Distance(const fcl::Sphere<S>& point, const std::vector<Part<S>>& parts, const Eigen::Vector3d& p,
                       S* best) {
    fcl::DistanceRequest<S> request;
    fcl::DistanceResult<S> result;
    result.min_distance = *best;
    fcl::Transform3<S> X = fcl::Transform3<S>::Identity();
    X.translation() = p.cast<S>();
    for (const Part<S>& part : parts)
      fcl::distance(&point, X, part.bvh.get(), fcl::Transform3<S>::Identity(), request, result);
    *best = result.min_distance;
  }

  /// The smallest distance from p to the object, or a value ≥ `bound` if none is nearer.
  double Distance(const Eigen::Vector3d& p, double bound) const {
    double best = bound;
    Distance(point, parts, p, &best);
    if (!float_parts.empty()) {
      // The preset rounded up, never down: a triangle farther than `bound` is never reported
      // nearer than it.
      float preset = static_cast<float>(std::min(bound, static_cast<double>(std::numeric_limits<float>::max())));
      if (static_cast<double>(preset) < bound) preset = std::nextafter(preset, std::numeric_limits<float>::infinity());
      Distance(float_point, float_parts, p, &preset);
      best = std::min(best, static_cast<double>(preset));
    }
    return best;
  }

  template <typename S>
  static bool Hits(const std::vector<Part<S>>& parts, const PlacedIn<S>& shape) {
    for (const Part<S>& part : parts)
      if (Collide(shape, {part.bvh.get(), fcl::Transform3<S>::Identity()})) return true;
    return false;
  }

  /// The object's tree to collide a link mesh with: OBBRSS, of the whole mesh in its order.
  Placed BodyTree() {
    std::call_once(body_tree_once, [this] {
      std::vector<fcl::Vector3d> vertices(static_cast<std::size_t>(num_vertices));
      std::vector<fcl::Triangle> triangles(static_cast<std::size_t>(num_faces));
      auto gather = [&](const auto& part) {
        const auto& bvh = *part.bvh;
        auto vertex = [&](std::size_t v) { return part.vertices.empty() ? static_cast<int>(v) : part.vertices[v]; };
        for (int v = 0; v < bvh.num_vertices; ++v) vertices[vertex(v)] = bvh.vertices[v].template cast<double>();
        for (int t = 0; t < bvh.num_tris; ++t) {
          const fcl::Triangle& local = bvh.tri_indices[t];
          triangles[part.faces.empty() ? t : part.faces[t]] =
              fcl::Triangle(vertex(local[0]), vertex(local[1]), vertex(local[2]));
        }
      };
      for (const Part<double>& part : parts) gather(part);
      for (const Part<float>& part : float_parts) gather(part);
      body_tree = BuildBvh<BodyBvh>(std::move(vertices), std::move(triangles));
    });
    return {body_tree.get(), fcl::Transform3d::Identity()};
  }
};

ClearanceChecker::ClearanceChecker(const TriangleMesh& mesh) : fcl_(std::make_unique<Fcl>(mesh)) {}

ClearanceChecker::~ClearanceChecker() = default;

double ClearanceChecker::DistanceToSurface(const Eigen::Vector3d& p) const {
  return fcl_->Distance(p, std::numeric_limits<double>::max());
}

bool ClearanceChecker::FingertipPenetrates(const Eigen::Vector3d& p_OC, const Eigen::Vector3d& nhat, double r,
                                           double delta) const {
  const double bound = r - delta;
  if (!(bound > 0.0)) return false;  // a tip no larger than the tolerance cannot penetrate beyond it
  // FCL keeps a preset result and prunes every bounding volume at least this far away; the
  // result only drops below the bound if some triangle is closer (checked against brute
  // force in clearance_test.cc, and on the 36 YCB meshes: no disagreement in 18000 queries).
  return fcl_->Distance(p_OC + r * nhat, bound) < bound;
}

bool ClearanceChecker::LinkHits(const Eigen::Vector3d& c_O, const Eigen::Vector3d& approach, double radius,
                                double length) const {
  const fcl::Transform3d X = CapsulePose(c_O, c_O + length * approach);
  if (fcl_->float_parts.empty()) {
    const fcl::Capsuled capsule(radius, length);
    return Fcl::Hits(fcl_->parts, Placed{&capsule, X});
  }
  const fcl::Capsulef capsule(static_cast<float>(radius), static_cast<float>(length));
  return Fcl::Hits(fcl_->float_parts, PlacedIn<float>{&capsule, X.cast<float>()});
}

bool ClearanceChecker::BodyHits(const CollisionShape& body, const Eigen::Isometry3d& X_OS) const {
  const Placed placed{body.impl().fcl.get(), ToFcl(X_OS)};
  if (body.kind() == CollisionShape::Kind::kMesh) return Collide(placed, fcl_->BodyTree());
  if (fcl_->float_parts.empty()) return Fcl::Hits(fcl_->parts, placed);
  return Fcl::Hits(fcl_->float_parts, PlacedIn<float>{body.impl().fcl_float.get(), placed.X.cast<float>()});
}

struct SupportPlane::Fcl {
  std::unique_ptr<fcl::Halfspaced> table;  // in O
  Eigen::Vector3d nhat;
  double offset{0};
  Placed Table() const { return {table.get(), fcl::Transform3d::Identity()}; }
};

SupportPlane::SupportPlane(const Eigen::Vector3d& nhat, double offset) : fcl_(std::make_unique<Fcl>()) {
  if (!nhat.allFinite() || !std::isfinite(offset) || std::abs(nhat.norm() - 1.0) > 1e-6) {
    throw std::invalid_argument("support plane: normal must be a finite unit vector and the offset finite");
  }
  fcl_->table = std::make_unique<fcl::Halfspaced>(nhat, offset);
  fcl_->table->computeLocalAABB();
  fcl_->nhat = nhat;
  fcl_->offset = offset;
}

SupportPlane::~SupportPlane() = default;
SupportPlane::SupportPlane(SupportPlane&&) noexcept = default;

bool SupportPlane::SphereHits(const Eigen::Vector3d& centre, double radius) const {
  const fcl::Sphered sphere(radius);
  return Collide({&sphere, At(centre)}, fcl_->Table());
}

bool SupportPlane::CapsuleHits(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius) const {
  const fcl::Capsuled capsule(radius, (b - a).norm());
  return Collide({&capsule, CapsulePose(a, b)}, fcl_->Table());
}

bool SupportPlane::BodyHits(const CollisionShape& body, const Eigen::Isometry3d& X_OS) const {
  // The body's lowest point along the plane's normal, exactly: FCL's mesh against a half-space
  // walks most of the tree of a link mesh near the plane (it was more than half of a Robotiq
  // plan's time on a table, and still 29 % of a Barrett plan's when only the bodies whose
  // bounding sphere crosses the plane went to FCL). The bounding sphere answers first.
  const CollisionShape::Impl& shape = body.impl();
  const double height = fcl_->nhat.dot(X_OS * shape.bound_centre) - fcl_->offset;
  if (height > shape.bound_radius) return false;
  if (height < -shape.bound_radius) return true;
  const Eigen::Vector3d n_S = X_OS.linear().transpose() * fcl_->nhat;  // the normal in S
  double lowest = 0;  // the lowest point's height above the plane (m)
  switch (shape.kind) {
    case CollisionShape::Kind::kSphere: lowest = height - shape.bound_radius; break;
    case CollisionShape::Kind::kBox: {  // a corner
      const Eigen::Vector3d& side = static_cast<const fcl::Boxd&>(*shape.fcl).side;
      lowest = height - 0.5 * side.dot(n_S.cwiseAbs());
      break;
    }
    case CollisionShape::Kind::kCylinder: {  // a point of a cap's rim (axis S's z)
      const auto& cylinder = static_cast<const fcl::Cylinderd&>(*shape.fcl);
      const double along = std::abs(n_S.z());
      lowest = height - 0.5 * cylinder.lz * along - cylinder.radius * std::sqrt(std::max(0.0, 1 - along * along));
      break;
    }
    case CollisionShape::Kind::kMesh: {  // a vertex: a surface lies within its vertices' hull
      const Eigen::MatrixX3d& V = shape.triangles.V;
      lowest = (V.col(0) * n_S.x() + V.col(1) * n_S.y() + V.col(2) * n_S.z()).minCoeff() +
               fcl_->nhat.dot(X_OS.translation()) - fcl_->offset;
      break;
    }
  }
  return lowest < 0;
}

}  // namespace grasp::geometry
