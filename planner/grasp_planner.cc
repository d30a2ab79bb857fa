#include "planner/grasp_planner.h"

#include <omp.h>

#include <array>
#include <chrono>
#include <cmath>
#include <exception>
#include <random>
#include <sstream>
#include <stdexcept>

#include "geometry/mesh_loader.h"
#include "planner/candidate_proposals.h"
#include "planner/candidate_ranking.h"
#include "planner/contact_sites.h"
#include "planner/grasp_robustness.h"
#include "planner/grasp_selection.h"
#include "planner/hand_proposals.h"
#include "planner/placement.h"
#include "stability/modal_analysis.h"

namespace grasp::planner {

const char* ToString(GraspPlanStatus status) {
  switch (status) {
    case GraspPlanStatus::kSuccess: return "success";
    case GraspPlanStatus::kNoStableGrasp: return "no_stable_grasp";
    case GraspPlanStatus::kNoGrasp: return "no_grasp";
    case GraspPlanStatus::kTimeLimit: return "time_limit";
    case GraspPlanStatus::kInvalidMesh: return "invalid_mesh";
    case GraspPlanStatus::kCancelled: return "cancelled";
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
    case CandidateFamily::kThreeAgainstOne: return "three_against_one";
    case CandidateFamily::kPalmPose: return "palm_pose";
  }
  return "unknown";
}

const char* ToString(GraspList list) {
  return list == GraspList::kFrictionless ? "grasps" : "frictional_grasps";
}

const std::vector<std::string>& CandidateRejectionReasons() {
  static const std::vector<std::string> reasons = [] {
    std::vector<std::string> names;
    for (int k = 0; k < kCandidateRejectionCount; ++k) names.emplace_back(ToString(static_cast<CandidateRejection>(k)));
    return names;
  }();
  return reasons;
}

void ValidateRequest(const GraspPlanRequest& r) {
  auto fail = [](const std::string& field, double value, const std::string& rule) {
    std::ostringstream out;
    out << "request." << field << " = " << value << ": " << rule;
    throw std::invalid_argument(out.str());
  };
  if (r.max_candidates <= 0) fail("max_candidates", r.max_candidates, "must be > 0");
  if (r.top_k <= 0) fail("top_k", r.top_k, "must be > 0");
  if (r.min_separation && (!std::isfinite(*r.min_separation) || *r.min_separation < 0))
    fail("min_separation", *r.min_separation, "must be ≥ 0 m");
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
  if (r.mass && r.density) throw std::invalid_argument("request.mass and request.density: give at most one");
  if (r.mass && !(*r.mass > 0 && std::isfinite(*r.mass))) fail("mass", *r.mass, "must be > 0 kg");
  if (r.density && !(*r.density > 0 && std::isfinite(*r.density))) fail("density", *r.density, "must be > 0 kg/m^3");
  if (r.gravity && !(r.gravity->allFinite() && r.gravity->norm() > 0)) {
    std::ostringstream out;
    out << "request.gravity = [" << r.gravity->transpose() << "]: must be finite and non-zero (m/s^2)";
    throw std::invalid_argument(out.str());
  }
  internal::ValidateRobustness(r.robustness);
}

namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/// The robustness stage: every reported grasp of both lists, in parallel; each grasp's
/// samples are drawn from the plan's seed, its list and its index, so its figures depend
/// neither on top_k nor on the thread count.
void AddRobustness(const GraspPlanRequest& request, const internal::PlacementContext& ctx,
                        const ObjectModel& object, GraspPlanResult* result) {
  struct Job {
    PlannedGrasp* grasp;
    internal::StiffnessModel model;
    std::uint64_t seed;
  };
  std::vector<Job> jobs;
  auto add = [&](std::vector<PlannedGrasp>& list, internal::StiffnessModel model, std::uint64_t list_id) {
    for (std::size_t i = 0; i < list.size(); ++i) {
      std::seed_seq mix{request.seed, list_id, static_cast<std::uint64_t>(i)};
      std::array<std::uint32_t, 2> words{};
      mix.generate(words.begin(), words.end());
      jobs.push_back({&list[i], model, (static_cast<std::uint64_t>(words[0]) << 32) | words[1]});
    }
  };
  add(result->grasps, internal::StiffnessModel::kFrictionless, 0);
  add(result->frictional_grasps, internal::StiffnessModel::kFrictional, 1);
  const long n = static_cast<long>(jobs.size());
  std::vector<std::exception_ptr> failure(jobs.size());  // none expected; never thrown out of the loop
#pragma omp parallel for schedule(dynamic, 1)
  for (long k = 0; k < n; ++k) {
    try {
      jobs[k].grasp->robustness =
          internal::EvaluateRobustness(*jobs[k].grasp, ctx, jobs[k].model, object, request.robustness, jobs[k].seed);
    } catch (...) {
      failure[k] = std::current_exception();
    }
  }
  for (const std::exception_ptr& e : failure)
    if (e) std::rethrow_exception(e);
}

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

/// The one deadline of a plan: request.deadline, or time_limit after the plan starts; and
/// its cancel flag.
Deadline PlanDeadline(const GraspPlanRequest& request, Clock::time_point start) {
  std::optional<Clock::time_point> end = request.deadline;
  if (!end && request.time_limit > 0)
    end = start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(request.time_limit));
  return Deadline(end, request.cancel);
}

