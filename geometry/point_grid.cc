#include "geometry/point_grid.h"

#include <stdexcept>

namespace grasp::geometry {

PointGrid::PointGrid(const Eigen::MatrixX3d& points, double cell) : points_(points), cell_(cell) {
  if (!(cell > 0.0)) throw std::invalid_argument("PointGrid: cell size must be positive");
  cells_.reserve(static_cast<std::size_t>(points.rows()));
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const Eigen::Vector3i c = CellOf(points.row(i).transpose());
    if (i == 0) lo_ = hi_ = c;
    lo_ = lo_.cwiseMin(c);
    hi_ = hi_.cwiseMax(c);
    cells_[Key(c.x(), c.y(), c.z())].push_back(static_cast<int>(i));
  }
}

}  // namespace grasp::geometry
