#include "apps/plan_json.h"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "apps/grasp_json.h"
#include "apps/json_read.h"

namespace grasp::io {
namespace {

using nlohmann::json;
using namespace json_read;  // NOLINT: the strict readers

json Vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }
json Finite(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

}  // namespace

planner::HandModel ParseHandJson(const std::string& text, const std::string& source,
                                 const planner::HandModel& defaults, bool validate) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {  // parse_error, or out_of_range for a number like 1e999
    Fail(source, "", std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object()) Fail(source, "", "expected a JSON object at the top level, got " + TypeName(j));
  CheckKeys(j, {"fingers", "tip_radius", "tip_curvature", "stiffness", "grip_force", "link_radius", "link_length",
                "max_span", "min_spacing", "friction", "table", "name", "comment"},
            source, "");
  planner::HandModel hand = defaults;
  auto number = [&](const char* key, double* out) {
    if (j.contains(key)) *out = ReadNumber(j[key], source, key);
  };
  if (j.contains("fingers")) {
    const double f = ReadNumber(j["fingers"], source, "fingers");
    if (f != std::floor(f)) Fail(source, "fingers", "expected an integer");
    hand.fingers = static_cast<int>(std::clamp(f, -1.0, 1000.0));
  }
  number("tip_radius", &hand.tip_radius);
  if (j.contains("tip_curvature")) {
    if (j["tip_curvature"].is_null()) hand.tip_curvature.reset();
    else hand.tip_curvature = ReadNumber(j["tip_curvature"], source, "tip_curvature");
  }
  if (j.contains("stiffness")) hand.stiffness = ReadVector<3>(j["stiffness"], source, "stiffness");
  number("grip_force", &hand.grip_force);
  auto optional_number = [&](const char* key, std::optional<double>* out) {
    if (!j.contains(key)) return;
    if (j[key].is_null()) out->reset();  // null: the default that follows the tip radius
    else *out = ReadNumber(j[key], source, key);
  };
  optional_number("link_radius", &hand.link_radius);
  number("link_length", &hand.link_length);
  number("max_span", &hand.max_span);
  optional_number("min_spacing", &hand.min_spacing);
  if (j.contains("friction")) {
    if (j["friction"].is_null()) hand.friction.reset();
    else hand.friction = ReadNumber(j["friction"], source, "friction");
  }
  if (j.contains("table")) {
    const json& t = j["table"];
    if (t.is_null()) {
      hand.table.reset();
    } else {
      if (!t.is_object()) Fail(source, "table", "expected an object or null, got " + TypeName(t));
      CheckKeys(t, {"normal", "offset"}, source, "table");
      planner::TablePlane plane;
      plane.nhat = ReadVector<3>(Require(t, "normal", source, "table"), source, "table.normal");
      plane.offset = ReadNumber(Require(t, "offset", source, "table"), source, "table.offset");
      hand.table = plane;
    }
  }
  if (!validate) return hand;
  try {
    planner::ValidateHand(hand);
  } catch (const std::invalid_argument& e) {
    Fail(source, "", e.what());
  }
  return hand;
}

json HandToJson(const planner::HandModel& hand) {
  json j;
  j["fingers"] = hand.fingers;
  j["tip_radius"] = hand.tip_radius;
  j["tip_curvature"] = hand.fingertip_curvature();
  j["stiffness"] = Vec(hand.stiffness);
  j["grip_force"] = hand.grip_force;
  j["link_radius"] = hand.finger_link_radius();
  j["link_length"] = hand.link_length;
  j["max_span"] = hand.max_span;
  j["min_spacing"] = hand.min_tip_spacing();
  j["friction"] = hand.friction ? json(*hand.friction) : json(nullptr);
  j["table"] = hand.table ? json{{"normal", Vec(hand.table->nhat)}, {"offset", hand.table->offset}} : json(nullptr);
  return j;
}

json PlanToJson(const planner::GraspPlanResult& result, const PlannedMeshInfo& mesh,
                const planner::HandModel& hand, const planner::GraspPlanRequest& request) {
  json j;
  const geometry::MeshReport& m = result.mesh_report;
  j["mesh"] = {{"file", mesh.file},
               {"triangles", mesh.triangles},
               {"triangles_planned", m.triangles},
               {"vertices", m.vertices},
               {"units_scale", mesh.units_scale},
               {"watertight", m.watertight},
               {"centroid", Vec(m.centroid)},
               {"centroid_is_volumetric", m.centroid_is_volumetric},
               {"surface_area", m.surface_area},
               {"volume", m.mass ? json(m.mass->volume) : json(nullptr)}};
  j["hand"] = HandToJson(hand);
  j["request"] = {{"max_candidates", request.max_candidates},
                  {"top_k", request.top_k},
                  {"min_separation", request.min_separation ? *request.min_separation : hand.tip_radius},
                  {"seed", request.seed},
                  {"time_limit", request.time_limit},
                  {"target_sites", request.target_sites},
                  {"site_spacing", request.site_spacing},
                  {"max_normal_tilt_deg", request.max_normal_tilt_deg},
                  {"penetration_tolerance", request.penetration_tolerance},
                  {"min_force_share", request.min_force_share}};
  j["status"] = planner::ToString(result.status);
  j["message"] = result.message;
  j["reference_point"] = Vec(result.reference_point);
  j["characteristic_length"] = result.characteristic_length;
  auto grasps_to_json = [&](const std::vector<planner::PlannedGrasp>& list) {
    json grasps = json::array();
    for (std::size_t i = 0; i < list.size(); ++i) {
      const planner::PlannedGrasp& g = list[i];
      json o = AnalysisToJson(g.analysis);
      o["rank"] = i + 1;
      o["family"] = planner::ToString(g.family);
      o["selection_block"] = g.selection_block;
      o["ranking_value"] = Finite(g.ranking_value);
      o["ferrari_canny_epsilon"] = g.ferrari_canny ? json(*g.ferrari_canny) : json(nullptr);
      o["contacts"] = ContactsToJson(g.contacts);
      json centres = json::array(), approach = json::array(), normal_forces = json::array();
      for (std::size_t k = 0; k < g.contacts.size(); ++k) {
        centres.push_back(Vec(g.fingertip_centers[k]));
        approach.push_back(Vec(g.approach[k]));
        normal_forces.push_back(stability::NormalForce(g.contacts[k]));
      }
      o["fingertip_centers"] = centres;
      o["approach_directions"] = approach;
      o["normal_forces"] = normal_forces;
      o["normal_tilt_deg"] = g.tilt_deg;
      o["site_indices"] = g.sites;
      grasps.push_back(o);
    }
    return grasps;
  };
  j["grasps"] = grasps_to_json(result.grasps);
  j["frictional_grasps"] = grasps_to_json(result.frictional_grasps);
  json recommended = json::array();
  for (const planner::GraspReference& r : result.recommended)
    recommended.push_back({{"list", planner::ToString(r.list)}, {"rank", r.index + 1}});
  j["recommended"] = recommended;
  j["warnings"] = result.warnings;
  const planner::GraspPlanStats& s = result.stats;
  json sites_rejected = json::object(), rejected = json::object(), seconds = json::object();
  json frictional_rejected = json::object();
  for (const auto& [k, v] : s.frictional_candidates_rejected) frictional_rejected[k] = v;
  for (const auto& [k, v] : s.sites_rejected) sites_rejected[k] = v;
  for (const auto& [k, v] : s.candidates_rejected) rejected[k] = v;
  for (const auto& [k, v] : s.seconds) seconds[k] = v;
  j["stats"] = {{"sites_sampled", s.sites_sampled},   {"sites_usable", s.sites_usable},
                {"sites_rejected", sites_rejected},   {"proposals", s.proposals},
                {"candidates_rejected", rejected},    {"candidates_ranked", s.candidates_ranked},
                {"candidates_stable", s.candidates_stable},
                {"frictional_candidates_ranked", s.frictional_candidates_ranked},
                {"frictional_candidates_stable", s.frictional_candidates_stable},
                {"frictional_candidates_rejected", frictional_rejected}, {"budget_reached", s.budget_reached},
                {"time_limit_reached", s.time_limit_reached}, {"frictional_ran", s.frictional_ran},
                {"seconds", seconds}};
  return j;
}

std::string PlanToCsv(const planner::GraspPlanResult& result) {
  std::ostringstream out;
  out << std::setprecision(10);
  out << "rank,family,ranking_value,verdict,frictional_ranking_value,grip_force,optimal_grip_force,fingers";
  const int fingers = result.grasps.empty() ? 0 : static_cast<int>(result.grasps.front().contacts.size());
  for (int k = 0; k < fingers; ++k)
    out << ",x" << k << ",y" << k << ",z" << k << ",nx" << k << ",ny" << k << ",nz" << k << ",f" << k;
  out << "\n";
  for (std::size_t i = 0; i < result.grasps.size(); ++i) {
    const planner::PlannedGrasp& g = result.grasps[i];
    const stability::GraspAnalysis& a = g.analysis;
    auto num = [](double x) { return std::isfinite(x) ? std::to_string(x) : std::string(); };
    std::ostringstream optimal;
    if (a.frictionless.grip.optimal_scale) optimal << std::setprecision(10) << *a.frictionless.grip.optimal_scale * a.grip_force;
    out << i + 1 << "," << planner::ToString(g.family) << "," << num(g.ranking_value) << ",\""
        << stability::ToString(a.verdict) << "\"," << num(a.frictional.ranking_value) << "," << a.grip_force << ","
        << optimal.str() << "," << g.contacts.size();
    for (const stability::Contact& c : g.contacts)
      out << "," << c.p_OC.x() << "," << c.p_OC.y() << "," << c.p_OC.z() << "," << c.nhat_C.x() << ","
          << c.nhat_C.y() << "," << c.nhat_C.z() << "," << stability::NormalForce(c);
    out << "\n";
  }
  return out.str();
}

namespace {

std::string Fixed(double x) {
  std::ostringstream o;
  if (std::isfinite(x)) o << std::fixed << std::setprecision(3) << x;
  else o << "none";  // a slipping contact: no ranking value (never "inf" in the output)
  return o.str();
}

void FormatRows(std::ostringstream& out, const std::vector<planner::PlannedGrasp>& grasps, int rows, bool frictional) {
  out << std::left << std::setw(5) << "rank" << std::setw(17) << "family" << std::right << std::setw(14)
      << (frictional ? "H^r lambda N/m" : "lambda_min N/m") << std::setw(14) << (frictional ? "H^s lambda" : "H^r lambda")
      << std::setw(12) << "best grip N" << std::setw(10) << "FC eps" << "  verdict\n";
  for (int i = 0; i < rows && i < static_cast<int>(grasps.size()); ++i) {
    const planner::PlannedGrasp& g = grasps[i];
    const stability::GraspAnalysis& a = g.analysis;
    const stability::ModelAnalysis& ranked = frictional ? a.frictional : a.frictionless;
    const stability::ModelAnalysis& other = frictional ? a.frictionless : a.frictional;
    std::string grip = "-";
    if (ranked.grip.optimal_scale) {
      grip = ranked.grip.optimum_location == stability::OptimumLocation::kVanishingForce
                 ? std::string("->0")  // stiffest as the force vanishes
                 : Fixed(*ranked.grip.optimal_scale * a.grip_force);
    }
    const std::string other_value = other.defined ? Fixed(other.ranking_value) : std::string("undefined");
    out << std::left << std::setw(5) << i + 1 << std::setw(17) << planner::ToString(g.family) << std::right
        << std::setw(14) << Fixed(g.ranking_value) << std::setw(14) << other_value << std::setw(12) << grip
        << std::setw(10) << (g.ferrari_canny ? Fixed(*g.ferrari_canny) : std::string("-")) << "  ";
    if (a.spin_mode && a.verdict_excluding_spin) {
      out << stability::ToString(*a.verdict_excluding_spin) << " (two fingers: apart from the spin about their line)";
    } else {
      out << stability::ToString(a.verdict);
    }
    out << "\n";
  }
}

}  // namespace

std::string FormatPlanTable(const planner::GraspPlanResult& result, int rows) {
  std::ostringstream out;
  const planner::GraspPlanStats& s = result.stats;
  out << "status: " << planner::ToString(result.status);
  if (!result.message.empty()) out << " (" << result.message << ")";
  out << "\nreference point ("
      << (result.mesh_report.centroid_is_volumetric ? "volume centroid" : "surface centroid: the mesh is not closed")
      << "): [" << result.reference_point.transpose()
      << "] m, characteristic length L = " << result.characteristic_length << " m\n";
  out << "contact sites: " << s.sites_usable << " usable of " << s.sites_sampled << "; contact sets proposed: "
      << s.proposals << "; equilibrium candidates ranked: " << s.candidates_ranked << " (" << s.candidates_stable
      << " frictionless-stable)\n";
  out << "recommended order (stable grasps; frictionless-stable first, then stable with friction):";
  if (result.recommended.empty()) out << " none";
  for (std::size_t i = 0; i < result.recommended.size() && static_cast<int>(i) < rows; ++i) {
    const planner::GraspReference& r = result.recommended[i];
    out << (i ? ", " : " ") << (r.list == planner::GraspList::kFrictional ? "frictional #" : "#") << r.index + 1;
  }
  out << "\n\n";
  FormatRows(out, result.grasps, rows, false);
  if (!result.frictional_grasps.empty() || s.frictional_candidates_ranked > 0) {
    out << "\nfrictional grasps (forces inside the friction cones, ranked by H^r): "
        << s.frictional_candidates_ranked << " ranked (" << s.frictional_candidates_stable << " H^r-stable)\n";
    FormatRows(out, result.frictional_grasps, rows, true);
  }
  return out.str();
}

}  // namespace grasp::io
