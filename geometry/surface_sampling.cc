#include "geometry/surface_sampling.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <cstdint>
#include <vector>

namespace grasp::geometry {
namespace {

/// Uniform in [0, 1) from the top 53 bits.
double Unit(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

class AreaSampler {
 public:
  explicit AreaSampler(const TriangleMesh& mesh) : mesh_(mesh), cumulative_(mesh.num_faces()) {
    double sum = 0.0;
    for (Eigen::Index f = 0; f < mesh.num_faces(); ++f) {
      sum += 0.5 * (mesh.Corner(f, 1) - mesh.Corner(f, 0)).cross(mesh.Corner(f, 2) - mesh.Corner(f, 0)).norm();
      cumulative_[f] = sum;
    }
  }
  double area() const { return cumulative_.empty() ? 0.0 : cumulative_.back(); }
  SurfaceSample Draw(std::mt19937_64& rng) const {
    const double target = Unit(rng) * area();
    const Eigen::Index f = std::min<Eigen::Index>(
        std::upper_bound(cumulative_.begin(), cumulative_.end(), target) - cumulative_.begin(),
        mesh_.num_faces() - 1);
    double a = Unit(rng), b = Unit(rng);
    if (a + b > 1.0) { a = 1.0 - a; b = 1.0 - b; }  // fold the square onto the triangle
    const Eigen::Vector3d p0 = mesh_.Corner(f, 0);
    return {p0 + a * (mesh_.Corner(f, 1) - p0) + b * (mesh_.Corner(f, 2) - p0), f};
  }

 private:
  const TriangleMesh& mesh_;
  std::vector<double> cumulative_;
};

/// Integer cells of space to the last sample index inserted in each (-1: none), in one
/// open-addressing array (linear probing, at most half full: it doubles beyond that).
class CellTable {
 public:
  explicit CellTable(std::size_t expected) {
    std::size_t size = 64;
    while (size < 2 * expected) size *= 2;
    slots_.assign(size, Slot{});
  }
  int Last(const Eigen::Vector3i& cell) const {
    const std::uint64_t key = Key(cell);
    for (std::size_t i = Hash(key) & (slots_.size() - 1);; i = (i + 1) & (slots_.size() - 1)) {
      if (slots_[i].value < 0) return -1;
      if (slots_[i].key == key) return slots_[i].value;
    }
  }
  /// Sets the cell's last sample to `value` and returns the one before (-1: none).
  int Insert(const Eigen::Vector3i& cell, int value) {
    if (2 * (used_ + 1) > slots_.size()) Grow();
    const std::uint64_t key = Key(cell);
    std::size_t i = Hash(key) & (slots_.size() - 1);
    while (slots_[i].value >= 0 && slots_[i].key != key) i = (i + 1) & (slots_.size() - 1);
    const int before = slots_[i].value;
    if (before < 0) ++used_;
    slots_[i] = {key, value};
    return before;
  }

 private:
  struct Slot {
    std::uint64_t key{0};
    int value{-1};
  };
  /// 21 bits per coordinate: exact for cells within ±2^20 of the origin's. Farther cells
  /// that share a key share a chain, which costs distance checks, never a missed conflict.
  static std::uint64_t Key(const Eigen::Vector3i& c) {
    auto bits = [](int v) { return static_cast<std::uint64_t>(static_cast<std::int64_t>(v) + (1 << 20)) & 0x1fffff; };
    return bits(c.x()) | bits(c.y()) << 21 | bits(c.z()) << 42;
  }
  static std::size_t Hash(std::uint64_t key) { return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> 17); }
  void Grow() {
    std::vector<Slot> old(2 * slots_.size());
    old.swap(slots_);
    for (const Slot& s : old) {
      if (s.value < 0) continue;
      std::size_t i = Hash(s.key) & (slots_.size() - 1);
      while (slots_[i].value >= 0) i = (i + 1) & (slots_.size() - 1);
      slots_[i] = s;
    }
  }
  std::vector<Slot> slots_;
  std::size_t used_{0};
};

}  // namespace

std::vector<SurfaceSample> SampleSurfaceUniform(const TriangleMesh& mesh, int n, std::uint64_t seed) {
  if (n < 0) throw std::invalid_argument("sample count " + std::to_string(n) + " is negative");
  const AreaSampler sampler(mesh);
  std::mt19937_64 rng(seed);
  std::vector<SurfaceSample> samples;
  samples.reserve(n);
  for (int i = 0; i < n; ++i) samples.push_back(sampler.Draw(rng));
  return samples;
}

std::vector<SurfaceSample> SampleSurfacePoissonDisk(const TriangleMesh& mesh, double d, std::uint64_t seed) {
  if (!(d > 0.0) || !std::isfinite(d)) {
    throw std::invalid_argument("Poisson-disk spacing " + std::to_string(d) + " m must be positive");
  }
  const AreaSampler sampler(mesh);
  const double candidates = kPoissonCandidatesPerSample * sampler.area() / (M_PI * d * d / 4.0);
  if (candidates > 1e8) {
    throw std::invalid_argument("Poisson-disk spacing " + std::to_string(d) + " m is too fine for a surface of " +
                                std::to_string(sampler.area()) + " m^2");
  }
  std::mt19937_64 rng(seed);
  const long long n_candidates = static_cast<long long>(std::ceil(candidates));
  // Accepted samples by cell of edge d (a conflict can only be in the 27 around a
  // candidate's): an open-addressing table from a cell to the last sample accepted in it,
  // each sample linking to the one before it in its cell. The candidate's own cell is
  // searched first, where a conflict is likeliest; the answer (any sample nearer than d?)
  // does not depend on the order.
  CellTable cells(static_cast<std::size_t>(std::ceil(candidates / kPoissonCandidatesPerSample)));
  std::vector<SurfaceSample> accepted;
  std::vector<int> previous_in_cell;
  auto conflicts = [&](const Eigen::Vector3i& cell, const Eigen::Vector3d& p) {
    for (int j = cells.Last(cell); j >= 0; j = previous_in_cell[j])
      if ((accepted[j].p_OS - p).squaredNorm() < d * d) return true;
    return false;
  };
  for (long long i = 0; i < n_candidates; ++i) {
    const SurfaceSample s = sampler.Draw(rng);
    const Eigen::Vector3i c = (s.p_OS / d).array().floor().cast<int>();
    bool free = !conflicts(c, s.p_OS);
    for (int x = -1; x <= 1 && free; ++x) {
      for (int y = -1; y <= 1 && free; ++y) {
        for (int z = -1; z <= 1 && free; ++z) {
          if (x != 0 || y != 0 || z != 0) free = !conflicts(c + Eigen::Vector3i(x, y, z), s.p_OS);
        }
      }
    }
    if (!free) continue;
    const int index = static_cast<int>(accepted.size());
    previous_in_cell.push_back(cells.Insert(c, index));
    accepted.push_back(s);
  }
  return accepted;
}

}  // namespace grasp::geometry
