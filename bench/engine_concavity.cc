// engine_concavity MESH...: which physics engine lets a fingertip rest on the real surface of a
// concave object (issue 15's test for choosing the engine of the grasp trials).
//
// For each mesh (m, z up, as the YCB scans are) the probe point is the first surface point
// hit by a ray straight down through the centre of the mesh's top opening (the rim: the
// vertices in its top 10 % of height): the inside bottom of a bowl or a mug. A sphere of the
// default fingertip radius (10 mm, 10 g) starts 1 mm above it and falls under gravity onto
// the fixed object; after 1 s of simulated time the result is how far the sphere's surface
// is from the real surface, |distance(centre, mesh) - r| (exact, geometry::SurfaceQuery),
// and how far the engine's contact point is from it. The test passes within 0.5 mm.
//
// Engines (Debian 12 packages): MuJoCo 2.2 with the object as one mesh geom (MuJoCo collides
// a mesh by its convex hull); MuJoCo 2.2 with the object as one convex geom per triangle (the
// triangle and its copy 1 mm inward: a prism, whose hull is itself); Bullet 3.24 (double
// precision) with the object as a btGImpactMeshShape (Bullet's concave mesh for moving
// bodies). Prints one Markdown row per mesh and engine, with the wall time of the 1 s.
#include <mujoco/mujoco.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "geometry/mesh_loader.h"
#include "geometry/mesh_validation.h"
#include "geometry/surface_query.h"
#include "stability/bullet_world.h"

