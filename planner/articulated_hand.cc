#include "planner/articulated_hand.h"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>

#include "geometry/mesh_loader.h"
#include "geometry/surface_query.h"

namespace grasp::planner {

Eigen::VectorXd ArticulatedHand::JointPositions(const Eigen::VectorXd& x) const {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(joints.size()));
  for (std::size_t j = 0; j < joints.size(); ++j)
    if (joints[j].variable >= 0) q[static_cast<Eigen::Index>(j)] = joints[j].multiplier * x[joints[j].variable] + joints[j].offset;
  return q;
}

void ArticulatedHand::LinkPoses(const Eigen::VectorXd& x, std::vector<Eigen::Isometry3d>* X_BL) const {
  X_BL->resize(links.size());
  (*X_BL)[0] = Eigen::Isometry3d::Identity();
  for (const HandJoint& j : joints) {  // parents before children
    Eigen::Isometry3d X = (*X_BL)[j.parent] * j.X_PJ;
    if (j.variable >= 0) {
      const double q = j.multiplier * x[j.variable] + j.offset;
      if (j.type == JointType::kPrismatic) X.translate(q * j.axis);
      else X.rotate(Eigen::AngleAxisd(q, j.axis));
    }
    (*X_BL)[j.child] = X;
  }
}

Eigen::VectorXd ArticulatedHand::Clamp(const Eigen::VectorXd& x) const {
  Eigen::VectorXd c = x;
  for (int k = 0; k < num_variables(); ++k) c[k] = std::clamp(c[k], variables[k].lower, variables[k].upper);
  return c;
}

bool ArticulatedHand::WithinLimits(const Eigen::VectorXd& x, double slack) const {
  const Eigen::VectorXd q = JointPositions(x);
  for (std::size_t j = 0; j < joints.size(); ++j) {
    if (!joints[j].moves()) continue;
    const double v = q[static_cast<Eigen::Index>(j)];
    if (!std::isfinite(v) || v < joints[j].lower - slack || v > joints[j].upper + slack) return false;
  }
  return true;
}

Eigen::Matrix3d ArticulatedHand::FingertipStiffness(int finger, const std::vector<Eigen::Isometry3d>& X_BL,
                                                    const Eigen::Vector3d& p_B) const {
  Eigen::Matrix<double, 3, Eigen::Dynamic> J = Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, num_variables());
  for (int j : fingers[finger].joints) {
    const HandJoint& joint = joints[j];
    if (joint.variable < 0) continue;
    const Eigen::Isometry3d& X_BC = X_BL[joint.child];
    const Eigen::Vector3d a = X_BC.linear() * joint.axis;
    J.col(joint.variable) += joint.multiplier * (joint.type == JointType::kPrismatic
                                                     ? a
                                                     : Eigen::Vector3d(a.cross(p_B - X_BC.translation())));
  }
  // Compliances in series: the servos' through the Jacobian, and the links' own.
  const Eigen::Matrix3d compliance = J * variable_stiffness.cwiseInverse().asDiagonal() * J.transpose() +
                                     Eigen::Matrix3d::Identity() / structure_stiffness;
  Eigen::Matrix3d K = compliance.inverse();
  return 0.5 * (K + K.transpose());
}

namespace {

/// The cell of Finger::on_surface a sphere direction u (unit, in L) falls in, and its centre.
int SphereCell(const Eigen::Vector3d& u) {
  const double theta = std::acos(std::clamp(u.z(), -1.0, 1.0)), phi = std::atan2(u.y(), u.x());
  const int row = std::min(kSurfaceRows - 1, static_cast<int>(theta / M_PI * kSurfaceRows));
  const int col = std::min(2 * kSurfaceRows - 1, static_cast<int>((phi + M_PI) / (2 * M_PI) * (2 * kSurfaceRows)));
  return row * 2 * kSurfaceRows + std::max(0, col);
}
Eigen::Vector3d SphereCellCentre(int cell) {
  const int row = cell / (2 * kSurfaceRows), col = cell % (2 * kSurfaceRows);
  const double theta = (row + 0.5) * M_PI / kSurfaceRows, phi = (col + 0.5) * M_PI / kSurfaceRows - M_PI;
  return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}
/// A pad's cell for in-face coordinates (eu, ew) (m, from the face centre along u_L and
/// n_L × u_L); -1 off the pad.
int PadCell(const Finger& f, double eu, double ew) {
  const double a = (eu + f.half_extent[0]) / (2 * f.half_extent[0]), b = (ew + f.half_extent[1]) / (2 * f.half_extent[1]);
  if (!(a >= 0 && a <= 1 && b >= 0 && b <= 1)) return -1;
  return std::min(kSurfaceRows - 1, static_cast<int>(a * kSurfaceRows)) * kSurfaceRows +
         std::min(kSurfaceRows - 1, static_cast<int>(b * kSurfaceRows));
}

}  // namespace

