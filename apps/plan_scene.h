#pragma once
/// @file
/// A plan as a 3D scene file (grasp-plan --export-scene): the object, the table, and every
/// reported grasp of both lists as a node ("grasp<k>" frictionless, "frictional<k>" with
/// friction) holding its fingers (or posed hand), contact normals and forces. I/O only.
#include <string>

#include "geometry/triangle_mesh.h"
#include "planner/grasp_planner.h"

namespace grasp::io {

/// The scene's file bytes in `format_id` (geometry::ExportGraspScene()): normals are arrows
/// of 3 tip radii out of each contact, forces arrows ending at the contact with 3 tip radii
/// per grip force, the table a slab under the plane. Coordinates in units of
/// `metres_per_unit` (the input file's, when it was read with --units or --scale).
std::string PlanSceneFile(const planner::GraspPlanResult& result, const planner::HandModel& hand,
                          const geometry::TriangleMesh& object, const std::string& format_id,
                          double metres_per_unit);

}  // namespace grasp::io
