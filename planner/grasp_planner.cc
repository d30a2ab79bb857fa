#include "planner/grasp_planner.h"

#include <Eigen/Eigenvalues>

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <exception>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <unordered_set>
#include <sstream>
#include <stdexcept>

#include "geometry/clearance.h"
#include "geometry/curvature.h"
#include "geometry/mesh_loader.h"
#include "geometry/mesh_subdivision.h"
#include "geometry/surface_point_geometry.h"
#include "geometry/surface_query.h"
#include "geometry/surface_sampling.h"
#include "planner/contact_sets.h"
#include "planner/contact_sites.h"
#include "planner/force_balance.h"
#include "planner/surface_refinement.h"
#include "stability/grasp_quality.h"
#include "stability/grasp_stiffness.h"
#include "stability/modal_analysis.h"

namespace grasp::planner {

const char* ToString(GraspPlanStatus status) {
  switch (status) {
    case GraspPlanStatus::kSuccess: return "success";
    case GraspPlanStatus::kNoGrasp: return "no_grasp";
    case GraspPlanStatus::kInvalidMesh: return "invalid_mesh";
  }
  return "unknown";
}

const char* ToString(CandidateFamily family) {
  switch (family) {
    case CandidateFamily::kAntipodal: return "antipodal";
    case CandidateFamily::kConcurrent: return "concurrent";
    case CandidateFamily::kPairOfPairs: return "pair_of_pairs";
    case CandidateFamily::kPairAndTriple: return "pair_and_triple";
    case CandidateFamily::kTwoAgainstOne: return "two_against_one";
  }
  return "unknown";
}

void ValidateRequest(const GraspPlanRequest& r) {
  auto fail = [](const std::string& field, double value, const std::string& rule) {
    std::ostringstream out;
    out << "request." << field << " = " << value << ": " << rule;
    throw std::invalid_argument(out.str());
  };
  if (r.max_candidates <= 0) fail("max_candidates", r.max_candidates, "must be > 0");
  if (r.top_k <= 0) fail("top_k", r.top_k, "must be > 0");
  if (r.threads < 0) fail("threads", r.threads, "must be ≥ 0 (0: OpenMP's default)");
  if (!std::isfinite(r.time_limit) || r.time_limit < 0) fail("time_limit", r.time_limit, "must be ≥ 0 s (0: none)");
  if (!std::isfinite(r.site_spacing) || r.site_spacing < 0) fail("site_spacing", r.site_spacing, "must be ≥ 0 m");
  if (r.target_sites < 4 || r.target_sites > 1000000) fail("target_sites", r.target_sites, "must be 4 to 10^6");
  if (!(r.max_normal_tilt_deg > 0 && r.max_normal_tilt_deg < 45))
    fail("max_normal_tilt_deg", r.max_normal_tilt_deg, "must be in (0, 45)");
  if (!std::isfinite(r.penetration_tolerance) || r.penetration_tolerance < 0)
    fail("penetration_tolerance", r.penetration_tolerance, "must be ≥ 0 m");
  if (!(r.min_force_share > 0 && r.min_force_share <= 1))
    fail("min_force_share", r.min_force_share, "must be in (0, 1]");
}

namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/// Sets OpenMP's thread count for the scope of one plan and restores it afterwards.
class ThreadScope {
 public:
  explicit ThreadScope(int threads) : saved_(omp_get_max_threads()) {
    if (threads > 0) omp_set_num_threads(threads);
  }
  ~ThreadScope() { omp_set_num_threads(saved_); }
  ThreadScope(const ThreadScope&) = delete;
  ThreadScope& operator=(const ThreadScope&) = delete;

