#include "tests/planner/hand_recheck.h"

#include <tinyxml2.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace grasp::planner::test {
namespace {

Eigen::Vector3d Triple(const char* text) {
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  if (!text) return v;
  std::istringstream in(text);
  in >> v.x() >> v.y() >> v.z();
  return v;
}

/// The point of triangle abc closest to p (Ericson, Real-Time Collision Detection, 5.1.5).
Eigen::Vector3d ClosestOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                  const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

double TriangleDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                        const Eigen::Vector3d& c) {
  return (p - ClosestOnTriangle(p, a, b, c)).norm();
}

}  // namespace

UrdfWalk::UrdfWalk(const std::string& path) {
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(path.c_str()) != tinyxml2::XML_SUCCESS || !doc.RootElement())
    throw std::runtime_error(path + ": not a readable URDF");
  for (auto* e = doc.RootElement()->FirstChildElement("joint"); e; e = e->NextSiblingElement("joint")) {
    Joint j;
    j.name = e->Attribute("name");
    j.type = e->Attribute("type");
    j.parent = e->FirstChildElement("parent")->Attribute("link");
    j.child = e->FirstChildElement("child")->Attribute("link");
    if (auto* o = e->FirstChildElement("origin")) {
      const Eigen::Vector3d xyz = Triple(o->Attribute("xyz")), rpy = Triple(o->Attribute("rpy"));
      j.origin.translation() = xyz;
      j.origin.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                           Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                           Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                              .toRotationMatrix();
    }
    if (auto* a = e->FirstChildElement("axis")) j.axis = Triple(a->Attribute("xyz")).normalized();
    if (auto* l = e->FirstChildElement("limit")) {
      j.lower = l->DoubleAttribute("lower");
      j.upper = l->DoubleAttribute("upper");
      j.effort = l->DoubleAttribute("effort");
    }
    if (auto* m = e->FirstChildElement("mimic")) {
      j.mimic = m->Attribute("joint");
      j.multiplier = m->DoubleAttribute("multiplier", 1.0);
      j.offset = m->DoubleAttribute("offset", 0.0);
    }
    by_child_[j.child] = joints_.size();
    joints_.push_back(j);
  }
}

Eigen::Isometry3d UrdfWalk::Pose(const std::string& link, const std::map<std::string, double>& q) const {
  const auto it = by_child_.find(link);
  if (it == by_child_.end()) return Eigen::Isometry3d::Identity();  // the root
  const Joint& j = joints_[it->second];
  Eigen::Isometry3d X = Pose(j.parent, q) * j.origin;
  const double v = q.count(j.name) ? q.at(j.name) : 0.0;
  if (j.type == "prismatic")
    X.translation() += X.linear() * (v * j.axis);
  else if (j.type == "revolute" || j.type == "continuous")
    X.linear() = X.linear() * Eigen::AngleAxisd(v, j.axis).toRotationMatrix();
  return X;
}

void UrdfWalk::Axis(const std::string& joint, const std::map<std::string, double>& q, Eigen::Vector3d* a,
                    Eigen::Vector3d* o) const {
  for (const Joint& j : joints_)
    if (j.name == joint) {
      const Eigen::Isometry3d X = Pose(j.child, q);
      *a = X.linear() * j.axis;
      *o = X.translation();
    }
}

SignedDistance::SignedDistance(const geometry::TriangleMesh& mesh) : mesh_(mesh) {
  for (Eigen::Index v = 0; v < mesh.num_vertices(); ++v) box_.extend(Eigen::Vector3d(mesh.V.row(v)));
  const Eigen::Vector3d size = box_.sizes();
  for (int k = 0; k < 3; ++k) n_[k] = std::max(1, static_cast<int>(std::ceil(size[k] / h_)));
  cells_.resize(static_cast<std::size_t>(n_.x()) * n_.y() * n_.z());
  columns_.resize(static_cast<std::size_t>(n_.x()) * n_.y());
  for (Eigen::Index f = 0; f < mesh.num_faces(); ++f) {
    Eigen::AlignedBox3d tb;
    for (int k = 0; k < 3; ++k) tb.extend(mesh.Corner(f, k));
    const std::vector<int> lo = Cell(tb.min()), hi = Cell(tb.max());
    for (int x = lo[0]; x <= hi[0]; ++x)
      for (int y = lo[1]; y <= hi[1]; ++y) {
        columns_[static_cast<std::size_t>(x) * n_.y() + y].push_back(static_cast<int>(f));
        for (int z = lo[2]; z <= hi[2]; ++z)
          cells_[(static_cast<std::size_t>(x) * n_.y() + y) * n_.z() + z].push_back(static_cast<int>(f));
      }
  }
}