bool Finger::OnSurface(const Eigen::Vector3d& p_L) const {
  if (on_surface.empty()) return true;
  if (kind == TipKind::kSphere) {
    const Eigen::Vector3d d = p_L - p_LT;
    return d.norm() > 0 && on_surface[SphereCell(d.normalized())];
  }
  const Eigen::Vector3d e = p_L - p_LT;
  const int cell = PadCell(*this, u_L.dot(e), n_L.cross(u_L).dot(e));
  return cell >= 0 && on_surface[cell];
}

int ArticulatedHand::RigidParentOf(int link) const {
  while (links[link].parent_joint >= 0 && !joints[links[link].parent_joint].moves())
    link = joints[links[link].parent_joint].parent;
  return link;
}

namespace {

[[noreturn]] void Fail(const std::string& file, const std::string& what) {
  throw std::invalid_argument(file + ": " + what);
}

/// Collects urdfdom's console messages while it parses, so the library prints nothing and
/// the error names what urdfdom found.
class CollectMessages : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) text_ += (text_.empty() ? "" : "; ") + text;
  }
  const std::string& text() const { return text_; }

 private:
  std::string text_;
};

urdf::ModelInterfaceSharedPtr ParseUrdf(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, "cannot open the URDF for reading");
  std::ostringstream text;
  text << in.rdbuf();
  static std::mutex console;  // urdfdom's output handler is process-wide
  const std::lock_guard<std::mutex> lock(console);
  CollectMessages messages;
  console_bridge::useOutputHandler(&messages);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(text.str());
  } catch (...) {
    console_bridge::restorePreviousOutputHandler();
    throw;
  }
  console_bridge::restorePreviousOutputHandler();
  if (!model) Fail(path, "not a valid URDF" + (messages.text().empty() ? "" : ": " + messages.text()));
  return model;
}

Eigen::Isometry3d ToIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() << pose.position.x, pose.position.y, pose.position.z;
  X.linear() = Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  return X;
}

/// The meshes loaded so far, by file and scale: a mesh several links use (the Barrett's three
/// finger_tip.dae) is read and its BVH built once, and the links share one immutable shape.
using MeshShapes = std::map<std::pair<std::string, std::array<double, 3>>, geometry::CollisionShape>;

LinkBody MakeBody(const urdf::Collision& c, const std::string& urdf_dir, const std::string& urdf_path,
                  const std::string& link, MeshShapes* meshes) {
  LinkBody body{geometry::CollisionShape::Sphere(1), ToIsometry(c.origin), ""};
  const std::string where = "link '" + link + "' collision";
  if (!c.geometry) Fail(urdf_path, where + " has no geometry");
  try {
    switch (c.geometry->type) {
      case urdf::Geometry::SPHERE: {
        const auto& s = dynamic_cast<const urdf::Sphere&>(*c.geometry);
        body.shape = geometry::CollisionShape::Sphere(s.radius);
        body.source = "sphere";
        break;
      }
      case urdf::Geometry::BOX: {
        const auto& b = dynamic_cast<const urdf::Box&>(*c.geometry);
        body.shape = geometry::CollisionShape::Box({b.dim.x, b.dim.y, b.dim.z});
        body.source = "box";
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& y = dynamic_cast<const urdf::Cylinder&>(*c.geometry);
        body.shape = geometry::CollisionShape::Cylinder(y.radius, y.length);
        body.source = "cylinder";
        break;
      }
      case urdf::Geometry::MESH: {
        const auto& m = dynamic_cast<const urdf::Mesh&>(*c.geometry);
        if (m.filename.rfind("package://", 0) == 0)
          Fail(urdf_path, where + ": mesh '" + m.filename +
                              "' is a ROS package URI; give a path relative to the URDF's folder");
        const std::string file = m.filename.rfind("file://", 0) == 0 ? m.filename.substr(7) : m.filename;
        const std::filesystem::path path = std::filesystem::path(file).is_absolute()
                                               ? std::filesystem::path(file)
                                               : std::filesystem::path(urdf_dir) / file;
        const Eigen::Vector3d scale(m.scale.x, m.scale.y, m.scale.z);
        if (!scale.allFinite() || (scale.array() <= 0).any())
          Fail(urdf_path, where + ": mesh scale must be finite and > 0");
        const auto key = std::make_pair(path.string(), std::array<double, 3>{scale.x(), scale.y(), scale.z()});
        auto it = meshes->find(key);
        if (it == meshes->end()) {
          geometry::MeshLoadOptions options;
          options.collada_file_axes = true;  // URDF meshes are in their link's frame as written
          geometry::TriangleMesh mesh = geometry::LoadMesh(path.string(), options).mesh;
          mesh.V = mesh.V * scale.asDiagonal();
          it = meshes->emplace(key, geometry::CollisionShape::Mesh(mesh)).first;
        }
        body.shape = it->second;
        body.source = path.string();
        break;
      }
    }
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    if (what.rfind(urdf_path + ": ", 0) == 0) throw;  // already names the URDF and the link
    Fail(urdf_path, where + ": " + what);
  }
  return body;
}

