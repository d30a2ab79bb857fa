#include "stability/grip_force.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "stability/modal_analysis.h"

namespace grasp::stability {
namespace {

constexpr int kBisections = 64;  // on a log scale: far below 1e-13 relative for any bracket

class ScaleProbe {
 public:
  ScaleProbe(const ForceScaledStiffness& H, double L, const std::optional<Vector6d>& spin)
      : H_(H), L_(L), spin_(spin) {}

  /// H(s) ≻ 0 within kDefinitenessTolerance and Eq. 21 holds: the verdict at s.
  bool Stable(double s) const {
    return H_.SlipConditionHolds(s) && CalcRankingValue(H_.At(s), L_, spin_).positive_definite;
  }
  /// λ_min > 0 exactly: the side of a boundary, which is a root of λ_min(s) (or the slip limit).
  bool Positive(double s) const {
    return H_.SlipConditionHolds(s) && CalcRankingValue(H_.At(s), L_, spin_).value > 0.0;
  }
  double Value(double s) const { return CalcRankingValue(H_.At(s), L_, spin_).value; }
  /// d λ_min(H_L(s)) / ds = vᵀ (dH/ds) v for the weakest unit mode v (Hellmann–Feynman).
  double Slope(double s) const {
    Vector6d v;
    CalcRankingValue(H_.At(s), L_, spin_, &v);
    return v.dot(H_.DerivativeAt(s) * v);
  }

 private:
  const ForceScaledStiffness& H_;
  double L_;
  const std::optional<Vector6d>& spin_;
};

double GeometricMean(double a, double b) { return std::sqrt(a * b); }

/// The boundary between a and b, where λ_min(s) crosses zero or Eq. 21 starts to fail,
/// given that exactly one of a and b is on the positive side.
double BisectBoundary(const ScaleProbe& probe, double a, double b) {
  const bool positive_a = probe.Positive(a);
  for (int i = 0; i < kBisections && b / a > 1.0 + 1e-14; ++i) {
    const double m = GeometricMean(a, b);
    (probe.Positive(m) == positive_a ? a : b) = m;
  }
  return GeometricMean(a, b);
}

}  // namespace

ForceScaleAnalysis AnalyzeForceScale(const ForceScaledStiffness& H, double L,
                                     const std::optional<Vector6d>& spin_mode,
                                     const ForceScaleSearch& search) {
  ForceScaleAnalysis result;
  const ScaleProbe probe(H, L, spin_mode);
  const double slip_limit = H.SlipLimitScale();
  const double top = std::min(search.max_scale, slip_limit * (1.0 - 1e-9));
  if (!(top > search.min_scale)) return result;

  const int n = std::max(2, static_cast<int>(std::ceil(std::log10(top / search.min_scale) *
                                                       search.points_per_decade)) + 1);
  std::vector<double> s(n);
  std::vector<char> stable(n), positive(n);
  for (int i = 0; i < n; ++i) {
    s[i] = search.min_scale * std::pow(top / search.min_scale, static_cast<double>(i) / (n - 1));
    stable[i] = probe.Stable(s[i]);
    positive[i] = stable[i] || probe.Positive(s[i]);
  }

  // Stable intervals: the runs of grid points where λ_min > 0 that hold at least one point
  // stable within the definiteness tolerance. Their ends are roots of λ_min(s) (or the slip
  // limit), bisected; the tolerance only decides whether a run counts, since it flips
  // where λ_min → 0 without crossing zero (as s → 0, when the force terms vanish).
  struct Run {
    int first, last;  // grid indices
  };
  std::vector<Run> runs;
  for (int i = 0; i < n; ++i) {
    if (!positive[i] || (i > 0 && positive[i - 1])) continue;
    int j = i;
    while (j + 1 < n && positive[j + 1]) ++j;
    if (std::any_of(stable.begin() + i, stable.begin() + j + 1, [](char c) { return c != 0; })) runs.push_back({i, j});
  }
  for (const Run& run : runs) {
    ScaleInterval interval;
    interval.lower = (run.first == 0) ? 0.0 : BisectBoundary(probe, s[run.first - 1], s[run.first]);
    if (run.last + 1 < n) {
      interval.upper = BisectBoundary(probe, s[run.last], s[run.last + 1]);
    } else {
      interval.upper = std::min(search.max_scale, slip_limit);
      interval.upper_bounded = slip_limit <= search.max_scale;
    }
    result.stable.push_back(interval);
  }
  if (result.stable.empty()) return result;

  // The optimum: the best stable grid point, refined by bisecting the sign of the slope
  // between its neighbours in its run, or the run's bisected ends where it has none (the
  // maximum may lie between the last grid point and the boundary).
  int best = -1, best_run = -1;
  double best_value = 0.0;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    for (int i = runs[r].first; i <= runs[r].last; ++i) {
      if (!stable[i]) continue;
      const double v = probe.Value(s[i]);
      if (best < 0 || v > best_value) { best = i; best_run = static_cast<int>(r); best_value = v; }
    }
  }
  const Run& run = runs[best_run];
  const ScaleInterval& interval = result.stable[best_run];
  double s_best = s[best];
  if (best + 1 == n) {
    result.optimum_location = OptimumLocation::kSearchLimit;
  } else if (best == 0 && probe.Slope(s[0]) < 0.0) {
    result.optimum_location = OptimumLocation::kVanishingForce;
  } else {
    double a = best > run.first ? s[best - 1] : (interval.lower > 0.0 ? interval.lower : s[best]);
    double b = best < run.last ? s[best + 1] : interval.upper;
    if (a < b) {
      for (int i = 0; i < kBisections && b / a > 1.0 + 1e-15; ++i) {
        const double m = GeometricMean(a, b);
        (probe.Slope(m) > 0.0 ? a : b) = m;
      }
      const double refined = GeometricMean(a, b);
      const double v = probe.Value(refined);
      if (probe.Stable(refined) && v >= best_value) { s_best = refined; best_value = v; }
    }
  }
  result.optimal_scale = s_best;
  result.optimal_ranking_value = best_value;
  return result;
}

