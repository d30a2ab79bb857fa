#include "planner/hand_proposals.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
#include <set>

#include "planner/force_balance.h"

namespace grasp::planner::internal {
namespace {

constexpr double kApproachStep = 0.02;  // m
constexpr int kApproachHalvings = 5;
constexpr double kBackOff = 0.001;  // m
/// A fingertip's candidate at a posture sample: the usable site whose tip centre (a pad's:
/// the contact) lies nearest the line from the tip along the direction it presses, counting
/// kAlongWeight of the distance along it, at most kMaxScore (m), and that faces it within
/// acos(kFacingCos).
constexpr double kMaxScore = 0.05;
constexpr double kAlongWeight = 0.25;
const double kFacingCos = std::cos(60.0 * M_PI / 180.0);
const double kPadFacingCos = std::cos(20.0 * M_PI / 180.0);
/// A reach that ends with a contact off the finger's surface slides that tip this many times,
/// each to a site within kSlideRadius (m) facing within acos(kSlideCos) of its old one.
constexpr int kSlides = 2;
/// A combination whose forces tilt by up to kRefinableTilt times the allowed tilt moves its
/// most tilted tip, up to kBalanceSteps times, each to the site within kBalanceRadius (m),
/// facing within acos(kSlideCos) of its old one, that balances best.
constexpr double kRefinableTilt = 3.0;
constexpr int kBalanceSteps = 5;
constexpr double kBalanceRadius = 0.012;
constexpr double kSlideRadius = 0.015;
const double kSlideCos = std::cos(30.0 * M_PI / 180.0);

/// Unit directions spread evenly over the sphere (the Fibonacci lattice).
std::vector<Eigen::Vector3d> FibonacciSphere(int n) {
  std::vector<Eigen::Vector3d> out;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / n, r = std::sqrt(1.0 - z * z), phi = golden * i;
    out.emplace_back(r * std::cos(phi), r * std::sin(phi), z);
  }
  return out;
}

/// What one palm pose at one depth gave: a set (sites ascending, the finger at each) and the
/// posture that reached it, or the step that failed.
struct PalmResult {
  enum class Outcome { kBlocked, kNoTarget, kNotBalanced, kUnreachable, kCollides, kSet } outcome{Outcome::kBlocked};
  ContactSet set;
  ReachStart start;
};

/// The direction a fingertip presses in (unit, in O) toward `centre` (m, in O): a pad's face
/// normal; for a sphere with a contact cone, toward the centre from the sphere's centre c when
/// that lies within 0.9 of the cone's half angle, else the cone's axis turned toward it by 0.9
/// of the half angle; a sphere without a cone, toward the centre.
Eigen::Vector3d PressingDirection(const Finger& f, const Eigen::Isometry3d& X_OL, const Eigen::Vector3d& c,
                                  const Eigen::Vector3d& centre) {
  if (f.kind == TipKind::kPad) return (X_OL.linear() * f.n_L).normalized();
  const Eigen::Vector3d u = (centre - c).normalized();
  if (f.cone_cos <= -1) return u;
  const Eigen::Vector3d axis = (X_OL.linear() * f.cone_axis_L).normalized();
  const double limit = 0.9 * std::acos(f.cone_cos), angle = std::acos(std::clamp(axis.dot(u), -1.0, 1.0));
  if (angle <= limit) return u;
  const Eigen::Vector3d k = axis.cross(u);
  if (k.norm() < 1e-12) return axis;
  return Eigen::AngleAxisd(limit, k.normalized()) * axis;
}

class PalmPoses {
 public:
  /// A finger's posture sample: the variables, and its tip link's pose in B there.
  struct TipSample {
    Eigen::VectorXd x;
    Eigen::Isometry3d X_BL{Eigen::Isometry3d::Identity()};
  };
  PalmPoses(const PlacementContext& ctx, const PosingContext& posing)
      : ctx_(ctx), posing_(posing), hand_(posing.hand) {
    for (std::size_t i = 0; i < ctx.sites.size(); ++i)
      if (ctx.sites[i].usable()) {
        usable_.push_back(static_cast<int>(i));
        radius_ = std::max(radius_, (ctx.sites[i].p_OC - posing.p_ref).norm());
      }
    allowed_tilt_ = ctx.mu && *ctx.mu > 0 ? std::atan(*ctx.mu) : 3 * ctx.max_tilt;
    std::vector<Eigen::Isometry3d> X_BL;
    hand_.LinkPoses(hand_.preshape, &X_BL);
    for (std::size_t l = 0; l < hand_.links.size(); ++l)
      hand_reach_ = std::max(hand_reach_, X_BL[l].translation().norm());
    hand_reach_ += 0.05;  // the links' own size, generously
    // The variables the pre-grasp opens, and the fingers' other variables (a spread, a scissor,
    // a thumb's opposition): the hand's shapes set those at the preshape, then all at their
    // lower, then all at their upper limits (where that differs from the preshape).
    std::vector<char> opens(static_cast<std::size_t>(hand_.num_variables()), 0);
    for (const auto& [k, value] : hand_.open) opens[static_cast<std::size_t>(k)] = 1;
    std::vector<int> spread;
    for (const Finger& f : hand_.fingers) {
      std::vector<int>& vars = finger_variables_.emplace_back();
      for (int j : f.joints) {
        const int k = hand_.joints[j].variable;
        if (k < 0) continue;
        if (opens[static_cast<std::size_t>(k)])
          vars.push_back(k);
        else if (std::find(spread.begin(), spread.end(), k) == spread.end())
          spread.push_back(k);
      }
    }
    std::vector<Eigen::VectorXd> shapes{hand_.preshape};
    if (!spread.empty())
      for (const bool upper : {false, true}) {
        Eigen::VectorXd x = hand_.preshape;
        for (int k : spread) {
          const HandVariable& v = hand_.variables[static_cast<std::size_t>(k)];
          const double limit = upper ? v.upper : v.lower;
          if (std::isfinite(limit)) x[k] = limit;
        }
        if (x != hand_.preshape) shapes.push_back(x);
      }
    for (const Eigen::VectorXd& x_pre : shapes) shapes_.push_back(MakeShape(x_pre, opens));
  }