/// The tree in a parents-first order from urdfdom's model.
void BuildTree(const urdf::ModelInterface& model, const std::string& urdf_path, ArticulatedHand* hand) {
  const std::string urdf_dir = std::filesystem::path(urdf_path).parent_path().string();
  std::map<std::string, int> link_index;
  MeshShapes meshes;
  std::vector<urdf::LinkConstSharedPtr> stack{model.getRoot()};
  if (!stack[0]) Fail(urdf_path, "the URDF has no root link");
  while (!stack.empty()) {
    const urdf::LinkConstSharedPtr link = stack.back();
    stack.pop_back();
    const int index = static_cast<int>(hand->links.size());
    link_index[link->name] = index;
    HandLink& l = hand->links.emplace_back();
    l.name = link->name;
    for (const urdf::CollisionSharedPtr& c : link->collision_array)
      if (c) l.bodies.push_back(MakeBody(*c, urdf_dir, urdf_path, link->name, &meshes));
    if (link->parent_joint) {
      const urdf::Joint& uj = *link->parent_joint;
      HandJoint& j = hand->joints.emplace_back();
      l.parent_joint = static_cast<int>(hand->joints.size()) - 1;
      j.name = uj.name;
      j.parent = link_index.at(uj.parent_link_name);
      j.child = index;
      j.X_PJ = ToIsometry(uj.parent_to_joint_origin_transform);
      const std::string where = "joint '" + uj.name + "'";
      switch (uj.type) {
        case urdf::Joint::FIXED: j.type = JointType::kFixed; break;
        case urdf::Joint::REVOLUTE: j.type = JointType::kRevolute; break;
        case urdf::Joint::CONTINUOUS: j.type = JointType::kContinuous; break;
        case urdf::Joint::PRISMATIC: j.type = JointType::kPrismatic; break;
        default: Fail(urdf_path, where + ": floating and planar joints are not supported in a hand");
      }
      if (j.moves()) {
        j.axis << uj.axis.x, uj.axis.y, uj.axis.z;
        if (!(j.axis.norm() > 0.5)) Fail(urdf_path, where + ": axis is not a unit vector");
        j.axis.normalize();
        if (j.type == JointType::kContinuous) {
          j.lower = -std::numeric_limits<double>::infinity();
          j.upper = std::numeric_limits<double>::infinity();
        } else {
          if (!uj.limits) Fail(urdf_path, where + ": a revolute or prismatic joint needs <limit>");
          j.lower = uj.limits->lower;
          j.upper = uj.limits->upper;
          if (!(j.lower <= j.upper)) Fail(urdf_path, where + ": limit lower > upper");
        }
        if (uj.limits) j.effort = std::max(0.0, uj.limits->effort);
      }
    }
    for (const urdf::LinkSharedPtr& child : link->child_links) stack.push_back(child);
  }
}

int FindLink(const ArticulatedHand& hand, const std::string& name, const std::string& file, const std::string& field) {
  for (std::size_t i = 0; i < hand.links.size(); ++i)
    if (hand.links[i].name == name) return static_cast<int>(i);
  Fail(file, field + " = '" + name + "': no such link in " + hand.urdf_path);
}

int FindJoint(const ArticulatedHand& hand, const std::string& name, const std::string& file, const std::string& field) {
  for (std::size_t i = 0; i < hand.joints.size(); ++i)
    if (hand.joints[i].name == name) return static_cast<int>(i);
  Fail(file, field + " = '" + name + "': no such joint in " + hand.urdf_path);
}

/// Resolves mimic joints and couplings to independent variables.
void AssignVariables(const urdf::ModelInterface& model, const UrdfHandSpec& spec, const std::string& file,
                     ArticulatedHand* hand) {
  struct Follow {
    int leader;
    double multiplier, offset;
  };
  std::map<int, Follow> follows;
  for (std::size_t j = 0; j < hand->joints.size(); ++j) {
    const urdf::JointConstSharedPtr uj = model.getJoint(hand->joints[j].name);
    if (uj && uj->mimic && hand->joints[j].moves())
      follows[static_cast<int>(j)] = {FindJoint(*hand, uj->mimic->joint_name, hand->urdf_path,
                                                "joint '" + uj->name + "' mimic"),
                                      uj->mimic->multiplier, uj->mimic->offset};
  }
  for (std::size_t c = 0; c < spec.couplings.size(); ++c) {
    const auto& k = spec.couplings[c];
    const std::string field = "couplings[" + std::to_string(c) + "]";
    const int j = FindJoint(*hand, k.joint, file, field + ".joint");
    const int leader = FindJoint(*hand, k.follows, file, field + ".follows");
    if (!hand->joints[j].moves() || !hand->joints[leader].moves())
      Fail(file, field + ": both joints must move (not fixed)");
    if (follows.count(j)) Fail(file, field + ": joint '" + k.joint + "' already follows another (mimic or coupling)");
    if (!std::isfinite(k.multiplier) || !std::isfinite(k.offset)) Fail(file, field + ": multiplier and offset must be finite");
    follows[j] = {leader, k.multiplier, k.offset};
  }
  // Independent joints first, in tree order; then each follower resolved down its chain.
  for (std::size_t j = 0; j < hand->joints.size(); ++j) {
    HandJoint& joint = hand->joints[j];
    if (!joint.moves() || follows.count(static_cast<int>(j))) continue;
    joint.variable = hand->num_variables();
    hand->variables.push_back({static_cast<int>(j), joint.lower, joint.upper});
  }
  for (auto& [j, f] : follows) {
    double m = f.multiplier, o = f.offset;
    int leader = f.leader;
    for (int hops = 0; follows.count(leader); ++hops) {
      if (hops > static_cast<int>(hand->joints.size()))
        Fail(file, "joint '" + hand->joints[j].name + "': its mimic joints and couplings form a cycle");
      const Follow& next = follows.at(leader);
      o = m * next.offset + o;
      m = m * next.multiplier;
      leader = next.leader;
    }
    HandJoint& joint = hand->joints[j];
    joint.variable = hand->joints[leader].variable;
    joint.multiplier = m;
    joint.offset = o;
  }
  // A follower's own limits bound its leader's variable.
  for (const HandJoint& joint : hand->joints) {
    if (joint.variable < 0 || joint.multiplier == 0) continue;
    HandVariable& v = hand->variables[joint.variable];
    if (hand->joints[v.joint].name == joint.name) continue;
    double a = (joint.lower - joint.offset) / joint.multiplier, b = (joint.upper - joint.offset) / joint.multiplier;
    if (a > b) std::swap(a, b);
    v.lower = std::max(v.lower, a);
    v.upper = std::min(v.upper, b);
    if (!(v.lower <= v.upper))
      Fail(file, "joint '" + joint.name + "': its limits and its leader's leave no common range");
  }
}

