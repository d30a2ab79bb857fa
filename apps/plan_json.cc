#include "apps/plan_json.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <map>
#include <sstream>

#include "apps/grasp_json.h"
#include "apps/json_read.h"
#include "planner/articulated_hand.h"

namespace grasp::io {
namespace {

using nlohmann::json;
using namespace json_read;  // NOLINT: the strict readers

json Vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }
json Finite(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }
json Optional(const std::optional<double>& x) { return x ? Finite(*x) : json(nullptr); }

json RobustnessToJson(const planner::GraspRobustness& r) {
  return {{"samples", r.samples},
          {"in_equilibrium", r.in_equilibrium},
          {"stable", r.stable},
          {"stable_fraction", r.stable_fraction},
          {"ranking_value_mean", Optional(r.ranking_value_mean)},
          {"ranking_value_q10", Optional(r.ranking_value_q10)},
          {"ferrari_canny_mean", Optional(r.ferrari_canny_mean)},
          {"ferrari_canny_q10", Optional(r.ferrari_canny_q10)}};
}

}  // namespace

namespace {

/// A joint name → value map of a hand file.
std::vector<std::pair<std::string, double>> JointValues(const json& j, const std::string& source, const std::string& path) {
  if (!j.is_object()) Fail(source, path, "expected an object of joint name: value, got " + TypeName(j));
  std::vector<std::pair<std::string, double>> values;
  for (const auto& item : j.items()) values.emplace_back(item.key(), ReadNumber(item.value(), source, path + "." + item.key()));
  return values;
}

/// A URDF hand file (docs/hands.md): the URDF and what it does not say.
planner::HandModel ParseUrdfHand(const json& j, const std::string& source, const planner::HandModel& defaults,
                                 bool validate) {
  CheckKeys(j, {"name", "comment", "urdf", "palm_link", "approach_axis", "fingers", "couplings", "preshape",
                "pregrasp", "stiffness", "joint_stiffness", "structure_stiffness", "grip_force", "max_grip_force",
                "friction", "table"},
            source, "");
  auto text = [&](const json& o, const char* key, const std::string& path) {
    const json& v = Require(o, key, source, path);
    if (!v.is_string()) Fail(source, path.empty() ? key : path + "." + key, "expected a string, got " + TypeName(v));
    return v.get<std::string>();
  };
  planner::UrdfHandSpec spec;
  spec.name = source;
  const std::filesystem::path base = std::filesystem::path(source).parent_path();
  const std::string urdf = text(j, "urdf", "");
  spec.urdf_path = std::filesystem::path(urdf).is_absolute() ? urdf : (base / urdf).string();
  spec.palm_link = text(j, "palm_link", "");
  spec.approach_axis = ReadVector<3>(Require(j, "approach_axis", source, ""), source, "approach_axis");
  const json& fingers = Require(j, "fingers", source, "");
  if (!fingers.is_array()) Fail(source, "fingers", "expected an array, got " + TypeName(fingers));
  for (std::size_t i = 0; i < fingers.size(); ++i) {
    const std::string path = "fingers[" + std::to_string(i) + "]";
    const json& f = fingers[i];
    if (!f.is_object()) Fail(source, path, "expected an object, got " + TypeName(f));
    CheckKeys(f, {"name", "tip_link", "sphere", "pad", "joints"}, source, path);
    planner::UrdfHandSpec::FingerSpec spec_f;
    if (f.contains("name")) spec_f.name = text(f, "name", path);
    spec_f.tip_link = text(f, "tip_link", path);
    if (f.contains("sphere") == f.contains("pad")) Fail(source, path, "give exactly one of \"sphere\" and \"pad\"");
    if (f.contains("sphere")) {
      const json& g = f["sphere"];
      if (!g.is_object()) Fail(source, path + ".sphere", "expected an object, got " + TypeName(g));
      CheckKeys(g, {"center", "radius", "curvature"}, source, path + ".sphere");
      spec_f.kind = planner::TipKind::kSphere;
      spec_f.center = ReadVector<3>(Require(g, "center", source, path + ".sphere"), source, path + ".sphere.center");
      spec_f.radius = ReadNumber(Require(g, "radius", source, path + ".sphere"), source, path + ".sphere.radius");
      if (g.contains("curvature")) spec_f.curvature = ReadNumber(g["curvature"], source, path + ".sphere.curvature");
    } else {
      const json& g = f["pad"];
      if (!g.is_object()) Fail(source, path + ".pad", "expected an object, got " + TypeName(g));
      CheckKeys(g, {"center", "normal", "axis", "extent", "curvature", "proxy_radius"}, source, path + ".pad");
      spec_f.kind = planner::TipKind::kPad;
      spec_f.center = ReadVector<3>(Require(g, "center", source, path + ".pad"), source, path + ".pad.center");
      spec_f.normal = ReadVector<3>(Require(g, "normal", source, path + ".pad"), source, path + ".pad.normal");
      spec_f.axis = ReadVector<3>(Require(g, "axis", source, path + ".pad"), source, path + ".pad.axis");
      spec_f.extent = ReadVector<2>(Require(g, "extent", source, path + ".pad"), source, path + ".pad.extent");
      if (g.contains("curvature")) spec_f.curvature = ReadNumber(g["curvature"], source, path + ".pad.curvature");
      if (g.contains("proxy_radius")) spec_f.radius = ReadNumber(g["proxy_radius"], source, path + ".pad.proxy_radius");
    }
    const json& joints = Require(f, "joints", source, path);
    if (!joints.is_array()) Fail(source, path + ".joints", "expected an array of joint names, got " + TypeName(joints));
    for (std::size_t k = 0; k < joints.size(); ++k) {
      if (!joints[k].is_string()) Fail(source, path + ".joints[" + std::to_string(k) + "]", "expected a joint name");
      spec_f.joints.push_back(joints[k].get<std::string>());
    }
    spec.fingers.push_back(std::move(spec_f));
  }
  if (j.contains("couplings")) {
    const json& c = j["couplings"];
    if (!c.is_array()) Fail(source, "couplings", "expected an array, got " + TypeName(c));
    for (std::size_t i = 0; i < c.size(); ++i) {
      const std::string path = "couplings[" + std::to_string(i) + "]";
      if (!c[i].is_object()) Fail(source, path, "expected an object, got " + TypeName(c[i]));
      CheckKeys(c[i], {"joint", "follows", "multiplier", "offset", "comment"}, source, path);
      planner::UrdfHandSpec::Coupling k;
      k.joint = text(c[i], "joint", path);
      k.follows = text(c[i], "follows", path);
      if (c[i].contains("multiplier")) k.multiplier = ReadNumber(c[i]["multiplier"], source, path + ".multiplier");
      if (c[i].contains("offset")) k.offset = ReadNumber(c[i]["offset"], source, path + ".offset");
      spec.couplings.push_back(k);
    }
  }
  if (j.contains("preshape")) spec.preshape = JointValues(j["preshape"], source, "preshape");
  if (j.contains("pregrasp")) {
    const json& p = j["pregrasp"];
    if (!p.is_object()) Fail(source, "pregrasp", "expected an object, got " + TypeName(p));
    CheckKeys(p, {"retreat", "open"}, source, "pregrasp");
    if (p.contains("retreat")) spec.retreat = ReadNumber(p["retreat"], source, "pregrasp.retreat");
    if (p.contains("open")) spec.open = JointValues(p["open"], source, "pregrasp.open");
  }
  if (j.contains("joint_stiffness")) {
    const json& k = j["joint_stiffness"];
    if (k.is_number()) {
      spec.joint_stiffness_all = ReadNumber(k, source, "joint_stiffness");
    } else {
      spec.joint_stiffness = JointValues(k, source, "joint_stiffness");
    }
  }
  if (j.contains("structure_stiffness"))
    spec.structure_stiffness = ReadNumber(j["structure_stiffness"], source, "structure_stiffness");
  std::shared_ptr<const planner::ArticulatedHand> hand;
  try {
    hand = planner::LoadUrdfHand(spec);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(e.what());  // already names the file
  }
  // Stiffness, grip force, its largest, friction and table as in a fingertip hand file.
  json rest = json::object();
  for (const char* key : {"stiffness", "grip_force", "max_grip_force", "friction", "table"})
    if (j.contains(key)) rest[key] = j[key];
  const planner::HandModel fields = ParseHandJson(rest.dump(), source, defaults, /*validate=*/false);
  planner::HandModel model;
  try {
    model = planner::UrdfHandModel(hand, fields);
  } catch (const std::invalid_argument& e) {
    Fail(source, "fingers", e.what());
  }
  if (validate) {
    try {
      planner::ValidateHand(model);
    } catch (const std::invalid_argument& e) {
      Fail(source, "", e.what());
    }
  }
  return model;
}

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
  if (j.contains("urdf")) return ParseUrdfHand(j, source, defaults, validate);
  CheckKeys(j, {"fingers", "tip_radius", "tip_curvature", "stiffness", "grip_force", "max_grip_force", "link_radius",
                "link_length", "max_span", "min_spacing", "friction", "table", "name", "comment"},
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
  optional_number("max_grip_force", &hand.max_grip_force);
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

json PoseToJson(const Eigen::Isometry3d& X) {
  json rotation = json::array();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) rotation.push_back(X.linear()(r, c));
  return {{"rotation", rotation}, {"translation", Vec(X.translation())}};
}

namespace {

/// The moving joints of a URDF hand in its fingers' order, each finger's from its root to its
/// tip, then any moving joint no finger has (tree order): the order a posture is shown in.
/// The joint maps themselves are JSON objects, whose keys are written sorted.
json JointOrder(const planner::ArticulatedHand& hand) {
  std::vector<char> listed(hand.joints.size(), 0);
  json order = json::array();
  auto add = [&](int j) {
    if (hand.joints[static_cast<std::size_t>(j)].moves() && !listed[static_cast<std::size_t>(j)]) {
      listed[static_cast<std::size_t>(j)] = 1;
      order.push_back(hand.joints[static_cast<std::size_t>(j)].name);
    }
  };
  for (const planner::Finger& finger : hand.fingers)
    for (int j : finger.joints) add(j);
  for (std::size_t j = 0; j < hand.joints.size(); ++j) add(static_cast<int>(j));
  return order;
}

}  // namespace

void HandPostureToJson(const planner::ArticulatedHand& hand, const planner::HandPosture& posture, json* o) {
  auto joints = [&](const Eigen::VectorXd& values) {
    json j = json::object();
    for (std::size_t k = 0; k < hand.joints.size(); ++k)
      if (hand.joints[k].moves()) j[hand.joints[k].name] = values[static_cast<Eigen::Index>(k)];
    return j;
  };
  (*o)["hand_pose"] = PoseToJson(posture.X_OP);
  (*o)["joint_positions"] = joints(posture.q);
  (*o)["pregrasp_hand_pose"] = PoseToJson(posture.pregrasp_X_OP);
  (*o)["pregrasp_joint_positions"] = joints(posture.pregrasp_q);
  json links = json::array(), fingers = json::array();
  for (int f : posture.finger) {
    links.push_back(hand.links[hand.fingers[f].tip_link].name);
    fingers.push_back(hand.fingers[f].name);
  }
  (*o)["finger_links"] = links;
  (*o)["finger_names"] = fingers;
  (*o)["joint_torques"] = joints(posture.joint_torques);
}

Eigen::Isometry3d ParsePoseJson(const std::string& text, const std::string& source) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    Fail(source, "", std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object()) Fail(source, "", "expected a JSON object with rotation and translation, got " + TypeName(j));
  CheckKeys(j, {"rotation", "translation", "comment"}, source, "");
  const json& r = Require(j, "rotation", source, "");
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  if (r.is_array() && r.size() == 3 && r[0].is_array()) {  // 3 rows of 3
    X.linear() = ReadMatrix3(r, source, "rotation");
  } else {
    if (!r.is_array() || r.size() != 9)
      Fail(source, "rotation", "expected 9 numbers (row-major) or 3 rows of 3 numbers");
    for (int k = 0; k < 9; ++k) X.linear()(k / 3, k % 3) = ReadNumber(r[k], source, "rotation[" + std::to_string(k) + "]");
  }
  X.translation() = ReadVector<3>(Require(j, "translation", source, ""), source, "translation");
  CheckRotation(X.linear(), source, "rotation");
  return X;
}

