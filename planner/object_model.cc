#include "planner/object_model.h"

#include <Eigen/Eigenvalues>

#include <chrono>
#include <exception>
#include <map>
#include <mutex>
#include <utility>
#include <optional>
#include <sstream>
#include <stdexcept>

#include <omp.h>

#include "geometry/mesh_loader.h"
#include "geometry/mesh_subdivision.h"
#include "geometry/surface_point_geometry.h"

namespace grasp::planner {
namespace {

double SmallestPrincipalExtent(const geometry::TriangleMesh& mesh) {
  if (mesh.num_vertices() == 0) return 0;
  const Eigen::Vector3d mean = mesh.V.colwise().mean().transpose();
  const Eigen::MatrixX3d centred = mesh.V.rowwise() - mean.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> axes(centred.transpose() * centred);
  if (axes.info() != Eigen::Success) return 0;
  const Eigen::MatrixX3d along = centred * axes.eigenvectors();
  return (along.colwise().maxCoeff() - along.colwise().minCoeff()).minCoeff();
}

}  // namespace

std::vector<geometry::SurfaceCurvature> CurvatureAtSamples(const geometry::TriangleMesh& mesh,
                                                           const geometry::CurvatureEstimator& estimator,
                                                           const std::vector<geometry::SurfaceSample>& samples) {
  std::vector<geometry::SurfaceCurvature> out(samples.size());
  const std::size_t n = samples.size();  // unsigned: clang's taskloop compares its count as unsigned
  auto describe = [&](std::size_t i) {
    const Eigen::Vector3d facing = geometry::FaceNormal(mesh, samples[i].face);
    out[i] = estimator.At(samples[i].p_OS, &facing);
  };
  if (omp_in_parallel()) {
#pragma omp taskloop grainsize(32) shared(describe)
    for (std::size_t i = 0; i < n; ++i) describe(i);
  } else {
#pragma omp parallel for schedule(dynamic, 16)
    for (std::size_t i = 0; i < n; ++i) describe(i);
  }
  return out;
}

struct ObjectModel::Tools {
  geometry::TriangleMesh mesh;
  geometry::MeshReport report;
  double smallest_extent{0};
  double seconds{0};
  std::optional<geometry::SurfaceQuery> query;
  std::optional<geometry::CurvatureEstimator> curvature;
  std::optional<geometry::ClearanceChecker> clearance;
  // Poisson-disk samples by (spacing, seed): the presampled ones, and any a plan asked for
  // (the same spacing and seed give the same samples, so a re-plan draws none).
  mutable std::mutex samples_mutex;
  mutable std::map<std::pair<double, std::uint64_t>, std::vector<geometry::SurfaceSample>> samples;
  // CurvatureAtSamples() of the presampled ones, under their key (written only while preparing).
  std::map<std::pair<double, std::uint64_t>, std::vector<geometry::SurfaceCurvature>> presampled_curvatures;
};

ObjectModel::ObjectModel(const geometry::TriangleMesh& input, const ObjectOptions& options)
    : tools_(std::make_unique<Tools>()) {
  if (!(options.max_mean_edge > 0)) {
    std::ostringstream msg;
    msg << "object options.max_mean_edge = " << options.max_mean_edge << ": must be > 0 m";
    throw std::invalid_argument(msg.str());
  }
  const auto t0 = std::chrono::steady_clock::now();
  Tools& t = *tools_;
  t.mesh = geometry::MeanEdgeLength(input) > options.max_mean_edge
               ? geometry::RefineCoarseMesh(input, 0.25 * options.max_mean_edge)
               : input;
  t.report = geometry::OrientAndValidate(&t.mesh);
  t.smallest_extent = SmallestPrincipalExtent(t.mesh);
  if (t.mesh.num_faces() > 0 && t.report.surface_area > 0) {
    // The surface tools are built in one task while the FCL tree is built (a large mesh's in
    // parts, ClearanceChecker's own tasks): the team's threads take whichever waits. The two
    // are independent and of similar cost. An exception must not leave a task: each keeps
    // its own, and the first is rethrown after the region.
    std::exception_ptr failure[2];
#pragma omp parallel
#pragma omp single
    {
#pragma omp task
      try {
        t.query.emplace(t.mesh);
        t.curvature.emplace(t.mesh);
        if (options.presample_spacing) {
          const std::pair<double, std::uint64_t> key{options.presample_spacing(t.report), options.presample_seed};
          const std::vector<geometry::SurfaceSample>& samples = t.samples[key] =
              geometry::SampleSurfacePoissonDisk(t.mesh, key.first, key.second);
          t.presampled_curvatures[key] = CurvatureAtSamples(t.mesh, *t.curvature, samples);
        }
      } catch (...) {
        failure[1] = std::current_exception();
      }
      try {
        t.clearance.emplace(t.mesh);
      } catch (...) {
        failure[0] = std::current_exception();
      }
    }
    for (const std::exception_ptr& e : failure)
      if (e) std::rethrow_exception(e);
  }
  t.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

ObjectModel::ObjectModel(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const ObjectOptions& options)
    : ObjectModel(geometry::MakeMesh(V, F).mesh, options) {}

ObjectModel::~ObjectModel() = default;
ObjectModel::ObjectModel(ObjectModel&&) noexcept = default;
ObjectModel& ObjectModel::operator=(ObjectModel&&) noexcept = default;

std::vector<geometry::SurfaceSample> ObjectModel::surface_samples(double spacing, std::uint64_t seed) const {
  const std::lock_guard<std::mutex> lock(tools_->samples_mutex);
  auto [at, inserted] = tools_->samples.try_emplace({spacing, seed});
  if (inserted) at->second = geometry::SampleSurfacePoissonDisk(tools_->mesh, spacing, seed);
  return at->second;
}

std::vector<geometry::SurfaceCurvature> ObjectModel::presampled_curvatures(double spacing, std::uint64_t seed) const {
  const auto at = tools_->presampled_curvatures.find({spacing, seed});
  return at == tools_->presampled_curvatures.end() ? std::vector<geometry::SurfaceCurvature>{} : at->second;
}

bool ObjectModel::plannable() const { return tools_->clearance.has_value(); }
const geometry::TriangleMesh& ObjectModel::mesh() const { return tools_->mesh; }
const geometry::MeshReport& ObjectModel::report() const { return tools_->report; }
const Eigen::Vector3d& ObjectModel::reference_point() const { return tools_->report.centroid; }
double ObjectModel::smallest_principal_extent() const { return tools_->smallest_extent; }
double ObjectModel::prepare_seconds() const { return tools_->seconds; }
const geometry::SurfaceQuery& ObjectModel::query() const { return *tools_->query; }
const geometry::CurvatureEstimator& ObjectModel::curvature() const { return *tools_->curvature; }
const geometry::ClearanceChecker& ObjectModel::clearance() const { return *tools_->clearance; }

}  // namespace grasp::planner
