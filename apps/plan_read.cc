// Reading a plan back (docs/grasp-plan.md, "Reading a plan"): ParsePlanJson() and the one
// validation every reader of a plan calls (grasp-sim, grasp-report, Python's
// plan_from_json / load_plan), so a plan that passes can be read by each of them without
// a missing field, a wrong type, a non-finite number or an index past its list.
#include <cmath>
#include <optional>
#include <set>
#include <string>

#include "apps/grasp_json.h"
#include "apps/json_read.h"
#include "apps/plan_json.h"

namespace grasp::io {
namespace {

using nlohmann::json;
using namespace json_read;  // NOLINT: the strict readers

std::string At(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }
std::string Index(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

/// Checks one plan document; every message names the source and the field's path
/// ("plan.json: grasps[2].frictional.hessian[5]: expected an array of 6 numbers, got null").
class PlanChecker {
 public:
  explicit PlanChecker(const std::string& source) : source_(source) {}

  void Plan(const json& plan) const {
    if (!plan.is_object()) Fail(source_, "", "a plan is a JSON object, got " + TypeName(plan));
    for (const char* key : {"status", "message", "grasps", "frictional_grasps", "recommended", "reference_point",
                            "characteristic_length", "stats", "hand", "request", "mesh"})
      if (!plan.contains(key)) Fail(source_, "", std::string("not a plan: missing field '") + key + "'");
    if (plan.contains("schema_version")) {
      const long version = Integer(plan["schema_version"], "schema_version", 0, 1L << 30);
      if (version > kPlanSchemaVersion)
        Fail(source_, "schema_version",
             std::to_string(version) + ": written by a newer grasp-plan; this one reads schema " +
                 std::to_string(kPlanSchemaVersion) + " (and plans without the field, which are of it)");
      if (version < 1) Fail(source_, "schema_version", "must be >= 1, got " + std::to_string(version));
    }
    OneOf(Req(plan, "status", ""), "status", {"success", "no_stable_grasp", "no_grasp", "time_limit", "invalid_mesh", "cancelled"});
    String(Req(plan, "message", ""), "message");
    Strings(Req(plan, "warnings", ""), "warnings");
    Mesh(Req(plan, "mesh", ""));
    const bool urdf = Hand(Req(plan, "hand", ""));
    Request(Req(plan, "request", ""));
    if (plan.contains("load") && !plan["load"].is_null()) {
      const json& load = plan["load"];
      Object(load, "load");
      Number(Req(load, "mass", "load"), "load.mass");
      Vector(Req(load, "force", "load"), "load.force", 3);
      Vector(Req(load, "point", "load"), "load.point", 3);
    }
    if (plan.contains("object_pose")) Pose(plan["object_pose"], "object_pose");
    Vector(Req(plan, "reference_point", ""), "reference_point", 3);
    Positive(Req(plan, "characteristic_length", ""), "characteristic_length");
    Stats(Req(plan, "stats", ""));
    std::optional<std::set<std::string>> joints;  // named by the first posed grasp: every map has these
    for (const char* list : {"grasps", "frictional_grasps"}) {
      const json& grasps = Req(plan, list, "");
      Array(grasps, list);
      for (std::size_t i = 0; i < grasps.size(); ++i) Grasp(grasps[i], Index(list, i), i, urdf, &joints);
    }
    if (joints) JointOrder(plan["hand"], *joints);
    const json& recommended = Req(plan, "recommended", "");
    Array(recommended, "recommended");
    for (std::size_t i = 0; i < recommended.size(); ++i) {
      const std::string path = Index("recommended", i);
      const json& r = recommended[i];
      Object(r, path);
      const std::string list = OneOf(Req(r, "list", path), At(path, "list"), {"grasps", "frictional_grasps"});
      const long size = static_cast<long>(plan[list].size());
      if (size == 0) Fail(source_, At(path, "list"), "points into " + list + ", which is empty");
      Integer(Req(r, "rank", path), At(path, "rank"), 1, size);
    }
  }

 private:
  const json& Req(const json& object, const char* key, const std::string& path) const {
    return Require(object, key, source_, path);
  }
  void Object(const json& j, const std::string& path) const {
    if (!j.is_object()) Fail(source_, path, "expected an object, got " + TypeName(j));
  }
  void Array(const json& j, const std::string& path) const {
    if (!j.is_array()) Fail(source_, path, "expected an array, got " + TypeName(j));
  }
  /// An array of `n` (`of`: what its elements are, for the message).
  void Array(const json& j, const std::string& path, std::size_t n, const std::string& of = "") const {
    if (!j.is_array() || j.size() != n)
      Fail(source_, path, "expected an array of " + std::to_string(n) + of + ", got " +
                              (j.is_array() ? "an array of " + std::to_string(j.size()) : TypeName(j)));
  }
  double Number(const json& j, const std::string& path) const { return ReadNumber(j, source_, path); }
  void NumberOrNull(const json& j, const std::string& path) const {
    if (!j.is_null()) Number(j, path);
  }
  void Positive(const json& j, const std::string& path) const {
    if (!(Number(j, path) > 0.0)) Fail(source_, path, "must be > 0");
  }
  void NonNegative(const json& j, const std::string& path) const {
    if (!(Number(j, path) >= 0.0)) Fail(source_, path, "must be >= 0");
  }
  long Integer(const json& j, const std::string& path, long lo, long hi) const {
    const double x = Number(j, path);
    if (x != std::floor(x) || x < static_cast<double>(lo) || x > static_cast<double>(hi))
      Fail(source_, path,
           "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + j.dump());
    return static_cast<long>(x);
  }
  void Bool(const json& j, const std::string& path) const {
    if (!j.is_boolean()) Fail(source_, path, "expected true or false, got " + TypeName(j));
  }
  std::string String(const json& j, const std::string& path) const {
    if (!j.is_string()) Fail(source_, path, "expected a string, got " + TypeName(j));
    return j.get<std::string>();
  }
  void Strings(const json& j, const std::string& path) const {
    Array(j, path);
    for (std::size_t i = 0; i < j.size(); ++i) String(j[i], Index(path, i));
  }
  std::string OneOf(const json& j, const std::string& path, const std::set<std::string>& values) const {
    const std::string s = String(j, path);
    if (!values.count(s)) {
      std::string list;
      for (const std::string& v : values) list += (list.empty() ? "\"" : ", \"") + v + "\"";
      Fail(source_, path, "\"" + s + "\" is not one of " + list);
    }
    return s;
  }
  void Vector(const json& j, const std::string& path, std::size_t n) const {
    Array(j, path, n, " numbers");
    for (std::size_t i = 0; i < n; ++i) Number(j[i], Index(path, i));
  }
  void VectorOrNull(const json& j, const std::string& path, std::size_t n) const {
    if (!j.is_null()) Vector(j, path, n);
  }
  /// `rows` rows of `n` numbers each.
  void Rows(const json& j, const std::string& path, std::size_t rows, std::size_t n) const {
    Array(j, path, rows);
    for (std::size_t r = 0; r < rows; ++r) Vector(j[r], Index(path, r), n);
  }
  void RowsOrNull(const json& j, const std::string& path, std::size_t rows, std::size_t n) const {
    if (!j.is_null()) Rows(j, path, rows, n);
  }
  /// {"rotation": 9 numbers row-major, a rotation within 1e-6; "translation": 3 numbers (m)}.
  void Pose(const json& j, const std::string& path) const {
    Object(j, path);
    const json& r = Req(j, "rotation", path);
    Vector(r, At(path, "rotation"), 9);
    Vector(Req(j, "translation", path), At(path, "translation"), 3);
    CheckRotation(PoseFromJson(j).linear(), source_, At(path, "rotation"));
  }
  /// A joint name → value map; with `names`, exactly those joints.
  void JointMap(const json& j, const std::string& path, const std::set<std::string>* names) const {
    Object(j, path);
    for (const auto& item : j.items()) Number(item.value(), At(path, item.key()));
    if (!names) return;
    for (const std::string& name : *names)
      if (!j.contains(name)) Fail(source_, path, "no joint '" + name + "' (the plan's other joint maps have it)");
    if (j.size() != names->size())
      for (const auto& item : j.items())
        if (!names->count(item.key()))
          Fail(source_, At(path, item.key()), "not a joint of the plan's other joint maps");
  }

  void Mesh(const json& m) const {
    Object(m, "mesh");
    if (m.contains("file")) String(m["file"], "mesh.file");  // absent: the tools ask for --mesh
    if (m.contains("units_scale")) Positive(m["units_scale"], "mesh.units_scale");
    for (const char* key : {"triangles", "triangles_planned", "vertices"})
      if (m.contains(key)) Integer(m[key], At("mesh", key), 0, 1L << 40);
    if (m.contains("surface_area")) NonNegative(m["surface_area"], "mesh.surface_area");
    if (m.contains("volume")) NumberOrNull(m["volume"], "mesh.volume");
    for (const char* key : {"watertight", "centroid_is_volumetric"})
      if (m.contains(key)) Bool(m[key], At("mesh", key));
    if (m.contains("centroid")) Vector(m["centroid"], "mesh.centroid", 3);
    if (m.contains("warnings")) Strings(m["warnings"], "mesh.warnings");
  }

  /// The plan's hand object (HandToJson); true for a URDF hand.
  bool Hand(const json& h) const {
    Object(h, "hand");
    Integer(Req(h, "fingers", "hand"), "hand.fingers", 1, 1000);
    Positive(Req(h, "tip_radius", "hand"), "hand.tip_radius");
    for (const char* key : {"tip_curvature", "grip_force", "link_radius", "link_length", "max_span", "min_spacing"})
      if (h.contains(key)) Number(h[key], At("hand", key));
    if (h.contains("stiffness")) Vector(h["stiffness"], "hand.stiffness", 3);
    if (h.contains("friction") && !h["friction"].is_null()) NonNegative(h["friction"], "hand.friction");
    if (h.contains("max_grip_force") && !h["max_grip_force"].is_null())
      Positive(h["max_grip_force"], "hand.max_grip_force");
    if (h.contains("table") && !h["table"].is_null()) {
      Object(h["table"], "hand.table");
      Vector(Req(h["table"], "normal", "hand.table"), "hand.table.normal", 3);
      Number(Req(h["table"], "offset", "hand.table"), "hand.table.offset");
    }
    for (const char* key : {"urdf", "hand_file", "palm_link"})
      if (h.contains(key)) String(h[key], At("hand", key));
    if (h.contains("joint_order")) {
      if (!h.contains("urdf")) Fail(source_, "hand.joint_order", "in a plan whose hand is not a URDF hand (hand.urdf)");
      Strings(h["joint_order"], "hand.joint_order");
      std::set<std::string> seen;
      for (const json& name : h["joint_order"])
        if (!seen.insert(name.get<std::string>()).second)
          Fail(source_, "hand.joint_order", "names joint '" + name.get<std::string>() + "' twice");
    }
    return h.contains("urdf");
  }

  /// hand.joint_order, where the plan has it, names the joints of the grasps' joint maps.
  void JointOrder(const json& h, const std::set<std::string>& joints) const {
    if (!h.contains("joint_order")) return;
    std::set<std::string> order;
    for (const json& name : h["joint_order"]) order.insert(name.get<std::string>());
    for (const std::string& name : joints)
      if (!order.count(name)) Fail(source_, "hand.joint_order", "does not name joint '" + name + "' of the grasps");
    for (const std::string& name : order)
      if (!joints.count(name)) Fail(source_, "hand.joint_order", "names joint '" + name + "', which no grasp has");
  }

  void Request(const json& r) const {
    Object(r, "request");
    for (const char* key : {"mass", "density"})
      if (r.contains(key) && !r[key].is_null()) Positive(r[key], At("request", key));
    if (r.contains("gravity")) VectorOrNull(r["gravity"], "request.gravity", 3);
    for (const char* key : {"max_candidates", "top_k", "target_sites"})
      if (r.contains(key)) Integer(r[key], At("request", key), 0, 1L << 40);
    if (r.contains("seed") && !r["seed"].is_number_unsigned()) Integer(r["seed"], "request.seed", 0, 1L << 53);
    for (const char* key : {"min_separation", "time_limit", "site_spacing", "max_normal_tilt_deg",
                            "penetration_tolerance", "min_force_share"})
      if (r.contains(key)) Number(r[key], At("request", key));
    if (r.contains("robustness")) {
      const json& b = r["robustness"];
      Object(b, "request.robustness");
      for (const auto& item : b.items()) Number(item.value(), At("request.robustness", item.key()));
    }
  }

  void Stats(const json& s) const {
    Object(s, "stats");
    for (const char* key : {"sites_sampled", "sites_usable", "proposals", "candidates_ranked", "candidates_stable",
                            "frictional_candidates_ranked", "frictional_candidates_stable"})
      if (s.contains(key)) Integer(s[key], At("stats", key), 0, 1L << 53);
    for (const char* key : {"sites_rejected", "candidates_rejected", "frictional_candidates_rejected", "hand_proposals"})
      if (s.contains(key)) {
        Object(s[key], At("stats", key));
        for (const auto& item : s[key].items()) Integer(item.value(), At(At("stats", key), item.key()), 0, 1L << 53);
      }
    if (s.contains("seconds")) {
      Object(s["seconds"], "stats.seconds");
      for (const auto& item : s["seconds"].items()) NonNegative(item.value(), At("stats.seconds", item.key()));
    }
    for (const char* key : {"budget_reached", "time_limit_reached", "frictional_ran"})
      if (s.contains(key)) Bool(s[key], At("stats", key));
  }

  /// A model of grasp-stability --json (frictionless H^s or frictional H^r).
  void Model(const json& m, const std::string& path) const {
    Object(m, path);
    Bool(Req(m, "defined", path), At(path, "defined"));
    Bool(Req(m, "stable", path), At(path, "stable"));
    RowsOrNull(Req(m, "hessian", path), At(path, "hessian"), 6, 6);
    RowsOrNull(Req(m, "eigenvectors", path), At(path, "eigenvectors"), 6, 6);
    for (const char* key : {"eigenvalues", "scaled_eigenvalues", "weakest_mode"})
      VectorOrNull(Req(m, key, path), At(path, key), 6);
    for (const char* key : {"min_eigenvalue", "ranking_value"}) NumberOrNull(Req(m, key, path), At(path, key));
    const json& range = Req(m, "force_range", path);
    if (range.is_null()) return;
    const std::string at = At(path, "force_range");
    Object(range, at);
    const json& intervals = Req(range, "stable_ranges", at);
    Array(intervals, At(at, "stable_ranges"));
    for (std::size_t i = 0; i < intervals.size(); ++i) {
      const std::string p = Index(At(at, "stable_ranges"), i);
      Object(intervals[i], p);
      for (const char* key : {"lower", "lower_scale"}) Number(Req(intervals[i], key, p), At(p, key));
      for (const char* key : {"upper", "upper_scale"}) NumberOrNull(Req(intervals[i], key, p), At(p, key));
    }
    for (const char* key : {"optimal_grip_force", "optimal_scale", "optimal_ranking_value"})
      NumberOrNull(Req(range, key, at), At(at, key));
    const json& where = Req(range, "optimum_location", at);
    if (!where.is_null()) OneOf(where, At(at, "optimum_location"), {"interior", "vanishing_force", "search_limit", "hand_limit"});
  }

  /// One grasp of a list: index `i` (its rank is i + 1).
  void Grasp(const json& g, const std::string& path, std::size_t i, bool urdf,
             std::optional<std::set<std::string>>* joints) const {
    Object(g, path);
    Integer(Req(g, "rank", path), At(path, "rank"), static_cast<long>(i + 1), static_cast<long>(i + 1));
    String(Req(g, "family", path), At(path, "family"));
    const std::size_t n = ReadContactsJson(Req(g, "contacts", path), source_, At(path, "contacts")).size();
    Rows(Req(g, "fingertip_centers", path), At(path, "fingertip_centers"), n, 3);
    Rows(Req(g, "approach_directions", path), At(path, "approach_directions"), n, 3);
    Vector(Req(g, "normal_forces", path), At(path, "normal_forces"), n);
    NumberOrNull(Req(g, "ranking_value", path), At(path, "ranking_value"));
    const std::set<std::string> verdicts = {"stable with or without friction", "stable with friction", "unstable"};
    OneOf(Req(g, "verdict", path), At(path, "verdict"), verdicts);
    const json& spin = Req(g, "spin_mode", path);
    VectorOrNull(spin, At(path, "spin_mode"), 6);
    const json& excluding = Req(g, "verdict_excluding_spin", path);
    if (!excluding.is_null()) OneOf(excluding, At(path, "verdict_excluding_spin"), verdicts);
    NumberOrNull(Req(g, "ferrari_canny_epsilon", path), At(path, "ferrari_canny_epsilon"));
    Number(Req(g, "grip_force", path), At(path, "grip_force"));
    Vector(Req(g, "reference_point", path), At(path, "reference_point"), 3);
    Positive(Req(g, "characteristic_length", path), At(path, "characteristic_length"));
    Model(Req(g, "frictionless", path), At(path, "frictionless"));
    Model(Req(g, "frictional", path), At(path, "frictional"));
    Strings(Req(g, "warnings", path), At(path, "warnings"));
    if (g.contains("selection_block")) Integer(g["selection_block"], At(path, "selection_block"), 0, 1L << 40);
    if (g.contains("normal_tilt_deg")) Vector(g["normal_tilt_deg"], At(path, "normal_tilt_deg"), n);
    if (g.contains("site_indices")) {
      Array(g["site_indices"], At(path, "site_indices"), n);
      for (std::size_t k = 0; k < n; ++k)
        Integer(g["site_indices"][k], Index(At(path, "site_indices"), k), 0, 1L << 40);
    }
    if (g.contains("robustness") && !g["robustness"].is_null()) {
      const json& r = g["robustness"];
      const std::string at = At(path, "robustness");
      Object(r, at);
      const long samples = Integer(Req(r, "samples", at), At(at, "samples"), 0, 1L << 40);
      for (const char* key : {"in_equilibrium", "stable"}) Integer(Req(r, key, at), At(at, key), 0, samples);
      const double fraction = Number(Req(r, "stable_fraction", at), At(at, "stable_fraction"));
      if (!(fraction >= 0.0 && fraction <= 1.0)) Fail(source_, At(at, "stable_fraction"), "must be in [0, 1]");
      for (const char* key : {"ranking_value_mean", "ranking_value_q10", "ferrari_canny_mean", "ferrari_canny_q10"})
        NumberOrNull(Req(r, key, at), At(at, key));
    }
    if (g.contains("holds") && !g["holds"].is_null()) {
      const json& h = g["holds"];
      const std::string at = At(path, "holds");
      Object(h, at);
      for (const char* key : {"max_weight", "max_mass"}) NumberOrNull(Req(h, key, at), At(at, key));
      Number(Req(h, "grip_force_needed", at), At(at, "grip_force_needed"));
      Bool(Req(h, "holds_the_weight", at), At(at, "holds_the_weight"));
    }
    if (g.contains("external_load") && !g["external_load"].is_null()) {
      const json& load = g["external_load"];
      Object(load, At(path, "external_load"));
      Vector(Req(load, "force", At(path, "external_load")), At(path, "external_load.force"), 3);
      Vector(Req(load, "point", At(path, "external_load")), At(path, "external_load.point"), 3);
    }
    if (g.contains("friction")) NonNegative(g["friction"], At(path, "friction"));
    if (g.contains("max_normal_force")) Positive(g["max_normal_force"], At(path, "max_normal_force"));
    Posture(g, path, n, urdf, joints);
    if (g.contains("simulation")) {
      const json& s = g["simulation"];
      const std::string at = At(path, "simulation");
      Object(s, at);
      const long trials = Integer(Req(s, "trials", at), At(at, "trials"), 0, 1L << 40);
      Integer(Req(s, "successes", at), At(at, "successes"), 0, trials);
    }
  }

  /// A URDF hand's posture of a grasp (docs/hands.md): all of it or none, with n fingers and
  /// the same joints as every other posed grasp of the plan.
  void Posture(const json& g, const std::string& path, std::size_t n, bool urdf,
               std::optional<std::set<std::string>>* joints) const {
    static const char* const kFields[] = {"hand_pose", "pregrasp_hand_pose", "joint_positions",
                                          "pregrasp_joint_positions", "joint_torques", "finger_links", "finger_names"};
    if (!g.contains("hand_pose")) {
      if (urdf) Fail(source_, path, "missing field \"hand_pose\" (the plan's hand is a URDF hand)");
      for (const char* key : kFields)
        if (g.contains(key)) Fail(source_, At(path, key), "without hand_pose (a posed hand gives both)");
      if (g.contains("world")) Fail(source_, At(path, "world"), "without hand_pose");
      return;
    }
    if (!urdf) Fail(source_, At(path, "hand_pose"), "in a plan whose hand is not a URDF hand (hand.urdf)");
    for (const char* key : {"hand_pose", "pregrasp_hand_pose"}) Pose(Req(g, key, path), At(path, key));
    if (!*joints) {  // the joints named by the first posed grasp's three maps
      joints->emplace();
      for (const char* key : {"joint_positions", "pregrasp_joint_positions", "joint_torques"}) {
        const json& q = Req(g, key, path);
        JointMap(q, At(path, key), nullptr);
        for (const auto& item : q.items()) (*joints)->insert(item.key());
      }
    }
    for (const char* key : {"joint_positions", "pregrasp_joint_positions", "joint_torques"})
      JointMap(Req(g, key, path), At(path, key), &**joints);
    for (const char* key : {"finger_links", "finger_names"}) {
      Array(Req(g, key, path), At(path, key), n);
      Strings(g[key], At(path, key));
    }
    if (g.contains("world")) {
      const json& w = g["world"];
      const std::string at = At(path, "world");
      Object(w, at);
      for (const char* key : {"hand_pose", "pregrasp_hand_pose"}) Pose(Req(w, key, at), At(at, key));
      for (const char* key : {"fingertip_centers", "contact_positions"}) Rows(Req(w, key, at), At(at, key), n, 3);
    }
  }

  const std::string& source_;
};

}  // namespace

void ValidatePlanJson(const json& plan, const std::string& source) { PlanChecker(source).Plan(plan); }

json ParsePlanJson(const std::string& text, const std::string& source) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {  // parse_error, or out_of_range for a number like 1e999
    Fail(source, "", std::string("not valid JSON: ") + e.what());
  }
  ValidatePlanJson(j, source);
  return j;
}

}  // namespace grasp::io
