#pragma once
/// @file
/// grasp-bench's results table (docs/grasp-bench.md): one row per mesh of a dataset, its
/// columns and their types, as CSV (one line per row, so a run's file is its journal) and
/// as JSON; reading rows back for --resume and merge; the run's summary. I/O only.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "geometry/mesh_loader.h"
#include "apps/trial_setup.h"
#include "planner/grasp_planner.h"

namespace grasp::io {

enum class ColumnType { kInteger, kNumber, kBool, kText };

struct BenchColumn {
  std::string name;
  ColumnType type;
};

/// The columns, in order: index, file, status, message, triangles, watertight, stage times
/// (`*_seconds`), site and candidate counts with one `sites_<reason>` and
/// `rejected_<reason>` column per reason, stability counts, best ranking values, flags,
/// peak_rss_mib, and the `settings` and `dataset` ids.
const std::vector<BenchColumn>& BenchColumns();

/// One row: a JSON object with every column as a key; a value that does not apply (no
/// stage times after a load error) is null.
using BenchRow = nlohmann::json;

/// A row with every column null but `index` and `file`.
BenchRow EmptyRow(long index, const std::string& file);

/// A row whose mesh the tool could not plan on (load error, crash, timeout, invalid mesh,
/// ...), as opposed to a planner outcome (success, no_stable_grasp, no_grasp, time_limit).
bool IsFailedRow(const BenchRow& row);

/// Fills a row's status, message, mesh and plan columns from a plan of the mesh loaded in
/// `load_seconds` (s).
void FillRowFromPlan(const geometry::LoadedMesh& loaded, double load_seconds,
                     const planner::GraspPlanResult& result, BenchRow* row);

/// Fills the sim_* columns from the trials of a plan's first grasps (frictionless list,
/// frictional list).
void FillRowFromTrials(const std::pair<ListTrials, ListTrials>& trials, BenchRow* row);

/// The settings id: a 16-hex-digit hash of the hand, the request fields that change the
/// output (not the thread count) and the units scale. Rows of one run share it.
/// `simulate_top` and `default_density` (grasp-bench --simulate) enter it only when
/// simulate_top > 0, and the robustness settings only when they sample, so runs without them
/// keep their ids.
std::string SettingsId(const planner::HandModel& hand, const planner::GraspPlanRequest& request,
                       const geometry::MeshLoadOptions& load, int simulate_top = 0, double default_density = 0);

/// The dataset id, "<size>:<hash of the listed names>": shards of one dataset share it.
std::string DatasetId(const std::vector<std::string>& names);

/// The CSV header line (with '\n').
std::string CsvHeader();
/// One row as a CSV line (with '\n'): numbers in the shortest form that reads back to the
/// same double (as in the JSON), text quoted when it needs to be, newlines as spaces.
std::string RowToCsv(const BenchRow& row);

/// A results table read back.
struct BenchTable {
  std::vector<BenchRow> rows;
  /// Bytes at the end that are not a whole row (a line without its newline: a write cut
  /// short by a kill). The rows before them are kept.
  std::size_t torn_bytes{0};
};

/// Parses a results CSV written by RowToCsv() under CsvHeader().
/// @throws std::invalid_argument naming `source` and the line for another header, a wrong
///   number of fields or a value of the wrong type.
BenchTable ParseBenchCsv(const std::string& text, const std::string& source);

/// Sorts rows by index.
void SortRows(std::vector<BenchRow>* rows);

/// Totals, medians and the slowest meshes of a table, as JSON (docs/grasp-bench.md).
nlohmann::json SummariseRows(const std::vector<BenchRow>& rows);

/// The summary as text for stdout.
std::string FormatSummary(const nlohmann::json& summary);

/// The rows of several tables, checked to belong to one run and sorted by index.
/// @throws std::invalid_argument naming the files for rows with other settings or another
///   dataset, or for a mesh (an index) in two tables.
std::vector<BenchRow> MergeTables(std::vector<std::pair<std::string, BenchTable>> tables);

}  // namespace grasp::io
