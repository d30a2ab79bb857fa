#include "apps/grasp_json.h"

#include "apps/json_read.h"

#include <cmath>
#include <iomanip>
#include <set>
#include <sstream>
#include <stdexcept>

namespace grasp::io {
namespace {

using nlohmann::json;
using stability::Contact;
using namespace json_read;  // NOLINT: the strict readers

Contact ReadContact(const json& j, const std::string& source, const std::string& path) {
  if (!j.is_object()) Fail(source, path, "expected an object, got " + TypeName(j));
  CheckKeys(j, {"position", "normal", "principal_direction", "curvatures", "fingertip_curvature",
                "fingertip_radius", "stiffness", "stiffness_matrix", "force"},
            source, path);
  Contact c;
  c.p_OC = ReadVector<3>(Require(j, "position", source, path), source, path + ".position");
  c.nhat_C = ReadVector<3>(Require(j, "normal", source, path), source, path + ".normal");
  c.d1_C = ReadVector<3>(Require(j, "principal_direction", source, path), source,
                         path + ".principal_direction");
  const Eigen::Vector2d kappa =
      ReadVector<2>(Require(j, "curvatures", source, path), source, path + ".curvatures");
  c.kappa1 = kappa[0];
  c.kappa2 = kappa[1];
  const bool has_curvature = j.contains("fingertip_curvature");
  const bool has_radius = j.contains("fingertip_radius");
  if (has_curvature == has_radius) {
    Fail(source, path, has_curvature ? "give fingertip_curvature or fingertip_radius, not both"
                                     : "missing field \"fingertip_curvature\" (or \"fingertip_radius\")");
  }
  if (has_curvature) {
    c.kappa_f = ReadNumber(j["fingertip_curvature"], source, path + ".fingertip_curvature");
  } else {
    const double r = ReadNumber(j["fingertip_radius"], source, path + ".fingertip_radius");
    if (!(r > 0.0)) {
      Fail(source, path + ".fingertip_radius",
           "must be > 0 (m); give a cup or a flat tip as fingertip_curvature");
    }
    c.kappa_f = 1.0 / r;
  }
  const bool has_springs = j.contains("stiffness"), has_matrix = j.contains("stiffness_matrix");
  if (has_springs == has_matrix) {
    Fail(source, path, has_springs ? "give stiffness or stiffness_matrix, not both"
                                   : "missing field \"stiffness\" (or \"stiffness_matrix\")");
  }
  if (has_springs) {
    c.k_C = ReadVector<3>(j["stiffness"], source, path + ".stiffness");
  } else {
    c.K_C = ReadMatrix3(j["stiffness_matrix"], source, path + ".stiffness_matrix");
  }
  c.f_C = ReadVector<3>(Require(j, "force", source, path), source, path + ".force");
  return c;
}

json ToJson(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

json ToJson(const stability::Vector6d& v) {
  json a = json::array();
  for (int i = 0; i < 6; ++i) a.push_back(v[i]);
  return a;
}

json ToJson(const stability::Matrix6d& m) {
  json rows = json::array();
  for (int i = 0; i < 6; ++i) rows.push_back(ToJson(stability::Vector6d(m.row(i).transpose())));
  return rows;
}

const char* ToString(stability::OptimumLocation location) {
  switch (location) {
    case stability::OptimumLocation::kInterior: return "interior";
    case stability::OptimumLocation::kVanishingForce: return "vanishing_force";
    case stability::OptimumLocation::kSearchLimit: return "search_limit";
    case stability::OptimumLocation::kHandLimit: return "hand_limit";
  }
  return "interior";
}

json Finite(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

json GripToJson(const stability::ModelAnalysis& m) {
  const stability::ForceScaleAnalysis& grip = m.grip;
  json intervals = json::array();
  for (const auto& in : grip.stable) {
    intervals.push_back({{"lower", m.GripForceAt(in.lower)},
                         {"upper", in.upper_bounded ? json(m.GripForceAt(in.upper)) : json(nullptr)},
                         {"lower_scale", in.lower},
                         {"upper_scale", in.upper_bounded ? json(in.upper) : json(nullptr)}});
  }
  json j = {{"stable_ranges", intervals}};
  // The hand's largest force, where it bounded the scan: the mean normal force then, and its scale.
  j["hand_limit"] = grip.hand_limit_scale ? json(m.GripForceAt(*grip.hand_limit_scale)) : json(nullptr);
  j["hand_limit_scale"] = grip.hand_limit_scale ? json(*grip.hand_limit_scale) : json(nullptr);
  if (grip.optimal_scale) {
    j["optimal_grip_force"] = m.GripForceAt(*grip.optimal_scale);
    j["optimal_scale"] = *grip.optimal_scale;
    j["optimal_ranking_value"] = grip.optimal_ranking_value;
    j["optimum_location"] = ToString(grip.optimum_location);
  } else {
    j["optimal_grip_force"] = nullptr;
    j["optimal_scale"] = nullptr;
    j["optimal_ranking_value"] = nullptr;
    j["optimum_location"] = nullptr;
  }
  return j;
}

json ModelToJson(const stability::ModelAnalysis& m) {
  json j;
  j["defined"] = m.defined;
  if (!m.defined) {
    j["reason"] = m.undefined_reason;
    for (const char* key : {"hessian", "eigenvalues", "eigenvectors", "min_eigenvalue",
                            "ranking_value", "scaled_eigenvalues", "weakest_mode", "force_range"}) {
      j[key] = nullptr;
    }
    j["stable"] = false;
    j["stable_excluding_spin"] = false;
    return j;
  }
  if (m.hessian_finite) {
    j["hessian"] = ToJson(m.hessian);
    j["eigenvalues"] = ToJson(m.modes.eigenvalues);
    j["eigenvectors"] = json::array();
    for (int i = 0; i < 6; ++i) {
      j["eigenvectors"].push_back(ToJson(stability::Vector6d(m.modes.eigenvectors.col(i))));
    }
    j["min_eigenvalue"] = m.modes.min_eigenvalue;
    j["scaled_eigenvalues"] = ToJson(m.modes.scaled_eigenvalues);
    j["weakest_mode"] = ToJson(m.modes.weakest_mode);
  } else {
    for (const char* key : {"hessian", "eigenvalues", "eigenvectors", "min_eigenvalue",
                            "scaled_eigenvalues", "weakest_mode"}) {
      j[key] = nullptr;
    }
  }
  j["stable"] = m.stable;
  j["stable_excluding_spin"] = m.stable_excluding_spin;
  j["ranking_value"] = Finite(m.ranking_value);
  j["ranking_excludes_spin_mode"] = m.modes.spin_mode_excluded;
  j["force_range"] = GripToJson(m);
  return j;
}

std::string Num(double x, int precision = 6) {
  if (!std::isfinite(x)) return "undefined";  // text output never prints nan or inf
  std::ostringstream out;
  out << std::setprecision(precision) << x;
  return out.str();
}

std::string Row(const stability::Vector6d& v) {
  std::string s;
  for (int i = 0; i < 6; ++i) s += (i ? "  " : "") + Num(v[i]);
  return s;
}

void FormatModel(std::ostringstream& out, const char* title, const stability::ModelAnalysis& m) {
  out << title << "\n";
  if (!m.defined) {
    out << "  not defined: " << m.undefined_reason << "\n";
    return;
  }
  if (m.hessian_finite) {
    out << "  eigenvalues of H (SI, mixed units): " << Row(m.modes.eigenvalues) << "\n";
    out << "  eigenvalues of H_L (N/m):           " << Row(m.modes.scaled_eigenvalues) << "\n";
  } else {
    out << "  H is not finite: a slip margin of Eq. 21 is exactly zero\n";
  }
  out << "  ranking value λ_min(H_L): "
      << (std::isfinite(m.ranking_value) ? Num(m.ranking_value) + " N/m" : "none (a contact slips: Eq. 21 fails)")
      << (m.modes.spin_mode_excluded ? " (spin about the grasp axis excluded)" : "") << "\n";
  out << "  stable (H ≻ 0): " << (m.stable ? "yes" : "no");
  if (m.modes.spin_mode_excluded) {
    out << "; excluding the spin: " << (m.stable_excluding_spin ? "yes" : "no");
  }
  out << "\n";
  if (m.grip.stable.empty()) {
    out << "  stable grip force: none in the searched range\n";
  }
  for (const auto& in : m.grip.stable) {
    out << "  stable grip force: " << Num(m.GripForceAt(in.lower)) << " N < f < "
        << (in.upper_bounded ? Num(m.GripForceAt(in.upper)) + " N" : "(unbounded in the search)")
        << "\n";
  }
  if (m.grip.optimal_scale) {
    out << "  optimal grip force: ";
    if (m.grip.optimum_location == stability::OptimumLocation::kVanishingForce) {
      out << "tends to " << Num(m.grip_at_zero) << " N (stiffest as the grip vanishes; λ_min → "
          << Num(m.grip.optimal_ranking_value) << " N/m)\n";
    } else {
      out << Num(m.GripForceAt(*m.grip.optimal_scale)) << " N (λ_min "
          << Num(m.grip.optimal_ranking_value) << " N/m"
          << (m.grip.optimum_location == stability::OptimumLocation::kSearchLimit
                  ? ", still rising at the top of the search"
                  : m.grip.optimum_location == stability::OptimumLocation::kHandLimit
                        ? ", still rising at the hand's largest force"
                        : "")
          << ")\n";
    }
  }
}

}  // namespace

GraspInput ParseGraspJson(const std::string& text, const std::string& source) {
  json root;
  try {
    root = json::parse(text);
  } catch (const json::exception& e) {  // parse_error, or out_of_range for 1e999
    std::string what = e.what();
    const auto pos = what.find("] ");
    Fail(source, "", "not valid JSON (" + (pos == std::string::npos ? what : what.substr(pos + 2)) + ")");
  }
  if (!root.is_object()) Fail(source, "", "expected a JSON object at the top, got " + TypeName(root));
  CheckKeys(root,
            {"reference_point", "contacts", "characteristic_length", "external_load", "friction", "max_normal_force",
             "name", "comment"},
            source, "");
  GraspInput g;
  if (root.contains("reference_point")) {
    g.reference_point = ReadVector<3>(root["reference_point"], source, "reference_point");
    g.reference_point_given = true;
  }
  if (root.contains("characteristic_length")) {
    const double L = ReadNumber(root["characteristic_length"], source, "characteristic_length");
    if (!(L > 0.0)) Fail(source, "characteristic_length", "must be > 0 (m)");
    g.characteristic_length = L;
  }
  if (root.contains("external_load")) {
    const json& load = root["external_load"];
    if (!load.is_object()) Fail(source, "external_load", "expected an object, got " + TypeName(load));
    CheckKeys(load, {"force", "point"}, source, "external_load");
    stability::ExternalLoad l;
    l.force = ReadVector<3>(Require(load, "force", source, "external_load"), source, "external_load.force");
    l.point = ReadVector<3>(Require(load, "point", source, "external_load"), source, "external_load.point");
    g.external_load = l;
  }
  if (root.contains("friction")) {
    const double mu = ReadNumber(root["friction"], source, "friction");
    if (!(mu >= 0.0)) Fail(source, "friction", "must be >= 0");
    g.friction = mu;
  }
  if (root.contains("max_normal_force")) {
    const double f = ReadNumber(root["max_normal_force"], source, "max_normal_force");
    if (!(f > 0.0)) Fail(source, "max_normal_force", "must be > 0 (N)");
    g.max_normal_force = f;
  }
  for (const char* key : {"name", "comment"}) {
    if (root.contains(key) && !root[key].is_string()) {
      Fail(source, key, "expected a string, got " + TypeName(root[key]));
    }
  }
  g.contacts = ReadContactsJson(Require(root, "contacts", source, ""), source, "contacts");
  return g;
}

std::vector<stability::Contact> ReadContactsJson(const json& contacts, const std::string& source,
                                                 const std::string& path) {
  if (!contacts.is_array()) Fail(source, path, "expected an array, got " + TypeName(contacts));
  std::vector<stability::Contact> out;
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    out.push_back(ReadContact(contacts[i], source, path + "[" + std::to_string(i) + "]"));
  }
  try {
    stability::ValidateContacts(out);
  } catch (const std::invalid_argument& e) {
    Fail(source, path == "contacts" ? "" : path, e.what());
  }
  return out;
}

stability::GraspAnalysisOptions AnalysisOptionsOf(const GraspInput& grasp) {
  stability::GraspAnalysisOptions options;
  options.characteristic_length = grasp.characteristic_length;
  options.load = grasp.external_load;
  options.friction = grasp.friction;
  options.max_normal_force = grasp.max_normal_force;
  return options;
}

std::string NoReferencePointWarning(const std::string& source) {
  return source + " has no reference_point: the stiffness is taken about the origin [0, 0, 0], and its eigenvalues "
                  "(the ranking value) depend on that point; give the object's centroid (a plan's reference_point)";
}

json ContactsToJson(const std::vector<Contact>& contacts) {
  json a = json::array();
  for (const Contact& c : contacts) {
    json j = {{"position", ToJson(c.p_OC)},
              {"normal", ToJson(c.nhat_C)},
              {"principal_direction", ToJson(c.d1_C)},
              {"curvatures", json::array({c.kappa1, c.kappa2})},
              {"fingertip_curvature", c.kappa_f},
              {"force", ToJson(c.f_C)}};
    if (c.K_C) {
      j["stiffness_matrix"] = json::array();
      for (int r = 0; r < 3; ++r) j["stiffness_matrix"].push_back(ToJson(Eigen::Vector3d(c.K_C->row(r).transpose())));
    } else {
      j["stiffness"] = ToJson(c.k_C);
    }
    a.push_back(j);
  }
  return a;
}

json LoadToJson(const stability::ExternalLoad& load) {
  return {{"force", ToJson(load.force)}, {"point", ToJson(load.point)}};
}

json LoadCapacityToJson(const std::optional<stability::LoadCapacity>& c) {
  if (!c) return nullptr;
  return {{"max_load_factor", Finite(c->max_load_factor)},
          {"min_load_factor", c->min_load_factor},
          {"grip_force_needed", c->grip_force_needed}};
}

json AnalysisToJson(const stability::GraspAnalysis& a) {
  json j;
  j["reference_point"] = ToJson(a.p_ref);
  j["characteristic_length"] = a.characteristic_length;
  j["equilibrium_residual"] = {{"force", ToJson(a.net_force)},
                               {"moment", ToJson(a.net_moment)},
                               {"in_equilibrium", a.in_equilibrium}};
  j["grip_force"] = a.grip_force;
  j["frictionless"] = ModelToJson(a.frictionless);
  j["frictionless"]["slip_unstable_contacts"] = a.slip_unstable_contacts;
  json slip = json::array();
  for (const auto& s : a.slip) {
    slip.push_back({{"margins", json::array({s.margin_d1, s.margin_d2})}, {"min_margin", s.margin_min}, {"holds", s.holds}});
  }
  j["frictionless"]["slip_conditions"] = slip;
  j["frictional"] = ModelToJson(a.frictional);
  j["difference"] = a.difference ? ToJson(*a.difference) : json(nullptr);
  j["verdict"] = stability::ToString(a.verdict);
  j["verdict_excluding_spin"] =
      a.verdict_excluding_spin ? json(stability::ToString(*a.verdict_excluding_spin)) : json(nullptr);
  j["spin_mode"] = a.spin_mode ? ToJson(*a.spin_mode) : json(nullptr);
  j["external_load"] = a.load ? LoadToJson(*a.load) : json(nullptr);
  j["load_capacity"] = a.load_capacity_frictional || a.load_capacity_frictionless
                           ? json{{"frictionless", LoadCapacityToJson(a.load_capacity_frictionless)},
                                  {"frictional", LoadCapacityToJson(a.load_capacity_frictional)}}
                           : json(nullptr);
  j["warnings"] = a.warnings;
  return j;
}

std::string FormatAnalysis(const stability::GraspAnalysis& a) {
  std::ostringstream out;
  out << "reference point: [" << Num(a.p_ref.x()) << ", " << Num(a.p_ref.y()) << ", "
      << Num(a.p_ref.z()) << "] m, characteristic length L = " << Num(a.characteristic_length)
      << " m\n";
  out << "equilibrium residual: |force| = " << Num(a.net_force.norm()) << " N, |moment| = "
      << Num(a.net_moment.norm()) << " N m" << (a.in_equilibrium ? "" : "  (NOT in equilibrium)")
      << "\n";
  out << "grip force (mean normal force): " << Num(a.grip_force) << " N\n";
  if (!a.slip.empty()) {
    out << "slip condition (Eq. 21), margins k - f κ' along d1, d2 (N/m):\n";
    for (std::size_t i = 0; i < a.slip.size(); ++i) {
      out << "  contact " << i << ": " << Num(a.slip[i].margin_d1) << ", "
          << Num(a.slip[i].margin_d2) << "  " << (a.slip[i].holds ? "ok" : "SLIPS: unstable")
          << "\n";
    }
  }
  FormatModel(out, "frictionless H^s (Eqs. 16-20):", a.frictionless);
  FormatModel(out, "frictional H^r (Eq. 23):", a.frictional);
  auto capacity = [&](const char* what, const std::optional<stability::LoadCapacity>& c) {
    if (!c) return;
    out << "load capacity, " << what << ": ";
    if (c->max_load_factor == 0.0) {
      out << "the forces do not hold the load\n";
      return;
    }
    out << (std::isinf(c->max_load_factor) ? std::string("any multiple of the load")
                                           : "up to " + Num(c->max_load_factor) + " x the load")
        << " with this grip; grip force needed for the load: " << Num(c->grip_force_needed) << " N\n";
  };
  capacity("normal forces", a.load_capacity_frictionless);
  capacity("forces in the friction cones", a.load_capacity_frictional);
  if (a.spin_mode) {
    out << "note: the contacts are collinear; spin about their line has zero stiffness in both "
           "models (no torsion in the spring model) and is left out of the ranking\n";
  }
  for (const auto& w : a.warnings) out << "warning: " << w << "\n";
  out << "verdict: " << stability::ToString(a.verdict) << "\n";
  if (a.verdict_excluding_spin) {
    out << "verdict excluding the spin: " << stability::ToString(*a.verdict_excluding_spin) << "\n";
  }
  return out.str();
}

}  // namespace grasp::io
