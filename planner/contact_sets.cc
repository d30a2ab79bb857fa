#include "planner/contact_sets.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "geometry/point_grid.h"
#include "geometry/radix_sort.h"
#include "geometry/surface_query.h"

namespace grasp::planner {
namespace {

/// Site indices of each line a voxel holds are capped at this many per proposal size,
/// so that a voxel every line crosses (a sphere's centre) costs C(cap, size) sets at most.
int LinesPerVoxelCap(int size) {
  switch (size) {
    case 2: return 96;
    case 3: return 40;
    case 4: return 22;
    default: return 15;
  }
}

/// A deterministic shuffle (Fisher–Yates on std::mt19937_64's raw output, which the
/// standard fixes, unlike its distributions).
template <typename T>
void SeededShuffle(std::vector<T>* items, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  for (std::size_t i = items->size(); i > 1; --i) std::swap((*items)[i - 1], (*items)[rng() % i]);
}

/// The sets' site indices packed into one integer each, whose order is the sets' order
/// (lexicographic on `site`): `size` fields of `bits` bits, the first the most significant,
/// each holding site + 1. Empty unless every set has one size and family, its unused entries
/// are -1 and the fields fit in 64 bits.
std::vector<std::uint64_t> PackedSites(const std::vector<ContactSet>& sets, int* bits) {
  std::vector<std::uint64_t> keys;
  if (sets.empty()) return keys;
  const ContactSet& first = sets.front();
  int largest = 0;
  for (const ContactSet& set : sets) {
    if (set.size != first.size || set.family != first.family || set.size < 1 || set.size > 5) return keys;
    for (int i = 0; i < 5; ++i) {
      if (i >= set.size ? set.site[i] != -1 : set.site[i] < 0) return keys;
      largest = std::max(largest, set.site[i]);
    }
  }
  *bits = geometry::BitsFor(static_cast<std::uint64_t>(largest) + 1);
  if (*bits * first.size > 64) return keys;
  keys.resize(sets.size());
  for (std::size_t k = 0; k < sets.size(); ++k) {
    std::uint64_t key = 0;
    for (int i = 0; i < first.size; ++i) key = (key << *bits) | static_cast<std::uint64_t>(sets[k].site[i] + 1);
    keys[k] = key;
  }
  return keys;
}

}  // namespace

// Sets of one size and family (every caller's list) are sorted as packed integers by a radix
// sort: a comparison sort of a 16k mesh's 61 000 sets took 3.2 ms of the generate stage's
// serial 10. Both paths give the same sets in the same order (the packed order is the sets').
void SortUniqueShuffle(std::vector<ContactSet>* sets, long max_sets, std::uint64_t seed) {
  int bits = 0;
  std::vector<std::uint64_t> keys = PackedSites(*sets, &bits);
  if (keys.empty()) {
    std::sort(sets->begin(), sets->end());
    sets->erase(std::unique(sets->begin(), sets->end()), sets->end());
    SeededShuffle(sets, seed);
    if (static_cast<long>(sets->size()) > max_sets) sets->resize(max_sets);
    return;
  }
  const ContactSet like = sets->front();
  geometry::RadixSortBy(&keys, bits * like.size, [](std::uint64_t key) { return key; });
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  SeededShuffle(&keys, seed);
  if (static_cast<long>(keys.size()) > max_sets) keys.resize(max_sets);
  sets->resize(keys.size());
  const std::uint64_t field = (std::uint64_t{1} << bits) - 1;
  for (std::size_t k = 0; k < keys.size(); ++k) {
    ContactSet& set = (*sets)[k];
    set = like;
    for (int i = like.size - 1; i >= 0; --i, keys[k] >>= bits) set.site[i] = static_cast<int>(keys[k] & field) - 1;
  }
}

namespace {

/// The lists joined in order into one allocation, stopping before the first list that
/// starts at or past `limit` sets (so the last one joined may overshoot it).
std::vector<ContactSet> JoinUpTo(const std::vector<std::vector<ContactSet>>& lists, long limit) {
  std::size_t total = 0, count = 0;
  while (count < lists.size() && static_cast<long>(total) < limit) total += lists[count++].size();
  std::vector<ContactSet> joined;
  joined.reserve(total);
  for (std::size_t k = 0; k < count; ++k) joined.insert(joined.end(), lists[k].begin(), lists[k].end());
  return joined;
}

/// The fingertip centre at each site (m, in O), index-aligned: computed once per site, not
/// once per set that uses it.
std::vector<Eigen::Vector3d> FingertipCentres(const std::vector<ContactSite>& sites, const HandModel& hand) {
  std::vector<Eigen::Vector3d> centre(sites.size());
  for (std::size_t i = 0; i < sites.size(); ++i) centre[i] = hand.FingertipCentre(sites[i].p_OC, sites[i].nhat_C);
  return centre;
}

/// The span and spacing limits between fingertip centres.
bool CentresCompatible(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const HandModel& hand) {
  const double d = (a - b).norm();
  return d >= hand.min_tip_spacing() && d <= hand.max_span;
}

/// Whether unit normals can nearly balance with positive weights (within `loose` rad).
bool NormalsMayBalance(const std::vector<const Eigen::Vector3d*>& n, double loose) {
  switch (n.size()) {
    case 2:
      return n[0]->dot(*n[1]) <= -std::cos(loose);
    case 3: {
      if (std::abs(n[0]->dot(n[1]->cross(*n[2]))) > std::sin(loose)) return false;
      const Eigen::Vector3d m = n[0]->cross(*n[1]) + n[1]->cross(*n[2]) + n[2]->cross(*n[0]);
      return n[0]->cross(*n[1]).dot(m) > 0 && n[1]->cross(*n[2]).dot(m) > 0 && n[2]->cross(*n[0]).dot(m) > 0;
    }
    default: {
      // No open hemisphere holds all normals: test the hemispheres about each normal and
      // about their mean (a necessary condition; BalanceForces() decides).
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (const auto* v : n) mean += *v;
      if (mean.norm() > 0.5 * static_cast<double>(n.size())) return false;
      for (const auto* v : n) {
        bool opposed = false;
        for (const auto* w : n) opposed = opposed || v->dot(*w) < 0;
        if (!opposed) return false;
      }
      return true;
    }
  }
}

/// Two sites on one normal line, facing apart: the chord lies along both normals.
bool OnOneLine(const ContactSite& a, const ContactSite& b, double loose) {
  const Eigen::Vector3d u = (a.p_OC - b.p_OC).normalized();
  const double c = std::cos(loose);
  return u.dot(a.nhat_C) >= c && -u.dot(b.nhat_C) >= c;
}

}  // namespace

NormalLineGrid::NormalLineGrid(const std::vector<ContactSite>& sites, double voxel) {
  Eigen::AlignedBox3d box;
  for (const ContactSite& s : sites)
    if (s.usable()) box.extend(s.p_OC);
  if (box.isEmpty()) return;
  box.min().array() -= voxel;
  box.max().array() += voxel;
  const Eigen::Vector3d extent = box.max() - box.min();
  const Eigen::Vector3i dims = (extent / voxel).array().ceil().cast<int>().max(1);
  // Every (voxel, site) visit, in site order, then sorted by voxel, stably (a std::map of
  // vectors was about 0.7 ms of serial time for 1 000 sites): each voxel's sites in
  // increasing order, once each.
  struct Visit {
    std::uint64_t key;
    int site;
  };
  std::vector<Visit> visits;
  for (int i = 0; i < static_cast<int>(sites.size()); ++i) {
    const ContactSite& s = sites[i];
    if (!s.usable()) continue;
    // The parameter range of p + t n inside the box (slab method); p is inside it.
    double t0 = -1e300, t1 = 1e300;
    for (int k = 0; k < 3; ++k) {
      if (std::abs(s.nhat_C[k]) < 1e-12) continue;
      double a = (box.min()[k] - s.p_OC[k]) / s.nhat_C[k];
      double b = (box.max()[k] - s.p_OC[k]) / s.nhat_C[k];
      if (a > b) std::swap(a, b);
      t0 = std::max(t0, a);
      t1 = std::min(t1, b);
    }
    std::uint64_t last = ~std::uint64_t{0};
    for (double t = t0; t <= t1; t += 0.5 * voxel) {
      const Eigen::Vector3d q = s.p_OC + t * s.nhat_C - box.min();
      const Eigen::Vector3i ijk = (q / voxel).array().floor().cast<int>().max(0).min(dims.array() - 1);
      const std::uint64_t key =
          (static_cast<std::uint64_t>(ijk[0]) * static_cast<std::uint64_t>(dims[1]) + static_cast<std::uint64_t>(ijk[1])) *
              static_cast<std::uint64_t>(dims[2]) +
          static_cast<std::uint64_t>(ijk[2]);
      if (key == last) continue;
      last = key;
      visits.push_back({key, i});
    }
  }
  const std::uint64_t voxels =
      static_cast<std::uint64_t>(dims[0]) * static_cast<std::uint64_t>(dims[1]) * static_cast<std::uint64_t>(dims[2]);
  geometry::RadixSortBy(&visits, geometry::BitsFor(voxels - 1), [](const Visit& v) { return v.key; });
  for (std::size_t k = 0; k < visits.size(); ++k) {
    if (k == 0 || visits[k].key != visits[k - 1].key) {
      starts_.push_back(lines_.size());
    } else if (visits[k].site == visits[k - 1].site) {
      continue;  // the line came back into this voxel
    }
    lines_.push_back(visits[k].site);
  }
  starts_.push_back(lines_.size());
}

std::vector<std::vector<int>> NormalLineGrid::Cells(int min_lines) const {
  std::vector<std::vector<int>> out;
  for (std::size_t c = 0; c + 1 < starts_.size(); ++c) {
    if (starts_[c + 1] - starts_[c] >= static_cast<std::size_t>(std::max(min_lines, 0)))
      out.emplace_back(lines_.begin() + static_cast<long>(starts_[c]), lines_.begin() + static_cast<long>(starts_[c + 1]));
  }
  return out;
}

std::vector<ContactSet> ProposeConcurrentSets(const std::vector<ContactSite>& sites, const NormalLineGrid& grid,
                                              const HandModel& hand, const ProposalOptions& options) {
  const int size = options.fingers;
  std::vector<std::vector<int>> cells = grid.Cells(size);
  SeededShuffle(&cells, options.seed);
  std::vector<ContactSet> sets;
  if (cells.empty()) return sets;
  const long per_cell = std::max<long>(32, 4 * options.max_proposals / static_cast<long>(cells.size()));
  const long total_limit = 2 * options.max_proposals;
  const std::vector<Eigen::Vector3d> centre = FingertipCentres(sites, hand);

  // Cells are independent: each fills its own list, in parallel, and the lists are joined
  // in cell order, so the result does not depend on the thread count.
  std::vector<std::vector<ContactSet>> per_cell_sets(cells.size());
#pragma omp parallel for schedule(dynamic, 4)
  for (std::size_t c = 0; c < cells.size(); ++c) {
    if (options.deadline.Cancelled()) continue;
    const std::vector<int>& all_lines = cells[c];
    std::vector<ContactSet>& sets = per_cell_sets[c];
    // Cap the lines of a crowded voxel by an even stride through them.
    std::vector<int> lines;
    const int cap = LinesPerVoxelCap(size);
    const int m_all = static_cast<int>(all_lines.size());
    if (m_all <= cap) {
      lines = all_lines;
    } else {
      for (int k = 0; k < cap; ++k) lines.push_back(all_lines[static_cast<long>(k) * m_all / cap]);
    }
    const int m = static_cast<int>(lines.size());
    long in_cell = 0;
    std::array<int, 5> pick{};
    std::vector<const Eigen::Vector3d*> normals;
    // Depth-first over increasing index tuples, pruning on the span and spacing.
    auto recurse = [&](auto&& self, int depth, int from) -> void {
      if (in_cell >= per_cell) return;
      if (depth == size) {
        normals.clear();
        for (int k = 0; k < size; ++k) normals.push_back(&sites[pick[k]].nhat_C);
        if (!NormalsMayBalance(normals, options.proposal_tilt)) return;
        if (size == 2 && !OnOneLine(sites[pick[0]], sites[pick[1]], options.proposal_tilt)) return;
        ContactSet set;
        std::copy(pick.begin(), pick.begin() + size, set.site.begin());
        set.size = size;
        set.family = size == 2 ? CandidateFamily::kAntipodal : CandidateFamily::kConcurrent;
        sets.push_back(set);
        ++in_cell;
        return;
      }
      for (int j = from; j < m; ++j) {
        const int s = lines[j];
        bool ok = true;
        for (int k = 0; k < depth && ok; ++k) ok = CentresCompatible(centre[pick[k]], centre[s], hand);
        if (!ok) continue;
        pick[depth] = s;
        self(self, depth + 1, j + 1);
      }
    };
    recurse(recurse, 0, 0);
  }
  if (options.deadline.Cancelled()) return {};  // (the plan ends: nothing to sort)
  // One allocation (growing it cell by cell copied and faulted in fresh pages several times).
  sets = JoinUpTo(per_cell_sets, total_limit);
  SortUniqueShuffle(&sets, options.max_proposals, options.seed + 1);
  return sets;
}

std::vector<ContactSet> CombineSets(const std::vector<ContactSite>& sites, const std::vector<ContactSet>& first,
                                    const std::vector<ContactSet>& second, const HandModel& hand,
                                    const ProposalOptions& options) {
  std::vector<ContactSet> sets;
  if (first.empty() || second.empty()) return sets;
  const bool same = &first == &second;
  const CandidateFamily family =
      second.front().size == 2 ? CandidateFamily::kPairOfPairs : CandidateFamily::kPairAndTriple;
  const std::vector<Eigen::Vector3d> centre = FingertipCentres(sites, hand);
  auto try_combine = [&](const ContactSet& a, const ContactSet& b) {
    if (a.size + b.size != options.fingers) return;
    ContactSet set;
    set.size = 0;
    for (int i = 0; i < a.size; ++i) set.site[set.size++] = a.site[i];
    for (int j = 0; j < b.size; ++j) {
      for (int i = 0; i < a.size; ++i) {
        if (a.site[i] == b.site[j]) return;
        if (!CentresCompatible(centre[a.site[i]], centre[b.site[j]], hand)) return;
      }
      set.site[set.size++] = b.site[j];
    }
    // Insertion sort of the used entries (bounded by the array, for the compiler's sake).
    for (int i = 1; i < std::min(set.size, 5); ++i)
      for (int k = i; k > 0 && set.site[k - 1] > set.site[k]; --k) std::swap(set.site[k - 1], set.site[k]);
    set.family = family;
    sets.push_back(set);
  };
  const long all_pairs = static_cast<long>(first.size()) * static_cast<long>(second.size());
  const long tries = 4 * options.max_proposals;
  if (all_pairs <= tries) {
    for (std::size_t i = 0; i < first.size() && !options.deadline.Cancelled(); ++i)
      for (std::size_t j = same ? i + 1 : 0; j < second.size(); ++j) try_combine(first[i], second[j]);
  } else {
    std::mt19937_64 rng(options.seed + 2);
    for (long t = 0; t < tries; ++t) {
      if (t % 65536 == 0 && options.deadline.Cancelled()) break;
      const std::size_t i = rng() % first.size(), j = rng() % second.size();
      if (!(same && i == j)) try_combine(first[i], second[j]);
    }
  }
  if (options.deadline.Cancelled()) return {};
  SortUniqueShuffle(&sets, options.max_proposals, options.seed + 3);
  return sets;
}

namespace {

/// The usable site nearest a point among those facing a direction (within a loose tilt),
/// within a search radius: the far contact of the "fingers against one" families.
class FacingSiteFinder {
 public:
  FacingSiteFinder(const std::vector<ContactSite>& sites, double search_radius, double cos_loose)
      : sites_(sites),
        radius_(search_radius),
        cos_loose_(cos_loose),
        points_(UsablePoints(sites, &usable_)),
        grid_(points_, search_radius) {}