  bool empty() const { return usable_.size() < hand_.fingers.size(); }

  /// The principal axes of the usable sites about p_ref (columns, the longest last).
  Eigen::Matrix3d PrincipalAxes() const {
    Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
    for (int i : usable_) {
      const Eigen::Vector3d e = ctx_.sites[i].p_OC - posing_.p_ref;
      C += e * e.transpose();
    }
    return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(C).eigenvectors();
  }

  /// How many hand shapes the palm poses take (1 to 3).
  int num_shapes() const { return static_cast<int>(shapes_.size()); }

  /// The palm approaching along d (unit, in O) rolled by `roll` (rad) about it, in hand shape
  /// `shape_index`, at each of kHandDepths depths: one result per depth.
  std::array<PalmResult, kHandDepths> Try(const Eigen::Vector3d& d, double roll, int shape_index) const {
    std::array<PalmResult, kHandDepths> out;
    const Shape& shape = shapes_[static_cast<std::size_t>(shape_index)];
    const Eigen::Vector3d approach_B = hand_.X_BP.linear() * hand_.approach_P;
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(roll, d) * Eigen::Quaterniond::FromTwoVectors(approach_B, d).toRotationMatrix();
    // The palm at stand-off s: the preshape's tips' centroid at p_ref - s d.
    auto palm_at = [&](double s) {
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.linear() = R;
      X.translation() = posing_.p_ref - s * d - R * shape.tip_centroid_B;
      return X;
    };
    // Backed out from p_ref along the approach until the hand in posture x clears the object:
    // the stand-off, or nothing when it never does (the table in the way, most often).
    // The posing's collision check without contacts, and without the self-collision (of a fixed
    // posture; the reached posture's check repeats it).
    auto hits = [&](double s, const Eigen::VectorXd& x) {
      return HandCollides(posing_, {}, {}, palm_at(s), x, /*touching=*/false, /*check_self=*/false);
    };
    auto backed_out = [&](const Eigen::VectorXd& x) -> std::optional<double> {
      auto clear = [&](double s) { return !hits(s, x); };
      // Backing out along -d does not lift a hand that is in the table unless -d points up.
      const bool lifts = ctx_.hand.table && -d.dot(ctx_.hand.table->nhat) > 0;
      double s_hit = 0, s_clear = 0;
      for (std::optional<CandidateRejection> hit; (hit = hits(s_clear, x)); s_clear += kApproachStep) {
        if (s_clear > 2 * radius_ + hand_reach_ || (*hit == CandidateRejection::kHandBelowTable && !lifts))
          return std::nullopt;
        s_hit = s_clear;
      }
      if (s_clear > 0)
        for (int k = 0; k < kApproachHalvings; ++k) {
          const double mid = 0.5 * (s_clear + s_hit);
          (clear(mid) ? s_clear : s_hit) = mid;
        }
      return s_clear + kBackOff;
    };
    // Where the open hand clears (how the pre-grasp comes in), where the preshape does, and
    // half as far out as that (the reach pulls a palm that is too deep back out).
    const std::optional<double> s_open = backed_out(shape.x_open), s_pre = backed_out(shape.x_pre);
    static_assert(kHandDepths == 3);
    if (s_open) out[0] = AtDepth(palm_at(*s_open), shape);
    if (s_pre) {
      out[1] = AtDepth(palm_at(*s_pre), shape);
      out[2] = AtDepth(palm_at(0.5 * *s_pre), shape);
    }
    return out;
  }

