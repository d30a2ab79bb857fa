// libFuzzer target: a plan file (docs/grasp-plan.md) through what its readers do —
// grasp-sim, grasp-report and Python's plan_from_json call ParsePlanJson(), which validates
// it; then what they read of a valid plan must be there: the world poses (AddWorldPoses
// reads every hand pose, fingertip centre and contact unchecked), a fingertip hand re-read
// strictly (grasp-sim), and the plan written out must validate again.
// Bad input may only end in std::invalid_argument; any other exception (a json type_error
// or out_of_range from a field the validation let through), a crash, a sanitizer report or
// a NaN in the plan is a finding.
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "apps/plan_json.h"
#include "tests/fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  nlohmann::json plan;
  try {
    plan = grasp::io::ParsePlanJson(text, "fuzz.json");
  } catch (const std::invalid_argument&) {
    return 0;
  }
  grasp::fuzz::CheckFinite(plan, "plan");
  try {
    grasp::io::ParsePlanJson(plan.dump(), "fuzz.json (written back)");
  } catch (const std::invalid_argument& e) {
    grasp::fuzz::Finding(std::string("a valid plan written back is refused: ") + e.what());
  }
  // grasp-sim re-reads a fingertip hand strictly; refusing it is a clean error, not a finding
  // (a URDF hand would load files named in the input, which a fuzzer should not do).
  if (!plan["hand"].contains("urdf")) {
    try {
      grasp::io::ParseHandJson(plan["hand"].dump(), "fuzz.json: hand");
    } catch (const std::invalid_argument&) {
    }
  }
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.translation() = Eigen::Vector3d(0.1, -0.2, 0.3);
  grasp::io::AddWorldPoses(X_WO, &plan);
  return 0;
}
