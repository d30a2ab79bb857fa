#include "stability/grasp_analysis.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "stability/grasp_stiffness.h"

namespace grasp::stability {
namespace {

using Eigen::Vector3d;

/// The largest force scale s at which every contact presses at most `max_normal` (N). At
/// scale s the forces are f0_i + s f1_i: with a load the load share and the internal share
/// (`split`), without one 0 and the given forces; each normal force -n̂·f is linear in s.
/// +∞ when no normal force grows with s; 0 when one exceeds the bound already at s = 0.
double HandLimitScale(const std::vector<Contact>& contacts, const std::optional<ForceSplit>& split,
                      double max_normal) {
  double limit = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const Vector3d& nhat = contacts[i].nhat_C;
    const double n0 = split ? -split->load_share[i].dot(nhat) : 0.0;
    const double n1 = split ? -split->internal[i].dot(nhat) : -contacts[i].f_C.dot(nhat);
    if (n0 > max_normal) return 0.0;
    if (n1 > 0) limit = std::min(limit, (max_normal - n0) / n1);
  }
  return limit;
}

/// Where a model's grip-force scan stops for the hand: the smaller of max_normal_force's scale
/// (HandLimitScale(), with the model's split of a load: normal forces only for H^s) and the
/// caller's max_force_scale; none without either.
std::optional<double> ScanLimit(const std::vector<Contact>& contacts, const Vector3d& p_ref,
                                const GraspAnalysisOptions& options, bool normal_only) {
  std::optional<double> limit = options.max_force_scale;
  if (options.max_normal_force) {
    std::optional<ForceSplit> split;
    if (options.load) split = SplitContactForces(contacts, *options.load, p_ref, normal_only);
    const double by_force = HandLimitScale(contacts, split, *options.max_normal_force);
    limit = std::min(limit.value_or(by_force), by_force);
  }
  return limit;
}

ModelAnalysis AnalyzeModel(const ForceScaledStiffness& H, double L, const std::optional<Vector6d>& spin,
                           const GraspAnalysisOptions& options, std::optional<double> hand_limit_scale) {
  ModelAnalysis m;
  m.defined = true;
  const bool slip_ok = H.SlipConditionHolds(1.0);
  m.hessian_finite = true;
  for (const auto& t : H.sliding) {
    if (!t.Finite(1.0)) m.hessian_finite = false;
  }
  if (m.hessian_finite) {
    m.hessian = H.At(1.0);
    m.hessian_finite = m.hessian.allFinite();
  }
  if (m.hessian_finite) m.modes = AnalyzeModes(m.hessian, L, spin);
  m.stable = slip_ok && m.hessian_finite && m.modes.positive_definite;
  m.stable_excluding_spin = slip_ok && m.hessian_finite && m.modes.ranked_modes_positive_definite;
  m.ranking_value = (slip_ok && m.hessian_finite) ? m.modes.ranking_value
                                                  : -std::numeric_limits<double>::infinity();
  if (!options.analyze_grip_force) return m;
  ForceScaleSearch search = options.force_search;
  const bool hand_bounds = hand_limit_scale && *hand_limit_scale < search.max_scale;
  if (hand_bounds) search.max_scale = *hand_limit_scale;
  m.grip = AnalyzeForceScale(H, L, spin, search);
  if (hand_bounds) {
    m.grip.hand_limit_scale = *hand_limit_scale;
    // A range still stable at the top ends at the hand's limit, not at the search's.
    if (!m.grip.stable.empty() && !m.grip.stable.back().upper_bounded) m.grip.stable.back().upper_bounded = true;
    if (m.grip.optimum_location == OptimumLocation::kSearchLimit) m.grip.optimum_location = OptimumLocation::kHandLimit;
  }
  return m;
}

/// Sets the model's map from force scale to grip force (ModelAnalysis::GripForceAt()).
void SetGripScale(const std::vector<Contact>& contacts, const Vector3d& p_ref, const GraspAnalysisOptions& options,
                  double grip_force, bool normal_only, ModelAnalysis* m) {
  if (!options.load) {
    m->grip_per_scale = grip_force;
    return;
  }
  const ForceSplit split = SplitContactForces(contacts, *options.load, p_ref, normal_only);
  const double n = static_cast<double>(contacts.size());
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    m->grip_at_zero += -split.load_share[i].dot(contacts[i].nhat_C) / n;
    m->grip_per_scale += -split.internal[i].dot(contacts[i].nhat_C) / n;
  }
}

Verdict VerdictOf(bool frictionless_stable, bool frictional_stable) {
  if (frictionless_stable) return Verdict::kStableWithOrWithoutFriction;
  if (frictional_stable) return Verdict::kStableWithFriction;
  return Verdict::kUnstable;
}

}  // namespace

const char* ToString(Verdict verdict) {
  switch (verdict) {
    case Verdict::kStableWithOrWithoutFriction: return "stable with or without friction";
    case Verdict::kStableWithFriction: return "stable with friction";
    case Verdict::kUnstable: return "unstable";
  }
  return "unstable";
}

