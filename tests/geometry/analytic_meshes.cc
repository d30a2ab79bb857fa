#include "tests/geometry/analytic_meshes.h"

#include <cmath>
#include <array>
#include <map>
#include <utility>
#include <vector>

namespace grasp::geometry::testing {
namespace {

TriangleMesh FromLists(const std::vector<Eigen::Vector3d>& v, const std::vector<Eigen::Vector3i>& f) {
  TriangleMesh m;
  m.V.resize(static_cast<Eigen::Index>(v.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i) m.V.row(i) = v[i].transpose();
  m.F.resize(static_cast<Eigen::Index>(f.size()), 3);
  for (std::size_t i = 0; i < f.size(); ++i) m.F.row(i) = f[i].transpose();
  return m;
}

}  // namespace

TriangleMesh MakeBox(const Eigen::Vector3d& h) {
  std::vector<Eigen::Vector3d> v;
  for (int i = 0; i < 8; ++i) {
    v.emplace_back((i & 1 ? 1 : -1) * h.x(), (i & 2 ? 1 : -1) * h.y(), (i & 4 ? 1 : -1) * h.z());
  }
  // Two triangles per face, counter-clockwise seen from outside.
  const std::vector<Eigen::Vector3i> f = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6},   // z-, z+
                                          {0, 1, 4}, {1, 5, 4}, {2, 6, 3}, {3, 6, 7},   // y-, y+
                                          {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};  // x-, x+
  return FromLists(v, f);
}

TriangleMesh MakeIcosphere(double radius, int levels) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> v = {{-1, t, 0}, {1, t, 0},  {-1, -t, 0}, {1, -t, 0},
                                    {0, -1, t}, {0, 1, t},  {0, -1, -t}, {0, 1, -t},
                                    {t, 0, -1}, {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : v) p.normalize();
  std::vector<Eigen::Vector3i> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                    {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                    {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                    {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<int, int>, int> midpoint;
    auto mid = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      const auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      return midpoint[key] = static_cast<int>(v.size()) - 1;
    };
    std::vector<Eigen::Vector3i> next;
    for (const auto& t3 : f) {
      const int a = mid(t3[0], t3[1]), b = mid(t3[1], t3[2]), c = mid(t3[2], t3[0]);
      next.insert(next.end(), {{t3[0], a, c}, {t3[1], b, a}, {t3[2], c, b}, {a, b, c}});
    }
    f = std::move(next);
  }
  for (auto& p : v) p *= radius;
  return FromLists(v, f);
}

TriangleMesh MakeTorus(double R, double r, int n_major, int n_minor) {
  std::vector<Eigen::Vector3d> v;
  std::vector<Eigen::Vector3i> f;
  for (int i = 0; i < n_major; ++i) {
    const double u = 2 * M_PI * i / n_major;
    for (int j = 0; j < n_minor; ++j) {
      const double w = 2 * M_PI * j / n_minor;
      v.emplace_back((R + r * std::cos(w)) * std::cos(u), (R + r * std::cos(w)) * std::sin(u), r * std::sin(w));
    }
  }
  auto id = [&](int i, int j) { return (i % n_major) * n_minor + (j % n_minor); };
  for (int i = 0; i < n_major; ++i) {
    for (int j = 0; j < n_minor; ++j) {
      f.emplace_back(id(i, j), id(i + 1, j), id(i + 1, j + 1));
      f.emplace_back(id(i, j), id(i + 1, j + 1), id(i, j + 1));
    }
  }
  return FromLists(v, f);
}

TriangleMesh MakeCubeSphere(int n) {
  // Lattice points (i, j, k) ∈ {-n, -n+2, ..., n}³ on the cube's surface, shared by index.
  std::map<std::array<int, 3>, int> index;
  std::vector<Eigen::Vector3d> v;
  auto id = [&](std::array<int, 3> key) {
    const auto it = index.find(key);
    if (it != index.end()) return it->second;
    v.push_back(Eigen::Vector3d(key[0], key[1], key[2]).normalized());
    return index[key] = static_cast<int>(v.size()) - 1;
  };
  std::vector<Eigen::Vector3i> f;
  for (int axis = 0; axis < 3; ++axis) {
    for (int side : {-n, n}) {
      for (int a = -n; a < n; a += 2) {
        for (int b = -n; b < n; b += 2) {
          auto at = [&](int p, int q) {
            std::array<int, 3> key{};
            key[axis] = side;
            key[(axis + 1) % 3] = p;
            key[(axis + 2) % 3] = q;
            return id(key);
          };
          const int c00 = at(a, b), c10 = at(a + 2, b), c11 = at(a + 2, b + 2), c01 = at(a, b + 2);
          f.emplace_back(c00, c10, c11);
          f.emplace_back(c00, c11, c01);
        }
      }
    }
  }
  return FromLists(v, f);
}

TriangleMesh MakeTube(double r, double h, int n_around, int n_along) {
  std::vector<Eigen::Vector3d> v;
  std::vector<Eigen::Vector3i> f;
  for (int j = 0; j <= n_along; ++j) {
    for (int i = 0; i < n_around; ++i) {
      const double u = 2 * M_PI * i / n_around;
      v.emplace_back(r * std::cos(u), r * std::sin(u), -h / 2 + h * j / n_along);
    }
  }
  auto id = [&](int i, int j) { return j * n_around + (i % n_around); };
  for (int j = 0; j < n_along; ++j) {
    for (int i = 0; i < n_around; ++i) {
      f.emplace_back(id(i, j), id(i + 1, j), id(i + 1, j + 1));
      f.emplace_back(id(i, j), id(i + 1, j + 1), id(i, j + 1));
    }
  }
  return FromLists(v, f);
}

TriangleMesh MakeMoebiusStrip(int n) {
  std::vector<Eigen::Vector3d> v;
  std::vector<Eigen::Vector3i> f;
  for (int i = 0; i < n; ++i) {
    const double u = 2 * M_PI * i / n;
    for (double s : {-0.1, 0.1}) {
      v.emplace_back((1 + s * std::cos(u / 2)) * std::cos(u), (1 + s * std::cos(u / 2)) * std::sin(u),
                     s * std::sin(u / 2));
    }
  }
  for (int i = 0; i < n; ++i) {
    const int a = 2 * i, b = 2 * i + 1;
    // The last segment joins the first with its two edges swapped: the half twist.
    const int c = i + 1 < n ? 2 * (i + 1) : 1, d = i + 1 < n ? 2 * (i + 1) + 1 : 0;
    f.emplace_back(a, c, d);
    f.emplace_back(a, d, b);
  }
  return FromLists(v, f);
}

TriangleMesh Append(const TriangleMesh& mesh, const TriangleMesh& other, const Eigen::Vector3d& offset) {
  TriangleMesh m;
  m.V.resize(mesh.V.rows() + other.V.rows(), 3);
  m.V << mesh.V, other.V.rowwise() + offset.transpose();
  m.F.resize(mesh.F.rows() + other.F.rows(), 3);
  m.F << mesh.F, (other.F.array() + static_cast<int>(mesh.V.rows())).matrix();
  return m;
}

}  // namespace grasp::geometry::testing