 private:
  /// A hand shape: the preshape x_pre (the preshape with its spread set), the open hand from
  /// it, the tips' centroid, and each finger's posture samples: the variables of its joints
  /// that the pre-grasp opens, at x_pre, open, half open, and a third, two thirds and all of
  /// the way to closed at their limits (the other variables at x_pre).
  struct Shape {
    Eigen::VectorXd x_pre, x_open;
    Eigen::Vector3d tip_centroid_B{Eigen::Vector3d::Zero()};
    std::vector<std::vector<TipSample>> samples;  ///< per finger.
  };
  Shape MakeShape(const Eigen::VectorXd& x_pre, const std::vector<char>& opens) const {
    Shape shape;
    shape.x_pre = x_pre;
    std::vector<Eigen::Isometry3d> X_BL;
    hand_.LinkPoses(x_pre, &X_BL);
    for (const Finger& f : hand_.fingers) shape.tip_centroid_B += X_BL[f.tip_link] * f.p_LT;
    shape.tip_centroid_B /= static_cast<double>(hand_.fingers.size());
    Eigen::VectorXd x_open = x_pre;
    for (const auto& [k, value] : hand_.open) x_open[k] = value;
    shape.x_open = hand_.Clamp(x_open);
    for (const Finger& f : hand_.fingers) {
      Eigen::VectorXd closed = x_pre;
      for (int j : f.joints) {
        const int k = hand_.joints[j].variable;
        if (k < 0 || !opens[static_cast<std::size_t>(k)]) continue;
        const HandVariable& v = hand_.variables[static_cast<std::size_t>(k)];
        closed[k] = x_pre[k] >= shape.x_open[k] ? v.upper : v.lower;
      }
      std::vector<TipSample>& samples = shape.samples.emplace_back();
      auto add = [&](const Eigen::VectorXd& x) {
        TipSample& t = samples.emplace_back();
        t.x = x;
        hand_.LinkPoses(x, &X_BL);
        t.X_BL = X_BL[f.tip_link];
      };
      add(x_pre);
      add(shape.x_open);
      add(0.5 * (x_pre + shape.x_open));
      for (int k = 1; k <= 3; ++k) add(x_pre + k / 3.0 * (closed - x_pre));
    }
    return shape;
  }

