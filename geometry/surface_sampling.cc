#include "geometry/surface_sampling.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <unordered_map>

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
  // Accepted samples hashed by cell of edge d: a conflict can only be in the 27 around.
  std::unordered_map<long long, std::vector<int>> cells;
  auto key = [](const Eigen::Vector3i& c) {
    return (static_cast<long long>(c.x()) * 73856093LL) ^ (static_cast<long long>(c.y()) * 19349663LL) ^
           (static_cast<long long>(c.z()) * 83492791LL);
  };
  std::vector<SurfaceSample> accepted;
  const long long n_candidates = static_cast<long long>(std::ceil(candidates));
  for (long long i = 0; i < n_candidates; ++i) {
    const SurfaceSample s = sampler.Draw(rng);
    const Eigen::Vector3i c = (s.p_OS / d).array().floor().cast<int>();
    bool free = true;
    for (int x = -1; x <= 1 && free; ++x) {
      for (int y = -1; y <= 1 && free; ++y) {
        for (int z = -1; z <= 1 && free; ++z) {
          const auto it = cells.find(key(c + Eigen::Vector3i(x, y, z)));
          if (it == cells.end()) continue;
          for (int j : it->second) {
            if ((accepted[j].p_OS - s.p_OS).squaredNorm() < d * d) { free = false; break; }
          }
        }
      }
    }
    if (!free) continue;
    cells[key(c)].push_back(static_cast<int>(accepted.size()));
    accepted.push_back(s);
  }
  return accepted;
}

}  // namespace grasp::geometry
