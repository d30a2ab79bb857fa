#include "stability/grasp_trial.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <memory>
#include <random>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "geometry/mesh_validation.h"
#include "stability/bullet_world.h"

namespace grasp::stability {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

btVector3 ToBt(const Vector3d& v) { return {v.x(), v.y(), v.z()}; }
Vector3d ToEigen(const btVector3& v) { return {v.x(), v.y(), v.z()}; }
btMatrix3x3 ToBtBasis(const Matrix3d& R) {
  return {R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2)};
}
Matrix3d ToEigen(const btMatrix3x3& R) {
  Matrix3d m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = R[i][j];
  return m;
}

[[noreturn]] void Fail(const std::string& what) { throw std::invalid_argument("grasp trial: " + what); }

/// A fingertip's servo: the force on the tip is K (rest - x) - D v.
struct Servo {
  Vector3d start;  // the tip's centre at the planned contact (m)
  Vector3d rest;   // the spring's rest position, fixed in the world (m)
  Matrix3d K;      // N/m
  Matrix3d D;      // N s/m: critical damping of the tip's mass on K
};

/// What every trial of the grasp shares: the object's body frame and shape, the servos.
struct Prepared {
  double mass{0};
  Vector3d principal_inertia;  // kg m², about the centre, along the columns of R
  Matrix3d R;                  // the body frame's axes in O (principal axes)
  Vector3d centre;             // the body frame's origin in O: the centre of mass
  double gyration_radius{0};   // ρ = sqrt(tr I / 2m) (m)
  std::unique_ptr<bullet::Mesh> object_shape;  // in the body frame
  std::unique_ptr<btSphereShape> tip_shape;
  std::vector<Servo> servos;
  double tip_mass{0};  // kg, resolved from the options
  double timestep{0};  // s, resolved from the options
};

/// The rotation angle (rad) of R, in [0, π].
double Angle(const Matrix3d& R) { return Eigen::AngleAxisd(R).angle(); }

Vector3d RandomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> normal;
  for (;;) {
    const Vector3d v(normal(rng), normal(rng), normal(rng));
    if (v.norm() > 1e-9) return v.normalized();
  }
}

/// One perturbation of a trial, applied after the settle phase.
struct Perturbation {
  std::string name;
  Vector3d gravity{Vector3d::Zero()};     // m/s², on the object only
  Vector3d offset{Vector3d::Zero()};      // m, the centre's displacement
  Vector3d offset_rotation{Vector3d::Zero()};  // rad, axis × angle about the centre
  Vector3d impulse{Vector3d::Zero()};     // N s, at the centre
  Vector3d angular_impulse{Vector3d::Zero()};  // N m s
  std::vector<Vector3d> placement;  // m, each fingertip's placement error (empty: none)
};