Eigen::VectorXd NamedValues(const ArticulatedHand& hand, const std::vector<std::pair<std::string, double>>& values,
                            const Eigen::VectorXd& defaults, const std::string& file, const std::string& field) {
  Eigen::VectorXd x = defaults;
  for (const auto& [name, value] : values) {
    const int j = FindJoint(hand, name, file, field);
    const HandJoint& joint = hand.joints[j];
    if (joint.variable < 0 || hand.variables[joint.variable].joint != j)
      Fail(file, field + " '" + name + "': not an independent joint (fixed, mimic or coupled)");
    if (!std::isfinite(value)) Fail(file, field + " '" + name + "': not a finite number");
    x[joint.variable] = value;
  }
  return hand.Clamp(x);
}

void BuildFingers(const UrdfHandSpec& spec, const std::string& file, ArticulatedHand* hand) {
  if (spec.fingers.size() < 2 || spec.fingers.size() > 5) Fail(file, "fingers: a hand needs 2 to 5 fingers");
  std::set<int> tips;
  for (std::size_t i = 0; i < spec.fingers.size(); ++i) {
    const auto& s = spec.fingers[i];
    const std::string field = "fingers[" + std::to_string(i) + "]";
    Finger f;
    f.name = s.name.empty() ? s.tip_link : s.name;
    f.tip_link = FindLink(*hand, s.tip_link, file, field + ".tip_link");
    if (!tips.insert(f.tip_link).second) Fail(file, field + ".tip_link: two fingers share the link '" + s.tip_link + "'");
    f.kind = s.kind;
    f.p_LT = s.center;
    if (!f.p_LT.allFinite()) Fail(file, field + ": the centre must be finite");
    if (s.kind == TipKind::kSphere) {
      if (!(s.radius > 0) || !std::isfinite(s.radius)) Fail(file, field + ".sphere.radius must be > 0 m");
      f.radius = s.radius;
      f.curvature = s.curvature ? *s.curvature : 1.0 / s.radius;
    } else {
      if (!(s.extent.array() > 0).all() || !s.extent.allFinite()) Fail(file, field + ".pad.extent must be > 0 m");
      if (!(s.normal.norm() > 0.5) || !(s.axis.norm() > 0.5)) Fail(file, field + ".pad: normal and axis must be unit vectors");
      f.n_L = s.normal.normalized();
      f.u_L = (s.axis - s.axis.dot(f.n_L) * f.n_L);
      if (!(f.u_L.norm() > 0.5)) Fail(file, field + ".pad.axis must be perpendicular to its normal");
      f.u_L.normalize();
      f.half_extent = 0.5 * s.extent;
      f.radius = s.radius > 0 ? s.radius : 0.5 * f.half_extent.minCoeff();
      f.curvature = s.curvature ? *s.curvature : 0.0;
    }
    if (!std::isfinite(f.curvature)) Fail(file, field + ": curvature must be finite");
    // The moving joints from the root to the tip link.
    for (int link = f.tip_link; hand->links[link].parent_joint >= 0;) {
      const int j = hand->links[link].parent_joint;
      if (hand->joints[j].moves()) f.joints.insert(f.joints.begin(), j);
      link = hand->joints[j].parent;
    }
    std::set<int> listed;
    for (const std::string& name : s.joints) listed.insert(FindJoint(*hand, name, file, field + ".joints"));
    const std::set<int> path(f.joints.begin(), f.joints.end());
    for (int j : listed)
      if (!path.count(j))
        Fail(file, field + ".joints: '" + hand->joints[j].name + "' does not move the tip link '" + s.tip_link + "'");
    for (int j : path)
      if (!listed.count(j))
        Fail(file, field + ".joints: '" + hand->joints[j].name + "' moves the tip link '" + s.tip_link +
                       "' but is not listed");
    hand->fingers.push_back(std::move(f));
  }
}

