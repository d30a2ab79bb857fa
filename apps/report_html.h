#pragma once
/// @file
/// The self-contained HTML report of a plan (docs/report.md): one file that opens offline in
/// a browser and shows the object, its table, the grasps of both lists (fingertips or the
/// posed hand, contact normals and forces), each grasp's weakest modes animated, and the
/// run's summary. The viewer (apps/report/viewer.js) and three.js r111 are inlined, the
/// plan JSON and the meshes embedded (base64 float32 / uint32 arrays). I/O only.

#include <nlohmann/json.hpp>
#include <string>

#include "geometry/triangle_mesh.h"
#include "planner/articulated_hand.h"

namespace grasp::io {

/// The report of `plan` (the grasp-plan JSON: PlanToJson()'s, or read by ParsePlanJson(),
/// which validates it) on `mesh` (m, in O, the mesh
/// the plan was made on). With `hand` (the plan's URDF hand, or null), each grasp with a
/// `hand_pose` shows the posed hand: its link meshes are embedded once and posed per grasp
/// by forward kinematics of the grasp's `joint_positions`.
/// @throws std::invalid_argument naming the field when a grasp's hand fields do not fit
///   `hand` (a joint it does not have).
std::string PlanReportHtml(const nlohmann::json& plan, const geometry::TriangleMesh& mesh,
                           const planner::ArticulatedHand* hand);

}  // namespace grasp::io