 private:
  int saved_;
};

/// Why a proposed set is not a candidate; kNone when it is.
enum class CandidateRejection { kNone, kNoEquilibrium, kOutsideFrictionCones, kSpan, kSpacing, kFingersCollide };
const char* ToString(CandidateRejection r) {
  switch (r) {
    case CandidateRejection::kNone: return "none";
    case CandidateRejection::kNoEquilibrium: return "no_equilibrium_within_tilt";
    case CandidateRejection::kOutsideFrictionCones: return "outside_friction_cones";
    case CandidateRejection::kSpan: return "hand_span_exceeded";
    case CandidateRejection::kSpacing: return "fingertips_too_close";
    case CandidateRejection::kFingersCollide: return "fingers_collide";
  }
  return "unknown";
}

/// A balanced, collision-free contact set turned into the stability module's contacts.
struct Placement {
  std::vector<stability::Contact> contacts;
  std::vector<Eigen::Vector3d> centres, approach;
  std::vector<double> tilt;
};

struct Context {
  const std::vector<ContactSite>& sites;
  const HandModel& hand;
  Eigen::Vector3d p_ref;
  double L;
  double max_tilt;  // rad
  double max_offset;  // m: how far refinement may slide a contact from its site
  std::optional<double> mu;  // friction coefficient, for frictional candidates
  double min_force_share;
};

/// The hand's span, spacing and finger-finger clearance for a placement.
CandidateRejection FitFingers(const Context& ctx, const Placement* placement) {
  switch (CheckFingers(placement->centres, placement->approach, ctx.hand)) {
    case FingerConflict::kFits: return CandidateRejection::kNone;
    case FingerConflict::kSpanExceeded: return CandidateRejection::kSpan;
    case FingerConflict::kTooClose: return CandidateRejection::kSpacing;
    case FingerConflict::kFingersCollide: return CandidateRejection::kFingersCollide;
  }
  return CandidateRejection::kNone;
}

/// The surface patches of a set's sites, into `patches` (reused, so the hot loop does
/// not allocate).
void PatchesOf(const ContactSet& set, const std::vector<ContactSite>& sites, std::vector<SurfacePatch>* patches) {
  patches->resize(set.size);
  for (int i = 0; i < set.size; ++i) {
    const ContactSite& site = sites[set.site[i]];
    (*patches)[i] = SurfacePatch{site.p_OC, site.nhat_C, site.d1_C, site.kappa1, site.kappa2};
  }
}
std::vector<SurfacePatch> PatchesOf(const ContactSet& set, const std::vector<ContactSite>& sites) {
  std::vector<SurfacePatch> patches;
  PatchesOf(set, sites, &patches);
  return patches;
}

/// Slides contacts on their patches until the normals nearly balance (RefineOnSurface(),
/// up to max_offset), balances the forces exactly (BalanceForces()), turns the normals
/// onto the forces, and fits the fingers. With `query`, the contacts are first projected
/// onto the mesh (a patch is the fitted surface, within the mesh's noise of it).
CandidateRejection Place(const std::vector<SurfacePatch>& patches, const Context& ctx, double max_offset,
                         Placement* out, const geometry::SurfaceQuery* query = nullptr) {
  const int n_contacts = static_cast<int>(patches.size());
  std::vector<Eigen::Vector3d> p(n_contacts), n(n_contacts);
  const std::optional<RefinedContacts> refined = RefineOnSurface(patches, ctx.p_ref, ctx.L, max_offset, ctx.max_tilt);
  for (int i = 0; i < n_contacts; ++i) {
    p[i] = refined ? refined->p_OC[i] : patches[i].p_OC;
    n[i] = refined ? refined->nhat_C[i] : patches[i].nhat_C;
    if (query) p[i] = query->Project(p[i]).p_OS;
  }
  const std::optional<BalancedForces> balanced =
      BalanceForces(p, n, ctx.p_ref, ctx.L, ctx.hand.grip_force, ctx.min_force_share);
  if (!balanced || balanced->max_tilt > ctx.max_tilt) return CandidateRejection::kNoEquilibrium;
  out->contacts.resize(n_contacts);
  out->centres.resize(n_contacts);
  out->approach.resize(n_contacts);
  out->tilt = balanced->tilt;
  const double kappa_f = ctx.hand.fingertip_curvature();
  // The normals turn onto the forces, so each normal force is the force's size: rescale
  // to make their mean the grip force.
  double mean_size = 0;
  for (const Eigen::Vector3d& f : balanced->f_C) mean_size += f.norm() / n_contacts;
  for (int i = 0; i < n_contacts; ++i) {
    const SurfacePatch& patch = patches[i];
    stability::Contact& c = out->contacts[i];
    c.p_OC = p[i];
    c.f_C = (ctx.hand.grip_force / mean_size) * balanced->f_C[i];
    c.nhat_C = -c.f_C.normalized();  // the normal the balanced force presses along
    c.d1_C = (patch.d1_C - patch.d1_C.dot(c.nhat_C) * c.nhat_C).normalized();
    c.kappa1 = patch.kappa1;
    c.kappa2 = patch.kappa2;
    c.kappa_f = kappa_f;
    c.k_C = ctx.hand.stiffness;
    out->centres[i] = c.p_OC + ctx.hand.tip_radius * c.nhat_C;
    out->approach[i] = c.nhat_C;
  }
  return FitFingers(ctx, out);
}

/// Frictional candidates: the contacts stay on their sites with the surface's own normals,
/// and the balanced forces must lie inside the friction cones (|f_t| ≤ μ f_n).
CandidateRejection PlaceInCones(const std::vector<SurfacePatch>& patches, const Context& ctx, Placement* out) {
  const int n_contacts = static_cast<int>(patches.size());
  std::vector<Eigen::Vector3d> p(n_contacts), n(n_contacts);
  for (int i = 0; i < n_contacts; ++i) {
    p[i] = patches[i].p_OC;
    n[i] = patches[i].nhat_C;
  }
  const std::optional<BalancedForces> balanced =
      BalanceForces(p, n, ctx.p_ref, ctx.L, ctx.hand.grip_force, ctx.min_force_share);
  if (!balanced) return CandidateRejection::kNoEquilibrium;
  if (std::tan(balanced->max_tilt) > *ctx.mu) return CandidateRejection::kOutsideFrictionCones;
  out->contacts.resize(n_contacts);
  out->centres.resize(n_contacts);
  out->approach.resize(n_contacts);
  out->tilt = balanced->tilt;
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
    out->centres[i] = c.p_OC + ctx.hand.tip_radius * c.nhat_C;
    out->approach[i] = c.nhat_C;
  }
  return FitFingers(ctx, out);
}

