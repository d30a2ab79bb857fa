#pragma once
/// @file
/// A uniform hash grid over points, for fixed-radius neighbour queries.

#include <Eigen/Core>
#include <unordered_map>
#include <vector>

namespace grasp::geometry {

class PointGrid {
 public:
  /// @param points  #P by 3 (m); kept by reference: it must outlive the grid.
  /// @param cell  cell edge (m), > 0; queries are fastest with radius ≈ cell.
  PointGrid(const Eigen::MatrixX3d& points, double cell);

  /// Calls visit(index, squared_distance) for every point within `radius` of p.
  template <typename Visit>
  void ForEachWithin(const Eigen::Vector3d& p, double radius, Visit&& visit) const {
    const double r2 = radius * radius;
    // Only cells that can hold points: a far or wide query visits at most the occupied box.
    const Eigen::Vector3i lo = CellOf(p.array() - radius).cwiseMax(lo_);
    const Eigen::Vector3i hi = CellOf(p.array() + radius).cwiseMin(hi_);
    for (int x = lo.x(); x <= hi.x(); ++x) {
      for (int y = lo.y(); y <= hi.y(); ++y) {
        for (int z = lo.z(); z <= hi.z(); ++z) {
          const auto it = cells_.find(Key(x, y, z));
          if (it == cells_.end()) continue;
          for (int i : it->second) {
            const double d2 = (points_.row(i).transpose() - p).squaredNorm();
            if (d2 <= r2) visit(i, d2);
          }
        }
      }
    }
  }

 private:
  Eigen::Vector3i CellOf(const Eigen::Vector3d& p) const {
    return (p / cell_).array().floor().cast<int>();
  }
  static long long Key(int x, int y, int z) {
    return (static_cast<long long>(x) * 73856093LL) ^ (static_cast<long long>(y) * 19349663LL) ^
           (static_cast<long long>(z) * 83492791LL);
  }

  const Eigen::MatrixX3d& points_;
  double cell_;
  Eigen::Vector3i lo_{Eigen::Vector3i::Zero()}, hi_{-Eigen::Vector3i::Ones()};  // occupied cells
  std::unordered_map<long long, std::vector<int>> cells_;
};

}  // namespace grasp::geometry
