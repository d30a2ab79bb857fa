#include "geometry/mesh_validation.h"

#include <map>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <queue>
#include <string>

#include "geometry/radix_sort.h"

namespace grasp::geometry {
namespace {

/// One face's use of an undirected edge.
struct EdgeUse {
  std::uint64_t key;  // (min vertex) << b | max vertex, b the bits of the largest index
  int face;
  bool forward;       // the face runs min → max
};

std::vector<EdgeUse> SortedEdgeUses(const TriangleMesh& mesh) {
  std::vector<EdgeUse> uses;
  uses.reserve(3 * mesh.num_faces());
  std::uint32_t largest = 0;  // of the indices as used (whatever they are, the key stays exact)
  for (Eigen::Index i = 0; i < mesh.F.size(); ++i) largest = std::max(largest, static_cast<std::uint32_t>(mesh.F.data()[i]));
  const int bits = BitsFor(largest);
  for (Eigen::Index f = 0; f < mesh.num_faces(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = mesh.F(f, k), b = mesh.F(f, (k + 1) % 3);
      const std::uint64_t key = (std::uint64_t{std::min(a, b)} << bits) | std::max(a, b);
      uses.push_back({key, static_cast<int>(f), a < b});
    }
  }
  // By key, then face: the uses are made in face order and the sort is stable (a comparison
  // sort of a 16k mesh's 48 000 uses was most of the validation's serial time).
  RadixSortBy(&uses, 2 * bits, [](const EdgeUse& use) { return use.key; });
  return uses;
}

int Find(std::vector<int>& parent, int x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

void FlipFace(TriangleMesh* mesh, Eigen::Index f) { std::swap(mesh->F(f, 1), mesh->F(f, 2)); }

}  // namespace

std::optional<TriangleMesh> CloseHolesForMass(const TriangleMesh& mesh, int* holes) {
  // Directed edges a → b of the faces; a boundary edge is one whose reverse is missing.
  std::vector<std::pair<int, int>> edges;
  edges.reserve(3 * static_cast<std::size_t>(mesh.num_faces()));
  for (Eigen::Index f = 0; f < mesh.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) edges.emplace_back(mesh.F(f, k), mesh.F(f, (k + 1) % 3));
  std::vector<std::pair<int, int>> sorted = edges;
  std::sort(sorted.begin(), sorted.end());
  std::map<int, int> next;  // boundary: a → b
  for (const auto& [a, b] : edges) {
    if (std::binary_search(sorted.begin(), sorted.end(), std::make_pair(b, a))) continue;
    if (!next.emplace(a, b).second) return std::nullopt;  // a pinched boundary vertex
  }
  TriangleMesh patch;
  std::vector<Eigen::Vector3d> V;
  std::vector<Eigen::Vector3i> F;
  int loops = 0;
  while (!next.empty()) {
    std::vector<int> loop;
    for (int v = next.begin()->first;;) {
      loop.push_back(v);
      const auto it = next.find(v);
      if (it == next.end()) return std::nullopt;  // an open chain: not a loop
      v = it->second;
      next.erase(it);
      if (v == loop.front()) break;
    }
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (int v : loop) centre += mesh.V.row(v).transpose() / static_cast<double>(loop.size());
    const int c = static_cast<int>(mesh.num_vertices() + V.size());
    V.push_back(centre);
    for (std::size_t i = 0; i < loop.size(); ++i) F.emplace_back(c, loop[(i + 1) % loop.size()], loop[i]);
    ++loops;
  }
  if (holes) *holes = loops;
  patch.V.resize(static_cast<Eigen::Index>(V.size()), 3);
  for (std::size_t i = 0; i < V.size(); ++i) patch.V.row(static_cast<Eigen::Index>(i)) = V[i].transpose();
  patch.F.resize(static_cast<Eigen::Index>(F.size()), 3);
  for (std::size_t i = 0; i < F.size(); ++i) patch.F.row(static_cast<Eigen::Index>(i)) = F[i].transpose();
  return patch;
}

MassProperties CalcMassProperties(const TriangleMesh& mesh) {
  // Shift to the box centre first: the moments then lose no digits to a far origin.
  const Eigen::Vector3d o = 0.5 * (mesh.V.colwise().minCoeff() + mesh.V.colwise().maxCoeff()).transpose();
  double six_volume = 0.0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();  // × 24
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();  // × 120
  for (Eigen::Index f = 0; f < mesh.num_faces(); ++f) {
    const Eigen::Vector3d a = mesh.Corner(f, 0) - o, b = mesh.Corner(f, 1) - o, c = mesh.Corner(f, 2) - o;
    const double d = a.dot(b.cross(c));  // 6 × signed volume of the tetrahedron (o, a, b, c)
    const Eigen::Vector3d s = a + b + c;
    six_volume += d;
    first += d * s;
    // ∫ x xᵀ over the tetrahedron = d/120 (a aᵀ + b bᵀ + c cᵀ + s sᵀ)
    second += d * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
  }
  MassProperties m;
  m.volume = six_volume / 6.0;
  const Eigen::Vector3d centre = first / 24.0 / m.volume;
  const Eigen::Matrix3d covariance = second / 120.0 - m.volume * centre * centre.transpose();
  m.inertia_per_density = covariance.trace() * Eigen::Matrix3d::Identity() - covariance;
  m.centroid = centre + o;
  return m;
}

MeshReport OrientAndValidate(TriangleMesh* mesh) {
  MeshReport r;
  const int n_faces = static_cast<int>(mesh->num_faces());
  r.triangles = n_faces;
  r.vertices = static_cast<int>(mesh->num_vertices());
  for (Eigen::Index v = 0; v < mesh->num_vertices(); ++v) r.bounds.extend(mesh->V.row(v).transpose());

  // Edge topology: boundary, manifold and non-manifold edges; face neighbours.
  const std::vector<EdgeUse> uses = SortedEdgeUses(*mesh);
  std::vector<int> parent(n_faces);
  std::iota(parent.begin(), parent.end(), 0);
  // For each face and each manifold edge: the neighbour, and whether both run it the same way.
  std::vector<std::array<std::pair<int, bool>, 3>> neighbours(n_faces);
  std::vector<int> neighbour_count(n_faces, 0);
  for (std::size_t i = 0; i < uses.size();) {
    std::size_t j = i;
    while (j < uses.size() && uses[j].key == uses[i].key) ++j;
    const std::size_t count = j - i;
    if (count == 1) ++r.boundary_edges;
    if (count > 2) ++r.non_manifold_edges;
    for (std::size_t k = i + 1; k < j; ++k) {
      parent[Find(parent, uses[k].face)] = Find(parent, uses[i].face);
    }
    if (count == 2 && uses[i].face != uses[i + 1].face) {
      const bool same = uses[i].forward == uses[i + 1].forward;
      const int f = uses[i].face, g = uses[i + 1].face;
      if (neighbour_count[f] < 3) neighbours[f][neighbour_count[f]++] = {g, same};
      if (neighbour_count[g] < 3) neighbours[g][neighbour_count[g]++] = {f, same};
    }
    i = j;
  }
  r.watertight = r.boundary_edges == 0 && r.non_manifold_edges == 0;

  // Consistent winding: breadth-first over manifold edges, a neighbour that runs the shared
  // edge the same way must be flipped relative to its parent.
  std::vector<signed char> flip(n_faces, -1);
  for (int seed = 0; seed < n_faces; ++seed) {
    if (flip[seed] >= 0) continue;
    flip[seed] = 0;
    std::queue<int> queue;
    queue.push(seed);
    while (!queue.empty()) {
      const int f = queue.front();
      queue.pop();
      for (int k = 0; k < neighbour_count[f]; ++k) {
        const auto [g, same] = neighbours[f][k];
        const signed char want = static_cast<signed char>(flip[f] ^ (same ? 1 : 0));
        if (flip[g] < 0) {
          flip[g] = want;
          queue.push(g);
        } else if (flip[g] != want) {
          r.orientable = false;
        }
      }
    }
  }
  for (int f = 0; f < n_faces; ++f) {
    if (flip[f] == 1) { FlipFace(mesh, f); ++r.faces_flipped; }
  }

  // Components, each turned outward by its signed volume.
  std::vector<int> component(n_faces);
  std::vector<int> root_index(n_faces, -1);
  for (int f = 0; f < n_faces; ++f) {
    const int root = Find(parent, f);
    if (root_index[root] < 0) root_index[root] = r.components++;
    component[f] = root_index[root];
  }
  std::vector<double> signed_volume(r.components, 0.0);
  const Eigen::Vector3d o = r.bounds.center();
  for (int f = 0; f < n_faces; ++f) {
    const Eigen::Vector3d a = mesh->Corner(f, 0) - o, b = mesh->Corner(f, 1) - o, c = mesh->Corner(f, 2) - o;
    signed_volume[component[f]] += a.dot(b.cross(c));
    r.surface_area += 0.5 * (b - a).cross(c - a).norm();
  }
  for (int c = 0; c < r.components; ++c) {
    if (signed_volume[c] < 0.0) ++r.components_turned_outward;
  }
  if (r.components_turned_outward > 0) {
    for (int f = 0; f < n_faces; ++f) {
      if (signed_volume[component[f]] < 0.0) FlipFace(mesh, f);
    }
  }

  // A closed surface can still enclose no volume (a sheet and its reverse, found by
  // fuzz_mesh_import): the volume centroid would be 0/0.
  double six_volume = 0.0;
  for (double v : signed_volume) six_volume += std::abs(v);
  const double diagonal = r.bounds.isEmpty() ? 0.0 : r.bounds.diagonal().norm();
  const bool encloses_volume = six_volume > 1e-9 * diagonal * diagonal * diagonal;
  if (r.watertight && r.orientable && encloses_volume) {
    r.mass = CalcMassProperties(*mesh);
    r.centroid = r.mass->centroid;
    r.centroid_is_volumetric = true;
  } else {
    Eigen::Vector3d weighted = Eigen::Vector3d::Zero();
    for (int f = 0; f < n_faces; ++f) {
      const Eigen::Vector3d a = mesh->Corner(f, 0), b = mesh->Corner(f, 1), c = mesh->Corner(f, 2);
      weighted += 0.5 * (b - a).cross(c - a).norm() * (a + b + c) / 3.0;
    }
    r.centroid = r.surface_area > 0 ? Eigen::Vector3d(weighted / r.surface_area)
                                    : (r.bounds.isEmpty() ? Eigen::Vector3d(Eigen::Vector3d::Zero()) : Eigen::Vector3d(r.bounds.center()));
    if (r.watertight && r.orientable)
      r.warnings.push_back("closed but encloses no volume (a double-sided sheet?); volume and inertia are "
                           "undefined, the centroid is the area-weighted surface centroid");
  }

  if (r.boundary_edges > 0 && r.non_manifold_edges == 0 && r.orientable) {
    int holes = 0;
    if (const std::optional<TriangleMesh> patch = CloseHolesForMass(*mesh, &holes); patch && holes > 0) {
      TriangleMesh closed;
      closed.V.resize(mesh->num_vertices() + patch->num_vertices(), 3);
      closed.V << mesh->V, patch->V;
      closed.F.resize(mesh->num_faces() + patch->num_faces(), 3);
      closed.F << mesh->F, patch->F;
      const MassProperties m = CalcMassProperties(closed);
      if (m.volume > 0) {
        r.mass_holes_closed = m;
        r.holes = holes;
      }
    }
  }
  if (r.boundary_edges > 0) {
    r.warnings.push_back("open mesh: " + std::to_string(r.boundary_edges) +
                         " boundary edges; volume and inertia are undefined, the centroid is "
                         "the area-weighted surface centroid");
  }
  if (r.non_manifold_edges > 0) {
    r.warnings.push_back(std::to_string(r.non_manifold_edges) + " non-manifold edges (three or more faces)");
  }
  if (!r.orientable) r.warnings.push_back("the surface is not orientable: its winding cannot be made consistent");
  if (r.faces_flipped > 0) {
    r.warnings.push_back(std::to_string(r.faces_flipped) + " faces flipped to make the winding consistent");
  }
  if (r.components_turned_outward > 0) {
    r.warnings.push_back(std::to_string(r.components_turned_outward) +
                         " components were inside out (negative volume) and were turned outward");
  }
  if (r.components > 1) r.warnings.push_back(std::to_string(r.components) + " components");
  return r;
}

}  // namespace grasp::geometry
