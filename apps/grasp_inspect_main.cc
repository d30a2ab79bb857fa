// grasp-inspect MESH [--units m|cm|mm|in | --scale S] [--json]: load a mesh and print its
// validation report. Exit codes: 0 inspected (warnings on stderr), 2 bad input, 1 internal error.
#include <CLI/CLI.hpp>
#include <iostream>

#include "apps/mesh_report_io.h"

int main(int argc, char** argv) {
  CLI::App app{"Load a mesh with assimp and report its size, defects, orientation and mass properties."};
  std::string path, units;
  double scale = 0.0;
  bool as_json = false;
  app.add_option("MESH", path, "mesh file (any format assimp imports)")->required();
  auto* units_option = app.add_option("--units", units, "length unit of the file: m, cm, mm or in (default m)");
  app.add_option("--scale", scale, "metres per file unit, instead of --units")
      ->check(CLI::PositiveNumber)
      ->excludes(units_option);
  app.add_flag("--json", as_json, "write the report as JSON to stdout");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "grasp-inspect: " << e.what() << " (see --help)\n";
    return 2;
  }
  try {
    grasp::geometry::MeshLoadOptions options;
    if (!units.empty()) options.scale_to_m = grasp::geometry::MetresPer(grasp::geometry::ParseLengthUnit(units));
    if (scale > 0.0) options.scale_to_m = scale;
    grasp::geometry::LoadedMesh loaded = grasp::geometry::LoadMesh(path, options);
    const grasp::geometry::MeshReport report = grasp::geometry::OrientAndValidate(&loaded.mesh);
    if (as_json) {
      std::cout << grasp::io::MeshReportToJson(path, options.scale_to_m, loaded.report, report).dump(2) << "\n";
    } else {
      std::cout << grasp::io::FormatMeshReport(path, options.scale_to_m, loaded.report, report);
    }
    for (const auto& w : loaded.report.warnings) std::cerr << "grasp-inspect: warning: " << w << "\n";
    for (const auto& w : report.warnings) std::cerr << "grasp-inspect: warning: " << w << "\n";
  } catch (const std::invalid_argument& e) {
    std::cerr << "grasp-inspect: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "grasp-inspect: internal error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
