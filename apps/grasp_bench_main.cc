// grasp-bench DATASET [planner options]: the planner over every mesh of a dataset, one row
// per mesh in a CSV that is also the run's journal (--resume continues it), a JSON copy,
// and a summary. grasp-bench merge A.csv B.csv ...: the shards of a split run as one table.
// Exit codes: 0 every mesh has a row (whatever its status); 2 bad input; 1 internal error;
// 130 interrupted (the finished rows are kept).
#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

#include "apps/bench_dataset.h"
#include "apps/bench_runner.h"
#include "apps/bench_table.h"
#include "apps/command_line.h"
#include "apps/file_io.h"
#include "apps/plan_json.h"
#include "apps/omp_wait_policy.h"
#include "apps/process_heap.h"
#include "apps/plan_options.h"

namespace {

using grasp::io::BenchRow;
using nlohmann::json;

constexpr int kExitInterrupted = 130;

volatile std::sig_atomic_t g_interrupted = 0;
void OnInterrupt(int) { g_interrupted = 1; }

void CatchInterrupts() {
  struct sigaction action {};
  action.sa_handler = OnInterrupt;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;  // no SA_RESTART: poll() returns at once
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  signal(SIGPIPE, SIG_IGN);
}

/// The results CSV as a journal: each row appended with one write and flushed to disk,
/// so a killed run leaves every finished row and at most a torn last line (which
/// ParseBenchCsv() sets aside).
class Journal {
 public:
  /// Starts the file afresh with `rows` (atomically), then opens it for appending.
  Journal(const std::string& path, const std::vector<BenchRow>& rows) : path_(path) {
    std::string text = grasp::io::CsvHeader();
    for (const BenchRow& r : rows) text += grasp::io::RowToCsv(r);
    grasp::io::WriteFileAtomically(path, text);
    fd_ = open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
    if (fd_ < 0) throw std::runtime_error(path + ": cannot open for appending: " + std::strerror(errno));
  }
  ~Journal() {
    if (fd_ >= 0) close(fd_);
  }
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;
  void Append(const BenchRow& row) {
    const std::string line = grasp::io::RowToCsv(row);
    if (write(fd_, line.data(), line.size()) != static_cast<ssize_t>(line.size()) || fdatasync(fd_) != 0)
      throw std::runtime_error(path_ + ": cannot append a row: " + std::strerror(errno));
  }