  /// The hand in `shape` with its root at X_OB: each finger's sites from its posture samples,
  /// the combination whose forces balance best (moved toward balance when it tilts too much),
  /// the reach onto it (with slides) and the checks.
  PalmResult AtDepth(const Eigen::Isometry3d& X_OB, const Shape& shape) const {
    PalmResult out;
    const std::size_t n = hand_.fingers.size();
    // Per finger and posture sample, the site its pressing line meets (the site's tip centre
    // nearest the line from the tip along the direction it presses, facing it); each finger's
    // distinct sites are its candidates.
    struct Candidate {
      int site;
      int sample;
    };
    std::vector<std::vector<Candidate>> candidates(n);
    const Eigen::Vector3d grasp_centre = X_OB * shape.tip_centroid_B;
    for (std::size_t fi = 0; fi < n; ++fi) {
      const Finger& f = hand_.fingers[fi];
      const double rho = f.kind == TipKind::kSphere ? f.radius : 0.0;
      for (std::size_t m = 0; m < shape.samples[fi].size(); ++m) {
        const TipSample& sample = shape.samples[fi][m];
        const Eigen::Isometry3d X_OL = X_OB * sample.X_BL;
        const Eigen::Vector3d c = X_OL * f.p_LT;
        const Eigen::Vector3d a = PressingDirection(f, X_OL, c, grasp_centre);
        const Eigen::Matrix3d R_LO = X_OL.linear().transpose();
        const double facing_cos = f.kind == TipKind::kPad ? kPadFacingCos : kFacingCos;
        int best = -1;
        double best_score = kMaxScore;
        for (int i : usable_) {
          const ContactSite& site = ctx_.sites[i];
          if (site.nhat_C.dot(a) > -facing_cos) continue;
          const Eigen::Vector3d w = site.p_OC + rho * site.nhat_C - c;
          const double t = w.dot(a);
          const double score = (w - t * a).norm() + kAlongWeight * std::abs(t);
          // A sphere must touch with its collision surface (Finger::OnSurface) at this posture.
          if (score < best_score &&
              (f.kind == TipKind::kPad || f.OnSurface(f.p_LT - f.radius * (R_LO * site.nhat_C)))) {
            best_score = score;
            best = i;
          }
        }
        if (best < 0) continue;
        bool known = false;
        for (const Candidate& k : candidates[fi]) known = known || k.site == best;
        if (!known) candidates[fi].push_back({best, static_cast<int>(m)});
      }
      if (candidates[fi].empty()) {
        out.outcome = PalmResult::Outcome::kNoTarget;
        return out;
      }
    }
    // The combination of candidates (distinct sites) whose pressing forces balance with the
    // least tilt (BalanceForces()).
    std::vector<std::size_t> pick(n, 0), best_pick;
    double best_tilt = kRefinableTilt * allowed_tilt_;
    std::vector<Eigen::Vector3d> p(n), nhat(n);
    const std::optional<stability::Vector6d> load = ctx_.LoadWrench();
    for (;;) {
      bool distinct = true;
      for (std::size_t fi = 0; fi < n && distinct; ++fi) {
        const int s = candidates[fi][pick[fi]].site;
        for (std::size_t fj = 0; fj < fi && distinct; ++fj)
          if (candidates[fj][pick[fj]].site == s) distinct = false;
        p[fi] = ctx_.sites[s].p_OC;
        nhat[fi] = ctx_.sites[s].nhat_C;
      }
      if (distinct) {
        const auto balanced = BalanceForces(p, nhat, ctx_.p_ref, ctx_.L, ctx_.hand.grip_force, ctx_.min_force_share, load);
        if (balanced && balanced->max_tilt <= best_tilt) {
          best_tilt = balanced->max_tilt;
          best_pick = pick;
        }
      }
      std::size_t k = 0;  // the next combination, odometer order
      while (k < n && ++pick[k] == candidates[k].size()) pick[k++] = 0;
      if (k == n) break;
    }
    if (best_pick.empty()) {
      out.outcome = PalmResult::Outcome::kNotBalanced;
      return out;
    }
    std::vector<int> site_of(n);
    for (std::size_t fi = 0; fi < n; ++fi) site_of[fi] = candidates[fi][best_pick[fi]].site;
    // The forces of the sites site_of (one per finger) as BalanceForces() balances them.
    auto balance_sites = [&]() {
      for (std::size_t fi = 0; fi < n; ++fi) {
        p[fi] = ctx_.sites[site_of[fi]].p_OC;
        nhat[fi] = ctx_.sites[site_of[fi]].nhat_C;
      }
      return BalanceForces(p, nhat, ctx_.p_ref, ctx_.L, ctx_.hand.grip_force, ctx_.min_force_share, load);
    };
    // A combination that tilts too much moves its most tilted tip to the neighbouring site
    // that balances best, while that lowers the tilt.
    for (int step = 0; best_tilt > allowed_tilt_; ++step) {
      if (step == kBalanceSteps) {
        out.outcome = PalmResult::Outcome::kNotBalanced;
        return out;
      }
      const auto balanced = balance_sites();
      if (!balanced) {  // cannot happen: the sites balanced when they were taken
        out.outcome = PalmResult::Outcome::kNotBalanced;
        return out;
      }
      const std::size_t worst = static_cast<std::size_t>(
          std::max_element(balanced->tilt.begin(), balanced->tilt.end()) - balanced->tilt.begin());
      const Finger& f = hand_.fingers[worst];
      const TipSample& sample = shape.samples[worst][static_cast<std::size_t>(candidates[worst][best_pick[worst]].sample)];
      const Eigen::Matrix3d R_LO = (X_OB * sample.X_BL).linear().transpose();
      const ContactSite& old = ctx_.sites[site_of[worst]];
      int best = -1;
      ForEachNear(old, kBalanceRadius, [&](int i, const ContactSite& site) {
        if (std::find(site_of.begin(), site_of.end(), i) != site_of.end() ||
            (f.kind == TipKind::kSphere && !f.OnSurface(f.p_LT - f.radius * (R_LO * site.nhat_C))))
          return;
        p[worst] = site.p_OC;
        nhat[worst] = site.nhat_C;
        const auto moved = BalanceForces(p, nhat, ctx_.p_ref, ctx_.L, ctx_.hand.grip_force, ctx_.min_force_share, load);
        if (moved && moved->max_tilt < best_tilt) {
          best_tilt = moved->max_tilt;
          best = i;
        }
      });
      if (best < 0) {
        out.outcome = PalmResult::Outcome::kNotBalanced;
        return out;
      }
      site_of[worst] = best;
    }
    // The start: each finger's variables from its candidate's posture sample.
    Eigen::VectorXd x = shape.x_pre;
    for (std::size_t fi = 0; fi < n; ++fi) {
      const Candidate& k = candidates[fi][best_pick[fi]];
      for (int v : finger_variables_[fi]) x[v] = shape.samples[fi][static_cast<std::size_t>(k.sample)].x[v];
    }
    ReachStart& start = out.start;
    start.X_OB = X_OB;
    start.x = x;
    std::vector<stability::Contact> contacts;
    for (int slide = 0;; ++slide) {
      // The sites ascending, each with its finger.
      std::vector<int> order(n);
      std::iota(order.begin(), order.end(), 0);
      std::sort(order.begin(), order.end(), [&](int a, int b) { return site_of[a] < site_of[b]; });
      contacts.assign(n, {});
      start.finger.clear();
      for (std::size_t i = 0; i < n; ++i) {
        const ContactSite& site = ctx_.sites[site_of[order[i]]];
        out.set.site[i] = site_of[order[i]];
        contacts[i].p_OC = site.p_OC;
        contacts[i].nhat_C = site.nhat_C;
        start.finger.push_back(order[i]);
      }
      if (SolveReach(hand_, contacts, start.finger, &start.X_OB, &start.x)) break;
      // The reach may end with a sphere's contact off its collision surface: such a tip slides
      // to the nearest site its surface touches where the tip now is, and the reach goes on
      // from there, while the forces still balance.
      if (slide == kSlides || !Slide(start, &site_of)) {
        out.outcome = PalmResult::Outcome::kUnreachable;
        return out;
      }
      const auto balanced = balance_sites();
      if (!balanced || balanced->max_tilt > allowed_tilt_) {
        out.outcome = PalmResult::Outcome::kUnreachable;
        return out;
      }
    }
    out.set.size = static_cast<int>(n);
    out.set.family = CandidateFamily::kPalmPose;
    if (HandCollides(posing_, contacts, start.finger, start.X_OB, start.x, /*touching=*/true)) {
      out.outcome = PalmResult::Outcome::kCollides;
      return out;
    }
    out.outcome = PalmResult::Outcome::kSet;
    return out;
  }

