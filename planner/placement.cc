#include "planner/placement.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "geometry/surface_point_geometry.h"
#include "planner/force_balance.h"

namespace grasp::planner::internal {

void PatchesOf(const ContactSet& set, const std::vector<ContactSite>& sites, std::vector<SurfacePatch>* patches) {
  patches->resize(set.size);
  for (int i = 0; i < set.size; ++i) {
    const ContactSite& site = sites[set.site[i]];
    (*patches)[i] = SurfacePatch{site.p_OC, site.nhat_C, site.d1_C, site.kappa1, site.kappa2};
  }
}

std::optional<CandidateRejection> FitFingers(const Placement& placement, const HandModel& hand) {
  switch (CheckFingers(placement.centres, placement.link_axes, hand)) {
    case FingerConflict::kFits: return std::nullopt;
    case FingerConflict::kSpanExceeded: return CandidateRejection::kSpan;
    case FingerConflict::kTooClose: return CandidateRejection::kSpacing;
    case FingerConflict::kFingersCollide: return CandidateRejection::kFingersCollide;
  }
  return std::nullopt;
}

std::optional<stability::Vector6d> PlacementContext::LoadWrench() const {
  if (!load) return std::nullopt;
  return stability::LoadWrench(*load, p_ref);
}

namespace {

/// The rejection for forces that cannot carry the load (with a load only; without one every
/// failure to balance is kNoEquilibrium, as before loads existed).
CandidateRejection LoadRejection(BalanceFailure why) {
  switch (why) {
    case BalanceFailure::kPulls: return CandidateRejection::kLoadNeedsPull;
    case BalanceFailure::kBelowShare: return CandidateRejection::kLoadBelowMinShare;
    default: return CandidateRejection::kNoEquilibrium;
  }
}

/// The link axis of contact i: along its normal, or, where its site's link is tilted from
/// the site's normal, that link turned as the normal turned from the site to the contact
/// (the least rotation), so it keeps its tilt within the cone.
Eigen::Vector3d LinkAxis(const PlacementContext& ctx, const ContactSet* set, int i, const Eigen::Vector3d& nhat) {
  if (set == nullptr) return nhat;
  const ContactSite& site = ctx.sites[set->site[i]];
  if (site.link_along_normal()) return nhat;
  return (Eigen::Quaterniond::FromTwoVectors(site.nhat_C, nhat) * site.link_axis).normalized();
}

/// Sizes a placement for n contacts.
void Resize(int n, Placement* out) {
  out->contacts.resize(n);
  out->centres.resize(n);
  out->link_axes.resize(n);
}

}  // namespace

std::optional<CandidateRejection> Place(const std::vector<SurfacePatch>& patches, const PlacementContext& ctx,
                                        double max_offset, Placement* out, const geometry::SurfaceQuery* query,
                                        const ContactSet* set) {
  const int n_contacts = static_cast<int>(patches.size());
  std::vector<Eigen::Vector3d> p(n_contacts), n(n_contacts);
  const std::optional<RefinedContacts> refined = RefineOnSurface(patches, ctx.p_ref, ctx.L, max_offset, ctx.max_tilt);
  for (int i = 0; i < n_contacts; ++i) {
    p[i] = refined ? refined->p_OC[i] : patches[i].p_OC;
    n[i] = refined ? refined->nhat_C[i] : patches[i].nhat_C;
    if (query) p[i] = query->Project(p[i]).p_OS;
  }
  BalanceFailure why = BalanceFailure::kNone;
  const std::optional<BalancedForces> balanced =
      BalanceForces(p, n, ctx.p_ref, ctx.L, ctx.hand.grip_force, ctx.min_force_share, ctx.LoadWrench(), &why);
  if (!balanced) return ctx.load ? LoadRejection(why) : CandidateRejection::kNoEquilibrium;
  if (balanced->max_tilt > ctx.max_tilt)
    return ctx.load ? CandidateRejection::kLoadNeedsFriction : CandidateRejection::kNoEquilibrium;
  Resize(n_contacts, out);
  out->tilt = balanced->tilt;
  const double kappa_f = ctx.hand.fingertip_curvature();
  // The normals turn onto the forces, so each normal force is the force's size: rescale
  // to make their mean the grip force.
  double mean_size = 0;
  double peak_size = 0;
  for (const Eigen::Vector3d& f : balanced->f_C) {
    mean_size += f.norm() / n_contacts;
    peak_size = std::max(peak_size, f.norm());
  }
  const double scale = ctx.load ? 1.0 : ctx.hand.grip_force / mean_size;  // a load fixes the forces' size
  out->peak_normal_force = scale * peak_size;
  if (out->peak_normal_force > ctx.hand.finger_force_limit()) return CandidateRejection::kOverMaxGripForce;
  for (int i = 0; i < n_contacts; ++i) {
    const SurfacePatch& patch = patches[i];
    stability::Contact& c = out->contacts[i];
    c.p_OC = p[i];
    c.f_C = scale * balanced->f_C[i];
    c.nhat_C = -c.f_C.normalized();  // the normal the balanced force presses along
    c.d1_C = (patch.d1_C - patch.d1_C.dot(c.nhat_C) * c.nhat_C).normalized();
    c.kappa1 = patch.kappa1;
    c.kappa2 = patch.kappa2;
    c.kappa_f = kappa_f;
    c.k_C = ctx.hand.stiffness;
    out->centres[i] = ctx.hand.FingertipCentre(c.p_OC, c.nhat_C);
    out->link_axes[i] = LinkAxis(ctx, set, i, c.nhat_C);
  }
  return FitFingers(*out, ctx.hand);
}

std::optional<CandidateRejection> PlaceInCones(const std::vector<SurfacePatch>& patches, const PlacementContext& ctx,
                                               Placement* out, const ContactSet* set) {
  const int n_contacts = static_cast<int>(patches.size());
  std::vector<Eigen::Vector3d> p(n_contacts), n(n_contacts);
  for (int i = 0; i < n_contacts; ++i) {
    p[i] = patches[i].p_OC;
    n[i] = patches[i].nhat_C;
  }
  BalanceFailure why = BalanceFailure::kNone;
  const std::optional<BalancedForces> balanced =
      BalanceForces(p, n, ctx.p_ref, ctx.L, ctx.hand.grip_force, ctx.min_force_share, ctx.LoadWrench(), &why);
  if (!balanced) return ctx.load ? LoadRejection(why) : CandidateRejection::kNoEquilibrium;
  if (std::tan(balanced->max_tilt) > *ctx.mu)
    return ctx.load ? CandidateRejection::kLoadOutsideCones : CandidateRejection::kOutsideFrictionCones;
  Resize(n_contacts, out);
  out->tilt = balanced->tilt;
  out->peak_normal_force = 0;
  for (int i = 0; i < n_contacts; ++i)
    out->peak_normal_force = std::max(out->peak_normal_force, -balanced->f_C[i].dot(n[i]));
  if (out->peak_normal_force > ctx.hand.finger_force_limit()) return CandidateRejection::kOverMaxGripForce;
  for (int i = 0; i < n_contacts; ++i) {
    stability::Contact& c = out->contacts[i];
    c.p_OC = p[i];
    c.nhat_C = n[i];
    c.d1_C = patches[i].d1_C;
    c.kappa1 = patches[i].kappa1;
    c.kappa2 = patches[i].kappa2;
    c.kappa_f = ctx.hand.fingertip_curvature();
    c.k_C = ctx.hand.stiffness;
    c.f_C = balanced->f_C[i];
    out->centres[i] = ctx.hand.FingertipCentre(c.p_OC, c.nhat_C);
    out->link_axes[i] = LinkAxis(ctx, set, i, c.nhat_C);
  }
  return FitFingers(*out, ctx.hand);
}

std::optional<CandidateRejection> Polish(const ContactSet& set, const PlacementContext& ctx,
                                         const geometry::SurfaceQuery& query,
                                         const geometry::CurvatureEstimator& curvature, Placement* out) {
  Placement ranked;
  std::vector<SurfacePatch> patches;
  PatchesOf(set, ctx.sites, &patches);
  if (Place(patches, ctx, ctx.max_offset, &ranked, nullptr, &set)) return CandidateRejection::kFinalNoEquilibriumOnMesh;
  const double kappa_f = ctx.hand.fingertip_curvature();
  for (int i = 0; i < set.size; ++i) {
    const geometry::SurfacePointGeometry g =
        geometry::DescribeSurfaceAt(query, curvature, ranked.contacts[i].p_OC, ctx.hand.crease_reach());
    if (!g.curvature.valid || g.near_crease) return CandidateRejection::kFinalNearCrease;
    if (g.curvature.kappa1 + kappa_f <= 0 || g.curvature.kappa2 + kappa_f <= 0)
      return CandidateRejection::kFinalTighterConcavity;
    patches[i] = SurfacePatch{g.projection.p_OS, g.curvature.nhat, g.curvature.d1, g.curvature.kappa1,
                              g.curvature.kappa2};
  }
  if (Place(patches, ctx, 0.25 * ctx.max_offset, out, &query, &set)) return CandidateRejection::kFinalNoEquilibriumOnMesh;
  return std::nullopt;
}

std::optional<CandidateRejection> FinalClearance(const Placement& placement,
                                                 const geometry::ClearanceChecker& clearance, const HandModel& hand,
                                                 double delta) {
  std::optional<geometry::SupportPlane> table;
  if (hand.table) table.emplace(hand.table->nhat, hand.table->offset);
  const double link_radius = hand.finger_link_radius();
  for (std::size_t i = 0; i < placement.contacts.size(); ++i) {
    const stability::Contact& c = placement.contacts[i];
    if (clearance.FingertipPenetrates(c.p_OC, c.nhat_C, hand.tip_radius, delta))
      return CandidateRejection::kFinalTipPenetrates;
    if (hand.link_length > 0 &&
        clearance.LinkHits(placement.centres[i], placement.link_axes[i], link_radius, hand.link_length))
      return CandidateRejection::kFinalLinkHits;
    const Eigen::Vector3d end = placement.centres[i] + hand.link_length * placement.link_axes[i];
    if (table && (table->SphereHits(placement.centres[i], hand.tip_radius) ||
                  table->CapsuleHits(placement.centres[i], end, link_radius)))
      return CandidateRejection::kFinalBelowTable;
  }
  return std::nullopt;
}

}  // namespace grasp::planner::internal
