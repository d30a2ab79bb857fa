#include "geometry/mesh_subdivision.h"

#include <unordered_map>

namespace grasp::geometry {

TriangleMesh SubdivideMidpoint(const TriangleMesh& mesh) {
  const Eigen::Index nv = mesh.num_vertices(), nf = mesh.num_faces();
  std::unordered_map<long long, int> midpoint;  // edge (lo, hi) → new vertex
  std::vector<Eigen::Vector3d> added;
  auto mid = [&](int a, int b) {
    const long long key = static_cast<long long>(std::min(a, b)) * nv + std::max(a, b);
    const auto [it, inserted] = midpoint.emplace(key, static_cast<int>(nv + added.size()));
    if (inserted) added.push_back(0.5 * (mesh.V.row(a) + mesh.V.row(b)).transpose());
    return it->second;
  };
  TriangleMesh out;
  out.F.resize(4 * nf, 3);
  for (Eigen::Index f = 0; f < nf; ++f) {
    const int a = mesh.F(f, 0), b = mesh.F(f, 1), c = mesh.F(f, 2);
    const int ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
    out.F.row(4 * f + 0) << a, ab, ca;
    out.F.row(4 * f + 1) << ab, b, bc;
    out.F.row(4 * f + 2) << ca, bc, c;
    out.F.row(4 * f + 3) << ab, bc, ca;
  }
  out.V.resize(nv + static_cast<Eigen::Index>(added.size()), 3);
  out.V.topRows(nv) = mesh.V;
  for (std::size_t i = 0; i < added.size(); ++i) out.V.row(nv + static_cast<Eigen::Index>(i)) = added[i].transpose();
  return out;
}

double MeanEdgeLength(const TriangleMesh& mesh) {
  double sum = 0;
  for (Eigen::Index f = 0; f < mesh.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) sum += (mesh.Corner(f, k) - mesh.Corner(f, (k + 1) % 3)).norm();
  return mesh.num_faces() > 0 ? sum / (3.0 * static_cast<double>(mesh.num_faces())) : 0.0;
}

TriangleMesh RefineCoarseMesh(const TriangleMesh& mesh, double max_mean_edge, long max_faces) {
  TriangleMesh out = mesh;
  while (MeanEdgeLength(out) > max_mean_edge && 4 * static_cast<long>(out.num_faces()) <= max_faces)
    out = SubdivideMidpoint(out);
  return out;
}

}  // namespace grasp::geometry
