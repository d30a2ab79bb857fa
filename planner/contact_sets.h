#pragma once
/// @file
/// Proposing contact sets that can be in frictionless equilibrium, and checking that a
/// hand's fingers fit them.
///
/// A frictionless grasp is in equilibrium only when its contact normals, as lines, balance:
/// two on one line (antipodal), three coplanar and concurrent, four or more through one
/// point with normals that positively span, or any sum of such sets. Random sets almost
/// never do, so the sets are proposed from a voxel grid of the normal lines: lines that
/// share a voxel nearly meet there. BalanceForces() then makes the equilibrium exact.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "planner/contact_sites.h"
#include "planner/grasp_planner.h"
#include "planner/hand_model.h"

namespace grasp::planner {

/// Up to 5 contact-site indices, ascending.
struct ContactSet {
  std::array<int, 5> site{{-1, -1, -1, -1, -1}};
  int size{0};
  CandidateFamily family{CandidateFamily::kConcurrent};
  /// A hand-first set's posture (HandProposals::starts), or -1.
  int start{-1};
  bool operator<(const ContactSet& o) const { return site < o.site; }
  bool operator==(const ContactSet& o) const { return site == o.site; }
};

/// The normal lines of the usable sites, rasterised into cubic voxels of edge `voxel` (m)
/// over the box of the sites grown by one voxel: each voxel lists the sites whose line
/// p_OC + t nhat_C crosses it, ascending.
class NormalLineGrid {
 public:
  NormalLineGrid(const std::vector<ContactSite>& sites, double voxel);
  /// Voxels crossed by at least `min_lines` lines, each a list of site indices, in a
  /// fixed order (by voxel key).
  std::vector<std::vector<int>> Cells(int min_lines) const;

 private:
  // The voxels crossed by any line, by voxel key: voxel c's sites (increasing, each once)
  // are lines_[starts_[c], starts_[c + 1]).
  std::vector<int> lines_;
  std::vector<std::size_t> starts_;
};

struct ProposalOptions {
  int fingers{3};             ///< 2 to 5: sets of this size from single voxels.
  /// rad: how far from balancing a set's normals may be to be proposed (refinement on the
  /// surface and the force balance close the gap, or reject the set).
  double proposal_tilt{0.2};
  long max_proposals{200000}; ///< stop proposing beyond this many sets.
  std::uint64_t seed{1};
  /// Once cancelled (Deadline::Cancelled()), the voxels not yet searched are skipped.
  Deadline deadline;
};

/// Contact sets of `fingers` sites whose lines share a voxel and whose normals can
/// balance (antipodal, coplanar with 0 inside their triangle, or spanning), within the
/// hand's span and spacing; unique, in a seeded order.
std::vector<ContactSet> ProposeConcurrentSets(const std::vector<ContactSite>& sites, const NormalLineGrid& grid,
                                              const HandModel& hand, const ProposalOptions& options);

/// `sets` sorted (by site indices), unique, shuffled by a seeded Fisher–Yates on
/// std::mt19937_64's raw output (swap item i - 1 with item rng() % i, for i from the size down
/// to 2) and cut to the first `max_sets`: the fixed order every proposal list comes in.
void SortUniqueShuffle(std::vector<ContactSet>* sets, long max_sets, std::uint64_t seed);

/// Sums of two balanced sets (pairs with pairs, or pairs with triples) with `fingers`
/// distinct sites in all, within the hand's span and spacing; unique, in a seeded order.
std::vector<ContactSet> CombineSets(const std::vector<ContactSite>& sites, const std::vector<ContactSet>& first,
                                    const std::vector<ContactSet>& second, const HandModel& hand,
                                    const ProposalOptions& options);

/// Three-finger sets of two fingers against one: for two balanced antipodal pairs (a1, b1)
/// and (a2, b2) on nearly parallel lines, {a1, a2, m} with m the usable site nearest the
/// midpoint of b1 and b2 facing like them (within `search_radius` m). Unique, seeded order.
std::vector<ContactSet> MergeParallelPairs(const std::vector<ContactSite>& sites,
                                           const std::vector<ContactSet>& pairs, const HandModel& hand,
                                           double search_radius, const ProposalOptions& options);

/// Four-finger sets of three fingers against one (a hand's fingers against its thumb): for
/// three balanced antipodal pairs (a_k, b_k) on nearly parallel lines whose near sites lie
/// within three spacings of each other, {a1, a2, a3, m} with m the usable site nearest the
/// centroid of the b_k facing like them (within `search_radius` m); up to 6 seeded triples
/// per pair. Unique, seeded order.
std::vector<ContactSet> ThreeAgainstOne(const std::vector<ContactSite>& sites, const std::vector<ContactSet>& pairs,
                                        const HandModel& hand, double search_radius, const ProposalOptions& options);

/// Why a hand's fingers do not fit a placement; kFits when they do.
enum class FingerConflict { kFits, kSpanExceeded, kTooClose, kFingersCollide };
const char* ToString(FingerConflict conflict);

/// Checks fingertip centres c_O (m, in O) and unit approach directions (the links run
/// from c_O along them for link_length): the span, the spacing, and collisions between
/// fingers (tip spheres and link capsules of different fingers).
FingerConflict CheckFingers(const std::vector<Eigen::Vector3d>& c_O, const std::vector<Eigen::Vector3d>& approach,
                            const HandModel& hand);

/// The smallest distance between segments [a0, a1] and [b0, b1] (m).
double SegmentDistance(const Eigen::Vector3d& a0, const Eigen::Vector3d& a1, const Eigen::Vector3d& b0,
                       const Eigen::Vector3d& b1);

}  // namespace grasp::planner