GraspAnalysis AnalyzeGrasp(const std::vector<Contact>& contacts, const Vector3d& p_ref,
                           const GraspAnalysisOptions& options) {
  ValidateContacts(contacts);
  if (!p_ref.allFinite()) throw std::invalid_argument("reference_point is not finite");
  GraspAnalysis g;
  g.p_ref = p_ref;
  g.characteristic_length = options.characteristic_length
                                ? *options.characteristic_length
                                : CalcCharacteristicLength(contacts, p_ref);
  const double L = g.characteristic_length;
  if (!(L > 0.0) || !std::isfinite(L)) {
    throw std::invalid_argument("characteristic_length = " + std::to_string(L) +
                                " must be positive and finite");
  }

  // Equilibrium residual (assumption A2).
  double force_sum = 0.0, normal_sum = 0.0;
  std::vector<int> tangential;
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const Contact& c = contacts[i];
    g.net_force += c.f_C;
    g.net_moment += (c.p_OC - p_ref).cross(c.f_C);
    force_sum += c.f_C.norm();
    normal_sum += NormalForce(c);
    if (TangentialForce(c) > kNormalForceTolerance * c.f_C.norm()) tangential.push_back(int(i));
  }
  g.load = options.load;
  if (options.load) {
    const ExternalLoad& load = *options.load;
    if (!load.force.allFinite()) throw std::invalid_argument("external_load.force is not finite");
    if (!load.point.allFinite()) throw std::invalid_argument("external_load.point is not finite");
    g.net_force += load.force;
    g.net_moment += (load.point - p_ref).cross(load.force);
    force_sum += load.force.norm();
  }
  g.grip_force = normal_sum / static_cast<double>(contacts.size());
  g.in_equilibrium = g.net_force.norm() <= kEquilibriumTolerance * force_sum &&
                     g.net_moment.norm() <= kEquilibriumTolerance * force_sum * L;
  if (!g.in_equilibrium) {
    std::ostringstream out;
    out << "the grasp is not in equilibrium (|net force| = " << g.net_force.norm()
        << " N, |net moment| = " << g.net_moment.norm()
        << " N m): the Hessians are not a stability test away from equilibrium (assumption A2)";
    g.warnings.push_back(out.str());
  }
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const Contact& c = contacts[i];
    if (c.kappa1 + c.kappa_f < 0.0 || c.kappa2 + c.kappa_f < 0.0) {
      g.warnings.push_back("contacts[" + std::to_string(i) +
                           "]: curvature + fingertip_curvature < 0: the fingertip would "
                           "penetrate the surface (its radius exceeds the concave radius)");
    }
  }
  g.spin_mode = FindSpinMode(contacts, p_ref, L);

  // Frictionless model, Eqs. 16–21.
  if (tangential.empty()) {
    const ForceScaledStiffness Hs = MakeFrictionlessStiffness(contacts, p_ref, options.load);
    g.slip.resize(contacts.size());
    for (const auto& t : Hs.sliding) {
      SlipCheck& check = g.slip[t.contact];
      check.margin_d1 = t.Margin(1.0, 0);
      check.margin_d2 = t.Margin(1.0, 1);
      check.margin_min = t.MinMargin(1.0);
      check.holds = t.Holds(1.0);
    }
    for (std::size_t i = 0; i < g.slip.size(); ++i) {
      if (!g.slip[i].holds) g.slip_unstable_contacts.push_back(static_cast<int>(i));
    }
    g.frictionless = AnalyzeModel(Hs, L, g.spin_mode, options, ScanLimit(contacts, p_ref, options, true));
    SetGripScale(contacts, p_ref, options, g.grip_force, true, &g.frictionless);
    if (options.load) {
      g.load_capacity_frictionless = CalcLoadCapacity(contacts, *options.load, p_ref, std::nullopt, true);
    }
  } else {
    std::ostringstream out;
    out << "the frictionless model needs normal contact forces; contact";
    out << (tangential.size() > 1 ? "s " : " ");
    for (std::size_t j = 0; j < tangential.size(); ++j) out << (j ? ", " : "") << tangential[j];
    out << (tangential.size() > 1 ? " have" : " has") << " a tangential force";
    g.frictionless.undefined_reason = out.str();
  }

  // Rolling model, Eq. 23.
  g.frictional = AnalyzeModel(MakeRollingStiffness(contacts, p_ref, options.load), L, g.spin_mode, options,
                              ScanLimit(contacts, p_ref, options, false));
  SetGripScale(contacts, p_ref, options, g.grip_force, false, &g.frictional);
  if (options.load) {
    g.load_capacity_frictional = CalcLoadCapacity(contacts, *options.load, p_ref, options.friction, false);
  }

  if (g.frictionless.defined && g.frictionless.hessian_finite) {
    g.difference = g.frictional.hessian - g.frictionless.hessian;  // Eq. 24
  }
  g.verdict = VerdictOf(g.frictionless.stable, g.frictional.stable);
  if (g.spin_mode) {
    g.verdict_excluding_spin =
        VerdictOf(g.frictionless.stable_excluding_spin, g.frictional.stable_excluding_spin);
  }
  return g;
}

}  // namespace grasp::stability
