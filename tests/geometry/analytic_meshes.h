#pragma once
/// @file
/// Closed, outward-wound meshes of shapes whose geometry is known exactly, for tests.

#include "geometry/triangle_mesh.h"

namespace grasp::geometry::testing {

/// An axis-aligned box centred at the origin: 8 vertices, 12 triangles.
TriangleMesh MakeBox(const Eigen::Vector3d& half_extents);

/// A sphere of the given radius: an icosahedron subdivided `levels` times, 20 × 4^levels faces.
TriangleMesh MakeIcosphere(double radius, int levels);

/// A torus about z: tube radius r at distance R from the axis, n_major × n_minor quads.
TriangleMesh MakeTorus(double R, double r, int n_major, int n_minor);

/// A sphere of radius 1 from a cube whose faces are n × n grids, projected radially:
/// 12 n² triangles of nearly equal size (n = 58: 40368; n = 20: 4800). Not yet oriented.
TriangleMesh MakeCubeSphere(int n);

/// An open tube of radius r about z, z ∈ [-h/2, h/2], n_around × n_along quads.
TriangleMesh MakeTube(double r, double h, int n_around, int n_along);

/// A Möbius strip (open, not orientable), n segments.
TriangleMesh MakeMoebiusStrip(int n);

/// The faces of `mesh` followed by those of `other`, translated by `offset`.
TriangleMesh Append(const TriangleMesh& mesh, const TriangleMesh& other, const Eigen::Vector3d& offset);

}  // namespace grasp::geometry::testing
