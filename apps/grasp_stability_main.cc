// grasp-stability GRASP.json [--json]: the seed's stability analysis of one grasp.
// Exit codes: 0 analysed, 2 bad input (message on stderr, nothing on stdout), 1 internal error.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "apps/command_line.h"
#include "apps/file_io.h"
#include "apps/grasp_json.h"


int main(int argc, char** argv) {
  CLI::App app{"Stability of a grasp under the 3D spring model (Yamada et al.): frictionless "
               "H^s, frictional rolling H^r, slip condition, verdict, grip-force range."};
  std::string path;
  bool as_json = false;
  bool no_grip = false;
  double length = 0.0;
  app.add_option("GRASP", path, "grasp file (JSON; see docs/grasp-format.md)")->required();
  app.add_flag("--json", as_json, "write the analysis as JSON to stdout");
  app.add_option("--characteristic-length", length,
                 "length L (m) that scales rotations in the ranking value (default: RMS "
                 "distance of the contacts from the reference point)")
      ->check(grasp::io::Positive("m"));
  app.add_flag("--no-grip-force", no_grip, "skip the grip-force range and optimum");
  if (const std::optional<int> code = grasp::io::ParseCommandLine(app, argc, argv, "grasp-stability")) return *code;

  return grasp::io::RunTool("grasp-stability", [&]() -> int {
    const grasp::io::GraspInput grasp = grasp::io::ParseGraspJson(grasp::io::ReadTextFile(path), path);
    grasp::stability::GraspAnalysisOptions options = grasp::io::AnalysisOptionsOf(grasp);
    if (length > 0.0) options.characteristic_length = length;
    options.analyze_grip_force = !no_grip;
    auto analysis = grasp::stability::AnalyzeGrasp(grasp.contacts, grasp.reference_point, options);
    // The eigenvalues depend on the point the stiffness is taken about: an answer must not
    // change silently because the point was left out.
    if (!grasp.reference_point_given)
      analysis.warnings.insert(analysis.warnings.begin(), grasp::io::NoReferencePointWarning(path));
    if (as_json) {
      std::cout << grasp::io::AnalysisToJson(analysis).dump(2) << "\n";
    } else {
      std::cout << grasp::io::FormatAnalysis(analysis);
    }
    for (const auto& w : analysis.warnings) std::cerr << "grasp-stability: warning: " << w << "\n";
    return 0;
  });
}
