#include "stability/grip_force.h"

#include <algorithm>
#include <cmath>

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
/// given that exactly one of a and b is stable.
double BisectBoundary(const ScaleProbe& probe, double a, double b) {
  const bool positive_a = probe.Stable(a);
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
  std::vector<char> stable(n);
  for (int i = 0; i < n; ++i) {
    s[i] = search.min_scale * std::pow(top / search.min_scale, static_cast<double>(i) / (n - 1));
    stable[i] = probe.Stable(s[i]);
  }

  // Stable intervals, with their boundaries bisected.
  for (int i = 0; i < n; ++i) {
    if (!stable[i] || (i > 0 && stable[i - 1])) continue;
    ScaleInterval interval;
    interval.lower = (i == 0) ? 0.0 : BisectBoundary(probe, s[i - 1], s[i]);
    int j = i;
    while (j + 1 < n && stable[j + 1]) ++j;
    if (j + 1 < n) {
      interval.upper = BisectBoundary(probe, s[j], s[j + 1]);
    } else {
      interval.upper = std::min(search.max_scale, slip_limit);
      interval.upper_bounded = slip_limit <= search.max_scale;
    }
    result.stable.push_back(interval);
  }
  if (result.stable.empty()) return result;

  // The optimum: the best stable grid point, refined by bisecting the sign of the slope.
  int best = -1;
  double best_value = 0.0;
  for (int i = 0; i < n; ++i) {
    if (!stable[i]) continue;
    const double v = probe.Value(s[i]);
    if (best < 0 || v > best_value) { best = i; best_value = v; }
  }
  double s_best = s[best];
  if (best + 1 == n) {
    result.optimum_location = OptimumLocation::kSearchLimit;
  } else if (best == 0 && probe.Slope(s[0]) < 0.0) {
    result.optimum_location = OptimumLocation::kVanishingForce;
  } else {
    double a = (best > 0 && stable[best - 1]) ? s[best - 1] : s[best];
    double b = stable[best + 1] ? s[best + 1] : s[best];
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

}  // namespace grasp::stability
