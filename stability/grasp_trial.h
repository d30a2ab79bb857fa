#pragma once
/// @file
/// Trials of one grasp in a physics engine (Bullet 3.24, double precision; issue 15, engine
/// chosen by bench/engine_concavity.cc): does the object stay held when it is disturbed?
///
/// The object is a free rigid body of uniform density with the mesh as a concave collision
/// shape (btGImpactMeshShape). Each fingertip is a free sphere of the hand's radius, driven
/// by a compliant servo (its orientation held by the finger): the spring of the seed's model, K (the contact's k_C along
/// nhat_C, d1_C, d2_C, or its K_C), whose rest position is set so that at the planned
/// contact it pushes with the planned force f_C (preload), plus critical damping. The servos'
/// rest positions are fixed in the world: the hand holds still. Friction is μ in Bullet's
/// Coulomb model, or none (μ = 0). A trial first settles the grasp without gravity
/// (settle_time), then applies one perturbation and watches the object for hold_time:
///   - gravity along +x, -x, +y, -y, +z or -z (of O), the object's weight m g;
///   - random trials (seeded): a small offset of the object's pose, then a wrench impulse;
/// it succeeds when the object's pose stays within max_translation and max_rotation of the
/// settled pose for the whole hold_time.
///
/// Frames: everything in O, the mesh's frame, which is also the world frame at the start.
/// Units: m, kg, s, N, rad unless a name says otherwise.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "geometry/triangle_mesh.h"
#include "stability/contact.h"

namespace grasp::stability {

/// The object of a trial: a closed, outward-oriented triangle mesh (m, in O) of uniform
/// density, and its mass (kg). Its centre of mass and inertia are the mesh's
/// (geometry::CalcMassProperties()) at that density.
struct TrialObject {
  geometry::TriangleMesh mesh;
  double mass{0.1};
};

struct TrialOptions {
  double tip_radius{0.010};  ///< m: each fingertip's sphere; its centre is p_OC + r nhat_C.
  /// kg, each fingertip body; default min(0.02, 0.1 × the object's mass). The seed's springs
  /// are massless: a tip as heavy as the object (a 10 g spoon, a 20 g tip) is far from the
  /// model, and Bullet's solver settles such mass ratios poorly (the pilot's lightest
  /// objects: 48 % of frictional grasps settled with 20 g tips, 95 % with 5 g; issue 15).
  std::optional<double> tip_mass;
  std::optional<double> mu;  ///< Coulomb friction; nullopt: frictionless (Bullet's μ = 0).
  double gravity{9.81};      ///< m/s², the gravity trials' acceleration.
  /// s; default min(1 ms, 0.25 / ω), ω = sqrt(λ_max(K) / tip mass) the stiffest servo's
  /// frequency (the step must resolve it; over 0.5 / ω is refused).
  std::optional<double> timestep;
  double settle_time{0.5};   ///< s, without gravity, before each perturbation
  double hold_time{2.0};     ///< s the pose is watched after the perturbation
  double max_translation{0.005};  ///< m: success bound on the centre of mass's displacement
  double max_rotation{0.0872664626};  ///< rad (5°): success bound on the rotation
  bool gravity_trials{true};  ///< the six gravity directions
  int random_trials{4};       ///< pose offset + wrench impulse, seeded
  std::uint64_t seed{1};
  /// The random trials' sizes, from the object's weight m g and radius of gyration ρ
  /// (sqrt(tr I / 2m)): a linear impulse of m g impulse_time along a random direction, an
  /// angular one of m g impulse_time ρ about another; a pose offset with a translation of
  /// offset_fraction ρ along a random direction and a rotation of offset_angle about one.
  double impulse_time{0.01};       ///< s
  double offset_fraction{0.02};    ///< of ρ
  double offset_angle{0.0174533};  ///< rad (1°)
  /// m, placement error (0: none): in each trial every fingertip is placed off its planned
  /// contact by a seeded Gaussian offset in the contact's tangent plane, σ along each of its
  /// two axes (d1_C, nhat_C × d1_C), its servo unchanged otherwise (the same preload force,
  /// the same stiffness): the hand aims at the plan and misses by that much. Each trial draws
  /// its own offsets, so the fraction held estimates the grasp's robustness to them (the
  /// error the robust metrics model; Dex-Net's σ is 5 mm).
  double placement_sigma{0};
};

/// One trial's outcome.
struct TrialOutcome {
  std::string perturbation;  ///< "gravity +x", ..., "random 0", "random 1", ...
  bool success{false};
  double max_translation{0};  ///< m, the largest centre-of-mass displacement from the settled pose
  double max_rotation{0};     ///< rad, the largest rotation from it
};

struct GraspTrialResult {
  std::vector<TrialOutcome> trials;
  int successes{0};
  /// How far the settle phase moved the object from the planned pose: the centre of mass
  /// (m) and the rotation (rad). Large values mean the planned state was not an equilibrium
  /// in the engine (contact model, preload).
  double settle_translation{0};
  double settle_rotation{0};
  double seconds{0};  ///< wall time of all trials
  double tip_mass{0};  ///< kg, as used (TrialOptions::tip_mass or its default)
  double timestep{0};  ///< s, as used
};

/// Runs the trials of one grasp.
/// @param object    the object (m, in O; kg).
/// @param contacts  the planned contacts in O (ValidateContacts()): points, normals, forces
///                  f_C on the object (N) and stiffness (k_C or K_C, N/m).
/// @throws std::invalid_argument naming the field for a bad object, contact or option.
GraspTrialResult RunGraspTrials(const TrialObject& object, const std::vector<Contact>& contacts,
                                const TrialOptions& options = {});

}  // namespace grasp::stability