/// The collision bodies of a finger's tip (the tip link and the links fixed to it), posed in
/// the tip link's frame L: what its contact map is made from.
struct TipBody {
  const geometry::TriangleMesh* triangles;  ///< the shape's triangles (a sphere's too)
  bool sphere;
  Eigen::Isometry3d X_LS;
};

std::vector<TipBody> TipBodies(const ArticulatedHand& hand, const Finger& f, const std::vector<Eigen::Isometry3d>& X_BL) {
  std::vector<TipBody> bodies;
  const int rigid = hand.RigidParentOf(f.tip_link);
  for (std::size_t l = 0; l < hand.links.size(); ++l) {
    if (hand.RigidParentOf(static_cast<int>(l)) != rigid) continue;
    const Eigen::Isometry3d X_LS_base = X_BL[f.tip_link].inverse() * X_BL[l];
    for (const LinkBody& b : hand.links[l].bodies)
      bodies.push_back({&b.shape.triangles(), b.shape.kind() == geometry::CollisionShape::Kind::kSphere, X_LS_base * b.X_LS});
  }
  return bodies;
}

/// Whether two fingers have the same contact map: the same contact geometry on the same tip
/// bodies (equal triangles, poses within 1e-12 m): the Barrett's and the Robotiq's three
/// fingers, the Allegro's index, middle and ring.
bool SameMap(const Finger& a, const std::vector<TipBody>& body_a, const Finger& b, const std::vector<TipBody>& body_b) {
  auto near = [](const auto& x, const auto& y) { return (x - y).cwiseAbs().maxCoeff() <= 1e-12; };
  if (a.kind != b.kind || !near(a.p_LT, b.p_LT) || std::abs(a.radius - b.radius) > 1e-12 || !near(a.n_L, b.n_L) ||
      !near(a.u_L, b.u_L) || !near(a.half_extent, b.half_extent) || body_a.size() != body_b.size())
    return false;
  for (std::size_t k = 0; k < body_a.size(); ++k) {
    const TipBody &x = body_a[k], &y = body_b[k];
    if (x.sphere != y.sphere || !near(x.X_LS.matrix(), y.X_LS.matrix())) return false;
    if (x.triangles == y.triangles) continue;  // one shape (a mesh file several links use)
    const geometry::TriangleMesh &mx = *x.triangles, &my = *y.triangles;
    if (mx.V.rows() != my.V.rows() || mx.F.rows() != my.F.rows() || mx.V != my.V || mx.F != my.F) return false;
  }
  return true;
}