/// How far refinement may slide a contact from its site (m): two site spacings, so that
/// the sites' patches together cover the surface several times over (the patches are
/// extrapolated that far; Polish() then describes the surface afresh where they end).
double MaxOffset(double spacing) { return 2 * spacing; }

/// The contact-site spacing (m): request.site_spacing, or sqrt(area / target_sites), at
/// least a quarter of the tip radius.
double SiteSpacing(const GraspPlanRequest& request, const HandModel& hand, double area) {
  if (request.site_spacing > 0) return request.site_spacing;
  return std::max(0.25 * hand.tip_radius, std::sqrt(area / request.target_sites));
}

std::string Describe(const TablePlane& table) {
  std::ostringstream out;
  out << "the table (normal [" << table.nhat.transpose() << "], offset " << table.offset << " m)";
  return out.str();
}

/// Warnings about the object and the table that a user should hear before any result.
void NoteObject(const ObjectModel& object, const HandModel& hand, std::vector<std::string>* warnings) {
  if (!object.report().centroid_is_volumetric)
    warnings->push_back("the mesh is not closed: the reference point is the centroid of its surface, not of its volume");
  if (!hand.table) return;
  const Eigen::VectorXd height = object.mesh().V * hand.table->nhat;
  const long below = (height.array() < hand.table->offset).count();
  if (below == 0) return;
  std::ostringstream msg;
  if (below == height.size()) {
    msg << Describe(*hand.table) << " lies above the whole object (its highest point is at " << height.maxCoeff()
        << " m along the normal): no finger can reach it";
  } else {
    msg << Describe(*hand.table) << " cuts the object: " << below << " of its " << height.size()
        << " vertices lie below it, and no finger is placed there";
  }
  warnings->push_back(msg.str());
}

/// The stage's end when the deadline passed during it: kTimeLimit, the stage named.
void EndAtTimeLimit(const GraspPlanRequest& request, const ObjectModel& object, const char* during,
                    GraspPlanResult* result) {
  result->stats.time_limit_reached = true;
  result->status = GraspPlanStatus::kTimeLimit;
  std::ostringstream msg;
  msg << "time limit (" << request.time_limit << " s) reached " << during << " (" << object.mesh().num_faces()
      << " triangles)";
  result->message = msg.str();
}