/// A ranked candidate made exact for reporting: its contacts slid up to ctx.max_offset on
/// extrapolated site quadrics, so the surface is described afresh where they ended up
/// (new points: curvature and crease once each), refined again on those patches within
/// a quarter of the offset, projected onto the mesh and balanced.
std::optional<std::string> Polish(const ContactSet& set, const Context& ctx, const geometry::SurfaceQuery& query,
                                  const geometry::CurvatureEstimator& curvature, Placement* out) {
  Placement ranked;
  if (Place(PatchesOf(set, ctx.sites), ctx, ctx.max_offset, &ranked) != CandidateRejection::kNone)
    return std::string("final_no_equilibrium_on_mesh");
  std::vector<SurfacePatch> patches(set.size);
  for (int i = 0; i < set.size; ++i) {
    const geometry::SurfacePointGeometry g =
        geometry::DescribeSurfaceAt(query, curvature, ranked.contacts[i].p_OC,
                                    kCreaseReachInTipRadii * ctx.hand.tip_radius);
    if (!g.curvature.valid || g.near_crease) return std::string("final_contact_near_crease");
    const double kappa_f = ctx.hand.fingertip_curvature();
    if (g.curvature.kappa1 + kappa_f <= 0 || g.curvature.kappa2 + kappa_f <= 0)
      return std::string("final_concavity_tighter_than_fingertip");
    patches[i] = SurfacePatch{g.projection.p_OS, g.curvature.nhat, g.curvature.d1, g.curvature.kappa1,
                              g.curvature.kappa2};
  }
  if (Place(patches, ctx, 0.25 * ctx.max_offset, out, &query) != CandidateRejection::kNone)
    return std::string("final_no_equilibrium_on_mesh");
  return std::nullopt;
}

struct Ranked {
  double value{-std::numeric_limits<double>::infinity()};
  bool stable{false};
};

/// Which stiffness model a list of candidates is in equilibrium for and ranked by.
enum class Model {
  kFrictionless,  ///< normal forces; ranked by λ_min(H^s_L) (Eqs. 16–20)
  kFrictional,    ///< forces inside the friction cones; ranked by λ_min(H^r_L) (Eq. 23)
};

/// The ranking key: λ_min(H_L) on the ranked modes; for H^s, -∞ when Eq. 21 fails
/// somewhere (the fingertip slides away).
Ranked Rank(const std::vector<stability::Contact>& contacts, const Context& ctx, Model model) {
  Ranked r;
  if (model == Model::kFrictional) {
    const std::optional<stability::Vector6d> spin = stability::FindSpinMode(contacts, ctx.p_ref, ctx.L);
    const stability::RankingValue v =
        stability::CalcRankingValue(stability::CalcRollingStiffness(contacts, ctx.p_ref), ctx.L, spin);
    r.value = v.value;
    r.stable = v.positive_definite;
    return r;
  }
  const stability::ForceScaledStiffness Hs = stability::MakeFrictionlessStiffness(contacts, ctx.p_ref);
  if (!Hs.SlipConditionHolds(1.0)) return r;
  const std::optional<stability::Vector6d> spin = stability::FindSpinMode(contacts, ctx.p_ref, ctx.L);
  const stability::RankingValue v = stability::CalcRankingValue(Hs.At(1.0), ctx.L, spin);
  r.value = v.value;
  r.stable = v.positive_definite;
  return r;
}

/// Outcome of one proposed set.
struct Evaluated {
  CandidateRejection rejection{CandidateRejection::kNone};
  Ranked rank;
};