/// One trial in a world of its own (Bullet's only globals are statistics counters).
TrialOutcome RunTrial(Prepared& p, const TrialOptions& o, const Perturbation& perturbation, double* settle_translation,
                      double* settle_rotation) {
  bullet::World bullet_world(btVector3(0, 0, 0));
  btDiscreteDynamicsWorld& world = bullet_world.world;
  const double mu = o.mu.value_or(0.0);

  btRigidBody::btRigidBodyConstructionInfo object_info(p.mass, nullptr, p.object_shape->shape.get(),
                                                       ToBt(p.principal_inertia));
  object_info.m_startWorldTransform = btTransform(ToBtBasis(p.R), ToBt(p.centre));
  object_info.m_friction = mu;
  object_info.m_rollingFriction = 0;
  object_info.m_spinningFriction = 0;
  object_info.m_restitution = 0;
  btRigidBody object(object_info);
  object.setActivationState(DISABLE_DEACTIVATION);
  world.addRigidBody(&object);

  btVector3 tip_inertia;
  p.tip_shape->calculateLocalInertia(p.tip_mass, tip_inertia);
  std::vector<std::unique_ptr<btRigidBody>> tips;
  // The servos as placed: the planned ones, each moved by its placement error if any.
  std::vector<Servo> servos = p.servos;
  for (std::size_t i = 0; i < perturbation.placement.size(); ++i) {
    servos[i].start += perturbation.placement[i];
    servos[i].rest += perturbation.placement[i];
  }
  for (const Servo& s : servos) {
    btRigidBody::btRigidBodyConstructionInfo info(p.tip_mass, nullptr, p.tip_shape.get(), tip_inertia);
    info.m_startWorldTransform = btTransform(btQuaternion::getIdentity(), ToBt(s.start));
    info.m_friction = 1.0;  // Bullet's combined friction is the product: μ × 1
    info.m_rollingFriction = 0;
    info.m_spinningFriction = 0;
    info.m_restitution = 0;
    tips.push_back(std::make_unique<btRigidBody>(info));
    tips.back()->setFlags(tips.back()->getFlags() | BT_DISABLE_WORLD_GRAVITY);
    // The finger holds the tip's orientation: a free sphere would roll under a tangential
    // force and pass none of it on, where the seed's rolling contact has the object roll on a
    // fingertip that keeps its orientation.
    tips.back()->setAngularFactor(btVector3(0, 0, 0));
    tips.back()->setActivationState(DISABLE_DEACTIVATION);
    world.addRigidBody(tips.back().get());
  }

  auto step = [&] {
    for (std::size_t i = 0; i < tips.size(); ++i) {
      const Servo& s = servos[i];
      const Vector3d x = ToEigen(tips[i]->getCenterOfMassPosition());
      const Vector3d v = ToEigen(tips[i]->getLinearVelocity());
      tips[i]->applyCentralForce(ToBt(Vector3d(s.K * (s.rest - x) - s.D * v)));
    }
    world.stepSimulation(p.timestep, 1, p.timestep);
  };
  const int settle_steps = static_cast<int>(std::lround(o.settle_time / p.timestep));
  const int hold_steps = static_cast<int>(std::lround(o.hold_time / p.timestep));
  for (int k = 0; k < settle_steps; ++k) step();

  const btTransform settled = object.getWorldTransform();
  const Vector3d c_settled = ToEigen(settled.getOrigin());
  const Matrix3d R_settled = ToEigen(settled.getBasis());
  if (settle_translation) *settle_translation = (c_settled - p.centre).norm();
  if (settle_rotation) *settle_rotation = Angle(R_settled * p.R.transpose());

  // The perturbation: a pose offset about the centre, impulses, gravity on the object.
  if (perturbation.offset.norm() > 0 || perturbation.offset_rotation.norm() > 0) {
    Matrix3d dR = Matrix3d::Identity();
    if (perturbation.offset_rotation.norm() > 0)
      dR = Eigen::AngleAxisd(perturbation.offset_rotation.norm(), perturbation.offset_rotation.normalized())
               .toRotationMatrix();
    object.setWorldTransform(btTransform(ToBtBasis(dR * R_settled), ToBt(Vector3d(c_settled + perturbation.offset))));
  }
  object.applyCentralImpulse(ToBt(perturbation.impulse));
  object.applyTorqueImpulse(ToBt(perturbation.angular_impulse));
  world.setGravity(ToBt(perturbation.gravity));  // the tips ignore it (BT_DISABLE_WORLD_GRAVITY)

  TrialOutcome out;
  out.perturbation = perturbation.name;
  out.success = true;
  for (int k = 0; k < hold_steps; ++k) {
    step();
    const btTransform& X = object.getWorldTransform();
    const double dt = (ToEigen(X.getOrigin()) - c_settled).norm();
    const double dr = Angle(ToEigen(X.getBasis()) * R_settled.transpose());
    out.max_translation = std::max(out.max_translation, dt);
    out.max_rotation = std::max(out.max_rotation, dr);
    if (!(dt <= o.max_translation && dr <= o.max_rotation)) {
      out.success = false;  // the maxima are those at the step it failed
      break;
    }
  }
  for (auto& tip : tips) world.removeRigidBody(tip.get());
  world.removeRigidBody(&object);
  return out;
}