  /// At the posture `at` (the reach's last iterate, with its finger per contact in site order
  /// ... site_of per finger), each sphere whose contact lies off its collision surface takes the
  /// usable site within kSlideRadius whose contact its surface would touch there, facing within
  /// 30° of the old one, nearest its tip centre. False when a tip has none, when no tip moved,
  /// or when two tips would take one site.
  bool Slide(const ReachStart& at, std::vector<int>* site_of) const {
    std::vector<Eigen::Isometry3d> X_BL;
    hand_.LinkPoses(at.x, &X_BL);
    bool moved = false;
    for (std::size_t fi = 0; fi < site_of->size(); ++fi) {
      const Finger& f = hand_.fingers[fi];
      if (f.kind != TipKind::kSphere) continue;
      const Eigen::Isometry3d X_OL = at.X_OB * X_BL[f.tip_link];
      const Eigen::Matrix3d R_LO = X_OL.linear().transpose();
      const Eigen::Vector3d c = X_OL * f.p_LT;
      const ContactSite& old = ctx_.sites[(*site_of)[fi]];
      if (f.OnSurface(f.p_LT - f.radius * (R_LO * old.nhat_C))) continue;
      int best = -1;
      double best_distance = kSlideRadius;
      ForEachNear(old, kSlideRadius, [&](int i, const ContactSite& site) {
        if (!f.OnSurface(f.p_LT - f.radius * (R_LO * site.nhat_C))) return;
        const double distance = (site.p_OC + f.radius * site.nhat_C - c).norm();
        if (distance < best_distance) {
          best_distance = distance;
          best = i;
        }
      });
      if (best < 0) return false;
      (*site_of)[fi] = best;
      moved = true;
    }
    for (std::size_t fi = 0; fi < site_of->size(); ++fi)
      for (std::size_t fj = 0; fj < fi; ++fj)
        if ((*site_of)[fi] == (*site_of)[fj]) return false;
    return moved;
  }

