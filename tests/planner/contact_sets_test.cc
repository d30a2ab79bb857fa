// Proposals and finger fits: the normal-line grid, the hand's span/spacing/collision
// check, and the segment distance it rests on.
#include "planner/contact_sets.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "planner/candidate_proposals.h"

namespace grasp::planner {
namespace {

using Eigen::Vector3d;

TEST(ContactSetsTest, SegmentDistanceOfKnownPairs) {
  // Case: crossing segments.
  EXPECT_NEAR(SegmentDistance({-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}), 0.0, 1e-15);
  // Case: skew perpendicular segments 0.3 apart.
  EXPECT_NEAR(SegmentDistance({-1, 0, 0}, {1, 0, 0}, {0, -1, 0.3}, {0, 1, 0.3}), 0.3, 1e-15);
  // Case: parallel, overlapping.
  EXPECT_NEAR(SegmentDistance({0, 0, 0}, {1, 0, 0}, {0.5, 0.2, 0}, {2, 0.2, 0}), 0.2, 1e-15);
  // Case: collinear, apart end to end.
  EXPECT_NEAR(SegmentDistance({0, 0, 0}, {1, 0, 0}, {1.5, 0, 0}, {2, 0, 0}), 0.5, 1e-15);
  // Case: the closest points are an end and an interior point.
  EXPECT_NEAR(SegmentDistance({0, 0, 0}, {1, 0, 0}, {2, -1, 0}, {2, 1, 0}), 1.0, 1e-15);
}

TEST(ContactSetsTest, CheckFingersSeesSpanSpacingAndCollisions) {
  HandModel hand;  // r 10 mm, links 7 mm × 100 mm, spacing 22 mm, span 250 mm
  const Vector3d up = Vector3d::UnitZ();
  // Case: two fingers 60 mm apart, links parallel: they fit.
  EXPECT_EQ(CheckFingers({{0, 0, 0}, {0.06, 0, 0}}, {up, up}, hand), FingerConflict::kFits);
  // Case: too far apart.
  EXPECT_EQ(CheckFingers({{0, 0, 0}, {0.3, 0, 0}}, {up, up}, hand), FingerConflict::kSpanExceeded);
  // Case: tips closer than the spacing.
  EXPECT_EQ(CheckFingers({{0, 0, 0}, {0.02, 0, 0}}, {up, up}, hand), FingerConflict::kTooClose);
  // Case: links that lean into each other cross.
  EXPECT_EQ(CheckFingers({{0, 0, 0}, {0.06, 0, 0}}, {Vector3d(1, 0, 1).normalized(), Vector3d(-1, 0, 1).normalized()},
                         hand),
            FingerConflict::kFingersCollide);
}

TEST(ContactSetsTest, NormalLinesOfASphereMeetAtItsCentre) {
  // Sites on a sphere with radial normals: every normal line passes through the centre,
  // so one voxel there holds them all.
  std::vector<ContactSite> sites;
  const std::vector<Vector3d> dirs{{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {1, 1, 1}};
  for (const Vector3d& d : dirs) {
    ContactSite s;
    s.nhat_C = d.normalized();
    s.p_OC = 0.04 * s.nhat_C;
    s.d1_C = s.nhat_C.unitOrthogonal();
    s.kappa1 = s.kappa2 = 25;
    sites.push_back(s);
  }
  const NormalLineGrid grid(sites, 0.005);
  const std::vector<std::vector<int>> cells = grid.Cells(static_cast<int>(sites.size()));
  ASSERT_FALSE(cells.empty());
  for (const auto& cell : cells) EXPECT_EQ(cell.size(), sites.size());
  // Three fingers: the proposals are concurrent triples that can balance (not the three
  // on orthogonal axes + the diagonal, which cannot), each within span and spacing.
  HandModel hand;
  ProposalOptions options;
  options.fingers = 2;
  const std::vector<ContactSet> pairs = ProposeConcurrentSets(sites, grid, hand, options);
  // The antipodal pairs: (0, 1) and (2, 3).
  std::vector<std::array<int, 2>> found;
  for (const ContactSet& s : pairs) found.push_back({s.site[0], s.site[1]});
  std::sort(found.begin(), found.end());
  EXPECT_EQ(found, (std::vector<std::array<int, 2>>{{0, 1}, {2, 3}}));
}

TEST(ContactSetsTest, InterleaveTakesFromEachListAndKeepsTheFirstOfADuplicate) {
  auto set = [](int a, int b) {
    ContactSet s;
    s.site = {a, b, -1, -1, -1};
    s.size = 2;
    return s;
  };
  const std::vector<ContactSet> mixed =
      internal::Interleave({{set(0, 1), set(2, 3), set(4, 5)}, {set(2, 3), set(6, 7)}});
  std::vector<int> firsts;
  for (const ContactSet& s : mixed) firsts.push_back(s.site[0]);
  EXPECT_EQ(firsts, (std::vector<int>{0, 2, 6, 4}));
}

TEST(ContactSetsTest, InterleaveKeepsTheFirstOccurrenceOfEverySetAsAPlainSearchDoes) {
  // Three lists of random 3-site sets over 12 sites (so most sets recur, within a list and
  // across lists, and the hash table probes long runs), each list tagged by its family: the
  // result must be the round-robin order with every later copy dropped, found here by a
  // linear search through the sets kept so far.
  std::mt19937_64 rng(7);
  const CandidateFamily family[3] = {CandidateFamily::kConcurrent, CandidateFamily::kPairOfPairs,
                                     CandidateFamily::kTwoAgainstOne};
  std::vector<std::vector<ContactSet>> lists(3);
  for (int l = 0; l < 3; ++l) {
    for (int k = 0; k < 300 + 100 * l; ++k) {
      ContactSet s;
      s.site = {static_cast<int>(rng() % 12), static_cast<int>(rng() % 12), static_cast<int>(rng() % 12), -1, -1};
      s.size = 3;
      s.family = family[l];
      lists[l].push_back(s);
    }
  }
  std::vector<ContactSet> expected;
  for (std::size_t i = 0; i < 500; ++i) {
    for (const auto& l : lists) {
      if (i >= l.size()) continue;
      const bool seen = std::any_of(expected.begin(), expected.end(), [&](const ContactSet& e) { return e == l[i]; });
      if (!seen) expected.push_back(l[i]);
    }
  }
  const std::vector<ContactSet> mixed = internal::Interleave(lists);
  ASSERT_EQ(mixed.size(), expected.size());
  ASSERT_LT(mixed.size(), 1200u - 100u);  // of 1 200 drawn, some recurred
  for (std::size_t k = 0; k < mixed.size(); ++k) {
    EXPECT_EQ(mixed[k].site, expected[k].site) << "at " << k;
    EXPECT_EQ(mixed[k].family, expected[k].family) << "at " << k;
  }
}

/// SortUniqueShuffle() by its definition: a comparison sort, std::unique, Fisher–Yates on
/// std::mt19937_64's raw output, the first `max_sets`.
std::vector<ContactSet> SortUniqueShuffleByDefinition(std::vector<ContactSet> sets, long max_sets,
                                                      std::uint64_t seed) {
  std::sort(sets.begin(), sets.end());
  sets.erase(std::unique(sets.begin(), sets.end()), sets.end());
  std::mt19937_64 rng(seed);
  for (std::size_t i = sets.size(); i > 1; --i) std::swap(sets[i - 1], sets[rng() % i]);
  if (static_cast<long>(sets.size()) > max_sets) sets.resize(max_sets);
  return sets;
}

TEST(ContactSetsTest, SortUniqueShuffleMatchesItsDefinitionForEverySetSize) {
  // Random increasing index tuples with many repeats, of each size 2 to 5: the packed radix
  // path (site indices up to 3 000: 12 bits a field, 60 for five), the comparison path when
  // the fields do not fit (five indices up to 9 000: 14 bits a field) or the sizes are mixed.
  std::mt19937_64 rng(11);
  auto random_sets = [&](int size, int sites, int count, CandidateFamily family) {
    std::vector<ContactSet> sets;
    for (int k = 0; k < count; ++k) {
      ContactSet s;
      for (int i = 0; i < size; ++i) s.site[i] = static_cast<int>(rng() % sites);
      std::sort(s.site.begin(), s.site.begin() + size);
      s.size = size;
      s.family = family;
      sets.push_back(s);
      if (k % 3 == 0) sets.push_back(s);  // a repeat
    }
    return sets;
  };
  std::vector<std::vector<ContactSet>> cases;
  for (int size = 2; size <= 5; ++size) cases.push_back(random_sets(size, 3000, 4000, CandidateFamily::kConcurrent));
  cases.push_back(random_sets(5, 9000, 4000, CandidateFamily::kPairOfPairs));
  std::vector<ContactSet> mixed = random_sets(3, 200, 1500, CandidateFamily::kTwoAgainstOne);
  for (const ContactSet& s : random_sets(2, 200, 500, CandidateFamily::kAntipodal)) mixed.push_back(s);
  cases.push_back(mixed);
  cases.push_back(random_sets(3, 40, 3000, CandidateFamily::kConcurrent));  // 40 choose 3 at most: many repeats
  for (std::size_t c = 0; c < cases.size(); ++c) {
    for (const long max_sets : {100000L, 1000L}) {
      const std::vector<ContactSet> expected = SortUniqueShuffleByDefinition(cases[c], max_sets, 5 + c);
      std::vector<ContactSet> got = cases[c];
      SortUniqueShuffle(&got, max_sets, 5 + c);
      ASSERT_EQ(got.size(), expected.size()) << "case " << c;
      for (std::size_t k = 0; k < got.size(); ++k) {
        ASSERT_EQ(got[k].site, expected[k].site) << "case " << c << " at " << k;
        ASSERT_EQ(got[k].size, expected[k].size) << "case " << c << " at " << k;
        ASSERT_EQ(got[k].family, expected[k].family) << "case " << c << " at " << k;
      }
    }
  }
  std::vector<ContactSet> none;
  SortUniqueShuffle(&none, 10, 1);
  EXPECT_TRUE(none.empty());
}

/// Sites on the two faces x = ±30 mm of a slab, with their outward normals: a1, b1 and a2,
/// b2 antipodal pairs 40 mm apart, and m between b1 and b2.
std::vector<ContactSite> SlabSites() {
  std::vector<ContactSite> sites;
  for (const Vector3d& p : {Vector3d(-0.03, -0.02, 0), Vector3d(0.03, -0.02, 0), Vector3d(-0.03, 0.02, 0),
                            Vector3d(0.03, 0.02, 0), Vector3d(0.03, 0, 0)}) {
    ContactSite s;
    s.p_OC = p;
    s.nhat_C = Vector3d(p.x() > 0 ? 1 : -1, 0, 0);
    s.link_axis = s.nhat_C;
    s.d1_C = Vector3d::UnitY();
    sites.push_back(s);
  }
  return sites;
}

ContactSet Pair(int a, int b) {
  ContactSet s;
  s.site = {a, b, -1, -1, -1};
  s.size = 2;
  s.family = CandidateFamily::kAntipodal;
  return s;
}

TEST(ContactSetsTest, TwoParallelPairsGiveTwoFingersAgainstOne) {
  // (a1, b1) and (a2, b2) on parallel lines: a1 and a2 press against m, between b1 and b2.
  const std::vector<ContactSite> sites = SlabSites();
  ProposalOptions options;
  options.fingers = 3;
  const std::vector<ContactSet> sets = MergeParallelPairs(sites, {Pair(0, 1), Pair(2, 3)}, HandModel{}, 0.01, options);
  ASSERT_EQ(sets.size(), 1u);
  EXPECT_EQ(sets[0].size, 3);
  EXPECT_EQ(sets[0].site, (std::array<int, 5>{0, 2, 4, -1, -1}));
  EXPECT_EQ(sets[0].family, CandidateFamily::kTwoAgainstOne);
  // With no site near the midpoint of b1 and b2 (m moved 15 mm off it) there is none.
  std::vector<ContactSite> far = sites;
  far[4].p_OC.z() = 0.015;
  EXPECT_TRUE(MergeParallelPairs(far, {Pair(0, 1), Pair(2, 3)}, HandModel{}, 0.01, options).empty());
}

TEST(ContactSetsTest, ThreeParallelPairsGiveThreeFingersAgainstOne) {
  // A slab 40 mm thick: three near sites in a triangle on x = +0.02 (pairs with far sites on
  // x = -0.02), and one far site m at the centroid of the far sites.
  std::vector<ContactSite> sites;
  auto add = [&](double x, double y, double z) {
    ContactSite s;
    s.p_OC = Vector3d(x, y, z);
    s.nhat_C = Vector3d(x > 0 ? 1 : -1, 0, 0);
    s.link_axis = s.nhat_C;
    s.d1_C = Vector3d::UnitY();
    sites.push_back(s);
  };
  const double corner[3][2] = {{0.03, 0.0}, {-0.03, 0.02}, {-0.03, -0.02}};
  for (const auto& c : corner) {
    add(0.02, c[0], c[1]);
    add(-0.02, c[0], c[1]);
  }
  add(-0.02, -0.01, 0.0);  // 6: m, at the far sites' centroid
  ProposalOptions options;
  options.fingers = 4;
  const std::vector<ContactSet> pairs{Pair(0, 1), Pair(2, 3), Pair(4, 5)};
  const std::vector<ContactSet> sets = ThreeAgainstOne(sites, pairs, HandModel{}, 0.01, options);
  ASSERT_FALSE(sets.empty());
  for (const ContactSet& set : sets) {
    EXPECT_EQ(set.size, 4);
    EXPECT_EQ(set.family, CandidateFamily::kThreeAgainstOne);
    EXPECT_EQ(set.site, (std::array<int, 5>{0, 2, 4, 6, -1}));
  }
  // With m 15 mm off the centroid there is none.
  std::vector<ContactSite> far = sites;
  far[6].p_OC.z() = 0.015;
  EXPECT_TRUE(ThreeAgainstOne(far, pairs, HandModel{}, 0.01, options).empty());
}

TEST(ContactSetsTest, TwoBalancedPairsSumToFourFingers) {
  const std::vector<ContactSite> sites = SlabSites();
  ProposalOptions options;
  options.fingers = 4;
  const std::vector<ContactSet> pairs{Pair(0, 1), Pair(2, 3)};
  const std::vector<ContactSet> sets = CombineSets(sites, pairs, pairs, HandModel{}, options);
  ASSERT_EQ(sets.size(), 1u);  // the sum of a pair with itself shares sites: not a set
  EXPECT_EQ(sets[0].site, (std::array<int, 5>{0, 1, 2, 3, -1}));
  EXPECT_EQ(sets[0].family, CandidateFamily::kPairOfPairs);
  // A hand too wide for the pairs' spacing (40 mm apart) gets none.
  HandModel wide;
  wide.min_spacing = 0.05;
  EXPECT_TRUE(CombineSets(sites, pairs, pairs, wide, options).empty());
}

}  // namespace
}  // namespace grasp::planner
