#pragma once
/// @file
/// Running grasp-bench's meshes: each in its own child process, several at a time, so that
/// a mesh's peak memory is its own, a crash or a hang costs one row, and an interrupted run
/// loses only the meshes in progress. Process plumbing only; the planning is PlanGrasps().

#include <functional>
#include <string>
#include <vector>

#include "apps/bench_dataset.h"
#include "apps/bench_table.h"
#include "geometry/mesh_loader.h"
#include "planner/grasp_planner.h"

namespace grasp::io {

struct BenchSettings {
  planner::HandModel hand;
  planner::GraspPlanRequest request;  ///< `threads` is per mesh.
  geometry::MeshLoadOptions load;
  /// Also time an FCL BVH build of each mesh after planning it (the `bvh_seconds` baseline).
  bool measure_bvh{false};
  /// A mesh still running after this long (s) is killed and gets a "timeout" row; 0: none.
  double mesh_timeout{0};
  /// Address-space limit of each mesh's process (MiB); 0: none. Beyond it the mesh's row
  /// says "out_of_memory".
  double memory_limit_mib{0};
  /// With --simulate N: the trials (stability/grasp_trial.h) of each list's first N grasps
  /// (the sim_* columns); 0: none.
  int simulate_top{0};
  /// kg/m³ for the trials when the request has neither mass nor density.
  double default_density{500};
  std::string settings_id;  ///< SettingsId() of the above.
  std::string dataset_id;   ///< DatasetId() of the whole dataset.
};

/// Loads and plans one mesh in this process (not in a second child for the import: it is meant to run in
/// the mesh's own process): its row, without peak memory. Failures are
/// the row's status ("load_error" for a file LoadMesh() rejects, "out_of_memory",
/// "error"), never exceptions.
BenchRow RunMesh(long index, const DatasetEntry& entry, const BenchSettings& settings);

struct MeshJob {
  long index;
  DatasetEntry entry;
};

/// Runs each job's RunMesh() in a child process, up to `parallel` at once, and calls
/// `on_row` (from the calling thread) with each finished row, peak_rss_mib filled from the
/// child's maximum resident set size. A child that dies gets a "crashed" row, one killed at
/// the timeout a "timeout" row. `on_tick` is called about every 0.2 s. Stops launching, kills
/// the children and returns false as soon as `stop()` is true; rows of unfinished meshes
/// are not reported. The calling process must not have started OpenMP threads (the
/// children are forked from it).
bool RunMeshesInChildren(const std::vector<MeshJob>& jobs, const BenchSettings& settings, int parallel,
                         const std::function<void(BenchRow)>& on_row, const std::function<bool()>& stop,
                         const std::function<void()>& on_tick);

/// The CPUs this process may run on (its affinity mask).
int AvailableCpus();

}  // namespace grasp::io