Eigen::Isometry3d PoseFromJson(const json& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int k = 0; k < 9; ++k) X.linear()(k / 3, k % 3) = pose["rotation"][k].get<double>();
  for (int k = 0; k < 3; ++k) X.translation()[k] = pose["translation"][k].get<double>();
  return X;
}

void AddWorldPoses(const Eigen::Isometry3d& X_WO, json* plan) {
  auto point = [&](const json& p) {
    return Vec(X_WO * Eigen::Vector3d(p[0].get<double>(), p[1].get<double>(), p[2].get<double>()));
  };
  (*plan)["object_pose"] = PoseToJson(X_WO);
  for (const char* list : {"grasps", "frictional_grasps"})
    for (json& g : (*plan)[list]) {
      if (!g.contains("hand_pose")) continue;
      json world;
      world["hand_pose"] = PoseToJson(X_WO * PoseFromJson(g["hand_pose"]));
      world["pregrasp_hand_pose"] = PoseToJson(X_WO * PoseFromJson(g["pregrasp_hand_pose"]));
      world["fingertip_centers"] = json::array();
      for (const json& c : g["fingertip_centers"]) world["fingertip_centers"].push_back(point(c));
      world["contact_positions"] = json::array();
      for (const json& c : g["contacts"]) world["contact_positions"].push_back(point(c["position"]));
      g["world"] = world;
    }
}