/// Finger::on_surface and the contact cone of one finger: every cell's point of the contact
/// geometry tested against the tip's collision bodies.
void MapContactSurface(const ArticulatedHand& hand, const std::vector<TipBody>& bodies, Finger* finger) {
  Finger& f = *finger;
  geometry::TriangleMesh shell;                  // in L, only the triangles near the geometry
  std::vector<Eigen::Vector3d> far_vertices;      // in L, a sphere's: the mesh vertices beyond its radius
  std::vector<std::pair<Eigen::Vector3d, double>> spheres;  // centre in L, radius
  bool geometry_is_a_body = false;
  // How far from p_LT the geometry's points lie: a sphere's radius, a pad's half-diagonal.
  const double reach = f.kind == TipKind::kSphere ? f.radius : f.half_extent.norm();
  std::vector<Eigen::Vector3d> corners;
  for (const TipBody& b : bodies) {
    const geometry::TriangleMesh& m = *b.triangles;
    if (b.sphere) {
      double r = 0;
      for (Eigen::Index v = 0; v < m.num_vertices(); ++v) r = std::max(r, m.V.row(v).norm());
      spheres.emplace_back(b.X_LS.translation(), r);
      if (f.kind == TipKind::kSphere && (b.X_LS.translation() - f.p_LT).norm() < 1e-6 && std::abs(r - f.radius) < 1e-6)
        geometry_is_a_body = true;
      continue;
    }
    for (Eigen::Index t = 0; t < m.num_faces(); ++t) {
      const Eigen::Vector3d a = b.X_LS * m.Corner(t, 0), c1 = b.X_LS * m.Corner(t, 1), c2 = b.X_LS * m.Corner(t, 2);
      // Only a triangle that meets the shell of the geometry's points (a sphere's radius ±
      // the tolerance; a pad's half-diagonal + the tolerance) can be near them.
      const double nearest = (geometry::ClosestPointOnTriangle(f.p_LT, a, c1, c2) - f.p_LT).norm();
      const double farthest = std::max({(a - f.p_LT).norm(), (c1 - f.p_LT).norm(), (c2 - f.p_LT).norm()});
      if (nearest <= reach + kOnSurfaceTolerance && (f.kind != TipKind::kSphere || farthest >= f.radius - kOnSurfaceTolerance))
        corners.insert(corners.end(), {a, c1, c2});
    }
    // Only a vertex beyond the sphere's radius (+ the tolerance) can reach past its tangent
    // planes (a pad has no cone, so needs none).
    for (Eigen::Index v = 0; v < m.num_vertices() && f.kind == TipKind::kSphere; ++v) {
      const Eigen::Vector3d p_LV = b.X_LS * Eigen::Vector3d(m.V.row(v));
      if ((p_LV - f.p_LT).norm() > f.radius + kOnSurfaceTolerance) far_vertices.push_back(p_LV);
    }
  }
  shell.V.resize(static_cast<Eigen::Index>(corners.size()), 3);
  shell.F.resize(static_cast<Eigen::Index>(corners.size() / 3), 3);
  for (std::size_t k = 0; k < corners.size(); ++k) {
    shell.V.row(static_cast<Eigen::Index>(k)) = corners[k].transpose();
    shell.F(static_cast<Eigen::Index>(k / 3), static_cast<Eigen::Index>(k % 3)) = static_cast<int>(k);
  }
  // The shell's face grid: a cell's point is tested against the triangles whose boxes it is in.
  const std::unique_ptr<geometry::SurfaceQuery> near_shell =
      shell.num_faces() > 0 ? std::make_unique<geometry::SurfaceQuery>(shell) : nullptr;
  // Does the tip reach beyond the sphere's tangent plane at direction u (its support function
  // over the spheres and the far vertices, m from p_LT, exceeds the radius + the tolerance)?
  auto reaches_past = [&](const Eigen::Vector3d& u) {
    const double limit = f.radius + kOnSurfaceTolerance;
    for (const auto& [c, r] : spheres)
      if ((c - f.p_LT).dot(u) + r > limit) return true;
    for (const Eigen::Vector3d& v : far_vertices)
      if ((v - f.p_LT).dot(u) > limit) return true;
    return false;
  };
  auto near_surface = [&](const Eigen::Vector3d& p) {
    for (const auto& [c, r] : spheres)
      if (std::abs((p - c).norm() - r) <= kOnSurfaceTolerance) return true;
    return near_shell && near_shell->AnyFaceWithin(p, kOnSurfaceTolerance);
  };
  const Eigen::Vector3d w_L = f.n_L.cross(f.u_L);
  const int cells = f.kind == TipKind::kSphere ? 2 * kSurfaceRows * kSurfaceRows : kSurfaceRows * kSurfaceRows;
  f.on_surface.assign(cells, 0);
  bool everywhere = true, any_exposed = false;  // exposed: on the surface, nothing of the tip beyond its tangent plane
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();  // the exposed cells' directions, weighted by sin θ
  double solid_angle = 0;                          // the exposed cells' (sr)
  for (int k = 0; k < cells; ++k) {
    if (f.kind == TipKind::kSphere) {
      const Eigen::Vector3d u = SphereCellCentre(k);
      f.on_surface[k] = geometry_is_a_body || near_surface(f.p_LT + f.radius * u);
      if (f.on_surface[k] && !reaches_past(u)) {  // a cell's solid angle is sin θ dθ dφ
        const double sin_theta = std::sqrt(std::max(0.0, 1 - u.z() * u.z()));
        axis += sin_theta * u;
        solid_angle += sin_theta * (M_PI / kSurfaceRows) * (M_PI / kSurfaceRows);
        any_exposed = true;
      }
    } else {
      const double a = ((k / kSurfaceRows) + 0.5) / kSurfaceRows, b = ((k % kSurfaceRows) + 0.5) / kSurfaceRows;
      f.on_surface[k] = near_surface(f.p_LT + (2 * a - 1) * f.half_extent[0] * f.u_L + (2 * b - 1) * f.half_extent[1] * w_L);
    }
    everywhere = everywhere && f.on_surface[k];
  }
  if (std::find(f.on_surface.begin(), f.on_surface.end(), 1) == f.on_surface.end())
    throw std::invalid_argument(hand.name + ": finger '" + f.name + "': its " +
                                (f.kind == TipKind::kSphere ? "sphere" : "pad") +
                                " lies nowhere on the tip link's collision surface (within 0.5 mm)");
  if (f.kind == TipKind::kSphere && !any_exposed)
    throw std::invalid_argument(hand.name + ": finger '" + f.name +
                                "': other collision bodies of its tip reach beyond the sphere wherever it is on the surface");
  if (everywhere) f.on_surface.clear();
  if (f.kind != TipKind::kSphere) return;
  // The cone: about the exposed cells' mean direction, of their solid angle (equal area; a
  // cone inscribed in them was tried: 5° for the Barrett's irregular patch, too narrow to reach).
  f.cone_axis_L = axis.norm() > 0 ? Eigen::Vector3d(axis.normalized()) : Eigen::Vector3d::UnitZ();
  f.cone_cos = std::max(-1.0, 1 - solid_angle / (2 * M_PI));
}

