#pragma once
/// @file
/// Seeded, deterministic samples of a mesh surface: area-uniform and blue noise.

#include <cstdint>
#include <vector>

#include "geometry/triangle_mesh.h"

namespace grasp::geometry {

struct SurfaceSample {
  Eigen::Vector3d p_OS;  ///< on the face (m, in O).
  Eigen::Index face;
};

/// n points distributed uniformly by area. The same mesh and seed give the same points on
/// any platform (the generator's raw 64-bit output is turned into doubles here, not by the
/// implementation-defined std::uniform_real_distribution).
std::vector<SurfaceSample> SampleSurfaceUniform(const TriangleMesh& mesh, int n, std::uint64_t seed);

/// Candidates drawn per sample that the surface can hold, in SampleSurfacePoissonDisk().
inline constexpr int kPoissonCandidatesPerSample = 30;

/// Blue noise: samples no two of which are closer than min_distance (m, Euclidean), by dart
/// throwing over kPoissonCandidatesPerSample × area / (π min_distance² / 4) area-uniform
/// candidates, kept in the order drawn. The planner ties min_distance to the fingertip
/// (its radius): contacts closer than that are the same contact.
/// @throws std::invalid_argument if min_distance ≤ 0 or would need over 10⁸ candidates.
std::vector<SurfaceSample> SampleSurfacePoissonDisk(const TriangleMesh& mesh, double min_distance, std::uint64_t seed);

}  // namespace grasp::geometry