std::vector<int> SignedDistance::Cell(const Eigen::Vector3d& p) const {
  std::vector<int> c(3);
  for (int k = 0; k < 3; ++k)
    c[k] = std::clamp(static_cast<int>(std::floor((p[k] - box_.min()[k]) / h_)), 0, n_[k] - 1);
  return c;
}

bool SignedDistance::Inside(const Eigen::Vector3d& p_in) const {
  if (!box_.contains(p_in)) return false;
  // A fixed sub-nanometre shift off the grid's lines, so that the ray meets no edge exactly.
  const Eigen::Vector3d p = p_in + Eigen::Vector3d(3.1e-10, 1.7e-10, 0);
  const std::vector<int> c = Cell(p);
  int crossings = 0;
  for (int f : columns_[static_cast<std::size_t>(c[0]) * n_.y() + c[1]]) {
    const Eigen::Vector3d a = mesh_.Corner(f, 0), b = mesh_.Corner(f, 1), d = mesh_.Corner(f, 2);
    // Barycentric coordinates of p's xy in the triangle's xy projection.
    const double det = (b.x() - a.x()) * (d.y() - a.y()) - (d.x() - a.x()) * (b.y() - a.y());
    if (det == 0) continue;
    const double u = ((p.x() - a.x()) * (d.y() - a.y()) - (d.x() - a.x()) * (p.y() - a.y())) / det;
    const double v = ((b.x() - a.x()) * (p.y() - a.y()) - (p.x() - a.x()) * (b.y() - a.y())) / det;
    if (u < 0 || v < 0 || u + v > 1) continue;
    const double z = a.z() + u * (b.z() - a.z()) + v * (d.z() - a.z());
    if (z > p.z()) ++crossings;
  }
  return crossings % 2 == 1;
}

double SignedDistance::Distance(const Eigen::Vector3d& p, double cap) const {
  double best = std::numeric_limits<double>::infinity();
  std::vector<int> faces;
  for (double r = h_;; r *= 2) {
    const std::vector<int> lo = Cell(p - Eigen::Vector3d::Constant(r)), hi = Cell(p + Eigen::Vector3d::Constant(r));
    faces.clear();
    for (int x = lo[0]; x <= hi[0]; ++x)
      for (int y = lo[1]; y <= hi[1]; ++y)
        for (int z = lo[2]; z <= hi[2]; ++z) {
          const auto& cell = cells_[(static_cast<std::size_t>(x) * n_.y() + y) * n_.z() + z];
          faces.insert(faces.end(), cell.begin(), cell.end());
        }
    std::sort(faces.begin(), faces.end());
    faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
    for (int f : faces) best = std::min(best, TriangleDistance(p, mesh_.Corner(f, 0), mesh_.Corner(f, 1), mesh_.Corner(f, 2)));
    // Every face within r of p lies in the cells searched (the grid's cells hold every face
    // whose box meets them; clamping only widens the search).
    if (best <= r) return std::min(best, cap);
    if (r >= cap) return cap;
  }
}

SampledHand::SampledHand(const ArticulatedHand& hand, double spacing) {
  p_L.resize(hand.links.size());
  for (std::size_t l = 0; l < hand.links.size(); ++l)
    for (const LinkBody& body : hand.links[l].bodies) {
      const geometry::TriangleMesh& m = body.shape.triangles();
      if (body.shape.kind() == geometry::CollisionShape::Kind::kSphere) {
        double r = 0;
        for (Eigen::Index v = 0; v < m.num_vertices(); ++v) r = std::max(r, m.V.row(v).norm());
        const int n = std::max(64, static_cast<int>(std::ceil(4 * M_PI * r * r / (spacing * spacing))));
        for (int i = 0; i < n; ++i) {  // a Fibonacci sphere
          const double z = 1 - (2.0 * i + 1) / n, s = std::sqrt(1 - z * z), phi = i * M_PI * (3 - std::sqrt(5.0));
          p_L[l].push_back(body.X_LS * Eigen::Vector3d(r * s * std::cos(phi), r * s * std::sin(phi), r * z));
        }
        continue;
      }
      for (Eigen::Index f = 0; f < m.num_faces(); ++f) {
        const Eigen::Vector3d a = m.Corner(f, 0), b = m.Corner(f, 1), c = m.Corner(f, 2);
        const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
        const int k = std::max(1, static_cast<int>(std::ceil(longest / spacing)));
        for (int i = 0; i <= k; ++i)
          for (int j = 0; i + j <= k; ++j)
            p_L[l].push_back(body.X_LS * Eigen::Vector3d(a + (b - a) * (double(i) / k) + (c - a) * (double(j) / k)));
      }
    }
}

