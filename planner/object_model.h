#pragma once
/// @file
/// The object a plan is made on, prepared once: the oriented, validated mesh, its surface
/// query and curvature tools, its FCL collision model and its reference point. Preparing is
/// the costly part of a first plan (the FCL BVH build); a pipeline that plans several hands,
/// or re-plans after a table change, prepares the object once and passes it to each
/// PlanGrasps() call.

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "geometry/clearance.h"
#include "geometry/curvature.h"
#include "geometry/mesh_validation.h"
#include "geometry/surface_query.h"
#include "geometry/surface_sampling.h"
#include "geometry/triangle_mesh.h"

namespace grasp::planner {

struct ObjectOptions {
  /// A mesh whose mean edge is longer than this (m, > 0) is split flat first, until its
  /// edges are a quarter of it (a CAD box of 12 triangles), so that the curvature fits and
  /// the contact sites have vertices near them and the fits stay within one face. A plan
  /// from a mesh passes the hand's tip radius; 0.01 m suits fingertips of 10 mm and more.
  double max_mean_edge{0.01};
  /// When set, also draw Poisson-disk surface samples, and fit the curvature at each, while
  /// the FCL BVH is built, where they cost no wall time: of the spacing (m) this gives for the
  /// prepared mesh's report (its area), with presample_seed. A plan with the same spacing and
  /// seed takes them from the object (surface_samples(), presampled_curvatures()).
  /// PlanGrasps() from a mesh sets it.
  std::function<double(const geometry::MeshReport&)> presample_spacing;
  std::uint64_t presample_seed{1};
};

/// An object prepared for planning. Immutable once built (but for the surface samples it
/// keeps, under a mutex); every query is const and thread-safe, so one object may serve
/// concurrent PlanGrasps() calls. Movable, not
/// copyable (the tools refer to the mesh, which stays where it is).
class ObjectModel {
 public:
  /// Copies `mesh` (m, in O), refines it if coarse, orients and validates it, and builds the
  /// tools (the FCL BVH on one thread while the surface tools are built on another).
  /// A mesh without faces of positive area is kept as such: plannable() is false and a
  /// plan on it returns kInvalidMesh.
  /// @throws std::invalid_argument if options.max_mean_edge is not > 0.
  explicit ObjectModel(const geometry::TriangleMesh& mesh, const ObjectOptions& options = {});
  /// As above, from vertex (#V×3, m) and face (#F×3, zero-based) arrays.
  /// @throws std::invalid_argument as geometry::MakeMesh() for bad arrays.
  ObjectModel(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const ObjectOptions& options = {});
  ~ObjectModel();
  ObjectModel(ObjectModel&&) noexcept;
  ObjectModel& operator=(ObjectModel&&) noexcept;
  ObjectModel(const ObjectModel&) = delete;
  ObjectModel& operator=(const ObjectModel&) = delete;

  /// The mesh has faces with area, and the tools were built.
  bool plannable() const;
  /// The mesh as planned on: oriented outward, split if it was coarse.
  const geometry::TriangleMesh& mesh() const;
  /// Of mesh(): counts, defects, orientation and mass properties.
  const geometry::MeshReport& report() const;
  /// The reference point of every grasp's stiffness (m, in O): the centroid of the volume
  /// for a closed mesh, of the surface otherwise (report().centroid_is_volumetric says which).
  const Eigen::Vector3d& reference_point() const;
  /// The smallest extent of the vertices along the principal axes of their scatter (m): an
  /// object this wide along every axis is too wide for a hand whose span is smaller.
  double smallest_principal_extent() const;
  /// Seconds the constructor took.
  double prepare_seconds() const;

  /// The Poisson-disk samples of mesh() with this spacing (m) and seed
  /// (geometry::SampleSurfacePoissonDisk()): drawn once per spacing and seed and kept (the
  /// presampled ones included, ObjectOptions::presample_spacing), so a re-plan draws none.
  /// Thread-safe (a mutex guards the kept samples).
  std::vector<geometry::SurfaceSample> surface_samples(double spacing, std::uint64_t seed) const;
  /// CurvatureAtSamples() of the presampled surface_samples(spacing, seed), in their order,
  /// fitted while the BVH was built; empty for any other spacing or seed. Thread-safe.
  std::vector<geometry::SurfaceCurvature> presampled_curvatures(double spacing, std::uint64_t seed) const;

  /// @pre plannable().
  const geometry::SurfaceQuery& query() const;
  const geometry::CurvatureEstimator& curvature() const;
  const geometry::ClearanceChecker& clearance() const;

 private:
  struct Tools;
  std::unique_ptr<Tools> tools_;
};

/// The fitted surface at each sample: CurvatureEstimator::At at its point, with its face's
/// normal as the facing hint (m, 1/m, in O). What a contact site starts from, and the same for
/// every hand: done once per sample. OpenMP-parallel: as tasks inside a parallel region (the
/// prepare stage's, where the thread that builds the FCL tree joins in when it is done), else
/// in a region of its own; the result does not depend on the thread count.
std::vector<geometry::SurfaceCurvature> CurvatureAtSamples(const geometry::TriangleMesh& mesh,
                                                           const geometry::CurvatureEstimator& estimator,
                                                           const std::vector<geometry::SurfaceSample>& samples);

}  // namespace grasp::planner