json HandToJson(const planner::HandModel& hand) {
  json j;
  if (hand.articulated) {
    j["urdf"] = hand.articulated->urdf_path;
    j["hand_file"] = hand.articulated->name;
    j["palm_link"] = hand.articulated->links[hand.articulated->palm_link].name;
    j["joint_order"] = JointOrder(*hand.articulated);
  }
  j["fingers"] = hand.fingers;
  j["tip_radius"] = hand.tip_radius;
  j["tip_curvature"] = hand.fingertip_curvature();
  j["stiffness"] = Vec(hand.stiffness);
  j["grip_force"] = hand.grip_force;
  j["max_grip_force"] = std::isfinite(hand.finger_force_limit()) ? json(hand.finger_force_limit()) : json(nullptr);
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
  j["schema_version"] = kPlanSchemaVersion;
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
  json mesh_warnings = mesh.warnings;
  for (const std::string& w : m.warnings) mesh_warnings.push_back(w);
  j["mesh"]["warnings"] = mesh_warnings;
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
                  {"min_force_share", request.min_force_share},
                  {"mass", request.mass ? json(*request.mass) : json(nullptr)},
                  {"density", request.density ? json(*request.density) : json(nullptr)},
                  {"gravity", request.gravity ? Vec(*request.gravity) : json(nullptr)},
                  {"robustness", {{"samples", request.robustness.samples},
                                  {"position_sigma", request.robustness.position_sigma},
                                  {"normal_sigma_deg", request.robustness.normal_sigma_deg},
                                  {"curvature_sigma", request.robustness.curvature_sigma},
                                  {"friction_sigma", request.robustness.friction_sigma}}}};
  j["load"] = result.load ? json{{"mass", result.mass}, {"force", Vec(result.load->force)}, {"point", Vec(result.load->point)}}
                          : json(nullptr);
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
      if (g.robustness) o["robustness"] = RobustnessToJson(*g.robustness);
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
      // The hand's largest force per contact, where the grip-force scan stopped: a grasp-file
      // field, so that the grasp fed to grasp-stability scans the same range.
      if (std::isfinite(hand.finger_force_limit())) o["max_normal_force"] = hand.finger_force_limit();
      // With a weight: the grasp file's fields (fed back to grasp-stability), and how much of
      // the weight the list's forces carry (normal forces for grasps, the cones for frictional).
      if (result.load) {
        o["external_load"] = LoadToJson(*result.load);
        if (hand.friction) o["friction"] = *hand.friction;
        const auto& capacity = &list == &result.frictional_grasps ? g.analysis.load_capacity_frictional
                                                                   : g.analysis.load_capacity_frictionless;
        const double weight = result.load->force.norm();
        o["holds"] = capacity ? json{{"max_weight", Finite(capacity->max_load_factor * weight)},
                                     {"max_mass", Finite(capacity->max_load_factor * result.mass)},
                                     {"grip_force_needed", capacity->grip_force_needed},
                                     {"holds_the_weight", capacity->max_load_factor >= 1.0}}
                              : json(nullptr);
      }
      if (g.hand_posture && hand.articulated) HandPostureToJson(*hand.articulated, *g.hand_posture, &o);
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
  if (!s.hand_proposals.empty()) {
    json hand = json::object();
    for (const auto& [k, v] : s.hand_proposals) hand[k] = v;
    j["stats"]["hand_proposals"] = hand;
  }
  return j;
}