double HandClearance::deepest() const {
  double d = 0;
  for (const LinkDepth& l : links) d = std::max(d, l.depth);
  return d;
}

HandClearance RecheckHandGrasp(const ArticulatedHand& hand, const UrdfWalk& walk, const SampledHand& samples,
                               const SignedDistance& object, const PlannedHandGrasp& grasp) {
  HandClearance out;
  const std::string& palm = hand.links[hand.palm_link].name;
  const Eigen::Isometry3d X_OB = grasp.X_OP * walk.Pose(palm, grasp.q).inverse();
  auto link_index = [&](const std::string& name) {
    for (std::size_t l = 0; l < hand.links.size(); ++l)
      if (hand.links[l].name == name) return static_cast<int>(l);
    throw std::runtime_error("the plan names a link the hand has not: " + name);
  };
  // The contact each rigid body carries, if any.
  std::map<int, int> contact_of_body;
  for (std::size_t i = 0; i < grasp.finger_links.size(); ++i)
    contact_of_body[hand.RigidParentOf(link_index(grasp.finger_links[i]))] = static_cast<int>(i);
  Eigen::AlignedBox3d near = object.box();
  near.min().array() -= 1e-3;
  near.max().array() += 1e-3;
  for (std::size_t l = 0; l < hand.links.size(); ++l) {
    HandClearance::LinkDepth d;
    d.link = hand.links[l].name;
    const auto carried = contact_of_body.find(hand.RigidParentOf(static_cast<int>(l)));
    d.carries_contact = carried != contact_of_body.end();
    const Eigen::Isometry3d X_OL = X_OB * walk.Pose(d.link, grasp.q);
    for (const Eigen::Vector3d& p_L : samples.p_L[l]) {
      const Eigen::Vector3d p = X_OL * p_L;
      if (!near.contains(p)) continue;
      const double depth = object.Depth(p);
      if (depth > d.depth) {
        d.depth = depth;
        d.where = p;
      }
    }
    if (d.depth > 0) {
      d.from_contact = std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < grasp.p_OC.size(); ++i)
        if (!d.carries_contact || static_cast<int>(i) == carried->second)
          d.from_contact = std::min(d.from_contact, (d.where - grasp.p_OC[i]).norm());
    }
    out.links.push_back(d);
  }
  for (std::size_t i = 0; i < grasp.p_OC.size(); ++i) {
    const int body = hand.RigidParentOf(link_index(grasp.finger_links[i]));
    double off = std::numeric_limits<double>::infinity();
    for (std::size_t l = 0; l < hand.links.size(); ++l) {
      if (hand.RigidParentOf(static_cast<int>(l)) != body) continue;
      const Eigen::Isometry3d X_OL = X_OB * walk.Pose(hand.links[l].name, grasp.q);
      for (const LinkBody& b : hand.links[l].bodies) {
        const geometry::TriangleMesh& m = b.shape.triangles();
        const Eigen::Isometry3d X_OS = X_OL * b.X_LS;
        if (b.shape.kind() == geometry::CollisionShape::Kind::kSphere) {
          double r = 0;
          for (Eigen::Index v = 0; v < m.num_vertices(); ++v) r = std::max(r, m.V.row(v).norm());
          off = std::min(off, std::abs((grasp.p_OC[i] - X_OS.translation()).norm() - r));
          continue;
        }
        for (Eigen::Index f = 0; f < m.num_faces(); ++f)
          off = std::min(off, TriangleDistance(grasp.p_OC[i], X_OS * m.Corner(f, 0), X_OS * m.Corner(f, 1),
                                               X_OS * m.Corner(f, 2)));
      }
    }
    out.contact_off_surface.push_back(off);
  }
  return out;
}

}  // namespace grasp::planner::test