  /// The site index, or -1.
  int Nearest(const Eigen::Vector3d& point, const Eigen::Vector3d& facing) const {
    int best = -1;
    double best_d2 = 1e300;
    grid_.ForEachWithin(point, radius_, [&](int k, double d2) {
      const int s = usable_[k];
      if (d2 < best_d2 && sites_[s].nhat_C.dot(facing) >= cos_loose_) {
        best = s;
        best_d2 = d2;
      }
    });
    return best;
  }

 private:
  static Eigen::MatrixX3d UsablePoints(const std::vector<ContactSite>& sites, std::vector<int>* usable) {
    for (int i = 0; i < static_cast<int>(sites.size()); ++i)
      if (sites[i].usable()) usable->push_back(i);
    Eigen::MatrixX3d points(usable->size(), 3);
    for (std::size_t k = 0; k < usable->size(); ++k) points.row(k) = sites[(*usable)[k]].p_OC.transpose();
    return points;
  }

  const std::vector<ContactSite>& sites_;
  double radius_, cos_loose_;
  std::vector<int> usable_;
  Eigen::MatrixX3d points_;  // the grid refers to it
  geometry::PointGrid grid_;
};

/// Each balanced pair in both orientations: (near, far).
std::vector<std::array<int, 2>> OrientedPairs(const std::vector<ContactSet>& pairs) {
  std::vector<std::array<int, 2>> oriented;
  for (const ContactSet& p : pairs) {
    oriented.push_back({p.site[0], p.site[1]});
    oriented.push_back({p.site[1], p.site[0]});
  }
  return oriented;
}

}  // namespace

std::vector<ContactSet> MergeParallelPairs(const std::vector<ContactSite>& sites,
                                           const std::vector<ContactSet>& pairs, const HandModel& hand,
                                           double search_radius, const ProposalOptions& options) {
  std::vector<ContactSet> sets;
  const double cos_loose = std::cos(options.proposal_tilt);
  const FacingSiteFinder far_site(sites, search_radius, cos_loose);
  const std::vector<Eigen::Vector3d> centre = FingertipCentres(sites, hand);
  const long limit = 2 * options.max_proposals;
  const std::vector<std::array<int, 2>> oriented = OrientedPairs(pairs);
  // Each first pair fills its own list, in parallel (all pairs against all: 60 ms of serial
  // time on a box, whose flat faces give hundreds of pairs), and the lists are joined in
  // order up to the limit, so the result does not depend on the thread count.
  std::vector<std::vector<ContactSet>> per_pair(oriented.size());
#pragma omp parallel for schedule(dynamic, 8)
  for (std::size_t i = 0; i < oriented.size(); ++i) {
    std::vector<ContactSet>& found = per_pair[i];
    const auto [a1, b1] = oriented[i];
    for (std::size_t j = i + 1; j < oriented.size(); ++j) {
      const auto [a2, b2] = oriented[j];
      if (a1 == a2 || b1 == b2 || a1 == b2 || a2 == b1) continue;
      if (sites[a1].nhat_C.dot(sites[a2].nhat_C) < cos_loose) continue;
      if (!CentresCompatible(centre[a1], centre[a2], hand)) continue;
      const int best = far_site.Nearest(0.5 * (sites[b1].p_OC + sites[b2].p_OC), sites[b1].nhat_C);
      if (best < 0 || best == a1 || best == a2) continue;
      if (!CentresCompatible(centre[best], centre[a1], hand) || !CentresCompatible(centre[best], centre[a2], hand))
        continue;
      ContactSet set;
      set.site = {std::min(a1, a2), std::max(a1, a2), best, -1, -1};
      for (int k = 2; k > 0 && set.site[k - 1] > set.site[k]; --k) std::swap(set.site[k - 1], set.site[k]);
      set.size = 3;
      set.family = CandidateFamily::kTwoAgainstOne;
      found.push_back(set);
    }
  }
  sets = JoinUpTo(per_pair, limit);
  SortUniqueShuffle(&sets, options.max_proposals, options.seed + 4);
  return sets;
}

std::vector<ContactSet> ThreeAgainstOne(const std::vector<ContactSite>& sites, const std::vector<ContactSet>& pairs,
                                        const HandModel& hand, double search_radius, const ProposalOptions& options) {
  std::vector<ContactSet> sets;
  const double cos_loose = std::cos(options.proposal_tilt);
  const FacingSiteFinder far_site(sites, search_radius, cos_loose);
  const std::vector<Eigen::Vector3d> centre = FingertipCentres(sites, hand);
  // The near sites of three pairs on nearly parallel lines, within a hand's reach of each
  // other, press against one far site.
  const std::vector<std::array<int, 2>> oriented = OrientedPairs(pairs);
  Eigen::MatrixX3d near(oriented.size(), 3);
  for (std::size_t k = 0; k < oriented.size(); ++k) near.row(k) = sites[oriented[k][0]].p_OC.transpose();
  const double reach = 3 * hand.min_tip_spacing();
  const geometry::PointGrid near_grid(near, reach);
  std::mt19937_64 rng(options.seed + 5);
  const long limit = 2 * options.max_proposals;
  constexpr int kTriplesPerPair = 6;
  for (std::size_t i = 0; i < oriented.size() && static_cast<long>(sets.size()) < limit; ++i) {
    // (plain ints: a lambda may not capture structured bindings before C++20)
    const int a1 = oriented[i][0], b1 = oriented[i][1];
    std::vector<int> neighbours;  // later pairs on a parallel near side, compatible with a1
    near_grid.ForEachWithin(sites[a1].p_OC, reach, [&](int k, double) {
      if (k <= static_cast<int>(i)) return;
      const auto [a, b] = oriented[k];
      if (a == a1 || a == b1 || b == a1 || b == b1) return;
      if (sites[a].nhat_C.dot(sites[a1].nhat_C) < cos_loose) return;
      if (CentresCompatible(centre[a], centre[a1], hand)) neighbours.push_back(k);
    });
    std::sort(neighbours.begin(), neighbours.end());
    if (neighbours.size() < 2) continue;
    std::uniform_int_distribution<std::size_t> pick(0, neighbours.size() - 1);
    for (int t = 0; t < kTriplesPerPair; ++t) {
      std::size_t j = pick(rng), l = pick(rng);
      if (j == l) continue;
      const auto [a2, b2] = oriented[neighbours[j]];
      const auto [a3, b3] = oriented[neighbours[l]];
      if (a2 == a3 || a2 == b3 || b2 == a3 || b2 == b3) continue;
      if (!CentresCompatible(centre[a2], centre[a3], hand)) continue;
      const int best = far_site.Nearest((sites[b1].p_OC + sites[b2].p_OC + sites[b3].p_OC) / 3, sites[b1].nhat_C);
      if (best < 0 || best == a1 || best == a2 || best == a3) continue;
      if (!CentresCompatible(centre[best], centre[a1], hand) || !CentresCompatible(centre[best], centre[a2], hand) ||
          !CentresCompatible(centre[best], centre[a3], hand))
        continue;
      ContactSet set;
      set.site = {a1, a2, a3, best, -1};
      std::sort(set.site.begin(), set.site.begin() + 4);
      set.size = 4;
      set.family = CandidateFamily::kThreeAgainstOne;
      sets.push_back(set);
    }
  }
  SortUniqueShuffle(&sets, options.max_proposals, options.seed + 6);
  return sets;
}

const char* ToString(FingerConflict conflict) {
  switch (conflict) {
    case FingerConflict::kFits: return "fits";
    case FingerConflict::kSpanExceeded: return "hand_span_exceeded";
    case FingerConflict::kTooClose: return "fingertips_too_close";
    case FingerConflict::kFingersCollide: return "fingers_collide";
  }
  return "unknown";
}

FingerConflict CheckFingers(const std::vector<Eigen::Vector3d>& c_O, const std::vector<Eigen::Vector3d>& approach,
                            const HandModel& hand) {
  const std::size_t n = c_O.size();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const double d = (c_O[i] - c_O[j]).norm();
      if (d > hand.max_span) return FingerConflict::kSpanExceeded;
      if (d < hand.min_tip_spacing()) return FingerConflict::kTooClose;
    }
  if (hand.link_length <= 0) return FingerConflict::kFits;  // tips only; spacing ≥ 2r keeps them apart
  std::vector<Eigen::Vector3d> end(n);
  for (std::size_t i = 0; i < n; ++i) end[i] = c_O[i] + hand.link_length * approach[i];
  const double r = hand.tip_radius, rho = hand.finger_link_radius();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      if (i == j) continue;
      // Tip i against link j, and (once per pair) link i against link j.
      const Eigen::Vector3d q = geometry::ClosestPointOnSegment(c_O[i], c_O[j], end[j]);
      if ((q - c_O[i]).norm() < r + rho) return FingerConflict::kFingersCollide;
      if (i < j && SegmentDistance(c_O[i], end[i], c_O[j], end[j]) < 2 * rho) return FingerConflict::kFingersCollide;
    }
  return FingerConflict::kFits;
}

double SegmentDistance(const Eigen::Vector3d& a0, const Eigen::Vector3d& a1, const Eigen::Vector3d& b0,
                       const Eigen::Vector3d& b1) {
  // Ericson, Real-Time Collision Detection §5.1.9.
  const Eigen::Vector3d d1 = a1 - a0, d2 = b1 - b0, r = a0 - b0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0, t = 0;
  if (a <= 1e-300 && e <= 1e-300) return r.norm();
  if (a <= 1e-300) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= 1e-300) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > 1e-300 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return ((a0 + s * d1) - (b0 + t * d2)).norm();
}

}  // namespace grasp::planner
