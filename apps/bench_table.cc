#include "apps/bench_table.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <iomanip>
#include <map>
#include <sstream>
#include <stdexcept>

#include "apps/plan_json.h"
#include "planner/contact_sites.h"

namespace grasp::io {
namespace {

using nlohmann::json;

/// The planner's stages (GraspPlanStats::seconds) that get a column each.
const std::vector<std::string> kStages = [] {
  std::vector<std::string> names;
  for (planner::PlanStage s : {planner::PlanStage::kPrepare, planner::PlanStage::kSites, planner::PlanStage::kGenerate,
                               planner::PlanStage::kRank, planner::PlanStage::kAnalyse,
                               planner::PlanStage::kRankFrictional, planner::PlanStage::kAnalyseFrictional,
                               planner::PlanStage::kRobustness})
    names.emplace_back(planner::ToString(s));
  return names;
}();

std::vector<BenchColumn> MakeColumns() {
  using T = ColumnType;
  std::vector<BenchColumn> c{{"index", T::kInteger},       {"file", T::kText},     {"status", T::kText},
                             {"message", T::kText},        {"triangles", T::kInteger}, {"watertight", T::kBool},
                             {"load_seconds", T::kNumber}, {"bvh_seconds", T::kNumber}};
  for (const std::string& stage : kStages) c.push_back({stage + "_seconds", T::kNumber});
  c.push_back({"plan_seconds", T::kNumber});
  c.push_back({"total_seconds", T::kNumber});
  c.push_back({"sites_sampled", T::kInteger});
  for (int k = 0; k < planner::kSiteRejectionCount; ++k)
    c.push_back({std::string("sites_") + planner::ToString(static_cast<planner::SiteRejection>(k)), T::kInteger});
  c.push_back({"candidates_generated", T::kInteger});
  for (const std::string& reason : planner::CandidateRejectionReasons()) c.push_back({"rejected_" + reason, T::kInteger});
  for (const char* name : {"equilibrium_kept", "stable_with_or_without_friction", "frictional_kept",
                           "frictional_rejected", "stable_with_friction", "grasps", "frictional_grasps"})
    c.push_back({name, T::kInteger});
  c.push_back({"best_ranking_value", T::kNumber});
  c.push_back({"best_frictional_ranking_value", T::kNumber});
  // grasp-bench --simulate N: the trials of each list's first N grasps.
  for (const char* name : {"sim_grasps", "sim_grasps_held", "sim_frictional_grasps", "sim_frictional_grasps_held"})
    c.push_back({name, T::kInteger});
  for (const char* name : {"sim_trials_held", "sim_frictional_trials_held", "sim_seconds"})
    c.push_back({name, T::kNumber});
  c.push_back({"sim_message", T::kText});
  c.push_back({"budget_reached", T::kBool});
  c.push_back({"time_limit_reached", T::kBool});
  c.push_back({"peak_rss_mib", T::kNumber});
  c.push_back({"settings", T::kText});
  c.push_back({"dataset", T::kText});
  return c;
}

std::string Hex64(std::uint64_t h) {
  std::ostringstream s;
  s << std::hex << std::setw(16) << std::setfill('0') << h;
  return s.str();
}

/// FNV-1a, 64 bits: a stable id of a text (not for security).
std::uint64_t Fnv1a(const std::string& text) {
  std::uint64_t h = 14695981039346656037ULL;
  for (unsigned char ch : text) h = (h ^ ch) * 1099511628211ULL;
  return h;
}

[[noreturn]] void Fail(const std::string& source, std::size_t line, const std::string& what) {
  throw std::invalid_argument(source + ":" + std::to_string(line) + ": " + what);
}

std::string CsvField(const json& value) {
  if (value.is_null()) return "";
  if (value.is_boolean()) return value.get<bool>() ? "true" : "false";
  if (!value.is_string()) return value.dump();
  std::string text = value.get<std::string>();
  std::replace(text.begin(), text.end(), '\n', ' ');
  std::replace(text.begin(), text.end(), '\r', ' ');
  if (text.find_first_of(",\"") == std::string::npos && (text.empty() || (text.front() != ' ' && text.back() != ' ')))
    return text;
  std::string quoted = "\"";
  for (char ch : text) quoted += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return quoted + "\"";
}

/// Splits one CSV line (no newline) into fields, RFC 4180 quoting.
std::vector<std::string> SplitCsvLine(const std::string& line, const std::string& source, std::size_t number) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char ch = line[i];
    if (quoted) {
      if (ch != '"') {
        fields.back() += ch;
      } else if (i + 1 < line.size() && line[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else {
        quoted = false;
      }
    } else if (ch == '"') {
      quoted = true;
    } else if (ch == ',') {
      fields.emplace_back();
    } else {
      fields.back() += ch;
    }
  }
  if (quoted) Fail(source, number, "unterminated quoted field");
  return fields;
}

json ParseField(const std::string& text, const BenchColumn& column, const std::string& source, std::size_t line) {
  if (column.type == ColumnType::kText) return text;
  if (text.empty()) return nullptr;
  auto bad = [&]() { Fail(source, line, column.name + " = '" + text + "': not a valid value"); };
  if (column.type == ColumnType::kBool) {
    if (text != "true" && text != "false") bad();
    return text == "true";
  }
  char* end = nullptr;
  if (column.type == ColumnType::kInteger) {
    const long long v = std::strtoll(text.c_str(), &end, 10);
    if (end != text.c_str() + text.size()) bad();
    return v;
  }
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || !std::isfinite(v)) bad();
  return v;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

const std::vector<BenchColumn>& BenchColumns() {
  static const std::vector<BenchColumn> columns = MakeColumns();
  return columns;
}

BenchRow EmptyRow(long index, const std::string& file) {
  BenchRow row = json::object();
  for (const BenchColumn& c : BenchColumns()) row[c.name] = nullptr;
  row["index"] = index;
  row["file"] = file;
  row["status"] = "";
  row["message"] = "";
  row["settings"] = "";
  row["dataset"] = "";
  row["sim_message"] = "";  // text columns read back from CSV as "", never null
  return row;
}

bool IsFailedRow(const BenchRow& row) {
  const std::string status = row["status"].get<std::string>();
  for (planner::GraspPlanStatus outcome : {planner::GraspPlanStatus::kSuccess, planner::GraspPlanStatus::kNoStableGrasp,
                                           planner::GraspPlanStatus::kNoGrasp, planner::GraspPlanStatus::kTimeLimit})
    if (status == planner::ToString(outcome)) return false;
  return true;
}

void FillRowFromPlan(const geometry::LoadedMesh& loaded, double load_seconds, const planner::GraspPlanResult& result,
                     BenchRow* row) {
  BenchRow& r = *row;
  const planner::GraspPlanStats& s = result.stats;
  r["status"] = planner::ToString(result.status);
  r["message"] = result.message;
  r["triangles"] = static_cast<long>(loaded.mesh.num_faces());
  r["watertight"] = result.mesh_report.watertight;
  r["load_seconds"] = load_seconds;
  double plan_seconds = 0;
  for (const auto& [stage, seconds] : s.seconds) {
    if (stage == "total") plan_seconds = seconds;
    else r[stage + "_seconds"] = seconds;
  }
  r["plan_seconds"] = plan_seconds;
  r["total_seconds"] = load_seconds + plan_seconds;
  r["sites_sampled"] = s.sites_sampled;
  if (result.status != planner::GraspPlanStatus::kInvalidMesh) {
    r["sites_usable"] = s.sites_usable;
    for (int k = 1; k < planner::kSiteRejectionCount; ++k) r[std::string("sites_") + planner::ToString(static_cast<planner::SiteRejection>(k))] = 0;
    for (const auto& [reason, count] : s.sites_rejected) r["sites_" + reason] = count;
  }
  r["candidates_generated"] = s.proposals;
  for (const std::string& reason : planner::CandidateRejectionReasons()) r["rejected_" + reason] = 0;
  for (const auto& [reason, count] : s.candidates_rejected) {
    if (!r.contains("rejected_" + reason)) throw std::logic_error("rejection '" + reason + "' has no column");
    r["rejected_" + reason] = count;
  }
  r["equilibrium_kept"] = s.candidates_ranked;
  r["stable_with_or_without_friction"] = s.candidates_stable;
  if (s.frictional_ran) {  // with a friction coefficient
    long rejected = 0;
    for (const auto& [reason, count] : s.frictional_candidates_rejected) rejected += count;
    r["frictional_kept"] = s.frictional_candidates_ranked;
    r["frictional_rejected"] = rejected;
    r["stable_with_friction"] = s.frictional_candidates_stable;
  }
  r["grasps"] = result.grasps.size();
  r["frictional_grasps"] = result.frictional_grasps.size();
  auto finite = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  if (!result.grasps.empty()) r["best_ranking_value"] = finite(result.grasps.front().ranking_value);
  if (!result.frictional_grasps.empty())
    r["best_frictional_ranking_value"] = finite(result.frictional_grasps.front().ranking_value);
  r["budget_reached"] = s.budget_reached;
  r["time_limit_reached"] = s.time_limit_reached;
}

void FillRowFromTrials(const std::pair<ListTrials, ListTrials>& trials, BenchRow* row) {
  BenchRow& r = *row;
  auto fraction = [](const ListTrials& t) {
    return t.trials > 0 ? json(static_cast<double>(t.trials_held) / t.trials) : json(nullptr);
  };
  r["sim_grasps"] = trials.first.grasps;
  r["sim_grasps_held"] = trials.first.grasps_held;
  r["sim_trials_held"] = fraction(trials.first);
  if (trials.second.grasps > 0) {
    r["sim_frictional_grasps"] = trials.second.grasps;
    r["sim_frictional_grasps_held"] = trials.second.grasps_held;
    r["sim_frictional_trials_held"] = fraction(trials.second);
  }
  r["sim_seconds"] = trials.first.seconds + trials.second.seconds;
}

std::string SettingsId(const planner::HandModel& hand, const planner::GraspPlanRequest& request,
                       const geometry::MeshLoadOptions& load, int simulate_top, double default_density) {
  json settings{{"hand", HandToJson(hand)},
                      {"max_candidates", request.max_candidates},
                      {"top_k", request.top_k},
                      {"seed", request.seed},
                      {"time_limit", request.time_limit},
                      {"site_spacing", request.site_spacing},
                      {"target_sites", request.target_sites},
                      {"max_normal_tilt_deg", request.max_normal_tilt_deg},
                      {"penetration_tolerance", request.penetration_tolerance},
                      {"min_force_share", request.min_force_share},
                      {"units_scale", load.scale_to_m}};
  if (request.robustness.samples > 0)
    settings["robustness"] = {request.robustness.samples, request.robustness.position_sigma,
                              request.robustness.normal_sigma_deg, request.robustness.curvature_sigma,
                              request.robustness.friction_sigma};
  if (simulate_top > 0) settings["simulate"] = {simulate_top, default_density};
  return Hex64(Fnv1a(settings.dump()));
}

std::string DatasetId(const std::vector<std::string>& names) {
  std::string all;
  for (const std::string& n : names) all += n + '\n';
  return std::to_string(names.size()) + ":" + Hex64(Fnv1a(all));
}

std::string CsvHeader() {
  std::string line;
  for (const BenchColumn& c : BenchColumns()) line += (line.empty() ? "" : ",") + c.name;
  return line + "\n";
}

std::string RowToCsv(const BenchRow& row) {
  std::string line;
  bool first = true;
  for (const BenchColumn& c : BenchColumns()) {
    if (!first) line += ',';
    first = false;
    line += CsvField(row.contains(c.name) ? row[c.name] : json(nullptr));
  }
  return line + "\n";
}

BenchTable ParseBenchCsv(const std::string& text, const std::string& source) {
  BenchTable table;
  const std::string header = CsvHeader();
  if (text.compare(0, header.size(), header) != 0)
    Fail(source, 1, "not a grasp-bench results file of this version (the header differs)");
  const std::vector<BenchColumn>& columns = BenchColumns();
  std::size_t pos = header.size(), number = 1;
  while (pos < text.size()) {
    ++number;
    const std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) {
      table.torn_bytes = text.size() - pos;
      break;
    }
    const std::vector<std::string> fields = SplitCsvLine(text.substr(pos, end - pos), source, number);
    pos = end + 1;
    if (fields.size() != columns.size())
      Fail(source, number, std::to_string(fields.size()) + " fields, expected " + std::to_string(columns.size()));
    BenchRow row = json::object();
    for (std::size_t i = 0; i < columns.size(); ++i) row[columns[i].name] = ParseField(fields[i], columns[i], source, number);
    if (row["index"].is_null() || row["index"].get<long long>() < 0) Fail(source, number, "index must be ≥ 0");
    table.rows.push_back(std::move(row));
  }
  return table;
}

void SortRows(std::vector<BenchRow>* rows) {
  std::stable_sort(rows->begin(), rows->end(), [](const BenchRow& a, const BenchRow& b) {
    return a["index"].get<long long>() < b["index"].get<long long>();
  });
}

json SummariseRows(const std::vector<BenchRow>& rows) {
  json summary = json::object();
  summary["meshes"] = rows.size();
  std::map<std::string, long> by_status;
  for (const BenchRow& r : rows) ++by_status[r["status"].get<std::string>()];
  summary["status"] = by_status;
  // Sums over the rows that have the value.
  json totals = json::object();
  for (const char* key : {"triangles", "candidates_generated", "equilibrium_kept", "stable_with_or_without_friction",
                          "frictional_kept", "stable_with_friction", "grasps", "frictional_grasps"}) {
    long long sum = 0;
    bool any = false;
    for (const BenchRow& r : rows) {
      if (!r[key].is_number()) continue;
      sum += r[key].get<long long>();
      any = true;
    }
    if (any) totals[key] = sum;  // frictional counts only with a friction coefficient
  }
  // Times over the rows that have them; the ratio over the meshes with all three.
  double total = 0, load = 0, bvh = 0, ratio_total = 0, ratio_base = 0;
  for (const BenchRow& r : rows) {
    const bool t = r["total_seconds"].is_number(), l = r["load_seconds"].is_number(), b = r["bvh_seconds"].is_number();
    if (t) total += r["total_seconds"].get<double>();
    if (l) load += r["load_seconds"].get<double>();
    if (b) bvh += r["bvh_seconds"].get<double>();
    if (t && l && b) {
      ratio_total += r["total_seconds"].get<double>();
      ratio_base += r["load_seconds"].get<double>() + r["bvh_seconds"].get<double>();
    }
  }
  totals["total_seconds"] = total;
  totals["load_seconds"] = load;
  if (ratio_base > 0) {
    totals["bvh_seconds"] = bvh;
    // The whole pipeline against the least a collision-checked planner does per mesh.
    totals["total_over_load_and_bvh"] = ratio_total / ratio_base;
  }
  summary["totals"] = totals;
  json medians = json::object();
  for (const BenchColumn& c : BenchColumns()) {
    const bool timing = c.name.size() > 8 && c.name.compare(c.name.size() - 8, 8, "_seconds") == 0;
    if (!timing && c.name != "peak_rss_mib") continue;
    std::vector<double> values;
    for (const BenchRow& r : rows)
      if (r[c.name].is_number()) values.push_back(r[c.name].get<double>());
    if (!values.empty()) medians[c.name] = Median(values);
  }
  summary["medians"] = medians;
  double peak = 0;
  for (const BenchRow& r : rows)
    if (r["peak_rss_mib"].is_number()) peak = std::max(peak, r["peak_rss_mib"].get<double>());
  if (peak > 0) summary["max_peak_rss_mib"] = peak;
  std::vector<const BenchRow*> slow;
  for (const BenchRow& r : rows)
    if (r["total_seconds"].is_number()) slow.push_back(&r);
  std::stable_sort(slow.begin(), slow.end(), [](const BenchRow* a, const BenchRow* b) {
    return (*a)["total_seconds"].get<double>() > (*b)["total_seconds"].get<double>();
  });
  json slowest = json::array();
  for (std::size_t i = 0; i < std::min<std::size_t>(5, slow.size()); ++i)
    slowest.push_back({{"file", (*slow[i])["file"]},
                       {"triangles", (*slow[i])["triangles"]},
                       {"total_seconds", (*slow[i])["total_seconds"]}});
  summary["slowest"] = slowest;
  json failed = json::array();
  for (const BenchRow& r : rows) {
    const std::string status = r["status"].get<std::string>();
    if (IsFailedRow(r))
      failed.push_back({{"file", r["file"]}, {"status", status}, {"message", r["message"]}});
  }
  summary["failed"] = failed;
  return summary;
}

std::string FormatSummary(const json& s) {
  std::ostringstream out;
  out << std::fixed;
  out << s["meshes"].get<long>() << " meshes:";
  for (const auto& [status, count] : s["status"].items()) out << " " << count.get<long>() << " " << status;
  out << "\n";
  const json& t = s["totals"];
  out << std::setprecision(2) << "time summed over the meshes: " << t["total_seconds"].get<double>() << " s, load "
      << t["load_seconds"].get<double>() << " s";
  if (t.contains("bvh_seconds"))
    out << ", FCL BVH build " << t["bvh_seconds"].get<double>() << " s; total / (load + BVH) = "
        << t["total_over_load_and_bvh"].get<double>();
  out << "\n";
  auto count = [&t](const char* key) { return t.value(key, 0LL); };
  out << "candidates: " << count("candidates_generated") << " generated, " << count("equilibrium_kept")
      << " in equilibrium and collision-free, " << count("stable_with_or_without_friction")
      << " stable with or without friction";
  if (t.contains("stable_with_friction"))
    out << "; " << count("frictional_kept") << " frictional (forces inside the cones), "
        << count("stable_with_friction") << " stable with friction";
  out << "; " << count("grasps") << " grasps reported\n";
  if (!s["medians"].empty()) {
    out << "median per mesh:" << std::setprecision(3);
    for (const BenchColumn& c : BenchColumns()) {  // in pipeline order
      if (!s["medians"].contains(c.name)) continue;
      const double value = s["medians"][c.name].get<double>();
      if (c.name == "peak_rss_mib") out << ", peak memory " << std::setprecision(1) << value << " MiB";
      else out << " " << c.name.substr(0, c.name.size() - 8) << " " << value << " s";
    }
    out << "\n";
  }
  if (s.contains("max_peak_rss_mib"))
    out << std::setprecision(1) << "largest peak memory: " << s["max_peak_rss_mib"].get<double>() << " MiB\n";
  if (!s["slowest"].empty()) {
    out << "slowest:\n" << std::setprecision(3);
    for (const json& r : s["slowest"]) {
      out << "  " << std::setw(8) << r["total_seconds"].get<double>() << " s  ";
      if (r["triangles"].is_number()) out << std::setw(8) << r["triangles"].get<long>() << " triangles  ";
      out << r["file"].get<std::string>() << "\n";
    }
  }
  if (!s["failed"].empty()) {
    out << "failed:\n";
    constexpr std::size_t kShown = 10;
    for (std::size_t i = 0; i < std::min(kShown, s["failed"].size()); ++i) {
      const json& r = s["failed"][i];
      out << "  " << r["file"].get<std::string>() << ": " << r["status"].get<std::string>() << ": "
          << r["message"].get<std::string>() << "\n";
    }
    if (s["failed"].size() > kShown) out << "  ... and " << s["failed"].size() - kShown << " more (status column)\n";
  }
  return out.str();
}

std::vector<BenchRow> MergeTables(std::vector<std::pair<std::string, BenchTable>> tables) {
  std::vector<BenchRow> rows;
  std::map<long long, std::string> owner;  // index → file it came from
  std::string settings, dataset, first;
  for (auto& [source, table] : tables) {
    for (BenchRow& r : table.rows) {
      const std::string s = r["settings"].get<std::string>(), d = r["dataset"].get<std::string>();
      if (first.empty()) {
        settings = s;
        dataset = d;
        first = source;
      }
      if (s != settings)
        throw std::invalid_argument(source + ": settings " + s + " differ from " + first + "'s " + settings +
                                    " (another hand, budget, seed or units): not shards of one run");
      if (d != dataset)
        throw std::invalid_argument(source + ": dataset " + d + " differs from " + first + "'s " + dataset +
                                    ": not shards of one dataset");
      const long long index = r["index"].get<long long>();
      const auto [it, inserted] = owner.emplace(index, source);
      if (!inserted)
        throw std::invalid_argument(source + ": mesh " + std::to_string(index) + " (" + r["file"].get<std::string>() +
                                    ") is also in " + it->second + ": shards overlap");
      rows.push_back(std::move(r));
    }
  }
  SortRows(&rows);
  return rows;
}

}  // namespace grasp::io
