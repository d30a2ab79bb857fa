// Stability evaluation against its baselines: a bare 6×6 symmetric eigen solve of one fixed
// matrix, and the eigenvalues-only solve of the very matrix each ranking value solves.
// Run: build/bench/stability_benchmark --benchmark_repetitions=5 --benchmark_report_aggregates_only
#include <benchmark/benchmark.h>

#include <Eigen/Eigenvalues>
#include <random>

#include "stability/grasp_analysis.h"
#include "stability/grasp_quality.h"
#include "stability/grasp_stiffness.h"
#include "stability/modal_analysis.h"
#include "tests/stability/random_grasps.h"

namespace {

using grasp::stability::Contact;
using grasp::stability::Matrix6d;

std::vector<Contact> Grasp(int n) {
  std::mt19937_64 rng(1000 + n);
  grasp::stability::testing::RandomGraspOptions o;
  o.contacts = n;
  return grasp::stability::testing::RandomEquilibriumGrasp(rng, o);
}

// Baseline: Eigen's SelfAdjointEigenSolver on a 6×6 stiffness, eigenvectors included.
void BM_BareEigenSolve6x6(benchmark::State& state) {
  const Matrix6d H = grasp::stability::CalcFrictionlessStiffness(Grasp(5), Eigen::Vector3d::Zero());
  Eigen::SelfAdjointEigenSolver<Matrix6d> solver;
  for (auto _ : state) {
    benchmark::DoNotOptimize(solver.compute(H));
  }
}
BENCHMARK(BM_BareEigenSolve6x6);

// Baseline: the same solve, eigenvalues only.
void BM_BareEigenvalues6x6(benchmark::State& state) {
  const Matrix6d H = grasp::stability::CalcFrictionlessStiffness(Grasp(5), Eigen::Vector3d::Zero());
  Eigen::SelfAdjointEigenSolver<Matrix6d> solver;
  for (auto _ : state) {
    benchmark::DoNotOptimize(solver.compute(H, Eigen::EigenvaluesOnly));
  }
}
BENCHMARK(BM_BareEigenvalues6x6);

// Baseline per grasp: the eigenvalues-only solve of the very matrix the ranking value solves,
// H_L = D H D (D = diag(1, 1, 1, 1/L, 1/L, 1/L)). The QR iterations a solve takes depend on
// the matrix, so this is the fair baseline for the contact count in the argument.
void BM_RankedEigenvalues6x6(benchmark::State& state) {
  const auto contacts = Grasp(static_cast<int>(state.range(0)));
  const Eigen::Vector3d p_ref = Eigen::Vector3d::Zero();
  const double L = grasp::stability::CalcCharacteristicLength(contacts, p_ref);
  const Matrix6d H = grasp::stability::CalcFrictionlessStiffness(contacts, p_ref);
  const grasp::stability::Vector6d d = grasp::stability::LengthScale(L);
  const Matrix6d H_L = d.asDiagonal() * (0.5 * (H + H.transpose())) * d.asDiagonal();
  Eigen::SelfAdjointEigenSolver<Matrix6d> solver;
  for (auto _ : state) {
    benchmark::DoNotOptimize(solver.compute(H_L, Eigen::EigenvaluesOnly));
  }
}
BENCHMARK(BM_RankedEigenvalues6x6)->Arg(3)->Arg(5);

// H^s (Eqs. 16–20) from the contacts, then the ranking value λ_min(H_L): the planner's key.
void BM_FrictionlessRankingValue(benchmark::State& state) {
  const auto contacts = Grasp(static_cast<int>(state.range(0)));
  const Eigen::Vector3d p_ref = Eigen::Vector3d::Zero();
  const double L = grasp::stability::CalcCharacteristicLength(contacts, p_ref);
  for (auto _ : state) {
    const Matrix6d H = grasp::stability::CalcFrictionlessStiffness(contacts, p_ref);
    benchmark::DoNotOptimize(grasp::stability::CalcRankingValue(H, L, std::nullopt));
  }
}
BENCHMARK(BM_FrictionlessRankingValue)->Arg(3)->Arg(5);

/// A grasp of n contacts whose springs are coupled (K from a random finger Jacobian), and
/// the weight of the object on it (one contact of an (n + 1)-contact grasp made the load).
std::pair<std::vector<Contact>, grasp::stability::ExternalLoad> CoupledLoadedGrasp(int n) {
  std::mt19937_64 rng(2000 + n);
  grasp::stability::testing::RandomGraspOptions o;
  o.contacts = n + 1;
  o.coupling = grasp::stability::testing::Coupling::kJacobian;
  auto contacts = grasp::stability::testing::RandomEquilibriumGrasp(rng, o);
  const grasp::stability::ExternalLoad load{contacts.back().f_C, contacts.back().p_OC};
  contacts.pop_back();
  return {contacts, load};
}

// The ranking value with coupled fingertip stiffness K_C (2×2 sliding blocks) and the load
// term: what the planner evaluates for a URDF hand with --mass (issue 13).
void BM_FrictionlessRankingValueCoupledWithLoad(benchmark::State& state) {
  const auto [contacts, load] = CoupledLoadedGrasp(static_cast<int>(state.range(0)));
  const Eigen::Vector3d p_ref = Eigen::Vector3d::Zero();
  const double L = grasp::stability::CalcCharacteristicLength(contacts, p_ref);
  for (auto _ : state) {
    const Matrix6d H = grasp::stability::CalcFrictionlessStiffness(contacts, p_ref, load);
    benchmark::DoNotOptimize(grasp::stability::CalcRankingValue(H, L, std::nullopt));
  }
}
BENCHMARK(BM_FrictionlessRankingValueCoupledWithLoad)->Arg(3)->Arg(5);

// H^s with the full eigen-analysis (eigenvectors, weakest mode, definiteness).
void BM_FrictionlessModes(benchmark::State& state) {
  const auto contacts = Grasp(static_cast<int>(state.range(0)));
  const Eigen::Vector3d p_ref = Eigen::Vector3d::Zero();
  const double L = grasp::stability::CalcCharacteristicLength(contacts, p_ref);
  for (auto _ : state) {
    const Matrix6d H = grasp::stability::CalcFrictionlessStiffness(contacts, p_ref);
    benchmark::DoNotOptimize(grasp::stability::AnalyzeModes(H, L, std::nullopt));
  }
}
BENCHMARK(BM_FrictionlessModes)->Arg(3)->Arg(5);

// Everything grasp-stability reports except the grip-force scan: both models, slip, modes.
void BM_AnalyzeGraspWithoutGripForce(benchmark::State& state) {
  const auto contacts = Grasp(static_cast<int>(state.range(0)));
  grasp::stability::GraspAnalysisOptions options;
  options.analyze_grip_force = false;
  for (auto _ : state) {
    benchmark::DoNotOptimize(grasp::stability::AnalyzeGrasp(contacts, Eigen::Vector3d::Zero(), options));
  }
}
BENCHMARK(BM_AnalyzeGraspWithoutGripForce)->Arg(3)->Arg(5);

// The grip-force range and optimum of one model (the force-scale scan).
void BM_GripForceScan(benchmark::State& state) {
  const auto contacts = Grasp(static_cast<int>(state.range(0)));
  const auto H = grasp::stability::MakeFrictionlessStiffness(contacts, Eigen::Vector3d::Zero());
  const double L = grasp::stability::CalcCharacteristicLength(contacts, Eigen::Vector3d::Zero());
  for (auto _ : state) {
    benchmark::DoNotOptimize(grasp::stability::AnalyzeForceScale(H, L, std::nullopt));
  }
}
BENCHMARK(BM_GripForceScan)->Arg(3)->Arg(5);

// The Ferrari-Canny epsilon (mu 0.5, 4-sided pyramids): the candidate ranking key the planner does not use,
// compared with BM_FrictionlessRankingValue (issue 15: epsilon predicts holding best; what would it cost per
// candidate?). Its exact hull enumerates C(4n, 6) facets: 924 for 3 contacts, 8008 for 4, 38 760 for 5.
void BM_FerrariCannyEpsilon(benchmark::State& state) {
  const auto contacts = Grasp(static_cast<int>(state.range(0)));
  const double L = grasp::stability::CalcCharacteristicLength(contacts, Eigen::Vector3d::Zero());
  for (auto _ : state) {
    benchmark::DoNotOptimize(grasp::stability::CalcFerrariCanny(contacts, Eigen::Vector3d::Zero(), 0.5, L));
  }
}
BENCHMARK(BM_FerrariCannyEpsilon)->Arg(3)->Arg(4)->Arg(5);
BENCHMARK(BM_FrictionlessRankingValue)->Arg(4);

}  // namespace

BENCHMARK_MAIN();