LoadCapacity CalcLoadCapacity(const std::vector<Contact>& contacts, const ExternalLoad& load,
                              const Eigen::Vector3d& p_ref, const std::optional<double>& mu, bool normal_only) {
  const ForceSplit split = SplitContactForces(contacts, load, p_ref, normal_only);
  const std::size_t n = contacts.size();
  double scale = 0.0;  // N, for the tolerance
  for (std::size_t i = 0; i < n; ++i) scale += (split.load_share[i].norm() + split.internal[i].norm()) / n;
  const double tolerance = 1e-12 * scale;  // rounding of forces placed on a cone's edge
  // G(t) = min_i (μ f_n - |f_t|) (or f_n) of f_i(t) = f1_i + t f0_i: concave in t (a minimum of
  // linear minus convex functions), so {G ≥ 0} is one interval.
  auto G = [&](double t) {
    double worst = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d f = split.internal[i] + t * split.load_share[i];
      const Eigen::Vector3d& nhat = contacts[i].nhat_C;
      const double pressing = -f.dot(nhat);
      const double margin = mu ? *mu * pressing - (f + pressing * nhat).norm() : pressing;
      worst = std::min(worst, margin);
    }
    return worst;
  };
  auto feasible = [&](double t) { return G(t) >= -tolerance; };
  constexpr double kTop = 1e6;
  LoadCapacity capacity;
  double anchor = 1.0;
  if (!feasible(anchor)) {
    bool found = false;
    for (int k = -120; k <= 120 && !found; ++k) {  // 20 points a decade from 1e-6 to 1e6
      anchor = std::pow(10.0, k / 20.0);
      found = feasible(anchor);
    }
    if (!found) return capacity;
  }
  auto bisect = [&](double good, double bad) {
    for (int i = 0; i < 200 && std::abs(bad - good) > 1e-13 * std::abs(good); ++i) {
      const double m = 0.5 * (good + bad);
      (feasible(m) ? good : bad) = m;
    }
    return good;
  };
  capacity.max_load_factor = feasible(kTop) ? std::numeric_limits<double>::infinity() : bisect(anchor, kTop);
  capacity.min_load_factor = feasible(0.0) ? 0.0 : bisect(anchor, 0.0);
  // At the largest factor t the forces are t (f0 + f1 / t): the grip f1 / t holds the load.
  const double grip_scale = std::isinf(capacity.max_load_factor) ? 0.0 : 1.0 / capacity.max_load_factor;
  double normal_sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    normal_sum += -(split.load_share[i] + grip_scale * split.internal[i]).dot(contacts[i].nhat_C);
  }
  capacity.grip_force_needed = normal_sum / static_cast<double>(n);
  return capacity;
}

}  // namespace grasp::stability