/// The message when too few sites can hold a fingertip, naming the table when it is why.
std::string TooFewSites(const GraspPlanStats& stats, const HandModel& hand) {
  std::ostringstream msg;
  msg << "only " << stats.sites_usable << " of " << stats.sites_sampled
      << " contact sites can hold a fingertip of radius " << hand.tip_radius << " m; " << hand.fingers << " are needed";
  for (const auto& [reason, count] : stats.sites_rejected)
    if (reason == ToString(SiteRejection::kBelowTable) && count > 0 && hand.table)
      msg << "; " << count << " are below " << Describe(*hand.table);
  return msg.str();
}

/// The message when grasps were found but none is stable by its list's criterion.
std::string NoneStable(const GraspPlanResult& result, const HandModel& hand) {
  std::ostringstream msg;
  msg << "no reported grasp is stable";
  if (!result.grasps.empty()) msg << "; best lambda_min(H^s) " << result.grasps.front().ranking_value << " N/m";
  if (!result.frictional_grasps.empty())
    msg << "; best lambda_min(H^r) " << result.frictional_grasps.front().ranking_value << " N/m";
  if (hand.fingers == 2)
    msg << " (two fingers: the spin about their line is left out of the ranking, and the other modes are unstable)";
  msg << "; the grasps are reported, least unstable first";
  return msg.str();
}

/// Stage: contact sites; everything that depends on one point is decided here. Fills the
/// sites' counts, their seconds and the characteristic length. False when the plan ends here
/// (the deadline passed, or too few sites hold a fingertip): `result` then says why.
bool SitesStage(const ObjectModel& object, const HandModel& hand, const GraspPlanRequest& request, double spacing,
                double max_tilt, const Deadline& deadline, SampledSites* sampled,
                GraspPlanResult* result) {
  GraspPlanStats& stats = result->stats;
  const Clock::time_point t0 = Clock::now();
  // A tip turned by up to max_tilt about its contact sinks up to r (1 - cos max_tilt)
  // into a plane: the per-site test leaves room for that, the final test checks as placed.
  const double site_delta =
      std::max(0.0, request.penetration_tolerance - hand.tip_radius * (1 - std::cos(max_tilt)));
  *sampled = SampleContactSites(object, hand, spacing, request.seed, site_delta, deadline);
  if (sampled->time_limit_reached) {
    EndAtTimeLimit(request, object, "while preparing the contact sites", result);
    return false;
  }
  const std::vector<ContactSite>& sites = sampled->sites;
  stats.sites_sampled = static_cast<int>(sites.size());
  std::array<int, kSiteRejectionCount> count{};
  for (const ContactSite& s : sites) ++count[static_cast<int>(s.rejection)];
  stats.sites_usable = count[0];
  for (int k = 1; k < kSiteRejectionCount; ++k)
    stats.sites_rejected.emplace_back(ToString(static_cast<SiteRejection>(k)), count[k]);
  stats.seconds.emplace_back(ToString(PlanStage::kSites), SecondsSince(t0));
  if (stats.sites_usable < hand.fingers) {
    result->status = GraspPlanStatus::kNoGrasp;
    result->message = TooFewSites(stats, hand);
    return false;
  }
  std::vector<stability::Contact> usable;
  for (const ContactSite& s : sites)
    if (s.usable()) usable.emplace_back().p_OC = s.p_OC;
  result->characteristic_length = stability::CalcCharacteristicLength(usable, result->reference_point);
  return true;
}

