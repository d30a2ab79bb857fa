#pragma once
/// @file
/// The Bullet 3.24 (double) set-up of the grasp trials (grasp_trial.cc), shared with the
/// probe that chose the engine (bench/engine_concavity.cc), so that the choice was measured in
/// exactly the trials' configuration. Internal: it exposes Bullet types, which the trial
/// library's own header does not; not installed.
#include <btBulletDynamicsCommon.h>
#include <BulletCollision/Gimpact/btGImpactCollisionAlgorithm.h>
#include <BulletCollision/Gimpact/btGImpactShape.h>

#include <Eigen/Core>
#include <memory>
#include <vector>

namespace grasp::stability::bullet {

/// One dynamics world: GImpact registered (concave meshes that may move), a DBVT
/// broadphase, the sequential-impulse solver at 50 iterations. Bullet's only globals are
/// statistics counters, so worlds on different threads do not interact.
struct World {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};

  /// @param gravity  m/s², in the world frame.
  explicit World(const btVector3& gravity) {
    btGImpactCollisionAlgorithm::registerAlgorithm(&dispatcher);
    world.setGravity(gravity);
    world.getSolverInfo().m_numIterations = 50;
  }
};

/// A triangle mesh as a concave collision shape (btGImpactMeshShape, margin 0), with the
/// arrays it refers to. Not copyable (the shape points into the arrays).
struct Mesh {
  std::vector<int> indices;
  std::vector<btScalar> vertices;
  std::unique_ptr<btTriangleIndexVertexArray> array;
  std::unique_ptr<btGImpactMeshShape> shape;

  /// @param V  #V×3 vertices (m) in the shape's frame; F  #F×3 zero-based indices.
  Mesh(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F)
      : indices(static_cast<std::size_t>(3 * F.rows())), vertices(static_cast<std::size_t>(3 * V.rows())) {
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      for (int k = 0; k < 3; ++k) indices[static_cast<std::size_t>(3 * f + k)] = F(f, k);
    for (Eigen::Index v = 0; v < V.rows(); ++v)
      for (int k = 0; k < 3; ++k) vertices[static_cast<std::size_t>(3 * v + k)] = V(v, k);
    array = std::make_unique<btTriangleIndexVertexArray>(static_cast<int>(F.rows()), indices.data(),
                                                         3 * static_cast<int>(sizeof(int)), static_cast<int>(V.rows()),
                                                         vertices.data(), 3 * static_cast<int>(sizeof(btScalar)));
    shape = std::make_unique<btGImpactMeshShape>(array.get());
    shape->setMargin(0.0);
    shape->updateBound();
  }
  Mesh(const Mesh&) = delete;
  Mesh& operator=(const Mesh&) = delete;
};

}  // namespace grasp::stability::bullet