/// Evaluates proposals in fixed-size blocks, in parallel, until `budget` candidates are
/// accepted (taken in proposal order, so the result is independent of the thread count)
/// or the deadline passes. Appends the accepted sets and their ranks.
void EvaluateProposals(const std::vector<ContactSet>& proposals, const Context& ctx, long budget,
                       const std::optional<Clock::time_point>& deadline, bool rank, Model model,
                       std::vector<ContactSet>* accepted, std::vector<Ranked>* ranks,
                       std::map<std::string, long>* rejected, GraspPlanStats* stats) {
  constexpr long kBlock = 4096;  // large enough that the barrier per block costs little
  const long total = static_cast<long>(proposals.size());
  std::vector<Evaluated> block;
  long evaluated = 0, taken = 0;
  for (long begin = 0, end = 0; begin < total; begin = end) {
    if (static_cast<long>(accepted->size()) >= budget) {
      stats->budget_reached = true;
      return;
    }
    if (deadline && Clock::now() > *deadline) {
      stats->time_limit_reached = true;
      return;
    }
    // Once the acceptance rate is known, a block only as large as the rest of the budget
    // needs (with a margin), so little is evaluated past it. Depends on counts only.
    long size = kBlock;
    if (evaluated > 0) {
      const double rate = std::max(0.05, static_cast<double>(taken) / static_cast<double>(evaluated));
      const double need = static_cast<double>(budget - static_cast<long>(accepted->size()));
      size = std::clamp(static_cast<long>(1.2 * need / rate) + 64, 256L, kBlock);
    }
    end = std::min(total, begin + size);
    block.assign(end - begin, Evaluated{});
#pragma omp parallel
    {
      Placement placement;  // per thread, reused
      std::vector<SurfacePatch> patches;
#pragma omp for schedule(dynamic, 32)
      for (long i = begin; i < end; ++i) {
        Evaluated& e = block[i - begin];
        PatchesOf(proposals[i], ctx.sites, &patches);
        e.rejection = model == Model::kFrictional ? PlaceInCones(patches, ctx, &placement)
                                                  : Place(patches, ctx, ctx.max_offset, &placement);
        if (e.rejection == CandidateRejection::kNone && rank) e.rank = Rank(placement.contacts, ctx, model);
      }
    }
    stats->proposals += end - begin;
    evaluated += end - begin;
    for (long i = begin; i < end; ++i) {
      const Evaluated& e = block[i - begin];
      if (e.rejection == CandidateRejection::kNone) ++taken;
      if (e.rejection != CandidateRejection::kNone) {
        ++(*rejected)[ToString(e.rejection)];
        continue;
      }
      if (static_cast<long>(accepted->size()) >= budget) {
        stats->budget_reached = true;
        break;
      }
      accepted->push_back(proposals[i]);
      ranks->push_back(e.rank);
    }
  }
}

/// Re-checks a final placement with its turned normals: the tips and links as placed.
std::optional<std::string> FinalClearance(const Placement& placement, const geometry::ClearanceChecker& clearance,
                                          const HandModel& hand, double delta) {
  std::optional<geometry::SupportPlane> table;
  if (hand.table) table.emplace(hand.table->nhat, hand.table->offset);
  for (std::size_t i = 0; i < placement.contacts.size(); ++i) {
    const stability::Contact& c = placement.contacts[i];
    if (clearance.FingertipPenetrates(c.p_OC, c.nhat_C, hand.tip_radius, delta))
      return std::string("final_fingertip_penetrates");
    if (hand.link_length > 0 &&
        clearance.LinkHits(placement.centres[i], placement.approach[i], hand.link_radius, hand.link_length))
      return std::string("final_link_hits_object");
    const Eigen::Vector3d end = placement.centres[i] + hand.link_length * placement.approach[i];
    if (table && (table->SphereHits(placement.centres[i], hand.tip_radius) ||
                  table->CapsuleHits(placement.centres[i], end, hand.link_radius)))
      return std::string("final_below_table");
  }
  return std::nullopt;
}

/// The smallest extent of the vertices along the principal axes of their scatter (m): an
/// object this wide along each axis is too wide for a hand whose span is smaller.
double SmallestPrincipalExtent(const geometry::TriangleMesh& mesh) {
  if (mesh.num_vertices() == 0) return 0;
  const Eigen::Vector3d mean = mesh.V.colwise().mean().transpose();
  const Eigen::MatrixX3d centred = mesh.V.rowwise() - mean.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> axes(centred.transpose() * centred);
  if (axes.info() != Eigen::Success) return 0;
  const Eigen::MatrixX3d along = centred * axes.eigenvectors();
  return (along.colwise().maxCoeff() - along.colwise().minCoeff()).minCoeff();
}

