// libFuzzer target: a grasp file (docs/grasp-format.md) through what grasp-stability does —
// the strict reader, the whole analysis with the grip-force range, the JSON and text output.
// Bad input may only end in std::invalid_argument (exit 2); any other exception, a crash, a
// sanitizer report, or a NaN or infinity in the output is a finding.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "apps/grasp_json.h"
#include "stability/grasp_analysis.h"
#include "tests/fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  grasp::io::GraspInput grasp;
  try {
    grasp = grasp::io::ParseGraspJson(text, "fuzz.json");
  } catch (const std::invalid_argument&) {
    return 0;
  }
  grasp::stability::GraspAnalysisOptions options;
  options.characteristic_length = grasp.characteristic_length;
  grasp::stability::GraspAnalysis analysis;
  try {
    analysis = grasp::stability::AnalyzeGrasp(grasp.contacts, grasp.reference_point, options);
  } catch (const std::invalid_argument&) {
    return 0;
  }
  grasp::fuzz::CheckFinite(grasp::io::AnalysisToJson(analysis), "analysis json");
  grasp::fuzz::CheckNoNanText(grasp::io::FormatAnalysis(analysis), "analysis text");
  return 0;
}
