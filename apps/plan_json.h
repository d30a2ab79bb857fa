#pragma once
/// @file
/// grasp-plan's files: the hand file (docs/grasp-plan.md), and the plan as JSON, CSV and
/// a readable table. I/O only; the planning is in grasp::planner.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "planner/grasp_planner.h"

namespace grasp::io {

/// Parses a hand file; strict as ParseGraspJson(). Fields absent keep `defaults`. A hand
/// file with a `urdf` field is a real hand (docs/hands.md): its paths are relative to the
/// folder of `source` (the hand file's path), and the HandModel returned plans with it
/// (planner::UrdfHandModel()).
/// @param validate  false leaves ValidateHand() to the caller (who may change fields first).
/// @throws std::invalid_argument naming the file and field; with `validate`, also for an
///   invalid hand.
planner::HandModel ParseHandJson(const std::string& text, const std::string& source,
                                 const planner::HandModel& defaults = {}, bool validate = true);

nlohmann::json HandToJson(const planner::HandModel& hand);

/// {"rotation": 9 numbers, the 3×3 matrix row-major, "translation": [x, y, z]}.
nlohmann::json PoseToJson(const Eigen::Isometry3d& X);

/// Reads a pose file {"rotation": 9 numbers row-major, or 3 rows of 3 numbers;
/// "translation": [x, y, z] (m)}.
/// @throws std::invalid_argument naming the file and field, also for a rotation that is not
///   orthonormal with determinant 1 (within 1e-6).
Eigen::Isometry3d ParsePoseJson(const std::string& text, const std::string& source);

/// A pose object of a validated plan (PoseToJson()'s form: 9 numbers row-major and 3) as an
/// isometry. Unchecked: the plan has passed ValidatePlanJson() (ParsePlanJson()), or is the
/// writer's own.
Eigen::Isometry3d PoseFromJson(const nlohmann::json& pose);

/// With the object at X_WO in the world: adds to the plan "object_pose" and to each grasp
/// with a hand "world": {hand_pose, pregrasp_hand_pose, fingertip_centers, contact_positions}
/// in the world frame.
void AddWorldPoses(const Eigen::Isometry3d& X_WO, nlohmann::json* plan);

/// A posed hand's fields of a grasp (docs/hands.md): hand_pose, joint_positions (every
/// moving joint, mimic and coupled ones included), the pre-grasp's, finger_links,
/// finger_names, joint_torques.
void HandPostureToJson(const planner::ArticulatedHand& hand, const planner::HandPosture& posture, nlohmann::json* o);

/// What the plan was run on, for the output's `mesh` object.
struct PlannedMeshInfo {
  std::string file;
  double units_scale{1.0};  ///< metres per file unit.
  long triangles{0};  ///< as loaded (a coarse mesh is planned on after a flat split).
  /// The loader's warnings (suspicious units, dropped faces: MeshLoadReport::warnings);
  /// the plan's `mesh.warnings` has these, then the validation's (open, non-manifold, ...).
  std::vector<std::string> warnings;
};

/// The whole plan (docs/grasp-plan.md): mesh, hand, request, reference point, L, the
/// grasps best first (each with `contacts`, `reference_point` and `characteristic_length`
/// in the grasp-file schema, so it can be fed back to grasp-stability, and the
/// `grasp-stability --json` keys), the recommended order over both lists, warnings, and
/// stats.
nlohmann::json PlanToJson(const planner::GraspPlanResult& result, const PlannedMeshInfo& mesh,
                          const planner::HandModel& hand, const planner::GraspPlanRequest& request);

/// The plan schema this build writes as `schema_version` (docs/grasp-plan.md). A plan
/// without the field is of schema 1 (those written before it was added).
inline constexpr int kPlanSchemaVersion = 1;

/// Checks a plan document as every reader of a plan needs it (grasp-sim, grasp-report,
/// Python's plan_from_json): every field a tool or the Python layer reads is present and of
/// its type, numbers finite, sizes consistent (contacts, fingertip_centers, normal_forces,
/// 6×6 Hessians), ranks 1, 2, … in each list, `recommended` entries that point into their
/// lists, a URDF hand's posture on every grasp with the same joints in every joint map, and a
/// `schema_version` this build reads. Fields no reader uses are not checked. Implemented in
/// plan_read.cc.
/// @throws std::invalid_argument naming `source` and the field's path
///   ("plan.json: grasps[2].frictional.hessian[5]: expected an array of 6 numbers, got null").
void ValidatePlanJson(const nlohmann::json& plan, const std::string& source);

/// A plan JSON document (grasp-plan's) from its text, checked by ValidatePlanJson().
/// @throws std::invalid_argument naming `source` when the text is not JSON or not a valid plan.
nlohmann::json ParsePlanJson(const std::string& text, const std::string& source);

/// One row per grasp, with a header line.
std::string PlanToCsv(const planner::GraspPlanResult& result);

/// The ranked table of the top `rows` grasps of each list, the whole recommended order, and
/// lines of stats, for stdout (docs/grasp-plan.md, "Output").
std::string FormatPlanTable(const planner::GraspPlanResult& result, int rows);

}  // namespace grasp::io