 private:
  std::string path_;
  int fd_{-1};
};

std::string Clock(double seconds) {
  const long s = std::lround(seconds);
  std::ostringstream out;
  out << s / 60 << ":" << std::setw(2) << std::setfill('0') << s % 60;
  return out.str();
}

/// "[#####.....] 12/36 33%  0:12 elapsed  ~0:24 left  1 failed"; the estimate is at the
/// pace of the `session` meshes finished in `elapsed` (resumed rows took no time here).
std::string ProgressLine(std::size_t done, std::size_t total, std::size_t session, double elapsed,
                         std::size_t failed) {
  constexpr int kWidth = 24;
  const double fraction = total > 0 ? static_cast<double>(done) / static_cast<double>(total) : 1.0;
  const int filled = static_cast<int>(fraction * kWidth);
  std::ostringstream out;
  out << "\rgrasp-bench [" << std::string(filled, '#') << std::string(kWidth - filled, '.') << "] " << done << "/"
      << total << " " << std::lround(100 * fraction) << "%  " << Clock(elapsed) << " elapsed";
  if (session > 0 && done < total)
    out << "  ~" << Clock(elapsed / static_cast<double>(session) * static_cast<double>(total - done)) << " left";
  if (failed > 0) out << "  " << failed << " failed";
  out << "   ";
  return out.str();
}


/// Writes the CSV and the JSON (docs/grasp-bench.md) atomically; `wall_seconds` is this
/// session's wall-clock time (null for a merge). Returns the summary. The rows are taken by
/// value and moved into the JSON document: a merge of 10 000 rows held four copies of each.
json WriteTables(const std::string& csv_path, const std::string& json_path, std::vector<BenchRow> rows,
                 const json& settings, const json& dataset, bool complete, const json& wall_seconds) {
  grasp::io::SortRows(&rows);
  json summary = grasp::io::SummariseRows(rows);
  std::string text = grasp::io::CsvHeader();
  for (const BenchRow& r : rows) text += grasp::io::RowToCsv(r);
  grasp::io::WriteFileAtomically(csv_path, text);
  text = std::string();
  if (!json_path.empty()) {
    const json document{{"tool", "grasp-bench"}, {"complete", complete}, {"wall_seconds", wall_seconds},
                        {"settings", settings},  {"dataset", dataset},   {"summary", summary},
                        {"rows", std::move(rows)}};
    grasp::io::WriteFileAtomically(json_path, document.dump(2) + "\n");
  }
  return summary;
}

int Merge(const std::vector<std::string>& inputs, const std::string& out, const std::string& json_path) {
  std::vector<std::pair<std::string, grasp::io::BenchTable>> tables;
  for (const std::string& path : inputs) {
    tables.emplace_back(path, grasp::io::ParseBenchCsv(grasp::io::ReadTextFile(path), path));
    if (tables.back().second.torn_bytes > 0)
      std::cerr << "grasp-bench: warning: " << path << ": a torn last line (" << tables.back().second.torn_bytes
                << " bytes) left out: that shard was interrupted\n";
  }
  std::vector<BenchRow> rows = grasp::io::MergeTables(std::move(tables));
  if (rows.empty()) throw std::invalid_argument("the inputs have no rows to merge");
  const std::string dataset_id = rows.front()["dataset"].get<std::string>();
  const long size = std::stol(dataset_id.substr(0, dataset_id.find(':')));
  std::vector<long> missing;
  std::set<long> present;
  for (const BenchRow& r : rows) present.insert(r["index"].get<long>());
  for (long i = 0; i < size; ++i)
    if (present.count(i) == 0) missing.push_back(i);
  if (!missing.empty()) {
    std::cerr << "grasp-bench: warning: " << missing.size() << " of " << size << " meshes have no row (index";
    for (std::size_t i = 0; i < std::min<std::size_t>(10, missing.size()); ++i) std::cerr << " " << missing[i];
    std::cerr << (missing.size() > 10 ? " ...)" : ")") << ": a shard is missing or unfinished\n";
  }
  const json settings{{"id", rows.front()["settings"]}};
  const json summary = WriteTables(out, json_path, std::move(rows), settings,
                                   json{{"id", dataset_id}, {"merged_from", inputs}}, missing.empty(), nullptr);
  std::cout << grasp::io::FormatSummary(summary);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  grasp::io::PreferPassiveOpenMpWaiting(argv);  // first: it may start the program again
  grasp::io::ConfigureProcessHeap();  // the forked jobs inherit it
  CLI::App app{"The grasp planner over a dataset of meshes: one row per mesh (times per stage, candidates and "
               "rejections, stable counts, best ranking value, peak memory, status) in a CSV that survives "
               "interruption, a JSON copy, and a summary. See docs/grasp-bench.md."};
  grasp::io::PlanOptions plan;
  std::string dataset_path, include, out = "grasp-bench.csv", json_path, shard_text = "1/1";
  bool resume = false, overwrite = false, quiet = false, baseline = false;
  int jobs = 1, simulate_top = 0;
  double mesh_timeout = 0, memory_limit = 0, default_density = 500;
  app.add_option("DATASET", dataset_path,
                 "a directory of meshes (searched recursively), a text file listing mesh paths, or one mesh");
  app.add_option("--include", include, "only the meshes whose name matches this shell pattern, e.g. 'ycb_*.obj'");
  grasp::io::AddPlanOptions(app, plan);
  app.add_option("--out", out, "results CSV, one row per mesh, appended as meshes finish (default grasp-bench.csv)");
  app.add_option("--json", json_path, "also write the results and summary as JSON (written at the end)");
  app.add_flag("--resume", resume, "continue the run in --out: skip the meshes it has rows for");
  app.add_flag("--overwrite", overwrite, "replace an existing --out instead of refusing")->excludes("--resume");
  app.add_option("--shard", shard_text, "take shard K of N of the dataset (meshes i with i mod N = K-1), e.g. 2/8");
  app.add_option("--jobs,-j", jobs, "meshes planned at once, each in its own process (default 1)")
      ->check(CLI::Range(1, 1024));
  app.add_flag("--baseline", baseline, "also time an FCL BVH build per mesh (bvh_seconds), for the cost ratio");
  app.add_option("--mesh-timeout", mesh_timeout, "kill a mesh's planning after this many seconds (default none)")
      ->check(grasp::io::NonNegative("s"));
  app.add_option("--memory-limit", memory_limit, "address-space limit per mesh, MiB (default none)")
      ->check(grasp::io::NonNegative("MiB"));
  app.add_option("--simulate", simulate_top,
                 "also run the physics-engine trials (grasp-sim's defaults) of each list's first N grasps: the sim_* "
                 "columns (default 0: none)")
      ->check(grasp::io::NonNegative(""));
  app.add_option("--default-density", default_density,
                 "kg/m^3 for the trials when neither --mass nor --density is given (default 500)")
      ->check(grasp::io::Positive("kg/m^3"));
  app.add_flag("--quiet,-q", quiet, "no progress bar and no summary");

  std::vector<std::string> merge_inputs;
  std::string merge_out, merge_json;
  CLI::App* merge = app.add_subcommand("merge", "combine the CSVs of the shards of one run into one table, in "
                                                "dataset order; refuses overlapping shards and other settings");
  merge->add_option("CSV", merge_inputs, "shard results files")->required();
  merge->add_option("--out", merge_out, "merged CSV")->required();
  merge->add_option("--json", merge_json, "also write the merged results as JSON");
  app.footer("Exit codes: 0 every mesh has a row, whatever its status; 2 bad input; 1 internal error; 130 "
             "interrupted (the finished rows are in --out; run again with --resume).");
  if (const std::optional<int> code = grasp::io::ParseCommandLine(app, argc, argv, "grasp-bench")) return *code;

  return grasp::io::RunTool("grasp-bench", [&]() -> int {
    if (merge->parsed()) {
      grasp::io::CheckOutputPath(merge_out);
      if (!merge_json.empty()) grasp::io::CheckOutputPath(merge_json);
      return Merge(merge_inputs, merge_out, merge_json);
    }
    if (dataset_path.empty()) throw std::invalid_argument("a DATASET is required (a directory, a list or a mesh)");
    grasp::io::CheckOutputPath(out);
    if (!json_path.empty()) grasp::io::CheckOutputPath(json_path);  // now, not after hours of planning
    grasp::io::BenchSettings settings;
    settings.hand = grasp::io::MakeHand(plan);
    settings.request = grasp::io::MakeRequest(plan);
    settings.load = grasp::io::MakeLoadOptions(plan);
    settings.measure_bvh = baseline;
    settings.mesh_timeout = mesh_timeout;
    settings.memory_limit_mib = memory_limit;
    const grasp::io::Shard shard = grasp::io::ParseShard(shard_text);
    const int cpus = grasp::io::AvailableCpus();
    if (plan.threads == 0) settings.request.threads = std::max(1, cpus / jobs);
    if (jobs * settings.request.threads > cpus)
      std::cerr << "grasp-bench: warning: " << jobs << " jobs x " << settings.request.threads << " threads exceed the "
                << cpus << " CPUs: the times will be slower than alone\n";

    const std::vector<grasp::io::DatasetEntry> dataset = grasp::io::ListDataset(dataset_path, include);
    std::vector<std::string> names;
    for (const auto& e : dataset) names.push_back(e.name);
    settings.simulate_top = simulate_top;
    settings.default_density = default_density;
    settings.settings_id = grasp::io::SettingsId(settings.hand, settings.request, settings.load, simulate_top,
                                                 default_density);
    settings.dataset_id = grasp::io::DatasetId(names);

    // Rows already finished (--resume), checked to be of this run and this shard.
    std::vector<BenchRow> rows;
    std::set<long> done;
    std::error_code ec;
    if (std::filesystem::exists(out, ec)) {
      if (!resume && !overwrite)
        throw std::invalid_argument(out + ": exists; pass --resume to continue that run or --overwrite to replace it");
      if (resume) {
        const grasp::io::BenchTable table = grasp::io::ParseBenchCsv(grasp::io::ReadTextFile(out), out);
        if (table.torn_bytes > 0 && !quiet)
          std::cerr << "grasp-bench: " << out << ": dropped a torn last line (" << table.torn_bytes << " bytes)\n";
        for (const BenchRow& r : table.rows) {
          const long index = r["index"].get<long>();
          const std::string where = out + ": row for " + r["file"].get<std::string>();
          if (r["settings"] != settings.settings_id)
            throw std::invalid_argument(where + " has settings " + r["settings"].get<std::string>() + ", this run " +
                                        settings.settings_id + ": resume with the same options or use another --out");
          if (r["dataset"] != settings.dataset_id || index >= static_cast<long>(dataset.size()) ||
              dataset[index].name != r["file"])
            throw std::invalid_argument(where + " is not of this dataset (" + settings.dataset_id + ")");
          if (!shard.Takes(index)) throw std::invalid_argument(where + " is not in shard " + shard.ToString());
          if (!done.insert(index).second) throw std::invalid_argument(where + " appears twice");
          rows.push_back(r);
        }
      }
    }
    std::vector<grasp::io::MeshJob> todo;
    std::size_t in_shard = 0;
    for (std::size_t i = 0; i < dataset.size(); ++i) {
      if (!shard.Takes(static_cast<long>(i))) continue;
      ++in_shard;
      if (done.count(static_cast<long>(i)) == 0) todo.push_back({static_cast<long>(i), dataset[i]});
    }

    const json settings_json{{"id", settings.settings_id},
                             {"hand", grasp::io::HandToJson(settings.hand)},
                             {"request",
                              {{"max_candidates", settings.request.max_candidates},
                               {"top_k", settings.request.top_k},
                               {"seed", settings.request.seed},
                               {"threads", settings.request.threads},
                               {"time_limit", settings.request.time_limit}}},
                             {"units_scale", settings.load.scale_to_m},
                             {"jobs", jobs}};
    const json dataset_json{{"path", dataset_path}, {"include", include}, {"id", settings.dataset_id}, {"shard", shard.ToString()},
                            {"meshes_in_shard", in_shard}};

    Journal journal(out, rows);
    CatchInterrupts();
    const bool show_progress = !quiet && isatty(STDERR_FILENO);
    const auto start = std::chrono::steady_clock::now();
    std::size_t finished = 0, failed = 0;
    for (const BenchRow& r : rows) failed += grasp::io::IsFailedRow(r) ? 1 : 0;
    auto progress = [&]() {
      if (!show_progress) return;
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::cerr << ProgressLine(rows.size(), in_shard, finished, elapsed, failed) << std::flush;
    };
    std::fflush(stdout);
    std::cerr << std::flush;
    const bool completed = grasp::io::RunMeshesInChildren(
        todo, settings, jobs,
        [&](BenchRow row) {
          journal.Append(row);
          failed += grasp::io::IsFailedRow(row) ? 1 : 0;
          rows.push_back(std::move(row));
          ++finished;
          progress();
        },
        [] { return g_interrupted != 0; }, progress);
    if (show_progress) std::cerr << "\r" << std::string(100, ' ') << "\r" << std::flush;
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    WriteTables(out, json_path, rows, settings_json, dataset_json, completed, wall);
    if (!completed) {
      std::cerr << "grasp-bench: interrupted after " << rows.size() << " of " << in_shard << " meshes; the rows are in "
                << out << "; run the same command with --resume to continue\n";
      return kExitInterrupted;
    }
    if (!quiet) {
      std::cout << std::fixed << std::setprecision(2) << "wall time: " << wall << " s for " << finished << " meshes ("
                << jobs << " at a time, " << settings.request.threads
                << (settings.request.threads == 1 ? " thread" : " threads") << " each)\n";
      std::cout << grasp::io::FormatSummary(grasp::io::SummariseRows(rows));
    }
    return 0;
  });
}