/// The weight (request.mass or density), at the centre of mass, along gravity, into
/// result->mass and result->load. False when the mesh cannot give it (`result` says why).
bool AddWeight(const ObjectModel& object, const HandModel& hand, const GraspPlanRequest& request,
               GraspPlanResult* result) {
  if (!request.mass && !request.density) return true;
  // The weight acts at the centre of mass: the volume centroid, or for a mesh with a few
  // holes that of the mesh with its holes closed.
  const geometry::MeshReport& report = object.report();
  const std::optional<geometry::MassProperties>& mass = report.mass ? report.mass : report.mass_holes_closed;
  if (request.density && !mass) {
    result->status = GraspPlanStatus::kInvalidMesh;
    result->message = "request.density needs a closed mesh (its volume); give the mass instead";
    return false;
  }
  Eigen::Vector3d centre_of_mass = result->reference_point;
  if (!report.mass && report.mass_holes_closed) {
    centre_of_mass = report.mass_holes_closed->centroid;
    result->warnings.push_back("the mesh has " + std::to_string(report.holes) +
                               " holes: its volume and centre of mass are those with each hole closed by a fan");
  } else if (!report.mass) {
    result->warnings.push_back("the mesh is open: its weight is taken to act at the surface centroid");
  }
  result->mass = request.mass ? *request.mass : *request.density * mass->volume;
  const Eigen::Vector3d g = request.gravity ? *request.gravity
                            : hand.table      ? Eigen::Vector3d(-9.81 * hand.table->nhat)
                                              : Eigen::Vector3d(0, 0, -9.81);
  result->load = stability::ExternalLoad{result->mass * g, centre_of_mass};
  return true;
}

/// A real hand's sets from its palm poses (hand_proposals.h), first in both lists (`proposals`,
/// which ProposeCandidates() made), their counts in stats->hand_proposals; none without a
/// URDF hand, and none for a two-finger gripper, whose own shape is the antipodal pair the
/// free-fingertip search proposes already (the Franka hand poses nearly all of them, and its
/// palm poses added 2.6 s over the 36 YCB scans and no mesh with 10 grasps; BENCHMARKS.md).
internal::HandProposals AddHandProposals(const internal::PlacementContext& ctx, const ObjectModel& object,
                                         const HandModel& hand, const Deadline& deadline,
                                         internal::Proposals* proposals, GraspPlanStats* stats) {
  if (!hand.articulated || hand.fingers < 3 || deadline.Cancelled()) return {};
  std::optional<geometry::SupportPlane> table;
  if (hand.table) table.emplace(hand.table->nhat, hand.table->offset);
  const internal::PosingContext posing{*hand.articulated, object.clearance(), table ? &*table : nullptr, ctx.p_ref};
  internal::HandProposals out = internal::ProposeFromHand(ctx, posing, deadline);
  const internal::HandProposalCounts& c = out.counts;
  stats->hand_proposals = {{"shapes", c.shapes},             {"palm_poses", c.palm_poses},
                           {"blocked", c.blocked},
                           {"no_target", c.no_target},       {"not_balanced", c.not_balanced},
                           {"unreachable", c.unreachable},   {"collides", c.collides},
                           {"sets", c.sets}};
  for (std::vector<ContactSet>* list : {&proposals->frictionless, &proposals->frictional}) {
    if (list->empty() && list == &proposals->frictional) continue;  // no friction, no frictional list
    std::vector<std::vector<ContactSet>> lists;
    lists.push_back(out.sets);
    lists.push_back(std::move(*list));
    *list = internal::Interleave(lists);
  }
  return out;
}

/// One list's counts in the plan's stats.
struct ListStats {
  long* ranked;
  long* stable;
  std::vector<std::pair<std::string, long>>* rejected;
};