std::string PlanToCsv(const planner::GraspPlanResult& result) {
  std::ostringstream out;
  out << std::setprecision(10);
  out << "list,rank,family,ranking_value,verdict,frictionless_ranking_value,frictional_ranking_value,"
         "ferrari_canny_epsilon,grip_force,optimal_grip_force,recommended,fingers";
  std::size_t fingers = 0;
  for (const auto* list : {&result.grasps, &result.frictional_grasps})
    for (const planner::PlannedGrasp& g : *list) fingers = std::max(fingers, g.contacts.size());
  for (std::size_t k = 0; k < fingers; ++k)
    out << ",x" << k << ",y" << k << ",z" << k << ",nx" << k << ",ny" << k << ",nz" << k << ",f" << k;
  out << "\n";
  auto num = [](double x) {  // empty for none (a slipping contact, an undefined model)
    std::ostringstream o;
    if (std::isfinite(x)) o << std::setprecision(10) << x;
    return o.str();
  };
  // Each grasp's 1-based place in the recommended order, by list and index (absent: not in it).
  std::map<std::pair<planner::GraspList, int>, std::size_t> place;
  for (std::size_t r = 0; r < result.recommended.size(); ++r)
    place[{result.recommended[r].list, result.recommended[r].index}] = r + 1;
  for (const planner::GraspList which : {planner::GraspList::kFrictionless, planner::GraspList::kFrictional}) {
    const bool frictional = which == planner::GraspList::kFrictional;
    const std::vector<planner::PlannedGrasp>& list = frictional ? result.frictional_grasps : result.grasps;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const planner::PlannedGrasp& g = list[i];
      const stability::GraspAnalysis& a = g.analysis;
      const stability::ModelAnalysis& ranked = frictional ? a.frictional : a.frictionless;
      std::string optimal;
      if (ranked.grip.optimal_scale) optimal = num(ranked.GripForceAt(*ranked.grip.optimal_scale));
      const auto at = place.find({which, static_cast<int>(i)});
      const std::string recommended = at == place.end() ? std::string() : std::to_string(at->second);
      out << planner::ToString(which) << "," << i + 1 << "," << planner::ToString(g.family) << ","
          << num(g.ranking_value) << ",\"" << stability::ToString(a.verdict) << "\","
          << (a.frictionless.defined ? num(a.frictionless.ranking_value) : std::string()) << ","
          << (a.frictional.defined ? num(a.frictional.ranking_value) : std::string()) << ","
          << (g.ferrari_canny ? num(*g.ferrari_canny) : std::string()) << "," << num(a.grip_force) << ","
          << optimal << "," << recommended << "," << g.contacts.size();
      for (const stability::Contact& c : g.contacts)
        out << "," << c.p_OC.x() << "," << c.p_OC.y() << "," << c.p_OC.z() << "," << c.nhat_C.x() << ","
            << c.nhat_C.y() << "," << c.nhat_C.z() << "," << stability::NormalForce(c);
      for (std::size_t k = g.contacts.size(); k < fingers; ++k) out << ",,,,,,,";
      out << "\n";
    }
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
                 : Fixed(ranked.GripForceAt(*ranked.grip.optimal_scale));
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
  for (std::size_t i = 0; i < result.recommended.size(); ++i) {  // all of it, as in the JSON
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
