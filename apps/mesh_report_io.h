#pragma once
/// @file
/// The mesh validation report as JSON and as readable text (I/O only).

#include <nlohmann/json.hpp>
#include <string>

#include "geometry/mesh_loader.h"
#include "geometry/mesh_validation.h"

namespace grasp::io {

/// The `grasp-inspect --json` object (see docs/mesh-report.md).
nlohmann::json MeshReportToJson(const std::string& file, double scale_to_m,
                                const geometry::MeshLoadReport& load, const geometry::MeshReport& report);

/// The same as readable text.
std::string FormatMeshReport(const std::string& file, double scale_to_m,
                             const geometry::MeshLoadReport& load, const geometry::MeshReport& report);

}  // namespace grasp::io