/// Every finger's contact map, made once per distinct tip (SameMap) and copied to the others.
void MapContactSurfaces(ArticulatedHand* hand) {
  std::vector<Eigen::Isometry3d> X_BL;
  hand->LinkPoses(hand->preshape, &X_BL);
  std::vector<std::vector<TipBody>> bodies;
  for (std::size_t i = 0; i < hand->fingers.size(); ++i) {
    Finger& f = hand->fingers[i];
    bodies.push_back(TipBodies(*hand, f, X_BL));
    std::size_t same = 0;
    while (same < i && !SameMap(hand->fingers[same], bodies[same], f, bodies[i])) ++same;
    if (same == i) {
      MapContactSurface(*hand, bodies[i], &f);
    } else {
      const Finger& done = hand->fingers[same];
      f.on_surface = done.on_surface;
      f.cone_axis_L = done.cone_axis_L;
      f.cone_cos = done.cone_cos;
    }
  }
}

/// A seeded uniform number in [0, 1) (a fixed LCG, so that loading is the same everywhere).
class Lcg {
 public:
  explicit Lcg(std::uint64_t seed) : state_(seed) {}
  double operator()() {
    state_ = state_ * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state_ >> 11) * (1.0 / 9007199254740992.0);
  }

 private:
  std::uint64_t state_;
};

/// A posture drawn uniformly within the limits (continuous joints over [-π, π]).
Eigen::VectorXd RandomPosture(const ArticulatedHand& hand, Lcg* uniform) {
  Eigen::VectorXd x(hand.num_variables());
  for (int k = 0; k < hand.num_variables(); ++k) {
    const HandVariable& v = hand.variables[k];
    const double lo = std::isfinite(v.lower) ? v.lower : -M_PI, hi = std::isfinite(v.upper) ? v.upper : M_PI;
    x[k] = lo + (hi - lo) * (*uniform)();
  }
  return x;
}

bool LinksCollide(const ArticulatedHand& hand, const std::vector<Eigen::Isometry3d>& X, int a, int b) {
  for (const LinkBody& ba : hand.links[a].bodies)
    for (const LinkBody& bb : hand.links[b].bodies)
      if (geometry::BodiesCollide(ba.shape, X[a] * ba.X_LS, bb.shape, X[b] * bb.X_LS)) return true;
  return false;
}

/// The link pairs to check against each other, as MoveIt's setup assistant chooses them:
/// not adjacent (joined by a joint, directly or through fixed joints), apart in the
/// preshape, and not in collision in more than half of kSelfCollisionSamples random
/// postures (coarse collision boxes of neighbouring links that overlap wherever the joints
/// are: the Allegro's thumb link_13.0 and palm boxes in 72 % of postures).
constexpr int kSelfCollisionSamples = 512;

void FindSelfCollisionPairs(ArticulatedHand* hand) {
  std::vector<Eigen::Isometry3d> X;
  hand->LinkPoses(hand->preshape, &X);
  const int n = static_cast<int>(hand->links.size());
  auto adjacent = [&](int a, int b) {
    const int ra = hand->RigidParentOf(a), rb = hand->RigidParentOf(b);
    if (ra == rb) return true;
    auto parent_body = [&](int r) {
      return hand->links[r].parent_joint < 0 ? -1 : hand->RigidParentOf(hand->joints[hand->links[r].parent_joint].parent);
    };
    return parent_body(ra) == rb || parent_body(rb) == ra;
  };
  std::vector<std::pair<int, int>> pairs;
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b)
      if (!hand->links[a].bodies.empty() && !hand->links[b].bodies.empty() && !adjacent(a, b) &&
          !LinksCollide(*hand, X, a, b))
        pairs.emplace_back(a, b);
  std::vector<int> hits(pairs.size(), 0);
  Lcg uniform(0x5eed);
  for (int sample = 0; sample < kSelfCollisionSamples; ++sample) {
    hand->LinkPoses(RandomPosture(*hand, &uniform), &X);
    for (std::size_t p = 0; p < pairs.size(); ++p) hits[p] += LinksCollide(*hand, X, pairs[p].first, pairs[p].second);
  }
  for (std::size_t p = 0; p < pairs.size(); ++p)
    if (2 * hits[p] <= kSelfCollisionSamples) hand->self_collision_pairs.push_back(pairs[p]);
}

}  // namespace

