#pragma once
/// @file
/// The grasp file format (docs/grasp-format.md): reading a grasp, and writing the
/// stability analysis as JSON and as a readable summary. I/O only; the physics is in
/// grasp::stability.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "stability/grasp_analysis.h"

namespace grasp::io {

/// A grasp as read from a grasp file.
struct GraspInput {
  std::vector<stability::Contact> contacts;
  Eigen::Vector3d reference_point{Eigen::Vector3d::Zero()};  ///< m, in O; the origin when not given.
  bool reference_point_given{false};  ///< the file has `reference_point`.
  std::optional<double> characteristic_length;                ///< m.
  std::optional<stability::ExternalLoad> external_load;       ///< `external_load`: N, m, in O.
  std::optional<double> friction;  ///< `friction` μ ≥ 0: the cones of the load capacity.
  /// `max_normal_force` (N, > 0): the hand's largest force per contact, where the grip-force
  /// scan stops (GraspAnalysisOptions::max_normal_force); a plan's grasps carry it.
  std::optional<double> max_normal_force;
};

/// Parses a grasp file's text. Strict: unknown keys, wrong types, missing fields and
/// non-finite numbers are errors, and so is any failure of stability::ValidateContacts().
/// @param source  the file name, used as the prefix of every message.
/// @throws std::invalid_argument with a one-line message naming the file and field.
GraspInput ParseGraspJson(const std::string& text, const std::string& source);

/// The contacts of a grasp file's (or a plan grasp's) `contacts` array, read strictly as
/// ParseGraspJson() reads them and checked with stability::ValidateContacts().
/// @param path  where the array is in the document (e.g. "grasps[0].contacts"), for messages.
/// @throws std::invalid_argument naming `source` and the field.
std::vector<stability::Contact> ReadContactsJson(const nlohmann::json& contacts, const std::string& source,
                                                 const std::string& path);

/// The analysis options a grasp file asks for: its characteristic_length, external_load and
/// friction (the grip-force scan on).
stability::GraspAnalysisOptions AnalysisOptionsOf(const GraspInput& grasp);

/// The warning for a grasp file without `reference_point` (`source` its name): the
/// eigenvalues depend on the point, and the origin was used.
std::string NoReferencePointWarning(const std::string& source);

/// The contacts of a grasp in the input schema, so that it can be fed back.
nlohmann::json ContactsToJson(const std::vector<stability::Contact>& contacts);

/// An external load as {"force", "point"}, and a load capacity (or null).
nlohmann::json LoadToJson(const stability::ExternalLoad& load);
nlohmann::json LoadCapacityToJson(const std::optional<stability::LoadCapacity>& capacity);

/// The analysis as the `grasp-stability --json` object (see docs/grasp-format.md).
nlohmann::json AnalysisToJson(const stability::GraspAnalysis& analysis);

/// A readable summary: slip checks, eigenvalues of both models, verdict, force range.
std::string FormatAnalysis(const stability::GraspAnalysis& analysis);

}  // namespace grasp::io