void Validate(const TrialObject& object, const std::vector<Contact>& contacts, const TrialOptions& o) {
  auto positive = [](double v, const char* name) {
    if (!(v > 0) || !std::isfinite(v)) {
      std::ostringstream msg;
      msg << "options." << name << " = " << v << ": must be > 0 and finite";
      Fail(msg.str());
    }
  };
  positive(o.tip_radius, "tip_radius");
  if (o.tip_mass) positive(*o.tip_mass, "tip_mass");
  if (o.timestep) positive(*o.timestep, "timestep");
  positive(o.hold_time, "hold_time");
  positive(o.max_translation, "max_translation");
  positive(o.max_rotation, "max_rotation");
  positive(o.gravity, "gravity");
  if (!(o.settle_time >= 0) || !std::isfinite(o.settle_time)) Fail("options.settle_time must be >= 0 and finite");
  if (o.mu && !(*o.mu >= 0 && std::isfinite(*o.mu))) Fail("options.mu must be >= 0 and finite");
  if (o.random_trials < 0) Fail("options.random_trials must be >= 0");
  if (!(o.impulse_time >= 0 && o.offset_fraction >= 0 && o.offset_angle >= 0))
    Fail("options.impulse_time, offset_fraction and offset_angle must be >= 0");
  if (!(o.placement_sigma >= 0) || !std::isfinite(o.placement_sigma)) {
    std::ostringstream msg;
    msg << "options.placement_sigma = " << o.placement_sigma << ": must be >= 0 m and finite";
    Fail(msg.str());
  }
  if (!(object.mass > 0) || !std::isfinite(object.mass)) Fail("object.mass must be > 0 kg and finite");
  const geometry::TriangleMesh& mesh = object.mesh;
  if (mesh.F.rows() == 0 || !mesh.V.allFinite()) Fail("object.mesh: no faces, or a non-finite vertex");
  if (mesh.F.minCoeff() < 0 || mesh.F.maxCoeff() >= mesh.V.rows()) Fail("object.mesh.F: a vertex index is out of range");
  ValidateContacts(contacts);
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    if (!contacts[i].K_C && !(contacts[i].k_C.minCoeff() > 0)) {
      std::ostringstream msg;
      msg << "contacts[" << i << "].stiffness: each must be > 0 N/m for the trial's servo";
      Fail(msg.str());
    }
  }
}

}  // namespace

