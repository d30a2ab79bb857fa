#pragma once
/// @file
/// A real, articulated robot hand: the kinematic tree of a URDF (links, joints with their
/// limits, mimic and imposed couplings, efforts), the links' collision bodies, and what a
/// hand file adds (the palm and its approach axis, each finger's tip link and contact
/// geometry, a pre-grasp). Forward kinematics and point Jacobians over the tree, in the
/// root link's frame B (shared/STYLE.md). Loaded by LoadUrdfHand(); immutable after that,
/// so one hand serves any number of plans and threads.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "geometry/collision_shape.h"
#include "planner/hand_model.h"

namespace grasp::planner {

/// The most independent joint variables a hand may have (the reach's matrices are bounded
/// by it; a Shadow hand has 24 joints, 20 independent).
inline constexpr int kMaxHandVariables = 34;

enum class JointType { kFixed, kRevolute, kContinuous, kPrismatic };

/// One URDF joint. The child link's frame is the joint frame moved by q: X_PC(q) = X_PJ ·
/// Rot(axis, q) for a revolute joint, X_PJ · Trans(q axis) for a prismatic one.
struct HandJoint {
  std::string name;
  JointType type{JointType::kFixed};
  int parent{-1};  ///< parent link index.
  int child{-1};   ///< child link index.
  Eigen::Isometry3d X_PJ{Eigen::Isometry3d::Identity()};  ///< joint frame in the parent link's (URDF origin).
  Eigen::Vector3d axis{Eigen::Vector3d::UnitX()};           ///< unit, in the joint frame.
  double lower{0}, upper{0};  ///< limits (rad, or m for prismatic); ±∞ for a continuous joint.
  double effort{0};           ///< effort limit (N·m, or N); 0 when the URDF gives none.
  /// The joint's position follows an independent variable x_k: q = multiplier x_k + offset.
  /// An independent joint has variable = its own index in the variable list, multiplier 1,
  /// offset 0; a URDF mimic joint or a hand file coupling follows another joint's variable;
  /// a fixed joint has variable -1.
  int variable{-1};
  double multiplier{1}, offset{0};
  bool moves() const { return type != JointType::kFixed; }
};

/// A collision body of a link, posed in the link frame L.
struct LinkBody {
  geometry::CollisionShape shape;
  Eigen::Isometry3d X_LS{Eigen::Isometry3d::Identity()};
  std::string source;  ///< the mesh file, or the primitive's kind, for messages.
};

struct HandLink {
  std::string name;
  int parent_joint{-1};  ///< index of the joint whose child it is; -1 for the root.
  std::vector<LinkBody> bodies;
};

/// An independent joint variable: the joint that owns it, and its limits.
struct HandVariable {
  int joint{-1};
  double lower{0}, upper{0};
};

/// How a fingertip touches the object.
enum class TipKind {
  kSphere,  ///< a sphere of `radius` centred at p_LT: its centre sits at contact + radius n̂.
  kPad,     ///< a flat pad: its face, centred at p_LT with outward normal n_L, lies on the contact.
};

struct Finger {
  std::string name;
  int tip_link{-1};
  TipKind kind{TipKind::kSphere};
  Eigen::Vector3d p_LT{Eigen::Vector3d::Zero()};  ///< sphere centre, or pad face centre (m, tip link frame).
  double radius{0};                ///< sphere radius (m); for a pad, the proxy radius the contact sites use.
  double curvature{0};             ///< κ_f (1/m) for the spring model: 1/radius for a sphere, 0 for a flat pad.
  Eigen::Vector3d n_L{Eigen::Vector3d::UnitZ()};  ///< pad: unit outward normal of its face (tip link frame).
  Eigen::Vector3d u_L{Eigen::Vector3d::UnitX()};  ///< pad: unit in-face axis of half_extent[0].
  Eigen::Vector2d half_extent{Eigen::Vector2d::Zero()};  ///< pad: half sizes along u_L and n_L × u_L (m).
  std::vector<int> joints;  ///< the moving joints between the root and the tip link, root first.
  /// Where the contact geometry is the finger's real collision surface: the bodies of the tip
  /// link and the links fixed to it, within kOnSurfaceTolerance. Sampled at load on the
  /// geometry's own parameters (a sphere: directions u from its centre, a kSurfaceRows ×
  /// 2 kSurfaceRows latitude–longitude grid about the tip link's z; a pad: a grid over its face,
  /// kSurfaceRows × kSurfaceRows cells); empty when the geometry is a collision body itself (a
  /// sphere primitive of the same centre and radius), which is on the surface everywhere.
  std::vector<char> on_surface;
  /// A sphere: the cone of directions (from its centre, in L) about cone_axis_L, cone_cos the
  /// cosine of its half angle, inside the sphere's exposed cells: on the surface, and no body of
  /// the tip beyond the sphere's tangent plane there (by more than kOnSurfaceTolerance), so that
  /// a flat face would touch the sphere first. What the reach steers each contact into (the
  /// part of a fingertip that touches); cone_cos = -1: anywhere.
  Eigen::Vector3d cone_axis_L{Eigen::Vector3d::UnitZ()};
  double cone_cos{-1};
  /// Is the contact point p_L (m, in the tip link's frame L; on the sphere, or in the pad's
  /// plane) on the finger's collision surface (the cell of on_surface it falls in)?
  bool OnSurface(const Eigen::Vector3d& p_L) const;
};

/// How far the contact geometry may lie from the finger's collision surface (m) for a contact
/// there to count as the finger's (Finger::on_surface), and how deep the tip link's bodies may
/// reach into the object, measured along the contact's normal (hand_posing.h).
inline constexpr double kOnSurfaceTolerance = 5e-4;
inline constexpr int kSurfaceRows = 64;

/// A hand file's description of the hand on top of its URDF (docs/hands.md). Immutable once
/// LoadUrdfHand() returns it (shared as shared_ptr<const>): every const member is
/// thread-safe, the link shapes included.
class ArticulatedHand {
 public:
  std::string name;
  std::string urdf_path;
  std::vector<HandLink> links;      ///< links[0] is the root.
  std::vector<HandJoint> joints;    ///< parents before children.
  std::vector<HandVariable> variables;
  std::vector<Finger> fingers;
  int palm_link{0};
  /// The palm's approach axis, unit, in the palm link's frame: the way the palm moves toward
  /// the object.
  Eigen::Vector3d approach_P{Eigen::Vector3d::UnitZ()};
  /// The palm link's pose in B; constant (only fixed joints lie between them).
  Eigen::Isometry3d X_BP{Eigen::Isometry3d::Identity()};
  /// Variables of the starting posture of the reach solver (the hand file's `preshape`,
  /// clamped to the limits; by default the middle of each range).
  Eigen::VectorXd preshape;
  /// The open hand the pre-grasp starts from (`pregrasp.open`): (variable, value) pairs;
  /// the variables not named keep their grasp values (a spread, say).
  std::vector<std::pair<int, double>> open;
  /// How far the pre-grasp backs the palm off along its approach (m).
  double retreat{0.05};
  /// Link pairs (a < b) checked against each other: not parent and child (nor joined by fixed
  /// joints to a parent or child), apart in the preshape, and apart in at least half of 512
  /// seeded random postures (MoveIt's rule for coarse collision bodies that always overlap).
  std::vector<std::pair<int, int>> self_collision_pairs;