/// Stages rank (balance, fit and rank `candidates` in parallel, up to `budget` of them
/// accepted) and analyse (the best placed exactly, distinct, analysed fully) for one stiffness
/// model: the list's grasps.
std::vector<PlannedGrasp> RankAndSelect(internal::StiffnessModel model, const std::vector<ContactSet>& candidates,
                                        PlanStage rank_stage, PlanStage analyse_stage,
                                        const internal::PlacementContext& ctx, const ObjectModel& object,
                                        const GraspPlanRequest& request, internal::SelectionSettings selection,
                                        const Deadline& deadline, long budget, ListStats list,
                                        GraspPlanStats* stats) {
  if (request.on_stage) request.on_stage(rank_stage);
  Clock::time_point t = Clock::now();
  const internal::Evaluation evaluation =
      internal::EvaluateProposals(candidates, ctx, budget, deadline, true, model);
  stats->proposals += evaluation.evaluated;
  if (evaluation.least_force_over_limit)
    stats->least_force_over_limit =
        std::min(stats->least_force_over_limit.value_or(*evaluation.least_force_over_limit),
                 *evaluation.least_force_over_limit);
  stats->budget_reached = stats->budget_reached || evaluation.budget_reached;
  stats->time_limit_reached = stats->time_limit_reached || evaluation.time_limit_reached;
  *list.ranked = static_cast<long>(evaluation.accepted.size());
  for (const internal::RankValue& r : evaluation.ranks) *list.stable += r.stable ? 1 : 0;
  stats->seconds.emplace_back(ToString(rank_stage), SecondsSince(t));

  if (request.on_stage) request.on_stage(analyse_stage);
  t = Clock::now();
  selection.model = model;
  internal::Selection selected = internal::SelectGrasps(evaluation, ctx, object, selection);
  RejectionCounts counts = evaluation.rejected;
  for (int k = 0; k < kCandidateRejectionCount; ++k) counts[k] += selected.rejected[k];
  *list.rejected = NamedCounts(counts);
  stats->seconds.emplace_back(ToString(analyse_stage), SecondsSince(t));
  return std::move(selected.grasps);
}

/// How many contact sets both lists rejected for `reason`.
long RejectedFor(const GraspPlanStats& stats, CandidateRejection reason) {
  long count = 0;
  for (const auto* list : {&stats.candidates_rejected, &stats.frictional_candidates_rejected})
    for (const auto& [name, n] : *list)
      if (name == ToString(reason)) count += n;
  return count;
}

/// With a weight, how the hand's force limits turned contact sets away ("" when they did
/// not): how many needed more than max_grip_force at a finger (and the least of them, N),
/// how many hand postures more than a joint's effort limit.
std::string OverLimits(const GraspPlanResult& result, const HandModel& hand) {
  if (!result.load) return "";
  const long over_force = RejectedFor(result.stats, CandidateRejection::kOverMaxGripForce);
  const long over_effort = RejectedFor(result.stats, CandidateRejection::kHandEffortLimit);
  if (over_force == 0 && over_effort == 0) return "";
  std::ostringstream msg;
  if (over_force > 0) {
    msg << over_force << " contact sets need more than its max_grip_force (" << hand.finger_force_limit()
        << " N) at a finger";
    if (result.stats.least_force_over_limit) msg << " (the least of them " << *result.stats.least_force_over_limit << " N)";
  }
  if (over_force > 0 && over_effort > 0) msg << ", ";
  if (over_effort > 0) msg << over_effort << " hand postures more than a joint's effort limit";
  return msg.str();
}

/// "the weight, 9.81 N (1 kg)": the plan's load.
std::string WeightText(const GraspPlanResult& result) {
  std::ostringstream msg;
  msg << "the weight, " << result.load->force.norm() << " N (" << result.mass << " kg)";
  return msg.str();
}

/// The plan's status and message from the lists it holds.
void SetStatus(const ObjectModel& object, const HandModel& hand, const GraspPlanRequest& request,
               GraspPlanResult* result) {
  const GraspPlanStats& stats = result->stats;
  const std::string over_limits = OverLimits(*result, hand);
  if (result->grasps.empty() && result->frictional_grasps.empty() && !over_limits.empty() &&
      !stats.time_limit_reached) {
    // A weight no grasp carries within the hand's strength: no stable grasp, and what it would take.
    result->status = GraspPlanStatus::kNoStableGrasp;
    result->message = "no grasp holds " + WeightText(*result) + ", within the hand's limits: " + over_limits;
  } else if (result->grasps.empty() && result->frictional_grasps.empty()) {
    result->status = stats.time_limit_reached ? GraspPlanStatus::kTimeLimit : GraspPlanStatus::kNoGrasp;
    std::ostringstream msg;
    msg << "no equilibrium grasp found";
    if (stats.time_limit_reached) msg << " in the time limit (" << request.time_limit << " s)";
    msg << ": " << stats.sites_usable << " usable contact sites, " << stats.proposals << " contact sets proposed";
    for (const auto& [reason, count] : stats.candidates_rejected) msg << ", " << count << " " << reason;
    const double extent = object.smallest_principal_extent();
    if (extent > hand.max_span)
      msg << "; the object spans at least " << extent << " m along each of its principal axes, more than the hand's span ("
          << hand.max_span << " m)";
    result->message = msg.str();
  } else if (result->recommended.empty()) {
    result->status = GraspPlanStatus::kNoStableGrasp;
    result->message =
        NoneStable(*result, hand) + (over_limits.empty() ? "" : "; with " + WeightText(*result) + ", " + over_limits);
  } else {
    result->status = GraspPlanStatus::kSuccess;
    if (stats.time_limit_reached) result->message = "time limit reached: ranked the candidates found so far";
    if (result->grasps.empty())
      result->message = "no frictionless equilibrium grasp found; frictional grasps (inside the friction cones) only";
  }
}