std::shared_ptr<const ArticulatedHand> LoadUrdfHand(const UrdfHandSpec& spec) {
  const std::string& file = spec.name.empty() ? spec.urdf_path : spec.name;
  auto hand = std::make_shared<ArticulatedHand>();
  hand->name = spec.name;
  hand->urdf_path = spec.urdf_path;
  const urdf::ModelInterfaceSharedPtr model = ParseUrdf(spec.urdf_path);
  BuildTree(*model, spec.urdf_path, hand.get());
  AssignVariables(*model, spec, file, hand.get());
  if (hand->num_variables() > kMaxHandVariables)
    Fail(file, "the hand has " + std::to_string(hand->num_variables()) + " independent joints; at most " +
                   std::to_string(kMaxHandVariables) + " are supported");
  hand->palm_link = FindLink(*hand, spec.palm_link, file, "palm_link");
  for (int link = hand->palm_link; hand->links[link].parent_joint >= 0;) {
    const HandJoint& j = hand->joints[hand->links[link].parent_joint];
    if (j.moves()) Fail(file, "palm_link '" + spec.palm_link + "': a moving joint ('" + j.name + "') lies between it and the root");
    link = j.parent;
  }
  if (!(spec.approach_axis.norm() > 0.5) || !spec.approach_axis.allFinite())
    Fail(file, "approach_axis must be a unit vector");
  hand->approach_P = spec.approach_axis.normalized();
  BuildFingers(spec, file, hand.get());
  Eigen::VectorXd middle(hand->num_variables());
  for (int k = 0; k < hand->num_variables(); ++k) {
    const HandVariable& v = hand->variables[k];
    middle[k] = std::isfinite(v.lower) && std::isfinite(v.upper) ? 0.5 * (v.lower + v.upper) : 0.0;
  }
  hand->preshape = NamedValues(*hand, spec.preshape, middle, file, "preshape");
  {
    const Eigen::VectorXd open = NamedValues(*hand, spec.open, hand->preshape, file, "pregrasp.open");
    for (const auto& [name, value] : spec.open) {
      const int k = hand->joints[FindJoint(*hand, name, file, "pregrasp.open")].variable;
      hand->open.emplace_back(k, open[k]);
    }
  }
  if (!(spec.retreat >= 0) || !std::isfinite(spec.retreat)) Fail(file, "pregrasp.retreat must be ≥ 0 m");
  if (spec.structure_stiffness) {
    if (!(*spec.structure_stiffness > 0) || !std::isfinite(*spec.structure_stiffness))
      Fail(file, "structure_stiffness must be > 0 N/m");
    hand->structure_stiffness = *spec.structure_stiffness;
  }
  if (spec.joint_stiffness_all || !spec.joint_stiffness.empty()) {
    const double all = spec.joint_stiffness_all.value_or(std::numeric_limits<double>::quiet_NaN());
    hand->variable_stiffness = Eigen::VectorXd::Constant(hand->num_variables(), all);
    for (const auto& [name, value] : spec.joint_stiffness) {
      const int j = FindJoint(*hand, name, file, "joint_stiffness");
      const HandJoint& joint = hand->joints[j];
      if (joint.variable < 0 || hand->variables[joint.variable].joint != j)
        Fail(file, "joint_stiffness '" + name + "': not an independent joint (fixed, mimic or coupled): give its leader's");
      hand->variable_stiffness[joint.variable] = value;
    }
    for (const Finger& f : hand->fingers) {
      for (int j : f.joints) {
        const int k = hand->joints[j].variable;
        if (k < 0) continue;
        const double value = hand->variable_stiffness[k];
        const std::string& leader = hand->joints[hand->variables[k].joint].name;
        if (std::isnan(value)) Fail(file, "joint_stiffness: no value for joint '" + leader + "', which moves finger '" + f.name + "'");
        if (!(value > 0) || !std::isfinite(value))
          Fail(file, "joint_stiffness '" + leader + "' = " + std::to_string(value) + ": must be > 0 (N m/rad)");
      }
    }
  }
  hand->retreat = spec.retreat;
  std::vector<Eigen::Isometry3d> X;
  hand->LinkPoses(hand->preshape, &X);
  hand->X_BP = X[hand->palm_link];
  FindSelfCollisionPairs(hand.get());
  MapContactSurfaces(hand.get());
  return hand;
}

HandModel UrdfHandModel(std::shared_ptr<const ArticulatedHand> hand, const HandModel& base) {
  HandModel model = base;
  const Finger& first = hand->fingers.front();
  for (const Finger& f : hand->fingers)
    if (f.radius != first.radius || f.curvature != first.curvature || f.kind != first.kind)
      throw std::invalid_argument(hand->name + ": finger '" + f.name +
                                  "' has another tip kind, radius or curvature than '" + first.name +
                                  "'; the planner needs one fingertip shape per hand");
  model.fingers = static_cast<int>(hand->fingers.size());
  model.tip_radius = first.radius;
  model.tip_curvature = first.curvature;
  model.link_radius.reset();
  model.link_length = first.radius;
  model.min_spacing.reset();
  // The span: seeded postures within the limits.
  Lcg uniform(0x9e3779b97f4a7c15ULL);
  double span = 0;
  std::vector<Eigen::Isometry3d> X;
  for (int sample = 0; sample < 4096; ++sample) {
    hand->LinkPoses(sample == 0 ? hand->preshape : RandomPosture(*hand, &uniform), &X);
    for (std::size_t a = 0; a < hand->fingers.size(); ++a)
      for (std::size_t b = a + 1; b < hand->fingers.size(); ++b)
        span = std::max(span, (X[hand->fingers[a].tip_link] * hand->fingers[a].p_LT -
                               X[hand->fingers[b].tip_link] * hand->fingers[b].p_LT).norm());
  }
  model.max_span = first.kind == TipKind::kPad ? span + 2 * first.radius : span;
  model.articulated = std::move(hand);
  return model;
}

}  // namespace grasp::planner