  /// Each independent variable's servo stiffness (N·m/rad, or N/m for a prismatic joint), from
  /// the hand file's `joint_stiffness`; empty when it gives none (the contacts then keep the
  /// HandModel's three springs).
  Eigen::VectorXd variable_stiffness;
  /// The links' own stiffness in series with the servos (N/m, isotropic; `structure_stiffness`):
  /// a finger with fewer than three joints would otherwise be rigid across them.
  double structure_stiffness{kDefaultStructureStiffness};
  static constexpr double kDefaultStructureStiffness = 1e5;

  int num_variables() const { return static_cast<int>(variables.size()); }
  /// The translational stiffness (N/m, in B, 3×3 symmetric positive definite) of finger `finger`
  /// at point p_B (m, in B; on its tip link) in the posture whose link poses are X_BL (LinkPoses()): K = (J K_q⁻¹ Jᵀ + I / k_s)⁻¹, J the
  /// point's Jacobian over the finger's independent variables (a mimic or coupled joint adds its
  /// column times its multiplier to its leader's), K_q = diag(variable_stiffness), k_s
  /// structure_stiffness. The servos' own geometric term (∂Jᵀ/∂x f under a preload) is left out.
  /// @pre variable_stiffness is set.
  Eigen::Matrix3d FingertipStiffness(int finger, const std::vector<Eigen::Isometry3d>& X_BL,
                                     const Eigen::Vector3d& p_B) const;
  /// Every joint's position from the variables: q_j = multiplier_j x_k + offset_j (0 for a
  /// fixed joint). x: num_variables().
  Eigen::VectorXd JointPositions(const Eigen::VectorXd& x) const;
  /// Every link's pose in B at variables x (X_BL, one per link).
  void LinkPoses(const Eigen::VectorXd& x, std::vector<Eigen::Isometry3d>* X_BL) const;
  /// x clamped into the variables' limits.
  Eigen::VectorXd Clamp(const Eigen::VectorXd& x) const;
  /// Are x within the limits (and every coupled joint's position within its own)? `slack` in
  /// rad or m.
  bool WithinLimits(const Eigen::VectorXd& x, double slack = 1e-9) const;
  /// The rigid body `link` belongs to: the nearest link at or above it whose parent joint
  /// moves (or the root).
  int RigidParentOf(int link) const;
};

/// A hand file read: paths resolved against the hand file's folder.
struct UrdfHandSpec {
  std::string name;
  std::string urdf_path;
  std::string palm_link;
  Eigen::Vector3d approach_axis{Eigen::Vector3d::UnitZ()};  ///< in the palm link's frame.
  struct FingerSpec {
    std::string name;
    std::string tip_link;
    TipKind kind{TipKind::kSphere};
    Eigen::Vector3d center{Eigen::Vector3d::Zero()};
    double radius{0};                  ///< sphere radius, or a pad's proxy radius (0: half its smaller extent)
    std::optional<double> curvature;   ///< κ_f; default 1/radius (sphere) or 0 (pad).
    Eigen::Vector3d normal{Eigen::Vector3d::UnitZ()};
    Eigen::Vector3d axis{Eigen::Vector3d::UnitX()};
    Eigen::Vector2d extent{Eigen::Vector2d::Zero()};  ///< pad: full sizes along axis and normal × axis (m).
    std::vector<std::string> joints;   ///< the joints that move it (checked against the tree).
  };
  std::vector<FingerSpec> fingers;
  /// Couplings the URDF does not state: joint = multiplier × follows + offset.
  struct Coupling {
    std::string joint, follows;
    double multiplier{1}, offset{0};
  };
  std::vector<Coupling> couplings;
  std::vector<std::pair<std::string, double>> preshape;  ///< independent joint → value.
  /// `joint_stiffness`: one value for every independent joint, or per independent joint (every
  /// one that moves a finger must then be named). N·m/rad (N/m prismatic), > 0.
  std::optional<double> joint_stiffness_all;
  std::vector<std::pair<std::string, double>> joint_stiffness;
  std::optional<double> structure_stiffness;  ///< N/m, > 0.
  std::vector<std::pair<std::string, double>> open;
  double retreat{0.05};
};

/// Parses the URDF (urdfdom) and builds the hand: the tree, limits, mimic joints and the
/// spec's couplings (each must end at an independent joint), the collision bodies (meshes
/// through assimp with the URDF's scale and the file's own axes; boxes, cylinders, spheres),
/// the fingers and the self-collision pairs.
/// @throws std::invalid_argument naming the file and the element (a link, joint or finger)
///   for anything missing, inconsistent or unreadable.
/// Thread-safe (urdfdom's process-wide message handler is taken under a mutex).
std::shared_ptr<const ArticulatedHand> LoadUrdfHand(const UrdfHandSpec& spec);

/// The HandModel that plans with `hand`: its fingers; the tip radius and κ_f of its first
/// finger (every finger must share them); a short link stub (one tip radius: the real links
/// are checked when the hand is posed); the span its fingertips reach (the largest distance
/// between two tip centres over 4096 seeded postures within the limits, plus two radii for
/// pads); `base`'s stiffness, grip force, friction and table.
/// @throws std::invalid_argument when the fingers' tip radii or curvatures differ.
HandModel UrdfHandModel(std::shared_ptr<const ArticulatedHand> hand, const HandModel& base = {});

}  // namespace grasp::planner