/// Plans on a prepared object; `clock_start` and `deadline` are the plan's.
GraspPlanResult PlanOn(const ObjectModel& object, const HandModel& hand, const GraspPlanRequest& request,
                       Clock::time_point clock_start, const Deadline& deadline,
                       std::optional<double> prepare_seconds) {
  GraspPlanResult result;
  GraspPlanStats& stats = result.stats;
  auto finish = [&]() {
    stats.seconds.emplace_back("total", SecondsSince(clock_start));
    return result;
  };
  if (prepare_seconds) stats.seconds.emplace_back(ToString(PlanStage::kPrepare), *prepare_seconds);
  result.mesh_report = object.report();
  result.reference_point = object.reference_point();
  if (!object.plannable()) {
    result.status = GraspPlanStatus::kInvalidMesh;
    result.message = "the mesh has no faces with area";
    return result;
  }
  NoteObject(object, hand, &result.warnings);
  // Cancelled (GraspPlanRequest::cancel): the plan ends at the stage it was in, without grasps.
  auto cancelled = [&](const char* during) {
    if (!deadline.Cancelled()) return false;
    result.grasps.clear();
    result.frictional_grasps.clear();
    result.recommended.clear();
    result.status = GraspPlanStatus::kCancelled;
    result.message = std::string("cancelled by the caller ") + during;
    return true;
  };
  if (cancelled(prepare_seconds ? "while preparing the mesh" : "before planning")) return finish();
  if (deadline.Passed()) {
    EndAtTimeLimit(request, object, prepare_seconds ? "while preparing the mesh" : "before planning", &result);
    return finish();
  }
  if (request.on_stage) request.on_stage(PlanStage::kSites);
  const double max_tilt = request.max_normal_tilt_deg * M_PI / 180.0;
  const double spacing = SiteSpacing(request, hand, object.report().surface_area);
  SampledSites sampled;
  const bool sites_done = SitesStage(object, hand, request, spacing, max_tilt, deadline, &sampled, &result);
  if (cancelled("while preparing the contact sites") || !sites_done) return finish();
  if (!AddWeight(object, hand, request, &result)) return finish();

  // Stage: propose contact sets.
  if (request.on_stage) request.on_stage(PlanStage::kGenerate);
  const Clock::time_point t0 = Clock::now();
  const internal::PlacementContext ctx{sampled.sites, hand,     result.reference_point, result.characteristic_length,
                                       max_tilt,      MaxOffset(spacing), hand.friction, request.min_force_share,
                                       result.load};
  internal::Proposals proposals =
      internal::ProposeCandidates(ctx, {spacing, max_tilt, request.max_candidates, request.seed}, deadline);
  const internal::HandProposals from_hand = AddHandProposals(ctx, object, hand, deadline, &proposals, &stats);
  stats.seconds.emplace_back(ToString(PlanStage::kGenerate), SecondsSince(t0));
  if (cancelled("while proposing contact sets")) return finish();

  // Stages: rank and analyse, for each stiffness model.
  internal::SelectionSettings selection;
  selection.top_k = request.top_k;
  selection.min_separation = request.min_separation ? *request.min_separation : hand.tip_radius;
  selection.penetration_tolerance = request.penetration_tolerance;
  selection.analysis.characteristic_length = result.characteristic_length;
  selection.analysis.load = result.load;
  selection.analysis.friction = hand.friction;
  selection.deadline = deadline;
  selection.hand_starts = &from_hand.starts;
  // The hand's own sets come on top of the budget: the free-fingertip sets ranked are the
  // ones a plan without them ranks, or more.
  const long budget = request.max_candidates + static_cast<long>(from_hand.sets.size());
  // The grip-force scan stops where a finger reaches the hand's largest force.
  if (std::isfinite(hand.finger_force_limit())) selection.analysis.max_normal_force = hand.finger_force_limit();
  result.grasps = RankAndSelect(internal::StiffnessModel::kFrictionless, proposals.frictionless, PlanStage::kRank,
                                PlanStage::kAnalyse, ctx, object, request, selection, deadline, budget,
                                {&stats.candidates_ranked, &stats.candidates_stable, &stats.candidates_rejected}, &stats);
  if (cancelled("while ranking the frictionless candidates")) return finish();
  if (!proposals.frictional.empty()) {
    stats.frictional_ran = true;
    result.frictional_grasps = RankAndSelect(
        internal::StiffnessModel::kFrictional, proposals.frictional, PlanStage::kRankFrictional,
        PlanStage::kAnalyseFrictional, ctx, object, request, selection, deadline, budget,
        {&stats.frictional_candidates_ranked, &stats.frictional_candidates_stable, &stats.frictional_candidates_rejected},
        &stats);
    if (cancelled("while ranking the frictional candidates")) return finish();
  }
  if (request.robustness.samples > 0) {
    if (request.on_stage) request.on_stage(PlanStage::kRobustness);
    const Clock::time_point t = Clock::now();
    AddRobustness(request, ctx, object, &result);
    stats.seconds.emplace_back(ToString(PlanStage::kRobustness), SecondsSince(t));
  }
  if (cancelled("while sampling the robustness")) return finish();
  result.recommended = internal::RecommendedOrder(result.grasps, result.frictional_grasps,
                                                  hand.friction && *hand.friction > 0, selection.min_separation);
  SetStatus(object, hand, request, &result);
  return finish();
}

}  // namespace

