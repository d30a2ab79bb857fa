#include "planner/grasp_robustness.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>

#include "geometry/surface_point_geometry.h"
#include "stability/grasp_quality.h"

namespace grasp::planner::internal {
namespace {

using Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;

/// The ⌈q n⌉-th smallest of `values` (nearest rank), q in (0, 1]; `values` is sorted.
double Quantile(std::vector<double>* values, double q) {
  std::sort(values->begin(), values->end());
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(values->size())));
  return (*values)[std::max<std::size_t>(rank, 1) - 1];
}

double Mean(const std::vector<double>& values) {
  double sum = 0;
  for (double v : values) sum += v;
  return sum / static_cast<double>(values.size());
}

bool IsFingerFit(CandidateRejection r) {
  return r == CandidateRejection::kSpan || r == CandidateRejection::kSpacing ||
         r == CandidateRejection::kFingersCollide;
}

/// Where one sample's contacts are (step 1).
struct SamplePatchesResult {
  bool fitted{true};  ///< every contact has a surface fit (ε can be computed)
  bool fits{true};    ///< ... and none is near a crease or in a concavity tighter than the fingertip
};

/// One sample's contact patches (step 1).
SamplePatchesResult SamplePatches(const PlannedGrasp& grasp, const PlacementContext& ctx, const ObjectModel& object,
                                  const RobustnessSettings& s, std::mt19937_64& rng,
                                  std::vector<SurfacePatch>* patches) {
  std::normal_distribution<double> normal;
  const double kappa_f = ctx.hand.fingertip_curvature();
  const double normal_sigma = s.normal_sigma_deg * kPi / 180.0;
  SamplePatchesResult out;
  patches->clear();
  for (std::size_t i = 0; i < grasp.contacts.size(); ++i) {
    // Every draw is made whether or not an earlier contact failed: the stream of a sample
    // does not depend on the outcome.
    const stability::Contact& c = grasp.contacts[i];
    const Vector3d d2 = c.nhat_C.cross(c.d1_C);
    const double g1 = normal(rng), g2 = normal(rng), a1 = normal(rng), a2 = normal(rng);
    const double k1 = normal(rng), k2 = normal(rng);
    const Vector3d moved = c.p_OC + s.position_sigma * (g1 * c.d1_C + g2 * d2);
    const geometry::SurfacePointGeometry g =
        geometry::DescribeSurfaceAt(object.query(), object.curvature(), moved, ctx.hand.crease_reach());
    SurfacePatch& patch = patches->emplace_back(
        SurfacePatch{g.projection.p_OS, g.curvature.nhat, g.curvature.d1, g.curvature.kappa1, g.curvature.kappa2});
    if (normal_sigma > 0) {
      const Vector3d axis = normal_sigma * (a1 * patch.d1_C + a2 * patch.d2());
      if (axis.norm() > 0) {
        const Eigen::AngleAxisd turn(axis.norm(), axis.normalized());
        patch.nhat_C = (turn * patch.nhat_C).normalized();
        patch.d1_C = (turn * patch.d1_C - (turn * patch.d1_C).dot(patch.nhat_C) * patch.nhat_C).normalized();
      }
    }
    patch.kappa1 *= 1.0 + s.curvature_sigma * k1;
    patch.kappa2 *= 1.0 + s.curvature_sigma * k2;
    if (!g.curvature.valid) out.fitted = false;
    if (!g.curvature.valid || g.near_crease || patch.kappa1 + kappa_f <= 0 || patch.kappa2 + kappa_f <= 0)
      out.fits = false;
  }
  return out;
}

/// The contacts ε reads: the sample's points, fitted normals and directions (forces unused).
std::vector<stability::Contact> PatchContacts(const std::vector<SurfacePatch>& patches, const PlannedGrasp& grasp) {
  std::vector<stability::Contact> out = grasp.contacts;
  for (std::size_t i = 0; i < patches.size(); ++i) {
    out[i].p_OC = patches[i].p_OC;
    out[i].nhat_C = patches[i].nhat_C;
    out[i].d1_C = patches[i].d1_C;
  }
  return out;
}

}  // namespace

void ValidateRobustness(const RobustnessSettings& s) {
  auto fail = [](const std::string& field, double value, const std::string& rule) {
    std::ostringstream out;
    out << "request.robustness." << field << " = " << value << ": " << rule;
    throw std::invalid_argument(out.str());
  };
  if (s.samples < 0 || s.samples > 100000) fail("samples", s.samples, "must be 0 to 100000 (0: none)");
  if (!(s.position_sigma >= 0 && std::isfinite(s.position_sigma)))
    fail("position_sigma", s.position_sigma, "must be >= 0 m and finite");
  if (!(s.normal_sigma_deg >= 0 && s.normal_sigma_deg <= 45))
    fail("normal_sigma_deg", s.normal_sigma_deg, "must be in [0, 45] deg");
  if (!(s.curvature_sigma >= 0 && std::isfinite(s.curvature_sigma)))
    fail("curvature_sigma", s.curvature_sigma, "must be >= 0 and finite");
  if (!(s.friction_sigma >= 0 && std::isfinite(s.friction_sigma)))
    fail("friction_sigma", s.friction_sigma, "must be >= 0 and finite");
}

GraspRobustness EvaluateRobustness(const PlannedGrasp& grasp, const PlacementContext& ctx, StiffnessModel model,
                                   const ObjectModel& object, const RobustnessSettings& s, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  std::vector<double> values, epsilons;
  GraspRobustness out;
  out.samples = s.samples;
  std::vector<SurfacePatch> patches;
  Placement placed;
  for (int k = 0; k < s.samples; ++k) {
    const SamplePatchesResult where = SamplePatches(grasp, ctx, object, s, rng, &patches);
    const double g_mu = normal(rng);
    PlacementContext sample = ctx;
    if (ctx.mu) sample.mu = std::max(0.0, *ctx.mu + s.friction_sigma * g_mu);
    if (ctx.mu) {  // no fit: ε is 0 for this sample
      const std::vector<stability::Contact> at = PatchContacts(patches, grasp);
      epsilons.push_back(where.fitted ? stability::CalcFerrariCanny(at, ctx.p_ref, *sample.mu, ctx.L).epsilon : 0.0);
    }
    if (!where.fits) continue;
    const std::optional<CandidateRejection> rejection =
        model == StiffnessModel::kFrictional ? PlaceInCones(patches, sample, &placed)
                                             : Place(patches, sample, sample.max_offset, &placed, &object.query());
    if (rejection && !IsFingerFit(*rejection)) continue;
    const RankValue r = Rank(placed.contacts, sample, model);
    if (!std::isfinite(r.value)) continue;  // Eq. 21 fails: a fingertip slides away
    ++out.in_equilibrium;
    if (r.stable) ++out.stable;
    values.push_back(r.value);
  }
  out.stable_fraction = static_cast<double>(out.stable) / static_cast<double>(out.samples);
  if (!values.empty()) {
    out.ranking_value_mean = Mean(values);
    out.ranking_value_q10 = Quantile(&values, 0.1);
  }
  if (!epsilons.empty()) {
    out.ferrari_canny_mean = Mean(epsilons);
    out.ferrari_canny_q10 = Quantile(&epsilons, 0.1);
  }
  return out;
}

}  // namespace grasp::planner::internal