/// How far from balancing a set's normals may be to be proposed: three times the tilt the
/// force balance allows, since refinement on the surface closes most of the gap (measured
/// on YCB meshes: looser adds proposals that refinement rejects, not grasps).
double ProposalTilt(double max_tilt) { return 3 * max_tilt; }

/// The voxel edge of the normal-line grid (m): lines sharing a voxel meet within about
/// it, which tilts their balance by about voxel / L; 8 max_tilt L leaves that to
/// refinement (measured on YCB meshes: 4 finds 40% of the grasps, 12 no more than 8),
/// and half a site spacing keeps neighbouring sites' lines apart.
double VoxelSize(double spacing, double max_tilt, double L) { return std::max(0.5 * spacing, 8 * max_tilt * L); }

/// How far refinement may slide a contact from its site (m): two site spacings, so that
/// the sites' patches together cover the surface several times over (the patches are
/// extrapolated that far; Polish() then describes the surface afresh where they end).
double MaxOffset(double spacing) { return 2 * spacing; }

}  // namespace

const std::vector<std::string>& CandidateRejectionReasons() {
  static const std::vector<std::string> reasons{
      ToString(CandidateRejection::kNoEquilibrium),  ToString(CandidateRejection::kOutsideFrictionCones),
      ToString(CandidateRejection::kSpan),           ToString(CandidateRejection::kSpacing),
      ToString(CandidateRejection::kFingersCollide), "final_no_equilibrium_on_mesh",
      "final_contact_near_crease",                   "final_concavity_tighter_than_fingertip",
      "final_fingertip_penetrates",                  "final_link_hits_object",
      "final_below_table",                           "final_outside_friction_cones",
      "final_contacts_invalid_for_the_model"};
  return reasons;
}

GraspPlanResult PlanGrasps(const geometry::TriangleMesh& input, const HandModel& hand,
                           const GraspPlanRequest& request) {
  ValidateHand(hand);
  ValidateRequest(request);
  const ThreadScope threads(request.threads);
  const Clock::time_point t_start = Clock::now();
  std::optional<Clock::time_point> deadline;
  if (request.deadline)
    deadline = *request.deadline;
  else if (request.time_limit > 0)
    deadline = t_start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(request.time_limit));
  GraspPlanResult result;
  GraspPlanStats& stats = result.stats;

  auto stage = [&](const char* name) {
    if (request.on_stage) request.on_stage(name);
  };
  // Stage 1: the object's tools, built once, and the sample points of the contact sites.
  stage("prepare");
  Clock::time_point t0 = Clock::now();
  // A coarse mesh (mean edge above the fingertip radius: a CAD box of 12 triangles) is
  // split flat until its edges are a quarter of that radius, so that the curvature fits
  // and the sites have vertices near them, and the fits stay within one face.
  geometry::TriangleMesh mesh = geometry::MeanEdgeLength(input) > hand.tip_radius
                                    ? geometry::RefineCoarseMesh(input, 0.25 * hand.tip_radius)
                                    : input;
  result.mesh_report = geometry::OrientAndValidate(&mesh);
  if (mesh.num_faces() == 0 || !(result.mesh_report.surface_area > 0)) {
    result.status = GraspPlanStatus::kInvalidMesh;
    result.message = "the mesh has no faces with area";
    return result;
  }
  result.reference_point = result.mesh_report.centroid;
  const double max_tilt = request.max_normal_tilt_deg * M_PI / 180.0;
  const double spacing = request.site_spacing > 0
                             ? request.site_spacing
                             : std::max(0.25 * hand.tip_radius,
                                        std::sqrt(result.mesh_report.surface_area / request.target_sites));
  // The FCL BVH is built on one thread while the surface tools are built and the sites
  // sampled on another: the two are independent and of similar cost.
  std::optional<geometry::SurfaceQuery> query_storage;
  std::optional<geometry::CurvatureEstimator> curvature_storage;
  std::optional<geometry::ClearanceChecker> clearance_storage;
  std::vector<geometry::SurfaceSample> points;
  // An exception must not leave an OpenMP region: each section keeps its own and the
  // first is rethrown after the region.
  std::exception_ptr failure[2];
