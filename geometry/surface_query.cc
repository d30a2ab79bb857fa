#include "geometry/surface_query.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdint>
#include <utility>
#include <vector>

namespace grasp::geometry {

using Eigen::Vector3d;

namespace {

long long CellKey(const Eigen::Vector3i& c) {
  return (static_cast<long long>(c.x()) * 73856093LL) ^ (static_cast<long long>(c.y()) * 19349663LL) ^
         (static_cast<long long>(c.z()) * 83492791LL);
}

}  // namespace

template <typename Visit>
void SurfaceQuery::ForEachFaceNear(const Vector3d& p, double radius, Visit&& visit) const {
  // Clamped to the occupied cells before the cast to int: a query far from a tiny mesh (cells
  // of 1e-150 m) would otherwise overflow it.
  const Eigen::Array3d lo_cell = face_lo_.cast<double>().array() - 1, hi_cell = face_hi_.cast<double>().array() + 1;
  const Eigen::Vector3i lo = ((p.array() - radius) / face_cell_).floor().max(lo_cell).min(hi_cell).cast<int>().matrix().cwiseMax(face_lo_);
  const Eigen::Vector3i hi = ((p.array() + radius) / face_cell_).floor().max(lo_cell).min(hi_cell).cast<int>().matrix().cwiseMin(face_hi_);
  for (int x = lo.x(); x <= hi.x(); ++x) {
    for (int y = lo.y(); y <= hi.y(); ++y) {
      for (int z = lo.z(); z <= hi.z(); ++z) {
        const auto it = face_cells_.find(CellKey(Eigen::Vector3i(x, y, z)));
        if (it == face_cells_.end()) continue;
        for (int f : it->second)
          if (!visit(f)) return;
      }
    }
  }
}

Vector3d ClosestPointOnTriangle(const Vector3d& p, const Vector3d& a, const Vector3d& b, const Vector3d& c) {
  const Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
  const Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

Vector3d ClosestPointOnSegment(const Vector3d& p, const Vector3d& a, const Vector3d& b) {
  const Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  if (len2 == 0.0) return a;
  return a + std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) * ab;
}

SurfaceQuery::SurfaceQuery(const TriangleMesh& mesh) : mesh_(mesh) {
  // The faces of each vertex by counting sort: counts, offsets, then the faces in order.
  vertex_face_begin_.assign(static_cast<std::size_t>(mesh.num_vertices()) + 1, 0);
  for (Eigen::Index f = 0; f < mesh.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) ++vertex_face_begin_[mesh.F(f, k) + 1];
  for (std::size_t v = 1; v < vertex_face_begin_.size(); ++v) vertex_face_begin_[v] += vertex_face_begin_[v - 1];
  faces_of_vertex_.resize(static_cast<std::size_t>(3 * mesh.num_faces()));
  std::vector<int> next(vertex_face_begin_.begin(), vertex_face_begin_.end() - 1);
  // Each edge (as its sorted vertex pair) with a face using it, sorted: an edge only one
  // face uses is on the boundary. (A sort, not a std::map of the edges: see BENCHMARKS.md,
  // issue 17, for what it saved at 1M triangles.)
  std::vector<std::pair<std::uint64_t, int>> edge_faces;
  edge_faces.reserve(static_cast<std::size_t>(3 * mesh.num_faces()));
  face_normals_.resize(mesh.num_faces(), 3);
  face_areas_.resize(mesh.num_faces());
  face_on_boundary_.assign(mesh.num_faces(), 0);
  double edge_sum = 0.0;
  for (Eigen::Index f = 0; f < mesh.num_faces(); ++f) {
    const Vector3d area_normal = (mesh.Corner(f, 1) - mesh.Corner(f, 0)).cross(mesh.Corner(f, 2) - mesh.Corner(f, 0));
    face_areas_[f] = 0.5 * area_normal.norm();
    face_normals_.row(f) = area_normal.normalized().transpose();
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.F(f, k), b = mesh.F(f, (k + 1) % 3);
      faces_of_vertex_[next[a]++] = static_cast<int>(f);
      const auto [lo, hi] = std::minmax(a, b);
      edge_faces.emplace_back((static_cast<std::uint64_t>(static_cast<std::uint32_t>(lo)) << 32) |
                                  static_cast<std::uint32_t>(hi),
                              static_cast<int>(f));
      const double length = (mesh.V.row(a) - mesh.V.row(b)).norm();
      max_edge_ = std::max(max_edge_, length);
      edge_sum += length;
    }
  }
  std::sort(edge_faces.begin(), edge_faces.end());
  for (std::size_t i = 0, j = 0; i < edge_faces.size(); i = j) {
    while (j < edge_faces.size() && edge_faces[j].first == edge_faces[i].first) ++j;
    if (j - i == 1) face_on_boundary_[edge_faces[i].second] = 1;
  }
  std::vector<std::pair<std::uint64_t, int>>().swap(edge_faces);  // freed before the grids are built
  std::vector<int>().swap(next);
  const double mean_edge = edge_sum / (3.0 * static_cast<double>(std::max<Eigen::Index>(1, mesh.num_faces())));
  vertex_grid_ = std::make_unique<PointGrid>(mesh.V, 2.0 * mean_edge);