  /// Calls visit(index, site) for each usable site within `radius` (m) of `old` whose normal
  /// lies within acos(kSlideCos) of its: where a tip may move to from `old`.
  template <typename Visit>
  void ForEachNear(const ContactSite& old, double radius, Visit&& visit) const {
    for (int i : usable_) {
      const ContactSite& site = ctx_.sites[i];
      if ((site.p_OC - old.p_OC).norm() <= radius && site.nhat_C.dot(old.nhat_C) >= kSlideCos) visit(i, site);
    }
  }

  const PlacementContext& ctx_;
  const PosingContext& posing_;
  const ArticulatedHand& hand_;
  std::vector<int> usable_;
  double radius_{0};
  double hand_reach_{0};
  double allowed_tilt_{0};
  std::vector<Shape> shapes_;
  std::vector<std::vector<int>> finger_variables_;  ///< per finger, the variables its samples move.
};

}  // namespace

HandProposals ProposeFromHand(const PlacementContext& ctx, const PosingContext& posing, const Deadline& deadline) {
  HandProposals out;
  const PalmPoses poses(ctx, posing);
  if (poses.empty()) return out;
  std::vector<Eigen::Vector3d> directions;
  const Eigen::Matrix3d axes = poses.PrincipalAxes();
  for (int k = 2; k >= 0; --k) {  // the longest axis first
    directions.push_back(axes.col(k));
    directions.push_back(-axes.col(k));
  }
  for (const Eigen::Vector3d& d : FibonacciSphere(kHandApproachDirections)) directions.push_back(d);
  const long shapes = poses.num_shapes(), n = static_cast<long>(directions.size()) * kHandRolls * shapes;
  std::vector<std::array<PalmResult, kHandDepths>> results(static_cast<std::size_t>(n));
#pragma omp parallel for schedule(dynamic, 1)
  for (long i = 0; i < n; ++i) {
    if (deadline.Cancelled()) continue;
    const long pose = i / shapes;
    results[static_cast<std::size_t>(i)] = poses.Try(directions[static_cast<std::size_t>(pose / kHandRolls)],
                                                     2 * M_PI * (pose % kHandRolls) / kHandRolls, static_cast<int>(i % shapes));
  }
  if (deadline.Cancelled()) return {};
  std::set<std::array<int, 5>> seen;
  out.counts.shapes = shapes;
  out.counts.palm_poses = n * kHandDepths;
  for (auto& at_depths : results)
    for (PalmResult& r : at_depths) {
      switch (r.outcome) {
        case PalmResult::Outcome::kBlocked: ++out.counts.blocked; continue;
        case PalmResult::Outcome::kNoTarget: ++out.counts.no_target; continue;
        case PalmResult::Outcome::kNotBalanced: ++out.counts.not_balanced; continue;
        case PalmResult::Outcome::kUnreachable: ++out.counts.unreachable; continue;
        case PalmResult::Outcome::kCollides: ++out.counts.collides; continue;
        case PalmResult::Outcome::kSet: break;
      }
      if (!seen.insert(r.set.site).second) continue;
      r.set.start = static_cast<int>(out.starts.size());
      out.sets.push_back(r.set);
      out.starts.push_back(std::move(r.start));
    }
  out.counts.sets = static_cast<long>(out.sets.size());
  return out;
}

}  // namespace grasp::planner::internal