GraspPlanResult PlanGrasps(const ObjectModel& object, const HandModel& hand, const GraspPlanRequest& request) {
  ValidateHand(hand);
  ValidateRequest(request);
  const ThreadScope threads(request.threads);
  const Clock::time_point start = Clock::now();
  return PlanOn(object, hand, request, start, PlanDeadline(request, start), std::nullopt);
}

GraspPlanResult PlanGrasps(const geometry::TriangleMesh& mesh, const HandModel& hand, const GraspPlanRequest& request) {
  ValidateHand(hand);
  ValidateRequest(request);
  const ThreadScope threads(request.threads);
  const Clock::time_point start = Clock::now();
  if (request.on_stage) request.on_stage(PlanStage::kPrepare);
  ObjectOptions options;
  options.max_mean_edge = hand.tip_radius;
  // The contact sites' samples are drawn while the BVH is built, at the spacing PlanOn()
  // will ask for.
  options.presample_spacing = [&](const geometry::MeshReport& report) {
    return SiteSpacing(request, hand, report.surface_area);
  };
  options.presample_seed = request.seed;
  const ObjectModel object(mesh, options);
  return PlanOn(object, hand, request, start, PlanDeadline(request, start), object.prepare_seconds());
}

GraspPlanResult PlanGrasps(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const HandModel& hand,
                           const GraspPlanRequest& request) {
  return PlanGrasps(geometry::MakeMesh(V, F).mesh, hand, request);
}

}  // namespace grasp::planner