#pragma omp parallel sections
  {
#pragma omp section
    try {
      clearance_storage.emplace(mesh);
    } catch (...) {
      failure[0] = std::current_exception();
    }
#pragma omp section
    try {
      query_storage.emplace(mesh);
      curvature_storage.emplace(mesh);
      points = geometry::SampleSurfacePoissonDisk(mesh, spacing, request.seed);
    } catch (...) {
      failure[1] = std::current_exception();
    }
  }
  for (const std::exception_ptr& e : failure)
    if (e) std::rethrow_exception(e);
  const geometry::SurfaceQuery& query = *query_storage;
  const geometry::CurvatureEstimator& curvature = *curvature_storage;
  const geometry::ClearanceChecker& clearance = *clearance_storage;
  stats.seconds.emplace_back("prepare", SecondsSince(t0));
  // The time limit is checked between stages and inside the later ones; the FCL BVH build
  // of the prepare stage cannot be interrupted (about 5.6 µs per triangle, BENCHMARKS.md).
  auto out_of_time = [&](const char* during) {
    if (!deadline || Clock::now() <= *deadline) return false;
    stats.time_limit_reached = true;
    result.status = GraspPlanStatus::kNoGrasp;
    std::ostringstream msg;
    msg << "time limit (" << request.time_limit << " s) reached " << during << " (" << mesh.num_faces()
        << " triangles)";
    result.message = msg.str();
    stats.seconds.emplace_back("total", SecondsSince(t_start));
    return true;
  };
  if (out_of_time("while preparing the mesh")) return result;

  // Stage 2: contact sites; everything that depends on one point is decided here.
  stage("sites");
  t0 = Clock::now();
  // A tip turned by up to max_tilt about its contact sinks up to r (1 - cos max_tilt)
  // into a plane: the per-site test leaves room for that, the final test checks as placed.
  const double site_delta =
      std::max(0.0, request.penetration_tolerance - hand.tip_radius * (1 - std::cos(max_tilt)));
  // In blocks, so that the time limit is checked every few hundred sites.
  std::vector<ContactSite> sites;
  constexpr std::size_t kSiteBlock = 256;
  for (std::size_t begin = 0; begin < points.size(); begin += kSiteBlock) {
    const std::vector<geometry::SurfaceSample> block(points.begin() + static_cast<long>(begin),
                                                     points.begin() + static_cast<long>(std::min(points.size(), begin + kSiteBlock)));
    const std::vector<ContactSite> done =
        PrepareContactSites(block, SiteTools{mesh, query, curvature, clearance}, hand, site_delta);
    sites.insert(sites.end(), done.begin(), done.end());
    if (out_of_time("while preparing the contact sites")) return result;
  }
  stats.sites_sampled = static_cast<int>(sites.size());
  {
    std::array<int, kSiteRejectionCount> count{};
    for (const ContactSite& s : sites) ++count[static_cast<int>(s.rejection)];
    stats.sites_usable = count[0];
    for (int k = 1; k < kSiteRejectionCount; ++k)
      stats.sites_rejected.emplace_back(ToString(static_cast<SiteRejection>(k)), count[k]);
  }
  stats.seconds.emplace_back("sites", SecondsSince(t0));
  if (stats.sites_usable < hand.fingers) {
    result.status = GraspPlanStatus::kNoGrasp;
    std::ostringstream msg;
    msg << "only " << stats.sites_usable << " of " << stats.sites_sampled
        << " contact sites can hold a fingertip of radius " << hand.tip_radius << " m; " << hand.fingers
        << " are needed";
    result.message = msg.str();
    stats.seconds.emplace_back("total", SecondsSince(t_start));
    return result;
  }
  {
    std::vector<stability::Contact> usable;
    for (const ContactSite& s : sites)
      if (s.usable()) usable.emplace_back().p_OC = s.p_OC;
    result.characteristic_length = stability::CalcCharacteristicLength(usable, result.reference_point);
  }

  // Stage 3: propose and balance contact sets.
  stage("generate");
  t0 = Clock::now();
  const Context ctx{sites, hand, result.reference_point, result.characteristic_length, max_tilt,
                    MaxOffset(spacing), hand.friction, request.min_force_share};
  const NormalLineGrid lines(sites, VoxelSize(spacing, max_tilt, result.characteristic_length));
  ProposalOptions options;
  options.fingers = hand.fingers;
  options.proposal_tilt = ProposalTilt(max_tilt);
  options.seed = request.seed;
  options.max_proposals = std::max<long>(4L * request.max_candidates, 20000);
  const long budget = request.max_candidates;
  // Balanced sub-sets that sums are built from (not ranked themselves).
  auto balanced_subsets = [&](int size) {
    ProposalOptions sub = options;
    sub.fingers = size;
    sub.max_proposals = std::max<long>(request.max_candidates, 20000);
    std::vector<ContactSet> found;
    std::vector<Ranked> unused;
    std::map<std::string, long> sub_rejected;
    GraspPlanStats sub_stats;
    EvaluateProposals(ProposeConcurrentSets(sites, lines, hand, sub), ctx, sub.max_proposals, deadline, false, Model::kFrictionless,
                      &found, &unused, &sub_rejected, &sub_stats);
    return found;
  };
  // Interleaves proposal lists, so that a budget smaller than all takes from each, and
  // keeps the first of any contact set that two families propose.
  auto interleave = [](const std::vector<std::vector<ContactSet>>& lists) {
    std::vector<ContactSet> mixed;
    struct Hash {
      std::size_t operator()(const std::array<int, 5>& a) const {
        std::size_t h = 1469598103934665603ULL;
        for (int v : a) h = (h ^ static_cast<std::size_t>(v + 1)) * 1099511628211ULL;
        return h;
      }
    };
    std::unordered_set<std::array<int, 5>, Hash> seen;
    std::size_t longest = 0;
    for (const auto& l : lists) longest = std::max(longest, l.size());
    for (std::size_t i = 0; i < longest; ++i)
      for (const auto& l : lists)
        if (i < l.size() && seen.insert(l[i].site).second) mixed.push_back(l[i]);
    return mixed;
  };
  std::vector<std::vector<ContactSet>> families{ProposeConcurrentSets(sites, lines, hand, options)};
  if (hand.fingers >= 3) {
    const std::vector<ContactSet> pairs = balanced_subsets(2);
    if (hand.fingers == 3) families.push_back(MergeParallelPairs(sites, pairs, hand, spacing, options));
    if (hand.fingers == 4) families.push_back(CombineSets(sites, pairs, pairs, hand, options));
    if (hand.fingers == 5) families.push_back(CombineSets(sites, pairs, balanced_subsets(3), hand, options));
  }
  const std::vector<ContactSet> proposals = interleave(families);

  // Frictional candidates: with μ, sets whose forces balance inside the friction cones on
  // the sites as they are (no sliding, the surface's own normals), proposed more loosely.
  std::vector<ContactSet> frictional_proposals;
  if (hand.friction && *hand.friction > 0) {
    ProposalOptions loose = options;
    loose.proposal_tilt = std::max(options.proposal_tilt, std::atan(*hand.friction));
    loose.seed = request.seed + 17;
    frictional_proposals = interleave({ProposeConcurrentSets(sites, lines, hand, loose), proposals});
  }
  stats.seconds.emplace_back("generate", SecondsSince(t0));

  stability::GraspAnalysisOptions analysis_options;
  analysis_options.characteristic_length = result.characteristic_length;
  // Stage 4 (rank: balance, fit and rank in parallel) and stage 5 (analyse: the best,
  // re-checked as placed and fully analysed) for one model.
  auto rank_and_report = [&](Model model, const std::vector<ContactSet>& candidates, std::vector<PlannedGrasp>* grasps,
                             long* ranked, long* stable, std::map<std::string, long>* rejections) {
    Clock::time_point t = Clock::now();
    std::vector<ContactSet> accepted;
    std::vector<Ranked> ranks;
    EvaluateProposals(candidates, ctx, budget, deadline, true, model, &accepted, &ranks, rejections, &stats);
    *ranked = static_cast<long>(accepted.size());
    std::vector<long> order(accepted.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<long>(i);
    // Best first; ties by the contact sites' indices, so the order is total and fixed.
    std::sort(order.begin(), order.end(), [&](long a, long b) {
      if (ranks[a].value != ranks[b].value) return ranks[a].value > ranks[b].value;
      return accepted[a] < accepted[b];
    });
    for (const Ranked& r : ranks) *stable += r.stable ? 1 : 0;
    const std::string suffix = model == Model::kFrictional ? "_frictional" : "";
    stats.seconds.emplace_back("rank" + suffix, SecondsSince(t));

    stage(("analyse" + suffix).c_str());
    t = Clock::now();
    // In order of rank, in parallel batches: place exactly, re-check as placed, analyse
    // fully; the first top_k that pass, in rank order (independent of the thread count).
    struct Finished {
      std::optional<std::string> rejection;
      PlannedGrasp grasp;
    };
    const std::size_t batch = static_cast<std::size_t>(request.top_k + 2);
    for (std::size_t begin = 0; begin < order.size() && static_cast<int>(grasps->size()) < request.top_k;
         begin += batch) {
      const std::size_t end = std::min(order.size(), begin + batch);
      std::vector<Finished> done(end - begin);
#pragma omp parallel for schedule(dynamic, 1)
      for (std::size_t k = begin; k < end; ++k) {
        const long index = order[k];
        Finished& f = done[k - begin];
        Placement placement;
        if (model == Model::kFrictional) {
          // The sites lie on the mesh with their own normals: nothing to polish.
          if (PlaceInCones(PatchesOf(accepted[index], sites), ctx, &placement) != CandidateRejection::kNone)
            f.rejection = "final_outside_friction_cones";
        } else {
          f.rejection = Polish(accepted[index], ctx, query, curvature, &placement);
        }
        if (!f.rejection) f.rejection = FinalClearance(placement, clearance, hand, request.penetration_tolerance);
        if (f.rejection) continue;
        PlannedGrasp& g = f.grasp;
        g.contacts = placement.contacts;
        g.sites.assign(accepted[index].site.begin(), accepted[index].site.begin() + accepted[index].size);
        g.fingertip_centers = placement.centres;
        g.approach = placement.approach;
        for (double tilt : placement.tilt) g.tilt_deg.push_back(tilt * 180.0 / M_PI);
        g.family = accepted[index].family;
        try {  // nothing may leave the parallel loop; a contact the model rejects is a rejection
          g.analysis = stability::AnalyzeGrasp(g.contacts, result.reference_point, analysis_options);
        } catch (const std::invalid_argument&) {
          f.rejection = "final_contacts_invalid_for_the_model";
          continue;
        }
        g.ranking_value = model == Model::kFrictional ? g.analysis.frictional.ranking_value
                                                      : g.analysis.frictionless.ranking_value;
        if (hand.friction)
          g.ferrari_canny = stability::CalcFerrariCanny(g.contacts, result.reference_point, *hand.friction,
                                                        result.characteristic_length)
                                .epsilon;
      }
      for (Finished& f : done) {
        if (static_cast<int>(grasps->size()) >= request.top_k) break;
        if (f.rejection) {
          ++(*rejections)[*f.rejection];
        } else {
          grasps->push_back(std::move(f.grasp));
        }
      }
    }
    // Polishing moves each contact by its projection onto the mesh plus at most a quarter
    // of the sliding reach, so the final values differ from the ranked ones: re-sort.
    std::stable_sort(grasps->begin(), grasps->end(), [](const PlannedGrasp& a, const PlannedGrasp& b) {
      if (a.ranking_value != b.ranking_value) return a.ranking_value > b.ranking_value;
      return a.sites < b.sites;
    });
    stats.seconds.emplace_back("analyse" + suffix, SecondsSince(t));
  };

  stage("rank");
  std::map<std::string, long> rejected;
  rank_and_report(Model::kFrictionless, proposals, &result.grasps, &stats.candidates_ranked, &stats.candidates_stable,
                  &rejected);
  if (!frictional_proposals.empty()) {
    stage("rank_frictional");
    std::map<std::string, long> frictional_rejected;
    rank_and_report(Model::kFrictional, frictional_proposals, &result.frictional_grasps,
                    &stats.frictional_candidates_ranked, &stats.frictional_candidates_stable, &frictional_rejected);
    for (const auto& [reason, count] : frictional_rejected)
      stats.frictional_candidates_rejected.emplace_back(reason, count);
  }
  for (const auto& [reason, count] : rejected) stats.candidates_rejected.emplace_back(reason, count);
  stats.seconds.emplace_back("total", SecondsSince(t_start));

  if (result.grasps.empty() && result.frictional_grasps.empty()) {
    result.status = GraspPlanStatus::kNoGrasp;
    std::ostringstream msg;
    msg << "no equilibrium grasp found";
    if (stats.time_limit_reached) msg << " in the time limit (" << request.time_limit << " s)";
    msg << ": " << stats.sites_usable << " usable contact sites, " << stats.proposals << " contact sets proposed";
    for (const auto& [reason, count] : rejected) msg << ", " << count << " " << reason;
    const double extent = SmallestPrincipalExtent(mesh);
    if (extent > hand.max_span)
      msg << "; the object spans at least " << extent << " m along each of its principal axes, more than the hand's span ("
          << hand.max_span << " m)";
    result.message = msg.str();
  } else {
    result.status = GraspPlanStatus::kSuccess;
    if (stats.time_limit_reached) result.message = "time limit reached: ranked the candidates found so far";
    if (result.grasps.empty())
      result.message = "no frictionless equilibrium grasp found; frictional grasps (inside the friction cones) only";
  }
  return result;
}

GraspPlanResult PlanGrasps(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const HandModel& hand,
                           const GraspPlanRequest& request) {
  return PlanGrasps(geometry::MakeMesh(V, F).mesh, hand, request);
}

}  // namespace grasp::planner