GraspTrialResult RunGraspTrials(const TrialObject& object, const std::vector<Contact>& contacts,
                                const TrialOptions& o) {
  Validate(object, contacts, o);
  const auto t0 = std::chrono::steady_clock::now();
  const geometry::MassProperties props = geometry::CalcMassProperties(object.mesh);
  if (!(props.volume > 0)) {
    std::ostringstream msg;
    msg << "object: mesh volume " << props.volume << " m^3: must be > 0 (a closed, outward-oriented mesh)";
    Fail(msg.str());
  }
  const Eigen::MatrixX3d& V = object.mesh.V;
  const Eigen::MatrixX3i& F = object.mesh.F;

  Prepared p;
  p.mass = object.mass;
  const double density = object.mass / props.volume;
  const Eigen::SelfAdjointEigenSolver<Matrix3d> principal(density * props.inertia_per_density);
  p.R = principal.eigenvectors();
  if (p.R.determinant() < 0) p.R.col(2) = -p.R.col(2);
  p.principal_inertia = principal.eigenvalues();
  p.centre = props.centroid;
  p.gyration_radius = std::sqrt(p.principal_inertia.sum() / (2.0 * p.mass));
  // The mesh in the body frame: x_B = Rᵀ (x_O - centre), row-wise.
  const Eigen::MatrixX3d V_B = (V.rowwise() - p.centre.transpose()) * p.R;
  p.object_shape = std::make_unique<bullet::Mesh>(V_B, F);
  p.tip_shape = std::make_unique<btSphereShape>(o.tip_radius);

  p.tip_mass = o.tip_mass.value_or(std::min(0.02, 0.1 * p.mass));
  double omega_max = 0;  // rad/s, the stiffest servo's frequency
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const Contact& c = contacts[i];
    Servo s;
    // The spring in O from the seed's frame Σ_f (ToSeedContact(): k_C's springs or K_C, symmetrised).
    const SeedContact seed = ToSeedContact(c, Vector3d::Zero());
    Matrix3d R_f;
    R_f << seed.r_x, seed.r_y, seed.r_z;
    s.K = R_f * seed.K * R_f.transpose();
    const Eigen::SelfAdjointEigenSolver<Matrix3d> modes(s.K);
    const double omega = std::sqrt(modes.eigenvalues().maxCoeff() / p.tip_mass);
    if (o.timestep && omega * *o.timestep > 0.5) {
      std::ostringstream msg;
      msg << "contacts[" << i << "]: the servo's frequency " << omega << " rad/s times options.timestep "
          << *o.timestep << " s is over 0.5: lower the timestep or raise options.tip_mass";
      Fail(msg.str());
    }
    omega_max = std::max(omega_max, omega);
    s.D = 2.0 * std::sqrt(p.tip_mass) * modes.operatorSqrt();
    s.start = c.p_OC + o.tip_radius * c.nhat_C;
    s.rest = s.start + s.K.ldlt().solve(c.f_C);  // K (rest - start) = f_C: the planned preload
    p.servos.push_back(s);
  }

  p.timestep = o.timestep.value_or(std::min(1e-3, 0.25 / omega_max));

  std::vector<Perturbation> perturbations;
  if (o.gravity_trials) {
    const char* names[] = {"gravity +x", "gravity -x", "gravity +y", "gravity -y", "gravity +z", "gravity -z"};
    for (int k = 0; k < 6; ++k) {
      Perturbation g;
      g.name = names[k];
      g.gravity[k / 2] = (k % 2 == 0 ? 1.0 : -1.0) * o.gravity;
      perturbations.push_back(g);
    }
  }
  const double J = p.mass * o.gravity * o.impulse_time;
  for (int k = 0; k < o.random_trials; ++k) {
    std::seed_seq seq{o.seed, static_cast<std::uint64_t>(k)};
    std::mt19937_64 rng(seq);
    Perturbation r;
    r.name = "random " + std::to_string(k);
    r.offset = o.offset_fraction * p.gyration_radius * RandomUnit(rng);
    r.offset_rotation = o.offset_angle * RandomUnit(rng);
    r.impulse = J * RandomUnit(rng);
    r.angular_impulse = J * p.gyration_radius * RandomUnit(rng);
    perturbations.push_back(r);
  }

  // Placement error: per trial, per contact, σ (g1 d1 + g2 n × d1), from a stream of its own
  // (the trial's index and a tag), so the other perturbations are those without it.
  if (o.placement_sigma > 0) {
    constexpr std::uint64_t kPlacementStream = 0x706c616365;  // "place"
    std::vector<std::pair<Vector3d, Vector3d>> tangents;  // each contact's (d1, n × d1), once
    for (const Contact& c : contacts) {
      const Vector3d d1 = (c.d1_C - c.d1_C.dot(c.nhat_C) * c.nhat_C).normalized();
      tangents.emplace_back(d1, c.nhat_C.cross(d1));
    }
    for (std::size_t k = 0; k < perturbations.size(); ++k) {
      std::seed_seq seq{o.seed, static_cast<std::uint64_t>(k), kPlacementStream};
      std::mt19937_64 rng(seq);
      std::normal_distribution<double> normal(0.0, o.placement_sigma);
      for (const auto& [t1, t2] : tangents) {
        const double g1 = normal(rng), g2 = normal(rng);
        perturbations[k].placement.push_back(g1 * t1 + g2 * t2);
      }
    }
  }

  GraspTrialResult result;
  for (std::size_t k = 0; k < perturbations.size(); ++k) {
    result.trials.push_back(RunTrial(p, o, perturbations[k], k == 0 ? &result.settle_translation : nullptr,
                                     k == 0 ? &result.settle_rotation : nullptr));
    if (result.trials.back().success) ++result.successes;
  }
  result.tip_mass = p.tip_mass;
  result.timestep = p.timestep;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace grasp::stability
