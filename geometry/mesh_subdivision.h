#pragma once
/// @file
/// Flat subdivision of coarse meshes (CAD boxes of 12 triangles), so that the curvature
/// fit and the contact sites have vertices to work with. The surface is unchanged.

#include "geometry/triangle_mesh.h"

namespace grasp::geometry {

/// Splits every face into four at its edge midpoints (shared midpoints are one vertex, so
/// the result is as watertight and consistently wound as the input).
TriangleMesh SubdivideMidpoint(const TriangleMesh& mesh);

/// The mean edge length (m); 0 for a mesh without faces.
double MeanEdgeLength(const TriangleMesh& mesh);

/// Subdivides until the mean edge is at most max_mean_edge (m) or another split would
/// exceed max_faces faces. Returns the mesh unchanged when it is fine enough.
TriangleMesh RefineCoarseMesh(const TriangleMesh& mesh, double max_mean_edge, long max_faces = 200000);

}  // namespace grasp::geometry