  face_cell_ = 2.0 * mean_edge;
  for (Eigen::Index f = 0; f < mesh.num_faces(); ++f) {
    Eigen::AlignedBox3d box;
    for (int k = 0; k < 3; ++k) box.extend(mesh.Corner(f, k));
    const Eigen::Vector3i lo = (box.min() / face_cell_).array().floor().cast<int>();
    const Eigen::Vector3i hi = (box.max() / face_cell_).array().floor().cast<int>();
    if (f == 0) { face_lo_ = lo; face_hi_ = hi; }
    face_lo_ = face_lo_.cwiseMin(lo);
    face_hi_ = face_hi_.cwiseMax(hi);
    for (int x = lo.x(); x <= hi.x(); ++x) {
      for (int y = lo.y(); y <= hi.y(); ++y) {
        for (int z = lo.z(); z <= hi.z(); ++z) face_cells_[CellKey(Eigen::Vector3i(x, y, z))].push_back(static_cast<int>(f));
      }
    }
  }
}

SurfacePoint SurfaceQuery::Project(const Vector3d& p) const {
  // The nearest vertex bounds the distance d to the surface; every face holding a point
  // within d has all its vertices within d + (longest edge).
  double search = 2.0 * max_edge_;
  double nearest2 = std::numeric_limits<double>::infinity();
  for (int attempt = 0; attempt < 64 && !std::isfinite(nearest2); ++attempt) {
    vertex_grid_->ForEachWithin(p, search, [&](int, double d2) { nearest2 = std::min(nearest2, d2); });
    search *= 2.0;
  }
  SurfacePoint best;
  best.distance = std::numeric_limits<double>::infinity();
  const double reach = std::sqrt(nearest2) + max_edge_;
  vertex_grid_->ForEachWithin(p, reach, [&](int v, double) {
    for (int i = vertex_face_begin_[v]; i < vertex_face_begin_[v + 1]; ++i) {
      const int f = faces_of_vertex_[i];
      const Vector3d q = ClosestPointOnTriangle(p, mesh_.Corner(f, 0), mesh_.Corner(f, 1), mesh_.Corner(f, 2));
      const double d = (q - p).norm();
      if (d < best.distance) best = {q, f, d};
    }
  });
  return best;
}

std::vector<int> SurfaceQuery::FacesWithin(const Vector3d& p, double radius) const {
  // A face with a point within the radius has its bounding box within the box p ± radius.
  std::vector<int> faces;
  ForEachFaceNear(p, radius, [&](int f) {
    faces.push_back(f);
    return true;
  });
  std::sort(faces.begin(), faces.end());
  faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
  faces.erase(std::remove_if(faces.begin(), faces.end(),
                             [&](int f) {
                               return (ClosestPointOnTriangle(p, mesh_.Corner(f, 0), mesh_.Corner(f, 1), mesh_.Corner(f, 2)) - p)
                                          .norm() > radius;
                             }),
              faces.end());
  return faces;
}

bool SurfaceQuery::AnyFaceWithin(const Vector3d& p, double radius) const {
  bool found = false;
  const double r2 = radius * radius;
  ForEachFaceNear(p, radius, [&](int f) {
    found = (ClosestPointOnTriangle(p, mesh_.Corner(f, 0), mesh_.Corner(f, 1), mesh_.Corner(f, 2)) - p).squaredNorm() <= r2;
    return !found;
  });
  return found;
}

bool SurfaceQuery::NearCrease(const Vector3d& p, double radius, const Vector3d* facing) const {
  std::vector<int> faces = FacesWithin(p, radius);
  if (facing) {
    const double min_dot = std::cos(kBackFaceAngleDeg * M_PI / 180.0);
    faces.erase(std::remove_if(faces.begin(), faces.end(),
                               [&](int f) { return face_normals_.row(f).dot(*facing) < min_dot; }),
                faces.end());
  }
  if (faces.empty()) return false;
  Vector3d mean = Vector3d::Zero();
  double total = 0.0;
  for (int f : faces) {
    if (face_on_boundary_[f]) return true;
    mean += face_areas_[f] * face_normals_.row(f).transpose();
    total += face_areas_[f];
  }
  // 2-means on the unit sphere, seeded with the normal farthest from the mean and the
  // normal farthest from that one.
  auto farthest_from = [&](const Vector3d& d) {
    int best = faces[0];
    for (int f : faces) {
      if (face_normals_.row(f).dot(d) < face_normals_.row(best).dot(d)) best = f;
    }
    return Vector3d(face_normals_.row(best).transpose());
  };
  Vector3d c1 = farthest_from(mean.normalized());
  Vector3d c0 = farthest_from(c1);
  double share0 = 0.0, share1 = 0.0;
  for (int iteration = 0; iteration < 8; ++iteration) {
    Vector3d s0 = Vector3d::Zero(), s1 = Vector3d::Zero();
    share0 = share1 = 0.0;
    for (int f : faces) {
      const Vector3d n = face_normals_.row(f).transpose();
      if (n.dot(c0) >= n.dot(c1)) { s0 += face_areas_[f] * n; share0 += face_areas_[f]; }
      else { s1 += face_areas_[f] * n; share1 += face_areas_[f]; }
    }
    if (share0 == 0.0 || share1 == 0.0) return false;
    c0 = s0.normalized();
    c1 = s1.normalized();
  }
  const double separation_deg = std::acos(std::clamp(c0.dot(c1), -1.0, 1.0)) * 180.0 / M_PI;
  return separation_deg > kCreaseAngleDeg && std::min(share0, share1) >= kCreaseMinShare * total;
}

}  // namespace grasp::geometry