namespace {

using Eigen::Vector3d;
using grasp::geometry::TriangleMesh;
namespace bullet = grasp::stability::bullet;

constexpr double kRadius = 0.010;    // m: HandModel's default tip_radius
constexpr double kMass = 0.010;      // kg
constexpr double kDrop = 0.001;      // m above the surface at the start
constexpr double kDuration = 1.0;    // s of simulated time
constexpr double kTimestep = 0.001;  // s
constexpr double kInward = 0.001;    // m: the depth of each triangle's prism

struct Probe {
  Vector3d p;  // on the surface (m)
  Vector3d n;  // the face's unit normal there, up
};

/// The first surface point below the centre of the top opening, hit by a ray straight down.
std::optional<Probe> FindProbe(const TriangleMesh& mesh) {
  const double z_max = mesh.V.col(2).maxCoeff(), z_min = mesh.V.col(2).minCoeff();
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (Eigen::Index v = 0; v < mesh.num_vertices(); ++v) {
    if (mesh.V(v, 2) < z_max - 0.1 * (z_max - z_min)) continue;
    lo = lo.cwiseMin(mesh.V.row(v).head<2>().transpose());
    hi = hi.cwiseMax(mesh.V.row(v).head<2>().transpose());
  }
  const Eigen::Vector2d c = 0.5 * (lo + hi);
  std::optional<Probe> best;
  for (Eigen::Index f = 0; f < mesh.num_faces(); ++f) {
    const Vector3d a = mesh.Corner(f, 0), b = mesh.Corner(f, 1), d = mesh.Corner(f, 2);
    // Barycentric coordinates of (c.x, c.y) in the triangle's projection on the xy plane.
    const double det = (b.x() - a.x()) * (d.y() - a.y()) - (d.x() - a.x()) * (b.y() - a.y());
    if (det == 0.0) continue;
    const double u = ((c.x() - a.x()) * (d.y() - a.y()) - (d.x() - a.x()) * (c.y() - a.y())) / det;
    const double w = ((b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y())) / det;
    if (u < 0 || w < 0 || u + w > 1) continue;
    const Vector3d p = a + u * (b - a) + w * (d - a);
    if (!best || p.z() > best->p.z()) {
      Vector3d n = (b - a).cross(d - a).normalized();
      if (n.z() < 0) n = -n;
      best = Probe{p, n};
    }
  }
  return best;
}

struct Outcome {
  double gap;           // |distance(centre, mesh) - r| (m)
  double contact_off;   // distance from the engine's contact point to the mesh (m); NaN: none
  double seconds;       // wall time of the simulation
  Vector3d centre;
};

double ContactOffset(const grasp::geometry::SurfaceQuery& q, const std::vector<Vector3d>& points) {
  double worst = std::numeric_limits<double>::quiet_NaN();
  for (const Vector3d& p : points) {
    const double d = q.Project(p).distance;
    if (!(worst >= d)) worst = d;
  }
  return worst;
}

std::string Num(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

/// MuJoCo 2.2: the object in the world body as one mesh geom, or as one prism geom per face.
Outcome RunMuJoCo(const TriangleMesh& mesh, const Probe& probe, bool per_triangle,
                  const grasp::geometry::SurfaceQuery& q) {
  std::ostringstream xml;
  xml << "<mujoco><option timestep='" << kTimestep << "' gravity='0 0 -9.81'/><asset>";
  if (!per_triangle) {
    xml << "<mesh name='object' vertex='";
    for (Eigen::Index v = 0; v < mesh.num_vertices(); ++v)
      xml << Num(mesh.V(v, 0)) << ' ' << Num(mesh.V(v, 1)) << ' ' << Num(mesh.V(v, 2)) << ' ';
    xml << "'/>";
  } else {
    for (Eigen::Index f = 0; f < mesh.num_faces(); ++f) {
      const Vector3d a = mesh.Corner(f, 0), b = mesh.Corner(f, 1), c = mesh.Corner(f, 2);
      const Vector3d n = (b - a).cross(c - a).normalized();  // outward: the mesh is oriented
      xml << "<mesh name='t" << f << "' vertex='";
      for (const Vector3d& p : {a, b, c, Vector3d(a - kInward * n), Vector3d(b - kInward * n), Vector3d(c - kInward * n)})
        xml << Num(p.x()) << ' ' << Num(p.y()) << ' ' << Num(p.z()) << ' ';
      xml << "'/>";
    }
  }
  xml << "</asset><worldbody>";
  if (!per_triangle) {
    xml << "<geom type='mesh' mesh='object'/>";
  } else {
    for (Eigen::Index f = 0; f < mesh.num_faces(); ++f) xml << "<geom type='mesh' mesh='t" << f << "'/>";
  }
  const Vector3d start = probe.p + (kRadius + kDrop) * probe.n;
  xml << "<body name='tip' pos='" << start.x() << ' ' << start.y() << ' ' << start.z()
      << "'><freejoint/><geom type='sphere' size='" << kRadius << "' mass='" << kMass << "'/></body>";
  xml << "</worldbody></mujoco>";
  const std::string text = xml.str();

  mjVFS vfs;
  mj_defaultVFS(&vfs);
  if (mj_makeEmptyFileVFS(&vfs, "probe.xml", static_cast<int>(text.size())) != 0) throw std::runtime_error("MuJoCo VFS");
  std::copy(text.begin(), text.end(), static_cast<char*>(vfs.filedata[vfs.nfile - 1]));
  char error[1000] = "";
  mjModel* m = mj_loadXML("probe.xml", &vfs, error, sizeof error);
  mj_deleteVFS(&vfs);
  if (!m) throw std::runtime_error(std::string("MuJoCo: ") + error);
  mjData* d = mj_makeData(m);
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < static_cast<int>(kDuration / kTimestep); ++i) mj_step(m, d);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const int body = mj_name2id(m, mjOBJ_BODY, "tip");
  const Vector3d centre(d->xpos[3 * body], d->xpos[3 * body + 1], d->xpos[3 * body + 2]);
  std::vector<Vector3d> points;
  for (int i = 0; i < d->ncon; ++i) {
    // pos is the midpoint between the geoms; the point on the object is half the distance below.
    const mjContact& c = d->contact[i];
    const Vector3d n(c.frame[0], c.frame[1], c.frame[2]);  // from geom1 to geom2
    points.push_back(Vector3d(c.pos[0], c.pos[1], c.pos[2]) - 0.5 * c.dist * n);
  }
  mj_deleteData(d);
  mj_deleteModel(m);
  return {std::abs(q.Project(centre).distance - kRadius), ContactOffset(q, points), seconds, centre};
}

/// Bullet 3.24 (double): the object a static btGImpactMeshShape, the tip a dynamic sphere.
Outcome RunBullet(const TriangleMesh& mesh, const Probe& probe, const grasp::geometry::SurfaceQuery& q) {
  // The trials' own world and mesh shape (stability/bullet_world.h), with gravity on.
  bullet::World bullet_world(btVector3(0, 0, -9.81));
  btDiscreteDynamicsWorld& world = bullet_world.world;
  btCollisionDispatcher& dispatcher = bullet_world.dispatcher;
  const bullet::Mesh object_shape(mesh.V, mesh.F);
  btRigidBody object(0.0, nullptr, object_shape.shape.get());
  world.addRigidBody(&object);

  btSphereShape tip_shape(kRadius);
  btVector3 inertia;
  tip_shape.calculateLocalInertia(kMass, inertia);
  const Vector3d start = probe.p + (kRadius + kDrop) * probe.n;
  btDefaultMotionState motion(btTransform(btQuaternion::getIdentity(), btVector3(start.x(), start.y(), start.z())));
  btRigidBody tip(kMass, &motion, &tip_shape, inertia);
  world.addRigidBody(&tip);

  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < static_cast<int>(kDuration / kTimestep); ++i) world.stepSimulation(kTimestep, 0, kTimestep);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const btVector3 o = tip.getWorldTransform().getOrigin();
  const Vector3d centre(o.x(), o.y(), o.z());
  std::vector<Vector3d> points;
  for (int m = 0; m < dispatcher.getNumManifolds(); ++m) {
    const btPersistentManifold* manifold = dispatcher.getManifoldByIndexInternal(m);
    const bool object_first = manifold->getBody0() == &object;
    for (int i = 0; i < manifold->getNumContacts(); ++i) {
      const btManifoldPoint& pt = manifold->getContactPoint(i);
      const btVector3 p = object_first ? pt.getPositionWorldOnA() : pt.getPositionWorldOnB();
      points.emplace_back(p.x(), p.y(), p.z());
    }
  }
  world.removeRigidBody(&tip);
  world.removeRigidBody(&object);
  return {std::abs(q.Project(centre).distance - kRadius), ContactOffset(q, points), seconds, centre};
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> paths;
  bool check = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--check") {
      check = true;
    } else {
      paths.push_back(arg);
    }
  }
  if (paths.empty()) {
    std::cerr << "usage: engine_concavity [--check] MESH...\n"
                 "  --check: Bullet only and MuJoCo's hull (not the slow prisms); exit 1 unless Bullet's\n"
                 "           sphere and contact point are within 0.5 mm of the surface and the hull's not\n";
    return 2;
  }
  mju_user_warning = [](const char* msg) { std::cerr << "MuJoCo warning: " << msg << "\n"; };
  std::cout << "| mesh | triangles | engine | sphere gap to surface | contact point to surface | 1 s simulated in |\n"
               "|---|---|---|---|---|---|\n";
  constexpr double kTolerance = 0.0005;  // m: the test
  bool failed = false;
  for (const std::string& path : paths) {
    try {
      TriangleMesh mesh = grasp::geometry::LoadMesh(path).mesh;
      grasp::geometry::OrientAndValidate(&mesh);  // outward normals: the prisms go inward
      const grasp::geometry::SurfaceQuery q(mesh);
      const std::optional<Probe> probe = FindProbe(mesh);
      if (!probe) throw std::runtime_error("no surface below the centre of the top opening");
      auto row = [&](const char* engine, const Outcome& o) {
        char contact[32] = "no contact";
        if (std::isfinite(o.contact_off)) std::snprintf(contact, sizeof contact, "%.3f mm", 1e3 * o.contact_off);
        std::printf("| %s | %ld | %s | %.3f mm | %s | %.2f s |\n", path.substr(path.rfind('/') + 1).c_str(),
                    static_cast<long>(mesh.num_faces()), engine, 1e3 * o.gap, contact, o.seconds);
        std::fflush(stdout);
        return o;
      };
      const Outcome hull = row("MuJoCo 2.2, one mesh geom (convex hull)", RunMuJoCo(mesh, *probe, false, q));
      if (!check) row("MuJoCo 2.2, a prism geom per triangle", RunMuJoCo(mesh, *probe, true, q));
      const Outcome bullet = row("Bullet 3.24, btGImpactMeshShape", RunBullet(mesh, *probe, q));
      if (check && !(bullet.gap <= kTolerance && bullet.contact_off <= kTolerance)) {
        std::cerr << "engine_concavity: " << path << ": Bullet's fingertip is not on the surface\n";
        failed = true;
      }
      if (check && hull.gap <= kTolerance) {
        std::cerr << "engine_concavity: " << path << ": MuJoCo's hull now holds the fingertip on the surface\n";
        failed = true;
      }
    } catch (const std::exception& e) {
      std::cerr << "engine_concavity: " << path << ": " << e.what() << "\n";
      return 1;
    }
  }
  return failed ? 1 : 0;
}
